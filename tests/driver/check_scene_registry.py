"""The scenes `cairn --list-scenes` lists are exactly those registered in the source: every
`SceneRegistration ...("NAME"` in cases/scenes/*.cc. A scene file whose registration object
the linker dropped (a static library keeps only referenced objects) would be missing."""
import pathlib
import re
import subprocess
import sys

cairn, scenes_dir = sys.argv[1], pathlib.Path(sys.argv[2])
in_source = set()
for f in sorted(scenes_dir.glob("*.cc")):
    in_source |= set(re.findall(r'SceneRegistration\s+\w+\(\s*"(\w+)"', f.read_text()))
listed = {line.split("\t")[0] for line in
          subprocess.run([cairn, "--list-scenes"], check=True, capture_output=True,
                         text=True).stdout.splitlines() if line}
if listed != in_source or not listed:
    print("registered in the source but not listed:", sorted(in_source - listed))
    print("listed but not found in the source:", sorted(listed - in_source))
    sys.exit(1)
print(len(listed), "scenes registered and listed")
