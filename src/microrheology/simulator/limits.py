"""What the simulator can honour: bounds on the inputs that follow from the model and from double
precision, checked by ``SimulationParameters.validate`` before anything is computed.

Each bound refuses only what cannot work, and says why:

* the clock: event times are absolute doubles, resolved to t 2^-52 at time t. The shortest time
  between events (the host's mean free time at its temperature, the intruder's at its velocity,
  the bounce period of the resting-contact floor under the pull, the kick interval) must stay
  at least ``CLOCK_MARGIN`` times that resolution up to the run's last time (growth,
  equilibration and measurement), or collision times are round-off (a pull of 1e15 ran forever,
  T_dr = 1e300 ended in SimulationStuckError);
* the box: positions are doubles in [0, L); at most ``MAX_BOX_SIDE`` R_s keeps them resolved to
  1e-9 R_s (a packing fraction of 1e-300 made an astronomically large box);
* the kicks: the driving is a kick every ``kick_interval`` (exact for a free particle); they must
  come at least once per velocity relaxation time m_s/zeta0 (``MAX_KICK_RELAXATION``), or the
  host cools between kicks and its temperature is not the calibrated one (a kick interval of
  1e300 never kicked: T = 0.05 instead of 1; a bare friction of 1e300 likewise);
* the TC rule: ``tc`` at most ``MAX_TC``, a thirtieth of the mean free time at phi = 0.8, T = 1;
  beyond, most collisions become elastic and the host is no longer the inelastic fluid of Eq. 1
  (tc = 1e300 gave friction NaN);
* the restitution: at least ``MIN_RESTITUTION``. A collision leaves with the normal speed eps u_n,
  which must stand clear of the round-off of the velocities (2^-52 |v|); at eps = 0 (or 1e-300)
  every collision leaves the pair at rest in contact, round-off makes it overlap, and it is
  re-predicted to collide after zero time forever (SimulationStuckError after 16.8 M events). The
  TC rule cannot help: it makes the repeated collision elastic, and an elastic collision reverses
  a normal speed that is itself round-off;
* the growth: the radii grow at ``growth_rate`` R per time unit; at most ``MAX_GROWTH_RATE`` keeps
  that well below the thermal speed (~1), or the packing jams on its way (1e300 hung).
"""
from __future__ import annotations

import math

import numpy as np

from microrheology.system import HOST_MASSES, HOST_RADII, M_INTRUDER, M_SMALL, R_INTRUDER

from .packing import INSERTION_PACKING

CLOCK_MARGIN = 1e6
MAX_BOX_SIDE = 1e6
MAX_KICK_RELAXATION = 1.0
MAX_TC = 1e-3
MAX_GROWTH_RATE = 0.1
#: smallest restitution (module docstring): 1e-6 leaves eps u_n ten orders of magnitude above the
#: round-off of a typical collision; 100 disks at phi = 0.8 ran at eps = 1e-6 and 1e-3 with F = 0 and
#: 5 (3 time units each), eps = 0 stuck within 0.01 time units of the dynamics
MIN_RESTITUTION = 1e-6
#: a run longer than this (time units) is "long" in the clock check's message: its length, not
#: a fast process, is what the clock cannot resolve (the campaign's longest runs are 4050)
LONG_RUN = 1e7


def growth_time(p) -> float:
    """Simulated time of the Lubachevsky-Stillinger growth from INSERTION_PACKING to phi."""
    s0 = math.sqrt(min(p.packing_fraction, INSERTION_PACKING) / p.packing_fraction)
    return (1.0 - s0) / p.growth_rate if s0 < 1.0 else 0.0


def host_collision_time(p, temperature: float) -> float:
    """Enskog mean free time 1/omega of a host disk, omega = 2 n sigma g0 sqrt(pi T / m) with the
    composition-averaged n, sigma, m and the monodisperse Henderson contact value g0."""
    x = np.array([p.small_fraction, 1.0 - p.small_fraction])
    phi = p.packing_fraction
    n = phi / (math.pi * float(np.sum(x * np.array(HOST_RADII) ** 2)))
    sigma = 2.0 * float(np.sum(x * np.array(HOST_RADII)))
    mass = float(np.sum(x * np.array(HOST_MASSES)))
    g0 = (1.0 - 7.0 * phi / 16.0) / (1.0 - phi) ** 2
    return 1.0 / (2.0 * n * sigma * g0 * math.sqrt(math.pi * temperature / mass))


