"""The simulation campaign: its named sweeps of state points (one registry, ``SWEEPS``).

A sweep is a ``Sweep``: a name, what it is for, its settings for the full campaign and for the
reduced QUICK one (None: full campaign only), and the function that turns settings into tasks
(``tasks.Task``, one per run). ``plan(quick)`` and the CLI's ``--sweep`` choices read the registry;
adding a sweep is a settings object, a task function and one ``Sweep`` entry here.

``status`` says how far the cache is; ``tables`` reduces the cached runs to the committed CSV
tables. Units: R_s = m_s = 1, T = 1 at F = 0, time in R_s sqrt(m_s/T). How each sweep was sized
(measured costs and errors, what was left out) is in the report's campaign section.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Callable, Iterable

from microrheology.campaign.point import AXIAL_SLOPE, BARE_FRICTION, PACKING_FRACTION, REFERENCE_RESTITUTION, StatePoint
from microrheology.campaign.tables import select
from microrheology.campaign.tasks import Task
from microrheology.track import GOLDEN_SLOPE

RESTITUTIONS = (0.9, 0.7, 0.1)
FORCES = (0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0, 250.0, 500.0, 1000.0, 2000.0, 5000.0)
CORRELATOR_FORCES = (1.0, 250.0)


# ---------------------------------------------------------------- the campaign proper (Figs. 2, 3)
@dataclass(frozen=True)
class SweepSettings:
    """The campaign proper: the friction, finite_size, density and bare_friction sweeps."""

    particles: int
    duration: float  # measured simulated time per run (forces >= SLOW_FORCE)
    slow_duration: float  # measured simulated time per run for forces < SLOW_FORCE (small v, large errors)
    equilibration: float
    seeds: tuple[int, ...]
    forces: tuple[float, ...]
    restitutions: tuple[float, ...] = RESTITUTIONS
    density_forces: tuple[float, ...] = (250.0, 1000.0, 5000.0)
    densities: tuple[float, ...] = (0.5, 0.2, 0.05)
    bare_frictions: tuple[float, ...] = (0.5, 2.0)
    large_forces: tuple[float, ...] = (1000.0, 5000.0)
    finite_size_forces: tuple[float, ...] = (250.0, 5000.0)

    def duration_at(self, force: float) -> float:
        return self.slow_duration if force < SLOW_FORCE else self.duration


SLOW_FORCE = 10.0
#: restitutions run STRONGLY_INELASTIC_SHORTEN x shorter: long-lasting contacts make a time unit
#: about ten times more expensive in collisions than at eps = 0.9 (TC fraction 0.24 ... 0.57)
STRONGLY_INELASTIC = (0.1,)
STRONGLY_INELASTIC_SHORTEN = 2.0
FULL = SweepSettings(particles=1000, duration=200.0, slow_duration=600.0, equilibration=50.0,
                     seeds=(1, 2), forces=FORCES)
QUICK = SweepSettings(particles=256, duration=20.0, slow_duration=20.0, equilibration=10.0, seeds=(1,),
                      forces=(1.0, 250.0, 5000.0), restitutions=(0.9,), density_forces=(1000.0,),
                      densities=(0.2,), bare_frictions=(2.0,), large_forces=(1000.0,),
                      finite_size_forces=(250.0,))


def friction_tasks(s: SweepSettings) -> list[Task]:
    """phi = 0.8, every eps, zeta0 = 1, T = 1 at F = 0, the forces 0.5 ... 5000, two seeds (Fig. 3);
    eps = 0.1 shorter; the runs at F = 1 and 250 also give the intruder correlators (Fig. 2)."""
    out = [_task(PACKING_FRACTION, eps, f, s.particles, s.duration_at(f), s.equilibration, seed)
           for eps in s.restitutions if eps not in STRONGLY_INELASTIC for f in s.forces for seed in s.seeds]
    return out + [_task(PACKING_FRACTION, eps, f, s.particles, s.duration_at(f) / STRONGLY_INELASTIC_SHORTEN,
                        s.equilibration / STRONGLY_INELASTIC_SHORTEN, seed)
                  for eps in s.restitutions if eps in STRONGLY_INELASTIC for f in s.forces for seed in s.seeds]


def finite_size_tasks(s: SweepSettings) -> list[Task]:
    """eps = 0.9 at large forces in 4 N disks for a quarter of the time (the same cost per run)."""
    return [_task(PACKING_FRACTION, REFERENCE_RESTITUTION, f, 4 * s.particles, s.duration / 4, s.equilibration, seed)
            for f in s.finite_size_forces for seed in s.seeds]


def density_tasks(s: SweepSettings) -> list[Task]:
    """eps = 0.9 at lower packing fractions and large forces (the sqrt(F) law against density)."""
    return [_task(phi, REFERENCE_RESTITUTION, f, s.particles, s.duration, s.equilibration, seed)
            for phi in s.densities for f in s.density_forces for seed in s.seeds]


def bare_friction_tasks(s: SweepSettings) -> list[Task]:
    """eps = 0.9, phi = 0.8 at other bare frictions and large forces (independence of zeta0)."""
    return [_task(PACKING_FRACTION, REFERENCE_RESTITUTION, f, s.particles, s.duration, s.equilibration, seed, z0)
            for z0 in s.bare_frictions for f in s.large_forces for seed in s.seeds]


# ---------------------------------------------------------------- extensions
@dataclass(frozen=True)
class ExtraRunsSettings:
    """Extra runs of ``run_time`` at one host (phi 0.8, zeta0 1, ``particles`` disks): ``counts``
    maps (eps, F) to a number of runs, seeds ``seed_base`` + 1, + 2, ..."""

    counts: dict
    particles: int
    run_time: float
    equilibration: float
    seed_base: int


def extra_runs_tasks(s: ExtraRunsSettings) -> list[Task]:
    return [_task(PACKING_FRACTION, eps, f, s.particles, s.run_time, s.equilibration, s.seed_base + k)
            for (eps, f), count in s.counts.items() for k in range(1, count + 1)]


#: small_force: long runs at small F merged time-weighted with the friction sweep's runs, for 5 %
#: error bars: a relative error e after T time units needs T (e / 0.05)^2, each count is that
#: estimate times 1.1-1.25 (report, "Error bars")
SMALL_FORCE_RUN = 4000.0
SMALL_FORCE = ExtraRunsSettings(
    counts={(0.7, 20.0): 2, (0.1, 50.0): 1, (0.1, 20.0): 7, (0.1, 10.0): 2, (0.7, 5.0): 18, (0.7, 10.0): 17,
            (0.1, 5.0): 7, (0.9, 10.0): 25, (0.9, 5.0): 39, (0.9, 20.0): 2, (0.9, 50.0): 1, (0.1, 2.0): 34,
            (0.9, 2.0): 170, (0.7, 2.0): 106, (0.7, 1.0): 177, (0.9, 1.0): 250},
    particles=FULL.particles, run_time=SMALL_FORCE_RUN, equilibration=FULL.equilibration, seed_base=100)
#: small_box: N = 250 at F = 5 for every eps, against the N = 1000 friction there (the host drifts
#: with the intruder: the small-force friction depends on N; report, finite-size section)
SMALL_BOX_PARTICLES = 250
SMALL_BOX_FORCE = 5.0
SMALL_BOX_RUNS = {0.9: 10, 0.7: 8, 0.1: 4}
SMALL_BOX = ExtraRunsSettings(counts={(eps, SMALL_BOX_FORCE): n for eps, n in SMALL_BOX_RUNS.items()},
                              particles=SMALL_BOX_PARTICLES, run_time=SMALL_FORCE_RUN,
                              equilibration=FULL.equilibration, seed_base=200)


@dataclass(frozen=True)
class LargeForceSettings:
    """The large-force limit in growing boxes: phi = 0.8, zeta0 = 1, one run per (eps, F, N). Its
    N = 1000 runs are state points of the friction sweep too (at its restitutions): friction.csv
    combines them with that sweep's runs there, time-weighted."""

    restitutions: tuple[float, ...] = (0.9, 0.1)
    forces: tuple[float, ...] = (250.0, 500.0, 1000.0, 2000.0, 5000.0, 10000.0, 20000.0)
    sizes: tuple[int, ...] = (1000, 4000, 16000)
    #: the largest box, at a few forces and restitutions only (cost)
    huge: int = 64000
    huge_forces: tuple[float, ...] = (1000.0, 5000.0, 20000.0)
    huge_restitutions: tuple[float, ...] = (0.9,)
    equilibration: float = 15.0
    seed: int = 301
    #: time per run for a 1 percent friction error (the N = 1000 errors, which hardly depend on N) at
    #: F = 250, 500, >= 1000; every restitution runs these unless ``longer`` names it
    durations: tuple[float, float, float] = (300.0, 100.0, 50.0)
    #: restitutions whose friction scatters more (eps = 0.1), with their own durations
    longer: dict = field(default_factory=lambda: {0.1: (350.0, 110.0, 55.0)})
    #: (eps, N, F_from): the points at that eps and N with F >= F_from are left out (cost)
    dropped: tuple = ((0.1, 16000, 0.0), (0.1, 4000, 5000.0), (0.9, 64000, 20000.0))

    def duration(self, eps: float, force: float) -> float:
        d = self.longer.get(eps, self.durations)
        return d[0] if force < 500.0 else d[1] if force < 1000.0 else d[2]


