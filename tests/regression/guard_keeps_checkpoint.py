#!/usr/bin/env python3
"""guard_keeps_checkpoint.py CAIRN CASE DIR [--history=FILE] [a/b=c]...: a run stopped by a
guard leaves its last good checkpoint and all its output readable.

The run (with Checkpoint/interval steps=1000 and the given --set, chosen so that a guard fires
mid-run) must exit with code 1 and one stderr line naming the step; then
- DIR/checkpoint/checkpoint.bin exists, starts with the magic CAIRNCKP, and its step (bytes
  16-23 in the header) is not after the guard's step;
- every row of history.csv (or FILE: the tunnel's installation.csv) is complete (the header's number of fields, all numbers);
- summary.json parses and says status "failed";
- resumed from the checkpoint, the run stops at the same step with the same line (the state
  before the guard was restored exactly).
"""
import csv
import json
import os
import re
import struct
import subprocess
import sys


def run(cmd):
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    err = [l for l in p.stderr.splitlines() if l.strip()]
    print(f"exit {p.returncode}; stderr: {err}")
    return p.returncode, err


def main():
    cairn, case, out = sys.argv[1:4]
    sets, history = [], "history.csv"
    for s in sys.argv[4:]:
        if s.startswith("--history="):
            history = s.split("=", 1)[1]
        else:
            sets += ["--set", s]
    sets += ["--set", "Checkpoint/interval steps=1000"]
    subprocess.run(["rm", "-rf", out], check=True)
    code, err = run([cairn, case] + sets + ["--output", out])
    if code != 1 or len(err) != 1 or not re.search(r"step \d+", err[0]):
        print("FAIL: expected exit 1 and one line naming the step")
        return 1
    guard_step = int(re.search(r"step (\d+)", err[0]).group(1))
    with open(os.path.join(out, "checkpoint", "checkpoint.bin"), "rb") as f:
        head = f.read(24)
    if head[:8] != b"CAIRNCKP":
        print("FAIL: no valid checkpoint")
        return 1
    ckpt_step = struct.unpack("<Q", head[16:24])[0]
    print(f"guard at step {guard_step}; last checkpoint at step {ckpt_step}")
    # <=: the coupled tunnel's far-field guard fires at the start of a stage, at the step of
    # the checkpoint written at the end of the previous one (no step run in between).
    if not ckpt_step <= guard_step:
        print("FAIL: the checkpoint must be from before the guard")
        return 1
    with open(os.path.join(out, history)) as f:
        rows = list(csv.reader(f))
    bad = [r for r in rows[1:] if len(r) != len(rows[0]) or not all(map(_number, r))]
    print(f"{history}: {len(rows) - 1} rows, {len(bad)} incomplete")
    with open(os.path.join(out, "summary.json")) as f:
        status = json.load(f)["status"]
    print(f"summary.json: status {status}")
    if bad or status != "failed" or len(rows) < 2:
        print("FAIL: output not readable")
        return 1
    code2, err2 = run([cairn, case] + sets + ["--resume", out])
    if code2 != 1 or err2 != err:
        print("FAIL: the resumed run must stop with the same line")
        return 1
    print("guard after resume: the same step and message")
    return 0


def _number(s):
    try:
        float(s)
        return True
    except ValueError:
        return False


if __name__ == "__main__":
    sys.exit(main())
