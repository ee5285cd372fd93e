#!/usr/bin/env python3
"""full_disk.py --cairn BIN --mpiexec MPIEXEC --workdir DIR -- CASE [--set a/b=c]...

Writes that fail mid-run (a full disk) stop the run with a clear message, on 1 and 2 ranks.
A full disk is simulated per file with /dev/full (every write fails with ENOSPC),
which needs no privileges:
1. history.csv -> /dev/full, 1 rank: exit 1, one stderr line naming history.csv and
   "No space left on device".
2. The same on 2 ranks: only rank 0 writes, so only rank 0 fails while rank 1 goes on into the
   next collective. The run must not hang: rank 0 prints the message and stops all ranks
   (MPI_Abort) within the 10 s grace time; the first stderr line names history.csv; the run
   ends within 120 s (a hang is killed by the timeout and fails the test).
3. DIR/checkpoint/checkpoint.bin.tmp -> /dev/full, 1 rank, checkpoints on: exit 1, one line
   "checkpoint: cannot write ... (No space left on device)".
"""
import argparse
import os
import subprocess
import sys
import time


def prepare(d, link):
    subprocess.run(["rm", "-rf", d], check=True)
    os.makedirs(os.path.dirname(os.path.join(d, link)), exist_ok=True)
    os.symlink("/dev/full", os.path.join(d, link))


def run(cmd, timeout=120):
    t0 = time.monotonic()
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        print(f"FAIL: {' '.join(cmd)} hung (killed after {timeout} s)")
        return None, [], timeout
    err = [l for l in p.stderr.splitlines() if l.strip()]
    dt = time.monotonic() - t0
    print(f"exit {p.returncode} after {dt:.1f} s; first stderr line: {err[:1]}")
    return p.returncode, err, dt


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cairn", required=True)
    ap.add_argument("--mpiexec", default="mpirun")
    ap.add_argument("--workdir", required=True)
    ap.add_argument("case", nargs=argparse.REMAINDER)
    a = ap.parse_args()
    case = [c for c in a.case if c != "--"]
    ok = True

    d = os.path.join(a.workdir, "history_1rank")
    prepare(d, "history.csv")
    code, err, _ = run([a.cairn] + case + ["--output", d])
    good = code == 1 and len(err) == 1 and "history.csv" in err[0] and "No space left" in err[0]
    print(f"1 rank, history.csv on a full disk: {'ok' if good else 'FAIL'}")
    ok = ok and good

    d = os.path.join(a.workdir, "history_2ranks")
    prepare(d, "history.csv")
    code, err, dt = run([a.mpiexec, "-np", "2", "--oversubscribe", a.cairn] + case +
                        ["--output", d])
    good = code not in (None, 0) and err and "cairn: error: output: cannot write" in err[0] \
        and "history.csv" in err[0] and "stopping all ranks" in err[0]
    print(f"2 ranks, rank 0 fails alone: {'ok (no hang)' if good else 'FAIL'}")
    ok = ok and good

    d = os.path.join(a.workdir, "checkpoint_1rank")
    prepare(d, os.path.join("checkpoint", "checkpoint.bin.tmp"))
    code, err, _ = run([a.cairn] + case + ["--set", "Checkpoint/interval steps=1000",
                                           "--output", d])
    good = code == 1 and len(err) == 1 and "checkpoint: cannot write" in err[0] and \
        "No space left" in err[0]
    print(f"1 rank, checkpoint on a full disk: {'ok' if good else 'FAIL'}")
    ok = ok and good
    print("all ok" if ok else "FAIL")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
