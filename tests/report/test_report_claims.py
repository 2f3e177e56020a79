"""The claims table's campaign numbers and host-drift checks on small synthetic campaigns with known answers
(the other parts: tests/report/test_claims_*.py)."""
import json
import math

import numpy as np
import pytest

from microrheology import drift
from microrheology.campaign import plan as campaign_plan, reader as campaign_data, tables
from microrheology.campaign import tasks as campaign_tasks
from microrheology.report import claims
from microrheology.report.claims import host

FORCES = (1.0, 2.0, 5.0, 10.0, 50.0, 500.0, 1000.0, 5000.0)


def zeta_model(force):  # plateau, then sqrt(F)
    return 100.0 + 10.0 * math.sqrt(force)


def record(eps, force, seed, *, n=1000, v=None, rel_err=0.01, t=100.0, wall=10.0, phi=0.8, z0=1.0):
    v = force / zeta_model(force) if v is None else v
    params = dict(packing_fraction=phi, restitution=eps, bare_friction=z0, pulling_force=force, particles=n,
                  duration=t, equilibration=10.0)
    summary = dict(intruder_velocity=v, intruder_velocity_error=rel_err * v, simulated_time=t, collisions=1000,
                   collision_rate_per_particle=2.0 if eps == 0.9 else 6.0, tc_fraction=0.25, floor_collisions=10,
                   intruder_vy_variance=0.25, temperature=1.0 + force / 1000, driving_temperature=1.5,
                   max_overlap=0.0, stationarity_z=0.0, stationary=True)
    return dict(key=f"{eps}-{force}-{n}-{seed}", seed=seed, parameters=params, summary=summary, wall_seconds=wall)


def timed(rec):
    """The record with the event counts and times the cost model reads (``simulator.cost``): 30
    events other than kicks per disk and time unit measured, 20 before, its wall seconds all of
    them (so the model prices a run like it at exactly its wall seconds)."""
    from microrheology.simulator import SimulationParameters
    from microrheology.simulator.limits import growth_time

    p = SimulationParameters.from_dict(rec["parameters"])
    n, before_time, kicks = p.particles, growth_time(p) + p.equilibration, 1 / p.kick_interval
    events = n * (30.0 + kicks) * p.duration
    s = dict(rec["summary"], events=events, events_total=events + n * 20.0 * before_time,
             kicks=n * kicks * p.duration, growth_time=growth_time(p), equilibration_time=p.equilibration,
             wall_seconds=rec["wall_seconds"])
    return dict(rec, summary=s)


def synthetic_campaign(data_dir):
    """Main sweep at three eps (two seeds per force), and a small box at F = 5 whose friction is
    the drift model's prediction from N = 1000; calibration files in ``data_dir``."""
    recs = [record(eps, f, s) for eps in claims.RESTITUTIONS for f in FORCES for s in (1, 2)]
    main = claims.main_by_restitution(tables.friction_rows(recs))
    for eps in claims.RESTITUTIONS:
        ref = tables.select(main[eps], force=campaign_plan.SMALL_BOX_FORCE)[0]
        zeta, _ = drift.lab_friction(ref["friction_host_frame"], ref["friction_host_frame_error"],
                                     campaign_plan.SMALL_BOX_FORCE, campaign_plan.SMALL_BOX_PARTICLES)
        recs += [record(eps, campaign_plan.SMALL_BOX_FORCE, 200 + s, n=campaign_plan.SMALL_BOX_PARTICLES,
                        v=campaign_plan.SMALL_BOX_FORCE / zeta) for s in (1, 2)]
    (data_dir / "calibration").mkdir(exist_ok=True)
    for eps, rate in ((0.9, 2.0), (0.1, 5.0)):
        (data_dir / "calibration" / f"phi0.8_eps{eps:g}_zeta1_xs0.5_dt0.02_tc1e-05.json").write_text(
            json.dumps({"iterations": [{"collision_rate_per_particle": rate}]}))
    table = tables.friction_rows(recs)
    return claims.Campaign(table, claims.main_by_restitution(table), {}, recs)


def test_main_sweep_picks_rows_and_records():
    recs = [record(0.9, 5.0, 1), record(0.9, 1.0, 1), record(0.9, 1.0, 1, n=250), record(0.7, 1.0, 1),
            record(0.9, 1.0, 1, z0=2.0), record(0.9, 1.0, 1, phi=0.5)]
    assert [r["parameters"]["pulling_force"] for r in campaign_plan.main_sweep_records(recs)] == [1.0, 1.0, 5.0]
    assert [r["parameters"]["pulling_force"] for r in campaign_plan.main_sweep_records(recs, 0.9)] == [1.0, 5.0]
    tilted = dict(record(0.9, 1.0, 1), parameters=dict(record(0.9, 1.0, 1)["parameters"], pull_slope=0.6))
    assert len(campaign_plan.main_sweep_records(recs + [tilted], 0.9)) == 2
    rows = tables.friction_rows(recs)
    assert ([(r["restitution"], r["force"]) for r in campaign_plan.main_sweep(rows)]
            == [(0.7, 1.0), (0.9, 1.0), (0.9, 5.0)])
    assert campaign_plan.main_sweep(rows, 0.1) == []


