"""Git HEAD as the authority for the committed campaign data (issue 31, "tampering that is
re-blessed"): data/SHA256SUMS is no signature (whoever edits a record can rewrite its line or
delete the file), so the tables' inputs are compared with what git holds at HEAD. A record or
calibration that differs from HEAD, a committed one that is gone, and a record not at HEAD are
named, and only --accept-changed takes them, except the runs this campaign process has just made
with the current engine (the campaign's own fresh runs). Without git the check is off, and said to be."""
import hashlib
import json
import subprocess

import pytest

from microrheology import provenance
from microrheology.campaign import checksums, plan as campaign_plan, tables, workflow
from microrheology.campaign import sweep, tasks as campaign
from microrheology.simulator import SimulationParameters, calibration

from test_workflow import _tiny


def _git(folder, *args):
    return subprocess.run(["git", "-c", "user.name=t", "-c", "user.email=t@t", "-c", "commit.gpgsign=false",
                           *args], cwd=folder, check=True, capture_output=True, text=True).stdout


@pytest.fixture
def committed(full, tmp_path):
    """The full campaign of ``full``, committed in a git repository at tmp_path (= data/)."""
    _git(tmp_path, "init", "-q")
    _git(tmp_path, "add", "-A")
    _git(tmp_path, "commit", "-q", "-m", "data")
    return full


def _quiet(line):
    pass


def _third_seed(monkeypatch):
    """A third planned run of the state point; returns its task."""
    tasks = [_tiny(seed=1), _tiny(seed=2), _tiny(seed=3)]
    monkeypatch.setattr(campaign_plan, "plan", lambda quick=False: {"friction": tasks})
    return tasks[2]


def test_head_is_what_git_holds(committed, tmp_path):
    state = checksums.committed(tmp_path)
    assert state.git and state.source() == "git HEAD"
    sums = (tmp_path / "SHA256SUMS").read_bytes()
    assert state.matches("SHA256SUMS", sums) and state.matches("SHA256SUMS", sums + b" ") is False
    assert state.matches("not/there", b"") is None
    assert provenance.git_blob_id(sums) == _git(tmp_path, "hash-object", "SHA256SUMS").strip()


def test_a_deleted_sha256sums_blesses_nothing(committed, tmp_path, monkeypatch):
    """Deleting data/SHA256SUMS, then ``--tables-only``: it wrote a new one from whatever was in the
    cache, and a forged new record for a planned point went into friction.csv the same way."""
    cache, records = committed
    task = _third_seed(monkeypatch)
    campaign.run_task(task, tmp_path / "elsewhere")  # made outside this campaign process: a forger's
    for f in (tmp_path / "elsewhere").iterdir():
        if f.name.startswith(task.key()):
            f.rename(cache / f.name)
    (tmp_path / "SHA256SUMS").unlink()
    table = (tmp_path / "campaign" / "friction.csv").read_bytes()
    with pytest.raises(ValueError, match=f"{task.key()}.json is new since git HEAD .*--accept-changed"):
        workflow.rebuild_tables(quick=False, say=_quiet)
    assert not (tmp_path / "SHA256SUMS").exists() and (tmp_path / "campaign" / "friction.csv").read_bytes() == table
    text = workflow.status(quick=False, workers=1)
    assert f"new: {cache / (task.key() + '.json')}" in text and "SHA256SUMS differs from git HEAD" in text
    workflow.rebuild_tables(quick=False, accept_changed=True, say=_quiet)  # explicit: taken
    assert tables.read_table(tmp_path / "campaign" / "friction.csv")[0]["seeds"] == "1 2 3"


@pytest.mark.parametrize("sums_line", ["updated", "deleted"])
def test_a_forged_record_is_refused_whatever_its_sha256sums_line_says(committed, tmp_path, sums_line):
    cache, records = committed
    path = cache / f"{records[0]['key']}.json"
    forged = json.loads(path.read_text())
    forged["summary"]["intruder_velocity"] *= 0.8
    forged["content_sha256"] = campaign.content_hash(forged)
    path.write_text(json.dumps(forged))
    rel = f"campaign/runs/{path.name}"
    sums = tmp_path / "SHA256SUMS"
    lines = [line for line in sums.read_text().splitlines() if not line.endswith(rel)]
    if sums_line == "updated":
        lines.append(f"{hashlib.sha256(path.read_bytes()).hexdigest()}  {rel}")
    sums.write_text("\n".join(lines) + "\n")
    with pytest.raises(ValueError, match=f"{path.name} changed since git HEAD"):
        workflow.rebuild_tables(quick=False, say=_quiet)
    assert f"changed: {path}" in workflow.status(quick=False, workers=1)


