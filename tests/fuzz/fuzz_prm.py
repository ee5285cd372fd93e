#!/usr/bin/env python3
"""fuzz_prm.py: seeded random mutation test of cairn's parameter readers.

Takes the shipped case files (cases/**/*.prm), mutates them (lines, bytes, nesting, values,
names, very long lines; sometimes rewritten as .json for the JSON reader; for the lab scene a
mutated specimen file through `Specimen/load from`) and the --set arguments, and runs
each mutant through the real executable, i.e. the real parse path: the driver reads the case
file and the --set overrides, the scene checks its parameters and, if they are accepted, runs.
Accepted runs are kept short by --set overrides that shrink the scene (fewer balls, steps,
cells); they come after the mutated ones and win, except where a mutant sets a shrinking
parameter to a value that must be rejected (so that check is fuzzed too).

Every run must end in one of:
  exit 0                          accepted and ran (at most one stderr line, e.g. a warning)
  exit 2, one stderr line          bad input, "cairn: error: ..." naming what is wrong
  exit 1, one stderr line          failure during the run, "cairn: error: ..."
Anything else is a finding: a signal or exit >= 128 (crash, abort), a sanitizer report, a hang
(no answer within --timeout before the run started), a run that outlives --timeout (reported
as "slow": the input was accepted and the run did not finish; a finding too), a multi-line or
empty stderr, a "cairn: error" line longer than --max-line characters, another exit code.

  fuzz_prm.py --cairn build/cairn                       # bounded: 60 mutants, seed 1
  fuzz_prm.py --cairn build/cairn --count 2000 --seed 7 --jobs 2 --keep /tmp/findings
  fuzz_prm.py --cairn build/cairn --minutes 30          # long form: as many as fit

Exit code 0 if nothing was found, 1 otherwise. Each finding is written to --keep (default: a
temporary folder, printed) as the mutant case file and a shell line that reproduces it.
Only the standard library.
"""
import argparse
import concurrent.futures
import os
import random
import re
import shlex
import shutil
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.dirname(os.path.dirname(HERE))

# Overrides that keep an accepted run short, per scene (appended after the mutated --set).
SHRINK = {
    "collision": ["Collision/steps per contact=50"],
    "deposition": ["Deposition/columns=10", "Deposition/rows=4", "Deposition/maximum steps=2000"],
    "gas": ["Gas/columns=8", "Gas/rows=8", "Gas/steps=50"],
    "incline": ["Incline/duration=0.01"],
    "kelvin_pile": ["Pile/columns=4", "Pile/rows=3", "Pile/duration=0.05"],
    "kelvin_relaxation": ["Relaxation/steps=500", "Relaxation/duration=0.5"],
    "lattice": ["Lattice/balls=200", "Lattice/steps=20"],
    "viscoelastic_sweep": ["Sweep/timing seconds=0", "Sweep/timing states=100",
                           "Sweep/duration over tau=0.5"],
    "lab": ["Specimen/minimum radius=2e-3", "Specimen/maximum radius=3e-3",
            "Specimen/maximum steps=2000", "Test/maximum strain=1e-4",
            # seed_uniaxial.prm is 8 x 16 m: with the radii above, millions of balls
            "Specimen/width=0.0317", "Specimen/height=0.0634",
            # seed_uniaxial.prm tiles an 8 m periodic cell: the cell is the specimen width
            "Specimen/cell size=0"],
    "kirsch": ["Mesh/degree=1", "Mesh/cells around hole=8", "Mesh/global refinements=0",
               "Excavation/stages=1", "Verification/re-solves=0",
               "Verification/convergence degrees=", "Verification/box study half widths=",
               "Output/write vtu=false", "Output/write csv=false"],
}

