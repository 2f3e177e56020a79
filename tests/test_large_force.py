"""Reduction of the large-force sweep (microrheology.large_force) on synthetic data with a known answer."""

import math

import numpy as np
import pytest

from microrheology import large_force as lf
from microrheology.campaign.point import StatePoint


def test_extrapolation_recovers_the_limit_and_its_error():
    rng = np.random.default_rng(3)
    n = np.array([1000.0, 4000.0, 16000.0, 64000.0])
    truth, b = 100.0, 2.0e4  # zeta(N) = 100 + 2e4 / N
    dy = np.array([0.5, 0.5, 0.6, 0.8])
    hits, z = 0, []
    for _ in range(400):
        y = truth + b / n + rng.normal(0, dy)
        e = lf.extrapolate(1 / n, y, dy)
        hits += abs(e.intercept - truth) <= e.intercept_error
        z.append(e.z_smallest_x)
    assert 0.60 < hits / 400 < 0.76  # a 1-sigma interval holds the truth ~68 % of the time
    exact = lf.extrapolate(1 / n, truth + b / n, dy)
    assert exact.intercept == pytest.approx(truth) and exact.slope == pytest.approx(b)
    assert exact.chi2 == pytest.approx(0, abs=1e-12) and exact.dof == 2 and exact.consistent


def test_two_points_give_the_exact_line_with_propagated_errors():
    e = lf.extrapolate([0.25, 1.0], [12.0, 15.0], [0.1, 0.2])
    assert e.intercept == pytest.approx(11.0) and e.slope == pytest.approx(4.0) and e.dof == 0
    # intercept = (4 y1 - y2)/3: error sqrt(16 * 0.01 + 0.04)/3
    assert e.intercept_error == pytest.approx(np.sqrt(16 * 0.01 + 0.04) / 3)


def test_largest_box_far_from_the_limit_is_flagged():
    e = lf.extrapolate([1e-3, 2.5e-4, 6.25e-5], [130.0, 110.0, 104.0], [0.3, 0.3, 0.3])
    assert not e.consistent and e.z_smallest_x > 2


def test_local_exponent_of_power_laws_and_the_kinetic_crossover():
    f = np.logspace(2, 4.3, 7)
    x, s, err = lf.local_exponent(f, 3.0 * f**0.5, 0.01 * 3.0 * f**0.5)
    assert np.allclose(s, 0.5) and np.allclose(x, np.sqrt(f[:-1] * f[1:]))
    assert np.allclose(err, np.sqrt(2) * 0.01 / np.diff(np.log(f)))
    # zeta = [1 + sqrt(1 + 4 kappa F)]/2 (Boltzmann drag + bare friction) tends to 1/2 from below
    zb = 0.5 * (1 + np.sqrt(1 + 4 * 0.05 * f))
    _, s, _ = lf.local_exponent(f, zb, 0 * zb)
    assert np.all(np.diff(s) > 0) and np.all(s < 0.5) and s[-1] > 0.48


def test_heated_host_scaling_collapses_an_exactly_scaled_family():
    def zeta_t1(f):
        return 4.0 * f**0.45
    curves = []
    for t in (1.0, 3.0, 10.0):
        f = np.array([250.0, 1000.0, 5000.0, 20000.0])
        z = np.sqrt(t) * zeta_t1(f / t)  # exact hard-disk scaling
        curves.append(lf.heated_host_scaling(f, z, np.full(f.size, t)))
    assert lf.collapse_spread(curves) == pytest.approx(0.0, abs=1e-12)
    raw = [(c[0] * 1.0, c[1] * k) for c, k in zip(curves, (1.0, 1.1, 1.2))]
    assert lf.collapse_spread(raw) > 0.05


def test_bad_input_is_refused_with_the_parameter_named():
    with pytest.raises(ValueError, match="dy"):
        lf.extrapolate([1, 2], [1, 2], [0.1, 0])
    with pytest.raises(ValueError, match="force must increase"):
        lf.local_exponent([2, 1], [1, 1], [0, 0])
    with pytest.raises(ValueError, match="temperature"):
        lf.heated_host_scaling([1.0], [1.0], [-1.0])
    with pytest.raises(ValueError, match="x"):
        lf.extrapolate([1.0, float("nan")], [1, 2], [1, 1])


