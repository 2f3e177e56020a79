"""Command-line entry point: ``python -m microrheology SUBCOMMAND ...``.

Each subcommand lives in its own module of this folder, which defines ``register(subparsers)``
(adds its parser and sets ``func``): ``simulate`` (one event-driven run), ``mct`` (the
schematic-MCT friction curve, ``mct-friction``) and ``campaign``. They parse, call the package and
print; nothing else.

Errors in user input are reported as one line on stderr with exit code 2; a full disk (or quota)
as one line with exit code 1. Options must be spelled out (no abbreviations: ``--dur 3`` is not
``--duration 3``), and each given once (``given_once``: ``--duration 1 ... --duration 5`` is an
error, not the last one winning), except those that collect a list (``--measure``). Ctrl-C is
one line too (``interrupted``, exit 130), and so is SIGTERM for the subcommands that set
``sigterm_is_interrupt`` (exit 143), never a traceback; for those, every one counts, also one
that lands while numba compiles (``interrupts.counted``).
"""
from __future__ import annotations

import argparse
import contextlib
import errno
import importlib
import re
import signal
import sys

from microrheology import interrupts
from microrheology.interrupts import Terminated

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


def given_once(parser: argparse.ArgumentParser, argv: list[str]) -> None:
    """The one rule for repeated options: each option of ``argv`` (a subcommand's arguments) at
    most once, whatever its spelling (``--x 1``, ``--x=1``), unless it appends to a list; argparse
    itself lets the last one win silently. Raises ValueError naming the option."""
    seen: set[str] = set()
    for token in argv:
        if token == "--":
            break
        action = parser._option_string_actions.get(token.split("=", 1)[0]) if token.startswith("--") else None
        if action is None or isinstance(action, (argparse._AppendAction, argparse._HelpAction)):
            continue
        if action.dest in seen:
            raise ValueError(f"{token.split('=', 1)[0]} is given twice; give each option once (argparse would "
                             "silently take the last)")
        seen.add(action.dest)


def interrupted(command: str, exc: KeyboardInterrupt) -> int:
    """The one line of an interrupted command: where it was and what is kept (the ``interrupted_at``
    and ``kept`` a command attaches to the exception on its way out), exit 130 (Ctrl-C) or 143
    (SIGTERM)."""
    where = getattr(exc, "interrupted_at", None)
    kept = getattr(exc, "kept", "rerun the same command to start again")
    print(f"{command}: interrupted{' at ' + where if where else ''}; {kept}", file=sys.stderr)
    return 128 + (signal.SIGTERM if isinstance(exc, Terminated) else signal.SIGINT)


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    argv = sys.argv[1:] if argv is None else list(argv)
    args = parser.parse_args(argv)
    if getattr(args, "func", None) is None:
        parser.print_help()
        return 2
    # not for the campaign: its forked pool workers would inherit the handlers
    guarded = getattr(args, "sigterm_is_interrupt", False)
    try:
        given_once(parser._subparsers._group_actions[0].choices[args.command], argv[argv.index(args.command) + 1:])
        with interrupts.counted(sigterm=True) if guarded else contextlib.nullcontext():
            return int(args.func(args) or 0)
    except (KeyboardInterrupt, SystemError) as exc:  # numba turns a Ctrl-C as it loads a kernel into a SystemError
        cause = interrupts.interrupt_in(exc)
        if cause is None:
            raise
        return interrupted(args.command, cause)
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
