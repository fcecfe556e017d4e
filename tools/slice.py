"""Slice every part of a design with PrusaSlicer and the shipped profiles; print estimate vs slicer.

    tools/slice.py [--config FILE] [--build-dir DIR]    (`make slice DESIGN=...`)
    tools/slice.py --fit examples/*.toml                 fit fourarc.parts.printing.RATES to the slicer

Reads the STLs and <part>.ini profiles `fourarc print` wrote in DIR/stl/<design>/ (run it first;
`make slice` does), slices each with `prusa-slicer --load <part>.ini`, and prints hours and grams of
the estimate (`fourarc bom`) beside PrusaSlicer's own figures, with the relative differences.
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from fourarc.params.config import design_name, resolve
from fourarc.geometry.design import Design
from fourarc.parts import drive, printing
from fourarc.slicer import Sliced, slice_part

ROOT = Path(__file__).resolve().parent.parent


@dataclass(frozen=True)
class Row:
    design: str
    part: str
    solid: printing.Solid
    settings: printing.PrintSettings
    density: float
    sliced: Sliced


def design_rows(config: Path | None, build_dir: Path) -> list[Row]:
    """Slice every part of one design (its STLs and profiles must be in build_dir/stl/<name>/)."""
    params = resolve(str(config) if config else None, {})
    name = design_name(str(config) if config else None, {})
    folder = build_dir / "stl" / name
    design = Design(params)
    params = design.params
    _, parts = drive.build_parts(design)
    rows = []
    for part in parts:
        stl, ini = folder / f"{part.name}.stl", folder / f"{part.name}.ini"
        if not stl.is_file() or not ini.is_file():
            raise SystemExit(f"slice: {stl} or {ini} missing; run `fourarc print` first (`make slice` does)")
        material = printing.part_material(part.name, params.material)
        rows.append(Row(name, part.name, printing.solid_of_part(part, params.fn), printing.SETTINGS[part.name],
                        printing.DENSITY[material], slice_part(stl, ini)))
        print(f"  sliced {name}/{part.name}", file=sys.stderr, flush=True)
    return rows


def table(rows: list[Row], rates: printing.Rates = printing.RATES) -> tuple[str, float, float]:
    """Text table of estimate vs slicer; the worst relative time and mass differences."""
    lines = [f"{'part':<30} {'estimate':>16} {'PrusaSlicer':>16} {'time':>7} {'mass':>7}"]
    worst_t = worst_g = 0.0
    tot = np.zeros(4)
    for r in rows:
        e = printing.print_estimate(r.solid, r.settings, r.density, rates)
        dt, dg = e.hours / r.sliced.hours - 1.0, e.grams / r.sliced.grams - 1.0
        worst_t, worst_g = max(worst_t, abs(dt)), max(worst_g, abs(dg))
        tot += (e.hours, e.grams, r.sliced.hours, r.sliced.grams)
        lines.append(f"{r.design + '/' + r.part:<30} {e.hours:6.2f} h {e.grams:5.0f} g {r.sliced.hours:6.2f} h "
                     f"{r.sliced.grams:5.0f} g {100 * dt:+6.1f}% {100 * dg:+6.1f}%")
    lines.append(f"{'total':<30} {tot[0]:6.2f} h {tot[1]:5.0f} g {tot[2]:6.2f} h {tot[3]:5.0f} g "
                 f"{100 * (tot[0] / tot[2] - 1):+6.1f}% {100 * (tot[1] / tot[3] - 1):+6.1f}%")
    return "\n".join(lines), worst_t, worst_g


def fit(rows: list[Row]) -> printing.Rates:
    """Least squares in relative error: 1/speeds, seconds per layer and per radian of turning from
    the times (non-negative), the sparse factor from the masses (walls and solid layers taken as
    the model computes them)."""
    from scipy.optimize import nnls

    unit = printing.Rates(1.0, 1.0, 1.0, 0.0, 0.0, 1.0)
    a, ga, gb = [], [], []
    for r in rows:
        e = printing.print_estimate(r.solid, r.settings, r.density, unit, printing.Machine(max_flow=1e9))
        line = printing.line_area(r.settings)
        a.append(np.array([*(1e3 * v / line for v in e.by_speed()), e.layers, e.turns]) / (r.sliced.hours * 3600.0))
        if e.sparse_cm3 > 0:
            ga.append(r.density * e.sparse_cm3 / r.sliced.grams)
            gb.append((r.sliced.grams - r.density * (e.walls_cm3 + e.solid_cm3)) / r.sliced.grams)
    x, _ = nnls(np.array(a), np.ones(len(a)))
    k = float(np.dot(ga, gb) / np.dot(ga, ga))
    speeds = [round(1.0 / float(v), 1) if v > 0 else float("inf") for v in x[:3]]
    return printing.Rates(*speeds, round(float(x[3]), 2), round(float(x[4]), 4), round(k, 3))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", type=Path, action="append", default=[], help="design TOML (repeatable)")
    ap.add_argument("--build-dir", type=Path, default=ROOT / "build")
    ap.add_argument("--fit", nargs="*", type=Path, metavar="TOML", help="fit RATES to these designs' parts")
    args = ap.parse_args(argv)
    configs = args.fit if args.fit is not None else (args.config or [None])
    rows = [row for c in (configs or [None]) for row in design_rows(c, args.build_dir)]
    text, worst_t, worst_g = table(rows)
    print(text)
    print(f"worst part: time {100 * worst_t:.1f} %, mass {100 * worst_g:.1f} %")
    if args.fit is not None:
        rates = fit(rows)
        print(f"\nfitted: {rates}")
        text, worst_t, worst_g = table(rows, rates)
        print(text)
        print(f"worst part with the fit: time {100 * worst_t:.1f} %, mass {100 * worst_g:.1f} %")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
