"""Campaign runner: content-keyed cache, skip / resume / redo, local pool and a real Dask cluster."""
import json

import numpy as np
import pytest

from microrheology import paths
from microrheology.campaign import checksums, plan as campaign_plan, status as campaign_status, tables
from microrheology.campaign import executors, sweep, tasks as campaign
from microrheology.campaign import workflow
from microrheology.paths import REPO_ROOT
from microrheology.simulator import SIMULATOR_VERSION, version


def _tiny(force=5.0, seed=1, **kw):
    params = dict(packing_fraction=0.3, restitution=0.9, bare_friction=1.0, driving_temperature=1.0,
                  pulling_force=force, particles=30, duration=2.0, equilibration=0.5)
    params.update(kw)
    return campaign.Task("simulate", params, seed)


def test_key_depends_on_parameters_seed_and_version(monkeypatch):
    a, b = _tiny(), _tiny()
    assert a.key() == b.key()
    assert _tiny(force=6.0).key() != a.key()
    assert _tiny(seed=2).key() != a.key()
    before = a.key()
    monkeypatch.setattr(version, "SIMULATOR_VERSION", SIMULATOR_VERSION + "-changed")
    assert a.key() != before  # a new simulator version invalidates every cached run


def test_unknown_runner():
    with pytest.raises(ValueError, match="runner"):
        campaign.Task("nope", {}, 0).key()


def test_run_skip_and_redo_corrupt_entries(tmp_path):
    task = _tiny()
    first = campaign.run_task(task, tmp_path)
    assert first["cached"] is False and first["complete"] is True
    assert np.isfinite(first["summary"]["intruder_velocity"])
    again = campaign.run_task(task, tmp_path)
    assert again["cached"] is True and again["summary"] == first["summary"]
    key = task.key()
    # a truncated array file is detected (hash mismatch) and the point is redone, identically
    npz = tmp_path / f"{key}.sim.npz"
    npz.write_bytes(npz.read_bytes()[:100])
    assert campaign.load_valid(tmp_path, key) is None
    redone = campaign.run_task(task, tmp_path)
    assert redone["cached"] is False
    assert redone["summary"]["intruder_velocity"] == first["summary"]["intruder_velocity"]
    # a partial record (killed before completion) is redone too
    rec = json.loads((tmp_path / f"{key}.json").read_text())
    rec["complete"] = False
    (tmp_path / f"{key}.json").write_text(json.dumps(rec))
    assert campaign.load_valid(tmp_path, key) is None
    (tmp_path / f"{key}.json").write_text("{not json")
    assert campaign.load_valid(tmp_path, key) is None


def test_sweep_on_local_pool_resumes(tmp_path):
    tasks = [_tiny(force=f) for f in (2.0, 20.0)]
    campaign.run_task(tasks[0], tmp_path)  # as if a killed campaign had finished the first point
    records = sweep.run_sweep(tasks, tmp_path, executor=None)
    assert [r["cached"] for r in records] == [True, False]
    assert [r["parameters"]["pulling_force"] for r in records] == [2.0, 20.0]
    rows = tables.friction_rows(records)
    assert [r["force"] for r in rows] == [2.0, 20.0]
    assert all(np.isfinite(r["friction"]) or r["intruder_velocity"] <= 0 for r in rows)


def test_sweep_on_a_real_dask_cluster(tmp_path):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:
        executor = executors.executor_for(cluster.scheduler_address)
        try:
            tasks = [_tiny(force=f, seed=s) for f in (3.0, 30.0) for s in (1, 2)]
            records = sweep.run_sweep(tasks, tmp_path, executor=executor)
        finally:
            executor.shutdown()
    assert len(records) == 4 and not any(r["cached"] for r in records)
    local = campaign.run_task(tasks[0], tmp_path / "local")  # same task on this process: same result
    assert local["summary"]["intruder_velocity"] == records[0]["summary"]["intruder_velocity"]


def test_failing_point_is_reported_with_its_parameters(tmp_path):
    bad = _tiny(packing_fraction=0.99)  # above what the composition can pack
    with pytest.raises(RuntimeError, match="packing_fraction"):
        sweep.run_sweep([bad], tmp_path, executor=None)


def test_combine_velocity_uses_the_larger_error():
    v, e = tables.combine_velocity([1.0, 1.1, 0.9], [0.001, 0.001, 0.001])
    assert v == pytest.approx(1.0)
    assert e == pytest.approx(0.1 / np.sqrt(3))
    v, e = tables.combine_velocity([1.0, 1.0], [0.3, 0.4])
    assert e == pytest.approx(0.25)


