"""The campaign's workflow (``campaign.workflow``) and its thin command line: one mode at a time,
nothing written that was not asked for, the checksums as the anchor, a lock on the cache."""
import hashlib
import json
import os
import threading
import time

import pytest

from microrheology import paths
from microrheology.campaign import checksums, plan as campaign_plan, status as campaign_status, tables, verify, workflow
from microrheology.campaign import executors, sweep, tasks as campaign
from microrheology.cli import main


def _tiny(force=5.0, seed=1, **kw):
    params = dict(packing_fraction=0.3, restitution=0.9, bare_friction=1.0, driving_temperature=1.0,
                  pulling_force=force, particles=30, duration=20.0, equilibration=0.5)
    params.update(kw)
    return campaign.Task("simulate", params, seed)


@pytest.fixture
def full(tmp_path, monkeypatch):
    """A full campaign (checksums and all) in tmp_path with two seeds of one state point."""
    tasks = [_tiny(seed=1), _tiny(seed=2)]
    monkeypatch.setattr(campaign_plan, "plan", lambda quick=False: {"friction": tasks})
    cache = tmp_path / "campaign" / "runs"
    monkeypatch.setattr(paths, "FULL_CACHE", cache)
    monkeypatch.setattr(paths, "DATA_DIR", tmp_path)
    monkeypatch.setenv("MICRORHEOLOGY_AUDIT_DIR", str(tmp_path / "audit"))
    records = [campaign.run_task(t, cache) for t in tasks]
    workflow.rebuild_tables(quick=False, say=lambda line: None)
    return cache, records


def _no_work(monkeypatch):
    for name in ("run", "rebuild_tables", "prune", "verify", "status"):
        monkeypatch.setattr(workflow, name, lambda *a, _n=name, **k: pytest.fail(f"{_n} called"))


