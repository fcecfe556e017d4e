"""`fourarc check`: render every part, assemble them and run the fit checks (exit 1 on a problem)."""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
from pathlib import Path

from . import EnvironmentFault, add_design_options, part_design


def register(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser("check", help="assembly fit checks on the rendered parts")
    add_design_options(parser)
    parser.add_argument("--json", action="store_true", help="one JSON object on stdout")
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    import trimesh

    from ..build import generate_files
    from ..check import fit_check
    from ..files import write_files
    from ..parts.drive import part_names
    from ..render import RenderError, export

    design, name = part_design(args)
    files = generate_files(design, name)
    meshes = {}
    with tempfile.TemporaryDirectory(prefix="fourarc-check-") as tmp:
        folder = Path(tmp)
        write_files(folder, files)
        for part in part_names(design.params):
            try:
                stl = export(folder / f"{part}.scad", folder / f"{part}.stl").path
            except RenderError as err:
                raise EnvironmentFault(f"part {part}: {err}") from None
            mesh = trimesh.load(stl, force="mesh")
            meshes[part] = (mesh.vertices, mesh.faces)
    report = fit_check(design, meshes)
    if args.json:
        sys.stdout.write(json.dumps({"design": name, "ok": report.ok, "problems": list(report.problems),
                                     "collisions": [list(c) for c in report.collisions],
                                     "contacts": [list(c) for c in report.contacts],
                                     "screws": list(report.screws), "cam_slack_mm": report.cam_slack_mm,
                                     "assembly_sequence": report.assembly_sequence.as_json()},
                                    indent=2) + "\n")
    else:
        for lower, upper, ok in report.contacts:
            print(f"{'ok ' if ok else 'GAP'} {upper} sits on {lower}")
        worst = min(report.screws, key=lambda r: r["engagement_mm"])
        print(f"ok  {len(report.screws)} screws checked; least thread engagement "
              f"{worst['engagement_mm']:.2f} mm ({worst['role']})" if not report.problems else "")
        print(f"cam slack in the flex bore: {report.cam_slack_mm:.3f} mm of perimeter")
        seq = report.assembly_sequence
        print(f"{'ok ' if seq.ok else 'BAD'} assembly sequence: {len(seq.steps)} moves"
              + ("" if seq.ok else f", step {seq.failed_step} cannot be done"))
        for problem in report.problems:
            print(f"problem: {problem}")
        print(f"{name}: {'fits' if report.ok else f'{len(report.problems)} problems'}")
    return 0 if report.ok else 1
