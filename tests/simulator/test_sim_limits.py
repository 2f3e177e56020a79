"""What the simulator can honour (``simulator.limits``): every numeric input bounded before any
work, naming the parameter and why; a cost estimate and progress for long runs; writes that a
full disk cannot break; calibrations outside data/ for a user's own runs."""
import errno
import json
import os

import numpy as np
import pytest

from microrheology import paths, provenance
from microrheology.cli import main
from microrheology.simulator import SIMULATOR_VERSION, SimulationParameters, calibration, cost, simulate
from microrheology.simulator import fingerprint, outputs, setup, simulation
from microrheology.simulator import run as run_mod

from tiny_run import CLI_TINY, TINY  # pytest puts this folder (no __init__.py) on sys.path


def test_every_planned_task_of_the_campaign_validates():
    """The bounds must not reject a parameter set of the committed (or the quick) campaign."""
    from microrheology.campaign.plan import plan

    for quick in (False, True):
        for tasks in plan(quick=quick).values():
            for t in tasks:
                SimulationParameters.from_dict(t.parameters, seed=t.seed).validate()


@pytest.mark.parametrize("kw, name", [
    (dict(force=1e15), "force"),      # ran forever
    (dict(force=-1e300), "force"),
    (dict(equilibration=1e300), "equilibration"),     # ran forever
    (dict(duration=1e9), "duration"),                 # blamed sample_interval, which simulate has no flag for
    (dict(driving_temperature=1e300), "driving_temperature"),  # SimulationStuckError after 10 s
    (dict(kick_interval=1e300), "kick_interval"),     # exit 0 with T = 0.05 instead of 1
    (dict(kick_interval=1e-300), "kick_interval"),
    (dict(bare_friction=1e300), "bare_friction"),     # exit 0
    (dict(packing_fraction=1e-300), "packing_fraction"),  # an astronomically large box
    (dict(tc=1e300), "tc"),                           # friction NaN
    (dict(growth_rate=1e300), "growth_rate"),         # hung
    (dict(intruder="no"), "intruder"),                # ran with the intruder
])
def test_inputs_the_simulator_cannot_honour_are_refused_naming_the_parameter(kw, name, no_run):
    with pytest.raises(ValueError) as e:
        simulate(SimulationParameters(**{**TINY, "packing_fraction": 0.8, "particles": 100, **kw}))
    assert str(e.value).startswith(name) or f" {name} " in str(e.value), str(e.value)


@pytest.mark.parametrize("flag, value, name", [
    ("--force", "1e15", "force"), ("--equilibration", "1e300", "equilibration"),
    ("--duration", "1e9", "duration"), ("--kick-interval", "1e300", "kick_interval"),
    ("--bare-friction", "1e300", "bare_friction"), ("--packing-fraction", "1e-300", "packing_fraction"),
    ("--driving-temperature", "1e300", "driving_temperature")])
def test_the_command_line_refuses_them_in_one_line(flag, value, name, no_run, capsys):
    args = list(CLI_TINY)
    if flag in args:
        args[args.index(flag) + 1] = value
    else:
        args += [flag, value]
    assert main(args) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and name in err


def test_the_command_line_offers_only_what_it_can_change(no_run, capsys):
    """``simulate --duration 1e9`` said "or sample_interval must be >= ...": simulate has no such flag."""
    args = list(CLI_TINY)
    args[args.index("--duration") + 1] = "1e9"
    assert main(args) == 2
    err = capsys.readouterr().err
    assert "duration must be <= 1e+06" in err and "sample_interval" not in err and len(err.strip().splitlines()) == 1
    with pytest.raises(ValueError, match="or sample_interval must be >= duration / 1e[+]08 = 10"):
        SimulationParameters(**dict(TINY, duration=1e9)).validate()  # the Python API has the field
    from microrheology.simulator.parameters import INPUTS

    assert not INPUTS["sample_interval"].flag and INPUTS["duration"].flag


def test_long_but_possible_runs_are_allowed():
    """Refuse only what cannot work: a long run is not an error."""
    SimulationParameters(duration=1e6).validate()
    SimulationParameters(force=1e9).validate()
    SimulationParameters(packing_fraction=1e-4, particles=1000).validate()


@pytest.mark.parametrize("out, message", [
    ("/dev/null", "regular file"), (123, "out must be a path"), (b"run", "out must be a path")])
