"""`fourarc scad render` fails (exit 1, naming the part) when OpenSCAD prints an ERROR line but
exits 0, as 2021.01 does when a CGAL union meets an unclosed mesh and drops it."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

FAKE = """#!/bin/sh
# stands in for OpenSCAD 2021.01 dropping an unclosed polyhedron: a file, an ERROR line, exit 0
for a in "$@"; do [ "$prev" = "-o" ] && printf 'solid x\\nendsolid x\\n' > "$a"; prev="$a"; done
echo "ERROR: The given mesh is not closed! Unable to convert to CGAL_Nef_Polyhedron." >&2
echo "Rendering finished." >&2
exit 0
"""


def test_render_fails_on_an_openscad_error_line(tmp_path: Path):
    fake = tmp_path / "openscad"
    fake.write_text(FAKE, encoding="utf-8")
    fake.chmod(0o755)
    out = tmp_path / "all.stl"
    proc = subprocess.run([str(Path(sys.executable).with_name("fourarc")), "scad", "render", "--preset", "robot_joint_40",
                           "--part", "all", "-o", str(out)], capture_output=True, text=True, timeout=120,
                          env={"FOURARC_OPENSCAD": str(fake), "PATH": "/usr/bin:/bin"})
    assert proc.returncode == 1, proc.stderr
    line = proc.stderr.strip().splitlines()[-1]
    assert "robot_joint_40/all" in line and "ERROR: The given mesh is not closed!" in line, line
    assert not out.exists()