def _cache_record(task, complete=True):
    """A minimal cache record of ``task`` with the fields ``tasks.check_record`` requires."""
    version = campaign_tasks.runner_version(task.runner)
    return {"key": task.key(version), "complete": complete, "runner": task.runner, "runner_version": version,
            "parameters": task.parameters, "seed": task.seed, "summary": {}, "wall_seconds": 1.0, "file_sha256": {}}


def test_campaign_records_are_the_plans_valid_entries(tmp_path):
    tasks = campaign_plan.plan()["friction"][:3]
    keys = [t.key() for t in tasks]
    other = campaign_tasks.Task("simulate", {"not": "planned"}, 0)
    for t in tasks[:2] + [other]:
        (tmp_path / f"{t.key()}.json").write_text(json.dumps(_cache_record(t)))
    (tmp_path / f"{keys[2]}.json").write_text(json.dumps(_cache_record(tasks[2], complete=False)))
    assert [r["key"] for r in claims.campaign_records(tmp_path)] == keys[:2]
    assert campaign_tasks.load_valid(tmp_path, other.key()) is not None  # valid, but no task of the plan


def test_cached_records_are_the_valid_entries_of_the_tasks_in_order_each_once(tmp_path):
    tasks = campaign_plan.plan()["friction"][:4]
    for t in tasks[:3]:
        (tmp_path / f"{t.key()}.json").write_text(json.dumps(_cache_record(t)))
    (tmp_path / f"{tasks[1].key()}.json").write_text(json.dumps(_cache_record(tasks[1], complete=False)))
    found = campaign_data.cached_records([tasks[2], tasks[0], tasks[1], tasks[3], tasks[0]], tmp_path)
    keys = [r["key"] for r in found]
    assert keys == [tasks[2].key(), tasks[0].key()]  # task order, the repeated task once, invalid and missing out


def test_friction_points_and_fit_needs_six_forces():
    rows = [dict(force=f, friction=z, friction_error=0.1) for f, z in ((1.0, 2.0), (2.0, math.nan), (3.0, -1.0))]
    F, z, dz = claims.friction_points(rows)
    assert F.tolist() == [1.0] and z.tolist() == [2.0] and dz.tolist() == [0.1]
    assert claims.friction_fit(rows * 5, 0.9) is None


def test_drift_model_reproduced_exactly(tmp_path):
    camp = synthetic_campaign(tmp_path)
    comps = claims.drift_comparisons(camp.table)
    assert ([(d["eps"], d["n_other"]) for d in comps]
            == [(e, campaign_plan.SMALL_BOX_PARTICLES) for e in claims.RESTITUTIONS])
    pooled, resid = claims.drift_residuals(comps)
    assert pooled == pytest.approx(0.0, abs=1e-9) and max(map(abs, resid)) < 1e-12
    rows = host.drift_claims(comps)
    assert [r.verdict for r in rows] == ["no", "yes"]  # the small box's friction differs; the model holds
    assert all(r.kind == claims.OWN for r in rows)
    off = [dict(d, pred=1.3 * d["pred"]) for d in comps]  # predictions 30 % off: the model fails
    assert host.drift_claims(off)[1].verdict == "no"
    numbers = claims.drift_numbers(camp.main, comps)
    assert numbers["DriftPooledSigma"] in ("0.0", "-0.0") and numbers["DriftShareNineFifty"] != "--"
    share = 1 / 999 * (zeta_model(5.0) - 1)  # u/v = (F/zeta0 - v)/(N_h v) = (zeta/zeta0 - 1)/N_h
    assert numbers["DriftShareNineFive"] == f"{100 * share:.0f}"
    assert claims.drift_table(comps).count("\\\\\n") == 3 and claims.drift_table([]) == "no finite-size data\n"


def test_campaign_numbers(tmp_path):
    camp = synthetic_campaign(tmp_path)
    n = claims.campaign_numbers(camp, tmp_path)
    assert n["CampRuns"] == len(camp.records) == 54 and n["CampHostOnlyRuns"] == 0
    host_only = dict(camp.records[0], parameters=dict(camp.records[0]["parameters"], intruder=False))
    assert claims.campaign_numbers(claims.Campaign(camp.table, camp.main, camp.fits, camp.records + [host_only]),
                                   tmp_path)["CampHostOnlyRuns"] == 1
    assert n["CampCpuHours"] == f"{54 * 10 / 3600:.2f}" and n["CampSimTime"] == "5.4e+03"
    assert n["CampMissing"] == "0.9, 0.7, 0.1"  # no correlator fits
    assert n["CampCollRatioLow"] == "3" and n["CampCollForceLow"] == "1" and n["CampCollForceHigh"] == "5000"
    assert n["CampCollRatioZero"] == "2.5" and n["CampTcLow"] == "0.25" and n["CampFloorFraction"] == "0.01"
    assert n["CampErrLarge"] == "0.7" and n["CampOverFive"] == "none"  # two runs of 1 % each