HOSTILE_NUMBERS = [
    "1e308", "-1e308", "1e400", "-1e400", "1e-400", "4.9e-324", "nan", "NaN", "-nan", "inf",
    "-inf", "Infinity", "0", "-0", "-1", "-1e-300", "2147483647", "2147483648", "-2147483649",
    "9223372036854775807", "18446744073709551616", "0x10", "1e", "--1", "+", ".", "1.2.3",
    "1,2", "1 2", "", " ", "1e+", "1d3", "٣", "1_000", "0.0.0", "1/0", "${HOME}", "%s%n%s",
]
GARBAGE_LINES = [
    "set", "set =", "set = 1", "set x", "set x == 1", "=", "end end", "subsection",
    "subsection ", "set scene = gas", "set scene = no_such_scene", "set scene =", "\\",
    "set a = b \\", "# comment \\", "include other.prm", "{", "}", "[", "\"scene\": 1",
    "set Contact/normal stiffness = 1", "subsection Contact/Viscoelastic", "SET SCENE = gas",
    "\tset\tfriction\t=\t0.1", "set friction = 0.1 # trailing", "set friction = 0.1 ; x",
]
UNKNOWN_NAMES = ["frobnicate", "normal stifness", "", " ", "a" * 300, "ä", "x/y", "set",
                 "subsection", "end", "=", "#"]

SPECIMEN_MARK = "\0specimen\0"  # in a --set value: replaced by the path of a written file
SET_RE = re.compile(r"^(\s*set\s+)(.*?)(\s*=\s*)(.*?)\s*$")


def case_files(root):
    files = []
    for d, _, names in os.walk(os.path.join(root, "cases")):
        files += [os.path.join(d, n) for n in names if n.endswith(".prm")]
    return sorted(files)


def scene_of(text):
    m = re.search(r"(?m)^\s*set\s+scene\s*=\s*([A-Za-z0-9_\-]+)", text)
    return m.group(1) if m else None


def set_paths(lines):
    """The --set paths (subsection/.../name) of the file's `set` lines, and their values."""
    stack, out = [], []
    for line in lines:
        s = line.strip()
        if s.startswith("subsection "):
            stack.append(s[len("subsection "):].strip())
        elif s == "end" and stack:
            stack.pop()
        else:
            m = SET_RE.match(line)
            if m:
                out.append(("/".join(stack + [m.group(2)]), m.group(4)))
    return out


def random_bytes(rng, n):
    return bytes(rng.randrange(256) for _ in range(n))


# ------------------------------------------------------------------ mutators of the file
def m_delete(rng, lines):
    if lines:
        del lines[rng.randrange(len(lines))]
    return "delete a line"


def m_duplicate(rng, lines):
    if lines:
        i = rng.randrange(len(lines))
        lines.insert(rng.randrange(len(lines) + 1), lines[i])
    return "duplicate a line"


def m_swap_values(rng, lines):
    idx = [i for i, l in enumerate(lines) if SET_RE.match(l)]
    if len(idx) >= 2:
        i, j = rng.sample(idx, 2)
        mi, mj = SET_RE.match(lines[i]), SET_RE.match(lines[j])
        lines[i] = mi.group(1) + mi.group(2) + mi.group(3) + mj.group(4)
        lines[j] = mj.group(1) + mj.group(2) + mj.group(3) + mi.group(4)
    return "swap two values"


def m_swap_lines(rng, lines):
    if len(lines) >= 2:
        i, j = rng.sample(range(len(lines)), 2)
        lines[i], lines[j] = lines[j], lines[i]
    return "swap two lines"


def m_hostile_value(rng, lines):
    idx = [i for i, l in enumerate(lines) if SET_RE.match(l)]
    if idx:
        i = rng.choice(idx)
        m = SET_RE.match(lines[i])
        v = rng.choice(HOSTILE_NUMBERS)
        if rng.random() < 0.2:  # a list: replace one element
            v = ", ".join([m.group(4), v])
        lines[i] = m.group(1) + m.group(2) + m.group(3) + v
    return "hostile value"


def m_scale_value(rng, lines):
    """A number multiplied by a huge, tiny or negative factor (still a valid number)."""
    idx = [i for i, l in enumerate(lines) if SET_RE.match(l)]
    if idx:
        i = rng.choice(idx)
        m = SET_RE.match(lines[i])
        try:
            x = float(m.group(4))
            f = rng.choice([-1, 1e-300, 1e300, -1e6, 1e6, 0, 1e-12, 1e12])
            lines[i] = m.group(1) + m.group(2) + m.group(3) + repr(x * f)
        except ValueError:
            lines[i] = m.group(1) + m.group(2) + m.group(3) + rng.choice(HOSTILE_NUMBERS)
    return "scaled value"