def test_limit_table_groups_by_force_and_extrapolates_where_two_sizes_exist():
    def row(f, n, z, eps=0.9):
        return {"packing_fraction": 0.8, "restitution": eps, "bare_friction": 1.0, "force": f, "particles": n,
                "friction": z, "friction_error": 0.01 * z, "temperature": 1.0 + 1e3 / n, "ahead_temperature": 1.0}
    rows = [row(1000.0, n, 60.0 + 4e3 / n) for n in (1000, 4000, 16000)]
    rows += [row(5000.0, 1000, 120.0), row(5000.0, 250, 90.0), row(1000.0, 1000, 1.0, eps=0.1),
             row(100.0, 1000, 70.0), row(100.0, 4000, 65.0)]  # below min_force
    table = lf.limit_table(rows, 0.9)
    assert [t["force"] for t in table] == [1000.0, 5000.0]
    assert table[0]["sizes"] == [1000, 4000, 16000]
    assert table[0]["limit"].intercept == pytest.approx(60.0) and table[1]["limit"] is None
    assert table[1]["sizes"] == [1000]  # N = 250 is below min_particles
    # partner temperatures: carried per size, NaN where the row has none (runs before the observable)
    assert np.isnan(table[0]["fresh_partner_temperature"]).all()
    rows[0]["fresh_partner_temperature"] = 3.0
    assert lf.limit_table(rows, 0.9)[0]["fresh_partner_temperature"][0] == 3.0
    # another packing fraction is another table
    assert lf.limit_table(rows, 0.9, packing_fraction=0.05) == []


def test_best_estimate_is_the_justified_limit_else_the_largest_box():
    n = np.array([1000, 4000, 16000], float)
    good = _entry(500.0, n, 50.0 + 1e4 / n, 1.0 + 2e3 / n)
    good["justified"] = lf.justified_limit(lf.form_limits(good))
    value, error, what = lf.best_estimate(good)
    assert what == "limit" and value == pytest.approx(50.0) and error == good["justified"].intercept_error
    bad = _entry(5000.0, n, 200.0 - 8.5 * np.log(n), 1.0 + 2e3 / n)
    bad["justified"] = None
    assert lf.best_estimate(bad) == (pytest.approx(200.0 - 8.5 * np.log(16000)), pytest.approx(bad["error"][2]),
                                     "N=16000")


def test_heating_bound_algebra():
    # <1/m> = 0.5 / 1 + 0.5 / (25/16) = 0.82
    assert lf.mean_inverse_host_mass() == pytest.approx(0.82)
    assert lf.mean_inverse_host_mass(1.0) == 1.0
    # a free intruder (zeta = zeta0) puts nothing into the host
    assert lf.heating_bound(100.0, 2.0, 2.0, 1000) == pytest.approx(0.0, abs=1e-12)
    # V = 10, F - zeta0 V = 90: 900 / (2 * 1 * 1000 * 0.82)
    assert lf.heating_bound(100.0, 10.0, 1.0, 1000) == pytest.approx(900 / 1640)
    n = lf.size_for_heating(100.0, 10.0, 1.0, 0.1)
    assert lf.heating_bound(100.0, 10.0, 1.0, n) == pytest.approx(0.1)
    for bad in (dict(bare_friction=0.0), dict(host_particles=0)):
        kw = dict(force=1.0, friction=2.0, bare_friction=1.0, host_particles=10) | bad
        with pytest.raises(ValueError):
            lf.heating_bound(**kw)


def test_every_committed_run_is_below_its_heating_bound():
    """The energy balance is an upper bound on the box's excess temperature (inelastic collisions
    and the intruder's own thermal motion only remove heat). Measured: the committed runs heat
    the host by 0.1-0.9 of the bound, the dilute ones most."""
    from microrheology.campaign import tables
    from microrheology.paths import DATA_DIR

    path = DATA_DIR / "campaign" / "friction.csv"
    if not path.exists():
        pytest.skip("no friction table")
    rows = [r for r in tables.read_table(path) if r["force"] >= 250 and r["restitution"] <= 1.0]
    assert len(rows) > 20
    for r in rows:
        # the bound with the friction at its lower 3-sigma end (V, and the bound, larger)
        z = max(r["friction"] - 3 * r["friction_error"], 1.0001 * r["bare_friction"])
        bound = lf.heating_bound(r["force"], z, r["bare_friction"], r["particles"] - 1)
        assert r["temperature"] - r["driving_temperature"] <= bound, r


