"""The simulation campaign behind Figs. 2 and 3: its named sweeps of state points and their status.

Sweeps (each a list of ``tasks.Task``):

* ``friction``   phi = 0.8, eps in {0.9, 0.7, 0.1}, zeta0 = 1, T = 1 at F = 0 ("auto" driving),
                 forces 0.5 ... 5000 (13 values incl. 1 and 250), two seeds each (Fig. 3); eps = 0.1
                 2x shorter runs (about ten times the collisions per time unit of eps = 0.9);
                 the runs at F = 1 and 250 also give the intruder correlators (Fig. 2).
* ``finite_size`` eps = 0.9, F = 250 and 5000 at N and 4 N (the wake of a fast intruder in a
                 periodic box).
* ``density``    eps = 0.9 at phi = 0.5, 0.2, 0.05 and large forces (sqrt(F) law vs density,
                 kinetic theory and Boltzmann drag).
* ``bare_friction`` eps = 0.9, phi = 0.8, zeta0 = 0.5 and 2 at large forces (independence of zeta0).
* ``small_force`` extra long runs at 2 <= F <= 50 (eps = 0.9, 0.7, 0.1), merged into the friction rows,
                 for 5 percent error bars there (``SMALL_FORCE_EXTRA``; full campaign only).
* ``small_box``  N = 250 instead of 1000 at F = 5 (all eps): the N dependence of the small-force
                 friction (``SMALL_BOX_RUNS``; full campaign only).
* ``large_force`` phi = 0.8, eps 0.9 and 0.1, F = 250 ... 20000 at N = 1000 ... 64000 (``LARGE_FORCE``).
* ``dilute_host`` phi = 0.05 and 0.2, eps = 0.9, F = 250 ... 20000 at N = 4000, 16000 and at
                 F = 250, 1000 N = 64000 (with the density sweep's N = 1000): the dilute hosts in boxes that cool to T = 1 (``DILUTE_HOST``).
* ``bare_friction_large`` the ``bare_friction`` points (zeta0 = 0.5, 2; F = 1000, 5000) at N = 4000
                 and 16000: zeta0 independence for N -> infinity (``BARE_FRICTION_LARGE``).

``plan(quick=False)`` returns the sweeps; ``quick=True`` is a reduced version (smaller N, shorter
runs, fewer forces) that runs in minutes and goes into a separate cache folder.
``plan_status`` says how far the cache is; ``tables`` reduces the cached runs to the committed
CSV tables. Units: R_s = m_s = 1, T = 1 at F = 0, time in R_s sqrt(m_s/T).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Iterable

from microrheology.campaign.point import BARE_FRICTION, PACKING_FRACTION
from microrheology.campaign.tables import POINT_KEYS, friction_rows, point_of
from microrheology.campaign.tasks import Task

SWEEP_NAMES = ("friction", "finite_size", "density", "bare_friction", "small_force", "small_box", "large_force",
               "dilute_host", "bare_friction_large", "track")
#: the campaign proper (Figs. 2, 3, the claims); ``small_force`` (5 percent error bars at small F),
#: ``small_box``, ``large_force``, ``dilute_host`` and ``bare_friction_large`` (the large-force limit in
#: bigger boxes) are extensions. ``make data SWEEPS="..."`` runs a selection.
CORE_SWEEPS = ("friction", "finite_size", "density", "bare_friction")
RESTITUTIONS = (0.9, 0.7, 0.1)
FORCES = (0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0, 250.0, 500.0, 1000.0, 2000.0, 5000.0)
CORRELATOR_FORCES = (1.0, 250.0)


@dataclass(frozen=True)
class SweepSettings:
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


SLOW_FORCE = 10.0
#: Small-force extension (full campaign only): extra runs of SMALL_FORCE_RUN time units, seeds
#: 101, 102, ..., merged time-weighted with the friction sweep's runs. A relative friction error e
#: after T time units needs T (e / 0.05)^2 for 5 percent; each count is that estimate (from the
#: point's own error, or the velocity noise at the nearest larger force) times 1.1-1.25. How each
#: count was sized is in the report (section "Simulation campaign", "Error bars").
SMALL_FORCE_RUN = 4000.0
SMALL_FORCE_EXTRA = {(0.7, 20.0): 2, (0.1, 50.0): 1, (0.1, 20.0): 7, (0.1, 10.0): 2,
                     (0.7, 5.0): 18, (0.7, 10.0): 17, (0.1, 5.0): 7, (0.9, 10.0): 25, (0.9, 5.0): 39,
                     (0.9, 20.0): 2, (0.9, 50.0): 1, (0.1, 2.0): 34,
                     (0.9, 2.0): 170, (0.7, 2.0): 106, (0.7, 1.0): 177,
                     (0.9, 1.0): 250}
#: Small-box check (full campaign only): N = SMALL_BOX_PARTICLES at F = SMALL_BOX_FORCE, runs of
#: SMALL_FORCE_RUN time units, seeds 201, 202, ..., against the N = 1000 friction there. Planned as a
#: cheaper route to F <= 2 (a quarter of the host, a quarter of the cost); the first ten runs
#: (eps 0.9: zeta 235 vs 664) showed instead how strongly the small-force friction depends on N:
#: momentum balance makes the whole host drift along F with mean velocity (F/zeta0 - v)/N_host
#: (report, finite-size section). Counts: enough for ~3 percent per eps at N = 250.
SMALL_BOX_PARTICLES = 250
SMALL_BOX_FORCE = 5.0
SMALL_BOX_RUNS = {0.9: 10, 0.7: 8, 0.1: 4}
STRONGLY_INELASTIC = (0.1,)  # restitutions run STRONGLY_INELASTIC_SHORTEN x shorter
STRONGLY_INELASTIC_SHORTEN = 2.0
FULL = SweepSettings(particles=1000, duration=200.0, slow_duration=600.0, equilibration=50.0,
                     seeds=(1, 2), forces=FORCES)
QUICK = SweepSettings(particles=256, duration=20.0, slow_duration=20.0, equilibration=10.0, seeds=(1,),
                      forces=(1.0, 250.0, 5000.0), restitutions=(0.9,), density_forces=(1000.0,),
                      densities=(0.2,), bare_frictions=(2.0,), large_forces=(1000.0,),
                      finite_size_forces=(250.0,))


@dataclass(frozen=True)
class LargeForceSettings:
    """The large-force limit in growing boxes: phi = 0.8, zeta0 = 1, one run per (eps, F, N)."""

    restitutions: tuple[float, ...] = (0.9, 0.1)
    forces: tuple[float, ...] = (250.0, 500.0, 1000.0, 2000.0, 5000.0, 10000.0, 20000.0)
    sizes: tuple[int, ...] = (1000, 4000, 16000)
    #: the largest box, at a few forces and restitutions only (cost)
    huge: int = 64000
    huge_forces: tuple[float, ...] = (1000.0, 5000.0, 20000.0)
    huge_restitutions: tuple[float, ...] = (0.9,)
    equilibration: float = 15.0
    seed: int = 301
    #: measured time per run for a 1 percent friction error, from the N = 1000 errors (which do not
    #: depend on N: 1.6 % after 10 time units at N = 16000, F = 5000): F = 250, 500, >= 1000
    durations: dict = field(default_factory=lambda: {0.9: (300.0, 100.0, 50.0), 0.1: (350.0, 110.0, 55.0)})
    #: (eps, N, F_from): the points at that eps and N with F >= F_from are left out, to keep the
    #: sweep near the issue's ~4 CPU h. Measured with 31 runs cached (2.53 CPU h), the 14 others
    #: were estimated at 13.4 CPU h; kept: eps 0.9 complete to N = 16000 plus N = 64000 at F = 1000
    #: and 5000 (the N -> infinity test, 1.94 CPU h). Dropped: eps 0.1 at N = 16000 (7.6 CPU h, a
    #: time unit costs ~6x eps 0.9's) and at N = 4000 from F = 5000 (1.65), N = 64000 at F = 20000 (2.2).
    dropped: tuple = ((0.1, 16000, 0.0), (0.1, 4000, 5000.0), (0.9, 64000, 20000.0))

    def duration(self, eps: float, force: float) -> float:
        d = self.durations[eps]
        return d[0] if force < 500.0 else d[1] if force < 1000.0 else d[2]


LARGE_FORCE = LargeForceSettings()
LARGE_FORCE_QUICK = LargeForceSettings(restitutions=(0.9,), forces=(1000.0, 5000.0), sizes=(256, 1024),
                                       huge=0, huge_forces=(), equilibration=5.0, dropped=(),
                                       durations={0.9: (10.0, 10.0, 10.0)})


def large_force_tasks(s: LargeForceSettings) -> list[Task]:
    """The large_force sweep, about cheapest first: a time unit at eps = 0.1 costs ~6 times one at
    eps = 0.9 (long-lasting contacts), so the order is by N times that factor, then by force."""
    points = [(eps, f, n) for eps in s.restitutions for n in s.sizes for f in s.forces]
    points += [(eps, f, s.huge) for eps in s.huge_restitutions for f in s.huge_forces if s.huge]
    points = [(eps, f, n) for eps, f, n in points
              if not any(eps == e and n == m and f >= f0 for e, m, f0 in s.dropped)]
    points.sort(key=lambda p: (p[2] * (6 if p[0] < 0.5 else 1), p[1]))
    return [_task(PACKING_FRACTION, eps, f, n, s.duration(eps, f), s.equilibration, s.seed) for eps, f, n in points]


@dataclass(frozen=True)
class DiluteHostSettings:
    """The dilute hosts of the density sweep (N = 1000, where the pull heats the box to T ~ 6 ... 600)
    in boxes of 4, 16 and 64 times the disks: eps = 0.9, zeta0 = 1, one run per (phi, F, N).

    Measured before planning (N = 1000 ... 16000, 20-60 time units, phi = 0.05): ~4e-5 CPU s per
    disk and time unit (the driving kicks dominate), relative friction errors of ~3 % after 60 time
    units at F = 250 and ~6 % after 20 at F = 5000, so ~2 % after ``durations``; the whole sweep
    ~1 CPU h. The heating bound puts N = 64000 within ~10 % of T = 1 at F = 250 only. Measured with
    the 16 runs up to N = 16000 cached: the errors came out at 2-9 %, and an N = 64000 run costs
    ~0.2 CPU h, so the largest box is kept at F = 250 and 1000 only (``huge_forces``), where the
    box nears T = 1; F = 5000, 20000 at N = 64000 (~0.8 CPU h) were left out for time."""

    packing_fractions: tuple[float, ...] = (0.05, 0.2)
    forces: tuple[float, ...] = (250.0, 1000.0, 5000.0, 20000.0)
    sizes: tuple[int, ...] = (4000, 16000)
    huge: int = 64000
    huge_forces: tuple[float, ...] = (250.0, 1000.0)
    restitution: float = 0.9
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


#: (zeta0 values, forces, sizes, duration, equilibration, seed): the bare_friction sweep's points in
#: the large_force sweep's boxes and run lengths (its N = 4000 and 16000 runs at zeta0 = 1, F = 1000
#: and 5000 took ~110-660 CPU s for 0.5-0.8 % friction errors; ~0.8 CPU h for the 8 runs)
BARE_FRICTION_LARGE = ((0.5, 2.0), (1000.0, 5000.0), (4000, 16000), 50.0, 15.0, 501)
BARE_FRICTION_LARGE_QUICK = ((2.0,), (1000.0,), (1024,), 10.0, 5.0, 501)


def bare_friction_large_tasks(spec: tuple) -> list[Task]:
    """The bare_friction_large sweep, smallest boxes first."""
    z0s, forces, sizes, duration, equilibration, seed = spec
    return [_task(PACKING_FRACTION, 0.9, f, n, duration, equilibration, seed, z0)
            for n in sizes for z0 in z0s for f in forces]


@dataclass(frozen=True)
class TrackPoint:
    """One run of the track sweep: a host (phi, eps, zeta0), force F, N disks, measured ``duration``
    after ``equilibration`` (0: a switch-on run, measured from the moment the pull starts), pulled
    along the golden slope (``tilted``) or along x, with ``seed``."""

    phi: float
    eps: float
    zeta0: float
    force: float
    particles: int
    duration: float
    equilibration: float
    seed: int
    tilted: bool = True
    measure: tuple[str, ...] = ()
    intruder: bool = True


#: block length of the track sweep's runs (the intruder's path at the block ends, laps of ~1-10 time units)
TRACK_BLOCK_TIME = 0.1


def _track_points(quick: bool) -> list[TrackPoint]:
    """The track sweep (issue 22): the large-force friction without the intruder's own track.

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
        return [TrackPoint(0.8, 0.9, 1.0, 1000.0, 256, 10.0, 3.0, 601),
                TrackPoint(0.8, 0.9, 1.0, 1000.0, 256, 10.0, 3.0, 601, tilted=False),
                TrackPoint(0.8, 0.9, 1.0, 1000.0, 256, 5.0, 0.0, 611)]
    dense = [TrackPoint(0.8, 0.9, 1.0, f, n, 50.0, 15.0, 601)
             for n, f in ((4000, 1000.0), (4000, 5000.0), (16000, 1000.0), (16000, 2000.0), (16000, 5000.0),
                          (16000, 10000.0))]
    dense += [TrackPoint(0.8, 0.9, 1.0, 1000.0, 64000, 70.0, 20.0, 601)]
    axial = [TrackPoint(0.8, 0.9, 1.0, 5000.0, 64000, 200.0, 15.0, 601, tilted=False)]
    switch_on = [TrackPoint(0.8, 0.9, 1.0, 5000.0, 16000, 15.0, 0.0, s, tilted=t) for t in (False, True)
                 for s in (611, 612, 613)]
    switch_on += [TrackPoint(0.8, 0.9, 1.0, 5000.0, 64000, 30.0, 0.0, s, tilted=t) for t in (False, True)
                  for s in (621, 622)]
    # the decisive box, tilted, with maps of the host (two seeds), and its along-x twin with maps
    decisive = [TrackPoint(0.8, 0.9, 1.0, 5000.0, 64000, 100.0, 20.0, s, measure=("maps",)) for s in (601, 602)]
    decisive += [TrackPoint(0.8, 0.9, 1.0, 5000.0, 64000, 40.0, 15.0, 631, tilted=False, measure=("maps",))]
    # the host's viscosity: its transverse current at F = 0, no intruder
    viscosity = [TrackPoint(0.8, 0.9, 1.0, 0.0, 4000, 1000.0, 30.0, 641, tilted=False, intruder=False,
                            measure=("transverse_current",))]
    others = [TrackPoint(phi, 0.9, 1.0, f, 16000, 60.0, 10.0, 601) for phi in (0.05, 0.2) for f in (1000.0, 5000.0)]
    others += [TrackPoint(0.8, 0.9, z0, 5000.0, 16000, 50.0, 15.0, 601) for z0 in (0.5, 2.0)]
    inelastic = [TrackPoint(0.8, 0.1, 1.0, f, n, 25.0, 8.0, 601) for n in (4000, 16000) for f in (1000.0, 5000.0)]
    heavy = [TrackPoint(0.8, 0.9, 1.0, 20000.0, n, 40.0, 10.0, 601) for n in (4000, 16000)]
    heavy += [TrackPoint(0.8, 0.1, 1.0, 20000.0, n, 20.0, 8.0, 601) for n in (4000, 16000)]
    return dense + axial + switch_on + decisive + viscosity + others + inelastic + heavy


