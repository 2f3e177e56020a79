"""The event queue: a 4-ary min-heap of the particles' next-event times.

Half the depth of a binary heap (fewer cache misses at large N), in contiguous arrays so that a
sift touches only them: HK[k] is the key (event time) in slot k, H[0, k] the particle in slot k,
H[1, i] the slot of particle i. The key also sits in P[i, EVT]; the heap holds exactly N entries.
"""
from __future__ import annotations

from numba import njit

from .layout import EVT


@njit(cache=True, inline="always")
def _sift_up(k, H, HK):
    i = H[0, k]
    t = HK[k]
    while k > 0:
        p = (k - 1) >> 2
        if HK[p] <= t:
            break
        j = H[0, p]
        H[0, k] = j
        HK[k] = HK[p]
        H[1, j] = k
        k = p
    H[0, k] = i
    HK[k] = t
    H[1, i] = k


@njit(cache=True, inline="always")
def _sift_down(k, H, HK):
    n = HK.shape[0]
    i = H[0, k]
    t = HK[k]
    while True:
        c0 = 4 * k + 1
        if c0 >= n:
            break
        c = c0
        hc = HK[c0]
        for d in range(c0 + 1, min(c0 + 4, n)):
            if HK[d] < hc:
                hc = HK[d]
                c = d
        if hc >= t:
            break
        j = H[0, c]
        H[0, k] = j
        HK[k] = HK[c]
        H[1, j] = k
        k = c
    H[0, k] = i
    HK[k] = t
    H[1, i] = k


@njit(cache=True, inline="always")
def heap_update(i, P, H, HK):
    """Restore the heap after particle i's event time P[i, EVT] changed."""
    k = H[1, i]
    t = P[i, EVT]
    HK[k] = t
    if k > 0 and HK[(k - 1) >> 2] > t:
        _sift_up(k, H, HK)
    else:
        _sift_down(k, H, HK)


@njit(cache=True)
def heap_build(P, H, HK):
    n = P.shape[0]
    for k in range(n):
        H[0, k] = k
        H[1, k] = k
        HK[k] = P[k, EVT]
    for k in range((n - 2) // 4, -1, -1):
        _sift_down(k, H, HK)