LARGE_FORCE = LargeForceSettings()
LARGE_FORCE_QUICK = LargeForceSettings(restitutions=(0.9,), forces=(1000.0, 5000.0), sizes=(256, 1024),
                                       huge=0, huge_forces=(), equilibration=5.0, dropped=(),
                                       durations=(10.0, 10.0, 10.0), longer={})


def large_force_tasks(s: LargeForceSettings) -> list[Task]:
    """The large_force sweep, cheapest first (``task_seconds``: a killed sweep has the cheap points)."""
    points = [(eps, f, n) for eps in s.restitutions for n in s.sizes for f in s.forces]
    points += [(eps, f, s.huge) for eps in s.huge_restitutions for f in s.huge_forces if s.huge]
    points = [(eps, f, n) for eps, f, n in points
              if not any(eps == e and n == m and f >= f0 for e, m, f0 in s.dropped)]
    tasks = [_task(PACKING_FRACTION, eps, f, n, s.duration(eps, f), s.equilibration, s.seed) for eps, f, n in points]
    return sorted(tasks, key=task_seconds)


@dataclass(frozen=True)
class DiluteHostSettings:
    """The dilute hosts of the density sweep in boxes of 4, 16 and (at the smaller forces) 64 times
    the disks: eps = 0.9, zeta0 = 1, one run per (phi, F, N)."""

    packing_fractions: tuple[float, ...] = (0.05, 0.2)
    forces: tuple[float, ...] = (250.0, 1000.0, 5000.0, 20000.0)
    sizes: tuple[int, ...] = (4000, 16000)
    huge: int = 64000
    huge_forces: tuple[float, ...] = (250.0, 1000.0)
    restitution: float = REFERENCE_RESTITUTION
    equilibration: float = 10.0
    seed: int = 401
    #: simulated time per run: F = 250, F >= 1000
    durations: tuple[float, float] = (200.0, 120.0)


