"""The campaign's workflow as functions: run the sweeps, report the status, prune the cache,
rebuild the tables, verify cached runs. ``python -m microrheology campaign`` only parses its
options, calls one of these and prints; everything here is callable (and tested) from Python.

Every function takes ``quick`` (the reduced campaign in data/quick/, no checksums) and reports
what it does line by line through ``say`` (``print`` by default), so that a campaign in a log
file is not silent for hours.

The rules they keep:

* the tables cover every cached state point of the plan, whichever sweeps were run;
* before any table is written, the inputs are checked against what was committed: git HEAD
  (data/SHA256SUMS without git, when the git check is off), ``checksums.require_unchanged``, the
  one place that refuses a changed, missing or new input; a new record is taken without
  ``accept_changed`` only when this campaign process just made it with the current engine;
* a replaced record (``verify --replace``) is accepted into the checksums by ``verify`` with
  ``replace`` only (elsewhere it is a changed input, as any other edit);
* an audit (``verify`` without ``replace``) writes its verdicts outside data/
  (``audit_log``): only a replacement rewrites the committed ``verification.csv``;
* a campaign holds the cache's lock (``tasks.cache_lock``): ``prune`` refuses while one runs.
"""
from __future__ import annotations

import math
import os
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

from microrheology import paths, provenance
from microrheology.campaign import checksums, executors, plan as sweeps, status as campaign_status, sweep, tables
from microrheology.campaign import tasks as runs
from microrheology.provenance import check_writable

Say = Callable[[str], None]


def cache_folder(quick: bool) -> Path:
    """The cache of cached runs: data/campaign/runs (committed) or data/quick/runs (git-ignored)."""
    return paths.QUICK_CACHE if quick else paths.FULL_CACHE


def planned_keys(plan: dict) -> list[str]:
    """The content keys of every task of ``plan``, each once, in plan order."""
    return list(dict.fromkeys(t.key() for tasks in plan.values() for t in tasks))


def audit_log(quick: bool) -> Path:
    """Where an audit (``verify`` without ``replace``) keeps its verdicts: outside data/, so an
    audit never changes the committed ``verification.csv`` nor the report built from it."""
    return paths.audit_dir() / ("verification-quick.csv" if quick else "verification.csv")


def check_workers(workers: int | None, say: Say = print) -> int | None:
    """``workers`` (>= 1), capped at this machine's cores (more processes than cores only slow
    every run down and multiply the memory); None: all cores."""
    if workers is None:
        return None
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise ValueError(f"workers must be an integer >= 1, got {workers!r}")
    cores = os.cpu_count() or 1
    if workers > cores:
        say(f"campaign: workers {workers} > the {cores} core(s) of this machine: using {cores}")
        return cores
    return workers


# ---------------------------------------------------------------- status and prune
def status(quick: bool = False, workers: int | None = None) -> str:
    """The text of ``campaign --status``: per sweep the runs planned / cached and CPU hours spent
    and left, every unfinished state point with its friction error so far, the state points above
    their error target, every damaged cache entry (``tasks.check_record``) and (full campaign) every
    input that differs from data/SHA256SUMS. Runs and writes nothing. ``workers``: for the wall-time
    estimate (default: this machine's cores)."""
    notes: list[str] = []
    workers = check_workers(workers, notes.append)
    plan, cache = sweeps.plan(quick=quick), cache_folder(quick)
    keys = planned_keys(plan)
    found, damaged = [], []
    for key in sorted(keys):  # a task in two sweeps counts once
        record, why = runs.check_record(cache, key)
        if record is not None:
            found.append(record)
        elif why != "missing":
            damaged.append((key, why))
    text = "".join(n + "\n" for n in notes) + campaign_status.status_report(plan, found, workers or os.cpu_count() or 1)
    old = tables.superseded_runs(found, sweeps.superseding_keys(plan))
    above = campaign_status.error_target_report([r for r in found if r["key"] not in old])
    if above:
        text += "\n" + above
    if old:
        text += "\n" + campaign_status.superseded_report(found, old)
    if damaged:
        text += (f"\ndamaged cache entries ({len(damaged)}; counted as not cached, redone by the next "
                 "campaign, or restore them with git checkout):")
        text += "".join(f"\n  {cache / (k + '.json')}: {why}" for k, why in damaged)
    if cache.exists() and not cache.is_dir():
        text = f"the campaign cache {cache} is not a folder (a file is in its place): nothing is cached\n" + text
    if not quick:
        text += _checksum_report(keys)
    return text


