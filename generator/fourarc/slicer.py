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


def slice_part(mesh: Path, ini: Path | None = None, timeout: float = 600.0) -> Sliced:
    """Slice an STL or 3MF with ``ini`` (PrusaSlicer's .ini; None: the 3MF's own settings)."""
    exe = slicer_command()
    with tempfile.TemporaryDirectory(prefix="fourarc-slice-") as tmp:
        out = Path(tmp) / f"{mesh.stem}.gcode"
        cmd = [exe, "--export-gcode", *(["--load", str(ini)] if ini else []), str(mesh), "-o", str(out)]
        try:
            proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
        except subprocess.TimeoutExpired:
            raise SlicerError(f"{mesh.stem}: PrusaSlicer took longer than {timeout:.0f} s") from None
        if proc.returncode != 0 or not out.is_file():
            last = [ln for ln in (proc.stderr + proc.stdout).splitlines() if ln.strip() and "[trace]" not in ln]
            raise SlicerError(f"{mesh.stem}: PrusaSlicer failed (exit {proc.returncode}): "
                              f"{(last[-1] if last else 'no message')[:300]}")
        return parse_gcode(out.read_text(encoding="utf-8", errors="replace"))
