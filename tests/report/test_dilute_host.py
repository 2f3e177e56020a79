"""nu/nu_B per state point and the dilute-host table (microrheology.dilute_host) on synthetic runs
whose collision rates are set to known ratios of the Boltzmann rate."""
import math

import pytest

from microrheology import dilute_host
from microrheology.campaign.point import StatePoint
from microrheology.report import dilute_host as dilute_report
from microrheology.report.references import boltzmann_collision_rate
from microrheology.simulator import SimulationParameters
from microrheology.track import GOLDEN_SLOPE


def run(ratio, phi=0.2, force=5000.0, n=16000, slope=0.0, seed=1, eq=10.0, v=50.0, t=100.0):
    params = dict(packing_fraction=phi, restitution=0.9, bare_friction=1.0, pulling_force=force, particles=n,
                  duration=t, equilibration=eq, pull_slope=slope, seed=seed)
    p = SimulationParameters.from_dict({k: x for k, x in params.items() if k != "seed"})
    summary = dict(intruder_velocity=v, simulated_time=t,
                   intruder_collisions=ratio * t * boltzmann_collision_rate(p, v))
    return dict(key=f"{phi}-{force}-{n}-{slope}-{seed}", parameters=params, summary=summary, wall_seconds=3600.0)


def test_axial_and_tilted_runs_at_the_same_state_point_are_kept_apart():
    recs = [run(0.24, seed=1), run(0.26, seed=2), run(1.0, slope=GOLDEN_SLOPE, seed=3)]
    ratios = dilute_host.rate_ratios(recs)
    axial = ratios[StatePoint(0.2, 0.9, 1.0, 5000.0, 16000, 0.0)]
    tilted = ratios[StatePoint(0.2, 0.9, 1.0, 5000.0, 16000, GOLDEN_SLOPE)]
    assert axial.mean == pytest.approx(0.25) and axial.runs == 2 and axial.error == pytest.approx(0.01)
    assert tilted.mean == pytest.approx(1.0) and tilted.runs == 1 and math.isnan(tilted.error)
    assert dilute_host.ratio_at(ratios, 0.2, 5000.0, 16000) == pytest.approx(0.25)  # not (0.24 + 0.26 + 1) / 3
    assert math.isnan(dilute_host.ratio_at(ratios, 0.2, 1000.0, 16000))


def test_switch_on_runs_other_states_and_bad_input():
    recs = [run(0.5, eq=0.0), run(0.7, phi=0.05), run(0.9)]
    assert set(dilute_host.rate_ratios(recs)) == {StatePoint(0.05, 0.9, 1.0, 5000.0, 16000),
                                                   StatePoint(0.2, 0.9, 1.0, 5000.0, 16000)}
    assert (set(dilute_host.rate_ratios(recs, packing_fractions=(0.05,)))
            == {StatePoint(0.05, 0.9, 1.0, 5000.0, 16000)})
    assert dilute_host.rate_ratios(recs)[StatePoint(0.2, 0.9, 1.0, 5000.0, 16000)].mean == pytest.approx(0.9)
    with pytest.raises(ValueError, match="restitution"):
        dilute_host.rate_ratios(recs, restitution=1.5)
    with pytest.raises(ValueError, match="bare_friction"):
        dilute_host.rate_ratios(recs, bare_friction=0.0)


def table_row(phi, f, n, z, slope=0.0):
    return dict(packing_fraction=phi, restitution=0.9, bare_friction=1.0, force=f, particles=n, friction=z,
                friction_error=0.01 * z, temperature=1.0 + 1e3 / n, stationary=True, pull_slope=slope,
                ahead_temperature=math.nan, collision_partner_temperature=math.nan, fresh_partner_temperature=2.0)


def test_table_rows_take_the_ratio_of_the_axial_runs_only():
    rows = [table_row(0.2, 5000.0, n, 20.0 + 1e4 / n) for n in (4000, 16000)] + [table_row(0.2, 5000.0, 16000, 35.0,
                                                                                            GOLDEN_SLOPE)]
    recs = [run(0.24, n=16000), run(0.3, n=4000), run(1.0, n=16000, slope=GOLDEN_SLOPE)]
    table = dilute_host.table_rows(rows, recs, (0.2,))
    # the tilted row is not a box here
    assert [(r.particles, r.largest) for r in table] == [(4000, False), (16000, True)]
    assert table[1].rate_ratio == pytest.approx(0.24) and table[0].rate_ratio == pytest.approx(0.3)
    est = table[1].estimate
    assert est[2] == "N=16000" and est[0] == pytest.approx(20.0 + 1e4 / 16000)  # two sizes: no justified limit
    th = dilute_host.theories(0.2, 5000.0, 16000)
    assert table[1].over_theory["Enskog"] == pytest.approx(est[0] / th["Enskog"])
    assert dilute_host.undisturbed_largest(table) == []
    n = dilute_host.numbers(table, recs, {recs[0]["key"]}, 2_000_000)
    assert (n["runs"], n["cpu_hours"], n["megabytes"], n["sizes"]) == (1, 1.0, 2.0, [4000, 16000])
    assert n["rate"] == pytest.approx((0.24, 0.3))
    text = dilute_report.numbers_tex(n)
    assert "\\newcommand{\\DHRateLow}{0.24}" in text and "\\newcommand{\\DHUndisturbed}{none}" in text
    assert dilute_report.table_tex(table).count("\\\\") == 1 + 2  # the header line and two boxes