def _checksum_report(keys: list[str]) -> str:
    """The tables' inputs that changed, went missing or (with git) are new since what was
    committed (what ``--tables-only`` would refuse), and a data/SHA256SUMS that differs from git
    HEAD, for ``status``; without git, that the git check is off."""
    state = checksums.committed(paths.DATA_DIR)
    text = "" if state.git else "\n" + provenance.GIT_OFF.format(data=paths.DATA_DIR)
    sums = paths.DATA_DIR / "SHA256SUMS"
    if state.git and state.matches("SHA256SUMS", sums.read_bytes() if sums.is_file() else b"") is False:
        text += f"\n{sums} differs from git HEAD (--tables-only writes it anew from the checked inputs)"
    changed = checksums.changed_inputs(paths.DATA_DIR)
    missing = checksums.missing_inputs(paths.DATA_DIR, keys)
    new = checksums.new_inputs(paths.DATA_DIR, keys)
    if not changed and not missing and not new:
        return text
    text += (f"\ninputs that differ from {state.source()} ({len(changed)} changed, {len(missing)} missing, "
             f"{len(new)} new; --tables-only refuses them: restore them with git checkout, commit them, or "
             "accept them with --accept-changed):")
    return text + "".join(f"\n  changed: {paths.DATA_DIR / r}" for r in changed) + \
        "".join(f"\n  missing: {paths.DATA_DIR / r}" for r in missing) + \
        "".join(f"\n  new: {paths.DATA_DIR / r}" for r in new)


def prune(quick: bool = False, dry_run: bool = False, say: Say = print) -> list[Path]:
    """Delete (``dry_run``: only list) the cache files that no task of the plan uses and the
    temporary and claim files killed runs left (``leftovers``); runs nothing, writes no table.
    Refuses while a campaign holds the cache (its in-flight temporary files are not stale)."""
    plan, cache = sweeps.plan(quick=quick), cache_folder(quick)
    with runs.cache_lock(cache, exclusive=True, purpose="--prune"):
        stale = runs.stale_entries(cache, plan)
        left = leftovers(cache, stale)
        for f in stale + left:
            say(f"{'would delete' if dry_run else 'deleting'} {f}{' (left by a killed run)' if f in left else ''}")
            if not dry_run:
                f.unlink()
    say(f"{'would prune' if dry_run else 'pruned'} {len(stale)} stale cache file(s) from {cache}")
    if left:
        say(f"{'would delete' if dry_run else 'deleted'} {len(left)} temporary or claim file(s) left by killed runs")
    return stale + left


def leftovers(cache: Path, stale: list[Path]) -> list[Path]:
    """The temporary files (``.KEY....XXXX.tmp``: an atomic write or a checkpoint cut short by
    SIGTERM or kill -9) and task claims (``.KEY.claim``) in ``cache`` that no run is using. A run
    holds its task's claim (an fcntl lock, ``tasks.claim``) while it writes, so a file of a key
    whose claim nobody holds is a leftover (with ``prune``'s exclusive lock no local campaign runs;
    a cluster worker still finishing a task still holds its claim). Files in ``stale`` are left out."""
    import fcntl

    def held(key: str) -> bool:
        try:
            fd = os.open(cache / f".{key}.claim", os.O_RDWR)
        except FileNotFoundError:
            return False
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            return False
        except BlockingIOError:
            return True
        finally:
            os.close(fd)

    out = []
    for f in sorted(cache.iterdir()) if cache.is_dir() else []:
        if (f.is_file() and f not in stale and f.name.startswith(".") and f.name.endswith((".tmp", ".claim"))
                and not held(f.name.lstrip(".").split(".")[0])):
            out.append(f)
    return out


