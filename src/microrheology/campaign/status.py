"""How far the campaign is, for ``campaign --status`` and the report's cost table: per sweep and
state point the runs planned and cached, the CPU hours spent and left, the friction error so far,
the state points above the error target, the superseded runs.

The hours spent are the cached runs' own wall seconds; the hours left, and those the error target
asks for, are priced by the one cost model (``plan.task_seconds``, ``simulator.cost``: events x
seconds per event) on the cached records given, in the same unit: wall seconds of one campaign
worker.
"""
from __future__ import annotations

import math
from typing import Iterable

from microrheology.campaign.plan import plan as campaign_plan, run_seconds, superseding_keys, task_seconds
from microrheology.campaign.point import StatePoint
from microrheology.campaign.tables import friction_rows, superseded_runs
from microrheology.campaign.tasks import Task
from microrheology.simulator import cost
from microrheology.simulator.stored import stored_value

#: the campaign's error target (README): a relative friction error of at most 5 percent at F >= 2;
#: F < 2 is reported with the error it has
ERROR_TARGET = 0.05
ERROR_TARGET_FROM_FORCE = 2.0


def plan_status(plan: dict[str, list[Task]], records: Iterable[dict]) -> list[dict]:
    """How far the campaign ``plan`` is, per sweep and state point (``StatePoint``).

    ``records`` are cached run records (``tasks.load_valid``; any with a ``key``). Each row:
    ``sweep``, the state point's fields, ``planned`` and ``cached`` runs, ``cpu_hours`` spent (the
    runs' wall seconds) and ``cpu_hours_left``: each missing run as the cost model prices it on
    these records (``task_seconds``). Rows in plan order."""
    records = list(records)
    by_key = {r["key"]: r for r in records}
    model = cost.Model(cost.observations(records))
    rows = []
    for name, tasks in plan.items():
        points: dict[StatePoint, dict] = {}
        for t in tasks:
            record = by_key.get(t.key())  # one key per task
            point = StatePoint.of(t.parameters)
            row = points.setdefault(point, dict(point._asdict(), sweep=name, planned=0, cached=0,
                                                cpu_hours=0.0, cpu_hours_left=0.0))
            row["planned"] += 1
            if record is not None:
                row["cached"] += 1
                row["cpu_hours"] += record["wall_seconds"] / 3600
            else:
                row["cpu_hours_left"] += task_seconds(t, model) / 3600
        rows += points.values()
    return rows


def _sweep_line(name: str, rows: list[dict], width: int) -> str:
    return (f"{name:<{width}}{sum(r['planned'] for r in rows):>8}{sum(r['cached'] for r in rows):>8}"
            f"{sum(r['cpu_hours'] for r in rows):>9.2f}{sum(r['cpu_hours_left'] for r in rows):>12.2f}")


def status_report(plan: dict, records: list[dict], workers: int) -> str:
    """The text of ``--status``: per sweep the runs planned / cached and CPU hours spent / left,
    then every unfinished state point with its friction error so far (all cached runs of the point
    that are not superseded, any sweep, as in friction.csv)."""
    status = plan_status(plan, records)
    old = superseded_runs(records, superseding_keys(plan))
    table = {StatePoint.of_row(r): r
             for r in friction_rows([r for r in records if stored_value(r["parameters"], "force") > 0], old)}
    w = max([14] + [len(name) + 1 for name in plan])
    lines = [f"{'sweep':<{w}}{'planned':>8}{'cached':>8}{'CPU h':>9}{'CPU h left':>12}"]
    lines += [_sweep_line(name, [r for r in status if r["sweep"] == name], w) for name in plan]
    left = sum(r["cpu_hours_left"] for r in status)
    lines.append(_sweep_line("all", status, w) + f"   (~{left / workers:.2f} h wall on {workers} worker(s))")
    todo = [r for r in status if r["cached"] < r["planned"]]
    if todo:
        lines.append("unfinished state points (friction error from all cached runs of the point; CPU h left:"
                     " simulator/cost.py's estimate, events x seconds per event):")
    for r in todo:
        point = StatePoint.of_row(r)
        row = table.get(point)
        err = (f"{100 * row['friction_error'] / row['friction']:.1f} %"
               if row and row["friction"] > 0 and math.isfinite(row["friction_error"]) else "n/a")
        lines.append(f"  {r['sweep']:<{w - 2}} {point.label()}: {r['cached']}/{r['planned']} runs, error {err},"
                     f" {r['cpu_hours_left']:.2f} CPU h left")
    return "\n".join(lines)


