"""The host's drift in a periodic box, and the friction relative to it.

Collisions conserve momentum and every particle feels the bare friction -zeta0 v_i, so in the
steady state of a box with one intruder pulled by F (along x)

    sum_i <v_i> = F / zeta0            (exact; tests/simulator/test_sim_driving.py checks it)

and the N_h = N - 1 host disks drift along F with the mean velocity u = (F / zeta0 - v) / N_h,
v = F / zeta the intruder's mean velocity (zeta the lab friction, the paper's definition). In a
box smaller than the momentum-screening length this is a uniform mode of the whole box: relative
to the intruder, u / v ~ zeta / (zeta0 N_h), a finite-size effect that is large at small forces.

Drift model: the friction relative to the host mean, zeta_host = F / (v - u), does not depend on N.
Then v (1 + 1/N_h) = F / zeta_host + F / (zeta0 N_h), and the lab friction of a box of N disks is
below N zeta0 whenever zeta_host > 0. Units: R_s = m_s = 1, T = 1 at F = 0.
"""
from __future__ import annotations

import math
from typing import Sequence

import numpy as np


def _check(force, particles, bare_friction):
    if not float(particles).is_integer() or particles < 2:
        raise ValueError(f"particles must be an integer >= 2 (host + intruder), got {particles!r}")
    if not bare_friction > 0 or not math.isfinite(bare_friction):
        raise ValueError(f"bare_friction must be > 0 (the drift is set by it), got {bare_friction!r}")
    if force == 0 or not math.isfinite(force):
        raise ValueError(f"force must be finite and nonzero, got {force!r}")


def host_velocity(force: float, velocity: float, particles: int, bare_friction: float = 1.0) -> float:
    """Mean velocity u of the host disks along F (units sqrt(T/m_s)), from momentum balance.
    ``particles`` counts the intruder (N = N_h + 1), as the simulator's ``particles`` does."""
    _check(force, particles, bare_friction)
    return (force / bare_friction - velocity) / (particles - 1)


def host_frame_friction(force: float, velocity: float, velocity_error: float, particles: int,
                        bare_friction: float = 1.0) -> tuple[float, float]:
    """(zeta_host, its error) = F / (v - u) with u from ``host_velocity``; nan where v <= u."""
    u = host_velocity(force, velocity, particles, bare_friction)
    rel = velocity - u
    if not rel * force > 0:
        return math.nan, math.nan
    nh = particles - 1
    return force / rel, abs(force) * velocity_error * (1 + 1 / nh) / rel**2


def lab_friction(zeta_host: float, zeta_host_error: float, force: float, particles: int,
                 bare_friction: float = 1.0) -> tuple[float, float]:
    """(zeta, its error): the lab friction F / v of a box of ``particles`` disks whose host-frame
    friction is ``zeta_host`` (drift model). Always below particles x bare_friction."""
    _check(force, particles, bare_friction)
    if not zeta_host > 0:
        raise ValueError(f"zeta_host must be > 0, got {zeta_host!r}")
    nh = particles - 1
    v = (force / zeta_host + force / (bare_friction * nh)) / (1 + 1 / nh)
    dv = abs(force) * zeta_host_error / zeta_host**2 / (1 + 1 / nh)
    return force / v, abs(force) * dv / v**2


#: a host-frame friction is resolved where its error is below this share of it (beyond, v - u is
#: lost in the noise)
RESOLVED_SHARE = 0.5


def frame_points(rows: Sequence) -> dict[str, np.ndarray]:
    """The friction-table rows with a positive lab friction, as arrays in the rows' order: ``force``,
    the lab friction (``friction``, ``friction_error``), the host-frame friction
    (``friction_host_frame``, ``friction_host_frame_error``) and ``resolved``: where the host-frame
    friction is finite, positive and its error below ``RESOLVED_SHARE`` of it."""
    keep = [r for r in rows if r["friction"] > 0]
    names = ("force", "friction", "friction_error", "friction_host_frame", "friction_host_frame_error")
    out = {k: np.array([r[k] for r in keep], dtype=float) for k in names}
    zh, dzh = out["friction_host_frame"], out["friction_host_frame_error"]
    out["resolved"] = np.isfinite(zh) & (zh > 0) & (dzh < RESOLVED_SHARE * zh)
    return out
