"""The ``fourarc`` command line: it parses, calls, and prints; nothing else.

Exit status: 0 success, 1 environment fault (OpenSCAD missing or failing,
unwritable output), 2 invalid input (one line on stderr naming the parameter).
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Sequence
from typing import Any, NoReturn

from .params.config import design_name, parse_sets, resolve
from .params.schema import PARAMS, ParamError, parse_text


class UsageError(Exception):
    """Bad command-line syntax (exit 2)."""


class EnvironmentFault(Exception):
    """Something outside the inputs failed (exit 1)."""


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:  # one line, exit 2, as for every bad input
        raise UsageError(message)


def _add_design_options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--config", metavar="FILE.toml", help="design file (default: the default design)")
    parser.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                        help="override one parameter; repeatable")
    group = parser.add_argument_group("design parameters (see `fourarc params`)")
    for p in PARAMS:
        flags = [f"--{p.name}"]
        if "_" in p.name:
            flags.append(f"--{p.name.replace('_', '-')}")
        group.add_argument(*flags, dest=f"param_{p.name}", metavar=p.kind.upper(),
                           help=f"{p.doc}" + (f" [{p.unit}]" if p.unit else ""))


def _inputs(args: argparse.Namespace):
    overrides: dict[str, Any] = {}
    for p in PARAMS:
        text = getattr(args, f"param_{p.name}")
        if text is not None:
            overrides[p.name] = parse_text(p, text)
    overrides.update(parse_sets(args.set))
    return resolve(args.config, overrides), design_name(args.config)


def _cmd_design(args: argparse.Namespace) -> int:
    from .emit.report import design_object, text_report, to_json
    from .geometry.design import Design

    inputs, name = _inputs(args)
    design = Design(inputs)
    design.flex_tooth, design.circular_space  # noqa: B018 - impossible teeth are input errors
    sys.stdout.write(to_json(design_object(design)) if args.json else text_report(design, name))
    return 0


def _cmd_params(args: argparse.Namespace) -> int:
    from .emit.tables import params_markdown

    sys.stdout.write(params_markdown())
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="fourarc", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    design = sub.add_parser("design", help="compute and report a design (paper sections 2-3)")
    _add_design_options(design)
    design.add_argument("--json", action="store_true", help="one JSON object on stdout")
    design.set_defaults(run=_cmd_design)
    params = sub.add_parser("params", help="print the parameter table (Markdown)")
    params.set_defaults(run=_cmd_params)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    try:
        args = build_parser().parse_args(argv)
        run: Callable[[argparse.Namespace], int] = args.run
        return run(args)
    except (ParamError, UsageError) as err:
        print(f"fourarc: error: {err}", file=sys.stderr)
        return 2
    except EnvironmentFault as err:
        print(f"fourarc: error: {err}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("fourarc: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    raise SystemExit(main())
