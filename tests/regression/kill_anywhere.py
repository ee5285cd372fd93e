#!/usr/bin/env python3
"""kill_anywhere.py: a run killed at several random moments over its whole duration (the
specimen genesis included, and the tunnel's tiling and in-situ set-up) and resumed after each
ends bitwise identical to an uninterrupted one.

    kill_anywhere.py --cairn BIN --case PRM --workdir DIR [--np N] [--seed S] [--kills K]
                     [--interval-steps I] [--set a/b=c]... [--term-in-genesis]

1. DIR/reference: the case uninterrupted, without checkpoints; its duration T and the moment
   its genesis ended (the first line matching --genesis-end) are measured.
2. DIR/run: the same with `Checkpoint/interval steps=I`, interrupted K times. The moments are
   drawn (seeded by --seed, printed; a failure is replayed with the same --seed) one in each of
   K equal parts of the reference's timeline [0, T], so that they fall in the genesis, the
   loading and between; one of them, drawn too, is a SIGTERM, the others SIGKILL (to the
   launcher and every process below it: nothing is written at the kill). Each attempt runs
   the case, with `--resume DIR/run` once a checkpoint exists (else afresh: nothing was saved
   yet), for the time between its moment and the previous one, then is signalled.
   After SIGTERM the run must write a final checkpoint and stop with exit code 3 ("stopped by a
   signal"; through Open MPI's mpirun, 1), status "interrupted" in summary.json. On several
   ranks the SIGTERM goes to every rank (as from a batch system), not to mpirun. A SIGTERM
   is sent once the run has printed its first line ("cairn: scene"), when its handlers are
   installed; before that, inside MPI's start-up, there is nothing to
   save and the signal ends the process.
3. A last resume completes the run.
4. --files (cracks.csv and the CSV histories) must be byte-identical to the reference's, and
   summary.json equal except the wall time, the checkpoint bookkeeping and --ignore keys;
   --rtol KEY=R compares a number to relative tolerance R instead (the far field's own
   numbers on 2 ranks).

--term-in-genesis: a single SIGTERM at a random moment inside the genesis (between the first
line and the end of the genesis in the reference's timeline); the checkpoint it writes must be
a genesis checkpoint (its header's phase "genesis"), and the resumed run must end bitwise
identical.
Tolerance: none (bitwise), except the --rtol keys; the engine's arithmetic does not depend on
where a run was cut.
"""
import argparse
import json
import os
import random
import re
import signal
import struct
import subprocess
import sys
import threading
import time

from kill_and_resume import compare_outputs, descendants


def command(args, out, resume):
    launcher = []
    if args.np > 1:
        launcher = [args.mpiexec, "-np", str(args.np), "--oversubscribe"]
    cmd = launcher + [args.cairn, args.case]
    for s in args.set:
        cmd += ["--set", s]
    if args.interval_steps and out.endswith("run"):
        cmd += ["--set", f"Checkpoint/interval steps={args.interval_steps}"]
    return cmd + (["--resume", out] if resume else ["--output", out])


class Run:
    """A cairn process whose stdout lines are collected with the time they came."""

    def __init__(self, cmd, ranks=None):
        """ranks: the executable's name if cmd is a launcher (mpirun) starting it."""
        self.ranks = ranks
        self.t0 = time.monotonic()
        self.lines = []
        self.proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                     text=True, start_new_session=True)
        self.err = []
        self.reader = threading.Thread(target=self._read, args=(self.proc.stdout, self.lines))
        self.err_reader = threading.Thread(target=self._read, args=(self.proc.stderr, self.err))
        self.reader.start()
        self.err_reader.start()

    def _read(self, stream, into):
        for line in stream:
            into.append((time.monotonic() - self.t0, line.rstrip("\n")))

    def first(self, pattern):
        """Seconds from the start to the first stdout line matching pattern, or None."""
        for t, line in list(self.lines):
            if re.search(pattern, line):
                return t
        return None

    def signal(self, sig):
        if self.proc.poll() is not None:
            return False
        if sig == "KILL":
            for pid in descendants(self.proc.pid) + [self.proc.pid]:
                try:
                    os.kill(pid, signal.SIGKILL)
                except ProcessLookupError:
                    pass
        elif self.ranks is None:
            self.proc.send_signal(signal.SIGTERM)
        else:
            # On several ranks the SIGTERM goes to the ranks, as a batch system sends it to
            # every process of the job: Open MPI's mpirun, signalled itself, forwards it and
            # kills the ranks a moment later, which on a loaded machine can come before they
            # have written their checkpoint and summary.
            for pid in descendants(self.proc.pid):
                try:
                    with open(f"/proc/{pid}/cmdline", "rb") as f:
                        argv = f.read().split(b"\0")
                    if os.path.basename(argv[0].decode()) == self.ranks:
                        os.kill(pid, signal.SIGTERM)
                except (OSError, IndexError):
                    pass
        return True

    def wait(self, timeout=3600):
        code = self.proc.wait(timeout=timeout)
        self.reader.join()
        self.err_reader.join()
        return code

    def stdout(self):
        return "\n".join(l for _, l in self.lines)

    def stderr(self):
        return "\n".join(l for _, l in self.err)