def test_out_must_name_regular_files(out, message, no_run):
    """``--out /dev/null`` wrote /dev/null.npz and /dev/null.json; ``simulate(out=123)`` did not
    name the parameter."""
    with pytest.raises(ValueError, match=message):
        simulate(SimulationParameters(**TINY), out=out)


def test_out_beside_a_fifo_is_refused(tmp_path, no_run):
    os.mkfifo(tmp_path / "run.json")
    with pytest.raises(ValueError, match="regular file"):
        simulate(SimulationParameters(**TINY), out=tmp_path / "run")


def _fail_fsync(monkeypatch, fail):
    """os.fsync raises ENOSPC whenever ``fail()`` says so (what a full disk does on write-back)."""
    real = os.fsync

    def fsync(fd):
        if fail():
            raise OSError(errno.ENOSPC, "No space left on device")
        return real(fd)

    monkeypatch.setattr(os, "fsync", fsync)


def test_outputs_appear_together_or_not_at_all_on_a_full_disk(tmp_path, monkeypatch, capsys):
    """Disk full: ``run.npz`` was written but ``run.json`` missing."""
    from microrheology.simulator.fingerprint import engine_fingerprint

    engine_fingerprint()  # computed (and its cache file written) before the fsyncs are counted
    calls = []
    _fail_fsync(monkeypatch, lambda: calls.append(1) or len(calls) == 2)  # the npz goes, the json fails
    with pytest.raises(OSError) as e:
        simulate(SimulationParameters(**TINY), out=tmp_path / "run", checkpoint_seconds=1e9, show_progress=False)
    assert e.value.errno == errno.ENOSPC and str(tmp_path) in e.value.strerror and "run.json" in e.value.strerror
    assert sorted(p.name for p in tmp_path.iterdir()) == []  # nothing, not half
    calls.clear()
    assert main([*CLI_TINY, "--out", str(tmp_path / "cli"), "--checkpoint-seconds", "1e9"]) == 1  # one line
    assert not list(tmp_path.iterdir())
    err = capsys.readouterr().err
    assert err.startswith("error: no space left in") and len(err.strip().splitlines()) == 1


def test_a_checkpoint_the_disk_refuses_keeps_the_previous_one_and_the_run_goes_on(tmp_path, monkeypatch, capsys):
    """With checkpoints on a full disk: a traceback at the first checkpoint and all work lost."""
    ck = tmp_path / "run.checkpoint.npz"
    real = provenance.atomic_save_npz
    seen = {"saves": 0, "kept": []}
    failing = {"on": False}
    _fail_fsync(monkeypatch, lambda: failing["on"])

    def save(path, **arrays):
        seen["saves"] += 1
        if seen["saves"] == 1:
            return real(path, **arrays)
        before = ck.read_bytes()
        failing["on"] = True
        try:
            return real(path, **arrays)
        finally:
            failing["on"] = False
            seen["kept"].append(ck.read_bytes() == before and not list(tmp_path.glob(".*.tmp")))

    monkeypatch.setattr(outputs, "atomic_save_npz", save)
    r = simulate(SimulationParameters(**TINY), out=tmp_path / "run", checkpoint_seconds=0, show_progress=False)
    assert seen["saves"] >= 3 and all(seen["kept"])
    assert "checkpoint not written" in capsys.readouterr().err
    assert (tmp_path / "run.npz").is_file() and json.loads((tmp_path / "run.json").read_text())["collisions"] == \
        r.summary["collisions"]


def test_the_space_a_run_needs_is_checked_up_front(tmp_path, monkeypatch, no_run):
    import collections
    import shutil

    usage = collections.namedtuple("usage", "total used free")
    monkeypatch.setattr(shutil, "disk_usage", lambda path: usage(10**6, 10**6 - 1000, 1000))
    with pytest.raises(ValueError, match=f"out: folder {tmp_path} has 1 kB free, the run will write about"):
        simulate(SimulationParameters(**TINY), out=tmp_path / "run")
    big = SimulationParameters(**dict(TINY, particles=10**5))
    assert cost.disk_bytes(big, setup.memory_estimate(big)) > 10 * cost.disk_bytes(
        SimulationParameters(**TINY), setup.memory_estimate(SimulationParameters(**TINY)))


