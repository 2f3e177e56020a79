"""What a run will cost, before it starts: its seconds, and the disk space of its checkpoints and
outputs. The one cost model of the package: ``simulate`` announces it, the campaign's plan sorts
by it and ``campaign --status`` prices what is left with it.

The seconds of a run are (the events it will take) x (seconds per event at its N):

* the events are physics, not load: fixed by the parameters and seed (the runs of one state point
  agree within a few percent). The measurement's kicks are exact, N / kick_interval per time unit
  while zeta0 > 0; its other events (collisions, invalid predictions, neighbour rebuilds) per
  particle and time unit, and those of the growth and equilibration, come from the cached run
  records (``Observation``): the median over the runs of the task's own state point where it has
  any; else those of the most similar state point, scaled along each parameter in which it
  differs by the ratio the campaign measured along that parameter (``_along``: the line of cached
  state points that differ in it alone, nearest the task, interpolated in log rate and held at
  the line's ends: an extended end slope made the worst leave-one-out misses worse, 2.98x against
  2.13x), and by sqrt(T_dr) for an explicit driving temperature (collisions grow like the thermal
  speed). No closed law in T does instead: at phi = 0.8, F = 5000 the collisions per particle and
  time unit are 315 at N = 1000 (host at T = 34), 470 at N = 4000 (T = 10), 33 at N = 64000
  (T = 1.75), and grow fourfold from zeta0 = 2 to 0.25 (a heated inelastic host clusters).
* the seconds per event are the median at each N over the committed runs that were not resumed
  (a resumed run's record times only its last process; its summary's run time adds up all of
  them), interpolated in log N between the sizes with ``MIN_TIMED_RUNS`` such runs or more and
  held beyond them. The median, not the minimum: wall seconds of two workers beside other jobs
  scatter tenfold at one state point; the median is the campaign's typical condition. An event
  costs more at large N, where the state leaves the caches: ~320 ns at N = 1000, ~2.1 us at 64000.

So the seconds are wall seconds of one campaign worker, the unit of the records' ``wall_seconds``
that ``--status`` counts as spent (on an idle machine a run takes less: the benchmark's CPU time
per event, benchmarks/event_costs.json, is 1.3-2x lower). Leave-one-state-point-out over the
committed runs not resumed, predicted / recorded wall seconds, median (10-90 %): N = 1000 1.01
(0.34-1.30), 4000 1.06 (0.34-1.76), 16000 1.11 (0.33-2.83), >= 64000 0.94 (0.74-2.03); the events
alone 1.00 (1.00-1.00), 1.00 (0.82-1.18), 1.01 (0.77-1.04), 1.01 (0.91-1.32): the spread is the
machine's load, which no estimate made before a run can know.
"""
from __future__ import annotations

import functools
import json
import math
from statistics import median
from typing import Iterable, Mapping, NamedTuple

import numpy as np

from microrheology import paths

from .limits import growth_time
from .stored import stored_value

#: seconds per particle and time unit without any run record to go by (phi = 0.8, eps = 0.9,
#: F = 250: the README example's CPU seconds, 11.1 s, over N (growth + equilibration + duration))
DEFAULT_RATE = 3.5e-5
#: the parameters that name a state point (``campaign.point.StatePoint``'s fields; the force as
#: its magnitude)
POINT_PARAMETERS = ("packing_fraction", "restitution", "bare_friction", "force", "particles", "pull_slope")
#: the bare friction an undriven host (zeta0 = 0) is compared at, on the logarithmic scale of zeta0
ZETA0_FLOOR = 1e-3
#: the fewest runs not resumed at one N whose median seconds per event is used (fewer: one run's
#: load would set the price of every run of that size)
MIN_TIMED_RUNS = 5
#: the summary fields an ``Observation`` is made of (records without them price nothing)
SUMMARY_FIELDS = ("events", "events_total", "kicks", "simulated_time", "growth_time", "equilibration_time",
                  "wall_seconds", "driving_temperature")
#: the coordinate each of POINT_PARAMETERS is compared and interpolated in, and its weight in the
#: distance that picks the most similar state point (phi and eps change the host itself; N least,
#: its effect is scaled along N)
_COORDINATES = (math.log, float, lambda z: math.log(max(z, ZETA0_FLOOR)), lambda f: math.log1p(abs(f)),
                math.log, float)
_WEIGHTS = (4.0, 4.0, 1.0, 1.0, 0.5, 1.0)


def point_of(parameters: Mapping) -> tuple:
    """The state point (POINT_PARAMETERS values) of a run's stored parameters (a dict; records
    made before the tilted pull have no pull_slope: along x)."""
    return tuple(abs(stored_value(parameters, k)) if k == "force" else stored_value(parameters, k, 0.0)
                 if k == "pull_slope" else stored_value(parameters, k) for k in POINT_PARAMETERS)


