"""The candidate early rejections before the intruder's quartic solve (benchmarks/intruder_pair_calls.py,
not in the engine: the quartic is < 0.02 % of an event's time) skip only pairs that quartic_time
itself finds without a collision, on random inputs over many magnitudes and on the boundary cases;
a rejection without the rounding allowance is caught by the same inputs."""
import importlib.util
import math

import numpy as np
import pytest

from microrheology.paths import REPO_ROOT
from microrheology.simulator.collisions import quartic_time


def _module():
    spec = importlib.util.spec_from_file_location("intruder_pair_calls",
                                                  REPO_ROOT / "benchmarks" / "intruder_pair_calls.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _inputs(n=20000, seed=9):
    """Intruder-like pairs: apart by up to a skin, grazing, at contact; speeds and pulls over many
    magnitudes, along x and tilted; horizons from 1e-300 to 10 (and 0, inf)."""
    rng = np.random.default_rng(seed)
    sigma = rng.uniform(2.0, 4.5, n)
    phi = rng.uniform(0.0, 2.0 * math.pi, n)
    gap = sigma * 10.0 ** rng.uniform(-16, 0, n) * rng.choice([1.0, -1.0, 0.0], n, p=[0.8, 0.1, 0.1])
    d = sigma + gap
    drx, dry = d * np.cos(phi), d * np.sin(phi)
    dvx, dvy = rng.standard_normal((2, n)) * 10.0 ** rng.uniform(-6, 3, (2, n))
    dvx[:500] = dvy[:500] = 0.0
    dvx[500:1000], dvy[500:1000] = -dry[500:1000], drx[500:1000]   # tangential: c1 = 0 (about)
    amag = 10.0 ** rng.uniform(-3, 4.5, n) * rng.choice([1.0, -1.0], n)
    alpha = np.where(rng.random(n) < 0.5, 0.0, rng.uniform(0.0, 2.0 * math.pi, n))
    ax, ay = amag * np.cos(alpha), np.where(alpha == 0.0, 0.0, amag * np.sin(alpha))
    tmax = 10.0 ** rng.uniform(-8, 1, n)
    tmax[:100] = 1e-300
    tmax[100:200] = 0.0
    tmax[200:300] = math.inf
    return [tuple(float(v[k]) for v in (drx, dry, dvx, dvy, ax, ay, sigma, tmax)) for k in range(n)]


@pytest.fixture(scope="module")
def cases():
    rows = _inputs()
    return [(row, quartic_time(*row)) for row in rows]


def _wrong(reject, cases):
    """The rejected cases where quartic_time finds a collision (a rejection must return what it returns)."""
    return [(row, t) for row, t in cases if reject(*row) and not math.isinf(t)]


def test_rejections_skip_only_pairs_without_a_collision(cases):
    mod = _module()
    hits = sum(not math.isinf(t) for _, t in cases)
    assert hits > 1000                       # the inputs hold real collisions, not only misses
    for reject in (mod.rejected_by_signs, mod.rejected_by_bound):
        assert not _wrong(reject, cases), _wrong(reject, cases)[:3]
        assert sum(reject(*row) for row, _ in cases) > 2000   # and the test rejects many pairs


def test_a_rejection_without_the_negative_terms_is_caught(cases):
    """c0 > 0 alone (apart now) would skip collisions: the inputs are strong enough to show it."""
    assert _wrong(lambda *row: row[0] ** 2 + row[1] ** 2 - row[6] ** 2 > 0.0, cases)


def test_bound_boundary_cases():
    mod = _module()
    sigma = 2.0
    # apart by one ulp, approaching head-on: collides at once (not rejected)
    row = (math.nextafter(sigma, 3.0), 0.0, -1.0, 0.0, 1.0, 0.0, sigma, 1.0)
    assert not math.isinf(quartic_time(*row)) and not mod.rejected_by_bound(*row)
    # at contact (c0 = 0), receding: rejected by neither (the solve decides)
    row = (sigma, 0.0, 1.0, 0.0, 1.0, 0.0, sigma, 1.0)
    assert not mod.rejected_by_bound(*row) and not mod.rejected_by_signs(*row)
    # receding, pulled away: rejected by both, and quartic_time finds nothing
    row = (3.0, 0.0, 1.0, 0.0, 5.0, 0.0, sigma, 1.0)
    assert mod.rejected_by_signs(*row) and mod.rejected_by_bound(*row) and math.isinf(quartic_time(*row))
    # receding but pulled back within the horizon: collides, rejected by neither
    row = (3.0, 0.0, 1.0, 0.0, -50.0, 0.0, sigma, 10.0)
    assert not math.isinf(quartic_time(*row))
    assert not mod.rejected_by_signs(*row) and not mod.rejected_by_bound(*row)
    # the same pull back, with a horizon too short to come back: the bound rejects it
    row = (3.0, 0.0, 1.0, 0.0, -50.0, 0.0, sigma, 0.01)
    assert mod.rejected_by_bound(*row) and math.isinf(quartic_time(*row))
    # nan and inf inputs are never rejected
    for bad in (math.nan, math.inf):
        assert not mod.rejected_by_bound(3.0, 0.0, bad, 0.0, 1.0, 0.0, sigma, 1.0)
        assert not mod.rejected_by_signs(3.0, 0.0, 1.0, 0.0, 1.0, 0.0, bad, 1.0)
