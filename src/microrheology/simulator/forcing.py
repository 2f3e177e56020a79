"""The forces of the paper's Eq. (1) besides collisions: the pull F_ex, the bare friction zeta0 and
the random driving at T_dr.

Where the pulling force acts (nowhere else):
  * here, ``intruder_acceleration``: the column AX = F_ex / m_0 of the intruder (0 for the host),
    set once when the dynamics starts (``run.start_dynamics``);
  * ``flights``: every position and velocity is a parabolic flight x + (v + AX dt/2) dt, so the
    pull is integrated exactly between events (particle updates, samples, snapshots);
  * ``flights.exit_time`` (neighbourhood exits) and ``events._pair_time``: a pair whose relative
    acceleration is non-zero gets its contact time from the quartic ``collisions.quartic_time``;
  * ``events._collide``: the resting-contact floor, for a pair the force drives together;
  * here, ``kick_coefficients``: the small drift correction of the intruder's kick.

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

import numpy as np

from microrheology.system import M_INTRUDER


def intruder_acceleration(n: int, intruder: int, pulling_force: float) -> np.ndarray:
    """The AX column: F_ex / m_0 for the intruder (index ``intruder``, -1: none), 0 for the host."""
    ax = np.zeros(n)
    if intruder >= 0:
        ax[intruder] = pulling_force / M_INTRUDER
    return ax


def kick_coefficients(mass, bare_friction, driving_temperature, kick_interval, accel):
    """(decay, noise, drift) per particle for the kick v <- v decay + drift e_x + noise xi."""
    mass = np.asarray(mass, dtype=float)
    if bare_friction == 0.0:
        return np.ones_like(mass), np.zeros_like(mass), np.zeros_like(mass)
    x = bare_friction * kick_interval / mass
    decay = np.exp(-x)
    noise = np.sqrt(driving_temperature / mass * -np.expm1(-2.0 * x))
    V = np.asarray(accel, dtype=float) * mass / bare_friction
    drift = V * (-np.expm1(-x) - 0.5 * x * (1.0 + decay))
    return decay, noise, drift


