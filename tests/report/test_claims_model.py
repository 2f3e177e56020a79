"""Verdict rules of the schematic-model, kinetic-theory and fits parts on synthetic input."""
import math
from types import SimpleNamespace

import numpy as np
import pytest

from microrheology.mct.fig1_claims import Curves
from microrheology.report import claims
from microrheology.report.claims import fits, kinetic, margins, schematic

F = np.logspace(-2, 4, 61)


def thinning_curves(onset: float, bare: float) -> Curves:
    """zeta = bare + 100 / (1 + (F/onset)^2): flat, a 10 % drop near 0.33 onset, then zeta -> bare."""
    z = bare + 100.0 / (1.0 + (F / onset) ** 2)
    return Curves("x", 1.0, (-0.1,), F, {"linear": {-0.1: z}, "quadratic": {-0.1: z}})


def verdict(curves, key):
    return {k: v for k, _, v, _ in schematic.fig1_verdicts(curves)}[key]


def test_thinning_onset_must_be_around_one_for_yes():
    assert verdict(thinning_curves(3.0, 1.0), "thinning") == "yes"  # 10 % drop at F ~ 1
    assert verdict(thinning_curves(15.0, 1.0), "thinning") == "partly"  # at F ~ 5: the real-prefactor-abs case
    assert verdict(thinning_curves(100.0, 1.0), "thinning") == "no"


def test_bare_friction_limit_is_graded_by_how_close_it_comes():
    assert verdict(thinning_curves(1.0, 1.0), "bare") == "yes"
    assert verdict(thinning_curves(1.0, 1.3), "bare") == "partly"  # 1.3 zeta0: a second plateau above zeta0
    assert verdict(thinning_curves(1.0, 2.0), "bare") == "no"


def test_stability_condition_is_exact_without_memory_and_judged_with_it():
    assert schematic.memoryless_probe_max(10.0, 10.1)[1] < 0 < schematic.memoryless_probe_max(10.0, 9.9)[1]
    assert schematic.memoryless_probe_max(10.0, 10.1)[0] <= 1 + 1e-12
    assert schematic.stability_claim(0).verdict == "yes"
    assert schematic.stability_claim(12).verdict == "partly"


def test_kinetic_theory_rules():
    assert kinetic.free_path_claim().kind == claims.PRINTED and kinetic.free_path_claim().verdict == "error"
    lo, hi = kinetic.regime_window()
    assert lo < hi  # zeta0 = 1 ballistic and zeta0 = 50 overdamped at the same forces
    lo, hi = kinetic.regime_window(tol=1e-4)
    assert lo > hi  # so close to the limits, the crossover (five decades) leaves no window
    assert kinetic.separation_claim().verdict == "yes"


def test_ordering_of_fitted_sigma_needs_resolved_steps():
    assert fits.ordered_verdict([-0.03, -0.07, -0.12], [0.001, 0.004, 0.02]) == "yes"
    assert fits.ordered_verdict([-0.062, -0.096, -0.108], [0.007, 0.005, 0.005]) == "partly"  # 0.7 -> 0.1: 1.7 sigma
    assert fits.ordered_verdict([-0.26, -0.32, -1e-5], [0.4, 1.0, 6.0]) == "open"  # errors decide nothing
    assert fits.ordered_verdict([-0.12, -0.07, -0.03], [0.001, 0.004, 0.002]) == "no"


def test_fit_quality_is_judged_on_the_papers_fit_with_the_free_time_scale_beside_it():
    def f(r250, r1, s):
        return SimpleNamespace(rms_by_force={1.0: r1, 250.0: r250}, time_scale=s)
    assert fits.fit_quality_claim({"two-parameter": f(0.02, 0.06, 1.0)}).verdict == "yes"
    row = fits.fit_quality_claim({"two-parameter": f(0.9, 0.01, 1.0), "time-scale": f(0.02, 0.06, 2.3e-4)})
    assert row.verdict == "no" and row.number.endswith(": partly")  # our extension needs a rescaling: context only
    quality = fits.fit_quality_claim({"two-parameter": f(0.9, 0.01, 1.0), "time-scale": f(0.02, 0.06, 1.5)})
    assert quality.number.endswith(": yes")


def test_correlator_decay_rule():
    def rows(tau1, tau250):
        t = np.linspace(0.0, 100.0, 2001)
        return [dict(restitution=0.9, force=F, qx=math.pi, qy=0.0, time=x, re_phi_s=math.exp(-x / tau), im_phi_s=0.0)
                for F, tau in ((1.0, tau1), (250.0, tau250)) for x in t]
    (fast,) = fits.decay_claim(rows(20.0, 0.5))
    assert fast.verdict == "yes" and "0.55 at $F=250$, 20.1 at $F=1$" in fast.number  # first lag past 1/e
    assert fits.decay_claim(rows(20.0, 10.0))[0].verdict == "no"
    assert fits.decay_claim([]) == []


