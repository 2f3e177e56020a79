"""Probe correlator and friction: independent solver, exact limits, symmetry, convergence, inputs."""

import numpy as np
import pytest
from mct_oracle import uniform_solve

from microrheology.mct import (DivergenceError, friction_curve, solve_host, solve_probe,
                               stability_margin)
from microrheology.mct.correlators import BLOCK_SIZE, probe_h0
from microrheology.mct.equations import (ProbeEquation, delocalisation_force,
                                          nonergodicity_parameter, probe_plateau)

SIGMA_FAR = -0.5  # far liquid: everything decays by t ~ 40, so a uniform grid can follow it


@pytest.fixture(scope="module")
def oracle_host():
    h, n = 0.004, 12000
    phi = uniform_solve(1.0, 1 + 0j, 1 + 0j, 0, np.array([0.8284271247461903 * 0.5, 2.0 * 0.5]),
                        np.zeros(n), h, n)
    return h, n, phi.real.copy()


def _oracle_probe(oracle_host, v_A, force, closure, formulation):
    h, n, host = oracle_host
    eq = ProbeEquation.build(force, v_A, closure, formulation)
    kind = 2 if formulation in ("printed", "real-prefactor") else 3
    phi_s = uniform_solve(eq.nu, eq.W, eq.P, kind, np.array([v_A]), host, h, n)
    t = np.arange(n) * h
    zeta = 1.0 + np.trapezoid(phi_s.real * host, t)
    return t, phi_s, zeta


@pytest.mark.parametrize("v_A, force, closure, formulation", [
    (5.0, 0.0, "linear", "printed"),  # F = 0: the real Sjoegren-type model
    (5.0, 0.3, "quadratic", "printed"),
    (5.0, 2.0, "linear", "real-prefactor"),
    (5.0, 2.0, "quadratic", "real-prefactor-abs"),
])
def test_probe_matches_independent_uniform_solver(oracle_host, v_A, force, closure, formulation):
    t_o, phi_o, zeta_o = _oracle_probe(oracle_host, v_A, force, closure, formulation)
    p = solve_probe(SIGMA_FAR, v_A, force, closure, formulation, block_size=512)
    m = p.t < 40
    ref = np.interp(p.t[m], t_o, phi_o.real) + 1j * np.interp(p.t[m], t_o, phi_o.imag)
    assert np.max(np.abs(p.phi_s[m] - ref)) < 2e-4  # oracle error ~ (h = 0.004)^2
    # the oracle stops at t = 48 (host still ~4e-3 there): compare int_0^48 Re[phi_s] phi dt
    mine = np.interp(t_o, p.t, p.phi_s.real) * np.interp(t_o, p.t, p.phi)
    assert 1.0 + np.trapezoid(mine, t_o) == pytest.approx(zeta_o, rel=2e-5)
    if force == 0.0:
        assert np.max(np.abs(p.phi_s.imag)) == 0.0


def test_force_zero_sjoegren_long_time_limit_in_glass():
    """Glass, F = 0: f_s/(1 - f_s) = v_A f f_s, i.e. f_s = 1 - 1/(v_A f)."""
    sigma, v_A = 0.05, 10.0
    p = solve_probe(sigma, v_A, 0.0, "linear")
    f = nonergodicity_parameter(sigma)
    assert p.phi_s[-1].real == pytest.approx(1 - 1 / (v_A * f), abs=1e-10)
    assert p.phi_s[-1].imag == 0.0


@pytest.mark.parametrize("formulation, force", [("printed", 20.0), ("real-prefactor", 3.0),
                                                ("real-prefactor-abs", 20.0)])
def test_conjugation_symmetry_quadratic_closure(formulation, force):
    """nu_s = 1 + F^2 is even in F, Omega_s^2(-F) = conj: phi_s(-F) = conj(phi_s(F))."""
    host = solve_host(-0.05)
    a = solve_probe(-0.05, 20.0, force, "quadratic", formulation, host=host)
    b = solve_probe(-0.05, 20.0, -force, "quadratic", formulation, host=host)
    assert np.max(np.abs(a.phi_s.imag)) > 1e-3
    assert np.max(np.abs(a.phi_s - np.conj(b.phi_s))) < 1e-12
    assert a.friction == pytest.approx(b.friction, rel=1e-13)


