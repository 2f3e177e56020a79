"""``python -m microrheology campaign``: run the simulation campaign and write its tables.

    python -m microrheology campaign                 # full campaign into data/campaign/
    python -m microrheology campaign --quick         # reduced version into data/quick/
    python -m microrheology campaign --sweep friction --workers 2
    python -m microrheology campaign --scheduler tcp://HOST:8786   # on a Dask cluster
    python -m microrheology campaign --status        # what is cached, what is left (runs nothing)
    python -m microrheology campaign --prune --dry-run   # list stale cache files; --prune deletes them
    python -m microrheology campaign --verify --sample 5  # re-simulate 5 cached runs and compare
    python -m microrheology campaign --verify --dirty --replace   # rebuild the dirty-tree runs

Every state point is cached by content key (parameters + seed + simulator version) under
``<folder>/runs/``; a rerun skips what is there, a killed campaign resumes, a corrupt or partial
entry is redone. After the runs, ``friction.csv`` and ``correlators.csv`` are rewritten from the
cache and ``data/SHA256SUMS`` is refreshed (full campaign only).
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
    p.add_argument("--scheduler", metavar="ADDRESS", help="Dask scheduler address, e.g. tcp://host:8786")
    p.add_argument("--workers", type=int, default=None, help="local worker processes (default: all cores)")
    p.add_argument("--tables-only", action="store_true", help="only rebuild the tables from the cache")
    p.add_argument("--status", action="store_true",
                   help="print, per sweep and unfinished state point, the runs cached and planned, "
                        "the friction error so far and the CPU hours left (estimated); runs and "
                        "writes nothing")
    p.add_argument("--prune", action="store_true",
                   help="only delete the cache entries that no state point of the current plan uses "
                        "(e.g. made by an older simulator version); runs nothing, writes no table")
    p.add_argument("--dry-run", action="store_true",
                   help="with --prune: list the files --prune would delete, delete nothing")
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
                        "(current engine, clean tree; the new record names what it replaced), then "
                        "rebuild the tables; needs a clean src/")
    p.add_argument("--accept-changed", action="store_true",
                   help="accept cached runs or calibrations that differ from data/SHA256SUMS into the "
                        "tables and the checksums (default: refuse, naming the file)")
    p.set_defaults(func=run)


def _raw():
    import argparse

    return argparse.RawDescriptionHelpFormatter


def run(args) -> int:
    import os

    from microrheology import paths
    from microrheology.campaign import plan as sweeps, tables, tasks as runs

    if args.workers is not None and args.workers < 1:
        raise ValueError(f"workers must be >= 1, got {args.workers}")
    cache = paths.QUICK_CACHE if args.quick else paths.FULL_CACHE
    folder = cache.parent
    plan = sweeps.plan(quick=args.quick)
    replace, dirty = getattr(args, "replace", False), getattr(args, "dirty", False)
    max_seconds = getattr(args, "max_seconds", None)
    if (replace or dirty or args.sample is not None or max_seconds is not None) and not args.verify:
        raise ValueError("--sample, --max-seconds, --dirty and --replace only go with --verify")
    if args.verify:
        code = _verify(plan, cache, args.sample, dirty, replace, args.workers, max_seconds)
        if not replace:
            return code
        args.tables_only = True  # the replaced runs go into the tables and SHA256SUMS
    dry_run = getattr(args, "dry_run", False)
    if dry_run and not args.prune:
        raise ValueError("--dry-run only goes with --prune")
    if args.prune:  # housekeeping only: no simulation, no table rewrite (a campaign can take hours)
        stale = tables.stale_entries(cache, plan)
        for f in stale:
            print(f"{'would delete' if dry_run else 'deleting'} {f}")
            if not dry_run:
                f.unlink()
        print(f"{'would prune' if dry_run else 'pruned'} {len(stale)} stale cache file(s) from {cache}")
        return 0
    if args.status:
        keys = {t.key() for tasks in plan.values() for t in tasks}  # a task in two sweeps counts once
        found = [r for k in sorted(keys) if (r := runs.load_valid(cache, k)) is not None]
        print(sweeps.status_report(plan, found, args.workers or os.cpu_count() or 1))
        return 0
    names = args.sweep or list(plan)
    t0 = time.perf_counter()
    records, failed = [], []
    executor = None if args.tables_only else runs.executor_for(args.scheduler, args.workers)
    try:
        for name in names:
            tasks = plan[name]
            if args.tables_only:
                checked = [(t.key(), *runs.check_record(cache, t.key())) for t in tasks]
                refused = [(k, why) for k, r, why in checked if r is None and why != "missing"]
                if refused:  # a damaged or hand-edited record is not silently left out of the tables
                    k, why = refused[0]
                    raise ValueError(f"{cache / (k + '.json')}: {why} ({len(refused)} refused in {name})")
                found = [r for _, r, _ in checked]
                records += [r for r in found if r is not None]
                print(f"{name}: {sum(r is not None for r in found)}/{len(tasks)} state points cached")
                continue
            done = runs.run_sweep(tasks, cache, executor=executor, description=name, on_error="report",
                                  log_runs=True)
            failed += [r for r in done if r.get("failed")]
            done = [r for r in done if not r.get("failed")]
            print(f"{name}: {len(done)} state points ({sum(not r['cached'] for r in done)} run now)", flush=True)
            records += done
    finally:
        if executor is not None:
            executor.shutdown()
    stale = tables.stale_entries(cache, plan)
    if stale:
        print(f"{len(stale)} cache file(s) in {cache} belong to no state point of the current plan "
              f"(older simulator version or plan); --prune deletes them (--prune --dry-run lists them)")
    if args.sweep:  # the tables cover every cached state point of the plan, not only the swept ones
        swept = {r["key"] for r in records}
        records += [r for name in plan if name not in names for t in plan[name]
                    if (r := runs.load_valid(cache, t.key())) is not None and r["key"] not in swept]
    if not args.quick and not args.accept_changed:
        changed = tables.changed_inputs(paths.DATA_DIR)
        if changed:  # checked before the tables are written, so a changed record cannot poison them
            raise ValueError(f"{paths.DATA_DIR / changed[0]} (and {len(changed) - 1} more) changed since "
                             "data/SHA256SUMS was written; restore it (git checkout) or accept the change "
                             "with --accept-changed")
    if records:
        settings = sweeps.QUICK if args.quick else sweeps.FULL
        for path in tables.write_tables(records, folder, cache, settings.particles):
            print(f"wrote {path}")
    if not args.quick:
        print(f"wrote {tables.write_checksums(paths.DATA_DIR, accept_changed=args.accept_changed)}")
        if args.accept_changed:
            print("campaign: --accept-changed: changed inputs were accepted into data/SHA256SUMS")
    print(f"campaign: {time.perf_counter() - t0:.0f} s wall")
    for r in failed:
        print(f"FAILED: {r['parameters']} seed {r['seed']}: {r['error']}")
    if failed:
        print(f"campaign: {len(failed)} state point(s) failed; the tables hold the others")
        return 1
    return 0


def _verify(plan: dict, cache, sample, dirty: bool = False, replace: bool = False,
            workers: int | None = None, max_seconds: float | None = None) -> int:
    import concurrent.futures as cf

    from microrheology.campaign import tasks as runs, verify
    from microrheology.provenance import git_commit

    if replace and git_commit()["dirty"] is not False:
        raise ValueError("--replace needs a clean src/ in a git checkout (a replacement must be "
                         "reproducible): commit or stash first")
    keys = dict.fromkeys(t.key() for tasks in plan.values() for t in tasks)
    records = [r for k in keys if (r := runs.load_valid(cache, k)) is not None]
    for row in verify.audit(records):
        print(f"engine {row['engine']:<16} dirty tree {str(row['dirty']):<5} {row['records']:>5} records")
    chosen = verify.choose(records, sample, dirty_only=dirty, max_seconds=max_seconds)
    total = sum(r["wall_seconds"] for r in chosen)
    print(f"verify: re-simulating {len(chosen)} of {len(records)} records, cheapest first "
          f"(they took {total / 3600:.2f} CPU h when made)", flush=True)
    log = cache.parent / "verification.csv"
    bad, done_cost, t0 = 0, 0.0, time.perf_counter()
    executor = runs.executor_for(None, workers) if len(chosen) > 1 and workers != 1 else None
    try:
        if executor is None:
            results = (verify.verify_record(r, cache, replace) for r in chosen)
        else:
            futures = {executor.submit(verify.verify_record, r, cache, replace): r for r in chosen}
            results = (f.result() for f in cf.as_completed(futures))
        cost = {r["key"]: r["wall_seconds"] for r in chosen}
        for i, v in enumerate(results, 1):
            verify.write_verification(log, [v])  # after every run: a killed verify loses nothing
            bad += v["verdict"] in ("differs", "inconsistent")
            done_cost += cost[v["key"]]
            elapsed = time.perf_counter() - t0
            eta = elapsed * (total - done_cost) / done_cost if done_cost > 0 else 0.0
            print(f"[{i}/{len(chosen)}] {v['key']}: {v['verdict']} (z = {v['z']:+.2f} of the {v['compared']}, "
                  f"engine {v['engine']}, {v['wall_seconds']:.0f} s{', replaced' if v['replaced'] else ''}; "
                  f"ETA {eta / 60:.0f} min)", flush=True)
    finally:
        if executor is not None:
            executor.shutdown()
    print(f"verify: {len(chosen) - bad} of {len(chosen)} ok; verdicts in {log}")
    if replace:  # an inconsistent old run is replaced too: the new one is the reproducible one
        return 0
    return 1 if bad else 0
