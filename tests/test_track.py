"""The track geometry on exact cases: three-distance theorem, laps before a straight path comes back,
the measured first approach of a sampled path, laps of a block series."""
import math

import numpy as np
import pytest

from microrheology import track
from microrheology.simulator.forcing import pull_direction


@pytest.mark.parametrize("laps", [2, 7, 13, 100, 377, 1000])
def test_three_distance_theorem(laps):
    gaps = track.lap_gaps(track.GOLDEN_SLOPE, laps)
    sizes = np.unique(np.round(gaps, 9))
    assert gaps.size == laps and gaps.sum() == pytest.approx(1.0)
    assert sizes.size <= 3
    if sizes.size == 3:  # the largest gap is the sum of the other two
        assert sizes[2] == pytest.approx(sizes[0] + sizes[1], abs=1e-8)
    # the golden slope keeps the smallest gap ~ 1/(sqrt 5 k): within a factor 2 of it
    assert 0.5 / (math.sqrt(5) * laps) < gaps[0] < 2.0 / (math.sqrt(5) * laps) or laps <= 2


def test_axial_pull_comes_back_every_lap_and_the_golden_pull_much_later():
    L, w = 567.0, 10.0
    assert track.laps_before_approach(0.0, w, L) == 1
    assert track.approach_distance(0.0, w, L) == L
    m = track.laps_before_approach(track.GOLDEN_SLOPE, w, L)
    ex, _ = pull_direction(track.GOLDEN_SLOPE)
    brute = next(k for k in range(1, 10**5) if abs(k * track.GOLDEN_SLOPE - round(k * track.GOLDEN_SLOPE)) * L * ex < w)
    assert m == brute
    # ~ L cos(theta) / (sqrt 5 w): a Fibonacci number near it
    assert 0.3 < m / (L * ex / (math.sqrt(5) * w)) < 3.0
    assert track.approach_distance(track.GOLDEN_SLOPE, w, L) == pytest.approx(m * L / ex)


def test_first_approach_of_straight_paths():
    L, w = 200.0, 6.0
    # along x: the path meets its own start (image) after one lap, less the width
    s = np.linspace(0.0, 3 * L, 3001)
    axial = np.column_stack([s, np.full_like(s, 50.0)])
    d = track.first_approach(axial, L, w)
    assert L - w - 1.0 <= d <= L
    # tilted golden path: about the straight-path prediction
    ex, ey = pull_direction(track.GOLDEN_SLOPE)
    s = np.linspace(0.0, 60 * L, 20001)
    tilted = np.column_stack([s * ex, s * ey])
    expected = track.approach_distance(track.GOLDEN_SLOPE, w, L)
    assert expected > 5 * L
    assert track.first_approach(tilted, L, w) == pytest.approx(expected, rel=0.1)
    # a path that never comes back within the sampled length
    assert math.isinf(track.first_approach(axial[:500], L, w))


def test_path_from_blocks_is_the_exact_displacement_and_laps_average_the_blocks():
    vx = np.array([1.0, 2.0, 3.0, 4.0])
    path = track.path_from_blocks(vx, np.zeros(4), 0.5)
    assert path[-1].tolist() == [5.0, 0.0] and path.shape == (5, 2)
    t = 0.1 * np.arange(1, 101)          # block ends of 100 blocks of 0.1
    y = np.repeat([1.0, 2.0, 3.0, 4.0], 25)
    starts, means = track.lap_means(t, y, 2.5)
    assert means.tolist() == [1.0, 2.0, 3.0, 4.0]
    assert starts == pytest.approx([0.0, 2.5, 5.0, 7.5])
    assert track.lap_time(100.0, 50.0) == 2.0 and track.lap_time(100.0, 50.0, 1.0) == pytest.approx(2 * math.sqrt(2))


def _ou_modes(rates, n, dt, rng):
    """Complex OU series (time x 2 directions x modes) with unit variance and the given decay rates."""
    out = np.empty((n, 2, len(rates)), dtype=complex)
    a = np.exp(-np.asarray(rates) * dt)
    x = (rng.normal(size=(2, len(rates))) + 1j * rng.normal(size=(2, len(rates)))) / math.sqrt(2)
    for t in range(n):
        out[t] = x
        noise = (rng.normal(size=x.shape) + 1j * rng.normal(size=x.shape)) / math.sqrt(2)
        x = a * x + np.sqrt(1 - a * a) * noise
    return out


def test_viscosity_from_synthetic_transverse_currents():
    """OU modes with rates a + nu k^2 (a = 0.8, nu = 20): the fit returns nu and a within its errors."""
    rng = np.random.default_rng(1)
    k = 2 * np.pi * np.arange(1, 7) / 142.0
    true = 0.8 + 20.0 * k**2
    series = _ou_modes(true, 40000, 0.05, rng)
    rates, errors = track.decay_rates(series, 0.05)
    assert np.all(np.abs(rates - true) < 4 * errors + 0.02 * true)
    nu, dnu, a, da, fit = track.kinematic_viscosity(k, rates, errors)
    assert abs(nu - 20.0) < 4 * dnu and dnu < 3.0
    assert abs(a - 0.8) < 4 * da
    assert track.brinkman_length(20.0, 1.28, 1.0) == pytest.approx(math.sqrt(25.6))


def test_brinkman_flow_is_the_2d_brinkmanlet_in_a_large_periodic_box():
    """Against the closed form of a point force F e_x in an infinite Brinkman medium (R = r / l_B):
    u = F/(2 pi eta) [(K0 + K1/R - 1/R^2) 1 + (-K0 - 2 K1/R + 2/R^2) r r / r^2], plus the drift of the
    whole periodic host, F / (alpha L^2); beside the force (r perpendicular) u_x < 0 beyond ~l_B."""
    from scipy.special import k0, k1

    F, eta, alpha = 1.0, 10.0, 0.4
    lB = math.sqrt(eta / alpha)
    L = 60 * lB
    x, ux, uy = track.brinkman_flow(F, eta, alpha, L, points=1024, core=0.5)
    c, h, drift = int(np.argmin(abs(x))), L / 1024, F / (alpha * L * L)
    assert ux.mean() == pytest.approx(drift, rel=1e-9) and abs(uy.mean()) < 1e-15
    for R in (1.5, 2.0, 3.0, 5.0):
        j = int(round(R * lB / h))
        r = j * h / lB
        iso = k0(r) + k1(r) / r - 1 / r**2
        side, ahead = F / (2 * math.pi * eta) * iso, F / (2 * math.pi * eta) * (iso - k0(r) - 2 * k1(r) / r + 2 / r**2)
        assert ux[c + j, c] - drift == pytest.approx(side, rel=0.03)
        assert ux[c, c + j] - drift == pytest.approx(ahead, rel=0.03)
    assert ux[c + int(round(2 * lB / h)), c] < 0 < ux[c, c + int(round(2 * lB / h))]