def test_host_size_plan_prices_the_size_and_length_a_cold_host_needs():
    from microrheology.simulator import SimulationParameters, cost
    from microrheology.simulator.limits import growth_time

    row = dict(packing_fraction=0.05, restitution=0.9, bare_friction=1.0, force=100.0, friction=10.0,
               friction_error=0.4, simulated_time=200.0, particles=1000, pull_slope=0.0)
    # five timed runs at the row's state point: 30 events other than kicks per disk and time unit
    # measured, 20 before, 3e-7 s per event
    point = (0.05, 0.9, 1.0, 100.0, 1000, 0.0)
    model = cost.Model([cost.Observation(point, 1.0, 30.0, 20.0, 3e-7)] * cost.MIN_TIMED_RUNS)
    (plan,) = lf.host_size_plan([row], model, excess=0.1, target_error=0.01)
    assert plan["size"] == pytest.approx(900 / (2 * 0.1 * 0.82))
    assert plan["duration"] == pytest.approx(200.0 * 16)  # 4 % -> 1 %: 16 times longer
    n = math.ceil(plan["size"])
    run = SimulationParameters(packing_fraction=0.05, restitution=0.9, bare_friction=1.0, force=100.0,
                               particles=n, duration=plan["duration"], equilibration=0.0)
    kicks = 1 / run.kick_interval  # per disk and time unit, exact
    events = n * ((30.0 + kicks) * plan["duration"] + 20.0 * growth_time(run))
    assert plan["cpu_hours"] == pytest.approx(events * 3e-7 / 3600)


def _heated_row(phi, force, share, slope=0.0, eps=0.9, n=1001):
    """A friction-table row at F = ``force``, zeta = 10, zeta0 = 1 whose host (n - 1 disks) is heated
    to ``share`` of its heating bound: V = F / 10, so the bound is F/10 (F - F/10) / (2 (n - 1) 0.82)."""
    bound = (force / 10) * (force - force / 10) / (2 * (n - 1) * 0.82)
    return dict(packing_fraction=phi, restitution=eps, bare_friction=1.0, force=force, particles=n,
                pull_slope=slope, friction=10.0, driving_temperature=1.0, temperature=1.0 + share * bound)


def test_heating_check_divides_each_heated_run_by_its_bound():
    rows = [_heated_row(0.05, 250.0, 0.8), _heated_row(0.2, 1000.0, 0.3), _heated_row(0.8, 1000.0, 0.9),
            _heated_row(0.8, 5000.0, 0.1),
            _heated_row(0.05, 100.0, 2.0),  # below the smallest heated force: not checked
            _heated_row(0.05, 1000.0, 5.0, slope=0.6)]  # tilted: not checked
    ratios = lf.heating_ratios(rows)
    assert sorted(ratios) == sorted(StatePoint.of_row(r) for r in rows[:4])
    assert ratios[StatePoint(0.2, 0.9, 1.0, 1000.0, 1001)] == pytest.approx(0.3)
    check = lf.heating_check(rows)
    assert check.largest == pytest.approx(0.9)  # the dense host: the dilute range is its own
    assert (check.dilute_low, check.dilute_high) == (pytest.approx(0.3), pytest.approx(0.8))
    assert lf.heating_check(rows, min_force=50.0).dilute_high == pytest.approx(2.0)
    assert lf.heating_check(rows[4:]) is None
    assert math.isnan(lf.heating_check(rows[2:4]).dilute_low)


def test_heated_rows_keep_the_table_order_and_match_the_columns():
    rows = [_heated_row(0.2, 1000.0, 0.5), _heated_row(0.05, 250.0, 0.5), _heated_row(0.05, 250.0, 0.5, eps=0.1),
            _heated_row(0.5, 250.0, 0.5), _heated_row(0.05, 20.0, 0.5)]
    assert lf.heated_rows(rows, packing_fractions=(0.05, 0.2), restitution=0.9) == rows[:2]
    assert lf.heated_rows(rows, particles=1001) == rows[:4]
    assert lf.heated_rows(rows, min_force=10.0, packing_fractions=(0.05,), restitution=0.9) == [rows[1], rows[4]]


