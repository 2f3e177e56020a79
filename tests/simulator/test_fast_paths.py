"""The event loop's fast paths give the general formulas' results bit for bit (a speed-up must not change a run).

Each fast path is compared with the general formula it replaces, on random inputs over many
magnitudes and on the edge cases (receding, overlapping, beyond the horizon, zero and tiny velocities).
"""
import math

import numpy as np

from microrheology.simulator.collisions import quadratic_time, quadratic_time_fixed
from microrheology.simulator.flights import NO_ROUNDING_HIGH, NO_ROUNDING_LOW, _reach, exit_time


def _reach_general(d, v, a):
    """flights._reach's general formula (with a = 0 here), in Python floats (the same IEEE operations)."""
    d, v, a = float(d), float(v), float(a)
    if d <= 0.0:
        return 0.0
    disc = v * v + 2.0 * a * d
    if disc < 0.0:
        return math.inf
    s = v + math.sqrt(disc)
    return 2.0 * d / s if s > 0.0 else math.inf


def _same(x, y):
    return np.float64(x).tobytes() == np.float64(y).tobytes()


def test_reach_without_acceleration_is_the_general_formula():
    rng = np.random.default_rng(3)
    v = rng.standard_normal(20000) * 10.0 ** rng.uniform(-160, 160, 20000)
    d = rng.uniform(0.0, 1.0, 20000) * 10.0 ** rng.uniform(-5, 1, 20000)
    v = np.concatenate([v, [0.0, -0.0, NO_ROUNDING_LOW, -NO_ROUNDING_LOW, NO_ROUNDING_HIGH, 1e-155, -1e-155, 1e155]])
    d = np.concatenate([d, np.full(8, 0.3)])
    for a in (0.0, -0.0):
        bad = [(dd, vv) for dd, vv in zip(d, v) if not _same(_reach(dd, vv, a), _reach_general(dd, vv, a))]
        assert not bad, bad[:5]
    assert _reach(0.0, 1.0, 0.0) == 0.0
    assert _reach(0.3, -2.0, 0.0) == math.inf


def _pairs(rng, n):
    drx, dry = rng.uniform(-4, 4, (2, n))
    dvx, dvy = rng.standard_normal((2, n)) * 10.0 ** rng.uniform(-3, 3, (2, n))
    A = rng.uniform(2.0, 4.5, n)
    horizon = np.where(rng.random(n) < 0.2, math.inf, 10.0 ** rng.uniform(-4, 1, n))
    return drx, dry, dvx, dvy, A, horizon


def test_fixed_size_pair_time_is_the_general_one():
    rng = np.random.default_rng(5)
    drx, dry, dvx, dvy, A, horizon = _pairs(rng, 20000)
    # overlapping pairs (c <= 0), grazing ones and pairs at rest relative to each other
    drx[:500] *= 0.3
    dvx[500:600] = dvy[500:600] = 0.0
    hits = 0
    for k in range(drx.size):
        args = (drx[k], dry[k], dvx[k], dvy[k], A[k])
        fast = quadratic_time_fixed(*args, horizon[k])
        general = quadratic_time(*args, 0.0, horizon[k])
        assert _same(fast, general), (args, horizon[k], fast, general)
        hits += 0.0 < fast < math.inf
    assert hits > 1000  # the comparison covered real collisions, not only rejections


def test_exit_time_is_the_earlier_reach_of_the_two_ends():
    """exit_time's select form against min(_reach(hi - x, v, a), _reach(x - lo, -v, -a)), the
    formula it replaces: inside, on and outside either end, both signs and every magnitude of v."""
    rng = np.random.default_rng(7)
    n = 20000
    lo = rng.uniform(-1.0, 1.0, n)
    hi = lo + 0.6
    x = lo + rng.uniform(-0.1, 0.7, n)  # ~1/4 at or beyond an end
    x[:200] = lo[:200]
    x[200:400] = hi[200:400]
    v = rng.standard_normal(n) * 10.0 ** rng.uniform(-160, 160, n)
    v[400:450] = 0.0
    v[450:500] = -0.0
    v[500:520] = NO_ROUNDING_LOW
    v[520:540] = -NO_ROUNDING_HIGH
    for a in (0.0, -0.0, 3.0, -250.0):
        bad = [(x[k], v[k], a, lo[k], hi[k]) for k in range(n)
               if not _same(exit_time(x[k], v[k], a, lo[k], hi[k]),
                            min(_reach(hi[k] - x[k], v[k], a), _reach(x[k] - lo[k], -v[k], -a)))]
        assert not bad, bad[:5]
    assert exit_time(0.1, 2.0, 0.0, 0.0, 0.6) == 0.5 / 2.0
    assert exit_time(0.1, -2.0, 0.0, 0.0, 0.6) == 0.1 / 2.0
    assert exit_time(-0.01, 2.0, 0.0, 0.0, 0.6) == 0.0