def track_tasks(quick: bool = False) -> list[Task]:
    """The track sweep's tasks (``_track_points``); a run along x has no ``pull_slope`` in its key."""
    from microrheology.track import GOLDEN_SLOPE

    return [_task(t.phi, t.eps, t.force, t.particles, t.duration, t.equilibration, t.seed, t.zeta0,
                  block_time=TRACK_BLOCK_TIME, measure=t.measure, intruder=t.intruder,
                  **({"pull_slope": GOLDEN_SLOPE} if t.tilted else {}))
            for t in _track_points(quick)]


def _task(phi, eps, force, n, duration, equilibration, seed, bare_friction=BARE_FRICTION, **extra) -> Task:
    """A simulation task with *every* simulator parameter spelled out (defaults included, except
    the optional ones at their defaults, ``SimulationParameters.to_dict``), so a later change of a
    default cannot silently reuse runs made with the old one. ``extra``: other simulator parameters."""
    from microrheology.simulator import SimulationParameters

    p = SimulationParameters(packing_fraction=float(phi), restitution=float(eps),
                             bare_friction=float(bare_friction), driving_temperature="auto",
                             pulling_force=float(force), particles=int(n), duration=float(duration),
                             equilibration=float(equilibration), **extra)
    params = p.to_dict()
    params.pop("seed")
    return Task("simulate", params, int(seed))


