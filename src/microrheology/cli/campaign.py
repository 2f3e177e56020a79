"""``python -m microrheology campaign``: run the simulation campaign and write its tables.

    python -m microrheology campaign                 # full campaign into data/campaign/
    python -m microrheology campaign --quick         # reduced version into data/quick/
    python -m microrheology campaign --sweep friction --workers 2
    python -m microrheology campaign --scheduler tls://HEAD:8786   # on a Dask cluster (README)
    python -m microrheology campaign --status        # what is cached, what is left (runs nothing)
    python -m microrheology campaign --prune --dry-run   # list stale cache files; --prune deletes them
    python -m microrheology campaign --verify --sample 5  # re-simulate 5 cached runs and compare (an
                                                          # audit: verdicts in build/audit/)
    python -m microrheology campaign --verify --dry-run   # list what --verify would re-simulate
    python -m microrheology campaign --verify --dirty --replace   # rebuild the dirty-tree runs

Every state point is cached by content key (parameters + seed + simulator version) under
``<folder>/runs/``; a rerun skips what is there, a killed campaign resumes, a corrupt or partial
entry is redone. After the runs, ``friction.csv`` and ``correlators.csv`` are rewritten from the
cache and ``data/SHA256SUMS`` is refreshed (full campaign only). --status, --prune, --tables-only
and --verify are separate commands (one at a time). The workflow is ``microrheology.campaign.workflow``.
"""
from __future__ import annotations

import time


def register(subparsers) -> None:
    from microrheology.campaign.plan import SWEEP_NAMES

    p = subparsers.add_parser("campaign", help="run the simulation campaign (Figs. 2, 3)",
                              description=__doc__, formatter_class=_raw())
    p.add_argument("--quick", action="store_true", help="reduced campaign into data/quick/ (minutes)")
    p.add_argument("--sweep", action="append", choices=SWEEP_NAMES,
                   help="run only these sweeps (repeatable; default all)")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="Dask scheduler address, e.g. tls://HEAD:8786 (README: the cluster recipe)")
    p.add_argument("--workers", type=int, default=None,
                   help="local worker processes (default and at most: all cores)")
    p.add_argument("--tables-only", action="store_true", help="only rebuild the tables from the cache")
    p.add_argument("--status", action="store_true",
                   help="print, per sweep and unfinished state point, the runs cached and planned, "
                        "the friction error so far and the CPU hours left (estimated); runs and "
                        "writes nothing")
    p.add_argument("--prune", action="store_true",
                   help="only delete the cache entries that no state point of the current plan uses "
                        "(e.g. made by an older simulator version); runs nothing, writes no table")
    p.add_argument("--dry-run", action="store_true",
                   help="with --prune: list the files --prune would delete, delete nothing; with --verify: "
                        "list the runs it would re-simulate, run and write nothing")
    p.add_argument("--verify", action="store_true",
                   help="re-simulate cached runs with their own parameters and seed and compare: runs of "
                        "the current engine must be bit-identical, older ones consistent (z of the friction)")
    p.add_argument("--sample", type=int, metavar="K", default=None,
                   help="with --verify: K runs drawn at random (run cheapest first) instead of all")
    p.add_argument("--max-seconds", type=float, metavar="S", default=None,
                   help="with --verify: only runs that took at most S seconds to make (drawn from before --sample)")
    p.add_argument("--dirty", action="store_true",
                   help="with --verify: only the runs whose record says src/ had uncommitted changes")
    p.add_argument("--replace", action="store_true",
                   help="with --verify: replace every run that is not bit-identical by its re-simulation "
                        "(current engine, clean tree; the new record names what it replaced), keep the "
                        "verdicts in data/campaign/verification.csv, then rebuild the tables; needs a clean src/")
    p.add_argument("--accept-changed", action="store_true",
                   help="accept cached runs or calibrations that differ from data/SHA256SUMS into the "
                        "tables and the checksums (default: refuse, naming the file)")
    p.set_defaults(func=run)


def _raw():
    import argparse

    return argparse.RawDescriptionHelpFormatter


#: the modes of the command, one at a time (none: run the campaign)
MODES = ("status", "prune", "tables_only", "verify")
#: option -> the modes it goes with ("run": no mode option)
APPLIES = {"sweep": ("run",), "scheduler": ("run",), "workers": ("run", "verify", "status"),
           "accept_changed": ("run", "tables_only"), "dry_run": ("prune", "verify"),
           "sample": ("verify",), "max_seconds": ("verify",), "dirty": ("verify",), "replace": ("verify",)}


def _flag(name: str) -> str:
    return "--" + name.replace("_", "-")


def mode_of(args) -> str:
    """The one mode ``args`` ask for (``MODES``, or "run"), every other option checked to go with
    it: a combination is a one-line error, not one option silently ignored."""
    modes = [m for m in MODES if getattr(args, m, False)]
    if len(modes) > 1:
        raise ValueError(f"{' and '.join(_flag(m) for m in modes)} cannot be combined: "
                         f"{', '.join(_flag(m) for m in MODES)} are separate commands, give one")
    mode = modes[0] if modes else "run"
    for option, modes_ok in APPLIES.items():
        value = getattr(args, option, None)
        if value not in (None, False) and mode not in modes_ok:
            where = " or ".join("a campaign run (no mode option)" if m == "run" else _flag(m) for m in modes_ok)
            raise ValueError(f"{_flag(option)} only goes with {where}")
    return mode


def run(args) -> int:
    """Parse the mode, call ``campaign.workflow`` and print; the exit code is 1 if a run failed."""
    from microrheology.campaign import workflow

    mode = mode_of(args)
    quick = bool(getattr(args, "quick", False))
    say = _say
    if mode == "status":
        print(workflow.status(quick, args.workers))
        return 0
    if mode == "prune":
        workflow.prune(quick, dry_run=args.dry_run, say=say)
        return 0
    if mode == "verify":
        result = workflow.verify(quick, args.sample, args.max_seconds, args.dirty, args.replace, args.workers,
                                 args.dry_run, say=say)
        return 0 if args.replace or args.dry_run else (1 if result.bad else 0)
    t0 = time.perf_counter()
    if mode == "tables_only":
        workflow.rebuild_tables(quick, accept_changed=args.accept_changed, say=say)
        failed = []
    else:
        failed = workflow.run(quick, args.sweep, args.scheduler, args.workers, args.accept_changed, say=say).failed
    print(f"campaign: {time.perf_counter() - t0:.0f} s wall")
    for r in failed:
        print(f"FAILED: {r['parameters']} seed {r['seed']}: {r['error']}")
    if failed:
        print(f"campaign: {len(failed)} state point(s) failed; the tables hold the others")
        return 1
    return 0


def _say(line: str) -> None:
    print(line, flush=True)