def checkpoint_phase(path):
    """The phase in a checkpoint's header (format 3: magic, version, ranks, step, then the
    scene, the parameters, the revision and the phase as length-prefixed strings)."""
    b = open(path, "rb").read()
    version, = struct.unpack_from("<I", b, 8)
    step, = struct.unpack_from("<Q", b, 16)
    if version < 3:
        return "", step
    pos = 8 + 4 + 4 + 8
    for _ in range(3):  # scene, parameters, revision
        n, = struct.unpack_from("<Q", b, pos)
        pos += 8 + n
    n, = struct.unpack_from("<Q", b, pos)
    phase = b[pos + 8:pos + 8 + n].decode()
    if phase == "genesis":
        # The scene bytes (u64 length first) begin with the genesis' loop (Phase in
        # dem/lab/genesis.cc).
        loops = ["expansion", "dissipation", "install", "floaters", "finish_install",
                 "settle_relax", "settle_unload"]
        k, = struct.unpack_from("<I", b, pos + 8 + n + 8)
        phase += f" ({loops[k] if k < len(loops) else k})"
    return phase, step


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cairn", required=True)
    ap.add_argument("--case", required=True)
    ap.add_argument("--workdir", required=True)
    ap.add_argument("--np", type=int, default=1)
    ap.add_argument("--seed", type=int, default=None,
                    help="seed of the random moments (printed; default: drawn)")
    ap.add_argument("--kills", type=int, default=4, help="interruptions, one of them SIGTERM")
    ap.add_argument("--interval-steps", type=int, default=2000)
    ap.add_argument("--set", action="append", default=[])
    ap.add_argument("--mpiexec", default="mpirun")
    ap.add_argument("--files", default="balls.csv,cracks.csv,history.csv",
                    help="output files that must be byte-identical")
    ap.add_argument("--genesis-end", default=r"^lab: \d+ balls, porosity|^lab: periodic cell|"
                                             r"^tunnel: cell of",
                    help="the line that ends the genesis in the run's output")
    ap.add_argument("--ignore", action="append", default=[])
    ap.add_argument("--rtol", action="append", default=[])
    ap.add_argument("--term-in-genesis", action="store_true")
    args = ap.parse_args()
    if args.seed is None:
        args.seed = random.SystemRandom().randrange(1, 10**6)
    os.makedirs(args.workdir, exist_ok=True)
    ref, run_dir = os.path.join(args.workdir, "reference"), os.path.join(args.workdir, "run")
    subprocess.run(["rm", "-rf", ref, run_dir], check=True)
    rng = random.Random(args.seed)
    print(f"seed {args.seed} (replay with --seed {args.seed})")

    r = Run(command(args, ref, False))
    code = r.wait()
    t_ref = time.monotonic() - r.t0
    t_first = r.first(r"^cairn: scene") or 0.0
    t_genesis = r.first(args.genesis_end)
    print(f"reference (uninterrupted): exit {code} in {t_ref:.2f} s; first line at {t_first:.2f} s, "
          f"genesis ended at {t_genesis if t_genesis is None else round(t_genesis, 2)} s")
    if code != 0:
        print(r.stdout()[-2000:], r.stderr()[-2000:])
        print("FAIL: the reference run failed")
        return 1

    if args.term_in_genesis:
        if t_genesis is None:
            print("FAIL: no genesis in the reference run's output")
            return 1
        plan = [("TERM", rng.uniform(t_first + 0.2 * (t_genesis - t_first),
                                     t_first + 0.8 * (t_genesis - t_first)))]
    else:
        k = args.kills
        moments = [t_ref * (i + rng.uniform(0.1, 0.9)) / k for i in range(k)]
        term = rng.randrange(k)
        plan = [("TERM" if i == term else "KILL", m) for i, m in enumerate(moments)]
    print("plan: " + ", ".join(f"{s} at {m:.2f} s" for s, m in plan))

    ckpt = os.path.join(run_dir, "checkpoint", "checkpoint.bin")

    def saved():
        # A kill between the two renames of a checkpoint write leaves only checkpoint.1.bin,
        # which the resume then uses.
        return os.path.exists(ckpt) or os.path.exists(ckpt.replace(".bin", ".1.bin"))

    previous = 0.0
    for sig, moment in plan:
        resume = saved()
        r = Run(command(args, run_dir, resume),
                os.path.basename(args.cairn) if args.np > 1 else None)
        # A resumed run first starts up again (MPI, reading the checkpoint): its time to the
        # first line is added, so that the moments keep their place in the run's timeline.
        delay = max(0.05, moment - previous + (t_first if resume else 0.0))
        previous = moment
        if sig == "TERM":
            # Not before the handlers: the first line comes after them.
            while r.first(r"^cairn: scene") is None and r.proc.poll() is None:
                time.sleep(0.01)
            delay = max(delay, time.monotonic() - r.t0)
        while time.monotonic() - r.t0 < delay and r.proc.poll() is None:
            time.sleep(0.005)
        sent = r.signal(sig)
        code = r.wait()
        resumed = [l for _, l in r.lines if "resuming" in l][:1]
        last = r.stderr().strip().splitlines()[-1:]
        print(f"{'resumed' if resume else 'fresh'} run {resumed}: {sig} at {delay:.2f} s "
              f"{'sent' if sent else 'not sent (the run had ended)'}; exit {code}; stderr {last}")
        if not sent:
            if code != 0:
                print(r.stdout()[-2000:], r.stderr()[-2000:])
                print("FAIL: the run failed")
                return 1
            break
        if sig == "TERM":
            expected = (3,) if args.np == 1 else (3, 1)
            with open(os.path.join(run_dir, "summary.json")) as f:
                status = json.load(f).get("status")
            if status == "ok":
                print("note: the run ended before the signal reached the ranks")
                break
            if code not in expected or "stopped by a signal" not in r.stderr() or \
                    status != "interrupted":
                print(r.stdout()[-2000:], r.stderr()[-2000:])
                print("FAIL: after SIGTERM the run must write a checkpoint and exit with code 3, "
                      "status interrupted")
                return 1
            phase, step = checkpoint_phase(ckpt)
            print(f"SIGTERM: checkpoint at step {step}, phase {phase!r}")
            if args.term_in_genesis and not phase.startswith("genesis"):
                print("FAIL: the SIGTERM during the genesis did not write a genesis checkpoint")
                return 1
        elif os.path.exists(ckpt):
            phase, step = checkpoint_phase(ckpt)
            print(f"SIGKILL: the last checkpoint at step {step}, phase {phase!r}")
    else:
        r = Run(command(args, run_dir, saved()))
        code = r.wait()
        resumed = [l for _, l in r.lines if "resuming" in l][:1]
        print(f"last run {resumed}: exit {code}")
        if code != 0:
            print(r.stdout()[-2000:], r.stderr()[-2000:])
            print("FAIL: the resumed run failed")
            return 1
        if "checkpoint was written by cairn" in r.stderr():
            print("FAIL: a revision warning on a checkpoint of this build")
            return 1

    ok = compare_outputs(ref, run_dir, args.files, args.rtol, args.ignore)
    print(f"seed {args.seed}: bitwise identical: {ok}")
    if not ok:
        print("FAIL")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