def test_failing_point_can_be_reported_in_place(tmp_path):
    good, bad = _tiny(), _tiny(packing_fraction=0.99)
    records = sweep.run_sweep([good, bad], tmp_path, executor=None, on_error="report")
    assert records[0]["complete"] is True
    assert records[1]["failed"] is True and "packing_fraction" in records[1]["error"]


def test_stale_entries_are_the_files_of_no_planned_task(tmp_path, monkeypatch):
    from microrheology.campaign.tasks import stale_entries

    kept, old = _tiny(), _tiny(force=7.0)
    for t in (kept, old):
        for suffix in (".json", ".sim.json", ".sim.npz"):
            (tmp_path / f"{t.key()}{suffix}").write_text("x")
    plan = {"friction": [kept]}
    assert [f.name for f in stale_entries(tmp_path, plan)] == sorted(
        f"{old.key()}{s}" for s in (".json", ".sim.json", ".sim.npz"))
    # a new simulator version makes every entry stale
    monkeypatch.setattr(version, "SIMULATOR_VERSION", SIMULATOR_VERSION + "-next")
    assert len(stale_entries(tmp_path, plan)) == 6


def test_combine_velocity_weights_runs_by_their_time():
    # a 3x longer run counts 3x: the total displacement over the total time
    v, e = tables.combine_velocity([1.0, 2.0], [0.3, 0.1], [100.0, 300.0])
    assert v == pytest.approx(1.75)
    assert e == pytest.approx(np.hypot(0.25 * 0.3, 0.75 * 0.1))
    # equal times reproduce the plain mean, also with the scatter term
    assert tables.combine_velocity([1.0, 1.1, 0.9], [0.001] * 3, [5.0] * 3) == pytest.approx(
        tables.combine_velocity([1.0, 1.1, 0.9], [0.001] * 3))


def test_correlator_rows_average_runs_on_one_lag_grid(tmp_path):
    """Runs of different length (different lag grids) are not mixed: the grid with most time wins."""
    def rec(key, lags, value, time):
        qv = np.array([[np.pi, 0.0]])
        np.savez(tmp_path / f"{key}.sim.npz", lag_times=np.array(lags), q_vectors=qv,
                 phi_s=np.full((len(lags), 1), value, dtype=complex))
        return {"key": key, "seed": 0, "summary": {"simulated_time": time},
                "parameters": {"packing_fraction": 0.8, "restitution": 0.9, "pulling_force": 5.0, "particles": 10}}

    records = [rec("a", [0.1, 1.0], 0.5, 600.0), rec("b", [0.1, 1.0], 0.7, 600.0),
               rec("c", [0.1, 1.0, 10.0], 0.2, 4000.0)]
    rows = tables.correlator_rows(records, tmp_path)
    assert [r["time"] for r in rows] == [0.1, 1.0, 10.0]
    assert all(r["re_phi_s"] == pytest.approx(0.2) and r["seeds"] == 1 for r in rows)
    rows = tables.correlator_rows(records[:2], tmp_path)
    assert [r["re_phi_s"] for r in rows] == pytest.approx([0.6, 0.6])


def test_running_one_sweep_keeps_the_other_sweeps_in_the_tables(tmp_path, monkeypatch):
    """``campaign --sweep X`` used to rewrite friction.csv from X's runs alone, dropping every other row."""
    plan = {"friction": [_tiny(force=5.0)], "small_force": [_tiny(force=7.0)]}
    monkeypatch.setattr(campaign_plan, "plan", lambda quick=False: plan)
    monkeypatch.setattr(paths, "QUICK_CACHE", tmp_path / "quick" / "runs")
    for name in ("friction", "small_force"):
        assert not workflow.run(quick=True, sweep_names=[name], workers=1).failed
    rows = tables.read_table(tmp_path / "quick" / "friction.csv")
    assert sorted(r["force"] for r in rows) == [5.0, 7.0]


