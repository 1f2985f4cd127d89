#!/usr/bin/env python3
"""Checks that no source file of the project is longer than 500 lines.

    source_size_test.py [ROOT]                  exit 0 when every file fits, 1 otherwise

Reads every .h, .cc and .py file under the project's source folders (the files git tracks when
ROOT is a git checkout, else every such file on disk; build*/ folders and tests/testdata/ aside)
and names each one over the limit with its line count. There are no exceptions: a file that
outgrows the limit is split along a seam.
"""

import os
import subprocess
import sys

LIMIT = 500
FOLDERS = ("agents", "bench", "common", "core", "examples", "io", "python", "scenarios", "sim",
           "worlds", "tests", "scripts")
SUFFIXES = (".h", ".cc", ".py")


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
        if count > LIMIT:
            problems.append("%s: %d lines, expected at most %d (split it along a seam)" %
                            (path, count, LIMIT))
    for problem in problems:
        print(problem)
    print("source_size: %d files checked, %d problems" % (len(counts), len(problems)))
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
