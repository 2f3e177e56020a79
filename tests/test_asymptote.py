"""The large-force asymptote zeta = sqrt(F) Phi(zeta0 / sqrt F) (microrheology.asymptote and the
scaled kinetic theory), on synthetic data of known answer."""
import math

import numpy as np
import pytest

from microrheology import asymptote, kinetic, track

S = track.GOLDEN_SLOPE


def row(force, z0, n, zeta, err=None, T=1.0, stationary=True, slope=S):
    err = 0.005 * zeta if err is None else err
    v = force / zeta
    u = (force / z0 - v) / (n - 1)
    return {"packing_fraction": 0.8, "restitution": 0.9, "bare_friction": z0, "force": force, "particles": n,
            "friction": zeta, "friction_error": err, "pull_slope": slope, "stationary": stationary, "temperature": T,
            "friction_host_frame": force / (v - u), "friction_host_frame_error": err, "driving_temperature": 1.0,
            "ahead_temperature": math.nan, "collision_partner_temperature": math.nan,
            "fresh_partner_temperature": math.nan}


def phi_true(x):
    # a finite limit with a linear correction as steep as the committed N = 16000 ladder's
    # (Phi 1.456, 1.532, 1.667 at x = 0.0071, 0.0141, 0.0283): a = 10 x / Phi rises with x
    return 1.4 + 10.0 * x


def test_the_kinetic_theories_obey_the_scaling_exactly_and_their_limits_are_the_ballistic_ones():
    rng = np.random.default_rng(2)
    f, z0 = 10 ** rng.uniform(1, 5, 20), 10 ** rng.uniform(-2, 1, 20)
    x = z0 / np.sqrt(f)
    paper = np.sqrt(f) * kinetic.scaled_friction(x, 4.0, 0.8)
    assert kinetic.friction(f, z0, 4.0, 0.8) == pytest.approx(paper, rel=1e-12)
    boltzmann = np.sqrt(f) * kinetic.boltzmann_scaled_friction(x, 1.5)
    assert kinetic.boltzmann_friction(f, 1.5, z0) == pytest.approx(boltzmann, rel=1e-12)
    assert kinetic.scaled_friction(0.0, 4.0, 0.8) == pytest.approx(math.sqrt(2 * 4.0 / 0.8))
    assert kinetic.scaled_friction_limit(4.0, 0.8) == pytest.approx(math.sqrt(10.0))
    # first corrections: + x/3 (paper), + x/2 (Boltzmann)
    assert (kinetic.scaled_friction(1e-3, 4.0, 0.8) - math.sqrt(10.0)) / 1e-3 == pytest.approx(1 / 3, rel=1e-2)
    assert (kinetic.boltzmann_scaled_friction(1e-3, 1.5) - math.sqrt(1.5)) / 1e-3 == pytest.approx(0.5, rel=1e-2)
    with pytest.raises(ValueError, match="x"):
        kinetic.scaled_friction(-1.0)


def test_kinetic_phi0_of_the_paper_host_by_hand():
    # phi 0.8, half small (R 1, m 1) half big (R 5/4, m 25/16): n = 0.8 / (pi (1 + 25/16) / 2) per disk
    n = 0.8 / (math.pi * (1 + 25 / 16) / 2)
    l0 = 1 / (n / 2 * (2 * 3.0 + 2 * 3.25))
    mu_s, mu_b = 4 / 5, 4 * 25 / 16 / (4 + 25 / 16)
    kappa = 4 / 3 * 1.9 * n / 2 * (mu_s * 3.0 + mu_b * 3.25)
    k = asymptote.kinetic_phi0(0.8, 0.9)
    assert k["free_path"] == pytest.approx(l0) and k["paper"] == pytest.approx(math.sqrt(8 / l0))
    assert k["boltzmann"] == pytest.approx(math.sqrt(kappa)) and k["enskog"] > 2 * k["boltzmann"]
    with pytest.raises(ValueError, match="packing_fraction"):
        asymptote.kinetic_phi0(1.2)