def m_unknown_name(rng, lines):
    idx = [i for i, l in enumerate(lines) if SET_RE.match(l)]
    if idx:
        i = rng.choice(idx)
        m = SET_RE.match(lines[i])
        name = rng.choice([m.group(2) + "x", m.group(2)[:-1], m.group(2).upper(),
                           rng.choice(UNKNOWN_NAMES)])
        lines[i] = m.group(1) + name + m.group(3) + m.group(4)
    return "unknown name"


def m_garbage_line(rng, lines):
    lines.insert(rng.randrange(len(lines) + 1), rng.choice(GARBAGE_LINES))
    return "garbage line"


def m_nesting(rng, lines):
    ends = [i for i, l in enumerate(lines) if l.strip() == "end"]
    subs = [i for i, l in enumerate(lines) if l.strip().startswith("subsection")]
    r = rng.randrange(6)
    if r == 0 and ends:
        del lines[rng.choice(ends)]
        return "missing end"
    if r == 1:
        lines.insert(rng.randrange(len(lines) + 1), "end")
        return "extra end"
    if r == 2:
        lines.insert(rng.randrange(len(lines) + 1), "subsection " + rng.choice(
            ["Contact", "Nowhere", "contact", "Contact ", "A" * 200, ""]))
        return "unclosed subsection"
    if r == 3 and subs:
        i = rng.choice(subs)
        lines[i] = "subsection " + rng.choice(["Kontakt", "", "Contact/Viscoelastic", "end"])
        return "renamed subsection"
    if r == 4 and subs:
        del lines[rng.choice(subs)]
        return "missing subsection"
    lines.extend(["end"] * rng.randrange(1, 4))
    return "trailing ends"


def m_long_line(rng, lines):
    n = rng.choice([5000, 100000, 1000000])
    r = rng.randrange(7)
    if r == 4:  # a huge scene name
        lines.insert(0, "set scene = " + "a" * n)
    elif r == 5:  # a run of dashes (deal.II's separator lines are dashes)
        lines.insert(rng.randrange(len(lines) + 1), "set " + "-" * n + " = 1")
    elif r == 6:
        lines.insert(rng.randrange(len(lines) + 1), " " * n + "set = " + "=" * 1000)
    elif r == 0:
        lines.insert(rng.randrange(len(lines) + 1), "#" + "x" * n)
    elif r == 1:
        lines.insert(rng.randrange(len(lines) + 1), "set " + "n" * n + " = 1")
    elif r == 2:
        lines.insert(rng.randrange(len(lines) + 1), "subsection " + "S" * n)
    else:
        idx = [i for i, l in enumerate(lines) if SET_RE.match(l)] or [0]
        i = rng.choice(idx)
        m = SET_RE.match(lines[i]) if lines else None
        digits = "9" * n if rng.random() < 0.5 else "1." + "0" * n
        if m:
            lines[i] = m.group(1) + m.group(2) + m.group(3) + digits
    return "very long line"


def m_continuation(rng, lines):
    if lines:
        i = rng.randrange(len(lines))
        lines[i] = lines[i] + " \\"
    return "line continuation"


def m_comment_out(rng, lines):
    if lines:
        i = rng.randrange(len(lines))
        lines[i] = "#" + lines[i]
    return "comment out"


def m_scene(rng, lines):
    idx = [i for i, l in enumerate(lines) if scene_of(l)]
    other = rng.choice(list(SHRINK) + ["nothing", "", "Gas", "gas gas", "../gas"])
    if idx:
        i = idx[0]
        if rng.random() < 0.3:
            del lines[i]
            return "no scene line"
        lines[i] = "set scene = " + other
    return "other scene"


MUTATORS = [m_delete, m_duplicate, m_swap_values, m_swap_lines, m_hostile_value, m_scale_value,
            m_unknown_name, m_garbage_line, m_nesting, m_long_line, m_continuation,
            m_comment_out, m_scene]