def test_small_force_budget(tmp_path):
    camp = synthetic_campaign(tmp_path)
    rows, more = claims.small_force_budget(camp)
    assert len(rows) == 3 * 5  # F = 1 ... 50 at three eps
    # 1 percent error after 200 time units: already below 5 percent, nothing more to run
    assert more == 0.0 and all(r.endswith(" & 0\\\\") for r in rows)
    # a point at 10 percent on its own runs (>= OWN_ERROR_RUNS) needs 4x its time
    point = dict(force=5.0, friction=100.0, friction_error=10.0, simulated_time=1000.0)
    # priced by the cost model: the median seconds per event of the ten runs (seven took 36 s, three
    # 72 s under load: 36 s, where their mean wall seconds per time unit would give 0.468 s)
    runs = [timed(record(0.9, 5.0, 100 + k, t=100.0, wall=36.0 if k < 7 else 72.0))
            for k in range(claims.OWN_ERROR_RUNS)]
    rows, more = claims.small_force_budget(claims.Campaign([], {0.9: [point]}, {}, runs))
    assert more == pytest.approx(3000.0 * 0.36 / 3600)
    assert rows[0] == "0.9 & 5 & 10 & 100 & 10.0 & $1\\times10^{3}$ & $4\\times10^{3}$ & -- & 0.3\\\\"
    nums = claims.small_force_numbers(camp, 1.234)
    assert nums["CampFiveMoreHours"] == "1.2" and nums["CampExtraRuns"] == 6  # small box seeds 201, 202
    # sigma_v^2 T at F = 2 over F = 5: (0.01 v)^2 ratio
    assert nums["CampNoiseRatioNine"] == f"{(2 / zeta_model(2)) ** 2 / (5 / zeta_model(5)) ** 2:.2f}"


def test_campaign_cost_accounting(monkeypatch):
    """Cached runs count their wall seconds; a missing one is priced by the one cost model
    (``cost.seconds`` through ``campaign.status.plan_status``; here a price of known answer)."""
    from microrheology.simulator import cost

    monkeypatch.setattr(cost, "seconds", lambda p, model=None: (1e-3 * p.particles * (p.duration + p.equilibration),
                                                                "test"))
    plan = {"friction": campaign_plan.plan()["friction"][:4], "density": campaign_plan.plan()["density"][:2]}
    done = plan["friction"][:2]
    recs = [dict(key=t.key(), parameters=t.parameters, wall_seconds=3600.0) for t in done]
    table, numbers = claims.campaign_cost(recs, plan, workers=2)

    def size(tasks):  # particle-time units
        return sum(t.parameters["particles"] * (t.parameters["duration"] + t.parameters["equilibration"])
                   for t in tasks)

    left, left_d = 1e-3 * size(plan["friction"][2:]) / 3600, 1e-3 * size(plan["density"]) / 3600
    assert f"\\texttt{{friction}} & 4 & 2 & 2.00 & {left:.3g}\\\\" in table
    assert f"\\texttt{{density}} & 2 & 0 & 0.00 & {left_d:.3g}\\\\" in table
    assert numbers["CampCoreWallHours"] == f"{(2 + left + left_d) / 2:.2g}"
    assert numbers["CampAllWallHours"] == f"{(2 + left + left_d) / 2:.3g}"


def test_error_check(tmp_path):
    recs = [record(0.9, 1.0, s, v=0.01 * (1 + 0.1 * (-1) ** s)) for s in range(10)]  # scatter 10 %, error 1 %
    recs += [record(0.9, f, s, v=1.0 + 0.02 * s) for f in (50.0, 100.0) for s in (1, 2)]
    text = claims.error_check(recs)
    v = np.array([0.009, 0.011] * 5)
    ratio = np.std(v, ddof=1) / np.sqrt(np.mean((0.01 * v) ** 2))
    assert f"0.9 & 1 & 1000 & 10 & 100 & {ratio:.2f} $\\pm$ {ratio / 3 / math.sqrt(2):.2f}\\\\" in text
    assert "2 each, 2 points" in text


def test_finite_size_row_lists_temperatures_in_the_order_of_its_label():
    """'N = 4000 vs 1000': the friction change and the temperatures both in that order (the
    temperatures used to come N = 1000 first)."""
    def row(n, z, t):
        return {"packing_fraction": 0.8, "restitution": 0.9, "bare_friction": 1.0, "force": 5000.0,
                "particles": n, "friction": z, "temperature": t}
    (c,) = host.finite_size_claims([row(1000, 120.0, 33.4), row(4000, 108.0, 10.4)])
    assert "N=4000$ vs $1000" in c.words and "-10\\%, $T$=10.4 vs 33.4" in c.number and c.verdict == "note"