def above_error_target(records: list[dict]) -> list[dict]:
    """The state points (friction.csv rows of ``records``) at F >= ERROR_TARGET_FROM_FORCE whose
    relative friction error exceeds ERROR_TARGET (or is undefined), each with what would bring it
    under: ``extra_time`` simulated time units (a relative error e after T time units needs
    T (e / target)^2), ``extra_runs`` of the point's longest run length (with its longest
    equilibration), ``extra_cpu_hours`` as the cost model prices them on ``records``
    (``run_seconds``)."""
    rows = friction_rows([r for r in records if stored_value(r["parameters"], "force") > 0])
    model = cost.Model(cost.observations(records))
    groups: dict[StatePoint, list[dict]] = {}
    for r in records:
        groups.setdefault(StatePoint.of(r["parameters"]), []).append(r)
    out = []
    for row in rows:
        if row["force"] < ERROR_TARGET_FROM_FORCE:
            continue
        rel = row["friction_error"] / row["friction"] if row["friction"] > 0 else math.inf
        if math.isfinite(rel) and rel <= ERROR_TARGET:
            continue
        runs = groups[StatePoint.of_row(row)]
        length = max(r["parameters"]["duration"] for r in runs)
        eq = max(r["parameters"]["equilibration"] for r in runs)
        extra = row["simulated_time"] * ((rel / ERROR_TARGET) ** 2 - 1.0) if math.isfinite(rel) else math.nan
        n = math.ceil(extra / length) if math.isfinite(extra) else math.nan
        one = run_seconds(dict(runs[0]["parameters"], duration=length, equilibration=eq), runs[0]["seed"], model)
        out.append(dict(row, relative_error=rel, extra_time=extra, extra_runs=n, run_length=length,
                        extra_cpu_hours=n * one / 3600 if math.isfinite(extra) else math.nan))
    return out


def error_target_report(records: list[dict]) -> str:
    """The lines of ``--status`` on the state points above the error target ("" if none)."""
    above = above_error_target(records)
    if not above:
        return ""
    lines = [f"state points above the error target ({100 * ERROR_TARGET:g} % at F >= {ERROR_TARGET_FROM_FORCE:g}; "
             f"{len(above)}), with the runs that would bring each under it:"]
    for r in above:
        err = f"{100 * r['relative_error']:.1f} %" if math.isfinite(r["relative_error"]) else "undefined"
        more = (f"~{r['extra_runs']} more run(s) of {r['run_length']:g} time units, ~{r['extra_cpu_hours']:.2f} CPU h"
                if math.isfinite(r["extra_time"]) else "more runs (error undefined)")
        lines.append(f"  {StatePoint.of_row(r).label()}: friction {r['friction']:.4g} +- {r['friction_error']:.2g}"
                     f" ({err}), seeds {r['seeds']}; {more}")
    return "\n".join(lines)


def superseded_report(records: list[dict], superseded: dict[str, list[str]]) -> str:
    """The lines of ``status`` naming the superseded runs (``tables.superseded_runs``), per state
    point: how many, their keys and how many reruns supersede them."""
    by_key = {r["key"]: r for r in records}
    points: dict[StatePoint, list[str]] = {}
    for key in sorted(superseded):
        points.setdefault(StatePoint.of(by_key[key]["parameters"]), []).append(key)
    lines = [f"superseded runs ({len(superseded)} at {len(points)} state point(s); kept in the cache and in "
             "runs.csv with superseded True, not in friction.csv):"]
    for point, keys in sorted(points.items()):
        lines.append(f"  {point.label()}: {len(keys)} run(s) superseded by {len(superseded[keys[0]])} rerun(s): "
                     f"{' '.join(keys)}")
    return "\n".join(lines)


def superseded(records: Iterable[dict]) -> dict[str, list[str]]:
    """The runs of ``records`` that reruns superseded, {old key: the reruns' keys} (``superseded_runs``
    of the plan's ``superseding_keys``; ``records`` must hold the reruns beside them)."""
    return superseded_runs(records, superseding_keys(campaign_plan()))


def in_use(records: Iterable[dict]) -> list[dict]:
    """``records`` without the runs that reruns superseded (``superseded``): the runs friction.csv
    combines, for a reader of the records (nu/nu_B) that must not mix in what the tables leave out."""
    records = list(records)
    old = superseded(records)
    return [r for r in records if r["key"] not in old]
