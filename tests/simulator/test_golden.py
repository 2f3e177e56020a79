"""The golden runs: short fixed-seed runs whose outputs pin what the engine computes (``simulator.golden``).

Any change to what the simulator computes (a collision rule, a flight, the kicks, the RNG, the
event order, a round-off) moves a digest and fails this test. That is the moment to decide: write
the new digests in the same commit (and bump ``SIMULATOR_VERSION`` if the results change beyond
round-off, which re-keys the campaign cache; README, "Version policy"):

    PYTHONPATH=src .venv/bin/python tests/simulator/test_golden.py --write

A change that is not meant to (a refactor, a speed-up, a new observable, a comment) must leave them alone.
"""
from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from microrheology.simulator import SIMULATOR_VERSION, golden
from microrheology.simulator.packing import INSERTION_PACKING
from microrheology.simulator.parameters import SimulationParameters
from microrheology.simulator.stored import to_stored
from microrheology.simulator.fingerprint import engine_fingerprint, golden_digests
from microrheology.simulator.run import run_to_end


@pytest.fixture(scope="module")
def digests():
    return golden_digests()


def test_golden_runs_are_unchanged(digests):
    data = golden.committed()
    assert data["simulator_version"] == SIMULATOR_VERSION, (
        f"SIMULATOR_VERSION is {SIMULATOR_VERSION!r} but the golden digests are of version "
        f"{data['simulator_version']!r}: rewrite them with --write in the same commit as the bump")
    assert {k: tuple(v["parameters"].items()) for k, v in data["runs"].items()} == {
        k: tuple(to_stored(kw).items()) for k, (kw, _) in golden.GOLDEN_RUNS.items()}, \
        "the golden runs' parameters changed: rewrite golden.json"
    moved = {k: data["runs"][k]["numbers"] for k in digests if digests[k] != data["runs"][k]["sha256"]}
    assert not moved, (f"the engine's outputs changed in the golden runs {sorted(moved)} (committed numbers "
                       f"{moved}): rewrite golden.json (and bump SIMULATOR_VERSION if the results change), "
                       "or undo the change")


def test_resumed_run_gives_the_uninterrupted_digest(digests):
    assert digests["pulled_inelastic_resumed"] == digests["pulled_inelastic"]


def test_fingerprint_is_the_hash_of_the_golden_outputs(digests):
    assert engine_fingerprint() == golden.fingerprint_of(digests) == golden.committed_fingerprint()
    changed = dict(digests, elastic_free="0" * 64)
    assert golden.fingerprint_of(changed) != golden.fingerprint_of(digests)
    with pytest.raises(ValueError, match="missing"):
        golden.fingerprint_of({k: v for k, v in digests.items() if k != "dense_host"})


def test_golden_runs_cover_the_branches():
    """The runs take the branches the docstring promises (counters of the run itself)."""
    seen = {}
    for name, (kw, _) in golden.GOLDEN_RUNS.items():
        s, _ = run_to_end(SimulationParameters(**kw))
        seen[name] = s
    assert any(s["tc_collisions"] > 0 for s in seen.values())
    assert any(s["floor_collisions"] > 0 for s in seen.values())
    assert seen["collapse_tc"]["tc_fraction"] > 0.1
    assert seen["elastic_free"]["kicks"] == 0 and seen["elastic_free"]["energy_dissipated"] == 0.0
    assert seen["pulled_backwards"]["intruder_velocity"] < 0 < seen["pulled_inelastic"]["intruder_velocity"]
    assert seen["dilute_pulled"]["neighbour_rebuilds"] > seen["dilute_pulled"]["collisions"]
    grown = [n for n, (kw, _) in golden.GOLDEN_RUNS.items() if kw["packing_fraction"] > INSERTION_PACKING]
    assert all(seen[n]["growth_time"] > 0 for n in grown) and seen["dilute_pulled"]["growth_time"] == 0


def test_aliases_name_earlier_engines_with_todays_outputs():
    data = golden.committed()
    today = {k: v["sha256"] for k, v in data["runs"].items()}
    for fp, alias in data.get("aliases", {}).items():
        assert alias["runs"] == {k: today[k] for k in alias["runs"]}, f"alias {fp} has other golden outputs"
        assert golden.canonical_fingerprint(fp) == golden.fingerprint_of(today)
    assert golden.canonical_fingerprint("not-an-alias") == "not-an-alias"
    assert golden.canonical_fingerprint(None) is None


@pytest.mark.slow
def test_comment_only_edit_keeps_the_fingerprint(tmp_path):
    """A copy of the package with a comment added to the event loop (so every kernel recompiles, in
    a fresh cache) computes the same fingerprint."""
    src = Path(golden.__file__).resolve().parents[2]
    shutil.copytree(src, tmp_path / "src", ignore=shutil.ignore_patterns("__pycache__"))
    events = tmp_path / "src" / "microrheology" / "simulator" / "events.py"
    events.write_text("# a comment that changes the source text, not what it computes\n" + events.read_text())
    env = dict(os.environ, PYTHONPATH=str(tmp_path / "src"), MICRORHEOLOGY_NUMBA_CACHE=str(tmp_path / "numba"))
    code = "from microrheology.simulator.fingerprint import engine_fingerprint as f; print(f())"
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    assert out.stdout.strip().splitlines()[-1] == engine_fingerprint()


if __name__ == "__main__":
    if sys.argv[1:] != ["--write"]:
        sys.exit("usage: test_golden.py --write   (after a change that moves the golden outputs)")
    old = golden.committed() if golden.GOLDEN_FILE.exists() else {}
    runs = {}
    for name, (kw, resume) in golden.GOLDEN_RUNS.items():
        s, a = run_to_end(SimulationParameters(**kw), resume)
        runs[name] = {"parameters": to_stored(kw), "resume_after_chunks": resume, "sha256": golden.digest(s, a),
                      "numbers": {k: s[k] for k in golden.DYNAMICAL}}
    today = {k: v["sha256"] for k, v in runs.items()}
    # an alias stays only while its engine's outputs are today's (else its records are verified statistically)
    aliases = {fp: a for fp, a in old.get("aliases", {}).items()
               if all(today.get(k) == d for k, d in a["runs"].items())}
    if old:  # the previous engine is an alias if a new golden run is all that changed
        before = {k: v["sha256"] for k, v in old["runs"].items()}
        if all(today.get(k) == d for k, d in before.items()) and set(before) != set(today):
            aliases[golden.hash_digests(before)] = {
                "commit": "the golden runs before " + ", ".join(sorted(set(today) - set(before))), "runs": before}
    data = {"simulator_version": SIMULATOR_VERSION, "runs": runs, "aliases": aliases}
    golden.GOLDEN_FILE.write_text(json.dumps(data, indent=2, allow_nan=True) + "\n")
    print(f"wrote {golden.GOLDEN_FILE}: fingerprint {golden.fingerprint_of({k: v['sha256'] for k, v in runs.items()})}")