def plan(quick: bool = False) -> dict[str, list[Task]]:
    """The named sweeps of the campaign (``quick``: the reduced version)."""
    s = QUICK if quick else FULL

    def dur(force):
        return s.slow_duration if force < SLOW_FORCE else s.duration

    friction = [_task(PACKING_FRACTION, eps, f, s.particles, dur(f), s.equilibration, seed)
                for eps in s.restitutions if eps not in STRONGLY_INELASTIC
                for f in s.forces for seed in s.seeds]
    # eps = 0.1: long-lasting contacts make a time unit about ten times more expensive in
    # collisions than at eps = 0.9 (TC fraction 0.24 ... 0.57; report): shorter runs
    friction += [_task(PACKING_FRACTION, eps, f, s.particles, dur(f) / STRONGLY_INELASTIC_SHORTEN,
                       s.equilibration / STRONGLY_INELASTIC_SHORTEN, seed)
                 for eps in s.restitutions if eps in STRONGLY_INELASTIC for f in s.forces for seed in s.seeds]
    # 4x the particles for a quarter of the time: the same cost per run
    finite_size = [_task(PACKING_FRACTION, 0.9, f, 4 * s.particles, s.duration / 4, s.equilibration, seed)
                   for f in s.finite_size_forces for seed in s.seeds]
    density = [_task(phi, 0.9, f, s.particles, s.duration, s.equilibration, seed)
               for phi in s.densities for f in s.density_forces for seed in s.seeds]
    bare_friction = [_task(PACKING_FRACTION, 0.9, f, s.particles, s.duration, s.equilibration, seed, z0)
                     for z0 in s.bare_frictions for f in s.large_forces for seed in s.seeds]
    small_force = [] if quick else [
        _task(PACKING_FRACTION, eps, f, s.particles, SMALL_FORCE_RUN, s.equilibration, 100 + k)
        for (eps, f), count in SMALL_FORCE_EXTRA.items() for k in range(1, count + 1)]
    small_box = [] if quick else [
        _task(PACKING_FRACTION, eps, SMALL_BOX_FORCE, SMALL_BOX_PARTICLES, SMALL_FORCE_RUN, s.equilibration, 200 + k)
        for eps, count in SMALL_BOX_RUNS.items() for k in range(1, count + 1)]
    sweeps = {"friction": friction, "finite_size": finite_size, "density": density,
              "bare_friction": bare_friction, "small_force": small_force, "small_box": small_box,
              "large_force": large_force_tasks(LARGE_FORCE_QUICK if quick else LARGE_FORCE),
              "dilute_host": dilute_host_tasks(DILUTE_HOST_QUICK if quick else DILUTE_HOST),
              "bare_friction_large": bare_friction_large_tasks(BARE_FRICTION_LARGE_QUICK if quick else BARE_FRICTION_LARGE),
              "track": track_tasks(quick)}
    assert tuple(sweeps) == SWEEP_NAMES
    return sweeps



