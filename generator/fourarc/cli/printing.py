"""`fourarc print`: build the design and render every printable part to STL (or 3MF)."""

from __future__ import annotations

import argparse
import os
import shutil
import tempfile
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
    name, written = write_design(args, lambda name: root / "scad" / name)
    scad_dir = written[0].parent
    out_dir = root / args.format / name
    out_dir.parent.mkdir(parents=True, exist_ok=True)
    # render into a staging folder and move in only when every part rendered:
    # a failure leaves the previous meshes of this design as they were
    staging = Path(tempfile.mkdtemp(prefix=f".{name}.", dir=out_dir.parent))
    try:
        total_size, total_time = 0, 0.0
        for k, part in enumerate(PART_NAMES, 1):
            print(f"[{k}/{len(PART_NAMES)}] {name}/{part} ...", end=" ", flush=True)
            try:
                res = export(scad_dir / f"{part}.scad", staging / f"{part}.{args.format}", args.format)
            except RenderError as err:
                print("failed")
                raise EnvironmentFault(f"part {part}: {err}") from None
            total_size += res.size
            total_time += res.seconds
            print(f"{res.seconds:.2f} s, {res.size / 1024:.0f} KiB")
        out_dir.mkdir(exist_ok=True)
        for part in PART_NAMES:
            os.replace(staging / f"{part}.{args.format}", out_dir / f"{part}.{args.format}")
    finally:
        shutil.rmtree(staging, ignore_errors=True)
    print(f"{name}: {len(PART_NAMES)} parts, {total_size / 1024:.0f} KiB in {out_dir} "
          f"(OpenSCAD {total_time:.2f} s)")
    return 0
