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