def main_sweep(rows: Iterable[dict], restitution: float | None = None) -> list[dict]:
    """The main sweep of Fig. 3 (phi = 0.8, zeta0 = 1, N = ``FULL.particles``), sorted by force.

    ``rows`` are friction-table rows, or run records (``tasks.load_valid``), matched on their
    ``parameters`` (force ``pulling_force``); ``restitution`` keeps one eps only (all if None)."""
    match = {"packing_fraction": PACKING_FRACTION, "bare_friction": BARE_FRICTION, "particles": FULL.particles}
    if restitution is not None:
        match["restitution"] = restitution

    def params(r):
        return r.get("parameters", r)

    def force(r):
        return r["parameters"]["pulling_force"] if "parameters" in r else r["force"]

    sel = [r for r in rows if all(math.isclose(float(params(r)[k]), float(v)) for k, v in match.items())]
    return sorted(sel, key=force)


def plan_status(plan: dict[str, list[Task]], records: Iterable[dict]) -> list[dict]:
    """How far the campaign ``plan`` is, per sweep and state point (phi, eps, zeta0, F, N).

    ``records`` are cached run records (``tasks.load_valid``; any with a ``key``). Each row:
    ``sweep``, the state point's parameters, ``planned`` and ``cached`` runs, ``cpu_hours`` spent
    (the runs' wall seconds) and ``cpu_hours_left``, an estimate: a missing run costs its size,
    N (duration + equilibration) particle-time units, times the wall seconds per particle-time
    unit of the cached runs most like it: of the same sweep, restitution and force, else the same
    sweep and restitution, else the same sweep, else (in any sweep of the plan) the same packing
    fraction, restitution and force, else the same packing fraction and restitution, else the same
    restitution, else nan (nothing to go by). Rows in plan order."""
    by_key = {r["key"]: r for r in records}

    def size(p):
        return p["particles"] * (p["duration"] + p["equilibration"])

    found = {name: [(t, by_key.get(t.key())) for t in ts] for name, ts in plan.items()}  # one key per task
    cached = [(name, r) for name, pairs in found.items() for _, r in pairs if r is not None]
    rates: dict[tuple, float] = {}

    def rate(name, phi, eps, force):
        """Seconds per particle-time unit of the cached runs most like (sweep, phi, eps, force)."""
        if (name, phi, eps, force) not in rates:
            rates[name, phi, eps, force] = math.nan
            for sweep, ph, e, f in ((name, None, eps, force), (name, None, eps, None), (name, None, None, None),
                                    (None, phi, eps, force), (None, phi, eps, None), (None, None, eps, None)):
                runs = [r for s, r in cached if (sweep is None or s == sweep)
                        and (ph is None or r["parameters"]["packing_fraction"] == ph)
                        and (e is None or r["parameters"]["restitution"] == e)
                        and (f is None or r["parameters"]["pulling_force"] == f)]
                if runs:
                    rates[name, phi, eps, force] = (sum(r["wall_seconds"] for r in runs)
                                                    / sum(size(r["parameters"]) for r in runs))
                    break
        return rates[name, phi, eps, force]

    rows = []
    for name, pairs in found.items():
        points: dict[tuple, dict] = {}
        for t, record in pairs:
            point = point_of(t.parameters)
            row = points.setdefault(point, dict(zip(POINT_KEYS, point), sweep=name, planned=0, cached=0,
                                                cpu_hours=0.0, cpu_hours_left=0.0))
            row["planned"] += 1
            if record is not None:
                row["cached"] += 1
                row["cpu_hours"] += record["wall_seconds"] / 3600
            else:
                row["cpu_hours_left"] += (size(t.parameters) * rate(name, t.parameters["packing_fraction"],
                                                                    t.parameters["restitution"],
                                                                    t.parameters["pulling_force"]) / 3600)
        rows += points.values()
    return rows


