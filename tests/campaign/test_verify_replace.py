"""``campaign --verify --replace``: a committed run the current code cannot reproduce (dirty tree,
older engine) is replaced under its own key by its re-simulation, which names what it replaced;
the checksum guard accepts exactly that and nothing else."""
import hashlib
import json

import pytest

from microrheology import paths, provenance
from microrheology.campaign import checksums, plan as campaign_plan, tables, verify
from microrheology.campaign import tasks as campaign
from microrheology.campaign import workflow


def _tiny(force=5.0, seed=1):
    params = dict(packing_fraction=0.3, restitution=0.9, bare_friction=1.0, driving_temperature=1.0,
                  pulling_force=force, particles=30, duration=20.0, equilibration=0.5)
    return campaign.Task("simulate", params, seed)


@pytest.fixture
def clean_tree(monkeypatch):
    """Runs in this test look as if made from a clean checkout (the developer's may be dirty)."""
    monkeypatch.setattr(provenance, "git_commit", lambda: {"commit": "0" * 40, "dirty": False})


def _forge_dirty(cache, key, factor=5.0):
    """Turn a cached record into one 'made by an older, dirty tree' with another friction; intact."""
    path = cache / f"{key}.json"
    rec = json.loads(path.read_text())
    rec["git"] = {"commit": "1" * 40, "dirty": True}
    rec.pop("engine_fingerprint", None)
    rec["summary"]["friction"] *= factor
    rec["content_sha256"] = campaign.content_hash(rec)
    path.write_text(json.dumps(rec))
    return rec


def _sums(data_dir):
    checksums.write_checksums(data_dir, accept_changed=True)
    return (data_dir / "SHA256SUMS").read_text()


def test_replace_installs_the_resimulation_and_names_what_it_replaced(tmp_path, clean_tree):
    cache = tmp_path / "campaign" / "runs"
    original = campaign.run_task(_tiny(), cache)
    forged = _forge_dirty(cache, original["key"])
    _sums(tmp_path)
    old_digest = hashlib.sha256((cache / f"{original['key']}.json").read_bytes()).hexdigest()

    v = verify.verify_record(forged, cache, replace=True)
    assert v["verdict"] == "inconsistent" and v["replaced"]  # friction x5, far outside its error
    new = campaign.load_valid(cache, original["key"])
    assert new is not None and new["git"]["dirty"] is False
    assert new["summary"]["friction"] == original["summary"]["friction"]  # same seed, same engine
    assert new["replaces"]["json_sha256"] == old_digest
    assert new["replaces"]["git"]["dirty"] is True and new["replaces"]["verdict"] == "inconsistent"
    assert new["replaces"]["friction"] == forged["summary"]["friction"]
    # the replacement vouches for itself and its arrays: no 'changed input' to --verify --replace ...
    assert checksums.changed_inputs(tmp_path, replacements=True) == []
    # ... while anything else (--tables-only, a campaign) takes it for the change it is
    assert f"campaign/runs/{original['key']}.json" in checksums.changed_inputs(tmp_path)
    # ... but a hand edit of the replacement is one
    path = cache / f"{original['key']}.json"
    edited = json.loads(path.read_text())
    edited["summary"]["friction"] *= 2
    path.write_text(json.dumps(edited))
    changed = checksums.changed_inputs(tmp_path, replacements=True)
    assert f"campaign/runs/{original['key']}.json" in changed
    assert f"campaign/runs/{original['key']}.sim.json" in changed  # rewritten, no longer vouched for


def test_a_replacement_of_another_file_is_not_accepted(tmp_path, clean_tree):
    cache = tmp_path / "campaign" / "runs"
    rec = campaign.run_task(_tiny(), cache)
    forged = _forge_dirty(cache, rec["key"])
    _sums(tmp_path)
    verify.verify_record(forged, cache, replace=True)
    path = cache / f"{rec['key']}.json"
    new = json.loads(path.read_text())
    new["replaces"]["json_sha256"] = "f" * 64  # claims to replace a file that was never listed
    new["content_sha256"] = campaign.content_hash(new)
    path.write_text(json.dumps(new))
    assert f"campaign/runs/{rec['key']}.json" in checksums.changed_inputs(tmp_path, replacements=True)


def test_a_bit_identical_record_is_left_alone(tmp_path, clean_tree):
    cache = tmp_path / "runs"
    rec = campaign.run_task(_tiny(), cache)
    before = (cache / f"{rec['key']}.json").read_bytes()
    v = verify.verify_record(rec, cache, replace=True)
    assert v["verdict"] == "bit-identical" and not v["replaced"]
    assert (cache / f"{rec['key']}.json").read_bytes() == before