DILUTE_HOST = DiluteHostSettings()
DILUTE_HOST_QUICK = DiluteHostSettings(packing_fractions=(0.05,), forces=(1000.0,), sizes=(1024,), huge=0,
                                       huge_forces=(), equilibration=3.0, durations=(10.0, 10.0))


def dilute_host_tasks(s: DiluteHostSettings) -> list[Task]:
    """The dilute_host sweep, smallest boxes first (a killed sweep has the complete N series of the
    cheap sizes)."""
    points = [(n, phi, f) for n in s.sizes for phi in s.packing_fractions for f in s.forces]
    points += [(s.huge, phi, f) for phi in s.packing_fractions for f in s.huge_forces if s.huge]
    return [_task(phi, s.restitution, f, n, s.durations[0] if f < 1000.0 else s.durations[1],
                  s.equilibration, s.seed) for n, phi, f in points]


@dataclass(frozen=True)
class BareFrictionLargeSettings:
    """The bare_friction sweep's points (other zeta0, large forces) in the large_force sweep's boxes."""

    bare_frictions: tuple[float, ...]
    forces: tuple[float, ...]
    sizes: tuple[int, ...]
    duration: float
    equilibration: float
    seed: int


BARE_FRICTION_LARGE = BareFrictionLargeSettings((0.5, 2.0), (1000.0, 5000.0), (4000, 16000), 50.0, 15.0, 501)
BARE_FRICTION_LARGE_QUICK = BareFrictionLargeSettings((2.0,), (1000.0,), (1024,), 10.0, 5.0, 501)


def bare_friction_large_tasks(s: BareFrictionLargeSettings) -> list[Task]:
    """The bare_friction_large sweep, smallest boxes first."""
    return [_task(PACKING_FRACTION, REFERENCE_RESTITUTION, f, n, s.duration, s.equilibration, s.seed, z0)
            for n in s.sizes for z0 in s.bare_frictions for f in s.forces]


# ---------------------------------------------------------------- the track sweep
@dataclass(frozen=True)
class PlannedPoint:
    """A host (phi, eps, zeta0), force F, N disks, runs of ``duration`` after ``equilibration``."""

    phi: float
    eps: float
    zeta0: float
    force: float
    particles: int
    duration: float
    equilibration: float


