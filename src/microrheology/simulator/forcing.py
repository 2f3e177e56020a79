"""The forces of the paper's Eq. (1) besides collisions: the pull F_ex, the bare friction zeta0 and
the random driving at T_dr.

Where the pulling force acts (nowhere else):
  * here, ``intruder_acceleration``: the columns (AX, AY) = F_ex e_F / m_0 of the intruder (0 for
    the host), set once when the dynamics starts (``run.start_dynamics``); e_F = e_x, or tilted by
    ``pull_slope`` (``pull_direction``: a direction whose straight path on the periodic box stays
    away from its own earlier laps, ``track``);
  * ``flights``: every position and velocity is a parabolic flight x + (v + AX dt/2) dt, so the
    pull is integrated exactly between events (particle updates, samples, snapshots);
  * ``flights.exit_time`` (neighbourhood exits) and ``events._pair_time``: a pair whose relative
    acceleration is non-zero gets its contact time from the quartic ``collisions.quartic_time``;
  * ``events._collide``: the resting-contact floor, for a pair the force drives together;
  * here, ``kick_coefficients``: the small drift correction of the intruder's kick (per component,
    kept in par[KDRIX], par[KDRIY]: ``events._kick``).

Bare friction and driving are exact Ornstein-Uhlenbeck kicks: every particle i is kicked at its own
times t = (k + u_i) dt (u_i uniform, fixed), with

    v <- v e^{-x} + c_i e_x + sqrt((T_dr/m)(1 - e^{-2x})) xi,     x = zeta0 dt / m,

the exact OU propagator of m dv = -zeta0 v dt + noise over dt for a free particle (straight
flights between kicks). As the pull is integrated by the flights, the intruder's kick carries no
'F/zeta0 (1 - e^{-x})' drift; instead the correction c = V [1 - x/2 - (1 + x/2) e^{-x}] ~ -V x^3/12
(V = F/zeta0) makes the time-averaged velocity of a free pulled particle exactly V (without it
the splitting gives V (1 + x^2/12)). Both the kick-time velocity variance T_dr/m and the mean V
are then exact for a free particle.
"""
from __future__ import annotations

import math

import numpy as np

from microrheology.system import M_INTRUDER


def pull_direction(pull_slope: float) -> tuple[float, float]:
    """The unit vector e_F of the pull: (1, s)/sqrt(1 + s^2) for slope s; exactly (1.0, 0.0) for s = 0."""
    if pull_slope == 0.0:
        return 1.0, 0.0
    norm = math.hypot(1.0, pull_slope)
    return 1.0 / norm, pull_slope / norm


def intruder_acceleration(n: int, intruder: int, force: float,
                          pull_slope: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """The AX and AY columns: F_ex e_F / m_0 for the intruder (index ``intruder``, -1: none), 0 for
    the host; along x (AY = 0, AX = F_ex / m_0 bit for bit) unless ``pull_slope`` != 0."""
    ex, ey = pull_direction(pull_slope)
    ax, ay = np.zeros(n), np.zeros(n)
    if intruder >= 0:
        ax[intruder] = force * ex / M_INTRUDER
        ay[intruder] = force * ey / M_INTRUDER
    return ax, ay


def kick_coefficients(mass, bare_friction, driving_temperature, kick_interval, accel):
    """(decay, noise, drift) per particle for the kick v <- v decay + drift + noise xi, one velocity
    component (``accel`` that component of the acceleration)."""
    mass = np.asarray(mass, dtype=float)
    if bare_friction == 0.0:
        return np.ones_like(mass), np.zeros_like(mass), np.zeros_like(mass)
    x = bare_friction * kick_interval / mass
    decay = np.exp(-x)
    noise = np.sqrt(driving_temperature / mass * -np.expm1(-2.0 * x))
    V = np.asarray(accel, dtype=float) * mass / bare_friction
    drift = V * (-np.expm1(-x) - 0.5 * x * (1.0 + decay))
    return decay, noise, drift


