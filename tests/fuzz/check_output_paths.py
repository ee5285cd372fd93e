#!/usr/bin/env python3
"""check_output_paths.py CAIRN CASE.prm: output folders that cannot be written stop the run
before it starts, with exit code 2 and one stderr line naming --output.

  read-only   an existing folder on a read-only file system (root: a read-only 16 MiB tmpfs; other
              users: a folder with mode 0555, which root would ignore)
  full        a 64 KiB tmpfs, filled, then empty (64 KiB free: below the 1 MiB a run needs
              to start; root only: needs mount)
  not a dir   --output below a regular file

The run must not start: its "cairn: scene ..." line must not appear on stdout. Exit 0 if every
check that could run passed (a check that cannot run here is skipped with a note), 1 otherwise.
"""
import os
import shutil
import subprocess
import sys
import tempfile


def run(cairn, case, out):
    env = dict(os.environ, OMPI_MCA_ess_singleton_isolated="1")
    p = subprocess.run([cairn, case, "--output", out], capture_output=True, text=True,
                       timeout=120, env=env)
    err = [l for l in p.stderr.splitlines() if l.strip()]
    return p.returncode, err, p.stdout


def expect(name, result, pattern):
    code, err, out = result
    ok = (code == 2 and len(err) == 1 and pattern in err[0] and "--output" in err[0]
          and "cairn: scene" not in out)
    print(f"{'ok  ' if ok else 'FAIL'}  {name}: exit {code}; stderr {err}")
    if not ok and "cairn: scene" in out:
        print("      the run started before the error")
    return ok


def mount_tmpfs(path, options):
    return subprocess.run(["mount", "-t", "tmpfs", "-o", options, "tmpfs", path],
                          capture_output=True).returncode == 0


def main():
    cairn, case = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    base = tempfile.mkdtemp(prefix="cairn-outpaths-")
    ok = True
    try:
        # not a directory: a file where a folder should be
        f = os.path.join(base, "file")
        open(f, "w").close()
        ok &= expect("not a dir", run(cairn, case, os.path.join(f, "out")), "cannot create")

        root = os.geteuid() == 0
        ro = os.path.join(base, "ro")
        os.mkdir(ro)
        if root:
            if mount_tmpfs(ro, "ro,size=16m"):
                try:
                    ok &= expect("read-only fs, existing folder", run(cairn, case, ro),
                                 "not writable")
                    ok &= expect("read-only fs, new folder",
                                 run(cairn, case, os.path.join(ro, "new")), "cannot create")
                finally:
                    subprocess.run(["umount", ro])
            else:
                print("skip  read-only: mount -t tmpfs not permitted")
        else:
            os.chmod(ro, 0o555)
            ok &= expect("read-only folder (mode 0555)", run(cairn, case, ro), "not writable")
            os.chmod(ro, 0o755)

        full = os.path.join(base, "full")
        os.mkdir(full)
        if root and mount_tmpfs(full, "size=64k"):
            try:
                # fill it: write until the file system refuses
                try:
                    with open(os.path.join(full, "filler"), "wb") as g:
                        while True:
                            g.write(b"\0" * 4096)
                            g.flush()
                except OSError:
                    pass
                ok &= expect("full disk", run(cairn, case, os.path.join(full, "out")),
                             "free")
                os.remove(os.path.join(full, "filler"))
                # 64 KiB free: still far too little to start a run
                ok &= expect("nearly full disk (64 KiB)",
                             run(cairn, case, os.path.join(full, "out")), "free")
            finally:
                subprocess.run(["umount", full])
        else:
            print("skip  full disk: needs root and mount -t tmpfs")
    finally:
        shutil.rmtree(base, ignore_errors=True)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