def mutate_bytes(rng, data):
    """Byte-level mutations of the whole file."""
    r = rng.randrange(7)
    if r == 0:
        return b"", "empty file"
    if r == 1:
        cut = rng.randrange(len(data) + 1)
        return data[:cut], "truncated at byte %d" % cut
    if r == 2:
        i = rng.randrange(len(data) + 1)
        return data[:i] + random_bytes(rng, rng.randrange(1, 64)) + data[i:], "binary bytes"
    if r == 3:
        i = rng.randrange(len(data) + 1)
        return data[:i] + b"\0" + data[i:], "NUL byte"
    if r == 4:
        return data.replace(b"\n", b"\r\n"), "CRLF"
    if r == 5:
        b = bytearray(data)
        for _ in range(rng.randrange(1, 8)):
            if b:
                b[rng.randrange(len(b))] = rng.randrange(256)
        return bytes(b), "flipped bytes"
    return b"\xef\xbb\xbf" + data, "UTF-8 BOM"


# ------------------------------------------------------------------ mutators of --set
def mutate_sets(rng, paths):
    """Extra --set arguments: hostile values, unknown or malformed paths."""
    sets = []
    for _ in range(rng.randrange(1, 4)):
        r = rng.randrange(8)
        path, value = rng.choice(paths) if paths else ("Contact/friction", "0.5")
        if r == 0:
            sets.append(path + "=" + rng.choice(HOSTILE_NUMBERS))
        elif r == 1:
            sets.append(path)  # no '='
        elif r == 2:
            sets.append(rng.choice(["=1", "/=1", "//=1", "/" + path + "=1", path + "/=1",
                                    path.replace("/", "//") + "=1", " = ", "==",
                                    path + "==" + value, path + "=" + value + "=" + value]))
        elif r == 3:
            sets.append(path + "x=" + value)
        elif r == 4:
            sets.append("scene=" + rng.choice(list(SHRINK)))
        elif r == 5:
            sets.append(path + "=" + "9" * rng.choice([400, 100000]))
        elif r == 6:
            sets.append(path + "=" + random_bytes(rng, 16).replace(b"\0", b"").decode(
                "latin-1"))
        else:
            sets.append("/".join(["S"] * rng.randrange(1, 200)) + "=1")
    return sets


def json_mutant(rng, lines):
    """The case as a .json file (the driver's other reader), mutated."""
    tree = {}
    for path, value in set_paths(lines):
        node = tree
        parts = path.split("/")
        for p in parts[:-1]:
            node = node.setdefault(p, {})
            if not isinstance(node, dict):
                break
        else:
            node[parts[-1]] = value
    import json
    text = json.dumps(tree, indent=1)
    r = rng.randrange(8)
    if r == 0:
        n = rng.choice([1000, 100000])
        return ('{"scene": "gas", "Gas": ' + "[" * n + "]" * n + "}").encode(), "deep json"
    if r == 1:
        return text[:rng.randrange(len(text) + 1)].encode(), "truncated json"
    if r == 2:
        return text.replace('"', "", 1).encode(), "broken json quote"
    if r == 3:
        return ('{"scene": {' + " " * 1000000 + '"value": "gas"}}').encode(), "json long blank"
    if r == 4:
        return ('{"scene": "' + "g" * 1000000 + '"}').encode(), "json long scene"
    if r == 5:
        return text.replace(": \"", ": 1e999, \"x\": \"", 2).encode(), "json hostile value"
    if r == 6:
        return ('{"scene": "%s", "scene": "%s"}' % (rng.choice(list(SHRINK)),
                                                    rng.choice(list(SHRINK)))).encode(), \
            "json duplicate key"
    return text.encode(), "json"


