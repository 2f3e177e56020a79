"""The golden trajectory: a short fixed-seed run whose dynamics are pinned by a committed hash.

Any change to what the simulator computes (a collision rule, a flight, the kicks, the RNG, the
event order) changes the hash and fails this test. That is the moment to decide: a change that
is meant to change the results bumps ``SIMULATOR_VERSION`` (simulator/version.py, which re-keys
the campaign cache) and rewrites the golden hash in the same commit:

    PYTHONPATH=src .venv/bin/python tests/simulator/test_golden.py --write

A change that is not meant to (a refactor, a speed-up, a new observable) must leave it alone.
Only dynamical quantities enter the hash, so new observables do not move it.
"""
from __future__ import annotations

import hashlib
import json
import sys
from pathlib import Path

import numpy as np

from microrheology.simulator import SIMULATOR_VERSION, SimulationParameters, simulate

GOLDEN = Path(__file__).with_name("golden.json")
#: driven, inelastic, pulled (parabolic flights, quartic times, floor), TC model, growth: every part
PARAMETERS = dict(packing_fraction=0.7, restitution=0.5, bare_friction=1.0, driving_temperature=1.0,
                  pulling_force=200.0, particles=64, duration=4.0, equilibration=1.0, seed=20261215)
ARRAYS = ("final_positions", "final_velocities", "block_intruder_vx", "block_collisions", "phi_s")
SUMMARY = ("collisions", "events", "kicks", "tc_collisions", "floor_collisions", "intruder_velocity",
           "temperature")


def trajectory_hash() -> tuple[str, dict]:
    result = simulate(SimulationParameters(**PARAMETERS), show_progress=False)
    h = hashlib.sha256()
    for name in ARRAYS:
        a = np.ascontiguousarray(result.arrays[name])
        h.update(name.encode() + str(a.dtype).encode() + str(a.shape).encode() + a.tobytes())
    numbers = {k: result.summary[k] for k in SUMMARY}
    h.update(json.dumps({k: float(v).hex() for k, v in numbers.items()}, sort_keys=True).encode())
    return h.hexdigest(), numbers


def test_golden_trajectory_is_unchanged():
    golden = json.loads(GOLDEN.read_text())
    digest, numbers = trajectory_hash()
    assert golden["parameters"] == PARAMETERS, "the golden run's parameters changed: rewrite golden.json"
    assert golden["simulator_version"] == SIMULATOR_VERSION, (
        f"SIMULATOR_VERSION is {SIMULATOR_VERSION!r} but the golden hash is of version "
        f"{golden['simulator_version']!r}: rewrite it with --write in the same commit as the bump")
    assert digest == golden["sha256"], (
        f"the dynamics changed (golden {golden['numbers']}, now {numbers}): bump SIMULATOR_VERSION and "
        "rewrite the golden hash together (see the module docstring), or undo the change")


if __name__ == "__main__":
    if sys.argv[1:] != ["--write"]:
        sys.exit("usage: test_golden.py --write   (after bumping SIMULATOR_VERSION)")
    digest, numbers = trajectory_hash()
    GOLDEN.write_text(json.dumps({"simulator_version": SIMULATOR_VERSION, "parameters": PARAMETERS,
                                  "sha256": digest, "numbers": numbers}, indent=2) + "\n")
    print(f"wrote {GOLDEN}: {digest}")
