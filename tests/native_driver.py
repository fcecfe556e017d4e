"""Helpers for the native-library tests: run OpenSCAD headless and read what it echoes.

OpenSCAD 2021.01 prints numbers with 6 significant digits, so a driver echoes
the *difference* between the library's value and the expected one (embedded
in the driver with full precision), never the value itself.
"""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path
from typing import Any

import pytest

from fourarc.emit.customizer import scad_literal

ROOT = Path(__file__).resolve().parent.parent
LIBRARY = ROOT / "scad" / "fourarc.scad"
ENTRY = ROOT / "scad" / "harmonic_drive.scad"
PRESETS = ROOT / "scad" / "harmonic_drive.json"
VECTORS = ROOT / "tests" / "vectors" / "native.json"
TAG = "FA|"


def openscad() -> str:
    exe = os.environ.get("FOURARC_OPENSCAD") or shutil.which("openscad")
    if not exe:
        pytest.skip("OpenSCAD is not installed")
    return exe


def lit(value: Any) -> str:
    """An OpenSCAD literal of a number, text, None or nested list (full precision)."""
    return scad_literal(value)


def run(args: list[str], timeout: float = 120.0) -> subprocess.CompletedProcess:
    return subprocess.run([openscad(), *args], capture_output=True, text=True, timeout=timeout)


def echo_driver(body: str, tmp: Path, name: str = "driver") -> dict[str, str]:
    """Run ``use <fourarc.scad>`` + ``body`` and return {key: text} of every ``FA|key|text`` echo."""
    scad = tmp / f"{name}.scad"
    scad.write_text(f"use <{LIBRARY}>\n{body}\n", encoding="utf-8")
    out = tmp / f"{name}.echo"
    proc = run(["-o", str(out.resolve()), str(scad.resolve())], timeout=300)
    text = out.read_text(encoding="utf-8") if out.exists() else ""
    problems = [ln for ln in (proc.stderr + text).splitlines() if "WARNING" in ln or "ERROR" in ln]
    assert proc.returncode == 0 and not problems, f"driver failed: {problems[:5] or proc.stderr[-2000:]}"
    found: dict[str, str] = {}
    for line in text.splitlines():
        if line.startswith("ECHO: \"" + TAG):
            key, _, value = line[len("ECHO: \"" + TAG):].rstrip('"').rpartition("|")
            found[key] = value
    return found


def number(text: str) -> float:
    """An echoed number (OpenSCAD prints inf/nan/undef as words)."""
    return float(text) if text not in ("undef", "") else float("nan")

#: OpenSCAD 2021.01 writes DXF coordinates with 6 significant digits: about 1e-4 mm at 50 mm.
DXF_TOLERANCE_MM = 1e-3


def dxf_segments(text: str) -> list[tuple[tuple[float, float], tuple[float, float]]]:
    """Line segments of a DXF's ENTITIES: LINEs (OpenSCAD 2021.01) or closed LWPOLYLINEs (2025)."""
    body = text[text.index("ENTITIES"):]
    pairs = [(code.strip(), value.strip()) for code, value in zip(body.splitlines()[1::2], body.splitlines()[2::2])]
    segments, entity, points, xs = [], None, [], None
    for code, value in pairs + [("0", "EOF")]:
        if code == "0":
            if entity == "LWPOLYLINE" and len(points) > 1:
                segments += list(zip(points, points[1:] + points[:1]))
            entity, points = value, []
        elif code in ("10", "11"):
            xs = float(value)
        elif code in ("20", "21"):
            points.append((xs, float(value)))
            if entity == "LINE" and len(points) == 2:
                segments.append((points[0], points[1]))
    return segments


def native_stl(out: Path, part: str, preset: str | None = None, values: dict | None = None,
               timeout: float = 300.0) -> Path:
    """``part`` of the entry file rendered to binary STL, from a preset (-p/-P) or from -D values."""
    source = ["-p", str(PRESETS), "-P", preset] if preset else \
        [arg for k, v in (values or {}).items() for arg in ("-D", f"{k}={lit(v)}")]
    proc = run(["--hardwarnings", "-q", "--export-format", "binstl", *source, "-D", f'part="{part}"',
                "-o", str(out.resolve()), str(ENTRY)], timeout=timeout)
    assert proc.returncode == 0, f"{preset or 'values'}/{part}: {proc.stderr[-800:]}"
    return out


def python_and_native(tmp: Path, cases, parts, timeout: float = 300.0) -> dict:
    """{(case name, part): (Python-emitted mesh, native mesh)} of each (name, example, overrides,
    from its preset) case: the emitted file rendered, and the entry file from the preset or -D values."""
    from concurrent.futures import ThreadPoolExecutor

    import trimesh

    from fourarc.build import generate_files
    from fourarc.files import write_files
    from fourarc.geometry.design import Design
    from fourarc.params.config import resolve
    from fourarc.render import export

    jobs = []
    for name, config, overrides, from_preset in cases:
        inputs = resolve(config, overrides)
        folder = tmp / name
        files = generate_files(Design(inputs), name)
        write_files(folder, {f"{p}.scad": files[f"{p}.scad"] for p in parts})
        values = {k: v for k, v in inputs.as_dict().items() if v is not None}
        jobs += [(name, part, folder, config.stem if from_preset else None, values) for part in parts]

    def render(job):
        name, part, folder, preset, values = job
        python = export(folder / f"{part}.scad", folder / f"{part}.stl").path
        native = native_stl(folder / f"native_{part}.stl", part, preset, values, timeout)
        return (name, part), (trimesh.load(python), trimesh.load(native))

    with ThreadPoolExecutor(max_workers=2) as pool:
        return dict(pool.map(render, jobs))


def assert_parts_agree(meshes: dict, part: str, tolerance: float, bounds_mm: float = 0.05) -> None:
    """Every case's ``part`` in ``meshes`` ({(case, part): (Python mesh, native mesh)}): the native mesh
    one closed body, its bounding box within ``bounds_mm`` of the Python one's and its volume within
    ``tolerance`` relative; prints the volumes (pytest -s) and names every case over the tolerance."""
    lines, bad = [], []
    for (name, p), (python, native) in sorted(meshes.items()):
        if p != part:
            continue
        rel = (native.volume - python.volume) / python.volume
        lines.append(f"{name}: python {python.volume:.3f} native {native.volume:.3f} mm3 ({rel:+.1e})")
        assert native.is_watertight and native.body_count == 1, f"{name}/{part}: not one closed body"
        assert abs(native.bounds - python.bounds).max() < bounds_mm, f"{name}/{part}: bounds differ"
        if abs(rel) > tolerance:
            bad.append(lines[-1])
    print(f"\n{part}: " + "; ".join(lines))
    assert lines and not bad, "\n".join(bad)