# ---------------------------------------------------------------- run and tables
@dataclass
class Outcome:
    """What a campaign did: the records that went into the tables, the failed state points and
    the files written."""

    records: list[dict] = field(default_factory=list)
    failed: list[dict] = field(default_factory=list)
    written: list[Path] = field(default_factory=list)


def check_sweeps(quick: bool, names: list[str] | None, plan: dict, say: Say = print) -> list[str]:
    """The sweeps to run (all if ``names`` is None), each known; a sweep that is empty in this
    campaign (e.g. ``small_force`` in the quick one) is named, and nothing but empty sweeps is an error."""
    names = list(plan) if names is None else list(dict.fromkeys(names))
    unknown = [n for n in names if n not in plan]
    if unknown:
        raise ValueError(f"sweep must be one of {list(plan)}, got {unknown[0]!r}")
    empty = [n for n in names if not plan[n]]
    kind = "quick" if quick else "full"
    for n in empty:
        say(f"{n}: no state points in the {kind} campaign (nothing to do)")
    if empty and len(empty) == len(names):
        raise ValueError(f"sweep {', '.join(empty)}: empty in the {kind} campaign"
                         + (" (full campaign only: drop --quick)" if quick else ""))
    return [n for n in names if plan[n]]


def run(quick: bool = False, sweep_names: list[str] | None = None, scheduler: str | None = None,
        workers: int | None = None, accept_changed: bool = False, say: Say = print) -> Outcome:
    """Run the missing runs of the selected sweeps (all by default), then rebuild the tables from
    every cached state point of the plan (and data/SHA256SUMS in the full campaign). The full
    campaign checks its inputs against what was committed first (``checksums.require_unchanged``),
    before any run: a change it would refuse at the end is refused before the hours of runs."""
    check_accept_changed(quick, accept_changed)
    workers = check_workers(workers, say)
    plan, cache = sweeps.plan(quick=quick), cache_folder(quick)
    names = check_sweeps(quick, sweep_names, plan, say)
    if not quick:  # what the tables would refuse at the end, refused before hours of runs
        checksums.require_unchanged(paths.DATA_DIR, planned_keys(plan), accept_changed)
    out = Outcome()
    with runs.cache_lock(cache, purpose="campaign"):
        executor = executors.executor_for(scheduler, workers)
        try:
            for name in names:
                done = sweep.run_sweep(plan[name], cache, executor=executor, description=name, on_error="report",
                                      log_runs=True)
                out.failed += [r for r in done if r.get("failed")]
                done = [r for r in done if not r.get("failed")]
                say(f"{name}: {len(done)} state points ({sum(not r['cached'] for r in done)} run now)")
                out.records += done
        finally:
            executor.shutdown()
        _say_stale(cache, plan, say)
        swept = {r["key"] for r in out.records}  # the other sweeps' cached points stay in the tables
        out.records += [r for name in plan if name not in names for t in plan[name]
                        if (r := runs.load_valid(cache, t.key())) is not None and r["key"] not in swept]
        out.written = write_tables(out.records, quick, accept_changed, planned_keys(plan), say=say,
                                   fresh=checksums.made_now(made_here(out.records)))
    return out


def made_here(records: list[dict]) -> list[dict]:
    """The records this campaign process just ran (not found cached) with the current engine:
    the new inputs the tables take without ``accept_changed`` (``checksums.new_inputs``)."""
    engine = runs.engine_fingerprint("simulate")
    return [r for r in records if r.get("cached") is False and r.get("engine_fingerprint") == engine]


def check_accept_changed(quick: bool, accept_changed: bool) -> None:
    if quick and accept_changed:
        raise ValueError("--accept-changed has no effect with --quick: the quick campaign keeps no "
                         "checksums (data/quick/ is not committed)")


def collect(quick: bool = False, say: Say = print) -> list[dict]:
    """Every intact cached record of the plan, sweep by sweep (one line each); a damaged or
    hand-edited record is an error naming its file, not silently left out of the tables."""
    plan, cache = sweeps.plan(quick=quick), cache_folder(quick)
    records = []
    for name, tasks in plan.items():
        checked = [(t.key(), *runs.check_record(cache, t.key())) for t in tasks]
        refused = [(k, why) for k, r, why in checked if r is None and why != "missing"]
        if refused:
            k, why = refused[0]
            raise ValueError(f"{cache / (k + '.json')}: {why} ({len(refused)} refused in {name})")
        found = [r for _, r, _ in checked if r is not None]
        records += found
        say(f"{name}: {len(found)}/{len(tasks)} state points cached")
    return records