def specimen_text(rng):
    """A small specimen file in the format of dem::save_specimen (72 balls on a grid in a
    0.03 x 0.06 m box), mutated: the geometry reader behind `Specimen/load from`."""
    lines = ["# cairn specimen", "# box 0 0 0.03 0.06", "id,x,y,radius,mass,inertia"]
    r, i = 0.0025, 0
    for row in range(12):
        for col in range(6):
            m = 2630 * 3.141592653589793 * r * r
            lines.append("%d,%.17g,%.17g,%.17g,%.17g,%.17g" % (
                i, 0.0025 + 0.005 * col, 0.0025 + 0.005 * row, r, m, 0.5 * m * r * r))
            i += 1
    what = []
    for _ in range(rng.choice([1, 1, 2])):
        if len(lines) < 4:
            break
        k = rng.randrange(3, len(lines))
        fields = lines[k].split(",")
        c = rng.randrange(11)
        if c == 0:
            fields[rng.randrange(1, 6)] = rng.choice(["nan", "inf", "-inf", "1e308", "-1",
                                                      "0", "1e-320", "x", ""])
            what.append("specimen hostile field")
        elif c == 1:
            fields[0] = rng.choice(["0", "-1", "9223372036854775807", "99999999999999999999"])
            what.append("specimen odd id")
        elif c == 2:
            fields = fields[:rng.randrange(6)]
            what.append("specimen missing fields")
        elif c == 3:
            lines[1] = "# box " + rng.choice(["0 0 0 0", "1 1 0 0", "nan 0 1 1", "0 0 inf 1",
                                              "0 0", "", "0 0 1e308 1e308", "-1e308 0 1e308 1"])
            what.append("specimen odd box")
        elif c == 4:
            fields[1], fields[2] = "5", "5"
            what.append("specimen ball outside the box")
        elif c == 5:
            lines = lines[:3]
            what.append("specimen without balls")
        elif c == 6:
            lines.append(lines[k])
            what.append("specimen duplicate ball")
        elif c == 7:
            fields[3] = "0.05"
            what.append("specimen huge ball")
        elif c == 8:
            lines.insert(k, "".join(chr(rng.randrange(1, 256)) for _ in range(40)))
            what.append("specimen binary line")
        elif c == 9:
            del lines[1]
            what.append("specimen without box")
        else:
            lines = ["x" * 100000]
            what.append("specimen long line")
        if lines and len(lines) > k and c in (0, 1, 2, 4, 7):
            lines[k] = ",".join(fields)
    return "\n".join(lines) + "\n", what


def make_mutant(rng, path):
    with open(path, "rb") as f:
        data = f.read()
    text = data.decode("utf-8", "replace")
    lines = text.split("\n")
    paths = set_paths(lines)
    what = []
    r = rng.random()
    if r < 0.07:
        data, w = json_mutant(rng, lines)
        return data, [], [w], True
    if r < 0.2:
        data, w = mutate_bytes(rng, data)
        what.append(w)
    else:
        for _ in range(rng.choice([1, 1, 1, 2, 3])):
            what.append(rng.choice(MUTATORS)(rng, lines))
        data = "\n".join(lines).encode("utf-8", "surrogateescape")
    sets = []
    if scene_of(text) == "lab" and rng.random() < 0.5:
        spec, w = specimen_text(rng)
        sets.append("Specimen/load from=" + SPECIMEN_MARK + spec)
        what += w
    if rng.random() < 0.3:
        sets = mutate_sets(rng, paths)
        what.append("--set " + " ".join(shlex.quote(s[:60]) for s in sets))
    return data, sets, what, False


# ------------------------------------------------------------------ running and classifying
def classify(returncode, stdout, stderr, timed_out, max_line):
    # Lines end at '\n' only (str.splitlines would also split at \v, \f, \x1c...).
    lines = [l for l in stderr.split("\n") if l.strip()]
    if timed_out:
        return "slow" if "cairn: scene" in stdout else "hang"
    if any(s in stderr for s in ("AddressSanitizer", "LeakSanitizer", "runtime error:",
                                 "UndefinedBehaviorSanitizer")):
        return "sanitizer"
    if returncode < 0 or returncode >= 128:
        return "crash"
    if returncode == 0:
        return "ok" if len(lines) <= 1 else "garbage"
    if returncode in (1, 2):
        if len(lines) != 1 or not lines[0].startswith("cairn: error: "):
            return "garbage"
        if len(lines[0]) > max_line:
            return "long message"
        return "rejected" if returncode == 2 else "run error"
    return "bad exit"


def plausible_size(value):
    """A finite positive number: a value that would make the run big, so it is shrunk."""
    try:
        x = float(value)
    except ValueError:
        return False
    return x > 0 and x < float("inf")


