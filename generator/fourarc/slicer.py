"""Running PrusaSlicer headless on one part: its G-code's own print time and filament mass.

Used by `make slice` (tools/slice.py) and the test that holds :func:`fourarc.parts.printing.print_estimate`
to the slicer. Needs ``prusa-slicer`` (Debian package, 2.5) on PATH or in $FOURARC_PRUSA_SLICER.
"""

from __future__ import annotations

import re
import subprocess
import tempfile
from dataclasses import dataclass
from pathlib import Path

from .files import executable

INSTALL_HINT = "install it with: apt-get install prusa-slicer (Debian; `make slice` does)"


class SlicerError(Exception):
    """PrusaSlicer is missing or failed; the message names the part."""


@dataclass(frozen=True)
class Sliced:
    """What PrusaSlicer's G-code says: print time in hours (normal mode) and filament in grams."""

    hours: float
    grams: float


def slicer_command() -> str:
    exe = executable("FOURARC_PRUSA_SLICER", "prusa-slicer")
    if exe is None:
        raise SlicerError(f"PrusaSlicer not found; {INSTALL_HINT}")
    return exe


_TIME = re.compile(r"^; estimated printing time \(normal mode\) = (.+)$", re.M)
_GRAMS = re.compile(r"^; (?:total )?filament used \[g\] = ([0-9.]+)", re.M)


def parse_duration(text: str) -> float:
    """Hours of PrusaSlicer's ``1d 2h 3m 4s`` (any of the fields may be missing)."""
    units = {"d": 24.0, "h": 1.0, "m": 1.0 / 60.0, "s": 1.0 / 3600.0}
    fields = re.findall(r"(\d+)([dhms])", text)
    if not fields:
        raise ValueError(f"not a PrusaSlicer duration: {text!r}")
    return sum(int(n) * units[u] for n, u in fields)


def parse_gcode(text: str) -> Sliced:
    """Print time and filament of PrusaSlicer's G-code (its closing comments)."""
    t, g = _TIME.search(text), _GRAMS.search(text)
    if not t or not g:
        raise ValueError("no PrusaSlicer time or filament comments in this G-code")
    return Sliced(parse_duration(t.group(1)), float(g.group(1)))


#: PrusaSlicer's options for asking where a part needs support: automatic supports at the
#: usual 45 deg rule (the slope from horizontal below which it supports an overhang).
ASK_FOR_SUPPORT = ("--support-material", "--support-material-auto", "--support-material-threshold", "45")


def slice_part(mesh: Path, ini: Path | None = None, timeout: float = 600.0) -> Sliced:
    """Slice an STL or 3MF with ``ini`` (PrusaSlicer's .ini; None: the 3MF's own settings)."""
    return parse_gcode(slice_gcode(mesh, ini, timeout))


def slice_gcode(mesh: Path, ini: Path | None = None, timeout: float = 600.0, options: tuple[str, ...] = ()) -> str:
    """PrusaSlicer's G-code for an STL or 3MF with ``ini`` and then ``options`` (its command-line
    settings, e.g. :data:`ASK_FOR_SUPPORT`)."""
    exe = slicer_command()
    with tempfile.TemporaryDirectory(prefix="fourarc-slice-") as tmp:
        out = Path(tmp) / f"{mesh.stem}.gcode"
        cmd = [exe, "--export-gcode", *(["--load", str(ini)] if ini else []), *options, str(mesh), "-o", str(out)]
        try:
            proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
        except subprocess.TimeoutExpired:
            raise SlicerError(f"{mesh.stem}: PrusaSlicer took longer than {timeout:.0f} s") from None
        if proc.returncode != 0 or not out.is_file():
            last = [ln for ln in (proc.stderr + proc.stdout).splitlines() if ln.strip() and "[trace]" not in ln]
            raise SlicerError(f"{mesh.stem}: PrusaSlicer failed (exit {proc.returncode}): "
                              f"{(last[-1] if last else 'no message')[:300]}")
        return out.read_text(encoding="utf-8", errors="replace")



def support_islands(gcode: str, width: float = 0.45, kind: str = "Support material interface") -> list:
    """Where PrusaSlicer extrudes support, seen from above: the union of its paths of ``kind``
    (``;TYPE:`` comment; the interface is the layer under the part, so its islands are what the
    part rests on, without the support's widened foot), each ``width`` mm wide, as shapely
    polygons in the G-code's bed coordinates, largest first. Empty when the part needs none."""
    import numpy as np
    import shapely

    segments: list[tuple[float, float, float, float]] = []
    x = y = e = 0.0
    support = relative = False
    for line in gcode.splitlines():
        if line.startswith(";TYPE:"):
            support = line[6:].strip() == kind
            continue
        if line.startswith(("M82", "M83")):  # absolute or relative extrusion (PrusaSlicer writes one)
            relative = line.startswith("M83")
            continue
        if line.startswith("G92") and " E" in line:
            e = float(line.split(" E", 1)[1].split()[0])
            continue
        if not line.startswith("G1 "):
            continue
        words = {w[0]: float(w[1:]) for w in line.split(";", 1)[0].split()[1:] if w[0] in "XYE" and len(w) > 1}
        nx, ny = words.get("X", x), words.get("Y", y)
        ne = e + words.get("E", 0.0) if relative else words.get("E", e)
        if support and ne > e and (nx, ny) != (x, y):
            segments.append((x, y, nx, ny))
        x, y, e = nx, ny, ne
    if not segments:
        return []
    xy = np.asarray(segments).reshape(-1, 2, 2)
    paths = shapely.buffer(shapely.linestrings(xy), 0.5 * width, quad_segs=2)
    return sorted(shapely.get_parts(shapely.union_all(paths)), key=lambda g: -g.area)
