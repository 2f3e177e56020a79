"""Neighbour lists for the event loop: which pairs a particle's next-event prediction must test.

Every particle i owns a *neighbourhood*: the square of half side h = par[SKIN] centred at
(P[i, NCX], P[i, NCY]), its position at its last rebuild. It stays inside until its
neighbourhood-exit event (``layout.EV_NBR``), where the list is rebuilt around its new position.
Two particles are *neighbours* iff their neighbourhoods come closer than their full-size contact
distance R_i + R_j (per axis the gap between the squares is max(0, |dc| - 2h)); a pair that is not
can therefore not touch before one of the two leaves its square, so testing the neighbours only
misses no collision. The lists are symmetric (j in NB[i] iff i in NB[j]): a rebuild of i removes
i from its old neighbours' lists and adds it to the new ones, and a prediction of either particle
covers the pair. Rebuilds never change a velocity, so they leave the validity counters alone.

Candidates are found through the cell lists (``cells``) of the neighbourhood centres: cells of
side >= 2 R_b + 2h, so hosts scan 3 x 3 cells; the intruder (reach R_0 + R_b + 2h) scans KINTR
cells each way and a host tests the intruder directly. The contact distances grow with time only
during the Lubachevsky-Stillinger growth, up to full size, so the full-size test holds throughout.
Cost of a rebuild: O(neighbours^2) for the removals plus the 3 x 3 cell scan, independent of N.
"""
from __future__ import annotations

import math

from numba import njit

from .cells import cell_insert, cell_of, cell_remove, stencil, wrap_particle
from .layout import CELL, IMX, IMY, INTR, KHOSTN, KINTR, L_, CS, NCELL, NCX, NCY, NN, NXT, R, SKIN, X, Y

#: absolute slack (units R_s) on the square gap 2h, for the round-off of the positions at an exit
GAP_SLACK = 1e-9


@njit(cache=True, inline="always")
def are_neighbours(i, j, P, L, invL, gap):
    """True iff the neighbourhoods of i and j (half side gap/2, minus slack) can hold touching disks."""
    dx = P[i, NCX] - P[j, NCX]
    dy = P[i, NCY] - P[j, NCY]
    dx = abs(dx - L * math.floor(dx * invL + 0.5))
    dy = abs(dy - L * math.floor(dy * invL + 0.5))
    gx = dx - gap
    gy = dy - gap
    gx = gx if gx > 0.0 else 0.0
    gy = gy if gy > 0.0 else 0.0
    s = P[i, R] + P[j, R]
    return gx * gx + gy * gy <= s * s


@njit(cache=True, inline="always")
def _append(i, j, NB, I):
    """Put j at the end of i's list; a full list is an error, never a missed pair."""
    n = I[i, NN]
    if n >= NB.shape[1]:
        raise RuntimeError("neighbour list overflow (max_neighbours too small)")
    NB[i, n] = j
    I[i, NN] = n + 1


@njit(cache=True, inline="always")
def _gather(i, P, I, NB, head, par, ipar):
    """Fill NB[i, :NN[i]] with all neighbours of i (other lists untouched)."""
    nc = ipar[NCELL]
    intr = ipar[INTR]
    L = par[L_]
    invL = 1.0 / L
    gap = 2.0 * par[SKIN] + GAP_SLACK
    cx, cy, w, k0 = stencil(I[i, CELL], nc, ipar[KINTR] if i == intr else ipar[KHOSTN])
    I[i, NN] = 0
    for oy in range(w):
        ccy = (cy + k0 + oy) % nc
        for ox in range(w):
            j = head[ccy * nc + (cx + k0 + ox) % nc]
            while j >= 0:
                if j != i and j != intr and are_neighbours(i, j, P, L, invL, gap):
                    _append(i, j, NB, I)
                j = I[j, NXT]
    if intr >= 0 and intr != i and are_neighbours(i, intr, P, L, invL, gap):
        _append(i, intr, NB, I)


@njit(cache=True, inline="always")
def _recentre(i, P, I, head, par, ipar):
    """Wrap i's position into the box, centre its neighbourhood there and re-bin it."""
    L = par[L_]
    wrap_particle(P, I, i, X, IMX, L)
    wrap_particle(P, I, i, Y, IMY, L)
    P[i, NCX] = P[i, X]
    P[i, NCY] = P[i, Y]
    c = cell_of(P[i, X], P[i, Y], par[CS], ipar[NCELL])
    if c != I[i, CELL]:
        cell_remove(i, I, head)
        cell_insert(i, c, I, head)


@njit(cache=True, inline="always")
def rebuild(i, P, I, NB, head, par, ipar):
    """Particle i (brought to the current time by the caller) gets a new neighbourhood and list."""
    for a in range(I[i, NN]):                 # leave the old neighbours' lists
        j = NB[i, a]
        n = I[j, NN]
        for b in range(n):
            if NB[j, b] == i:
                NB[j, b] = NB[j, n - 1]
                I[j, NN] = n - 1
                break
    _recentre(i, P, I, head, par, ipar)
    _gather(i, P, I, NB, head, par, ipar)
    for a in range(I[i, NN]):                 # join the new ones'
        _append(NB[i, a], i, NB, I)


@njit(cache=True)
def build_all(P, I, NB, head, par, ipar):
    """Centre every neighbourhood at its particle (positions wrapped; cells built by the caller)
    and build all lists from scratch."""
    n = P.shape[0]
    for i in range(n):
        P[i, NCX] = P[i, X]
        P[i, NCY] = P[i, Y]
    for i in range(n):
        _gather(i, P, I, NB, head, par, ipar)


def max_neighbours(r_intruder: float, r_max: float, r_min: float, skin: float, scale_min: float) -> int:
    """Rigorous bound on the list length: all neighbours of a disk of radius ``r_intruder`` sit,
    at the current scale s >= ``scale_min`` of the radii, with their centres within
    r_intruder + r_max + 3 skin of its neighbourhood centre (per axis), and non-overlapping disks
    of area >= pi (s r_min)^2 fit at most (side + 2 s r_max)^2 / (pi (s r_min)^2) times into it."""
    a = r_intruder + r_max + 3.0 * skin + GAP_SLACK
    side = 2.0 * a + 2.0 * scale_min * r_max
    return int(math.ceil(side * side / (math.pi * (scale_min * r_min) ** 2))) + 1
