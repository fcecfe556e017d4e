"""`fourarc params`: the parameter table, from the schema."""

from __future__ import annotations

import argparse
import sys


def register(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser("params", help="print the parameter table (Markdown)")
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from ..emit.tables import params_markdown

    sys.stdout.write(params_markdown())
    return 0
