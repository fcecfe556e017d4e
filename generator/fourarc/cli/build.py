"""`fourarc build`: write one self-contained .scad file per part, the assembly and design.json."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable
from pathlib import Path

from . import EnvironmentFault, add_design_options, inputs_from


def register(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser("build", help="write the parts as self-contained OpenSCAD files")
    add_design_options(parser)
    parser.add_argument("--out", required=True, metavar="DIR", help="output folder (created if needed)")
    add_strict_option(parser)
    parser.set_defaults(run=run)


def add_strict_option(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--strict", action="store_true",
                        help="fail (exit 2, nothing written) when the simulated teeth interfere")


def write_design(args: argparse.Namespace, out: Path | Callable[[str], Path]) -> tuple[str, list[Path]]:
    """Validate, generate and write to ``out`` (or ``out(design name)``); nothing is written
    unless the design builds."""
    from ..build import generate_files
    from ..files import write_files
    from ..geometry.design import Design

    from ..sim import check_mesh

    inputs, name = inputs_from(args)
    design = Design(inputs)
    files = generate_files(design, name)  # raises ParamError before any write
    check = check_mesh(design)  # the engagement simulation's design check (section 4)
    if getattr(args, "strict", False):
        check.require_no_interference()
    for warning in [*design.warnings(), *check.warnings, *_torque_warning(design)]:
        print(f"warning: {warning}", file=sys.stderr)
    if callable(out):
        out = out(name)
    try:
        return name, write_files(out, files)
    except OSError as err:
        raise EnvironmentFault(f"cannot write to {out}: {err.strerror or err}") from None


def _torque_warning(design) -> list[str]:  # noqa: ANN001
    """`target_torque` against the `fourarc rate --fast` rated torque (only when a target is set)."""
    target = design.inputs["target_torque"]
    if target is None:
        return []
    from ..rating.model import rate

    r = rate(design, fast=True, convergence=False)
    if r["rated_torque_Nm"] is not None and r["rated_torque_Nm"] < target:
        return [f"target_torque: rated torque {r['rated_torque_Nm']:.3f} N m (limited by {r['limited_by']}, "
                f"`fourarc rate --fast`) is below the target {target:g} N m"]
    return []


def run(args: argparse.Namespace) -> int:
    name, written = write_design(args, Path(args.out))
    for path in written:
        print(f"wrote {path}")
    print(f"{name}: {len(written)} files in {args.out}", file=sys.stderr)
    return 0
