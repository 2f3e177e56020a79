"""The one flight of a particle between events: parabolic under the constant acceleration (AX, AY)
(the pull on the intruder, 0 for the host; AY = 0 unless the pull is tilted; see ``forcing``).

    x(t) = x + (v_x + AX dt/2) dt,   v_x(t) = v_x + AX dt,   the same in y with AY,   dt = t - PT

For AY = 0 the y flight is y + v_y dt bit for bit (v_y + 0.0 = v_y).

Every position and velocity at a time other than PT is computed with ``flight_x`` / ``flight_v``
(``update``, the pair times, the samples, ``events.positions_at``), so the pull enters the motion
in one place.
"""
from __future__ import annotations

import math

from numba import njit

from .layout import AX, AY, PT, VX, VY, X, Y

INF = math.inf
#: where sqrt(v * v) is |v| exactly (IEEE double, round to nearest: v * v neither under- nor
#: overflows), so that for a = 0 the root 2 d / (v + sqrt(v * v)) is d / v (v > 0) or inf (v < 0)
#: bit for bit, without the square root
NO_ROUNDING_LOW, NO_ROUNDING_HIGH = 1e-150, 1e150


@njit(cache=True, inline="always")
def flight_x(x, v, a, dt):
    """One coordinate after dt on the flight from x with velocity v, acceleration a (x or y)."""
    return x + (v + 0.5 * a * dt) * dt


@njit(cache=True, inline="always")
def flight_v(v, a, dt):
    """One velocity component after dt."""
    return v + a * dt


@njit(cache=True, inline="always")
def update(i, t, P):
    """Advance particle i along its flight to time t."""
    dt = t - P[i, PT]
    if dt != 0.0:
        ax = P[i, AX]
        P[i, X] = flight_x(P[i, X], P[i, VX], ax, dt)
        P[i, VX] = flight_v(P[i, VX], ax, dt)
        ay = P[i, AY]
        if ay != 0.0:
            P[i, Y] = flight_x(P[i, Y], P[i, VY], ay, dt)
            P[i, VY] = flight_v(P[i, VY], ay, dt)
        else:
            P[i, Y] += P[i, VY] * dt
        P[i, PT] = t


@njit(cache=True, inline="always")
def _reach(d, v, a):
    """First t >= 0 with v t + a t^2/2 = d (d >= 0), inf if never; any signs of v and a."""
    if d <= 0.0:
        return 0.0
    if a == 0.0 and NO_ROUNDING_LOW < abs(v) < NO_ROUNDING_HIGH:
        return d / v if v > 0.0 else INF  # the formula below, bit for bit (see NO_ROUNDING_LOW)
    disc = v * v + 2.0 * a * d
    if disc < 0.0:                  # decelerates and turns before reaching d
        return INF
    s = v + math.sqrt(disc)         # 2 d / s: the smaller positive root, without cancellation
    return 2.0 * d / s if s > 0.0 else INF


@njit(cache=True, inline="always")
def exit_time(x, v, a, lo, hi):
    """Time until x + v t + a t^2/2 leaves [lo, hi] (through either end), inf if never.

    min(_reach(hi - x, v, a), _reach(x - lo, -v, -a)), bit for bit. Where ``_reach`` takes its
    d / v path (a = 0, |v| in the no-rounding range) the end the particle flies towards gives
    d / |v| and the other inf, unless either d <= 0 (then 0): written as selects, so the sign of v,
    random from one particle to the next, costs no mispredicted branch."""
    d_hi = hi - x
    d_lo = x - lo
    if a == 0.0 and NO_ROUNDING_LOW < abs(v) < NO_ROUNDING_HIGH:
        q = (d_hi if v > 0.0 else d_lo) / abs(v)
        return 0.0 if (d_hi <= 0.0) | (d_lo <= 0.0) else q
    return min(_reach(d_hi, v, a), _reach(d_lo, -v, -a))