@pytest.mark.parametrize("argv", [
    ["--status", "--prune"], ["--status", "--tables-only"], ["--verify", "--tables-only"],
    ["--prune", "--verify"], ["--quick", "--status", "--sweep", "friction"],
    ["--tables-only", "--scheduler", "tls://x:1"], ["--quick", "--dry-run"], ["--quick", "--sample", "3"],
])
def test_mode_combinations_are_refused_in_one_line_before_any_work(argv, monkeypatch, capsys):
    """``--status --prune`` pruned; ``--status --tables-only`` silently did only one of them."""
    _no_work(monkeypatch)
    assert main(["campaign", *argv]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: --") and len(err.strip().splitlines()) == 1


def test_quick_with_accept_changed_is_refused(capsys):
    """The quick campaign keeps no checksums: ``--quick --accept-changed`` ignored the flag."""
    assert main(["campaign", "--quick", "--accept-changed"]) == 2
    assert "--accept-changed has no effect with --quick" in capsys.readouterr().err
    with pytest.raises(ValueError, match="accept-changed"):
        workflow.run(quick=True, accept_changed=True)


@pytest.mark.parametrize("argv", [["simulate", "--packing-fraction", "0.5", "--restitution", "0.9",
                                   "--bare-friction", "1", "--dur", "3"],
                                  ["campaign", "--stat"], ["mct-friction", "--sig", "0", "--v-a", "1",
                                                           "--closure", "linear"]])
def test_abbreviated_options_are_refused(argv):
    """``--dur 3`` was taken as ``--duration 3``, ``--particle 100`` as ``--particles 100``."""
    with pytest.raises(SystemExit) as e:
        main(argv)
    assert e.value.code == 2


def test_workers_are_capped_at_the_cores_and_bad_counts_refused():
    """``campaign --workers 40`` started 40 processes on 2 cores."""
    said = []
    cores = os.cpu_count() or 1
    assert workflow.check_workers(cores + 38, said.append) == cores
    assert said and f"workers {cores + 38} > the {cores} core(s)" in said[0]
    assert workflow.check_workers(1, said.append) == 1 and len(said) == 1
    for bad in (0, -2, True, 1.5):
        with pytest.raises(ValueError, match="workers must be an integer >= 1"):
            workflow.check_workers(bad)


@pytest.mark.parametrize("value", ["nan", "inf", "-1"])
def test_verify_max_seconds_must_be_a_finite_duration(value, monkeypatch, capsys):
    """``--verify --max-seconds nan`` printed "0 of 0 ok"."""
    monkeypatch.setattr(verify, "verify_record", lambda *a, **k: pytest.fail("verified"))
    assert main(["campaign", "--quick", "--verify", f"--max-seconds={value}"]) == 2
    assert "max-seconds must be a finite number" in capsys.readouterr().err


def test_a_sweep_empty_in_the_quick_campaign_says_so(monkeypatch, capsys):
    """``campaign --quick --sweep small_force`` did nothing and said nothing."""
    monkeypatch.setattr(executors, "executor_for", lambda *a, **k: pytest.fail("started a pool"))
    assert campaign_plan.plan(quick=True)["small_force"] == []
    assert main(["campaign", "--quick", "--sweep", "small_force"]) == 2
    captured = capsys.readouterr()
    assert "small_force: no state points in the quick campaign" in captured.out
    assert "empty in the quick campaign" in captured.err


def test_verify_dry_run_lists_the_runs_and_writes_nothing(full, tmp_path, monkeypatch, capsys):
    """``--verify --dry-run`` ignored --dry-run: it re-simulated all 885 runs and rewrote verification.csv."""
    cache, records = full
    monkeypatch.setattr(verify, "verify_record", lambda *a, **k: pytest.fail("re-simulated in a dry run"))
    before = {p: p.read_bytes() for p in tmp_path.rglob("*") if p.is_file()}
    assert main(["campaign", "--verify", "--dry-run"]) == 0
    out = capsys.readouterr().out
    assert all(f"would re-simulate {r['key']}" in out for r in records)
    assert "would re-simulate 2 of 2 records" in out
    assert {p: p.read_bytes() for p in tmp_path.rglob("*") if p.is_file()} == before


def test_an_audit_never_rewrites_the_committed_verification_rows(full, tmp_path):
    """``--verify --sample 3 --max-seconds 30`` rewrote two committed rows (replaced=True ->
    replaced=False), and the next ``make paper`` changed the report's audit table."""
    cache, records = full
    committed = tmp_path / "campaign" / "verification.csv"
    verify.write_verification(committed, [dict(key=records[0]["key"], engine="old", dirty=True, verdict="consistent",
                                               z=0.5, compared="friction", wall_seconds=1.0, replaced=True,
                                               verified_at_commit="c")])
    before = committed.read_bytes()
    result = workflow.verify(quick=False, say=lambda line: None)
    assert committed.read_bytes() == before
    assert result.log == workflow.audit_log(False) and result.log.is_relative_to(tmp_path / "audit")
    rows = verify.read_verification(result.log)
    assert sorted(rows) == sorted(r["key"] for r in records)
    assert {r["verdict"] for r in rows.values()} == {"bit-identical"}


def test_a_deleted_record_listed_in_the_checksums_is_an_error_naming_it(full, tmp_path):
    """Deleting a record: ``--tables-only`` dropped its seed from the tables ("1 2" -> "2") and
    rewrote SHA256SUMS."""
    cache, records = full
    table, sums = (tmp_path / "campaign" / "friction.csv").read_text(), (tmp_path / "SHA256SUMS").read_text()
    assert tables.read_table(tmp_path / "campaign" / "friction.csv")[0]["seeds"] == "1 2"
    gone = cache / f"{records[0]['key']}.json"
    gone.unlink()
    with pytest.raises(ValueError, match=f"{gone.name}.*is missing since"):
        workflow.rebuild_tables(quick=False, say=lambda line: None)
    assert (tmp_path / "campaign" / "friction.csv").read_text() == table
    assert (tmp_path / "SHA256SUMS").read_text() == sums
    workflow.rebuild_tables(quick=False, accept_changed=True, say=lambda line: None)  # explicit: accepted
    assert tables.read_table(tmp_path / "campaign" / "friction.csv")[0]["seeds"] == "2"  # typed: a string


def _forge_replacement(path):
    """Edit the record at ``path`` as a forger would: a changed value, the content hash recomputed,
    ``replaces.json_sha256`` set to the listed digest of the file it overwrites."""
    forged = json.loads(path.read_text())
    forged["summary"]["intruder_velocity"] *= 0.8
    forged["replaces"] = {"json_sha256": hashlib.sha256(path.read_bytes()).hexdigest()}
    forged["content_sha256"] = campaign.content_hash(forged)
    path.write_text(json.dumps(forged))
    return path


def test_a_forged_replacement_is_refused_outside_verify_replace(full, tmp_path):
    """An edited value, a recomputed content hash and ``replaces.json_sha256`` set to the listed
    digest were accepted by ``--tables-only`` (friction 45.94 -> 53.55, SHA256SUMS rewritten)."""
    cache, records = full
    path = _forge_replacement(cache / f"{records[0]['key']}.json")
    assert campaign.check_record(cache, records[0]["key"])[0] is not None  # intact as a record
    sums = (tmp_path / "SHA256SUMS").read_text()
    with pytest.raises(ValueError, match=f"{path.name} changed since"):  # one file: no "(and 0 more)"
        workflow.rebuild_tables(quick=False, say=lambda line: None)
    assert (tmp_path / "SHA256SUMS").read_text() == sums
    assert checksums.changed_inputs(tmp_path, replacements=True) == []  # what only --verify --replace accepts


def test_status_reports_damaged_entries_as_damaged(full):
    """A damaged record counted only as 'missing' in ``--status``."""
    cache, records = full
    path = cache / f"{records[1]['key']}.json"
    data = json.loads(path.read_text())
    data["summary"]["friction"] *= 2
    path.write_text(json.dumps(data))
    text = workflow.status(quick=False, workers=1)
    assert "damaged cache entries (1;" in text
    assert f"{path}: content does not match its content_sha256" in text
    assert "friction                1       1" not in text and "1/2 runs" in text


def test_status_names_the_records_that_differ_from_the_checksums(full):
    """``--status`` counted a deleted committed record as "not cached" and a forged replacement as
    cached, without a word of SHA256SUMS (``--tables-only`` refuses both)."""
    cache, records = full
    assert "differ from" not in workflow.status(quick=False, workers=1)
    gone = cache / f"{records[0]['key']}.json"
    gone.unlink()
    forged_path = _forge_replacement(cache / f"{records[1]['key']}.json")
    text = workflow.status(quick=False, workers=1)
    assert "(1 changed, 1 missing, 0 new;" in text
    assert f"changed: {forged_path}" in text and f"missing: {gone}" in text


def test_status_caps_the_workers_of_its_estimate_at_the_cores(full):
    cores = os.cpu_count() or 1
    text = workflow.status(quick=False, workers=cores + 38)
    assert text.startswith(f"campaign: workers {cores + 38} > the {cores} core(s)")
    assert f"on {cores + 38} worker" not in text


@pytest.mark.parametrize("name", ["../../x", "/etc/hostname", "sub/x.npz", "..", ".hidden"])
def test_check_record_refuses_array_names_outside_the_cache(tmp_path, name):
    """A record whose array name was ``../../x`` or ``/etc/hostname`` made check_record hash a file outside."""
    cache = tmp_path / "a" / "b" / "runs"
    rec = campaign.run_task(_tiny(duration=2.0), cache)
    outside = tmp_path / "a" / "x"
    outside.write_bytes(b"outside")
    path = cache / f"{rec['key']}.json"
    data = json.loads(path.read_text())
    data["file_sha256"] = {name: hashlib.sha256(b"outside").hexdigest()}
    data["content_sha256"] = campaign.content_hash(data)
    path.write_text(json.dumps(data))
    record, why = campaign.check_record(cache, rec["key"])
    assert record is None and "not a plain file name inside the cache folder" in why


def test_prune_refuses_while_a_campaign_holds_the_cache_and_spares_in_flight_files(tmp_path, monkeypatch):
    """``--prune`` counted an in-flight ``.KEY....tmp`` as stale, and ran beside a campaign."""
    planned, old = _tiny(force=5.0), _tiny(force=7.0)
    monkeypatch.setattr(campaign_plan, "plan", lambda quick=False: {"friction": [planned]})
    cache = tmp_path / "quick" / "runs"
    monkeypatch.setattr(paths, "QUICK_CACHE", cache)
    cache.mkdir(parents=True)
    in_flight = [cache / f".{planned.key()}.json.abc123.tmp", cache / f".{planned.key()}.claim"]
    stale = [cache / f"{old.key()}.json", cache / f".{old.key()}.sim.npz.x1.tmp"]
    for f in in_flight + stale:
        f.write_text("x")
    with campaign.cache_lock(cache, purpose="campaign"):
        with pytest.raises(ValueError, match="--prune: a campaign .* is using"):
            workflow.prune(quick=True, say=lambda line: None)
        assert all(f.exists() for f in in_flight + stale)
        with campaign.cache_lock(cache, purpose="a second campaign"):  # campaigns share the cache
            pass
    import fcntl

    fd = os.open(in_flight[1], os.O_RDWR)  # the task's run holds its claim while it writes
    fcntl.flock(fd, fcntl.LOCK_EX)
    try:
        assert workflow.prune(quick=True, say=lambda line: None) == sorted(stale)
    finally:
        os.close(fd)
    assert all(f.exists() for f in in_flight) and not any(f.exists() for f in stale)
    # no run holds the claim any more: the temporary file and the claim are what a killed run left
    assert sorted(workflow.prune(quick=True, say=lambda line: None)) == sorted(in_flight)
    assert not any(f.exists() for f in in_flight)


CALLS = []
FAKE_VERSION = "1"


def slow_runner(parameters, seed, out_stem):
    CALLS.append((parameters["pulling_force"], seed))
    time.sleep(0.3)
    return {"files": []}


def test_two_campaigns_on_one_cache_run_each_task_once(tmp_path, monkeypatch):
    """Two campaigns on one cache both ran, the second redid 11 of 12 points."""
    import concurrent.futures as cf

    monkeypatch.setitem(campaign.RUNNERS, "slow", (f"{__name__}:slow_runner", f"{__name__}:FAKE_VERSION"))
    CALLS.clear()
    tasks = [campaign.Task("slow", {"pulling_force": float(f)}, 1) for f in range(6)]
    results = {}

    def one_campaign(name):
        with cf.ThreadPoolExecutor(2) as pool, campaign.cache_lock(tmp_path, purpose=name):
            results[name] = sweep.run_sweep(tasks, tmp_path, executor=pool, description=name)

    threads = [threading.Thread(target=one_campaign, args=(n,)) for n in ("first", "second")]
    for t in threads:
        t.start()
    for t in threads:
        t.join(60)
    assert sorted(CALLS) == sorted((float(f), 1) for f in range(6))  # every task once
    assert all(len(r) == 6 for r in results.values())
    assert sum(not r["cached"] for rs in results.values() for r in rs) == 6
    assert not list(tmp_path.glob(".*.claim"))


def test_status_flags_the_state_points_above_their_error_target(monkeypatch):
    """eps 0.9, F 20 was at 9.2 % against the 5 % target at F >= 2, and nobody noticed."""
    from microrheology.simulator import cost

    monkeypatch.setattr(cost, "seconds", lambda p, model=None: (1e-3 * p.particles * (p.duration + p.equilibration),
                                                                "test"))
    def rec(force, seed, verr, duration=100.0, wall=50.0):
        p = {"packing_fraction": 0.8, "restitution": 0.9, "bare_friction": 1.0, "pulling_force": force,
             "particles": 100, "duration": duration, "equilibration": 10.0}
        s = {"intruder_velocity": 1.0, "intruder_velocity_error": verr, "simulated_time": duration,
             "temperature": 1.0, "driving_temperature": 1.2, "tc_fraction": 0.0, "max_overlap": 0.0}
        return {"key": f"k{force}{seed}", "seed": seed, "parameters": p, "summary": s, "wall_seconds": wall}

    records = [rec(5.0, 1, 0.03), rec(20.0, 1, 0.1), rec(20.0, 2, 0.1, duration=300.0, wall=150.0),
               rec(1.0, 1, 0.5)]
    above = campaign_status.above_error_target(records)
    assert [r["force"] for r in above] == [20.0]  # F = 1 is reported with its error, not flagged
    row = above[0]
    assert row["relative_error"] == pytest.approx(row["friction_error"] / row["friction"])
    assert row["relative_error"] > campaign_status.ERROR_TARGET
    need = 400.0 * ((row["relative_error"] / 0.05) ** 2 - 1)
    assert row["extra_time"] == pytest.approx(need) and row["extra_runs"] == -(-need // 300.0)
    # each extra run (the point's longest, 300 + 10 time units) priced by the one cost model
    assert row["extra_cpu_hours"] == pytest.approx(row["extra_runs"] * 1e-3 * 100 * 310.0 / 3600)
    text = campaign_status.error_target_report(records)
    assert "above the error target (5 % at F >= 2; 1)" in text and "F 20 N 100" in text
    assert campaign_status.error_target_report(records[:1]) == ""
