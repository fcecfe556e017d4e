"""`fourarc design`: the design report (paper sections 2-3)."""

from __future__ import annotations

import argparse
import sys

from . import add_design_options, inputs_from


def register(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser("design", help="compute and report a design (paper sections 2-3)")
    add_design_options(parser)
    parser.add_argument("--json", action="store_true", help="one JSON object on stdout")
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from ..emit.report import design_object, text_report, to_json
    from ..geometry.design import Design

    inputs, name = inputs_from(args)
    design = Design(inputs)
    design.flex_tooth, design.circular_space  # noqa: B018 - impossible teeth are input errors
    sys.stdout.write(to_json(design_object(design)) if args.json else text_report(design, name))
    return 0