@dataclass(frozen=True)
class TrackPoint(PlannedPoint):
    """One run of the track sweep (equilibration 0: a switch-on run, measured from the moment the
    pull starts), pulled along ``pull_slope`` (the golden slope, or ``AXIAL_SLOPE``: along x), with
    ``seed``."""

    seed: int = 0
    pull_slope: float = GOLDEN_SLOPE
    measure: tuple[str, ...] = ()
    intruder: bool = True

    def point(self) -> StatePoint:
        return StatePoint(self.phi, self.eps, self.zeta0, self.force, self.particles, self.pull_slope)


#: the track sweep's two pull directions: along x, along the golden slope
DIRECTIONS = (AXIAL_SLOPE, GOLDEN_SLOPE)
#: block length of the track sweep's runs (the intruder's path at the block ends, laps of ~1-10 time units)
TRACK_BLOCK_TIME = 0.1


#: the track sweep's hosts (phi, eps, zeta0): the main one, and the main one at the campaign's
#: least elastic restitution
MAIN_HOST = (PACKING_FRACTION, REFERENCE_RESTITUTION, BARE_FRICTION)
INELASTIC_HOST = (PACKING_FRACTION, min(RESTITUTIONS), BARE_FRICTION)
#: the seed of a track-sweep point's first run; a point's further runs take the next seeds (the
#: switch-on runs, the maps twin along x and the viscosity run have their own: 611-613, 621-622, 631, 641)
TRACK_SEED = 601


def _track_points(quick: bool) -> list[TrackPoint]:
    """The track sweep: the large-force friction without the intruder's own track.

    Dense host (phi 0.8, eps 0.9, zeta0 1) pulled along the golden slope at F = 1000, 5000, 20000 in
    N = 4000, 16000 and (F <= 5000) 64000 disks, F = 2000, 10000 at N = 16000; along x at N = 64000,
    F = 5000 for 200 time units (the control); switch-on runs (no equilibration: the pull starts in
    the host at T = 1) along x and tilted at N = 16000 (3 seeds) and 64000 (2 seeds); eps = 0.1 at
    N = 4000, 16000; dilute hosts (phi 0.05, 0.2) and zeta0 = 0.5, 2 at N = 16000. Run lengths for
    ~1 % friction errors from the large_force runs (F >= 5000: 0.5 % after 50 time units at
    N = 16000, 1.0 % after 200 at N = 64000); cheapest first within each group. The N = 64000,
    F = 5000 pair (tilted, two seeds) and an along-x run there carry maps of the host; one host-only
    run at F = 0 (N = 4000, 1000 time units) records the transverse current for the viscosity."""
    if quick:
        return [TrackPoint(*MAIN_HOST, 1000.0, 256, 10.0, 3.0, TRACK_SEED),
                TrackPoint(*MAIN_HOST, 1000.0, 256, 10.0, 3.0, TRACK_SEED, pull_slope=AXIAL_SLOPE),
                TrackPoint(*MAIN_HOST, 1000.0, 256, 5.0, 0.0, 611)]
    dense = [TrackPoint(*MAIN_HOST, f, n, 50.0, 15.0, TRACK_SEED)
             for n, f in ((4000, 1000.0), (4000, 5000.0), (16000, 1000.0), (16000, 2000.0), (16000, 5000.0),
                          (16000, 10000.0))]
    dense += [TrackPoint(*MAIN_HOST, 1000.0, 64000, 70.0, 20.0, TRACK_SEED)]
    axial = [TrackPoint(*MAIN_HOST, 5000.0, 64000, 200.0, 15.0, TRACK_SEED, pull_slope=AXIAL_SLOPE)]
    switch_on = [TrackPoint(*MAIN_HOST, 5000.0, 16000, 15.0, 0.0, s, pull_slope=t) for t in DIRECTIONS
                 for s in (611, 612, 613)]
    switch_on += [TrackPoint(*MAIN_HOST, 5000.0, 64000, 30.0, 0.0, s, pull_slope=t) for t in DIRECTIONS
                  for s in (621, 622)]
    # the decisive box, tilted, with maps of the host (two seeds), and its along-x twin with maps
    decisive = [TrackPoint(*MAIN_HOST, 5000.0, 64000, 100.0, 20.0, s, measure=("maps",))
                for s in (TRACK_SEED, TRACK_SEED + 1)]
    decisive += [TrackPoint(*MAIN_HOST, 5000.0, 64000, 40.0, 15.0, 631, pull_slope=AXIAL_SLOPE, measure=("maps",))]
    # the host's viscosity: its transverse current at F = 0, no intruder
    viscosity = [TrackPoint(*MAIN_HOST, 0.0, 4000, 1000.0, 30.0, 641, pull_slope=AXIAL_SLOPE, intruder=False,
                            measure=("transverse_current",))]
    others = [TrackPoint(phi, REFERENCE_RESTITUTION, BARE_FRICTION, f, 16000, 60.0, 10.0, TRACK_SEED)
              for phi in DILUTE_HOST.packing_fractions for f in (1000.0, 5000.0)]
    others += [TrackPoint(PACKING_FRACTION, REFERENCE_RESTITUTION, z0, 5000.0, 16000, 50.0, 15.0, TRACK_SEED)
               for z0 in (0.5, 2.0)]
    inelastic = [TrackPoint(*INELASTIC_HOST, f, n, 25.0, 8.0, TRACK_SEED)
                 for n in (4000, 16000) for f in (1000.0, 5000.0)]
    heavy = [TrackPoint(*MAIN_HOST, 20000.0, n, 40.0, 10.0, TRACK_SEED) for n in (4000, 16000)]
    # a third box at F = 20000, so that its limit can be justified (three sizes) and the exponent
    # taken between limits above the crossover
    heavy += [TrackPoint(*MAIN_HOST, 20000.0, 64000, 30.0, 15.0, TRACK_SEED)]
    heavy += [TrackPoint(*INELASTIC_HOST, 20000.0, n, 20.0, 8.0, TRACK_SEED) for n in (4000, 16000)]
    # more seeds where one run was not enough: phi 0.2, F 5000 (6.3 % error, above the 5 % target)
    # and eps 0.1, F 5000, N 4000 (its run failed the stationarity test)
    # (its three seeds scatter far beyond their own errors, 29.8, 41.6, 32.6: 12 more)
    more = [TrackPoint(0.2, REFERENCE_RESTITUTION, BARE_FRICTION, 5000.0, 16000, 60.0, 10.0, s)
            for s in range(TRACK_SEED + 1, TRACK_SEED + 15)]
    more += [TrackPoint(*INELASTIC_HOST, 5000.0, 4000, 25.0, 8.0, TRACK_SEED + 1)]
    return dense + axial + switch_on + decisive + viscosity + others + inelastic + heavy + more