def test_a_finite_limit_is_recovered_with_errors_that_cover_it_and_beats_the_power_law():
    rng = np.random.default_rng(7)
    x = np.array([0.0018, 0.0035, 0.0071, 0.0141, 0.0283])
    dphi = 0.006 * phi_true(x)
    hits, favoured = 0, 0
    for _ in range(300):
        est = asymptote.phi0_estimate(x, phi_true(x) + rng.normal(0, dphi), dphi)
        hits += abs(est.value - 1.4) <= est.stat
        favoured += est.power_delta_chi2 > 0
    assert 0.60 < hits / 300 < 0.76  # a 1-sigma interval
    assert favoured / 300 > 0.95
    exact = asymptote.phi0_estimate(x, phi_true(x), dphi)
    assert exact.value == pytest.approx(1.4) and exact.fits["linear"].params[1] == pytest.approx(10.0)
    # the quadratic form holds the line (same Phi(0)); the sqrt form cannot and fails its chi^2 test
    assert exact.sys == pytest.approx(0.0, abs=1e-9) and exact.total == pytest.approx(exact.stat)
    assert exact.failing == ("sqrt",) and exact.sys_all > 10 * exact.stat and exact.valid
    assert exact.fits["linear"].chi2 == pytest.approx(0.0, abs=1e-12) and exact.fits["power"].p < 1e-6


def test_a_power_law_has_no_finite_limit_the_linear_form_fails_and_the_second_forms_disagree():
    x = np.geomspace(0.002, 0.03, 5)
    phi = 3.0 * x**0.12
    dphi = 0.003 * phi
    est = asymptote.phi0_estimate(x, phi, dphi)
    power = est.fits["power"]
    assert power.params[1] == pytest.approx(0.12) and power.chi2 == pytest.approx(0.0, abs=1e-12)
    assert est.power_delta_chi2 < 0 and not est.valid and est.sys_all > 0.1
    with pytest.raises(ValueError, match="form"):
        asymptote.fit_form(x, phi, dphi, "cubic")
    with pytest.raises(ValueError, match="at least 4 points"):
        asymptote.fit_form(x[:3], phi[:3], dphi[:3], "quadratic")
    with pytest.raises(ValueError, match="at least 3 points"):
        asymptote.phi0_estimate(x[:2], phi[:2], dphi[:2])


def test_three_points_leave_the_quadratic_form_unfitted():
    x = np.array([0.007, 0.014, 0.032])
    est = asymptote.phi0_estimate(x, phi_true(x), 0.005 * phi_true(x))  # loose: the sqrt form passes
    assert est.unfitted == ("quadratic",) and set(est.fits) == {"linear", "sqrt", "power"}
    assert est.value == pytest.approx(1.4) and est.failing == ()
    assert est.sys == pytest.approx(abs(est.fits["sqrt"].phi0 - 1.4)) and est.sys > 0.05
    tight = asymptote.phi0_estimate(x, phi_true(x), 0.0005 * phi_true(x))
    assert tight.failing == ("sqrt",) and tight.sys_all == pytest.approx(est.sys)
    # no second form passes: the spread to the failing one, not zero (one form left measures no spread)
    assert tight.sys == tight.sys_all and tight.sys_from_failing and not est.sys_from_failing


def collapsing_rows(n=16000, broken=None):
    rows = []
    for f, z0s in ((5000.0, (0.125, 0.25, 0.5, 1.0, 2.0)), (20000.0, (0.5, 1.0)), (1000.0, (1.0,))):
        for z0 in z0s:
            zeta = math.sqrt(f) * phi_true(z0 / math.sqrt(f)) * (1.05 if (f, z0) == broken else 1.0)
            rows.append(row(f, z0, n, zeta, T=2.0))
    return rows


def test_collapse_points_fall_on_one_curve_and_the_broken_one_is_named():
    pts = asymptote.collapse_points(collapsing_rows() + [row(5000.0, 1.0, 16000, 100.0, slope=0.0)])
    assert len(pts) == 8 and all(not p["driven"] for p in pts)
    p = next(p for p in pts if p["bare_friction"] == 0.125)
    assert p["x"] == pytest.approx(0.125 / math.sqrt(5000)) and p["phi"] == pytest.approx(phi_true(p["x"]))
    v = 5000 / (math.sqrt(5000) * p["phi"])
    assert p["drift_fraction"] == pytest.approx((5000 / 0.125 - v) / 15999 / v)
    assert p["speed_ratio"] == pytest.approx(v / math.sqrt(2.0)) and p["driving_share"] == pytest.approx(0.5)
    good = asymptote.collapse_spread(pts)
    assert good["rms_relative"] < 1e-3 and good["chi2"] < 1e-3
    bad = asymptote.collapse_spread(asymptote.collapse_points(collapsing_rows(broken=(20000.0, 0.5))))
    assert bad["worst"][:2] == (20000.0, 0.5) and bad["p"] < 1e-6
    pairs = asymptote.equal_x_pairs(pts)  # F 5000 with zeta0 0.25, 0.5 and F 20000 with 0.5, 1
    assert sorted(p["x"] for p in pairs) == pytest.approx([0.25 / math.sqrt(5000), 0.5 / math.sqrt(5000)])
    assert all(p["forces"] == (5000.0, 20000.0) and p["difference"] == pytest.approx(0.0, abs=1e-12) for p in pairs)
    broken = asymptote.equal_x_pairs(asymptote.collapse_points(collapsing_rows(broken=(20000.0, 0.5))))
    worse = next(p for p in broken if p["x"] == pytest.approx(0.25 / math.sqrt(5000)))
    assert worse["difference"] / worse["phi"][0] == pytest.approx(0.05) and worse["z"] > 5


