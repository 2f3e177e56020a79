"""The dilute hosts' lane: how long it needs to build up after the pull starts, and what the reruns
after ``plan.DILUTE_EQUILIBRATION`` changed (report Sec. "Large forces").

- ``settling_rows``: per state point with at least ``settling.MIN_RUNS`` runs of one length, the time
  since the pull started from which the seeds' velocity profile is flat (``settling``), in time
  units and in laps (box side over the point's mean speed along the pull).
- ``rerun_rows``: per state point that was rerun, the friction and nu/nu_B of the superseded runs
  beside those of the reruns, and the reruns' mean halves z (the drift left after the longer
  equilibration; z > 0: the velocity rises, the friction falls, within a run).
- ``exponent_change``: the dilute exponent d ln zeta / d ln F between two forces, before and after;
  ``drift``: the reruns' z over all their points.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Mapping, NamedTuple, Sequence

import numpy as np

from microrheology import settling
from microrheology.campaign import status
from microrheology.campaign.point import AXIAL_SLOPE, StatePoint
from microrheology.campaign.tables import complete, friction_rows
from microrheology.report.references import collision_rate_ratio
from microrheology.simulator.measurements.motion import along_across


#: the arrays ``settling_rows`` reads of a run
BLOCK_SERIES = ("block_times", "block_intruder_vx", "block_intruder_vy")


def block_arrays(cache_dir: Path) -> Callable[[dict], dict[str, np.ndarray]]:
    """``arrays_of`` for ``settling_rows``: a run's block series from its stored arrays in ``cache_dir``."""
    def arrays_of(record: dict) -> dict[str, np.ndarray]:
        with np.load(Path(cache_dir) / f"{record['key']}.sim.npz") as d:
            return {k: d[k] for k in BLOCK_SERIES}
    return arrays_of


class Scope(NamedTuple):
    """The reruns' plan as ``settling_rows`` and ``split_settling`` need it."""

    packing_fractions: tuple[float, ...]
    min_force: float
    min_particles: int
    equilibration: float  # the reruns' (the longest of the plan's)


def scope(tasks: Sequence) -> Scope:
    """The ``Scope`` of the reruns' plan (``tasks``: the dilute_lane sweep's): the state points
    whose settling the report measures, and the reruns' equilibration."""
    points = [StatePoint.of(t.parameters) for t in tasks]
    if not points:
        raise ValueError("tasks must hold the dilute reruns' plan, got none")
    return Scope(tuple(sorted({p.packing_fraction for p in points})), min(p.force for p in points),
                 min(p.particles for p in points), max(t.parameters["equilibration"] for t in tasks))


def split_settling(settled: Sequence[Settling], equilibration: float) -> tuple[list[Settling], dict]:
    """(the groups equilibrated for less than the reruns' ``equilibration``, {state point: the
    reruns' group}) of ``settling_rows``."""
    return ([s for s in settled if s.equilibration < equilibration],
            {s.point: s for s in settled if math.isclose(s.equilibration, equilibration)})


@dataclass(frozen=True)
class Settling:
    """The runs of one state point and one (equilibration, duration)."""

    point: StatePoint
    equilibration: float
    duration: float
    runs: int
    lap_time: float  # box side / the runs' mean speed along the pull
    settled: float | None  # time since the pull started from which the profile is flat; None: never
    first_window: float  # the profile's first window (relative to the late mean): how far below it starts

    @property
    def laps(self) -> float | None:
        return None if self.settled is None else self.settled / self.lap_time


def settling_rows(records: Sequence[dict], arrays_of: Callable[[dict], Mapping[str, np.ndarray]],
                  packing_fractions: Sequence[float], min_force: float, min_particles: int,
                  windows: int = 8) -> list[Settling]:
    """``Settling`` of every group of at least ``settling.MIN_RUNS`` equilibrated runs of one state
    point, equilibration and duration at the given packing fractions, F >= ``min_force`` and
    N >= ``min_particles``; ``arrays_of(record)`` gives a run's stored arrays (block series)."""
    groups: dict[tuple, list[dict]] = {}
    for r in records:
        p, point = r["parameters"], StatePoint.of(r["parameters"])
        if (p.get("equilibration", 0.0) > 0 and any(math.isclose(point.packing_fraction, x) for x in packing_fractions)
                and point.force >= min_force and point.particles >= min_particles):
            groups.setdefault((point, p["equilibration"], p["duration"]), []).append(r)
    out = []
    for (point, eq, duration), runs in sorted(groups.items(), key=lambda g: (g[0][0], g[0][1], g[0][2])):
        if len(runs) < settling.MIN_RUNS:
            continue
        series, block_time = [], None
        for r in runs:
            a = arrays_of(r)
            series.append(along_across(a["block_intruder_vx"], a["block_intruder_vy"], point.pull_slope)[0])
            block_time = float(a["block_times"][1] - a["block_times"][0])
        prof = settling.profile(series, block_time, windows)
        start = settling.settled_from(prof)
        speed = float(np.mean([r["summary"]["intruder_velocity"] for r in runs]))
        out.append(Settling(point, eq, duration, len(runs), runs[0]["summary"]["box_side"] / speed,
                            None if start is None else eq + start, float(prof.mean[0])))
    return out