def test_sigma_order_is_judged_on_the_stationary_refit_with_the_other_fits_beside_it():
    resolved = {e: SimpleNamespace(sigma=-0.05 * (2 - e), sigma_error=0.001, v_A=200.0)
                for e in claims.data.RESTITUTIONS}
    unresolved = {e: SimpleNamespace(sigma=-0.05 * (2 - e), sigma_error=1.0, v_A=200.0)
                  for e in claims.data.RESTITUTIONS}
    point = dict(packing_fraction=0.8, restitution=0.9, force=20.0, friction=375.0, stationary=False,
                 stationarity_z=5.5)
    main = {e: [dict(point, restitution=e, force=50.0, stationary=True)] for e in claims.data.RESTITUTIONS}
    main[0.9].append(point)
    main[0.9].append(dict(point, force=0.5, friction=math.nan))  # not fitted (no finite friction): not named
    corr = {e: {"two-parameter": unresolved[e]} for e in claims.data.RESTITUTIONS}
    (row,) = fits.sigma_order_claim(resolved, corr, main, unresolved)
    assert row.verdict == "yes"  # the stationary refit decides
    assert "with every point: " in row.number and "correlators (two-parameter): " in row.number
    assert ": open; of which not stationary: $\\varphi=0.8$, $\\varepsilon=0.9$, $F=20$ ($z=5.5$)" in row.number
    (other,) = fits.sigma_order_claim(unresolved, corr, main, resolved)
    assert other.verdict == "open"
    assert fits.sigma_order_claim({0.9: resolved[0.9]}, corr) == []


def margined(curves, fine, key):
    """(verdict, detail) of one Fig. 1 rule with the numerical error from ``fine``."""
    return {k: (v, d) for k, _, v, d in schematic.fig1_verdicts(curves, fine)}[key]


def test_each_fig1_rule_is_open_at_its_threshold_within_the_numerical_error():
    # bare: zeta(F_max) 1.10 against the yes edge 1.1, the refined curve 1.15: within one error
    v, d = margined(thinning_curves(1.0, 1.1), thinning_curves(1.0, 1.15), "bare")
    assert v == margins.AT_THRESHOLD and "yes if below, partly if not" in d
    assert margined(thinning_curves(1.0, 1.3), thinning_curves(1.0, 1.31), "bare")[0] == "partly"
    # thinning: the onset (10 % drop) of zeta = 1 + 100/(1 + (F/a)^2) is F_o = a/3; the yes edge is F_o = 3
    assert margined(thinning_curves(8.0, 1.0), thinning_curves(8.0, 1.0), "thinning")[0] == "yes"
    v, d = margined(thinning_curves(8.9, 1.0), thinning_curves(9.6, 1.0), "thinning")
    assert v == margins.AT_THRESHOLD, d
    assert margined(thinning_curves(15.0, 1.0), thinning_curves(15.5, 1.0), "thinning")[0] == "partly"


def test_onset_and_minimum_are_interpolated_between_grid_forces():
    z = 1.0 + 100.0 / (1.0 + (F / 3.0) ** 2)
    assert schematic.crossing_force(F, z, 0.9 * z[0]) == pytest.approx(1.0, rel=0.02)  # exact: 1.0
    zm = np.exp((np.log(F) - np.log(140.0)) ** 2)  # a parabola in (ln F, ln zeta), minimum at 140
    assert schematic.minimum_force(F, zm) == pytest.approx(140.0, rel=1e-9)
    assert math.isnan(schematic.crossing_force(F, np.ones_like(F), 0.5))


def plateau_curves(drop: float, near_ratio: float = 1000.0) -> Curves:
    """zeta flat but for a step of ``drop`` (relative) at F = 0.1; zeta(F_min) grows by near_ratio
    from sigma = -0.1 to -0.001; the two closures equal."""
    z = np.where(F < 0.1, 1.0, 1.0 - drop)
    zs = {-0.1: 10.0 * z, -0.001: 10.0 * near_ratio * z}
    return Curves("x", 1.0, (-0.1, -0.001), F, {"linear": zs, "quadratic": dict(zs)})


def test_plateau_equivalence_and_glass_rules_carry_margins():
    assert margined(plateau_curves(0.02), plateau_curves(0.021), "plateau")[0] == "yes"
    assert margined(plateau_curves(0.08), plateau_curves(0.081), "plateau")[0] == "no"
    v, d = margined(plateau_curves(0.049), plateau_curves(0.06), "plateau")
    assert v == margins.AT_THRESHOLD and "to $|\\zeta/\\zeta(10^{-2})-1|<0.05$" in d
    assert margined(plateau_curves(0.0), plateau_curves(0.0), "equivalent")[0] == "yes"
    assert margined(plateau_curves(0.0, 1000.0), plateau_curves(0.0, 1010.0), "glass")[0] == "yes"
    assert margined(plateau_curves(0.0, 50.0), plateau_curves(0.0, 50.0), "glass")[0] == "no"
    v, _ = margined(plateau_curves(0.0, 101.0), plateau_curves(0.0, 95.0), "glass")
    assert v == margins.AT_THRESHOLD


def test_the_worst_curve_decides_and_leads_the_detail():
    c = thinning_curves(15.0, 1.0)
    c.friction["linear"][-0.1] = thinning_curves(3.0, 1.0).friction["linear"][-0.1]  # one curve: onset at 1
    v, d = margined(c, None, "thinning")
    assert v == "partly" and d.startswith("worst (") and not d.startswith("worst (linear -0.1)")


def test_short_time_share_and_relaxation_time_of_a_known_correlator():
    t = np.linspace(0.0, 50.0, 50001)
    share, tau = schematic.short_time_share(t, np.exp(-t) + 0j, np.ones_like(t))
    assert share == pytest.approx(1 - math.exp(-schematic.SHORT_TIME), rel=1e-6)
    assert tau == pytest.approx(math.log(1 / schematic.RELAXED), abs=1e-3)
    slow = schematic.short_time_share(t, np.exp(-t / 100) + 0j, np.ones_like(t))
    assert slow[0] < 0.5 and math.isinf(slow[1])  # never below 0.1 on the grid
    assert schematic._time(math.inf) == "\\infty" and schematic._time(59000.0) == "5.9\\times10^{4}"