class Observation(NamedTuple):
    """What one run record says of the cost: its state point (``point_of``), its driving
    temperature, its events other than kicks per particle and time unit of the measurement, its
    events per particle and time unit of the growth and equilibration (nan without either), and
    its wall seconds per event (nan when it was resumed: its record times only its last process,
    while the summary's run time adds up all of them)."""
    point: tuple
    driving_temperature: float
    measured: float
    before: float
    seconds_per_event: float

    @classmethod
    def of(cls, record: Mapping) -> "Observation | None":
        """The observation of a run record (``parameters``, ``summary``, ``wall_seconds``), None
        for a record without the counts (a failed run, another runner)."""
        p, s = record.get("parameters") or {}, record.get("summary") or {}
        if any(not isinstance(s.get(k), (int, float)) for k in SUMMARY_FIELDS) or "wall_seconds" not in record:
            return None
        n, duration = p.get("particles", 0), s["simulated_time"]
        if n <= 0 or duration <= 0:
            return None
        before_time = s["growth_time"] + s["equilibration_time"]
        before = (s["events_total"] - s["events"]) / (n * before_time) if before_time > 0 else math.nan
        resumed = record["wall_seconds"] < s["wall_seconds"]
        per_event = record["wall_seconds"] / s["events_total"] if s["events_total"] > 0 and not resumed else math.nan
        return cls(point_of(p), float(s["driving_temperature"]), (s["events"] - s["kicks"]) / (n * duration),
                   before, per_event)


def observations(records: Iterable[Mapping]) -> list[Observation]:
    """The observations of the run records that have the counts (``Observation.of``)."""
    return [o for r in records if (o := Observation.of(r)) is not None]


def _distance(a: tuple, b: tuple, skip: int | None = None) -> float:
    """How unlike two state points are (weighted coordinate differences), or two points less the
    parameter ``skip`` (the keys of a line)."""
    kept = [d for d in range(len(POINT_PARAMETERS)) if d != skip]
    return sum(_WEIGHTS[d] * abs(_COORDINATES[d](x) - _COORDINATES[d](y)) for d, x, y in zip(kept, a, b))


class Model:
    """The cost model on a set of ``Observation``s (module docstring): ``seconds(p)``."""

    def __init__(self, observed: Iterable[Observation]):
        groups: dict[tuple, list[Observation]] = {}
        for o in observed:
            groups.setdefault(o.point, []).append(o)
        #: per state point: (median measured rate, median rate before, median T_dr, runs)
        self.points = {pt: (median(o.measured for o in g), _median([o.before for o in g]),
                            median(o.driving_temperature for o in g), len(g)) for pt, g in groups.items()}
        timed: dict[int, list[float]] = {}
        for o in (o for g in groups.values() for o in g if math.isfinite(o.seconds_per_event)):
            timed.setdefault(o.point[4], []).append(o.seconds_per_event)
        #: (N, median seconds per event, runs) at each N with MIN_TIMED_RUNS timed runs or more
        self.sizes = [(n, median(v), len(v)) for n, v in sorted(timed.items()) if len(v) >= MIN_TIMED_RUNS]
        #: per rate (0: measured, 1: before), per parameter: the lines of state points that differ
        #: in that parameter alone, keyed by the other five, as (coordinates, log rates)
        self.lines = [[self._lines(k, d) for d in range(len(POINT_PARAMETERS))] for k in (0, 1)]

    def _known(self, k: int) -> dict[tuple, float]:
        return {pt: v[k] for pt, v in self.points.items() if math.isfinite(v[k]) and v[k] > 0}

    def _lines(self, k: int, d: int) -> dict[tuple, tuple[np.ndarray, np.ndarray]]:
        lines: dict[tuple, list] = {}
        for pt, rate in self._known(k).items():
            lines.setdefault(pt[:d] + pt[d + 1:], []).append((_COORDINATES[d](pt[d]), math.log(rate)))
        return {others: (np.array([x for x, _ in sorted(v)]), np.array([y for _, y in sorted(v)]))
                for others, v in lines.items() if len(v) > 1}

    def _along(self, k: int, d: int, start: tuple, target: tuple) -> float | None:
        """The change of log rate ``k`` from ``start`` to ``target`` in parameter ``d`` alone, along
        the line nearest the target (held at the line's ends beyond them); None without a line."""
        lines = self.lines[k][d]
        if not lines:
            return None
        rest = target[:d] + target[d + 1:]
        xs, ys = min(lines.items(), key=lambda item: _distance(item[0], rest, d))[1]
        c = _COORDINATES[d]
        return float(np.interp(c(target[d]), xs, ys) - np.interp(c(start[d]), xs, ys))

    def rate(self, k: int, target: tuple) -> tuple[float, tuple | None, list[str]]:
        """(rate ``k`` at ``target``, the state point it is scaled from (the target itself where it
        has runs), the parameters it is scaled along); nan without observations."""
        known = self._known(k)
        if not known:
            return math.nan, None, []
        if target in known:
            return known[target], target, []
        start = min(known, key=lambda pt: _distance(pt, target))
        log_rate, along = math.log(known[start]), []
        for d in range(len(POINT_PARAMETERS)):
            step = self._along(k, d, start, target) if start[d] != target[d] else None
            if step is not None:
                log_rate += step
                along.append(POINT_PARAMETERS[d])
        return math.exp(log_rate), start, along

    def seconds_per_event(self, n: int) -> float:
        """The median wall seconds per event at N = ``n`` (interpolated in log N between the timed
        sizes, held beyond them); nan without any."""
        if not self.sizes:
            return math.nan
        x = np.log([s[0] for s in self.sizes])
        return float(np.exp(np.interp(math.log(n), x, np.log([s[1] for s in self.sizes]))))

    def seconds(self, p) -> tuple[float, str]:
        """(wall seconds of the run ``p`` (a ``SimulationParameters``): growth, equilibration and
        measurement; what the estimate is based on)."""
        target = point_of(p.to_dict())
        measured, start, along = self.rate(0, target)
        per_event = self.seconds_per_event(p.particles)
        before_time = growth_time(p) + p.equilibration
        if not (math.isfinite(measured) and math.isfinite(per_event)):
            return (DEFAULT_RATE * p.particles * (before_time + p.duration),
                    "no run records with event counts and times to go by: a typical rate")
        if not isinstance(p.driving_temperature, str) and p.bare_friction > 0 and self.points[start][2] > 0:
            measured *= math.sqrt(p.driving_temperature / self.points[start][2])
        kicks = 1.0 / p.kick_interval if p.bare_friction > 0 else 0.0
        before = self.rate(1, target)[0] if before_time > 0 else 0.0
        before = before if math.isfinite(before) else measured + kicks
        events = p.particles * ((measured + kicks) * p.duration + before * before_time)
        where = ("the measured rates of its state point" if start == target else
                 f"the measured rates of {_label(start)}" + (f", scaled along {', '.join(along)}" if along else ""))
        timed = min(self.sizes, key=lambda s: abs(math.log(s[0] / p.particles)))
        return events * per_event, (f"{events:.3g} events ({where}) x {1e9 * per_event:.0f} ns per event (the median"
                                    f" of the runs not resumed at N = {timed[0]}: {timed[2]})")


