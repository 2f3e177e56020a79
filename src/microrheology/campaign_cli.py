"""``python -m microrheology campaign``: run the simulation campaign and write its tables.

    python -m microrheology campaign                 # full campaign into data/campaign/
    python -m microrheology campaign --quick         # reduced version into data/quick/
    python -m microrheology campaign --sweep friction --workers 2
    python -m microrheology campaign --scheduler tcp://HOST:8786   # on a Dask cluster
    python -m microrheology campaign --status        # what is cached, what is left (runs nothing)

Every state point is cached by content key (parameters + seed + simulator version) under
``<folder>/runs/``; a rerun skips what is there, a killed campaign resumes, a corrupt or partial
entry is redone. After the runs, ``friction.csv`` and ``correlators.csv`` are rewritten from the
cache and ``data/SHA256SUMS`` is refreshed (full campaign only).
"""
from __future__ import annotations

import hashlib
import time
from pathlib import Path

from microrheology.provenance import atomic_write_text


def register(subparsers) -> None:
    from microrheology.sweeps import SWEEP_NAMES

    p = subparsers.add_parser("campaign", help="run the simulation campaign (Figs. 2, 3)",
                              description=__doc__, formatter_class=_raw())
    p.add_argument("--quick", action="store_true", help="reduced campaign into data/quick/ (minutes)")
    p.add_argument("--sweep", action="append", choices=SWEEP_NAMES,
                   help="run only these sweeps (repeatable; default all)")
    p.add_argument("--scheduler", metavar="ADDRESS", help="Dask scheduler address, e.g. tcp://host:8786")
    p.add_argument("--workers", type=int, default=None, help="local worker processes (default: all cores)")
    p.add_argument("--tables-only", action="store_true", help="only rebuild the tables from the cache")
    p.add_argument("--status", action="store_true",
                   help="print, per sweep and unfinished state point, the runs cached and planned, "
                        "the friction error so far and the CPU hours left (estimated); runs and "
                        "writes nothing")
    p.add_argument("--prune", action="store_true",
                   help="delete cache entries that no state point of the current plan uses "
                        "(e.g. made by an older simulator version); listed otherwise")
    p.set_defaults(func=run)


def _raw():
    import argparse

    return argparse.RawDescriptionHelpFormatter


def write_tables(records: list[dict], folder: Path, cache: Path, particles: int) -> list[Path]:
    """friction.csv (every cached run) and correlators.csv (phi = 0.8, zeta0 = 1, N = ``particles``,
    the friction sweep's N) in ``folder``."""
    from microrheology import sweeps

    friction = [r for r in records if r["parameters"].get("pulling_force", 0) > 0]
    out = [atomic_write_text(folder / "friction.csv",
                             sweeps.rows_to_csv(sweeps.friction_rows(friction), sweeps.FRICTION_COLUMNS))]
    corr = [r for r in records if r["parameters"]["packing_fraction"] == 0.8
            and r["parameters"]["bare_friction"] == 1.0 and r["parameters"]["particles"] == particles]
    out.append(atomic_write_text(folder / "correlators.csv",
                                 sweeps.rows_to_csv(sweeps.correlator_rows(corr, cache),
                                                    sweeps.CORRELATOR_COLUMNS)))
    return out


def write_checksums(data_dir: Path) -> Path:
    """``data/SHA256SUMS`` over every committed data file (the quick cache excluded)."""
    lines = []
    for f in sorted(data_dir.rglob("*")):
        rel = f.relative_to(data_dir)
        if not f.is_file() or rel.parts[0] == "quick" or f.name == "SHA256SUMS" or f.name.startswith("."):
            continue
        lines.append(f"{hashlib.sha256(f.read_bytes()).hexdigest()}  {rel.as_posix()}")
    return atomic_write_text(data_dir / "SHA256SUMS", "\n".join(lines) + "\n")


def stale_entries(cache: Path, plan: dict) -> list[Path]:
    """Files in ``cache`` whose content key belongs to no task of ``plan`` (old versions, old plans)."""
    keys = {t.key() for tasks in plan.values() for t in tasks}
    if not cache.is_dir():
        return []
    return sorted(f for f in cache.iterdir() if f.is_file() and f.name.split(".")[0] not in keys)