def test_friction_even_in_force_small_F():
    """zeta(F) = zeta(0) + O(F^2) for the quadratic closure."""
    host = solve_host(-0.05)
    z = [solve_probe(-0.05, 10.0, F, "quadratic", "real-prefactor", host=host).friction
         for F in (0.0, 1e-3, 2e-3)]
    d1, d2 = z[1] - z[0], z[2] - z[0]
    assert d2 == pytest.approx(4 * d1, rel=1e-2)


@pytest.mark.parametrize("closure, force", [("linear", 0.0), ("linear", 3.0), ("linear", 100.0),
                                            ("quadratic", 10.0), ("quadratic", 1000.0)])
def test_friction_converged_under_block_doubling(closure, force):
    """Default block size: doubling it changes zeta by < 1e-4 relative (v_A = 200, sigma = -0.05)."""
    z = []
    for N in (BLOCK_SIZE, 2 * BLOCK_SIZE):
        host = solve_host(-0.05, block_size=N)
        z.append(solve_probe(-0.05, 200.0, force, closure, "real-prefactor-abs", host=host).friction)
    assert abs(z[1] - z[0]) < 1e-4 * z[1], z


@pytest.mark.parametrize("force", [3000.0, 1e4])
def test_default_h0_resolves_fast_probe_scale(force):
    """Quadratic closure at large F: dividing the default h0 by 4 leaves zeta unchanged (1e-7)."""
    host = solve_host(-0.05)
    p = solve_probe(-0.05, 200.0, force, "quadratic", "real-prefactor-abs", host=host)
    assert p.h0 * (1 + force ** 2) <= 0.05
    q = solve_probe(-0.05, 200.0, force, "quadratic", "real-prefactor-abs", host=host, h0=p.h0 / 4)
    assert q.friction == pytest.approx(p.friction, rel=1e-7)


def test_unresolved_h0_gives_spurious_divergence():
    """The resolution requirement is real: h0 = 7.6e-6 (nu_s h0 = 760) at F = 1e4 'diverges'."""
    host = solve_host(-0.05)
    with pytest.raises(DivergenceError):
        solve_probe(-0.05, 200.0, 1e4, "quadratic", "real-prefactor-abs", host=host, h0=host.h0)


def test_liquid_probe_sum_rule_and_truncation():
    """Probe Laplace transform at s = 0 (real-prefactor): W int phi_s = nu_s + int m_s (int phi_s')...

    For phi_s'' + nu phi_s' + W phi_s + int m_s phi_s' = 0: W phi^(0) = nu + m^(0) (phi_s(inf) = 0).
    """
    p = solve_probe(-0.2, 10.0, 2.0, "linear", "real-prefactor")
    from microrheology.mct.solver import trapezoid
    int_phi = trapezoid(p.t, p.phi_s.real) + 1j * trapezoid(p.t, p.phi_s.imag)
    m = 10.0 * p.phi * p.phi_s.real
    assert complex(1, -2.0) * int_phi == pytest.approx(3.0 + trapezoid(p.t, m), rel=1e-4)
    assert p.friction_truncation < 1e-12


# --- glass: long-time limits and the delocalisation force ----------------------------------------
@pytest.mark.parametrize("formulation", ["real-prefactor", "real-prefactor-abs"])
def test_glass_delocalisation_force(formulation):
    sigma, v_A = 0.05, 10.0
    host = solve_host(sigma)
    Fc = delocalisation_force(sigma, v_A, formulation)
    assert 1.0 < Fc < 10.0
    below = solve_probe(sigma, v_A, 0.9 * Fc, "quadratic", formulation, host=host)
    assert below.phi_s[-1] == pytest.approx(probe_plateau(sigma, v_A, 0.9 * Fc, formulation), abs=1e-8)
    assert abs(below.phi_s[-1]) > 0.1
    try:
        above = solve_probe(sigma, v_A, 1.1 * Fc, "quadratic", formulation, host=host)
        assert abs(above.phi_s[-1]) < 1e-8  # delocalised
    except DivergenceError:
        assert formulation == "real-prefactor"  # its m_s turns negative once Re phi_s < 0