def status_report(plan: dict, records: list[dict], workers: int) -> str:
    """The text of ``--status``: per sweep the runs planned / cached and CPU hours spent / left,
    then every unfinished state point with its friction error so far (all cached runs of the point,
    any sweep, as in friction.csv)."""
    status = plan_status(plan, records)
    table = {tuple(r[k] for k in ("packing_fraction", "restitution", "bare_friction", "force", "particles",
                                  "pull_slope")): r
             for r in friction_rows([r for r in records if r["parameters"]["pulling_force"] > 0])}
    w = max([14] + [len(name) + 1 for name in plan])
    lines = [f"{'sweep':<{w}}{'planned':>8}{'cached':>8}{'CPU h':>9}{'CPU h left':>12}"]
    for name in plan:
        rows = [r for r in status if r["sweep"] == name]
        lines.append(f"{name:<{w}}{sum(r['planned'] for r in rows):>8}{sum(r['cached'] for r in rows):>8}"
                     f"{sum(r['cpu_hours'] for r in rows):>9.2f}{sum(r['cpu_hours_left'] for r in rows):>12.2f}")
    left = sum(r["cpu_hours_left"] for r in status)
    lines.append(f"{'all':<{w}}{sum(r['planned'] for r in status):>8}{sum(r['cached'] for r in status):>8}"
                 f"{sum(r['cpu_hours'] for r in status):>9.2f}{left:>12.2f}"
                 f"   (~{left / workers:.2f} h wall on {workers} worker(s))")
    todo = [r for r in status if r["cached"] < r["planned"]]
    if todo:
        lines.append("unfinished state points (friction error from all cached runs of the point):")
    for r in todo:
        point = tuple(r[k] for k in POINT_KEYS)
        row = table.get(point)
        err = (f"{100 * row['friction_error'] / row['friction']:.1f} %"
               if row and row["friction"] > 0 and math.isfinite(row["friction_error"]) else "n/a")
        lines.append(f"  {r['sweep']:<{w - 2}} phi {point[0]:g} eps {point[1]:g} zeta0 {point[2]:g} F {point[3]:g}"
                     f" N {point[4]}{' tilted' if point[5] else ''}: {r['cached']}/{r['planned']} runs, error {err},"
                     f" {r['cpu_hours_left']:.2f} CPU h left")
    return "\n".join(lines)


