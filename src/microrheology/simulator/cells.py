"""Cell lists on the periodic square box: doubly linked lists, O(1) insert and remove.

A particle is binned by its neighbourhood centre (``neighbours``), which moves only when its
neighbour list is rebuilt; cells are squares of side CS >= 2 R_b + 2 SKIN, so two host disks
whose neighbourhoods can touch sit in the same or adjacent cells, and the intruder (reach
R_0 + R_b + 2 SKIN) scans KINTR cells in each direction. The cells serve the list rebuilds and
the independent overlap scan (``events.worst_overlap``), never the prediction itself.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from .layout import CELL, IMX, IMY, NXT, PRV, X, Y


@njit(cache=True, inline="always")
def cell_insert(i, c, I, head):
    """Put particle i at the front of cell c."""
    first = head[c]
    I[i, NXT] = first
    I[i, PRV] = -1
    if first >= 0:
        I[first, PRV] = i
    head[c] = i
    I[i, CELL] = c


@njit(cache=True, inline="always")
def cell_remove(i, I, head):
    """Unlink particle i from its cell."""
    p = I[i, PRV]
    q = I[i, NXT]
    if p >= 0:
        I[p, NXT] = q
    else:
        head[I[i, CELL]] = q
    if q >= 0:
        I[q, PRV] = p


@njit(cache=True, inline="always")
def wrap_particle(P, I, i, col, img, L):
    """Wrap coordinate ``col`` of particle i into [0, L), counting the image in ``img``."""
    s = math.floor(P[i, col] / L)
    if s != 0:
        P[i, col] -= s * L
        I[i, img] += int(s)
    if P[i, col] >= L:  # round-off of the subtraction
        P[i, col] -= L
        I[i, img] += 1


@njit(cache=True, inline="always")
def cell_of(x, y, cs, ncell):
    """Index of the cell holding the point (x, y) of the box [0, L)^2."""
    return min(int(y / cs), ncell - 1) * ncell + min(int(x / cs), ncell - 1)


@njit(cache=True, inline="always")
def stencil(c, ncell, k):
    """The block of cells within k cells of cell c: (cx, cy, w, k0), cells (cx + k0 + ox) % ncell,
    (cy + k0 + oy) % ncell for ox, oy in range(w); the whole box (once) if it is narrower."""
    w = 2 * k + 1
    if w > ncell:
        return c % ncell, c // ncell, ncell, 0
    return c % ncell, c // ncell, w, -k


@njit(cache=True)
def build_cells(P, I, head, L, cs, ncell):
    """Wrap every position into [0, L) (counting images) and rebuild all cell lists."""
    head[:] = -1
    n = P.shape[0]
    for i in range(n):
        wrap_particle(P, I, i, X, IMX, L)
        wrap_particle(P, I, i, Y, IMY, L)
        cell_insert(i, cell_of(P[i, X], P[i, Y], cs, ncell), I, head)


def cell_geometry(box: float, largest_contact: float) -> tuple[int, float]:
    """Number of cells per side and cell side for a box of side ``box``."""
    ncell = max(1, int(np.floor(box / largest_contact)))
    return ncell, box / ncell