def _task(phi, eps, force, n, duration, equilibration, seed, bare_friction=BARE_FRICTION, **extra) -> Task:
    """A simulation task with *every* simulator parameter spelled out (defaults included, except
    the optional ones at their defaults, ``SimulationParameters.to_dict``), so a later change of a
    default cannot silently reuse runs made with the old one. ``extra``: other simulator parameters."""
    from microrheology.simulator import SimulationParameters

    p = SimulationParameters(packing_fraction=float(phi), restitution=float(eps),
                             bare_friction=float(bare_friction), driving_temperature="auto",
                             force=float(force), particles=int(n), duration=float(duration),
                             equilibration=float(equilibration), **extra)
    params = p.to_dict()
    params.pop("seed")
    return Task("simulate", params, int(seed))


def run_seconds(parameters: dict, seed: int, model=None) -> float:
    """The estimated seconds of one run by the one cost model (``simulator.cost.seconds``: its
    events x seconds per event, from ``model``'s run records, the committed campaign's unless
    given): what the plan sorts by and the status prices what is left with."""
    from microrheology.simulator import SimulationParameters, cost

    return cost.seconds(SimulationParameters.from_dict(parameters, seed=seed), model)[0]


def task_seconds(task: Task, model=None) -> float:
    """The estimated seconds of one task of the plan (``run_seconds``)."""
    return run_seconds(task.parameters, task.seed, model)


def track_points_tasks(points: list[TrackPoint]) -> list[Task]:
    """The tasks of track-sweep points (a run along x has no ``pull_slope`` in its key)."""
    return [_task(t.phi, t.eps, t.force, t.particles, t.duration, t.equilibration, t.seed, t.zeta0,
                  block_time=TRACK_BLOCK_TIME, measure=t.measure, intruder=t.intruder,
                  **({} if t.point().is_axial() else {"pull_slope": t.pull_slope}))
            for t in points]


# ---------------------------------------------------------------- the large-force asymptote
#: The ballistic scaling zeta = sqrt(F) Phi(x), x = zeta0 / sqrt(F) (report, "The large-force
#: asymptote"): lowering zeta0 at fixed F reaches the x of a force (1 / zeta0)^2 times larger.
LADDER_FORCE = 5000.0
#: zeta0 = 0.125 at F = 5000 is x = 0.00177, the x of F = 320000 at zeta0 = 1
LADDER_BARE_FRICTIONS = (2.0, 0.5, 0.25, 0.125)
#: equilibration of a ladder run: at least the large-force runs' 15 time units, and 3 intruder
#: velocity relaxation times m_0 / zeta0 (3 m_0 / zeta0 = 12 / zeta0, 9 host relaxation times <m> / zeta0: the whole
#: host drifts with the pull at u = (F / zeta0 - V) / (N - 1), set up on the bare-friction time)
LADDER_RELAXATION_TIMES = 3.0