def test_printed_glass_plateau_force_independent():
    """Where the printed glass probe is stable (F = 0.3, 5; it diverges at F ~ 0.5..3, and whether
    a point that close to the boundary diverges depends on the block size) f_s is F-independent."""
    sigma, v_A = 0.05, 10.0
    host = solve_host(sigma)
    f_s = 1 - 1 / (v_A * nonergodicity_parameter(sigma))
    for F in (0.0, 0.3, 5.0):
        p = solve_probe(sigma, v_A, F, "quadratic", "printed", host=host)
        assert p.phi_s[-1] == pytest.approx(f_s, abs=1e-10)


# --- stability criterion against the solver -------------------------------------------------------
def _plateau_memory(sigma, v_A):
    """Kernel on the host plateau, v_A f_c f_s = v_A f_c - 1 (printed probe plateau)."""
    from microrheology.mct.equations import F_C
    return max(v_A * F_C - 1.0, 0.0)


@pytest.mark.parametrize("closure", ["linear", "quadratic"])
def test_printed_divergence_where_criterion_says_unstable(closure):
    """Printed model, v_A = 200: unstable by both the short-time (M = v_A) and the plateau criterion
    -> DivergenceError; stable by both -> a solution with |phi_s| <= 1."""
    sigma, v_A = -0.05, 200.0
    host = solve_host(sigma)
    Mp = _plateau_memory(sigma, v_A)
    checked = {"unstable": 0, "stable": 0}
    for F in np.logspace(-2, 4, 25):
        short = stability_margin(F, v_A, closure, "printed")
        plateau = stability_margin(F, v_A, closure, "printed", memory=Mp)
        if short < 0 and plateau < 0:
            with pytest.raises(DivergenceError):
                solve_probe(sigma, v_A, F, closure, "printed", host=host)
            checked["unstable"] += 1
        elif short > 0 and plateau > 0:
            p = solve_probe(sigma, v_A, F, closure, "printed", host=host)
            assert np.max(np.abs(p.phi_s)) <= 1.0 + 1e-6
            checked["stable"] += 1
    assert checked["unstable"] >= 5 and checked["stable"] >= 3, checked


def test_stability_margin_limits():
    """No memory: the printed criterion is nu_s > F (paper Eq. 5); short-time: F^2 (1+v_A) < nu_s^2."""
    assert stability_margin(2.0, 0.0, "linear", "printed") > 0
    F = 3.0
    nu = 1 + F * F
    v_c = nu ** 2 / F ** 2 - 1  # marginal v_A for the printed model
    assert stability_margin(F, v_c * 0.99, "quadratic", "printed") > 0
    assert stability_margin(F, v_c * 1.01, "quadratic", "printed") < 0
    assert np.all(stability_margin(np.logspace(-2, 4, 50), 200.0, "linear", "real-prefactor") > 0)


def test_divergence_error_reports_time_and_force():
    with pytest.raises(DivergenceError) as info:
        solve_probe(-0.05, 200.0, 1.0, "quadratic", "printed")
    err = info.value
    assert isinstance(err, ArithmeticError)
    assert err.force == 1.0 and 0 < err.time < 10
    assert "F = 1" in str(err) and "t = " in str(err)