def status_report(plan: dict, records: list[dict], workers: int) -> str:
    """The text of ``--status``: per sweep the runs planned / cached and CPU hours spent / left,
    then every unfinished state point with its friction error so far (all cached runs of the point,
    any sweep, as in friction.csv)."""
    import math

    from microrheology import sweeps

    status = sweeps.plan_status(plan, records)
    table = {tuple(r[k] for k in ("packing_fraction", "restitution", "bare_friction", "force", "particles")): r
             for r in sweeps.friction_rows([r for r in records if r["parameters"]["pulling_force"] > 0])}
    lines = [f"{'sweep':<14}{'planned':>8}{'cached':>8}{'CPU h':>9}{'CPU h left':>12}"]
    for name in plan:
        rows = [r for r in status if r["sweep"] == name]
        lines.append(f"{name:<14}{sum(r['planned'] for r in rows):>8}{sum(r['cached'] for r in rows):>8}"
                     f"{sum(r['cpu_hours'] for r in rows):>9.2f}{sum(r['cpu_hours_left'] for r in rows):>12.2f}")
    left = sum(r["cpu_hours_left"] for r in status)
    lines.append(f"{'all':<14}{sum(r['planned'] for r in status):>8}{sum(r['cached'] for r in status):>8}"
                 f"{sum(r['cpu_hours'] for r in status):>9.2f}{left:>12.2f}"
                 f"   (~{left / workers:.2f} h wall on {workers} worker(s))")
    todo = [r for r in status if r["cached"] < r["planned"]]
    if todo:
        lines.append("unfinished state points (friction error from all cached runs of the point):")
    for r in todo:
        point = tuple(r[k] for k in sweeps.POINT_KEYS)
        row = table.get(point)
        err = (f"{100 * row['friction_error'] / row['friction']:.1f} %"
               if row and row["friction"] > 0 and math.isfinite(row["friction_error"]) else "n/a")
        lines.append(f"  {r['sweep']:<12} phi {point[0]:g} eps {point[1]:g} zeta0 {point[2]:g} F {point[3]:g}"
                     f" N {point[4]}: {r['cached']}/{r['planned']} runs, error {err},"
                     f" {r['cpu_hours_left']:.2f} CPU h left")
    return "\n".join(lines)


def run(args) -> int:
    import os

    from microrheology import campaign, sweeps

    if args.workers is not None and args.workers < 1:
        raise ValueError(f"workers must be >= 1, got {args.workers}")
    cache = sweeps.QUICK_CACHE if args.quick else sweeps.FULL_CACHE
    folder = cache.parent
    plan = sweeps.plan(quick=args.quick)
    if args.status:
        keys = {t.key() for tasks in plan.values() for t in tasks}  # a task in two sweeps counts once
        found = [r for k in sorted(keys) if (r := campaign.load_valid(cache, k)) is not None]
        print(status_report(plan, found, args.workers or os.cpu_count() or 1))
        return 0
    names = args.sweep or list(plan)
    t0 = time.perf_counter()
    records, failed = [], []
    executor = None if args.tables_only else campaign.executor_for(args.scheduler, args.workers)
    try:
        for name in names:
            tasks = plan[name]
            if args.tables_only:
                found = [campaign.load_valid(cache, t.key()) for t in tasks]
                records += [r for r in found if r is not None]
                print(f"{name}: {sum(r is not None for r in found)}/{len(tasks)} state points cached")
                continue
            done = campaign.run_sweep(tasks, cache, executor=executor, description=name, on_error="report")
            failed += [r for r in done if r.get("failed")]
            done = [r for r in done if not r.get("failed")]
            print(f"{name}: {len(done)} state points ({sum(not r['cached'] for r in done)} run now)", flush=True)
            records += done
    finally:
        if executor is not None:
            executor.shutdown()
    stale = stale_entries(cache, plan)
    if stale and args.prune:
        for f in stale:
            f.unlink()
        print(f"pruned {len(stale)} stale cache file(s) from {cache}")
    elif stale:
        print(f"{len(stale)} cache file(s) in {cache} belong to no state point of the current plan "
              f"(older simulator version or plan); --prune deletes them")
    if args.sweep:  # the tables cover every cached state point of the plan, not only the swept ones
        swept = {r["key"] for r in records}
        records += [r for name in plan if name not in names for t in plan[name]
                    if (r := campaign.load_valid(cache, t.key())) is not None and r["key"] not in swept]
    if records:
        settings = sweeps.QUICK if args.quick else sweeps.FULL
        for path in write_tables(records, folder, cache, settings.particles):
            print(f"wrote {path}")
    if not args.quick:
        print(f"wrote {write_checksums(sweeps.DATA_DIR)}")
    print(f"campaign: {time.perf_counter() - t0:.0f} s wall")
    for r in failed:
        print(f"FAILED: {r['parameters']} seed {r['seed']}: {r['error']}")
    if failed:
        print(f"campaign: {len(failed)} state point(s) failed; the tables hold the others")
        return 1
    return 0
