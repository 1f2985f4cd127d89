#!/usr/bin/env python3
"""Checks that every source file includes only the rooms its room may include.

    include_direction_test.py [ROOT]            exit 0 when the direction holds, 1 otherwise

The rooms and the direction are written once, in cmake/layers.txt; this reads it, reads every
`#include "..."` of every .h and .cc file under the repository (build folders aside), and names
each include that breaks it: the file, the line, the include, and the rooms that file may use.
"""

import os
import re
import sys
from fnmatch import fnmatch

INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')
SKIP = ("build", ".git")


def read_rules(path):
    """Returns (rooms: [(name, [patterns])], allowed: {name: set}, exceptions: set of pairs)."""
    rooms, allowed, exceptions = [], {}, set()
    with open(path, encoding="utf-8") as rules:
        for number, raw in enumerate(rules, 1):
            line = raw.split("#", 1)[0].strip()
            if not line:
                continue
            if line.startswith("room "):
                name, _, patterns = line[5:].partition(":")
                rooms.append((name.strip(), patterns.split()))
            elif line.startswith("exception "):
                source, _, include = line[10:].partition("->")
                exceptions.add((source.strip(), include.strip()))
            elif "->" in line:
                name, _, targets = line.partition("->")
                allowed[name.strip()] = set(targets.split()) | {name.strip()}
            else:
                sys.exit("%s:%d: expected 'room NAME: PATTERNS', 'NAME -> ROOMS' or "
                         "'exception FILE -> INCLUDE', found '%s'" % (path, number, line))
    names = {name for name, _ in rooms}
    for name, targets in allowed.items():
        for target in targets:
            if target not in names:
                sys.exit("%s: %s -> %s: no room is named %s" % (path, name, target, target))
    return rooms, allowed, exceptions


def room_of(rooms, path):
    """The room holding `path` (relative, with '/'), or None."""
    for name, patterns in rooms:
        for pattern in patterns:
            if pattern.endswith("/") and path.startswith(pattern):
                return name
            if fnmatch(path, pattern):
                return name
    return None


def violations(root, rooms, allowed, exceptions):
    """Every include that breaks the direction, as one line each."""
    found = []
    for folder, dirs, files in os.walk(root):
        dirs[:] = [d for d in dirs if not d.startswith(SKIP)]
        for file in files:
            if not file.endswith((".h", ".cc")):
                continue
            path = os.path.relpath(os.path.join(folder, file), root).replace(os.sep, "/")
            room = room_of(rooms, path)
            if room is None:
                continue
            with open(os.path.join(root, path), encoding="utf-8", errors="replace") as source:
                for number, line in enumerate(source, 1):
                    match = INCLUDE.match(line)
                    if not match:
                        continue
                    include = match.group(1)
                    target = room_of(rooms, include)
                    if target is None or target in allowed.get(room, {room}):
                        continue
                    if (path, include) in exceptions:
                        continue
                    found.append("%s:%d: #include \"%s\": room %s may not include room %s "
                                 "(it may include: %s; cmake/layers.txt)"
                                 % (path, number, include, room, target,
                                    ", ".join(sorted(allowed.get(room, {room})))))
    return found


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else os.getcwd()
    rooms, allowed, exceptions = read_rules(os.path.join(root, "cmake", "layers.txt"))
    found = violations(root, rooms, allowed, exceptions)
    for line in found:
        print(line)
    print("include direction: %d violation(s)" % len(found))
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
