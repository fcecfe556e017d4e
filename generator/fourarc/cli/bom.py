"""`fourarc bom`: parts to print (with mass) and parts to buy (screws from the stack-up)."""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys

from . import add_design_options, part_design


def register(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser("bom", help="bill of materials: printed parts, bearings, screws, motor")
    add_design_options(parser)
    parser.add_argument("--json", action="store_true", help="one JSON object on stdout")
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from ..parts.bom import bill_of_materials

    design, name = part_design(args)
    bom = bill_of_materials(design)
    if args.json:
        obj = {"design": name,
               "printed": [dataclasses.asdict(p) for p in bom.printed],
               "screws": [dict(dataclasses.asdict(s), engagement=s.engagement) for s in bom.screws],
               "bought": [dataclasses.asdict(b) for b in bom.bought],
               "print_estimate": print_estimate_json(bom.print_estimate)}
        sys.stdout.write(json.dumps(obj, indent=2) + "\n")
        return 0
    lines = [f"bill of materials: {name}", "", "print (solid mass; infill makes it lighter):"]
    lines += [f"  {p.name:<16} {p.material:<6} {p.volume_cm3:8.1f} cm3 {p.mass_g:8.1f} g" for p in bom.printed]
    lines += ["", "screws (length from the stack-up; thread engagement in brackets):"]
    lines += [f"  {s.count:>2} x {s.designation:<34} {s.role:<14} through {' + '.join(s.through):<32} "
              f"into {s.into} ({s.engagement:g} mm)" for s in bom.screws]
    lines += ["", "print estimate (shipped PrusaSlicer settings, `fourarc print` writes <part>.ini):"]
    lines += [f"  {e.name:<16} {e.settings.layer_height:4.2f} mm {e.settings.perimeters} walls "
              f"{100 * e.settings.infill:3.0f} % {e.settings.pattern:<11} {e.estimate.hours:6.1f} h "
              f"{e.estimate.grams:6.0f} g" for e in bom.print_estimate]
    hours, grams = _totals(bom.print_estimate)
    lines += [f"  {'total':<46} {hours:6.1f} h {grams:6.0f} g"]
    lines += ["", "buy:"]
    lines += [f"  {b.count:>2} x {b.item}" + (f"  - {b.note}" if b.note else "") for b in bom.bought]
    sys.stdout.write("\n".join(lines) + "\n")
    return 0


def _totals(estimates) -> tuple[float, float]:  # noqa: ANN001 - tuple[PartEstimate, ...]
    return sum(e.estimate.hours for e in estimates), sum(e.estimate.grams for e in estimates)


def print_estimate_json(estimates) -> dict:  # noqa: ANN001 - tuple[PartEstimate, ...]
    """``print_estimate`` of `bom --json`: per part hours, grams, layers and settings, and the total."""
    from ..parts.printing import MACHINE, RATES

    hours, grams = _totals(estimates)
    return {"settings": "fourarc.parts.printing.SETTINGS (PrusaSlicer 2.5 profiles written by `fourarc print`)",
            "machine": dataclasses.asdict(MACHINE), "rates": dataclasses.asdict(RATES),
            "parts": {e.name: {"hours": round(e.estimate.hours, 3), "grams": round(e.estimate.grams, 1),
                               "material": e.material, "layers": e.estimate.layers,
                               "settings": dataclasses.asdict(e.settings)} for e in estimates},
            "total": {"hours": round(hours, 3), "grams": round(grams, 1)}}
