"""Pair collision times and the collision rule for smooth inelastic hard disks.

Contact distance sigma(t) = (R_i + R_j) (s_ref + gamma (t - t_ref)): gamma > 0 only while the
packing is grown (Lubachevsky-Stillinger); otherwise sigma = R_i + R_j.

* Straight flights (both hosts): |dr + dv t|^2 = (A + B t)^2 is a quadratic, solved in the
  cancellation-free form t = c / (-b + sqrt(b^2 - a c)).
* Intruder pairs with the pulling force: the relative acceleration a = (ax, ay) makes
  f(t) = |dr + dv t + a t^2 / 2|^2 - sigma^2 a quartic (ay = 0 unless the pull is tilted; the
  coefficients are then those of a e_x bit for bit). Its smallest positive root in
  [0, T] is found robustly: the roots of f'' (a quadratic) split [0, T] into pieces where f'
  is monotone, the roots of f' (bracketed, safeguarded Newton) split those into pieces where f
  is monotone, and the first piece where f goes from > 0 to <= 0 holds the collision, found by
  safeguarded Newton. T is the particle's current earliest event (its next kick or cell
  crossing), never infinite (see ``quartic_horizon``).
"""
from __future__ import annotations

import math

from numba import njit

INF = math.inf


@njit(cache=True)
def quadratic_time(drx, dry, dvx, dvy, A, B, horizon=INF):
    """Time until |dr + dv t| = A + B t (first contact), inf if never; 0 if overlapping and approaching.

    ``horizon``: the caller needs the time only if it is below this; at fixed size (B = 0) an
    approaching pair meets no earlier than c / (-2 b) (the root c / (-b + sqrt(b^2 - a c)) with
    a c >= 0), so pairs that cannot beat the horizon return inf without the square root (a time
    below the horizon is returned unchanged).
    """
    b = drx * dvx + dry * dvy - A * B
    c = drx * drx + dry * dry - A * A
    if c <= 0.0 and b < 0.0:
        return 0.0
    if B == 0.0 and b < 0.0 and c > -2.0 * b * horizon * (1.0 + 1e-12):
        return INF
    a = dvx * dvx + dvy * dvy - B * B
    if b >= 0.0 and a >= 0.0:
        return INF
    disc = b * b - a * c
    if disc < 0.0:
        return INF
    if b < 0.0:
        return c / (-b + math.sqrt(disc))
    return (-b - math.sqrt(disc)) / a


@njit(cache=True, inline="always")
def quadratic_time_fixed(drx, dry, dvx, dvy, A, horizon):
    """``quadratic_time`` at fixed size (B = 0), bit for bit: without the growth terms (x - A * 0
    is x exactly) and with a = |dv|^2 >= 0, so a receding pair (b >= 0) never collides. Receding,
    overlapping and beyond the horizon are combined into one test without branches (for about
    half the pairs b >= 0, at random: each its own branch was a mispredicted jump); only the few
    pairs that pass it take the branch to the square root."""
    b = drx * dvx + dry * dvy
    c = drx * drx + dry * dry - A * A
    approaching = not (b >= 0.0)
    touching = c <= 0.0
    within = not (c > -2.0 * b * horizon * (1.0 + 1e-12))
    if approaching & (touching | within):
        if touching:
            return 0.0
        a = dvx * dvx + dvy * dvy
        disc = b * b - a * c
        if disc < 0.0:
            return INF
        return c / (-b + math.sqrt(disc))
    return INF


@njit(cache=True)
def _poly(c0, c1, c2, c3, c4, t):
    return (((c4 * t + c3) * t + c2) * t + c1) * t + c0


@njit(cache=True)
def _dpoly(c0, c1, c2, c3, c4, t):
    return ((4.0 * c4 * t + 3.0 * c3) * t + 2.0 * c2) * t + c1


