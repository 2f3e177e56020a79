"""host_order on configurations with known answers: a crystal, an ideal gas, a demixed lattice."""
import math

import numpy as np
import pytest

from microrheology import host_order as ho


def triangular(n_side: int, spacing: float = 2.2):
    """A triangular lattice of n_side x n_side disks filling a periodic box (approximately square)."""
    i, j = np.meshgrid(np.arange(n_side), np.arange(n_side), indexing="ij")
    pos = np.stack([spacing * (i + 0.5 * (j % 2)), spacing * math.sqrt(3) / 2 * j], axis=-1).reshape(-1, 2)
    return pos, spacing * n_side, spacing * math.sqrt(3) / 2 * n_side


def test_a_crystal_has_long_range_bond_order():
    pos, Lx, Ly = triangular(20)
    pos[:, 1] *= Lx / Ly  # a square box, the lattice stretched by ~15 %: neighbours keep their angles to ~5 degrees
    radii = np.ones(len(pos))
    p6 = ho.psi6(pos, radii, Lx, -1)
    assert np.all(np.abs(p6) > 0.6)
    g6 = ho.orientational_correlation(pos, radii, Lx, -1, np.linspace(0, 20, 11))
    assert np.nanmin(g6[1:]) > 0.4  # no decay across the box


def test_an_ideal_gas_has_no_bond_order_and_flat_pair_correlations():
    rng = np.random.default_rng(1)
    L, n = 60.0, 1500
    pos = rng.uniform(0, L, (n, 2))
    radii = np.where(np.arange(n) % 2 == 0, 1.0, 1.25)
    bins = np.linspace(2.0, 20.0, 10)
    g6 = ho.orientational_correlation(pos, radii, L, -1, bins)
    assert np.all(np.abs(g6) < 0.05)
    for g in ho.pair_correlations(pos, radii, L, -1, bins).values():
        assert np.allclose(g, 1.0, atol=0.15)
    like, shuffled = ho.like_neighbour_fraction(pos, radii, L, -1, shuffles=5)
    assert like == pytest.approx(shuffled, abs=0.03)


def test_demixing_raises_the_like_neighbour_fraction():
    pos, L, _ = triangular(20)
    pos[:, 1] *= L / _
    radii = np.where(pos[:, 0] < L / 2, 1.0, 1.05)  # two halves, one species each
    like, shuffled = ho.like_neighbour_fraction(pos, radii, L, -1, shuffles=5)
    assert like > 0.85 and shuffled == pytest.approx(0.5, abs=0.05)


def test_correlation_length_of_an_exponential():
    r = np.linspace(0, 30, 61)
    xi, err = ho.correlation_length(r, 0.3 * np.exp(-r / 5.0), 4.0)
    assert xi == pytest.approx(5.0, rel=1e-9) and err < 1e-6
