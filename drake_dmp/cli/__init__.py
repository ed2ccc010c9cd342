"""The ``drake-dmp`` command: the top-level parser, assembled from one module per command group.

Each group module (:mod:`.dmp`, :mod:`.tasks`, :mod:`.teleop`, :mod:`.diagrams`, :mod:`.bench`)
adds its sub-parsers with ``add_parsers(sub)`` and holds their handlers.  A handler takes the
parsed arguments, calls the library with plain values and returns the exit code.  Handlers import
the library layers inside the function body: the group modules load with the parser, and
``drake-dmp fit`` must not pay for pydrake.  Before a handler runs, :func:`main` refuses an
output path that is one of the command's input files (:data:`FILE_OPTIONS`).  Any
:class:`~drake_dmp.errors.DrakeDmpError`, file-system error or ``MemoryError`` becomes one line
on stderr and exit code 2, without a traceback.
"""

from __future__ import annotations

import argparse
import logging
import sys

from ..errors import DrakeDmpError
from . import bench, diagrams, dmp, tasks, teleop
from ._args import Parser, check_distinct
from .dmp import ROLLOUT_METHODS

GROUPS = (dmp, tasks, teleop, diagrams, bench)  # the order of the sub-commands in --help

__all__ = ["FILE_OPTIONS", "GROUPS", "ROLLOUT_METHODS", "build_parser", "main"]

# command -> (its input-file options, its output-file options), as (dest, name in messages);
# a test checks that every dest exists in the command's parser
FILE_OPTIONS = {
    "fit": ((("demo", "DEMO"),), (("output", "--output"),)),
    "rollout": ((("model", "MODEL"),), (("output", "--output"),)),
    "simulate": ((("scenario", "--scenario"), ("demo", "--demo"), ("model", "--model")),
                 (("html", "--html"), ("figures", "--figures"), ("video", "--video"))),
    "teleop": ((("scenario", "--scenario"),), (("out", "--out"), ("html", "--html"))),
    "bench": ((), (("json", "--json"), ("plots", "--plots"))),
}


def build_parser() -> argparse.ArgumentParser:
    """The ``drake-dmp`` parser: ``-v`` and every group's sub-commands."""
    p = Parser(prog="drake-dmp",
               description="Dynamic Movement Primitives as Drake systems, on a simulated Baxter.")
    p.add_argument("-v", "--verbose", action="store_true", help="log progress (INFO level)")
    sub = p.add_subparsers(dest="command", required=True, parser_class=Parser)
    for group in GROUPS:
        group.add_parsers(sub)
    return p


def _paths(value) -> list:
    return [] if value is None else [value] if isinstance(value, str) else list(value)


def check_file_options(args) -> None:
    """Refuse an output of ``args`` that names one of its inputs (or another output)."""
    inputs, outputs = FILE_OPTIONS.get(args.command, ((), ()))
    check_distinct({name: _paths(getattr(args, dest, None)) for dest, name in inputs},
                   {name: _paths(getattr(args, dest, None)) for dest, name in outputs})


def main(argv: list[str] | None = None) -> int:
    """Parse ``argv`` (default: ``sys.argv[1:]``), run the handler and return its exit code."""
    args = build_parser().parse_args(argv)
    logging.basicConfig(level=logging.INFO if args.verbose else logging.WARNING,
                        format="%(levelname)s %(name)s: %(message)s")
    try:
        check_file_options(args)
        return int(args.handler(args) or 0)
    except (DrakeDmpError, OSError) as exc:
        print(f"drake-dmp {args.command}: error: {' '.join(str(exc).split())}", file=sys.stderr)
        return 2
    except MemoryError:
        print(f"drake-dmp {args.command}: error: not enough memory; nothing written", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"drake-dmp {args.command}: interrupted", file=sys.stderr)
        return 130