@njit(cache=True)
def _root(c0, c1, c2, c3, c4, lo, hi, flo):
    """Root of the quartic in [lo, hi] given sign(f(lo)) = sign(flo) != sign(f(hi)); f monotone there."""
    t = 0.5 * (lo + hi)
    for _ in range(100):
        f = _poly(c0, c1, c2, c3, c4, t)
        if (f > 0.0) == (flo > 0.0):
            lo = t
        else:
            hi = t
        d = _dpoly(c0, c1, c2, c3, c4, t)
        tn = t - f / d if d != 0.0 else 0.5 * (lo + hi)
        if not (lo < tn < hi):
            tn = 0.5 * (lo + hi)
        if abs(tn - t) <= 1e-15 * (1.0 + abs(t)) or hi - lo <= 1e-15 * (1.0 + abs(t)):
            t = tn
            break
        t = tn
    return t


@njit(cache=True)
def _cubic_root(d0, d1, d2, d3, lo, hi, glo):
    """Root of g(t) = d0 + d1 t + d2 t^2 + d3 t^3 in [lo, hi], monotone there, sign(g(lo)) = sign(glo)."""
    t = 0.5 * (lo + hi)
    for _ in range(100):
        g = ((d3 * t + d2) * t + d1) * t + d0
        if (g > 0.0) == (glo > 0.0):
            lo = t
        else:
            hi = t
        dg = (3.0 * d3 * t + 2.0 * d2) * t + d1
        tn = t - g / dg if dg != 0.0 else 0.5 * (lo + hi)
        if not (lo < tn < hi):
            tn = 0.5 * (lo + hi)
        if abs(tn - t) <= 1e-15 * (1.0 + abs(t)):
            t = tn
            break
        t = tn
    return t


@njit(cache=True)
def quartic_horizon(drx, dry, dvx, dvy, ax, ay, sigma):
    """A time after which |dr + dv t + a t^2/2| > sigma for sure (a = (ax, ay) != 0)."""
    r = math.sqrt(drx * drx + dry * dry) + sigma
    v = math.sqrt(dvx * dvx + dvy * dvy)
    aa = abs(ax) if ay == 0.0 else math.sqrt(ax * ax + ay * ay)
    return (v + math.sqrt(v * v + 2.0 * aa * r)) / aa * 1.000001 + 1e-12


@njit(cache=True, inline="always")
def _inflections(c2, c3, c4, T):
    """(p1, p2, npt): the roots of f'' = 12 c4 t^2 + 6 c3 t + 2 c2 inside (0, T), sorted, unused ones
    T; f' is monotone on the npt - 1 pieces [0, p1], [p1, p2], ... ending at T. Scalars, not lists:
    the event loop is compiled without the NRT, so its callees must not allocate."""
    p1 = T
    p2 = T
    npt = 1
    qa = 12.0 * c4
    qb = 6.0 * c3
    qc = 2.0 * c2
    disc = qb * qb - 4.0 * qa * qc
    if disc > 0.0:
        sq = math.sqrt(disc)
        q = -0.5 * (qb + math.copysign(sq, qb))
        r1 = q / qa
        r2 = qc / q if q != 0.0 else r1
        if r1 > r2:
            r1, r2 = r2, r1
        if 0.0 < r1 < T:
            p1 = r1
            npt += 1
        if 0.0 < r2 < T and r2 != r1:
            if npt == 1:
                p1 = r2
            else:
                p2 = r2
            npt += 1
    return p1, p2, npt + 1


@njit(cache=True, inline="always")
def _extrema(c1, c2, c3, c4, T, p1, p2, npt):
    """(b1, b2, b3, nb): the roots of f' (at most one per piece of ``_inflections``), sorted, unused
    ones T; f is monotone on the nb - 1 pieces [0, b1], [b1, b2], ... ending at T."""
    d0 = c1
    d1 = 2.0 * c2
    d2 = 3.0 * c3
    d3 = 4.0 * c4
    b1 = T
    b2 = T
    b3 = T
    nb = 1
    for k in range(1, npt):
        lo = 0.0 if k == 1 else (p1 if k == 2 else p2)
        hi = T if k == npt - 1 else (p1 if k == 1 else p2)
        ghi = ((d3 * hi + d2) * hi + d1) * hi + d0
        glo = ((d3 * lo + d2) * lo + d1) * lo + d0
        if (glo > 0.0) != (ghi > 0.0) and glo != 0.0:
            b = _cubic_root(d0, d1, d2, d3, lo, hi, glo)
            if nb == 1:
                b1 = b
            elif nb == 2:
                b2 = b
            else:
                b3 = b
            nb += 1
    return b1, b2, b3, nb + 1