def _median(values: list[float]) -> float:
    finite = [v for v in values if math.isfinite(v)]
    return median(finite) if finite else math.nan


def _label(point: tuple) -> str:
    return " ".join(f"{k} {v:.4g}" for k, v in zip(("phi", "eps", "zeta0", "F", "N", "slope"), point))


@functools.lru_cache(maxsize=1)
def committed_model() -> Model:
    """The model on the committed campaign's run records (``paths.FULL_CACHE``: every complete
    ``<key>.json``); a record that is not JSON is a ValueError naming it."""
    records = []
    folder = paths.FULL_CACHE
    for path in sorted(folder.glob("*.json")) if folder.is_dir() else ():
        if path.name.endswith(".sim.json"):
            continue
        try:
            record = json.loads(path.read_text())
        except (OSError, ValueError) as exc:
            raise ValueError(f"{path}: not a readable run record ({exc})") from None
        if isinstance(record, dict) and record.get("complete") is True:
            records.append(record)
    return Model(observations(records))


def seconds(p, model: Model | None = None) -> tuple[float, str]:
    """(estimated wall seconds of the run ``p``: growth, equilibration and measurement; basis) by
    ``model``, the committed campaign's (``committed_model``) unless given."""
    return (committed_model() if model is None else model).seconds(p)


def disk_bytes(p, memory: int) -> int:
    """Bytes a run with ``--out`` needs on disk at its peak: the checkpoint (its state arrays, at
    most ``memory``, and the lag histogram) twice (the new one is written before the old one
    goes), plus the outputs (the lag histogram again, and the correlator)."""
    lag = p.max_lag if p.max_lag else min(p.duration / 5, 1000.0)
    histogram = 16 * int(lag / p.sample_interval)
    return 2 * (memory + histogram) + histogram + (1 << 20)


def text(seconds_: float) -> str:
    """A duration for people: 45 s, 12 min, 3.4 h, 2.1 days."""
    if seconds_ < 90:
        return f"{seconds_:.0f} s"
    if seconds_ < 5400:
        return f"{seconds_ / 60:.0f} min"
    if seconds_ < 2 * 86400:
        return f"{seconds_ / 3600:.1f} h"
    return f"{seconds_ / 86400:.1f} days"