def test_friction_curve_reuses_host_and_reports_divergence():
    host = solve_host(-0.05)
    F = np.array([0.0, 1.0, 100.0])
    z, t_div = friction_curve(-0.05, 200.0, F, "quadratic", "printed", host=host, return_status=True)
    assert np.isnan(z[1]) and t_div[1] > 0
    assert np.isfinite(z[[0, 2]]).all() and np.isnan(t_div[[0, 2]]).all()
    with pytest.raises(DivergenceError):
        friction_curve(-0.05, 200.0, F, "quadratic", "printed", host=host)
    z2 = friction_curve(-0.05, 200.0, [0.0, 100.0], "quadratic", "printed")
    assert np.allclose(z2, z[[0, 2]], rtol=1e-14)


def test_probe_h0_resolves_nu_s():
    for closure in ("linear", "quadratic"):
        for F in (0.0, 1.0, 1e2, 1e4):
            eq = ProbeEquation.build(F, 200.0, closure, "printed")
            h0, shift = probe_h0(eq, 2.0 ** -17)
            assert h0 * eq.nu <= 0.05 and h0 <= 2.0 ** -17


# --- bad input -------------------------------------------------------------------------------------
@pytest.mark.parametrize("kwargs, match", [
    (dict(v_A=-1.0), "v_A"), (dict(v_A=float("nan")), "v_A"), (dict(force=float("nan")), "force"),
    (dict(force=float("inf")), "force"), (dict(closure="cubic"), "closure"),
    (dict(formulation="typo"), "formulation"), (dict(force=-1.0), "force"),
    (dict(sigma=-2.0), "sigma"),
])
def test_bad_probe_input(kwargs, match):
    args = dict(sigma=-0.1, v_A=10.0, force=1.0, closure="linear", formulation="real-prefactor")
    args.update(kwargs)
    with pytest.raises(ValueError, match=match):
        solve_probe(args.pop("sigma"), args.pop("v_A"), args.pop("force"), args.pop("closure"),
                    args.pop("formulation"))


def test_bad_host_argument():
    host = solve_host(-0.1)
    with pytest.raises(ValueError, match="sigma"):
        solve_probe(-0.2, 10.0, 1.0, "linear", host=host)
    with pytest.raises(ValueError, match="h0"):
        solve_probe(-0.1, 10.0, 1.0, "linear", host=host, h0=host.h0 / 3)
    with pytest.raises(ValueError, match="forces"):
        friction_curve(-0.1, 10.0, [1.0, float("nan")], "linear", host=host)


def test_converged_friction_curve_refines_until_rtol():
    from microrheology.mct import converged_friction_curve

    r = converged_friction_curve(-0.05, 200.0, [0.0, 100.0, 1e4], "quadratic",
                                 "real-prefactor-abs", rtol=1e-4)
    assert np.all(r.change < 1e-4) and np.all(np.isnan(r.diverged_at))
    for k, F in enumerate(r.forces):  # the returned value is the solution at the returned N
        host = solve_host(-0.05, block_size=int(r.block_size[k]))
        z = solve_probe(-0.05, 200.0, F, "quadratic", "real-prefactor-abs", host=host).friction
        assert r.friction[k] == z
    d = converged_friction_curve(-0.05, 200.0, [1.0], "quadratic", "printed", max_block_size=2048)
    assert np.isnan(d.friction[0]) and d.diverged_at[0] > 0


def test_claims_detect_a_flat_curve():
    """The claim functions are not vacuous: a force-independent curve fails thinning and minimum."""
    from microrheology.mct.fig1_claims import Curves
    from microrheology.report.claims.schematic import fig1_verdicts

    F = np.logspace(-2, 4, 61)
    flat = {cl: {s: np.full(F.size, 10.0 / abs(s)) for s in (-0.1, -0.01)} for cl in ("linear", "quadratic")}
    v = {k: verdict for k, _, verdict, _ in fig1_verdicts(Curves("x", 1.0, (-0.1, -0.01), F, flat))}
    assert v["solvable"] == v["plateau"] == v["equivalent"] == "yes"
    assert v["glass"] == "no"  # zeta grows only x10 between the two sigma (threshold x100)
    assert v["thinning"] == v["bare"] == v["minimum"] == "no"