def shrink_sets(scene, text, case, sets):
    """The --set list of a run: the shrinking overrides, except where the mutant sets a
    shrinking parameter to a value that must be rejected (non-numbers, <= 0, inf, nan), so
    that the scene's checks of those parameters are fuzzed too; mutated --set arguments come
    after the shrinking ones unless they set a shrinking parameter to a plausible size."""
    original = dict(set_paths(open(case, encoding="utf-8").read().split("\n")))
    mutated = dict(set_paths(text.split("\n")))
    shrink = []
    for s in SHRINK.get(scene, []):
        path = s.split("=", 1)[0]
        if path in mutated and mutated[path] != original.get(path) and \
                not plausible_size(mutated[path]):
            continue
        shrink.append(s)
    shrink_paths = {s.split("=", 1)[0] for s in shrink}
    before = [s for s in sets if s.split("=", 1)[0] in shrink_paths and "=" in s and
              plausible_size(s.split("=", 1)[1])]
    after = [s for s in sets if s not in before]
    return before + shrink + after


def run_one(cairn, np, timeout, workdir, index, case, data, sets, max_line, env, as_json):
    case_dir = os.path.join(workdir, "m%05d" % index)
    os.makedirs(case_dir)
    name = os.path.basename(case)
    if as_json:
        name = os.path.splitext(name)[0] + ".json"
    mutant = os.path.join(case_dir, name)
    with open(mutant, "wb") as f:
        f.write(data)
    text = data.decode("utf-8", "replace")
    scene = scene_of(text) or scene_of(open(case).read())
    args = [cairn, mutant]
    for s in shrink_sets(scene, text, case, sets):
        if SPECIMEN_MARK in s:
            spec = os.path.join(case_dir, "specimen.csv")
            with open(spec, "w", encoding="latin-1") as f:
                f.write(s.split(SPECIMEN_MARK, 1)[1])
            s = s.split(SPECIMEN_MARK, 1)[0] + spec
        args += ["--set", s]
    args += ["--output", os.path.join(case_dir, "out")]
    if np > 1:
        # -q: without mpirun's own banner about a nonzero exit code
        args = ["mpirun", "-q", "-np", str(np), "--oversubscribe"] + args
    t0 = time.monotonic()
    timed_out = False
    # Each run its own TMPDIR: OpenMPI singletons started at the same moment share a session
    # folder under /tmp and one run's cleanup broke the other's MPI_Init.
    env = dict(env, TMPDIR=case_dir)
    p = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env,
                         cwd=case_dir, start_new_session=True)
    try:
        out, err = p.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        timed_out = True
        os.killpg(p.pid, 9)
        out, err = p.communicate()
    dt = time.monotonic() - t0
    out = out.decode("utf-8", "replace")
    err = err.decode("utf-8", "replace")
    verdict = classify(p.returncode, out, err, timed_out, max_line)
    return verdict, p.returncode, dt, err, args, mutant, case_dir


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--cairn", required=True, help="the cairn executable")
    ap.add_argument("--source", default=SOURCE, help="source tree (for cases/**/*.prm)")
    ap.add_argument("--count", type=int, default=60, help="number of mutants (default 60)")
    ap.add_argument("--minutes", type=float, default=0,
                    help="long form: run mutants until this many minutes have passed")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--timeout", type=float, default=20, help="seconds per run (default 20)")
    ap.add_argument("--jobs", type=int, default=1, help="runs in parallel")
    ap.add_argument("--np", type=int, default=1, help="MPI ranks per run (1: no mpirun)")
    ap.add_argument("--max-line", type=int, default=2000,
                    help="longest acceptable error line (characters)")
    ap.add_argument("--keep", default="", help="folder for the findings")
    ap.add_argument("--all-cases", action="store_true",
                    help="also the case files of scenes without shrinking overrides")
    ap.add_argument("--verbose", action="store_true", help="one line per mutant")
    a = ap.parse_args()

    cairn = os.path.abspath(a.cairn)
    cases = []
    for c in case_files(a.source):
        scene = scene_of(open(c, encoding="utf-8", errors="replace").read())
        if scene in SHRINK or a.all_cases:
            cases.append(c)
        else:
            print("fuzz_prm: skipping %s: scene %s has no shrinking overrides (add them to "
                  "SHRINK in %s, or pass --all-cases)" % (os.path.relpath(c, a.source), scene,
                                                         os.path.relpath(__file__, a.source)))
    if not cases:
        print("fuzz_prm: no cases/**/*.prm under " + a.source)
        return 1
    env = dict(os.environ)
    env.update({"OMPI_ALLOW_RUN_AS_ROOT": "1", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM": "1",
                "OMPI_MCA_rmaps_base_oversubscribe": "1"})
    if a.np == 1:
        env["OMPI_MCA_ess_singleton_isolated"] = "1"  # no orted per run: faster start
    keep = a.keep or tempfile.mkdtemp(prefix="cairn-fuzz-findings-")
    workdir = tempfile.mkdtemp(prefix="cairn-fuzz-")
    rng = random.Random(a.seed)
    deadline = time.monotonic() + 60 * a.minutes if a.minutes > 0 else None
    counts, findings = {}, []
    t_start = time.monotonic()

    def jobs():
        i = 0
        while (deadline is None and i < a.count) or (deadline and time.monotonic() < deadline):
            case = rng.choice(cases)
            data, sets, what, as_json = make_mutant(rng, case)
            yield i, case, data, sets, what, as_json
            i += 1

    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as pool:
        pending = {}
        gen = jobs()
        exhausted = False
        while True:
            while not exhausted and len(pending) < 2 * a.jobs:
                try:
                    i, case, data, sets, what, as_json = next(gen)
                except StopIteration:
                    exhausted = True
                    break
                f = pool.submit(run_one, cairn, a.np, a.timeout, workdir, i, case, data, sets,
                                a.max_line, env, as_json)
                pending[f] = (i, case, what)
            if not pending:
                break
            done, _ = concurrent.futures.wait(pending, return_when=concurrent.futures.FIRST_COMPLETED)
            for f in done:
                i, case, what = pending.pop(f)
                verdict, code, dt, err, args, mutant, case_dir = f.result()
                counts[verdict] = counts.get(verdict, 0) + 1
                rel = os.path.relpath(case, a.source)
                first = (err.strip().splitlines() or [""])[0][:160]
                if a.verbose:
                    print("%5d %-12s exit %4s %5.1fs %s [%s] %s" % (
                        i, verdict, code, dt, rel, "; ".join(what)[:80], first), flush=True)
                if verdict not in ("ok", "rejected", "run error"):
                    dest = os.path.join(keep, "finding-%05d" % i)
                    shutil.copytree(case_dir, dest, ignore=shutil.ignore_patterns("out"))
                    cmd = " ".join(shlex.quote(x) for x in args).replace(case_dir, dest)
                    with open(os.path.join(dest, "repro.sh"), "w") as r:
                        r.write("#!/bin/sh\n# %s: %s from %s (%s)\n%s\n" % (
                            verdict, code, rel, "; ".join(what), cmd))
                    with open(os.path.join(dest, "stderr.txt"), "w") as r:
                        r.write(err)
                    findings.append((i, verdict, code, rel, what, err, dest))
                    print("FINDING %d: %s (exit %s, %.1f s) %s [%s]\n  stderr: %s\n  repro: %s" % (
                        i, verdict, code, dt, rel, "; ".join(what)[:200],
                        " | ".join(err.strip().splitlines()[:6])[:600],
                        os.path.join(dest, "repro.sh")), flush=True)
                shutil.rmtree(case_dir, ignore_errors=True)
    shutil.rmtree(workdir, ignore_errors=True)
    total = sum(counts.values())
    print("fuzz_prm: %d mutants (seed %d, %d case files) in %.1f s: %s; %d findings%s" % (
        total, a.seed, len(cases), time.monotonic() - t_start,
        ", ".join("%s %d" % kv for kv in sorted(counts.items())), len(findings),
        (" in " + keep) if findings else ""))
    if not findings and not a.keep:
        shutil.rmtree(keep, ignore_errors=True)
    return 1 if findings else 0


if __name__ == "__main__":
    sys.exit(main())
