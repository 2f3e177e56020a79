"""The simulator's random numbers: xoshiro256** on a uint64[4] state that lives in the simulation
state (so a checkpoint restores it exactly); integer seeds are expanded with splitmix64."""
from __future__ import annotations

import math

import numpy as np
from numba import njit

_MASK = (1 << 64) - 1


def seed_state(seed: int) -> np.ndarray:
    """xoshiro256** state from an integer seed (splitmix64 expansion)."""
    x = int(seed) & _MASK
    out = np.zeros(4, dtype=np.uint64)
    for k in range(4):
        x = (x + 0x9E3779B97F4A7C15) & _MASK
        z = x
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & _MASK
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & _MASK
        out[k] = z ^ (z >> 31)
    return out


@njit(cache=True)
def _rotl(x, k):
    return (x << np.uint64(k)) | (x >> np.uint64(64 - k))


@njit(cache=True)
def next_u64(s):
    result = _rotl(s[1] * np.uint64(5), 7) * np.uint64(9)
    t = s[1] << np.uint64(17)
    s[2] ^= s[0]
    s[3] ^= s[1]
    s[1] ^= s[2]
    s[0] ^= s[3]
    s[2] ^= t
    s[3] = _rotl(s[3], 45)
    return result


@njit(cache=True)
def uniform(s):
    """Uniform in [0, 1)."""
    return float(next_u64(s) >> np.uint64(11)) * (1.0 / 9007199254740992.0)


@njit(cache=True)
def normal_pair(s):
    """Two independent standard normals (Box-Muller)."""
    u1 = 1.0 - uniform(s)
    u2 = uniform(s)
    r = math.sqrt(-2.0 * math.log(u1))
    return r * math.cos(2.0 * math.pi * u2), r * math.sin(2.0 * math.pi * u2)


@njit(cache=True)
def normal_rows(s, n):
    """n x 2 standard normals, row by row (n calls of ``normal_pair`` in one compiled loop)."""
    out = np.empty((n, 2))
    for i in range(n):
        a, b = normal_pair(s)
        out[i, 0] = a
        out[i, 1] = b
    return out
