"""Command-line entry point: ``python -m microrheology SUBCOMMAND ...``.

Each subcommand lives in its own module of this folder, which defines ``register(subparsers)``
(adds its parser and sets ``func``): ``simulate`` (one event-driven run), ``mct`` (the
schematic-MCT friction curve, ``mct-friction``) and ``campaign``. They parse, call the package and
print; nothing else.

Errors in user input are reported as one line on stderr with exit code 2; a full disk (or quota)
as one line with exit code 1. Options must be spelled out (no abbreviations: ``--dur 3`` is not
``--duration 3``).
"""
from __future__ import annotations

import argparse
import errno
import importlib
import re
import sys

#: what an argument that starts with '-' must look like to be a value, not an option: argparse's
#: own pattern takes -5 and -0.5 but not -1e3 or -inf ("expected one argument")
NEGATIVE_NUMBER = re.compile(r"^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$|^-(inf|infinity|nan)$", re.IGNORECASE)

SUBCOMMAND_MODULES = (
    "microrheology.cli.mct",
    "microrheology.cli.simulate",
    "microrheology.cli.campaign",
)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="python -m microrheology",
        description="Active microrheology of driven granular particles.",
        allow_abbrev=False,
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in SUBCOMMAND_MODULES:
        importlib.import_module(name).register(sub)
    for p in sub.choices.values():  # argparse internals (3.8-3.13); a value can always be written --opt=-5
        p._negative_number_matcher = NEGATIVE_NUMBER
        p.allow_abbrev = False  # read at parse time: --dur 3 was taken as --duration 3
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if getattr(args, "func", None) is None:
        parser.print_help()
        return 2
    try:
        return int(args.func(args) or 0)
    except ValueError as exc:  # bad input: one line, exit 2
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:
        if exc.errno not in (errno.ENOSPC, errno.EDQUOT):
            raise
        print(f"error: {exc.strerror}{': ' + str(exc.filename) if exc.filename else ''}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