def rebuild_tables(quick: bool = False, accept_changed: bool = False, replacements: bool = False,
                   say: Say = print) -> list[Path]:
    """``campaign --tables-only``: the tables (and data/SHA256SUMS) from the cache, nothing run.
    ``replacements``: accept intact replacements by ``verify --replace`` (that function's own use)."""
    check_accept_changed(quick, accept_changed)
    plan, cache = sweeps.plan(quick=quick), cache_folder(quick)
    with runs.cache_lock(cache, purpose="campaign --tables-only"):
        if not quick and not checksums.committed(paths.DATA_DIR).git:
            say(provenance.GIT_OFF.format(data=paths.DATA_DIR))
        records = collect(quick, say)
        _say_stale(cache, plan, say)
        return write_tables(records, quick, accept_changed, planned_keys(plan), replacements, say)


def _say_stale(cache: Path, plan: dict, say: Say) -> None:
    stale = runs.stale_entries(cache, plan)
    if stale:
        say(f"{len(stale)} cache file(s) in {cache} belong to no state point of the current plan "
            f"(older simulator version or plan); --prune deletes them (--prune --dry-run lists them)")


def write_tables(records: list[dict], quick: bool, accept_changed: bool, keys: list[str],
                 replacements: bool = False, say: Say = print, fresh: set[str] = frozenset()) -> list[Path]:
    """friction.csv, runs.csv, correlators.csv from ``records``, then (full campaign) SHA256SUMS;
    the inputs are checked against what was committed first (``checksums.require_unchanged``;
    ``fresh``: the inputs this campaign just made, ``checksums.made_now``), so a changed or forged
    record cannot poison a table."""
    if not quick:
        checksums.require_unchanged(paths.DATA_DIR, keys, accept_changed, replacements, fresh)
        check_writable(paths.DATA_DIR / "SHA256SUMS", "data/SHA256SUMS")  # before any table is written
    written = []
    if records:
        settings = sweeps.QUICK if quick else sweeps.FULL
        superseding = sweeps.superseding_keys(sweeps.plan(quick=quick))
        for path in tables.write_tables(records, cache_folder(quick).parent, cache_folder(quick), settings.particles,
                                        superseding):
            say(f"wrote {path}")
            written.append(path)
    if not quick:
        path = checksums.write_checksums(paths.DATA_DIR, accept_changed, keys, replacements, fresh)
        say(f"wrote {path}")
        written.append(path)
        if accept_changed:
            say("campaign: --accept-changed: changed inputs were accepted into data/SHA256SUMS")
    return written


# ---------------------------------------------------------------- verify
@dataclass
class Verification:
    """What ``verify`` did: the records chosen, the verdicts (empty for a dry run), where they were
    kept, how many failed, and the tables rewritten after a replacement."""

    chosen: list[dict]
    verdicts: list[dict] = field(default_factory=list)
    log: Path | None = None
    bad: int = 0
    written: list[Path] = field(default_factory=list)


def check_verify_options(sample: int | None, max_seconds: float | None) -> None:
    if sample is not None and (isinstance(sample, bool) or not isinstance(sample, int) or sample < 1):
        raise ValueError(f"sample must be an integer >= 1, got {sample!r}")
    if max_seconds is not None and (not isinstance(max_seconds, (int, float)) or not math.isfinite(max_seconds)
                                    or max_seconds < 0):
        raise ValueError(f"max-seconds must be a finite number of seconds >= 0, got {max_seconds!r}")