@njit(cache=True)
def quartic_time(drx, dry, dvx, dvy, ax, ay, sigma, tmax):
    """First t in [0, tmax] with |dr + dv t + a t^2/2| = sigma (approaching), a = (ax, ay), else inf."""
    c4 = 0.25 * ax * ax + 0.25 * ay * ay
    c3 = ax * dvx + ay * dvy
    c2 = dvx * dvx + dvy * dvy + ax * drx + ay * dry
    c1 = 2.0 * (drx * dvx + dry * dvy)
    c0 = drx * drx + dry * dry - sigma * sigma
    # approaching at t = 0: the first non-zero derivative of f = |dr(t)|^2 - sigma^2 is negative
    # (c1 = 0 exactly, c2 < 0: a pair at rest at contact that the force presses together)
    approaching = c1 < 0.0 or (c1 == 0.0 and (c2 < 0.0 or (c2 == 0.0 and c3 < 0.0)))
    if c0 <= 0.0 and approaching:
        return 0.0
    T = min(tmax, quartic_horizon(drx, dry, dvx, dvy, ax, ay, sigma))
    if not (T > 0.0):
        return INF
    p1, p2, npt = _inflections(c2, c3, c4, T)
    b1, b2, b3, nb = _extrema(c1, c2, c3, c4, T, p1, p2, npt)
    # first piece on which f goes from > 0 to <= 0 (pieces [0, b1], [b1, b2], ..., ending at T)
    flo = c0
    rising = not approaching  # with c0 <= 0 the pair is receding at t = 0: skip that piece
    for k in range(1, nb):
        lo = 0.0 if k == 1 else (b1 if k == 2 else (b2 if k == 3 else b3))
        hi = T if k == nb - 1 else (b1 if k == 1 else (b2 if k == 2 else b3))
        fhi = _poly(c0, c1, c2, c3, c4, hi)
        if k > 1:
            flo = _poly(c0, c1, c2, c3, c4, lo)
        if fhi <= 0.0:
            if flo > 0.0:
                return _root(c0, c1, c2, c3, c4, lo, hi, flo)
            if k > 1 or not rising:
                return lo
        flo = fhi
    return INF


@njit(cache=True)
def collision_impulse(nx, ny, un, B, eps, mi, mj, w_min=0.0):
    """Change of the normal relative velocity u_n = (v_i - v_j).n (n from j to i).

    Ordinary collision (approaching, u_n < B): u_n -> B - eps (u_n - B), i.e. du = -(1+eps)(u_n - B).
    Resting-contact floor ``w_min`` >= 0 (only for a pair that the pulling force pushes together,
    B = 0): the pair leaves the contact with u_n' = max(-eps u_n, w_min), also when u_n is ~0 or
    slightly positive (round-off at a grazing contact that the force would drive into overlap).
    Returns (du, lost, floored): the velocity changes are v_i += (mu/m_i) du n, v_j -= (mu/m_j) du n
    with mu = m_i m_j/(m_i + m_j); ``lost`` is the kinetic energy dissipated (B = 0; negative where
    the floor adds energy); ``floored`` is True where the floor, not the restitution, set the
    outgoing speed. No impulse when the pair is separating faster than the floor.
    """
    w = un - B
    floored = False
    if w_min > 0.0:
        floored = w >= 0.0 or -eps * w < w_min
        target = w_min if floored else -eps * w
        if w >= target:
            return 0.0, 0.0, False
        du = target - w
    else:
        if w >= 0.0:
            return 0.0, 0.0, False
        du = -(1.0 + eps) * w
    mu = mi * mj / (mi + mj)
    lost = 0.5 * mu * (w * w - (w + du) * (w + du)) if B == 0.0 else 0.0
    return du, lost, floored
