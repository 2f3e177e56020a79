"""Committed simulation data: checksums, provenance, and agreement with the current simulator."""
import hashlib
import json
import math

import pytest

from microrheology import paths
from microrheology.campaign import plan as campaign_plan, tables
from microrheology.campaign import tasks as campaign
from microrheology.paths import DATA_DIR

DATA = DATA_DIR
SUMS = DATA / "SHA256SUMS"


def _committed_files():
    return sorted(p for p in DATA.rglob("*") if p.is_file() and p.relative_to(DATA).parts[0] != "quick"
                  and p.name != "SHA256SUMS" and not p.name.startswith("."))


def test_checksums_cover_and_match_every_data_file():
    files = _committed_files()
    if not files:
        pytest.skip("no committed data yet")
    assert SUMS.exists(), "data/ has files but no data/SHA256SUMS (python -m microrheology campaign --tables-only)"
    listed = {}
    for line in SUMS.read_text().splitlines():
        digest, name = line.split(None, 1)
        listed[name.strip()] = digest
    names = {p.relative_to(DATA).as_posix() for p in files}
    assert names == set(listed), (f"unlisted: {sorted(names - set(listed))[:5]}, "
                                  f"missing: {sorted(set(listed) - names)[:5]}")
    bad = [n for n in names if hashlib.sha256((DATA / n).read_bytes()).hexdigest() != listed[n]]
    assert not bad, f"checksum mismatch: {bad[:5]}"


def test_every_cached_run_is_complete_with_provenance():
    runs = sorted((DATA / "campaign" / "runs").glob("*.json"))
    records = [p for p in runs if not p.name.endswith(".sim.json")]
    if not records:
        pytest.skip("no campaign runs committed yet")
    for p in records:
        rec = json.loads(p.read_text())
        assert campaign.load_valid(p.parent, rec["key"]) is not None, p.name
        for field in ("parameters", "seed", "package_version", "git", "wall_seconds", "runner_version"):
            assert field in rec, (p.name, field)
        assert rec["summary"]["max_overlap"] < 1e-9


def test_friction_table_matches_the_cached_runs():
    table = DATA / "campaign" / "friction.csv"
    if not table.exists():
        pytest.skip("no friction table committed yet")
    runs = DATA / "campaign" / "runs"
    records = [json.loads(p.read_text()) for p in runs.glob("*.json") if not p.name.endswith(".sim.json")]
    records = tables.complete([r for r in records if r["parameters"]["pulling_force"] > 0], runs)
    old = tables.superseded_runs(records, campaign_plan.superseding_keys(campaign_plan.plan()))
    expected = tables.rows_to_csv(tables.friction_rows(records, old), tables.FRICTION_COLUMNS)
    assert table.read_text() == expected
    assert (DATA / "campaign" / "runs.csv").read_text() == tables.rows_to_csv(tables.run_rows(records, old),
                                                                              tables.RUN_COLUMNS)


def test_resimulating_a_committed_state_point_agrees_within_errors():
    """Re-run one committed point (eps = 0.9, F = 250, N = 1000) at reduced length with a new seed."""
    table = DATA / "campaign" / "friction.csv"
    if not table.exists():
        pytest.skip("no friction table committed yet")
    rows = tables.select(tables.read_table(table), packing_fraction=0.8, restitution=0.9, bare_friction=1.0,
                         force=250.0, particles=1000)
    assert rows, "the committed table lacks the reference point eps=0.9, F=250, N=1000"
    ref = rows[0]
    from microrheology.simulator import SimulationParameters, simulate

    s = simulate(SimulationParameters(packing_fraction=0.8, restitution=0.9, force=250.0, particles=1000,
                                      duration=30.0, equilibration=20.0, seed=9001), show_progress=False).summary
    combined = math.hypot(ref["friction_error"], s["friction_error"])
    assert abs(s["friction"] - ref["friction"]) < 4 * combined, (s["friction"], s["friction_error"], ref)


