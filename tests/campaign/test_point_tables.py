"""friction.csv's per-state-point stationarity test and the superseded runs (campaign.tables), on
synthetic records of known answer."""
import math

import numpy as np
import pytest

from microrheology.campaign import plan as campaign_plan, status as campaign_status, tables


def rec(key, seed, z, eq=10.0, phi=0.2, force=1000.0, n=16000, v=50.0):
    """A run record at (phi, eps 0.9, zeta0 1, F, N) with stationarity z-score ``z``."""
    return {"key": key, "seed": seed, "wall_seconds": 1.0,
            "parameters": {"packing_fraction": phi, "restitution": 0.9, "bare_friction": 1.0, "pulling_force": force,
                           "particles": n, "equilibration": eq, "duration": 100.0},
            "summary": {"intruder_velocity": v, "intruder_velocity_error": 0.5, "temperature": 1.0,
                        "driving_temperature": 1.0, "simulated_time": 100.0, "tc_fraction": 0.0, "max_overlap": 0.0,
                        "stationarity_z": z, "stationary": abs(z) <= 3.0, "friction": force / v,
                        "friction_error": force * 0.5 / v**2}}


def test_stouffer_z_of_stationary_runs_is_standard_normal():
    rng = np.random.default_rng(5)
    zs = [tables.point_stationarity(rng.normal(size=4))[0] for _ in range(4000)]
    assert np.mean(zs) == pytest.approx(0.0, abs=0.05) and np.std(zs) == pytest.approx(1.0, abs=0.04)


def test_a_point_whose_runs_all_pass_fails_when_they_drift_together():
    # three runs at z = 2.1, 1.6, 1.7 (issue 28, phi 0.05 F 20000): each within 3, combined 5.4/sqrt 3 = 3.12
    z, mean, ok = tables.point_stationarity([2.1, 1.6, 1.7])
    assert z == pytest.approx(5.4 / math.sqrt(3)) and mean == pytest.approx(1.8) and ok is False
    (row,) = tables.friction_rows([rec("a", 1, 2.1), rec("b", 2, 1.6), rec("c", 3, 1.7)])
    assert row["stationarity_combined_z"] == pytest.approx(5.4 / math.sqrt(3)) and row["stationary"] is False
    (row,) = tables.friction_rows([rec("a", 1, 2.1), rec("b", 2, -1.6), rec("c", 3, 1.7)])
    assert row["stationarity_combined_z"] == pytest.approx(2.2 / math.sqrt(3)) and row["stationary"] is True
    (row,) = tables.friction_rows([rec("a", 1, 3.5), rec("b", 2, -1.0)])  # one run fails: the point fails
    assert abs(row["stationarity_combined_z"]) < 3 and row["stationary"] is False
    assert tables.point_stationarity([math.nan, None]) == (None, None, None)


def test_reruns_supersede_the_shorter_equilibrated_runs_of_their_point_only():
    old = [rec("old1", 1, 0.0), rec("old2", 2, 0.0), rec("long", 3, 0.0, eq=200.0)]
    other = [rec("elsewhere", 1, 0.0, force=5000.0)]
    assert tables.superseded_runs(old + other, {"new1", "new2"}) == {}  # no rerun cached yet: nothing superseded
    new = [rec("new1", 701, 0.0, eq=150.0, v=40.0), rec("new2", 702, 0.0, eq=150.0, v=40.0)]
    gone = tables.superseded_runs(old + other + new, {"new1", "new2", "not_cached"})
    assert gone == {"old1": ["new1", "new2"], "old2": ["new1", "new2"]}  # "long" equilibrated longer: kept
    rows = tables.friction_rows(old + other + new, gone)
    here = [r for r in rows if r["force"] == 1000.0]
    assert len(rows) == 2 and here[0]["seeds"] == "3 701 702"
    runs = tables.run_rows(old + other + new, gone)
    assert {r["key"] for r in runs if r["superseded"]} == {"old1", "old2"} and len(runs) == 6
    text = tables.rows_to_csv(runs, tables.RUN_COLUMNS)
    assert text.splitlines()[0].endswith(",superseded")


def test_the_dilute_lane_sweep_is_what_supersedes():
    plan = campaign_plan.plan()
    keys = campaign_plan.superseding_keys(plan)
    assert keys == {t.key() for t in plan["dilute_lane"]} and len(keys) == 20
    assert not keys & {t.key() for name, ts in plan.items() if name != "dilute_lane" for t in ts}


def test_status_names_the_superseded_runs_by_state_point():
    recs = [rec("old1", 1, 0.0), rec("old2", 2, 0.0), rec("new1", 701, 0.0, eq=150.0)]
    text = campaign_status.superseded_report(recs, tables.superseded_runs(recs, {"new1"}))
    lines = text.splitlines()
    assert lines[0].startswith("superseded runs (2 at 1 state point(s)")
    assert lines[1] == "  phi 0.2 eps 0.9 zeta0 1 F 1000 N 16000: 2 run(s) superseded by 1 rerun(s): old1 old2"


