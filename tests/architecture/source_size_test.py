#!/usr/bin/env python3
"""Checks that no source file of the project is longer than 500 lines.

    source_size_test.py [ROOT]                  exit 0 when every file fits, 1 otherwise

Reads every .h, .cc and .py file under the project's source folders (the files git tracks when
ROOT is a git checkout, else every such file on disk; build*/ folders and tests/testdata/ aside)
and names each one over the limit with its line count. A file on the allow-list below may be
longer until it is split; an entry whose file fits (or no longer exists) fails too, so that the
list only shrinks.
"""

import os
import subprocess
import sys

LIMIT = 500
FOLDERS = ("agents", "bench", "common", "core", "examples", "io", "python", "scenarios", "sim",
           "worlds", "tests", "scripts")
SUFFIXES = (".h", ".cc", ".py")

# Files still over the limit while their rooms are split in other branches; each goes when its
# split is merged. Empty this list, do not extend it.
ALLOWED = {
    # split pending: ecaif.Agent's argument checks apart from the class, its API unchanged
    "python/ecaif/agent.py",
    # split pending along their seams (each a next step of the rooms' issue)
    "bench/output/derived_outputs.cc",
    "bench/output/figures.cc",
    "scenarios/model_builder.cc",
    "scenarios/scenario.h",
    "scenarios/scenario_settings.cc",
    "tests/scenarios/scenario_test.cc",
    "tests/worlds/camera_observer_test.cc",
}


def skipped(path):
    """True for paths outside the checked files: build folders and test data."""
    first = path.split("/", 1)[0]
    return (first.startswith("build") or path.startswith("tests/testdata/") or
            first not in FOLDERS or not path.endswith(SUFFIXES))


def source_files(root):
    """The relative paths ('/'-separated) of the files to check, sorted."""
    try:
        listed = subprocess.run(["git", "-C", root, "ls-files", "-z"], check=True,
                                capture_output=True).stdout.decode("utf-8").split("\0")
        paths = [p for p in listed if p and os.path.isfile(os.path.join(root, p))]
    except (OSError, subprocess.CalledProcessError):
        paths = []
        for folder in FOLDERS:
            for directory, _, names in os.walk(os.path.join(root, folder)):
                for name in names:
                    paths.append(os.path.relpath(os.path.join(directory, name), root)
                                 .replace(os.sep, "/"))
    return sorted(p for p in paths if not skipped(p))


def line_count(path):
    """The number of lines of the file at `path` (a last line without a newline counts)."""
    with open(path, "rb") as source:
        data = source.read()
    return data.count(b"\n") + (1 if data and not data.endswith(b"\n") else 0)


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "..")
    problems = []
    counts = {path: line_count(os.path.join(root, path)) for path in source_files(root)}
    for path, count in counts.items():
        if count > LIMIT and path not in ALLOWED:
            problems.append("%s: %d lines, expected at most %d (split it along a seam)" %
                            (path, count, LIMIT))
    for path in sorted(ALLOWED):
        if path not in counts:
            problems.append("%s: on the allow-list of %s but not a source file any more: remove "
                            "it from the list" % (path, __file__))
        elif counts[path] <= LIMIT:
            problems.append("%s: %d lines, on the allow-list of %s but within %d: remove it from "
                            "the list" % (path, counts[path], __file__, LIMIT))
    for problem in problems:
        print(problem)
    print("source_size: %d files checked, %d problems" % (len(counts), len(problems)))
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