def test_largest_affordable_takes_the_largest_force_within_the_budget():
    plan = [dict(force=250.0, size=1e4, cpu_hours=0.5), dict(force=1000.0, size=1e6, cpu_hours=2.0),
            dict(force=1000.0, size=1e5, cpu_hours=1.0), dict(force=5000.0, size=1e8, cpu_hours=900.0)]
    assert lf.largest_affordable(plan) is plan[2]  # at F = 1000 the smaller host
    assert lf.largest_affordable(plan, cpu_hours=0.6) is plan[0]
    assert lf.largest_affordable(plan, cpu_hours=0.1) is None


def _entry(f, sizes, z, t, rel=0.002):
    z = np.asarray(z, float)
    return {"force": f, "sizes": list(sizes), "friction": z, "error": rel * z, "temperature": np.asarray(t, float)}


def test_a_limit_is_justified_only_where_two_forms_pass_and_agree():
    n = np.array([1000, 4000, 16000], float)
    heat = 1.0 + 2e3 / n  # box heating ~ 1/N: 1/N and T-1 are the same variable, sqrt(T)-1 nearly
    e = _entry(500.0, n, 50.0 + 1e4 / n, heat)
    forms = lf.form_limits(e)
    assert set(forms) == set(lf.LIMIT_FORMS)
    assert forms["1/N"].intercept == pytest.approx(50.0) and forms["T-1"].intercept == pytest.approx(50.0)
    assert lf.justified_limit(forms).intercept == pytest.approx(50.0)
    # friction falling like ln N: no form of the correction fits, no limit
    bad = _entry(5000.0, n, 200.0 - 8.5 * np.log(n), heat)
    assert lf.justified_limit(lf.form_limits(bad)) is None
    # two sizes: every line is exact, nothing is tested
    two = _entry(500.0, n[:2], 50.0 + 1e4 / n[:2], heat[:2])
    assert lf.justified_limit(lf.form_limits(two)) is None
    # a constant temperature: T-1 says nothing (None), 1/N alone is not enough
    flat = _entry(500.0, n, 50.0 + 1e4 / n, np.ones(3))
    f = lf.form_limits(flat)
    assert f["T-1"] is None and lf.justified_limit(f) is None


def test_set_up_share_prices_the_equilibration_at_the_measurement_rate():
    def rec(wall, meas, eq, dur):
        return {"wall_seconds": wall + 1.0, "summary": {"wall_seconds": wall, "measurement_wall_seconds": meas},
                "parameters": {"equilibration": eq, "duration": dur}}
    # 100 s: 60 measuring 50 time units, 12 for 10 time units of equilibration, 28 before
    assert lf.set_up_share([rec(99.0, 60.0, 10.0, 50.0)]) == pytest.approx(27.0 / 100.0)
    assert lf.set_up_share([rec(99.0, 60.0, 10.0, 50.0), rec(9.0, 8.0, 0.0, 10.0)]) == pytest.approx(28.0 / 110.0)
    assert math.isnan(lf.set_up_share([]))


def test_exponent_bounds_start_at_the_largest_justified_limit_and_need_a_falling_friction():
    n = np.array([1000, 4000, 16000], float)
    heat = 1.0 + 2e3 / n
    a = _entry(500.0, n, 50.0 + 1e4 / n, heat)
    b = _entry(1000.0, n, 60.0 + 1e4 / n, heat)
    c = _entry(5000.0, n, 200.0 - 8.5 * np.log(n), heat)      # falls like ln N: no limit, a bound
    d = _entry(10000.0, n, np.array([150.0, 160.0, 140.0]), heat)  # not monotone, no limit: nothing
    for e in (a, b, c, d):
        e["justified"] = lf.justified_limit(lf.form_limits(e))
    assert a["justified"] and b["justified"] and not c["justified"] and not d["justified"]
    (bound,) = lf.exponent_bounds([a, b, c, d])
    z = 200.0 - 8.5 * np.log(16000)
    assert bound["force"] == 5000.0 and bound["from_force"] == 1000.0 and bound["size"] == 16000
    assert bound["bound"] == pytest.approx(math.log(z / b["justified"].intercept) / math.log(5.0))
    assert bound["error"] == pytest.approx(math.hypot(0.002, b["justified"].intercept_error / b["justified"].intercept)
                                           / math.log(5.0))
    assert lf.exponent_bounds([c, d]) == []