#: the boxes of the slow equal-x pair (F / 4, zeta0 / 2 against F, zeta0): enough for its own N -> infinity limit
SLOW_PAIR_SIZES = (4000, 16000, 64000)


def ladder_equilibration(bare_friction: float) -> float:
    from microrheology.system import M_INTRUDER

    return max(15.0, LADDER_RELAXATION_TIMES * M_INTRUDER / bare_friction)


def _ladder_points(quick: bool) -> list[TrackPoint]:
    """The zeta0 ladder: phi 0.8, eps 0.9, F = 5000 tilted, zeta0 = 0.25, 0.125 at N = 16000 (0.5, 1, 2
    are in the track sweep) and 0.5, 0.25, 0.125, 2 at N = 64000 (1 is there); one eps = 0.1 point
    (zeta0 0.25, N 16000: does Phi depend on eps?); two equal-x pairs, zeta0 = 0.5 at 4 F (N 16000) and
    at F / 4 (N 4000, 16000, 64000: a limit of its own). Durations: the tilted runs' 0.55 % after 50 time
    units at N = 16000 and 0.35 % after 100 at N = 64000 give ~0.7 % and ~0.6 % (targets 1.2 %, 2 %)."""
    if quick:
        return [TrackPoint(0.8, 0.9, 0.5, 1000.0, 256, 5.0, ladder_equilibration(0.5), 701)]
    points = [TrackPoint(0.8, 0.9, z0, LADDER_FORCE, 16000, 40.0, ladder_equilibration(z0), 701)
              for z0 in (0.25, 0.125)]
    points += [TrackPoint(0.8, 0.9, z0, LADDER_FORCE, 64000, 30.0, ladder_equilibration(z0), 701)
               for z0 in LADDER_BARE_FRICTIONS]
    points += [TrackPoint(0.8, 0.1, 0.25, LADDER_FORCE, 16000, 25.0, ladder_equilibration(0.25), 701)]
    # the same x as zeta0 = 0.25 at F = 5000 from a force four times larger: zeta(4F, 2 zeta0) = 2 zeta(F, zeta0)?
    points += [TrackPoint(0.8, 0.9, 0.5, 4 * LADDER_FORCE, 16000, 30.0, ladder_equilibration(0.5), 701)]
    # the same x as zeta0 = 1 at F = 5000 from a force four times smaller, at half the intruder's speed:
    # the F = 1000, zeta0 = 1 limit lies off the line through the others; is V ~ 20 too slow for the scaling?
    points += [TrackPoint(0.8, 0.9, 0.5, LADDER_FORCE / 4, n, 40.0 if n < 64000 else 30.0, ladder_equilibration(0.5),
                          701) for n in SLOW_PAIR_SIZES]
    return points


def _track_free_points(quick: bool) -> list[TrackPoint]:
    """Boxes whose tilted runs stay clear of their own track: N = 256000 at F = 20000 and 5000 (one
    seed each; the straight golden path needs ~L^2 / (sqrt 5 w) ~ 4e4 length units to come within a
    track width w = 14 of itself there, the runs travel ~3000-4500) and a second seed at N = 64000,
    F = 20000. The heaviest first: one worker carries it while the other does the rest."""
    if quick:
        return [TrackPoint(0.8, 0.9, 1.0, 5000.0, 1024, 5.0, 3.0, 702)]
    return [TrackPoint(0.8, 0.9, 1.0, 20000.0, 256000, 20.0, 15.0, 701),
            TrackPoint(0.8, 0.9, 1.0, 5000.0, 256000, 30.0, 20.0, 701),
            TrackPoint(0.8, 0.9, 1.0, 20000.0, 64000, 30.0, 15.0, 602)]


#: The dilute hosts' lane: at phi = 0.2 the friction of the dilute runs rises over many laps after
#: their 10 time units of equilibration (v / <v> 0.80 -> 1.08 over the eighths of 120 time units at
#: F = 1000, N = 16000 along x, levelling after ~60; 0.84 -> 1.11 still rising at 70 at F = 5000 tilted;
#: the host's temperature rises with it). The reruns equilibrate DILUTE_EQUILIBRATION, over twice the
#: longest levelling seen, and measure as long again.
DILUTE_EQUILIBRATION = 150.0
DILUTE_DURATION = 150.0
DILUTE_SEEDS = (701, 702)


