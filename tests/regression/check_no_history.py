#!/usr/bin/env python3
"""check_no_history.py [ROOT]: the project speaks of itself as it is now.

Fails (exit 1) when a tracked text file of the git work tree at ROOT (default: the one holding
this script) dates a result by a numbered round of work or points to a numbered issue: it prints
file:line: text for every such line. History belongs in `git log`; a file states the current
result and the command that makes it. Skipped: binary files (a NUL byte in the first 8 kB) and
SVG pictures (data, not prose). Exit 0 when no line matches; 77 (a skip for ctest) when ROOT
is not a git work tree (a source tarball), as the tracked files are then unknown.
"""
import os
import re
import subprocess
import sys

# The word for a round of work followed by its number (singular or plural), the word issue
# followed by its number (with or without "#"), and an issue cited in brackets. Written so
# that this file does not match itself.
PATTERNS = [
    re.compile(r"\bsessions? \d+", re.IGNORECASE),
    re.compile(r"\bissues? #?\d+", re.IGNORECASE),
    re.compile(r"[(]issue", re.IGNORECASE),
]


def tracked_files(root):
    try:
        out = subprocess.run(["git", "-C", root, "ls-files", "-z"], check=True,
                             stdout=subprocess.PIPE, stderr=subprocess.DEVNULL).stdout
    except (OSError, subprocess.CalledProcessError):
        return None
    return [p for p in out.decode("utf-8", "replace").split("\0") if p]


def is_binary(path):
    with open(path, "rb") as f:
        return b"\0" in f.read(8192)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    root = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "..", "..")
    files = tracked_files(root)
    if files is None:
        print(f"check_no_history: {root} is not a git work tree; skipped")
        return 77
    hits = 0
    for rel in files:
        path = os.path.join(root, rel)
        if rel.lower().endswith(".svg") or not os.path.isfile(path) or is_binary(path):
            continue
        with open(path, encoding="utf-8", errors="replace") as f:
            for n, line in enumerate(f, 1):
                if any(p.search(line) for p in PATTERNS):
                    print(f"{rel}:{n}: {line.strip()[:160]}")
                    hits += 1
    if hits:
        print(f"check_no_history: {hits} line(s) date a result by a round of work or cite an "
              f"issue by number; state the current result instead (git log keeps the history)")
        return 1
    print("check_no_history: no history in the tracked files")
    return 0


if __name__ == "__main__":
    sys.exit(main())