def test_log_size_fit_takes_the_open_force_with_most_sizes():
    n = np.array([1000, 4000, 16000, 64000], float)
    a = dict(_entry(5000.0, n, 200.0 - 8.5 * np.log(n), 1.0 + 2e3 / n), justified=None)
    b = dict(_entry(10000.0, n[:3], 300.0 - 9.0 * np.log(n[:3]), 1.0 + 2e3 / n[:3]), justified=None)
    c = dict(_entry(1000.0, n, 60.0 + 1e4 / n, 1.0 + 2e3 / n), justified=object())  # has a limit
    t, fit = lf.log_size_fit([c, b, a])
    assert t is a and fit.slope == pytest.approx(-8.5) and fit.chi2 == pytest.approx(0.0, abs=1e-9) and fit.dof == 2
    assert lf.log_size_fit([c]) is None


def test_limit_estimate_quotes_the_spread_of_the_forms_as_a_systematic_error():
    n = np.array([4000, 16000, 64000], float)
    k = 2e3
    heat = (1.0 + k / n) ** 2  # sqrt(T) - 1 = k/N exactly: the 1/N and sqrt(T)-1 lines both hold, T-1 bends
    z = 100.0 + 3e5 / n
    loose = _entry(20000.0, n, z, heat, rel=0.01)  # errors large enough for every form to pass
    est = lf.limit_estimate(loose)
    forms = lf.form_limits(loose)
    assert est.central == "1/N" and est.value == pytest.approx(100.0)
    assert est.stat == pytest.approx(forms["1/N"].intercept_error)
    assert est.failing == () and est.admitted == lf.LIMIT_FORMS and est.sizes == (4000, 16000, 64000)
    assert est.forms["sqrt(T)-1"] == pytest.approx(100.0)
    assert est.sys == pytest.approx(abs(forms["T-1"].intercept - 100.0)) and est.sys > 0.1
    assert est.total == pytest.approx(math.hypot(est.stat, est.sys))
    # small errors: the bent T-1 line fails its chi^2 test, is named and left out of the spread
    tight = _entry(20000.0, n, z, heat, rel=1e-5)
    est = lf.limit_estimate(tight)
    assert est.failing == ("T-1",) and est.sys == pytest.approx(0.0, abs=1e-9)
    assert est.sys_all == pytest.approx(abs(lf.form_limits(tight)["T-1"].intercept - 100.0))
    # 1/N itself fails: the first passing form is the centre
    bent = _entry(20000.0, n, 100.0 + 3e5 / n + 5e9 / n**2, 1.0 + 3e5 / n + 5e9 / n**2, rel=1e-5)
    est = lf.limit_estimate(bent)
    assert est.central == "T-1" and "1/N" in est.failing and est.value == pytest.approx(100.0)
    assert lf.limit_estimate(_entry(20000.0, n[:1], z[:1], heat[:1])) is None
    # both heating forms bend (T = exp(k'/N)) and fail: 1/N is left alone, and its systematic error
    # is the spread to the failing forms, not 0 (one form measures no spread)
    alone = lf.limit_estimate(_entry(20000.0, n, z, np.exp(2e4 / n), rel=1e-5))
    assert alone.admitted == ("1/N",) and set(alone.failing) == {"T-1", "sqrt(T)-1"} and alone.sys_from_failing
    assert alone.sys == alone.sys_all > 0.1 and not lf.limit_estimate(tight).sys_from_failing


def test_exponent_estimate_takes_one_form_at_both_forces():
    n = np.array([4000, 16000, 64000], float)
    heat = (1.0 + 2e3 / n) ** 2
    low = _entry(5000.0, n, 100.0 + 3e5 / n, heat, rel=0.01)
    high = _entry(20000.0, n, 200.0 + 3e5 / n, heat, rel=0.01)
    ex = lf.exponent_estimate(low, high)
    a, b = lf.limit_estimate(low), lf.limit_estimate(high)
    assert ex.value == pytest.approx(math.log(2.0) / math.log(4.0))
    assert ex.stat == pytest.approx(math.hypot(a.stat / 100.0, b.stat / 200.0) / math.log(4.0))
    t1 = math.log(b.forms["T-1"] / a.forms["T-1"]) / math.log(4.0)
    assert ex.per_form["T-1"] == pytest.approx(t1) and ex.sys == pytest.approx(abs(t1 - 0.5))
    assert ex.total == pytest.approx(math.hypot(ex.stat, ex.sys))
    with pytest.raises(ValueError, match="high force"):
        lf.exponent_estimate(high, low)