def _dilute_lane_points(quick: bool) -> list[TrackPoint]:
    """The phi = 0.05 and 0.2 points at F >= 1000 in their largest boxes, rerun after the lane's
    equilibration: along x at F = 1000 (N = 64000), 5000 and 20000 (N = 16000), tilted at F = 1000 and
    5000 (N = 16000), two seeds each. They supersede the dilute_host / track runs at those points."""
    if quick:
        return [TrackPoint(0.2, 0.9, 1.0, 1000.0, 1024, 5.0, 5.0, 701, pull_slope=AXIAL_SLOPE)]
    axial = [(1000.0, 64000), (5000.0, 16000), (20000.0, 16000)]
    tilted = [(1000.0, 16000), (5000.0, 16000)]
    return [TrackPoint(phi, 0.9, 1.0, f, n, DILUTE_DURATION, DILUTE_EQUILIBRATION, seed, pull_slope=t)
            for t, points in ((GOLDEN_SLOPE, tilted), (AXIAL_SLOPE, axial)) for f, n in points
            for phi in (0.05, 0.2) for seed in DILUTE_SEEDS]


# ---------------------------------------------------------------- top-ups of points above the error target
@dataclass(frozen=True)
class TopUp(PlannedPoint):
    """More runs at a state point that is above the 5 % error target (``above_error_target``): the
    point's own run length, equilibration and parameters, new ``seeds``."""

    seeds: tuple[int, ...] = ()


#: state points above the 5 % error target (``campaign --status``: the dilute hosts' single runs
#: scatter), each with 1.25 times the runs the status said would bring it under 5 %, rounded up
TOP_UP = (TopUp(0.05, 0.9, 1.0, 1000.0, 1000, 200.0, 50.0, (3, 4, 5)),
          TopUp(0.05, 0.9, 1.0, 1000.0, 4000, 120.0, 10.0, (402, 403)),
          TopUp(0.05, 0.9, 1.0, 5000.0, 4000, 120.0, 10.0, (402, 403, 404)),
          TopUp(0.05, 0.9, 1.0, 20000.0, 16000, 120.0, 10.0, (402, 403)),
          TopUp(0.2, 0.9, 1.0, 250.0, 4000, 200.0, 10.0, (402, 403)),
          TopUp(0.2, 0.9, 1.0, 1000.0, 4000, 120.0, 10.0, (402, 403)),
          TopUp(0.2, 0.9, 1.0, 1000.0, 16000, 120.0, 10.0, (402, 403)),
          TopUp(0.2, 0.9, 1.0, 5000.0, 4000, 120.0, 10.0, (402, 403)),
          TopUp(0.2, 0.9, 1.0, 20000.0, 16000, 120.0, 10.0, (402, 403)),
          TopUp(0.8, 0.1, 1.0, 5.0, 250, 4000.0, 50.0, (205, 206, 207)),
          TopUp(0.8, 0.7, 1.0, 50.0, 1000, 200.0, 50.0, (3, 4)),
          TopUp(0.8, 0.9, 1.0, 20.0, 1000, 4000.0, 50.0, tuple(range(103, 111))))
#: the second round: the 4 of them still above the target after the first (the dilute points'
#: first runs underestimated their scatter), 1.4 times the runs ``campaign --status`` then named
TOP_UP += (TopUp(0.05, 0.9, 1.0, 1000.0, 1000, 200.0, 50.0, tuple(range(6, 13))),
           TopUp(0.05, 0.9, 1.0, 5000.0, 4000, 120.0, 10.0, tuple(range(405, 410))),
           TopUp(0.2, 0.9, 1.0, 1000.0, 4000, 120.0, 10.0, (404, 405)),
           TopUp(0.2, 0.9, 1.0, 1000.0, 16000, 120.0, 10.0, tuple(range(404, 411))))


def top_up_tasks(points: tuple[TopUp, ...]) -> list[Task]:
    return [_task(t.phi, t.eps, t.force, t.particles, t.duration, t.equilibration, seed, t.zeta0)
            for t in points for seed in t.seeds]


# ---------------------------------------------------------------- the registry
@dataclass(frozen=True)
class Sweep:
    """A named sweep: ``build(settings)`` gives its tasks; ``full`` and ``quick`` settings (quick None:
    not in the QUICK campaign); ``core``: part of the campaign proper (Figs. 2, 3, the claims)."""

    name: str
    summary: str
    build: Callable[[Any], list[Task]]
    full: Any
    quick: Any = None
    core: bool = False

    def tasks(self, quick: bool = False) -> list[Task]:
        settings = self.quick if quick else self.full
        return [] if settings is None else self.build(settings)