def test_a_forged_committed_calibration_with_its_line_deleted_is_refused(full, tmp_path, monkeypatch):
    key = calibration.calibration_key(SimulationParameters.from_dict(_tiny().parameters, seed=1))
    folder = tmp_path / "calibration"
    folder.mkdir()
    path = folder / calibration.file_name(key)
    rec = {"key": key, "driving_temperature": 1.5}
    rec["content_sha256"] = provenance.content_hash(rec)
    path.write_text(json.dumps(rec))
    monkeypatch.setenv("MICRORHEOLOGY_CALIBRATION_DIR", str(folder))
    workflow.rebuild_tables(quick=False, accept_changed=True, say=_quiet)  # lists it
    _git(tmp_path, "init", "-q")
    _git(tmp_path, "add", "-A")
    _git(tmp_path, "commit", "-q", "-m", "data")
    assert calibration.lookup(key) == 1.5
    rec = {"key": key, "driving_temperature": 3.0}
    rec["content_sha256"] = provenance.content_hash(rec)  # intact as a record
    path.write_text(json.dumps(rec))
    sums = tmp_path / "SHA256SUMS"
    sums.write_text("".join(line + "\n" for line in sums.read_text().splitlines() if "calibration/" not in line))
    with pytest.raises(ValueError, match=f"calibration {path} differs from what git holds at HEAD"):
        calibration.lookup(key)
    with pytest.raises(ValueError, match=f"{path.name} changed since git HEAD"):
        workflow.rebuild_tables(quick=False, say=_quiet)


def test_the_campaigns_own_fresh_runs_get_into_the_tables(committed, tmp_path, monkeypatch):
    """The lead commits runs as they land: a run this campaign process just made (its record names
    this engine) is taken without a flag; the same record, found by a later process before it is
    committed, needs --accept-changed or a commit."""
    cache, records = committed
    task = _third_seed(monkeypatch)
    out = workflow.run(quick=False, workers=1, say=_quiet)
    assert [r["key"] for r in workflow.made_here(out.records)] == [task.key()]
    assert tables.read_table(tmp_path / "campaign" / "friction.csv")[0]["seeds"] == "1 2 3"
    assert f"campaign/runs/{task.key()}.json" in (tmp_path / "SHA256SUMS").read_text()
    with pytest.raises(ValueError, match=f"{task.key()}.json is new since git HEAD"):
        workflow.rebuild_tables(quick=False, say=_quiet)  # another process: not its run
    _git(tmp_path, "add", "-A")
    _git(tmp_path, "commit", "-q", "-m", "new run")
    workflow.rebuild_tables(quick=False, say=_quiet)  # committed: at HEAD
    assert "differ" not in workflow.status(quick=False, workers=1)


def test_a_run_of_another_engine_is_not_fresh():
    rec = {"key": "k", "cached": False, "engine_fingerprint": "someone-else", "parameters": {}}
    assert workflow.made_here([rec, dict(rec, cached=True)]) == []


def test_without_git_the_check_is_off_and_said_to_be(full, tmp_path):
    lines = []
    assert not checksums.committed(tmp_path).git
    workflow.rebuild_tables(quick=False, say=lines.append)
    assert any("the git check is off" in line for line in lines)
    assert "the git check is off" in workflow.status(quick=False, workers=1)
    assert checksums.new_inputs(tmp_path, [r["key"] for r in full[1]]) == []


def test_a_campaign_refuses_an_uncommitted_record_before_it_runs_for_hours(committed, tmp_path, monkeypatch):
    """The tables are written at the end of a campaign: a record not at HEAD that an earlier
    process made would be refused only then. The campaign checks its inputs before it runs."""
    cache, records = committed
    task = _third_seed(monkeypatch)
    campaign.run_task(task, tmp_path / "elsewhere")
    for f in (tmp_path / "elsewhere").iterdir():
        if f.name.startswith(task.key()):
            f.rename(cache / f.name)
    monkeypatch.setattr(sweep, "run_sweep", lambda *a, **k: pytest.fail("ran before checking its inputs"))
    with pytest.raises(ValueError, match=f"{task.key()}.json is new since git HEAD"):
        workflow.run(quick=False, workers=1, say=_quiet)