def test_correlator_table_uses_the_friction_sweeps_particle_number(tmp_path):
    """The small-box check (N = 250) must not replace the N = 1000 correlators (it used to: smallest N)."""
    def rec(key, n, value):
        np.savez(tmp_path / f"{key}.sim.npz", lag_times=np.array([0.1, 1.0]), q_vectors=np.array([[np.pi, 0.0]]),
                 phi_s=np.full((2, 1), value, dtype=complex))
        return {"key": key, "seed": 0, "summary": {"simulated_time": 100.0},
                "parameters": {"packing_fraction": 0.8, "restitution": 0.9, "bare_friction": 1.0,
                               "pulling_force": 0.0, "particles": n}}

    records = [rec("small", 250, 0.3), rec("main", 1000, 0.6)]
    tables.write_tables(records, tmp_path, tmp_path, particles=1000)
    rows = tables.read_table(tmp_path / "correlators.csv")
    assert {r["particles"] for r in rows} == {1000}
    assert all(r["re_phi_s"] == pytest.approx(0.6) for r in rows)


def test_sweep_names_cover_the_plan_and_the_core_is_a_part_of_it():
    for quick in (False, True):
        assert tuple(campaign_plan.plan(quick=quick)) == campaign_plan.SWEEP_NAMES
    assert set(campaign_plan.CORE_SWEEPS) < set(campaign_plan.SWEEP_NAMES)


def test_make_data_passes_the_selected_sweeps_to_the_campaign():
    import shutil
    import subprocess

    if shutil.which("make") is None:
        pytest.skip("make not installed")
    root = REPO_ROOT
    out = subprocess.run(["make", "-n", "-C", str(root), "data", "SWEEPS=friction density"],
                         capture_output=True, text=True, check=True).stdout
    line = next(s for s in out.replace("\\\n", " ").splitlines() if "microrheology campaign" in s)
    assert line.split().count("--sweep") == 2 and "friction" in line and "density" in line
    out = subprocess.run(["make", "-n", "-C", str(root), "data"], capture_output=True, text=True, check=True).stdout
    assert "--sweep" not in out


def test_plan_status_counts_runs_and_prices_the_missing_ones(monkeypatch):
    """Cached runs count their wall seconds; every missing run is priced by the one cost model
    (``cost.seconds``, here a price of known answer) on the model of the records given (one of
    them has the event counts: a model of one state point)."""
    from microrheology.simulator import cost

    def price(p, model=None):
        return 1e-3 * p.particles * (p.duration + p.equilibration) * (1 + len(model.points)), "test"

    monkeypatch.setattr(cost, "seconds", price)
    a1, a2, a3 = _tiny(force=5.0, seed=1), _tiny(force=5.0, seed=2), _tiny(force=5.0, seed=1, restitution=0.7)
    a4 = _tiny(force=5.0, seed=3, duration=8.0)  # 8.5 time units instead of 2.5
    b1 = _tiny(force=7.0, particles=60)
    plan = {"a": [a1, a2, a4, a3], "b": [b1]}
    counts = dict(events=1e5, events_total=1.2e5, kicks=3e3, simulated_time=2.0, growth_time=0.0,
                  equilibration_time=0.5, wall_seconds=30.0, driving_temperature=1.0)
    records = [{"key": a1.key(), "wall_seconds": 36.0, "parameters": a1.parameters, "summary": counts},
               {"key": "not-planned", "wall_seconds": 1e6, "parameters": b1.parameters}]
    rows = campaign_status.plan_status(plan, records)
    assert [(r["sweep"], r["restitution"], r["force"], r["planned"], r["cached"]) for r in rows] == [
        ("a", 0.9, 5.0, 3, 1), ("a", 0.7, 5.0, 1, 0), ("b", 0.9, 7.0, 1, 0)]
    assert rows[0]["cpu_hours"] == pytest.approx(36.0 / 3600) and rows[2]["cpu_hours"] == 0.0
    assert rows[0]["cpu_hours_left"] == pytest.approx(2e-3 * 30 * (2.5 + 8.5) / 3600)
    assert rows[1]["cpu_hours_left"] == pytest.approx(2e-3 * 30 * 2.5 / 3600)
    assert rows[2]["cpu_hours_left"] == pytest.approx(2e-3 * 60 * 2.5 / 3600)


