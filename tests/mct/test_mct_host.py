"""F12 host: exact long-time limits, MCT asymptotics and the sum rule."""
import math

import numpy as np
import pytest
from scipy.optimize import brentq
from scipy.special import gamma as G

from microrheology.mct import solve_host, solver
from microrheology.mct.equations import (EXPONENT_A, EXPONENT_B, F_C, GAMMA, LAMBDA, V1C, V2C,
                                          nonergodicity_parameter)


def test_constants_are_the_exact_f12_values():
    """f_c, lambda, a, b, gamma from their defining equations (not from the solver)."""
    assert V1C == pytest.approx(2 * math.sqrt(2) - 2, rel=1e-15)
    # at the critical point f/(1-f) = v1 f + v2 f^2 has a double root f_c
    g = lambda f: f / (1 - f) - V1C * f - V2C * f * f  # noqa: E731
    dg = lambda f: 1 / (1 - f) ** 2 - V1C - 2 * V2C * f  # noqa: E731
    assert abs(g(F_C)) < 1e-14 and abs(dg(F_C)) < 1e-14
    assert LAMBDA == pytest.approx((1 - F_C) ** 3 * V2C, rel=1e-14)
    a = brentq(lambda x: G(1 - x) ** 2 / G(1 - 2 * x) - LAMBDA, 0.01, 0.49, xtol=1e-14)
    b = brentq(lambda x: G(1 + x) ** 2 / G(1 + 2 * x) - LAMBDA, 0.01, 1.0, xtol=1e-14)
    assert a == pytest.approx(EXPONENT_A, abs=1e-9)
    assert b == pytest.approx(EXPONENT_B, abs=1e-9)
    assert GAMMA == pytest.approx(2.3383804853, abs=1e-9)


@pytest.mark.parametrize("sigma", [0.1, 1e-2, 1e-4])
def test_glass_plateau_is_the_nonergodicity_parameter(sigma):
    h = solve_host(sigma, t_max=1e12)
    f = nonergodicity_parameter(sigma)
    assert h.phi[-1] == pytest.approx(f, abs=1e-8)
    assert math.isnan(h.tau_alpha)


def test_plateau_square_root_near_transition():
    """f - f_c ~ (1 - f_c) sqrt(sigma) (asymptotic), from the solver's plateau."""
    sig = 1e-6
    f = solve_host(sig, t_max=1e14).phi[-1]
    assert (f - F_C) / math.sqrt(sig) == pytest.approx(1 - F_C, rel=1e-3)


def test_critical_decay_exponent_a_and_lambda():
    """At sigma = 0: phi - f_c ~ t^-a. Local log-slope at t ~ 1e8..1e12 against a; lambda from it."""
    h = solve_host(0.0, t_max=1e13)
    t, phi = h.t, h.phi
    i, j = np.searchsorted(t, 1e8), np.searchsorted(t, 1e12)
    a_num = -math.log((phi[j] - F_C) / (phi[i] - F_C)) / math.log(t[j] / t[i])
    assert a_num == pytest.approx(EXPONENT_A, rel=2e-3)  # leading correction ~ t^-a: measured 1e-4
    lam = G(1 - a_num) ** 2 / G(1 - 2 * a_num)
    assert lam == pytest.approx(LAMBDA, rel=2e-3)


def test_tau_alpha_scaling_exponent_gamma():
    """tau_alpha ~ |sigma|^-gamma; the local exponent approaches gamma as sigma -> 0-."""
    sig = np.array([-1e-3, -1e-4, -1e-5])
    tau = np.array([solve_host(s).tau_alpha for s in sig])
    local = -np.diff(np.log(tau)) / np.diff(np.log(-sig))
    assert local[-1] == pytest.approx(GAMMA, rel=5e-3)
    assert abs(local[-1] - GAMMA) < abs(local[0] - GAMMA)  # corrections shrink towards sigma = 0


@pytest.mark.parametrize("sigma", [-0.5, -0.05])
def test_liquid_sum_rule(sigma):
    """int phi dt = nu/Omega^2 + int m dt (Laplace transform at s = 0)."""
    h = solve_host(sigma)
    m = h.v1 * h.phi + h.v2 * h.phi ** 2
    lhs = solver.trapezoid(h.t, h.phi)
    rhs = 1.0 + solver.trapezoid(h.t, m)
    assert lhs == pytest.approx(rhs, rel=1e-4)


def test_default_t_max_reaches_1e3_tau_alpha():
    for sigma in (-0.3, -0.01, -1e-4):
        h = solve_host(sigma)
        assert h.t_max >= 1e3 * h.tau_alpha
        assert abs(h.phi[-1]) < 1e-12


@pytest.mark.parametrize("kwargs", [dict(block_size=30), dict(block_size=8), dict(h0=0.0),
                                    dict(h0=float("nan")), dict(t_max=-1.0)])
def test_bad_grid_arguments(kwargs):
    with pytest.raises(ValueError):
        solve_host(-0.1, **kwargs)


@pytest.mark.parametrize("sigma", [float("nan"), -1.5, "x", float("inf")])
def test_bad_sigma(sigma):
    with pytest.raises(ValueError, match="sigma"):
        solve_host(sigma)
