"""Initial configurations: random sequential insertion at low density, then Lubachevsky-Stillinger
growth inside the event machinery (``run`` drives it) up to the target packing fraction.

During growth every radius is R_i s(t), s(t) = s_ref + gamma (t - t_ref), and collisions push
the pair apart faster than their contact distance grows (``collisions.collision_impulse`` with
B = (R_i + R_j) gamma); velocities are rescaled to T = 1 between growth chunks.
"""
from __future__ import annotations

from typing import Callable

import numpy as np
from numba import njit

from .rng import uniform

#: packing fraction of the random sequential insertion that starts the growth
INSERTION_PACKING = 0.35


@njit(cache=True, inline="always")
def _overlaps(x, y, rsum, pos, j, L):
    """Whether a disk at (x, y) is closer than ``rsum`` to disk j (minimum image)."""
    dx = x - pos[j, 0]
    dy = y - pos[j, 1]
    dx -= L * np.rint(dx / L)
    dy -= L * np.rint(dy / L)
    return dx * dx + dy * dy < rsum ** 2


@njit(cache=True, inline="always")
def _free(x, y, r, pos, radii, L, head, nxt, nc, cs, big, first):
    """Whether a disk of radius r at (x, y) overlaps none placed so far: the largest disk ``big``
    (checked on its own unless this is the ``first``), the others through the 3 x 3 cells around."""
    if not first and _overlaps(x, y, r + radii[big], pos, big, L):
        return False
    cx = min(int(x / cs), nc - 1)
    cy = min(int(y / cs), nc - 1)
    w = min(3, nc)
    k0 = -1 if nc >= 3 else 0
    for oy in range(w):
        for ox in range(w):
            j = head[((cy + k0 + oy) % nc) * nc + (cx + k0 + ox) % nc]
            while j >= 0:
                if _overlaps(x, y, r + radii[j], pos, j, L):
                    return False
                j = nxt[j]
    return True


@njit(cache=True)
def _insert(radii, order, L, rng, max_trials, pos, head, nxt, nc, cs, k0, k1):
    """Place the disks order[k0:k1] (``random_insertion``'s loop); returns the first k that found
    no place in max_trials trials, or k1."""
    big = order[0]
    for k in range(k0, k1):
        i = order[k]
        placed = False
        for _ in range(max_trials):
            x = uniform(rng) * L
            y = uniform(rng) * L
            if _free(x, y, radii[i], pos, radii, L, head, nxt, nc, cs, big, k == 0):
                pos[i, 0] = x
                pos[i, 1] = y
                if k > 0:  # the largest disk is checked explicitly, not through the grid
                    c = min(int(y / cs), nc - 1) * nc + min(int(x / cs), nc - 1)
                    nxt[i] = head[c]
                    head[c] = i
                placed = True
                break
        if not placed:
            return k
    return k1


@njit(cache=True)
def _largest_first(radii):
    """The insertion order (numba's argsort: its order among equal radii is the one the
    fixed-seed packings were made with, numpy's may differ)."""
    return np.argsort(-radii)


#: disks placed per compiled call of ``random_insertion`` (between two calls it can report progress)
INSERTION_BATCH = 1 << 16


def random_insertion(radii: np.ndarray, L: float, rng: np.ndarray, max_trials: int,
                     report: Callable[[int, int], None] | None = None) -> tuple[np.ndarray, bool]:
    """Non-overlapping random positions for disks of the given radii (largest first) in a box L.

    Returns (positions, ok); ok is False when some disk found no place in max_trials trials.
    The disks are placed INSERTION_BATCH at a time, ``report(placed, total)`` called after each
    batch; the positions do not depend on the batches (one random stream, consumed in order).
    """
    n = radii.shape[0]
    order = _largest_first(radii)
    rmax_host = float(radii[order[1:]].max()) if n > 1 else float(radii[0])
    nc = max(1, int(L / (2.0 * rmax_host)))
    cs = L / nc
    head = -np.ones(nc * nc, dtype=np.int64)
    nxt = -np.ones(n, dtype=np.int64)
    pos = np.zeros((n, 2))
    for k0 in range(0, n, INSERTION_BATCH):
        k1 = min(n, k0 + INSERTION_BATCH)
        if _insert(radii, order, L, rng, max_trials, pos, head, nxt, nc, cs, k0, k1) < k1:
            return pos, False
        if report is not None:
            report(k1, n)
    return pos, True


def max_packing_fraction(small_fraction: float) -> float:
    """Largest packing fraction accepted: below random close packing of the composition.

    Bidisperse disks (size ratio 1.25) jam near phi_J ~ 0.84; monodisperse disks crystallise from
    phi ~ 0.70, so a monodisperse fluid is accepted only up to 0.70.
    """
    return 0.70 if small_fraction in (0.0, 1.0) else 0.83