@pytest.mark.slow
def test_the_cheapest_committed_run_resimulates_with_its_own_seed():
    """A committed record re-simulated with its own parameters and seed (not a new seed): bit-identical
    if the current engine made it, else statistically consistent (campaign --verify)."""
    from microrheology.campaign import verify

    keys = dict.fromkeys(t.key() for ts in campaign_plan.plan().values() for t in ts)
    records = [r for k in keys if (r := campaign.load_valid(paths.FULL_CACHE, k)) is not None]
    cheapest = verify.choose(records, None)[0]
    v = verify.verify_record(cheapest, paths.FULL_CACHE)
    print(v)
    assert v["verdict"] in ("bit-identical", "consistent")
    if v["current_engine"]:
        assert v["verdict"] == "bit-identical"


def test_a_record_of_an_aliased_earlier_engine_is_held_to_bit_identity():
    """The cheapest committed record whose (source-text) fingerprint is an alias in golden.json: the
    current engine counts as its engine and re-simulates it bit for bit (~10 s)."""
    from microrheology.campaign import verify
    from microrheology.simulator import golden

    aliases = golden.committed()["aliases"]
    keys = dict.fromkeys(t.key() for ts in campaign_plan.plan().values() for t in ts)
    records = [r for k in keys if (r := campaign.load_valid(paths.FULL_CACHE, k)) is not None
               and r.get("engine_fingerprint") in aliases]
    assert records, "no committed record of an aliased engine"
    v = verify.verify_record(verify.choose(records, None)[0], paths.FULL_CACHE)
    assert v["current_engine"] and v["verdict"] == "bit-identical", v


def test_every_committed_run_is_a_task_of_the_plan():
    """No content key of a cached run changed: every committed file under data/campaign/runs belongs
    to a task of the plan (a renamed sweep, a new default or a changed key would leave it stale)."""
    assert campaign.stale_entries(paths.FULL_CACHE, campaign_plan.plan()) == []
    names = [s.name for s in campaign_plan.SWEEPS]
    assert tuple(names) == campaign_plan.SWEEP_NAMES and len(set(names)) == len(names)
    assert set(campaign_plan.CORE_SWEEPS) == {"friction", "finite_size", "density", "bare_friction"}


def test_top_up_runs_repeat_the_parameters_of_their_points_committed_runs():
    """A top-up run has the parameters of a committed run of its state point (new seed only), so it
    joins that point's row of friction.csv; its seeds are new."""
    keys = dict.fromkeys(t.key() for ts in campaign_plan.plan().values() for t in ts)
    records = [r for k in keys if (r := campaign.load_valid(paths.FULL_CACHE, k)) is not None]
    for task in campaign_plan.plan()["top_up"]:  # the other runs of its point (once committed, it is one)
        same = [r for r in records if r["parameters"] == task.parameters and r["key"] != task.key()]
        assert same, f"no committed run with the parameters of top-up {task.parameters}"
        assert task.seed not in {r["seed"] for r in same}


def test_every_committed_record_reads_back_to_its_parameters_and_its_key():
    """The records on disk were written before the force was named ``force`` in the API: read back
    (``SimulationParameters.from_dict``), their parameters write out as stored (``to_dict``) and give
    the record's content key; so do the checkpoint keys, which hash the same ``to_dict``."""
    runs = DATA / "campaign" / "runs"
    records = [json.loads(p.read_text()) for p in runs.glob("*.json") if not p.name.endswith(".sim.json")]
    records = [r for r in records if r["runner"] == "simulate"]
    if not records:
        pytest.skip("no campaign runs committed yet")
    from microrheology.simulator import SimulationParameters

    for r in records:
        stored = SimulationParameters.from_dict(r["parameters"], seed=r["seed"]).to_dict()
        assert stored.pop("seed") == r["seed"] and stored == r["parameters"], r["key"]
        assert campaign.Task("simulate", stored, r["seed"]).key(r["runner_version"]) == r["key"]