def test_status_reports_progress_and_writes_nothing(tmp_path, monkeypatch):
    # 20 time units: long enough for a batch-means error (a 2-unit run has none)
    plan = {"friction": [_tiny(force=50.0, seed=s, duration=20.0) for s in (1, 2)]}
    monkeypatch.setattr(campaign_plan, "plan", lambda quick=False: plan)
    cache = tmp_path / "quick" / "runs"
    monkeypatch.setattr(paths, "QUICK_CACHE", cache)
    done = campaign.run_task(plan["friction"][0], cache)
    out = workflow.status(quick=True, workers=2)
    assert "phi 0.3 eps 0.9 zeta0 1 F 50 N 30: 1/2 runs" in out
    row = tables.friction_rows([done])[0]
    assert np.isfinite(row["friction_error"])
    assert f"error {100 * row['friction_error'] / row['friction']:.1f} %" in out
    left = done["wall_seconds"] / 3600  # the missing run has the cached one's length
    assert f"{left:.2f} CPU h left" in out and f"(~{left / 2:.2f} h wall on 2 worker(s))" in out
    assert sorted(p.name for p in (tmp_path / "quick").iterdir()) == ["runs"]  # no tables written


def test_partner_temperature_column_is_empty_for_old_runs_and_weighted_by_collisions():
    def rec(seed, partner=None, hits=0):
        s = {"intruder_velocity": 1.0, "intruder_velocity_error": 0.01, "simulated_time": 10.0,
             "temperature": 2.0, "driving_temperature": 1.5, "tc_fraction": 0.0, "max_overlap": 0.0,
             "intruder_collisions": hits}
        if partner is not None:
            s["collision_partner_temperature"] = partner
        return {"seed": seed, "summary": s, "parameters": {"packing_fraction": 0.8, "restitution": 0.9,
                "bare_friction": 1.0, "pulling_force": 10.0, "particles": 100}}

    assert tables.friction_rows([rec(1), rec(2)])[0]["collision_partner_temperature"] is None
    row = tables.friction_rows([rec(1), rec(2, 1.0, 100), rec(3, 2.0, 300)])[0]
    assert row["collision_partner_temperature"] == pytest.approx((100 * 1.0 + 300 * 2.0) / 400)
    text = tables.rows_to_csv(tables.friction_rows([rec(1)]), tables.FRICTION_COLUMNS)
    row = dict(zip(text.splitlines()[0].split(","), text.splitlines()[1].split(",")))
    assert row["collision_partner_temperature"] == row["fresh_partner_temperature"] == ""  # empty, not 'nan'


def test_a_hand_edited_record_is_refused_and_names_its_file(tmp_path):
    """Finding: multiplying intruder_velocity by 10 in a record went into friction.csv unnoticed."""
    task = _tiny()
    rec = campaign.run_task(task, tmp_path)
    from microrheology.simulator.fingerprint import engine_fingerprint
    assert rec["engine_fingerprint"] == engine_fingerprint() and len(rec["content_sha256"]) == 64
    assert campaign.check_record(tmp_path, rec["key"]) == (campaign.load_valid(tmp_path, rec["key"]), None)
    path = tmp_path / f"{rec['key']}.json"
    data = json.loads(path.read_text())
    data["summary"]["intruder_velocity"] *= 10
    path.write_text(json.dumps(data))
    record, why = campaign.check_record(tmp_path, rec["key"])
    assert record is None and "content_sha256" in why


def test_checksums_refuse_to_bless_a_changed_input_and_skip_checkpoints(tmp_path):
    runs = tmp_path / "campaign" / "runs"
    runs.mkdir(parents=True)
    (runs / "a.json").write_text("{}")
    (tmp_path / "campaign" / "friction.csv").write_text("x\n")
    checksums.write_checksums(tmp_path)
    (runs / "b.sim.checkpoint.npz").write_bytes(b"partial")  # a killed run's checkpoint
    (runs / "c.json").write_text("{}")                        # a new run
    (tmp_path / "campaign" / "friction.csv").write_text("y\n")  # an output: rewritten anyway
    assert checksums.changed_inputs(tmp_path) == []
    checksums.write_checksums(tmp_path)
    listed = (tmp_path / "SHA256SUMS").read_text()
    assert "c.json" in listed and "checkpoint" not in listed
    (runs / "a.json").write_text('{"edited": 1}')
    assert checksums.changed_inputs(tmp_path) == ["campaign/runs/a.json"]
    with pytest.raises(ValueError, match="a.json"):
        checksums.write_checksums(tmp_path)
    before = (tmp_path / "SHA256SUMS").read_text()
    assert before == listed  # not rewritten
    checksums.write_checksums(tmp_path, accept_changed=True)
    assert checksums.changed_inputs(tmp_path) == []