def test_replace_refuses_a_dirty_tree_before_computing(tmp_path, monkeypatch):
    monkeypatch.setattr(provenance, "git_commit", lambda: {"commit": "0" * 40, "dirty": True})
    monkeypatch.setattr(campaign_plan, "plan", lambda quick=False: {"friction": [_tiny()]})
    monkeypatch.setattr(verify, "verify_record", lambda *a, **k: pytest.fail("computed before refusing"))
    with pytest.raises(ValueError, match="--replace needs a clean src/"):
        workflow.verify(quick=True, dirty=True, replace=True, workers=1)


def test_replace_rebuilds_tables_and_checksums_and_keeps_the_verdicts_in_data(tmp_path, monkeypatch, clean_tree):
    tasks = [_tiny(force=5.0), _tiny(force=8.0)]
    monkeypatch.setattr(campaign_plan, "plan", lambda quick=False: {"friction": tasks})
    cache = tmp_path / "campaign" / "runs"
    monkeypatch.setattr(paths, "FULL_CACHE", cache)
    monkeypatch.setattr(paths, "DATA_DIR", tmp_path)
    recs = [campaign.run_task(t, cache) for t in tasks]
    _forge_dirty(cache, recs[0]["key"], factor=1.01)
    _sums(tmp_path)
    clean_before = (cache / f"{recs[1]['key']}.json").read_bytes()
    result = workflow.verify(quick=False, dirty=True, replace=True, workers=1)
    assert [v["key"] for v in result.verdicts] == [recs[0]["key"]] and result.verdicts[0]["replaced"]
    assert (cache / f"{recs[1]['key']}.json").read_bytes() == clean_before  # not dirty: not touched
    rows = verify.read_verification(tmp_path / "campaign" / "verification.csv")
    assert list(rows) == [recs[0]["key"]] and rows[recs[0]["key"]]["replaced"] == "True"
    assert rows[recs[0]["key"]]["dirty"] == "True"
    table = tables.read_table(tmp_path / "campaign" / "friction.csv")
    assert sorted(r["friction"] for r in table) == pytest.approx(sorted(r["summary"]["friction"] for r in recs))
    assert checksums.changed_inputs(tmp_path) == []  # the new SHA256SUMS lists the replacement


def test_verification_log_merges_by_key(tmp_path):
    log = tmp_path / "verification.csv"
    row = dict(key="a", engine="e", dirty=True, verdict="consistent", z=1.0, wall_seconds=3.0,
               replaced=False, verified_at_commit="c")
    verify.write_verification(log, [row, dict(row, key="b", z=float("nan"))])
    verify.write_verification(log, [dict(row, verdict="inconsistent", z=-4.0)])
    rows = verify.read_verification(log)
    assert sorted(rows) == ["a", "b"]
    assert rows["a"]["verdict"] == "inconsistent" and rows["a"]["z"] == "-4.000" and rows["b"]["z"] == ""


def test_compare_falls_back_to_the_velocity_where_the_friction_is_undefined():
    """Four small-force runs (mean velocity <= 0 in the new run: friction None) came out
    'inconsistent' with z = NaN; their velocities agree."""
    old = {"friction": 35.4, "friction_error": 25.8, "intruder_velocity": 0.028, "intruder_velocity_error": 0.02}
    new = {"friction": None, "friction_error": None, "intruder_velocity": -0.012, "intruder_velocity_error": 0.019}
    z, what = verify.compare(old, new)
    assert what == "intruder_velocity" and z == pytest.approx((-0.012 - 0.028) / (0.02**2 + 0.019**2) ** 0.5)
    z, what = verify.compare(dict(old, friction=30.0, friction_error=3.0), dict(new, friction=36.0, friction_error=4.0))
    assert what == "friction" and z == pytest.approx(6.0 / 5.0)
    assert verify.compare({}, {})[1] == "none"


def test_choose_filters_before_sampling():
    recs = [{"wall_seconds": w, "git": {"dirty": d}} for w, d in ((5, False), (50, True), (500, False), (1, True))]
    assert [r["wall_seconds"] for r in verify.choose(recs, None, dirty_only=True)] == [1, 50]
    assert [r["wall_seconds"] for r in verify.choose(recs, None, max_seconds=60)] == [1, 5, 50]
    assert all(r["wall_seconds"] <= 60 for r in verify.choose(recs, 2, max_seconds=60))