def test_status_errors_of_a_rerun_point_leave_its_superseded_runs_out():
    old = campaign_plan._task(0.2, 0.9, 1000.0, 16000, 100.0, 10.0, 1)
    new = [campaign_plan._task(0.2, 0.9, 1000.0, 16000, 100.0, 150.0, s) for s in (701, 702)]

    def record(task, v, err):
        r = rec(task.key(), task.seed, 0.0, eq=task.parameters["equilibration"], v=v)
        r["summary"]["intruder_velocity_error"] = err
        return dict(r, parameters=task.parameters)

    records = [record(old, 60.0, 0.01), record(new[0], 50.0, 1.0)]  # the old run precise, the rerun at 2 %
    text = campaign_status.status_report({"dilute_host": [old], "dilute_lane": new}, records, 1)
    (line,) = [s for s in text.splitlines() if s.strip().startswith("dilute_lane") and "runs, error" in s]
    assert "1/2 runs, error 2.0 %" in line  # the rerun's own error, not the 0.9 % of both combined


def test_the_readers_records_in_use_leave_out_what_friction_csv_leaves_out(monkeypatch):
    """nu/nu_B and the run counts of the report counted the 15 superseded phi = 0.2, F = 5000 tilted
    runs beside their 2 reruns ("tilted (17)"): ``status.in_use`` drops the superseded runs, as
    friction.csv does, and keeps everything at a point without a cached rerun."""
    from microrheology.campaign import status

    old = [rec("old1", 1, 0.0), rec("old2", 2, 0.0), rec("long", 3, 0.0, eq=200.0)]
    other = [rec("elsewhere", 1, 0.0, force=5000.0)]
    new = [rec("new1", 701, 0.0, eq=150.0, v=40.0)]
    monkeypatch.setattr(status, "superseding_keys", lambda plan: {"new1", "new2"})
    assert [r["key"] for r in status.in_use(old + other)] == ["old1", "old2", "long", "elsewhere"]
    kept = status.in_use(iter(old + other + new))
    assert [r["key"] for r in kept] == ["long", "elsewhere", "new1"]
    rows = tables.friction_rows(old + other + new, tables.superseded_runs(old + other + new, {"new1", "new2"}))
    assert sorted(s for r in rows for s in r["seeds"].split()) == sorted(str(r["seed"]) for r in kept)


def test_two_runs_that_disagree_fail_the_point_three_carry_their_scatter_in_the_error():
    """phi 0.2, F 5000 tilted (two reruns 27.6 +- 0.7 and 33.9 +- 1.4, 4.1 sigma apart) was one
    stationary point of 30.4 +- 0.7: with two runs the combined error is the propagated one alone."""
    chi2, dof, agree = tables.seed_agreement([40.0, 50.0], [0.5, 0.5])
    assert chi2 == pytest.approx(200.0) and dof == 1 and agree is False
    assert tables.seed_agreement([40.0, 40.5], [0.5, 0.5])[2] is True  # 0.7 sigma apart
    assert tables.seed_agreement([40.0], [0.5]) == (None, 0, None)
    assert tables.seed_agreement([40.0, 41.0], [0.5, None]) == (None, 0, None)  # a run without an error
    (row,) = tables.friction_rows([rec("a", 1, 0.0, v=40.0), rec("b", 2, 0.0, v=50.0)])
    assert row["stationary"] is False and row["seed_chi2"] == pytest.approx(200.0) and row["seed_dof"] == 1
    (row,) = tables.friction_rows([rec("a", 1, 0.0, v=40.0), rec("b", 2, 0.0, v=40.5)])
    assert row["stationary"] is True
    # three runs: the error includes their scatter (combine_velocity), the point stays as the runs say
    three = [rec("a", 1, 0.0, v=40.0), rec("b", 2, 0.0, v=50.0), rec("c", 3, 0.0, v=45.0)]
    (row,) = tables.friction_rows(three)
    assert row["stationary"] is True and row["seed_dof"] == 2
    assert row["intruder_velocity_error"] == pytest.approx(5.0 / math.sqrt(3))  # the scatter, not 0.5/sqrt(3)


def test_runs_disagree_names_the_two_run_points_that_failed_by_their_disagreement():
    (two,) = tables.friction_rows([rec("a", 1, 0.0, v=40.0), rec("b", 2, 0.0, v=50.0)])
    (halves,) = tables.friction_rows([rec("a", 1, 3.5), rec("b", 2, -1.0)])
    (three,) = tables.friction_rows([rec("a", 1, 0.0, v=40.0), rec("b", 2, 0.0, v=50.0), rec("c", 3, 0.0, v=45.0)])
    assert tables.runs_disagree(two) and not tables.runs_disagree(halves) and not tables.runs_disagree(three)
    from microrheology.report.claims.data import why_not_stationary

    assert why_not_stationary(two).startswith("runs disagree, $\\chi^2=200.0/1$")
    assert why_not_stationary(halves).startswith("$z=")