def test_tables_only_refuses_an_edited_record_before_writing_any_table(tmp_path, monkeypatch):
    plan = {"friction": [_tiny(force=5.0)]}
    monkeypatch.setattr(campaign_plan, "plan", lambda quick=False: plan)
    cache = tmp_path / "campaign" / "runs"
    monkeypatch.setattr(paths, "FULL_CACHE", cache)
    monkeypatch.setattr(paths, "DATA_DIR", tmp_path)
    rec = campaign.run_task(plan["friction"][0], cache)
    workflow.rebuild_tables(quick=False)
    table = (tmp_path / "campaign" / "friction.csv").read_text()
    path = cache / f"{rec['key']}.json"
    data = json.loads(path.read_text())
    data["summary"]["intruder_velocity"] *= 10
    path.write_text(json.dumps(data))
    with pytest.raises(ValueError, match=rec["key"]):
        workflow.rebuild_tables(quick=False)
    assert (tmp_path / "campaign" / "friction.csv").read_text() == table


def test_verify_resimulates_bit_identically_and_catches_a_changed_result(tmp_path):
    from microrheology.campaign import verify

    rec = campaign.run_task(_tiny(force=50.0, duration=20.0), tmp_path)
    v = verify.verify_record(rec, tmp_path)
    assert v["verdict"] == "bit-identical" and v["current_engine"]
    forged = json.loads(json.dumps(rec))
    forged["summary"]["friction"] *= 1.5  # a result the current engine does not make
    assert verify.verify_record(forged, tmp_path)["verdict"] == "differs"
    forged["engine_fingerprint"] = "an-older-engine"
    old = verify.verify_record(forged, tmp_path)
    assert old["verdict"] == "inconsistent" and old["z"] < -3
    assert [r["records"] for r in verify.audit([rec, forged])] == [1, 1]
    assert [r["wall_seconds"] for r in verify.choose([{"wall_seconds": 3}, {"wall_seconds": 1}], None)] == [1, 3]


def test_prune_only_deletes_stale_files_and_dry_run_lists_them(tmp_path, monkeypatch, capsys):
    """``--prune`` used to run the whole missing campaign (hours) before deleting anything."""
    from microrheology.cli import main

    planned, old = _tiny(force=5.0), _tiny(force=7.0)
    monkeypatch.setattr(campaign_plan, "plan", lambda quick=False: {"friction": [planned]})
    cache = tmp_path / "quick" / "runs"
    monkeypatch.setattr(paths, "QUICK_CACHE", cache)
    cache.mkdir(parents=True)
    stale = cache / f"{old.key()}.json"
    stale.write_text("{}")
    monkeypatch.setattr(sweep, "run_sweep", lambda *a, **k: pytest.fail("--prune must not simulate"))
    monkeypatch.setattr(executors, "executor_for", lambda *a, **k: pytest.fail("--prune must not start a pool"))

    assert workflow.prune(quick=True, dry_run=True) == [stale]
    assert stale.exists() and f"would delete {stale}" in capsys.readouterr().out
    assert workflow.prune(quick=True) == [stale]
    assert not stale.exists()
    assert sorted(p.name for p in (tmp_path / "quick").iterdir()) == ["runs"]  # no tables written
    assert main(["campaign", "--quick", "--dry-run"]) == 2
    assert "--dry-run only goes with --prune or --verify" in capsys.readouterr().err


def test_large_force_drops_only_the_listed_points_and_keeps_every_cached_one():
    """The re-plan to the ~4 CPU h budget removes tasks; no remaining task's key changes, and no
    run already in data/ belongs to a dropped point (it would become stale)."""
    full = campaign_plan.LargeForceSettings(dropped=())
    cut = campaign_plan.LARGE_FORCE
    keys_full = {t.key(): t for t in campaign_plan.large_force_tasks(full)}
    keys_cut = {t.key() for t in campaign_plan.large_force_tasks(cut)}
    assert keys_cut < set(keys_full)
    gone = [keys_full[k].parameters for k in set(keys_full) - keys_cut]
    assert all(any(p["restitution"] == e and p["particles"] == n and p["pulling_force"] >= f
                   for e, n, f in cut.dropped) for p in gone)
    points = {(p["restitution"], p["particles"], p["pulling_force"]) for p in gone}
    assert (0.1, 16000, 250.0) in points and (0.1, 4000, 5000.0) in points and (0.1, 4000, 2000.0) not in points
    assert (0.9, 64000, 20000.0) in points and (0.9, 64000, 5000.0) not in points
    cached = [k for k in set(keys_full) - keys_cut if (paths.FULL_CACHE / f"{k}.json").exists()]
    assert cached == []


