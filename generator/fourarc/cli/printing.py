"""`fourarc print`: build the design and render every printable part to STL (or 3MF)."""

from __future__ import annotations

import argparse
from pathlib import Path

from . import EnvironmentFault, add_design_options
from .build import add_strict_option, write_design


def register(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser("print", help="render every printable part with headless OpenSCAD")
    add_design_options(parser)
    parser.add_argument("--format", choices=("stl", "3mf"), default="stl")
    parser.add_argument("--build-dir", default="build", metavar="DIR",
                        help="scad files go to DIR/scad/<design>, meshes to DIR/<format>/<design>")
    add_strict_option(parser)
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from ..parts.drive import PART_NAMES
    from ..render import RenderError, export, openscad_command

    root = Path(args.build_dir)
    try:
        openscad_command()
    except RenderError as err:
        raise EnvironmentFault(str(err)) from None
    from ..params.config import design_name

    scad_dir = root / "scad" / design_name(args.config)
    name, _ = write_design(args, scad_dir)
    out_dir = root / args.format / name
    total_size, total_time = 0, 0.0
    for k, part in enumerate(PART_NAMES, 1):
        print(f"[{k}/{len(PART_NAMES)}] {name}/{part} ...", end=" ", flush=True)
        try:
            res = export(scad_dir / f"{part}.scad", out_dir / f"{part}.{args.format}", args.format)
        except RenderError as err:
            print("failed")
            raise EnvironmentFault(f"part {part}: {err}") from None
        total_size += res.size
        total_time += res.seconds
        print(f"{res.seconds:.2f} s, {res.size / 1024:.0f} KiB -> {res.path}")
    print(f"{name}: {len(PART_NAMES)} parts, {total_size / 1024:.0f} KiB in {out_dir} "
          f"(OpenSCAD {total_time:.2f} s)")
    return 0