def test_a_long_run_prints_its_cost_and_its_progress_through_the_growth(monkeypatch, capsys):
    """``--particles 10000000``: 7.9 GB after 90 s, no estimate, no progress while the packing grew."""
    big = SimulationParameters(packing_fraction=0.8, particles=10**7, duration=100.0)
    estimate, basis = cost.seconds(big)
    assert estimate > 3600 and "measured" in basis
    longer = SimulationParameters(**dict(TINY, duration=4.0))
    assert cost.seconds(longer)[0] > cost.seconds(SimulationParameters(**TINY))[0]
    assert outputs.announce(big) and "of CPU" in capsys.readouterr().err
    assert not outputs.announce(SimulationParameters(**TINY))
    monkeypatch.setattr(cost, "seconds", lambda p: (1e4, "a test"))
    monkeypatch.setattr(outputs, "PROGRESS_SECONDS", 0.0)
    simulate(SimulationParameters(**dict(TINY, packing_fraction=0.6, particles=60)), show_progress=True)
    err = capsys.readouterr().err
    assert "simulate: placing 60 disks" in err and "simulate: growth, chunk" in err and "measurement, chunk" in err


def _fake_host_summary(calls):
    def host_summary(q):
        calls.append(q)
        return {"temperature": 1.0, "psi6": 0.1, "psi6_local": 0.2, "tc_fraction": 0.0,
                "collision_rate_per_particle": 5.0, "wall_seconds": 0.1}
    return host_summary


def test_a_users_run_at_a_new_host_writes_its_calibration_outside_data(tmp_path, monkeypatch):
    """A ``simulate`` at a host without a committed calibration wrote data/calibration/*.json,
    and ``make test`` failed afterwards (unlisted in SHA256SUMS)."""
    monkeypatch.setenv("MICRORHEOLOGY_USER_CALIBRATION_DIR", str(tmp_path / "user"))
    committed = sorted(paths.calibration_dir().iterdir())
    calls = []
    monkeypatch.setattr(run_mod, "_host_summary", _fake_host_summary(calls))
    p = SimulationParameters(**dict(TINY, driving_temperature="auto", packing_fraction=0.31))
    simulate(p, show_progress=False)
    assert sorted(paths.calibration_dir().iterdir()) == committed
    made = tmp_path / "user" / calibration.file_name(calibration.calibration_key(p))
    assert made.is_file() and calls
    n = len(calls)
    assert calibration.lookup(calibration.calibration_key(p)) == json.loads(made.read_text())["driving_temperature"]
    simulate(p, show_progress=False)
    assert len(calls) == n  # found, not measured again
    data = json.loads(made.read_text())
    data["driving_temperature"] *= 2
    made.write_text(json.dumps(data))
    with pytest.raises(ValueError, match=f"calibration {made} matches neither") as err:
        simulate(p, show_progress=False)
    assert "git checkout" not in str(err.value) and "delete it" in str(err.value)  # not under git


def test_a_committed_calibration_is_checked_against_the_checksums_before_use(tmp_path, monkeypatch):
    """A calibration file was used by simulate without any check."""
    import hashlib

    key = calibration.calibration_key(SimulationParameters(**TINY))
    folder = tmp_path / "calibration"
    folder.mkdir()
    path = folder / calibration.file_name(key)
    path.write_text(json.dumps({"key": key, "driving_temperature": 1.5}))
    monkeypatch.setattr(paths, "DATA_DIR", tmp_path)
    monkeypatch.setenv("MICRORHEOLOGY_CALIBRATION_DIR", str(folder))
    monkeypatch.setenv("MICRORHEOLOGY_USER_CALIBRATION_DIR", str(tmp_path / "user"))
    with pytest.raises(ValueError, match="matches neither data/SHA256SUMS nor its content_sha256"):
        calibration.lookup(key)  # unlisted and unhashed: made by hand
    (tmp_path / "SHA256SUMS").write_text(f"{hashlib.sha256(path.read_bytes()).hexdigest()}  "
                                         f"calibration/{path.name}\n")
    assert calibration.lookup(key) == 1.5
    path.write_text(json.dumps({"key": key, "driving_temperature": 1.6}))
    with pytest.raises(ValueError, match=f"calibration {path} differs from data/SHA256SUMS"):
        calibration.lookup(key)