#: the campaign's error target (README): a relative friction error of at most 5 percent at F >= 2;
#: F < 2 is reported with the error it has
ERROR_TARGET = 0.05
ERROR_TARGET_FROM_FORCE = 2.0


def above_error_target(records: list[dict]) -> list[dict]:
    """The state points (friction.csv rows of ``records``) at F >= ERROR_TARGET_FROM_FORCE whose
    relative friction error exceeds ERROR_TARGET (or is undefined), each with what would bring it
    under: ``extra_time`` simulated time units (a relative error e after T time units needs
    T (e / target)^2), ``extra_runs`` of the point's longest run length, ``extra_cpu_hours`` at the
    point's own seconds per time unit (equilibration included)."""
    rows = friction_rows([r for r in records if r["parameters"]["pulling_force"] > 0])
    groups: dict[tuple, list[dict]] = {}
    for r in records:
        groups.setdefault(point_of(r["parameters"]), []).append(r)
    out = []
    for row in rows:
        if row["force"] < ERROR_TARGET_FROM_FORCE:
            continue
        rel = row["friction_error"] / row["friction"] if row["friction"] > 0 else math.inf
        if math.isfinite(rel) and rel <= ERROR_TARGET:
            continue
        runs = groups[tuple(row[k] for k in ("packing_fraction", "restitution", "bare_friction", "force",
                                             "particles", "pull_slope"))]
        length = max(r["parameters"]["duration"] for r in runs)
        eq = max(r["parameters"]["equilibration"] for r in runs)
        rate = sum(r["wall_seconds"] for r in runs) / sum(r["parameters"]["duration"] + r["parameters"]["equilibration"]
                                                        for r in runs)
        extra = row["simulated_time"] * ((rel / ERROR_TARGET) ** 2 - 1.0) if math.isfinite(rel) else math.nan
        n = math.ceil(extra / length) if math.isfinite(extra) else math.nan
        out.append(dict(row, relative_error=rel, extra_time=extra, extra_runs=n, run_length=length,
                        extra_cpu_hours=n * (length + eq) * rate / 3600 if math.isfinite(extra) else math.nan))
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
        lines.append(f"  phi {r['packing_fraction']:g} eps {r['restitution']:g} zeta0 {r['bare_friction']:g} "
                     f"F {r['force']:g} N {r['particles']}{' tilted' if r['pull_slope'] else ''}: friction "
                     f"{r['friction']:.4g} +- {r['friction_error']:.2g} ({err}), seeds {r['seeds']}; {more}")
    return "\n".join(lines)
