"""Refresh tests/golden/: volume, surface area and bounding box of every part of every
example, measured on the STLs that headless OpenSCAD renders (`make golden`).

Run it only on purpose, after a change that is meant to move the geometry; the
golden test then guards every later change.
"""

from __future__ import annotations

import json
import sys
import tempfile
from pathlib import Path

import trimesh

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tests"))

from fourarc.build import generate_files  # noqa: E402
from fourarc.geometry.design import Design  # noqa: E402
from fourarc.params.config import resolve  # noqa: E402
from fourarc.parts.drive import PART_NAMES  # noqa: E402
from fourarc.render import export  # noqa: E402


def measure_example(path: Path) -> dict:
    design = Design(resolve(path))
    out = {}
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        for name, text in generate_files(design, path.stem).items():
            (tmp / name).write_text(text)
        for part in PART_NAMES:
            mesh = trimesh.load(export(tmp / f"{part}.scad", tmp / f"{part}.stl").path, force="mesh")
            out[part] = {"volume": round(float(mesh.volume), 4), "area": round(float(mesh.area), 4),
                         "bbox": [[round(float(v), 5) for v in row] for row in mesh.bounds]}
    return out


def main() -> int:
    folder = ROOT / "tests" / "golden"
    folder.mkdir(exist_ok=True)
    for path in sorted((ROOT / "examples").glob("*.toml")):
        data = measure_example(path)
        (folder / f"{path.stem}.json").write_text(json.dumps(data, indent=2, sort_keys=True) + "\n")
        print(f"tests/golden/{path.stem}.json: {len(data)} parts")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