def test_simulate_json_names_the_engine_and_a_finished_out_is_not_redone(tmp_path, monkeypatch, capsys):
    """``--json`` printed no engine fingerprint, version or commit; re-running a finished --out recomputed it."""
    out = str(tmp_path / "run")
    assert main([*CLI_TINY, "--out", out, "--json"]) == 0
    rec = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert rec["engine_fingerprint"] == fingerprint.engine_fingerprint()
    assert rec["simulator_version"] == SIMULATOR_VERSION
    assert rec["git_commit"] == provenance.git_commit()["commit"]
    with monkeypatch.context() as m:
        m.setattr(simulation, "Run", lambda *a, **k: pytest.fail("recomputed a complete run"))
        assert main([*CLI_TINY, "--out", out, "--json"]) == 0
        captured = capsys.readouterr()
        assert "complete" in captured.err and "--overwrite" in captured.err
        assert json.loads(captured.out.strip().splitlines()[-1]) == rec
        other = [*CLI_TINY[:-1], "2"]  # seed 2: another run
        assert main([*other, "--out", out]) == 2
        assert "other parameters" in capsys.readouterr().err
    before = (tmp_path / "run.json").stat().st_mtime_ns
    assert main([*CLI_TINY, "--out", out, "--overwrite"]) == 0
    assert (tmp_path / "run.json").stat().st_mtime_ns != before


def test_checkpoint_seconds_is_a_flag(tmp_path, monkeypatch, capsys):
    """The checkpoint period was only an environment variable."""
    saves = []
    real = outputs.atomic_save_npz
    monkeypatch.setattr(outputs, "atomic_save_npz", lambda path, **a: saves.append(path) or real(path, **a))
    monkeypatch.delenv("MICRORHEOLOGY_CHECKPOINT_SECONDS", raising=False)
    assert main([*CLI_TINY, "--out", str(tmp_path / "a"), "--checkpoint-seconds", "0"]) == 0
    assert saves and all(p.name == "a.checkpoint.npz" for p in saves)
    saves.clear()
    assert main([*CLI_TINY, "--out", str(tmp_path / "b"), "--checkpoint-seconds", "1e9"]) == 0
    assert saves == []
    assert main([*CLI_TINY, "--out", str(tmp_path / "c"), "--checkpoint-seconds=-1"]) == 2
    assert "checkpoint_seconds must be a finite number" in capsys.readouterr().err


def test_the_random_insertion_reports_its_progress_and_places_the_same_disks(monkeypatch, capsys):
    """``--particles 10000000``: "placing 10000000 disks", then minutes without a line (issue 24)."""
    from microrheology.simulator import packing
    from microrheology.simulator.rng import seed_state

    radii = np.where(np.arange(500) % 2 == 0, 1.0, 1.4)
    quiet, ok = packing.random_insertion(radii, 100.0, seed_state(3), 1000)
    monkeypatch.setattr(packing, "INSERTION_BATCH", 64)
    seen = []
    loud, ok_loud = packing.random_insertion(radii, 100.0, seed_state(3), 1000, report=lambda d, n: seen.append((d, n)))
    assert ok and ok_loud and np.array_equal(quiet, loud)
    assert seen[-1] == (500, 500) and len(seen) == 8 and all(n == 500 for _, n in seen)
    monkeypatch.setattr(cost, "seconds", lambda p: (1e4, "a test"))
    monkeypatch.setattr(outputs, "PROGRESS_SECONDS", 0.0)
    p = SimulationParameters(**dict(TINY, packing_fraction=0.6, particles=200))
    quiet_run = simulate(p, show_progress=False)
    loud_run = simulate(p, show_progress=True)
    err = capsys.readouterr().err
    assert all(np.array_equal(quiet_run.arrays[k], loud_run.arrays[k]) for k in quiet_run.arrays)
    assert "simulate: placing disks, 64/200" in err and "simulate: placing disks, 200/200" in err
    assert "simulate: 200 disks placed in" in err
    assert "simulate: growth, chunk" in err


def test_a_long_chunk_reports_inside_it_with_unchanged_results(monkeypatch, capsys):
    """At N = 1e7 one growth chunk is ~15 min of CPU: lines only at chunk ends broke "progress every 30 s"."""
    monkeypatch.setattr(run_mod, "MAX_EVENTS_PER_CALL", 200)  # many compiled calls per chunk
    p = SimulationParameters(**dict(TINY, packing_fraction=0.6, particles=200))
    quiet = simulate(p, show_progress=False)
    monkeypatch.setattr(cost, "seconds", lambda p: (1e4, "a test"))
    monkeypatch.setattr(outputs, "PROGRESS_SECONDS", 0.0)
    loud = simulate(p, show_progress=True)
    err = capsys.readouterr().err
    assert all(np.array_equal(quiet.arrays[k], loud.arrays[k]) for k in quiet.arrays)
    assert "simulate: growth, chunk 0." in err and "simulate: equilibration, chunk " in err
    assert "simulate: growth, chunk 1/" in err  # and at the chunk ends, as before


