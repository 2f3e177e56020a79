"""Kinetic theory of the large-force limit (paper Sec. III): exact limits and invariants."""
from decimal import Decimal, getcontext

import numpy as np
import pytest
from scipy import integrate, optimize

from microrheology import kinetic


def _exact_decimal(x: float) -> tuple[float, float]:
    """(y, zeta/zeta0) of the parametric solution evaluated with 50-digit decimals."""
    getcontext().prec = 50
    xd = Decimal(repr(x))
    g = xd - 1 + (-xd).exp()
    return float(1 / g), float(xd / g)


@pytest.mark.parametrize("x", np.logspace(-4.3, 8.1, 40))
def test_friction_matches_50_digit_parametric_solution(x):
    # choose x, get the reduced force y = F m/(zeta0^2 l0) exactly, and ask for zeta(F)
    y, ratio = _exact_decimal(float(x))
    assert 1e-9 < y < 1e9  # spans the required range F/zeta0^2 = 1e-8 ... 1e8
    got = kinetic.friction(y, bare_friction=1.0, mass=1.0, free_path=1.0)
    assert got == pytest.approx(ratio, rel=1e-12)


def test_collision_time_satisfies_displacement_equation():
    force, z0, m, l0 = np.array([0.03, 1.0, 40.0, 5e4]), 0.7, 4.0, 0.3
    tc = kinetic.collision_time(force, z0, m, l0)
    tau = m / z0
    getcontext().prec = 50  # the displacement itself cancels at small t_c: evaluate it in decimals
    for f, t in zip(force, tc):
        fd, td, taud = (Decimal(repr(float(v))) for v in (f, t, tau))
        displacement = fd / Decimal(repr(z0)) * (td - taud * (1 - (-td / taud).exp()))  # Eq. (key)
        assert float(displacement) == pytest.approx(l0, rel=1e-12)
    # Eq. (key2): <v> = l0 / t_c and zeta = F/<v>
    np.testing.assert_allclose(kinetic.friction(force, z0, m, l0), force * tc / l0, rtol=1e-12)


def test_overdamped_limit_with_first_correction():
    # zeta/zeta0 = 1 + y + O(e^{-1/y}) for y -> 0
    y = np.array([1e-8, 1e-6, 1e-4, 1e-2])
    ratio = kinetic.friction(y)
    np.testing.assert_allclose(ratio, 1.0, rtol=1.1e-2)  # the limit itself
    np.testing.assert_allclose(ratio - 1.0, y, rtol=1e-6)  # and the first correction


def test_ballistic_limit_with_first_correction():
    # zeta -> sqrt(2 m F / l0) + zeta0/3 + O(y^-1/2)
    force = np.array([1e4, 1e6, 1e8])
    z0, m, l0 = 1.0, 4.0, 2.0
    zeta = kinetic.friction(force, z0, m, l0)
    limit = kinetic.friction_ballistic_limit(force, z0, m, l0)
    np.testing.assert_allclose(zeta / limit, 1.0, rtol=1e-2)
    y = kinetic.reduced_force(force, z0, m, l0)
    # next term is O(1/sqrt(y)) relative to zeta0/3: check it shrinks as y^-1/2
    remainder = zeta - limit - z0 / 3.0
    assert np.all(np.abs(remainder) < 1.0 / np.sqrt(y))
    assert kinetic.friction(7.0, bare_friction=0.0, mass=m, free_path=l0) == pytest.approx(
        np.sqrt(2 * m * 7.0 / l0), rel=1e-15)


@pytest.mark.parametrize("z0", [0.1, 1.0, 10.0, 50.0])
def test_collapse_in_reduced_force(z0):
    m, l0 = 4.0, 0.37
    y = np.logspace(-3, 5, 33)
    force = y * z0**2 * l0 / m
    master = kinetic.friction(y, 1.0, 1.0, 1.0)
    np.testing.assert_allclose(kinetic.friction(force, z0, m, l0) / z0, master, rtol=1e-12)


def test_monotone_even_and_bounded_by_both_limits():
    force = np.logspace(-6, 6, 400)
    zeta = kinetic.friction(force, 2.0, 4.0, 0.5)
    assert np.all(np.diff(zeta) > 0)
    np.testing.assert_array_equal(kinetic.friction(-force, 2.0, 4.0, 0.5), zeta)
    lower = np.maximum(2.0, kinetic.friction_ballistic_limit(force, 2.0, 4.0, 0.5))
    assert np.all(zeta >= lower * (1 - 1e-14))
    assert kinetic.friction(0.0, 2.0) == 2.0


def test_crossover_point():
    z0, m, l0 = 3.0, 4.0, 0.25
    f_x = kinetic.crossover_force(z0, m, l0)
    assert kinetic.friction_ballistic_limit(f_x, z0, m, l0) == pytest.approx(z0, rel=1e-14)
    # at the crossover y = 1/2, i.e. g(x) = 2; independent root finder
    x = optimize.brentq(lambda x: x - 1 + np.exp(-x) - 2.0, 1.0, 5.0, xtol=1e-15)
    assert kinetic.friction(f_x, z0, m, l0) / z0 == pytest.approx(x / 2.0, rel=1e-12)
    assert 1.4 < x / 2 < 1.5  # about 47 percent above both asymptotes there