def verify(quick: bool = False, sample: int | None = None, max_seconds: float | None = None,
           dirty: bool = False, replace: bool = False, workers: int | None = None, dry_run: bool = False,
           say: Say = print) -> Verification:
    """Re-simulate cached runs (all, ``sample`` of them, those that took at most ``max_seconds``,
    or only ``dirty`` ones) and compare (``verify.verify_record``). ``dry_run``: list them, run and
    write nothing. ``replace``: install the re-simulation of each run that is not bit-identical,
    keep the verdicts in the committed verification.csv and rebuild the tables; otherwise (an
    audit) the verdicts go to ``audit_log``."""
    from microrheology.campaign import verify as check
    from microrheology.provenance import git_commit

    check_verify_options(sample, max_seconds)
    workers = check_workers(workers, say)
    if replace and not dry_run and git_commit()["dirty"] is not False:
        raise ValueError("--replace needs a clean src/ in a git checkout (a replacement must be "
                         "reproducible): commit or stash first")
    plan, cache = sweeps.plan(quick=quick), cache_folder(quick)
    records = runs.cached_records((t for tasks in plan.values() for t in tasks), cache)
    for row in check.audit(records):
        say(f"engine {row['engine']:<16} dirty tree {str(row['dirty']):<5} {row['records']:>5} records")
    chosen = check.choose(records, sample, dirty_only=dirty, max_seconds=max_seconds)
    total = sum(r["wall_seconds"] for r in chosen)
    if dry_run:
        for r in chosen:
            say(f"would re-simulate {r['key']} ({r['wall_seconds']:.0f} s when made)")
        say(f"verify --dry-run: would re-simulate {len(chosen)} of {len(records)} records "
            f"({total / 3600:.2f} CPU h when made); nothing run, nothing written")
        return Verification(chosen)
    log = cache.parent / "verification.csv" if replace else audit_log(quick)
    # where the verdicts go is checked before anything is re-simulated
    paths.writable_dir(log.parent, None if replace else paths.AUDIT_VARIABLE,
                       "verification log" if replace else "audit")
    check_writable(log, "verification log" if replace else "audit log")
    say(f"verify: re-simulating {len(chosen)} of {len(records)} records, cheapest first "
        f"(they took {total / 3600:.2f} CPU h when made)")
    with runs.cache_lock(cache, purpose="campaign --verify"):
        result = _resimulate(chosen, cache, replace, workers, log, say)
    say(f"verify: {len(chosen) - result.bad} of {len(chosen)} ok; verdicts in {log}")
    if replace:  # the replaced runs go into the tables and SHA256SUMS
        result.written = rebuild_tables(quick, replacements=True, say=say)
    return result


def _resimulate(chosen: list[dict], cache: Path, replace: bool, workers: int | None, log: Path,
                say: Say) -> Verification:
    """Re-simulate ``chosen`` (on a local pool when more than one), keeping every verdict in
    ``log`` as it comes (a killed verify loses nothing) and saying each with an ETA."""
    import concurrent.futures as cf

    from microrheology.campaign import verify as check

    out = Verification(chosen, log=log)
    total = sum(r["wall_seconds"] for r in chosen)
    done_cost, t0 = 0.0, time.perf_counter()
    cost = {r["key"]: r["wall_seconds"] for r in chosen}
    executor = executors.executor_for(None, workers) if len(chosen) > 1 and workers != 1 else None
    try:
        if executor is None:
            results = (check.verify_record(r, cache, replace) for r in chosen)
        else:
            futures = {executor.submit(check.verify_record, r, cache, replace): r for r in chosen}
            results = (f.result() for f in cf.as_completed(futures))
        for i, v in enumerate(results, 1):
            check.write_verification(log, [v])
            out.verdicts.append(v)
            out.bad += v["verdict"] in ("differs", "inconsistent")
            done_cost += cost[v["key"]]
            elapsed = time.perf_counter() - t0
            eta = elapsed * (total - done_cost) / done_cost if done_cost > 0 else 0.0
            say(f"[{i}/{len(chosen)}] {v['key']}: {v['verdict']} (z = {v['z']:+.2f} of the {v['compared']}, "
                f"engine {v['engine']}, {v['wall_seconds']:.0f} s{', replaced' if v['replaced'] else ''}; "
                f"ETA {eta / 60:.0f} min)")
    finally:
        if executor is not None:
            executor.shutdown()
    return out
