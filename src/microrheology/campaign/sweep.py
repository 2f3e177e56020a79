"""Running a sweep: every task whose cache entry is not valid runs on an executor (a local process
pool by default, ``executors``), the others are read from the cache (``tasks.load_valid``); one
progress line per finished run, so that a campaign in a log file is not silent for hours."""
from __future__ import annotations

import concurrent.futures as cf
import os
import sys
import time
from pathlib import Path
from typing import Sequence

from microrheology.campaign import executors
from microrheology.campaign.tasks import Task, load_valid, run_task
from microrheology.provenance import progress
from microrheology.simulator.stored import stored_value


def run_sweep(tasks: Sequence[Task], cache_dir: str | os.PathLike, executor: cf.Executor | None = None,
              description: str = "sweep", on_error: str = "raise", log_runs: bool = False) -> list[dict]:
    """Run every task (skipping valid cache entries) and return the records in task order.

    ``log_runs``: print one line per finished run to stdout, flushed (state point, wall seconds,
    runs done / total, ETA), so that a campaign in a log file is not silent for hours.

    With ``executor=None`` a local process pool over all cores is used and shut down afterwards.
    A task that raises is reported with its parameters after the others finish: re-raised
    (``on_error="raise"``) or returned as ``{"failed": True, "error": ..., "parameters": ...,
    "seed": ...}`` in its place (``on_error="report"``).
    """
    if on_error not in ("raise", "report"):
        raise ValueError(f"on_error must be 'raise' or 'report', got {on_error!r}")
    cache_dir = Path(cache_dir)
    records: list[dict | None] = [None] * len(tasks)
    pending = []
    for i, task in enumerate(tasks):
        cached = load_valid(cache_dir, task.key())
        if cached is not None:
            records[i] = dict(cached, cached=True)
        else:
            pending.append(i)
    own = executor is None
    pool = executors.executor_for() if own else executor
    errors: list[tuple[Task, BaseException]] = []
    try:
        futures = {pool.submit(run_task, tasks[i], cache_dir): i for i in pending}
        bar = progress(total=len(tasks), initial=len(tasks) - len(pending), desc=description, unit="pt")
        t_start = time.perf_counter()
        for n_done, fut in enumerate(cf.as_completed(futures), start=1):
            i = futures[fut]
            try:
                records[i] = fut.result()
            except Exception as exc:  # noqa: BLE001 - collect, report (and re-raise) below
                errors.append((tasks[i], exc))
                records[i] = {"failed": True, "error": f"{type(exc).__name__}: {exc}",
                              "parameters": tasks[i].parameters, "seed": tasks[i].seed}
            if log_runs:
                bar.write(run_line(description, tasks[i], records[i], n_done, len(pending),
                                   time.perf_counter() - t_start), file=sys.stdout)
                sys.stdout.flush()
            bar.update(1)
        bar.close()
    finally:
        if own:
            pool.shutdown()
    if errors and on_error == "raise":
        task, exc = errors[0]
        raise RuntimeError(f"{len(errors)} state point(s) failed; first: {task.parameters} "
                           f"seed {task.seed}: {type(exc).__name__}: {exc}") from exc
    return records  # type: ignore[return-value]


def run_line(sweep: str, task: Task, record: dict, done: int, total: int, elapsed: float) -> str:
    """One progress line: state point, wall seconds, runs done / total of this sweep, ETA."""
    p = task.parameters
    point = " ".join(f"{short} {v:g}" for k, short in (("packing_fraction", "phi"), ("restitution", "eps"),
                                                         ("bare_friction", "zeta0"), ("force", "F"), ("particles", "N"))
                     if isinstance(v := stored_value(p, k, None), (int, float)))
    wall = "FAILED" if record.get("failed") else f"{record.get('wall_seconds', float('nan')):.0f} s"
    eta = elapsed / done * (total - done)
    eta_text = f"{eta / 3600:.1f} h" if eta >= 3600 else f"{eta / 60:.0f} min" if eta >= 60 else f"{eta:.0f} s"
    return f"{sweep}: {point} seed {task.seed}: {wall}, {done}/{total} runs done, ETA {eta_text}"