def test_free_path_2d_and_3d():
    assert kinetic.free_path(0.1, 2.0, 1.0) == pytest.approx(1.0 / (0.1 * 6.0))
    assert kinetic.free_path(0.1, 1.0, 1.0, dimension=3) == pytest.approx(1.0 / (0.1 * 4 * np.pi))
    mix = kinetic.free_path([0.05, 0.05], 2.0, [1.0, 1.25])
    assert mix == pytest.approx(1.0 / (0.05 * 6.0 + 0.05 * 6.5))


def test_boltzmann_kappa_against_impact_parameter_integral():
    r0, big_m, eps = 2.0, 4.0, 0.7
    species = [(0.03, 1.0, 1.0), (0.02, 1.25, 25 / 16)]  # (n, R, m)

    def drag_per_v2(n, r, m):
        a = r0 + r
        mu = big_m * m / (big_m + m)

        def integrand(b):  # momentum along V per unit V^2 per unit impact parameter
            cos_t = np.sqrt(1.0 - (b / a) ** 2)
            return n * (1 + eps) * mu * cos_t**2

        return integrate.quad(integrand, -a, a, epsabs=0, epsrel=1e-13)[0]

    direct = sum(drag_per_v2(*s) for s in species)
    kappa = kinetic.boltzmann_kappa([s[0] for s in species], [s[1] for s in species],
                                    [s[2] for s in species], r0, big_m, eps)
    assert kappa == pytest.approx(direct, rel=1e-11)


def test_boltzmann_friction_solves_force_balance():
    kappa, z0 = 0.8, 1.3
    force = np.logspace(-3, 4, 20)
    zeta = kinetic.boltzmann_friction(force, kappa, z0)
    v = force / zeta
    np.testing.assert_allclose(z0 * v + kappa * v**2, force, rtol=1e-12)
    assert kinetic.boltzmann_friction(1e12, kappa, z0) / np.sqrt(kappa * 1e12) == pytest.approx(1, rel=1e-5)


def test_jenkins_mancini_monodisperse_matches_henderson():
    phi = 0.4
    g = kinetic.contact_value_jenkins_mancini(phi, 2.0, 2.0, 2.0, 4.0)
    assert g == pytest.approx((1 - 7 * phi / 16) / (1 - phi) ** 2, rel=1e-14)


@pytest.mark.parametrize("kwargs, name", [
    (dict(bare_friction=-1.0), "bare_friction"),
    (dict(mass=-2.0), "mass"),
    (dict(mass=0.0), "mass"),
    (dict(free_path=-0.1), "free_path"),
    (dict(free_path=np.nan), "free_path"),
    (dict(force=np.nan), "force"),
])
def test_bad_input_names_the_parameter(kwargs, name):
    args = dict(force=1.0)
    args.update(kwargs)
    with pytest.raises(ValueError, match=name):
        kinetic.friction(**args)


def test_bad_input_boltzmann():
    with pytest.raises(ValueError, match="restitution"):
        kinetic.boltzmann_kappa(0.1, 1.0, 1.0, restitution=1.5)
    with pytest.raises(ValueError, match="density"):
        kinetic.free_path(-0.1)
    with pytest.raises(ValueError, match="dimension"):
        kinetic.free_path(0.1, dimension=4)


def test_solver_converges_far_outside_the_accuracy_range():
    # round-off limit cycles of Newton once broke the convergence test (y ~ 1e8 .. 1e10)
    y = np.logspace(-12, 14, 3001)
    ratio = kinetic.friction(y)
    assert np.all(np.isfinite(ratio)) and np.all(np.diff(ratio) > 0)


@pytest.mark.parametrize("bad", ["abc", ["1", "x"], object()])
def test_a_non_number_is_named_as_given(bad):
    """kinetic.friction("abc") used to say "got NaN"."""
    with pytest.raises(ValueError, match=r"force must be a number.*got "):
        kinetic.friction(bad)
    with pytest.raises(ValueError, match="'abc'"):
        kinetic.friction(1.0, bare_friction="abc")
    with pytest.raises(ValueError, match="None"):
        kinetic.friction(None)


def test_a_bare_friction_whose_square_underflows_gives_the_ballistic_law():
    """friction(5, 1e-300) was 1e-300 (the F = 0 limit): y = F m/(zeta0^2 l0) overflowed to inf."""
    m, l0 = 4.0, 0.1
    with np.errstate(over="ignore"):
        zeta = kinetic.friction(5.0, 1e-300, m, l0)
    assert zeta == pytest.approx(np.sqrt(2 * m * 5.0 / l0), rel=1e-12)