def test_a_box_that_is_not_stationary_is_flagged_and_enters_no_estimate():
    rows = [table_row(0.2, 5000.0, n, 20.0 + 1e4 / n) for n in (4000, 16000, 64000)]
    rows[2]["stationary"] = False  # the largest box fails its test
    table = dilute_host.table_rows(rows, [], (0.2,))
    assert [r.stationary for r in table] == [True, True, False] and table[2].largest
    assert table[2].estimate[2] == "N=16000" and table[2].estimate[0] == pytest.approx(20.0 + 1e4 / 16000)
    lines = dilute_report.table_tex(table).splitlines()
    flagged = [line for line in lines if "$^*$" in line]
    assert len(flagged) == 1 and " & 64000 &" in flagged[0]
    for r in rows:
        r["stationary"] = False  # no stationary box at all: no estimate, no ratios
    table = dilute_host.table_rows(rows, [], (0.2,))
    assert table[2].largest and table[2].estimate is None and table[2].over_theory is None
    rows[0]["stationary"] = True  # one stationary box: an estimate for the table, none for the figure
    assert dilute_host.stationary_estimates(rows, 0.2)[5000.0][2] == "N=4000"
    assert dilute_host.stationary_estimates(rows, 0.2, min_sizes=2) == {}


def test_rate_ratios_leave_out_the_runs_reruns_superseded(monkeypatch):
    """The 15 superseded phi = 0.2, F = 5000 tilted runs were counted beside their 2 reruns
    ("tilted (17)" in the report): nu/nu_B is now of the runs friction.csv combines."""
    from microrheology.campaign import status

    def run(key, eq, rate):
        return {"key": key, "seed": 1,
                "parameters": {"packing_fraction": 0.2, "restitution": 0.9, "bare_friction": 1.0,
                               "pulling_force": 5000.0, "particles": 16000, "equilibration": eq},
                "summary": {"rate": rate}}

    recs = [run("old", 10.0, 0.5), run("new", 150.0, 1.0)]
    monkeypatch.setattr(dilute_host, "collision_rate_ratio", lambda p, s: s["rate"])
    assert dilute_host.rate_ratios(recs)[StatePoint(0.2, 0.9, 1.0, 5000.0, 16000)].mean == 0.75
    monkeypatch.setattr(status, "superseding_keys", lambda plan: {"new"})
    ratio = dilute_host.rate_ratios(recs)[StatePoint(0.2, 0.9, 1.0, 5000.0, 16000)]
    assert (ratio.mean, ratio.runs) == (1.0, 1)


def test_the_lane_table_marks_points_that_fail_and_says_whether_the_reruns_are_flat():
    from microrheology.campaign.point import StatePoint
    from microrheology.dilute_lane import Exponent, Rerun, Settling, Side
    from microrheology.report import dilute_host as report

    point = StatePoint(0.2, 0.9, 1.0, 5000.0, 16000, 0.0)
    tilted = point._replace(pull_slope=0.618)
    reruns = [Rerun(point, Side(20.02, 0.71, True, 1.74, 0.24, 1), Side(16.23, 0.70, False, 1.65, 0.16, 2)),
              Rerun(tilted, Side(35.8, 0.84, True, 2.5, 0.85, 15), Side(30.4, 0.69, True, 0.5, 0.61, 2))]
    after = {point: Settling(point, 150.0, 150.0, 2, 2.0, 150.0, 0.9),  # flat from the start: 75 laps of eq.
             tilted: Settling(tilted, 150.0, 150.0, 2, 5.0, 170.0, 0.9)}  # flat from 34 laps
    lines = report.lane_table_tex(reruns, after).splitlines()
    assert r"20.02$\pm$0.71 (1) & 16.23$\pm$0.70$^*$ (2)" in lines[2] and lines[2].endswith("& 75 & yes\\\\")
    assert lines[3].endswith("& 30 & from 34 laps\\\\") and "$^*$" not in lines[3]
    old = [Settling(point, 10.0, 120.0, 10, 7.0, 38.5, 0.73), Settling(tilted, 10.0, 60.0, 3, 4.0, None, 0.8)]
    text = report.lane_numbers_tex(reruns, old, {0.2: (Exponent(0.31, 0.03, True), Exponent(0.44, 0.04, False))},
                                   150.0)
    assert "flat from 38 time units after the pull started (5.5 laps; the first window 27\\% below" in text
    assert "not flat by their end" in text
    assert r"0.31$\pm$0.03 before, 0.44$\pm$0.04 (a point not stationary) after" in text
    assert "combined $Z=+2.15$ over 4 reruns" in text and r"\newcommand{\DLEquilibration}{150}" in text