def test_slow_intruders_are_driven_and_left_out():
    rows = collapsing_rows() + [row(250.0, 1.0, 16000, 30.0, T=1.0)]  # V = 8.3 < 10 sqrt(T)
    pts = asymptote.collapse_points(rows)
    (slow,) = [p for p in pts if p["driven"]]
    assert slow["force"] == 250.0 and slow["speed_ratio"] == pytest.approx(250 / 30)
    spread = asymptote.collapse_spread(pts)
    assert spread["points"] == 8 and spread["left_out"] == [(250.0, 1.0, 16000, pytest.approx(250 / 30))]
    assert not any(e["force"] == 250.0 for e in asymptote.local_exponents(pts))


def test_local_exponent_of_a_power_law_is_one_half_minus_half_its_slope():
    pts = asymptote.collapse_points([row(5000.0, z0, 16000, math.sqrt(5000) * 3.0 * (z0 / math.sqrt(5000)) ** 0.1)
                                     for z0 in (0.25, 0.5, 1.0, 2.0)])
    ex = asymptote.local_exponents(pts)
    assert len(ex) == 3 and all(e["a"] == pytest.approx(0.1) and e["exponent"] == pytest.approx(0.45) for e in ex)
    # relative errors 0.5 % on each Phi: sqrt(2) 0.005 / ln 2 on a, half that on the exponent
    assert ex[0]["a_error"] == pytest.approx(math.sqrt(2) * 0.005 / math.log(2))
    assert ex[0]["exponent_error"] == pytest.approx(ex[0]["a_error"] / 2)


def test_limit_points_are_the_n_to_infinity_limits_on_the_collapse():
    rows = []
    for f, z0 in ((5000.0, 0.5), (5000.0, 1.0), (20000.0, 1.0)):
        limit = math.sqrt(f) * phi_true(z0 / math.sqrt(f))
        for n in (4000, 16000, 64000):
            rows.append(row(f, z0, n, limit + 2e5 / n, err=0.5, T=1.0 + 1e5 / n))
    rows.append(row(5000.0, 2.0, 16000, 130.0))  # one box: no limit
    pts = asymptote.limit_points(rows)
    # x = 0.5 / sqrt(5000) = 1 / sqrt(20000) < 1 / sqrt(5000): the two equal-x limits first, F 5000 zeta0 1 last
    assert len(pts) == 3 and (pts[-1]["force"], pts[-1]["bare_friction"]) == (5000.0, 1.0)
    for p in pts:
        assert p["phi"] == pytest.approx(phi_true(p["x"])) and p["sizes"] == (4000, 16000, 64000)
        assert p["phi_error"] == pytest.approx(math.hypot(p["phi_stat"], p["phi_sys"]))
    assert sorted(p["x"] for p in pts) == [p["x"] for p in pts]


def test_the_residuals_are_each_points_distance_from_the_line_in_its_errors():
    x = np.array([0.005, 0.01, 0.02, 0.03])
    dphi = np.full(4, 0.01)
    phi = 1.3 + 14.0 * x
    phi[2] += 0.05  # one point 5 errors up (before the fit pulls the line toward it)
    est = asymptote.phi0_estimate(x, phi, dphi)
    line = est.fits["linear"].params
    assert est.residuals == pytest.approx(tuple((phi - line[0] - line[1] * x) / dphi))
    assert int(np.argmax(np.abs(est.residuals))) == 2 and sum(r * r for r in est.residuals) == pytest.approx(
        est.fits["linear"].chi2)