@dataclass(frozen=True)
class Side:
    """The runs on one side of a rerun as friction.csv would combine them (``tables.friction_rows``):
    friction, its error, the point's stationarity verdict (every run, the combined z, two runs that
    agree) and its runs' mean halves z; nu/nu_B (mean over the runs); how many runs."""

    friction: float
    error: float
    stationary: bool | None
    mean_z: float
    rate_ratio: float
    runs: int


def side(records: Sequence[dict]) -> Side:
    """``Side`` of the runs of one state point."""
    rows = friction_rows(records)
    if len(rows) != 1:
        raise ValueError(f"records must be the equilibrated runs of one state point, got {len(rows)} points")
    (row,) = rows
    rates = [collision_rate_ratio(r["parameters"], r["summary"]) for r in records]
    mean_z = row["stationarity_mean_z"]
    return Side(row["friction"], row["friction_error"], row["stationary"],
                math.nan if mean_z is None else mean_z, float(np.mean(rates)), len(records))


@dataclass(frozen=True)
class Rerun:
    point: StatePoint
    before: Side  # the superseded runs
    after: Side  # the reruns


def rerun_rows(records: Sequence[dict], superseded: Mapping[str, Sequence[str]] | None = None,
               cache_dir: Path | None = None) -> list[Rerun]:
    """One ``Rerun`` per state point with superseded runs (``superseded``: {old key: rerun keys};
    by default the plan's, ``campaign.status.superseded`` of ``records``), in state-point order. With
    ``cache_dir``, the runs cached before the stationarity test get it from their stored arrays
    (``tables.complete``); without, their mean z is NaN."""
    if superseded is None:
        superseded = status.superseded(records)
    used = set(superseded) | {k for new in superseded.values() for k in new}
    by_key = {r["key"]: r for r in complete([r for r in records if r["key"] in used], cache_dir)}
    points: dict[StatePoint, tuple[list[dict], set[str]]] = {}
    for old, new in superseded.items():
        if old not in by_key:
            continue
        olds, news = points.setdefault(StatePoint.of(by_key[old]["parameters"]), ([], set()))
        olds.append(by_key[old])
        news.update(new)
    return [Rerun(point, side(olds), side([by_key[k] for k in sorted(news) if k in by_key]))
            for point, (olds, news) in sorted(points.items())]


class Exponent(NamedTuple):
    """d ln zeta / d ln F between two state points, its error, and whether both points are stationary."""

    value: float
    error: float
    stationary: bool


def exponent_change(rows: Sequence[Rerun], packing_fraction: float, low: float, high: float,
                    particles: int, pull_slope: float) -> tuple[Exponent, Exponent] | None:
    """The ``Exponent`` between the forces ``low`` and ``high`` from the superseded runs and from the
    reruns at (phi, N, pull); None where either force was not rerun."""
    if not 0 < low < high:
        raise ValueError(f"need 0 < low < high, got low = {low}, high = {high}")
    at = {r.point.force: r for r in rows if math.isclose(r.point.packing_fraction, packing_fraction)
          and r.point.particles == particles and math.isclose(r.point.pull_slope, pull_slope)}
    if low not in at or high not in at:
        return None

    def exponent(a: Side, b: Side) -> Exponent:
        span = math.log(high / low)
        return Exponent(math.log(b.friction / a.friction) / span,
                        math.hypot(a.error / a.friction, b.error / b.friction) / span,
                        bool(a.stationary and b.stationary))

    return exponent(at[low].before, at[high].before), exponent(at[low].after, at[high].after)


def drift(rows: Sequence[Rerun]) -> tuple[float, float, int]:
    """(mean z, combined z = sum z / sqrt n, n) of the reruns' halves z over every point of ``rows``
    (the same statistics as the tables' point test, over all reruns: z > 0, the friction falls)."""
    total = sum(r.after.mean_z * r.after.runs for r in rows)
    n = sum(r.after.runs for r in rows)
    if n == 0:
        return math.nan, math.nan, 0
    return total / n, total / math.sqrt(n), n


def exponents(rows: Sequence[Rerun], lane: Scope) -> dict[float, tuple | None]:
    """``exponent_change`` per packing fraction of ``lane`` between the two largest forces rerun along
    x in its smallest box (the dilute exponent the report quotes); {} with fewer than two such forces."""
    forces = sorted({r.point.force for r in rows if r.point.is_axial() and r.point.particles == lane.min_particles})
    if len(forces) < 2:
        return {}
    return {phi: exponent_change(rows, phi, forces[-2], forces[-1], lane.min_particles, AXIAL_SLOPE)
            for phi in lane.packing_fractions}