def test_dilute_host_keeps_the_keys_of_the_full_size_plan_and_every_cached_run():
    """The largest dilute box at two forces only: a subset of the plan with N = 64000 at every
    force (no key changed), and none of the cached runs belongs to the points left out."""
    import dataclasses

    full = campaign_plan.dilute_host_tasks(dataclasses.replace(campaign_plan.DILUTE_HOST, sizes=(4000, 16000, 64000),
                                                               huge=0))
    cut = campaign_plan.dilute_host_tasks(campaign_plan.DILUTE_HOST)
    assert {t.key() for t in cut} < {t.key() for t in full} and len(cut) == len(full) - 4
    gone = {t.key() for t in full} - {t.key() for t in cut}
    assert not [k for k in gone if (paths.FULL_CACHE / f"{k}.json").exists()]


def test_stationarity_columns_and_switch_on_runs_stay_out_of_the_friction_table():
    """A run whose halves differ by more than Z_STATIONARY errors makes its point non-stationary;
    a switch-on run (equilibration 0) is not a steady state and does not enter friction.csv; a tilted
    run is its own state point."""
    def rec(key, seed, z, eq=15.0, slope=None):
        p = {"packing_fraction": 0.8, "restitution": 0.9, "bare_friction": 1.0, "pulling_force": 100.0,
             "particles": 1000, "equilibration": eq}
        if slope is not None:
            p["pull_slope"] = slope
        s = {"intruder_velocity": 2.0, "intruder_velocity_error": 0.1, "simulated_time": 50.0, "temperature": 1.0,
             "driving_temperature": 1.2, "tc_fraction": 0.0, "max_overlap": 0.0, "intruder_velocity_perpendicular": 0.0,
             "stationarity_z": z, "stationary": abs(z) <= 3.0}
        return {"key": key, "seed": seed, "parameters": p, "summary": s, "wall_seconds": 1.0}

    records = tables.complete([rec("a", 1, 0.5), rec("b", 2, -4.0), rec("c", 3, 0.1, eq=0.0),
                                        rec("d", 1, 1.0, slope=0.618)], None)
    rows = tables.friction_rows(records)
    assert [(r["pull_slope"], r["seeds"], r["stationary"], r["stationarity_z"]) for r in rows] == [
        (0.0, "1 2", False, -4.0), (0.618, "1", True, 1.0)]
    assert [r["key"] for r in tables.run_rows(records)] == ["a", "b", "c", "d"]


def test_a_new_restitution_in_the_large_force_sweep_runs_the_default_durations_cheapest_first(monkeypatch):
    """eps 0.7 added to the large_force settings: the default durations (no KeyError), the plan's keys
    of eps 0.9 and 0.1 unchanged, and every task in the order the cost model prices them."""
    import dataclasses

    from microrheology.simulator import cost

    s = dataclasses.replace(campaign_plan.LARGE_FORCE, restitutions=(0.9, 0.7, 0.1))
    tasks = campaign_plan.large_force_tasks(s)
    seven = [t for t in tasks if t.parameters["restitution"] == 0.7]
    assert len(seven) == len(s.sizes) * len(s.forces)
    assert {(t.parameters["pulling_force"], t.parameters["duration"]) for t in seven} == {
        (f, s.durations[0] if f < 500 else s.durations[1] if f < 1000 else s.durations[2]) for f in s.forces}
    assert s.duration(0.1, 250.0) == s.longer[0.1][0] != s.duration(0.7, 250.0)
    assert {t.key() for t in campaign_plan.large_force_tasks(campaign_plan.LARGE_FORCE)} < {t.key() for t in tasks}
    # the order is the cost model's: a price of known answer (the larger N, the dearer; then eps 0.1)
    monkeypatch.setattr(cost, "seconds",
                        lambda p, model=None: (p.particles * (p.duration + 10 * (p.restitution < 0.5)), "test"))
    priced = campaign_plan.large_force_tasks(s)
    price = [t.parameters["particles"] * (t.parameters["duration"] + 10 * (t.parameters["restitution"] < 0.5))
             for t in priced]
    assert price == sorted(price) and sorted(t.key() for t in priced) == sorted(t.key() for t in tasks)
