#!/usr/bin/env python3
"""expect_error.py CODE PATTERN -- COMMAND...: COMMAND must exit with CODE and print exactly one
line on stderr that contains PATTERN (the parameter it names). Used by the bad-input tests."""
import subprocess
import sys


def main():
    code, pattern = int(sys.argv[1]), sys.argv[2]
    cmd = sys.argv[sys.argv.index("--") + 1:]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    err = [l for l in p.stderr.splitlines() if l.strip()]
    print(f"exit {p.returncode}; stderr: {err}")
    if p.returncode != code:
        print(f"FAIL: expected exit code {code}")
        return 1
    if len(err) != 1 or pattern not in err[0]:
        print(f"FAIL: expected one stderr line containing '{pattern}'")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