SWEEPS: tuple[Sweep, ...] = (
    Sweep("friction", "phi 0.8, eps 0.9/0.7/0.1, F 0.5-5000, N 1000 (Figs. 2, 3)", friction_tasks, FULL, QUICK, True),
    Sweep("finite_size", "eps 0.9, F 250, 5000 at 4 N", finite_size_tasks, FULL, QUICK, True),
    Sweep("density", "eps 0.9 at phi 0.5, 0.2, 0.05, large F", density_tasks, FULL, QUICK, True),
    Sweep("bare_friction", "eps 0.9 at zeta0 0.5, 2, large F", bare_friction_tasks, FULL, QUICK, True),
    Sweep("small_force", "long runs at 1 <= F <= 50 for 5 % errors", extra_runs_tasks, SMALL_FORCE),
    Sweep("small_box", "N = 250 at F = 5 (the drifting host)", extra_runs_tasks, SMALL_BOX),
    Sweep("large_force", "phi 0.8, F 250-20000 at N 1000-64000", large_force_tasks, LARGE_FORCE, LARGE_FORCE_QUICK),
    Sweep("dilute_host", "phi 0.05, 0.2 at N 4000-64000", dilute_host_tasks, DILUTE_HOST, DILUTE_HOST_QUICK),
    Sweep("bare_friction_large", "zeta0 0.5, 2 at N 4000, 16000", bare_friction_large_tasks, BARE_FRICTION_LARGE,
          BARE_FRICTION_LARGE_QUICK),
    Sweep("track", "the tilted pull, switch-on runs, maps, viscosity", track_points_tasks,
          _track_points(False), _track_points(True)),
    Sweep("top_up", "more runs at the points above the 5 % error target", top_up_tasks, TOP_UP),
    Sweep("zeta0_ladder", "F 5000 tilted at zeta0 0.125-2, N 16000, 64000 (the asymptote)", track_points_tasks,
          _ladder_points(False), _ladder_points(True)),
    Sweep("track_free", "tilted N = 256000 at F 5000, 20000; a second seed at N 64000", track_points_tasks,
          _track_free_points(False), _track_free_points(True)),
    Sweep("dilute_lane", "phi 0.05, 0.2 at F >= 1000 rerun after the lane's equilibration", track_points_tasks,
          _dilute_lane_points(False), _dilute_lane_points(True)),
)
SWEEP_NAMES = tuple(s.name for s in SWEEPS)
#: the campaign proper; the others are extensions. ``make data SWEEPS="..."`` runs a selection.
CORE_SWEEPS = tuple(s.name for s in SWEEPS if s.core)


def track_tasks(quick: bool = False) -> list[Task]:
    """The track sweep's tasks."""
    return next(s for s in SWEEPS if s.name == "track").tasks(quick)


def plan(quick: bool = False) -> dict[str, list[Task]]:
    """The named sweeps of the campaign (``quick``: the reduced version), in registry order."""
    return {s.name: s.tasks(quick) for s in SWEEPS}


#: sweeps whose runs supersede the earlier runs at their state points with a shorter equilibration
#: (``tables.superseded_runs``): the dilute hosts rerun after the lane has built up
SUPERSEDING_SWEEPS = ("dilute_lane",)


def superseding_keys(plan: dict) -> set[str]:
    """The content keys of the tasks of ``plan`` (``plan(quick)``) in ``SUPERSEDING_SWEEPS``."""
    return {t.key() for name in SUPERSEDING_SWEEPS for t in plan.get(name, ())}


def main_sweep(rows: Iterable, restitution: float | None = None) -> list:
    """The main sweep of Fig. 3 in friction-table rows (``tables.read_table``): phi = 0.8, zeta0 = 1,
    N = ``FULL.particles``, pulled along x, sorted by force; ``restitution`` keeps one eps (all if None)."""
    match = {"packing_fraction": PACKING_FRACTION, "bare_friction": BARE_FRICTION, "particles": FULL.particles}
    if restitution is not None:
        match["restitution"] = restitution
    return select(rows, **match)


def main_sweep_records(records: Iterable[dict], restitution: float | None = None) -> list[dict]:
    """The run records (``tasks.load_valid``) of the main sweep's state points (as ``main_sweep``),
    sorted by force."""
    def main(p: StatePoint) -> bool:
        return (p.is_axial() and p.particles == FULL.particles and math.isclose(p.packing_fraction, PACKING_FRACTION)
                and math.isclose(p.bare_friction, BARE_FRICTION)
                and (restitution is None or math.isclose(p.restitution, restitution)))

    sel = [r for r in records if main(StatePoint.of(r["parameters"]))]
    return sorted(sel, key=lambda r: StatePoint.of(r["parameters"]).force)