def event_times(p, auto_temperature: float = 1.0) -> list[tuple[float, str, str]]:
    """(time, what, parameter) of the processes whose events must be resolved by the clock;
    ``auto_temperature``: the T_dr an "auto" run is expected to calibrate (``check_auto_clock``)."""
    from microrheology.kinetic import free_path, friction
    from microrheology.system import host_number_densities

    auto = isinstance(p.driving_temperature, str)
    td = p.driving_temperature if not auto else auto_temperature
    temperature = max(1.0, float(td)) if p.bare_friction > 0 else 1.0
    name = "packing_fraction" if temperature <= 1.0 else "bare_friction" if auto else "driving_temperature"
    what = f"the host's mean free time at T ~ {temperature:.3g}" + (
        " (T_dr of 'auto' at this bare_friction and restitution, Enskog estimate)" if auto and temperature > 1 else "")
    out = [(host_collision_time(p, temperature), what, name)]
    if p.bare_friction > 0:
        out.append((p.kick_interval, "the kick interval", "kick_interval"))
    force = abs(p.force)
    if p.intruder and force > 0:
        l0 = float(free_path(host_number_densities(p.packing_fraction, p.small_fraction), R_INTRUDER,
                             np.array(HOST_RADII)))
        with np.errstate(over="ignore"):  # a force so large that the friction overflows (1e308): said below
            zeta = float(friction(force, p.bare_friction, M_INTRUDER, l0))
        # then the intruder's free time is 0, and the run is refused naming force
        velocity = force / zeta if math.isfinite(zeta) and zeta > 0 else math.inf
        out.append((l0 / velocity, f"the intruder's mean free time at v ~ {velocity:.3g}", "force"))
        if p.min_bounce > 0:
            out.append((math.sqrt(8.0 * p.min_bounce * M_INTRUDER / force),
                        "the bounce period of a contact the pull presses (min_bounce)", "force"))
    return out


def check_auto_clock(p, estimate: float) -> None:
    """The clock check of an "auto" run at ``estimate``, the driving temperature its calibration
    will find (``simulation.simulate`` passes the Enskog estimate the calibration starts from, before
    the calibration's runs): a bare friction too small to hold T = 1 is refused naming
    bare_friction (1e-300 was refused after the calibration, naming driving_temperature)."""
    check_clock(p, estimate)


def check_clock(p, auto_temperature: float = 1.0) -> None:
    """The clock check (module docstring): raises ValueError naming the parameter to change."""
    t_end = growth_time(p) + p.equilibration + p.duration
    resolution = t_end * 2.0**-52
    tau, what, name = min(event_times(p, auto_temperature))
    if CLOCK_MARGIN * resolution <= tau:
        return
    if t_end > LONG_RUN:
        name = "equilibration" if p.equilibration > p.duration else "duration"
    raise ValueError(
        f"{name}: the run's clock reaches t = {t_end:.3g}, where double precision resolves {resolution:.2g}; "
        f"{what} is {tau:.2g}, less than {CLOCK_MARGIN:g} times that, so event times would be round-off "
        f"(bound: (growth + equilibration + duration) * 2^-52 * {CLOCK_MARGIN:g} <= {tau:.2g})")


def check(p) -> None:
    """Every bound of the module docstring, for a ``SimulationParameters`` whose fields have
    already been checked one by one (types, signs)."""
    if p.growth_rate > MAX_GROWTH_RATE:
        raise ValueError(f"growth_rate must be <= {MAX_GROWTH_RATE:g} (radii grow at growth_rate R per time "
                         f"unit, which must stay well below the thermal speed ~1 or the packing jams), "
                         f"got {p.growth_rate!r}")
    if p.restitution < MIN_RESTITUTION:
        raise ValueError(f"restitution must be >= {MIN_RESTITUTION:g} (below, a collision leaves the pair at rest in "
                         f"contact within round-off, and event-driven hard disks then collide again after zero "
                         f"time forever; the TC rule cannot help, as an elastic collision reverses a round-off "
                         f"speed), got {p.restitution!r}")
    if p.tc > MAX_TC:
        raise ValueError(f"tc must be <= {MAX_TC:g} (1/30 of the mean free time at phi = 0.8, T = 1: a longer "
                         f"TC time makes most collisions elastic), got {p.tc!r}")
    if p.bare_friction * p.kick_interval / M_SMALL > MAX_KICK_RELAXATION:
        raise ValueError(f"bare_friction * kick_interval / m_s must be <= {MAX_KICK_RELAXATION:g} (at least one kick "
                         f"per velocity relaxation time m_s/zeta0, or the host cools between kicks and T is "
                         f"not the calibrated one), got bare_friction {p.bare_friction!r} and kick_interval "
                         f"{p.kick_interval!r}")
    area = math.pi * (p.particles * max(HOST_RADII) ** 2 + (R_INTRUDER**2 if p.intruder else 0.0))
    side = math.sqrt(area / p.packing_fraction)
    if side > MAX_BOX_SIDE:
        lowest = area / MAX_BOX_SIDE**2
        most = int(p.particles * MAX_BOX_SIDE**2 / side**2)
        raise ValueError(f"particles and packing_fraction: {p.particles} disks at packing_fraction "
                         f"{p.packing_fraction!r} need a box side of {side:.3g} R_s > {MAX_BOX_SIDE:g} (positions "
                         f"resolved to L 2^-52 > 1e-10 R_s): "
                         f"particles must be <= {most} at this packing_fraction, or packing_fraction >= "
                         f"{lowest:.3g} for {p.particles} disks")
    check_clock(p)
