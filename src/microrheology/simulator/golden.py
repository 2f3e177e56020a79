"""The engine is known by what it computes: the golden runs and the engine fingerprint.

``GOLDEN_RUNS`` are short fixed-seed runs that together take every branch of the engine: elastic and
inelastic collisions, the TC rule, the resting-contact floor, dense and dilute hosts (rare and
frequent neighbour-list rebuilds), with and without bare friction, driving and the pull (along x,
-x and a tilted direction), the packing growth, spatial renumbering, and a run interrupted by a
checkpoint and resumed. A golden run added for a new branch changes the fingerprint; the previous
one is then an alias (its runs' digests are unchanged), written by ``test_golden.py --write``. The
*digest* of a run is the SHA-256 of its dynamical outputs (``GOLDEN_ARRAYS``, ``DYNAMICAL``); new
observables add arrays and summary keys but do not enter it.

The *engine fingerprint* is the hash of all the digests (``fingerprint_of``), computed by running
them (``fingerprint.engine_fingerprint``, once per source tree: cached beside the compiled kernels). So an
edit that keeps every golden output (a comment, a refactor, an unused import, a new observable)
keeps the fingerprint, and one that moves any output changes it. ``golden.json`` beside this file
holds today's digests (``tests/simulator/test_golden.py`` checks them) and the *aliases*:
fingerprints recorded by earlier engines (the hash of the source text, before this module) whose
golden runs gave today's digests (``tools/golden_aliases.py`` re-ran them at their commits), so
their records are still verified bit for bit (``canonical_fingerprint``).

Policy: a change that moves a golden output rewrites golden.json in the same commit
(``python tests/simulator/test_golden.py --write``); if it changes what a state point produces
beyond round-off (a rule, a flight, the RNG stream), it also bumps ``SIMULATOR_VERSION``, which
re-keys the campaign cache.
"""
from __future__ import annotations

import hashlib
import json
import math
from pathlib import Path
from typing import Any

import numpy as np

GOLDEN_FILE = Path(__file__).with_name("golden.json")

#: name -> (SimulationParameters keywords, chunks after which the run is checkpointed and resumed or None);
#: golden.json holds the keywords under their stored names (``stored.to_stored``)
GOLDEN_RUNS: dict[str, tuple[dict, int | None]] = {
    # driven, inelastic, pulled (parabolic flights, quartic times, floor), TC, growth
    "pulled_inelastic": (dict(packing_fraction=0.7, restitution=0.5, bare_friction=1.0, driving_temperature=1.0,
                              force=200.0, particles=64, duration=4.0, equilibration=1.0,
                              seed=20261215), None),
    # the same run, checkpointed after 30 chunks (in growth) and resumed: must give the same digest
    "pulled_inelastic_resumed": (dict(packing_fraction=0.7, restitution=0.5, bare_friction=1.0,
                                      driving_temperature=1.0, force=200.0, particles=64, duration=4.0,
                                      equilibration=1.0, seed=20261215), 30),
    # elastic hard disks, no friction, no driving, no pull (straight flights only)
    "elastic_free": (dict(packing_fraction=0.6, restitution=1.0, bare_friction=0.0, force=0.0,
                          particles=64, duration=3.0, equilibration=0.5, seed=11), None),
    # dilute gas pulled hard: long flights, frequent neighbour-list rebuilds, wide skin
    "dilute_pulled": (dict(packing_fraction=0.05, restitution=0.9, bare_friction=1.0, driving_temperature=1.0,
                           force=1000.0, particles=100, duration=6.0, equilibration=0.5, seed=12), None),
    # dense driven host without an intruder
    "dense_host": (dict(packing_fraction=0.8, restitution=0.9, bare_friction=1.0, driving_temperature=1.3,
                        intruder=False, particles=100, duration=2.0, equilibration=0.5, seed=13), None),
    # strongly inelastic, dense, pulled: long-lasting contacts, the TC rule on a quarter of the collisions
    "collapse_tc": (dict(packing_fraction=0.8, restitution=0.1, bare_friction=1.0, driving_temperature=2.0,
                         force=50.0, particles=100, duration=2.0, equilibration=0.5, seed=14), None),
    # pulled along a tilted direction (golden slope): AY != 0, 2D relative accelerations in the quartic
    "pulled_tilted": (dict(packing_fraction=0.7, restitution=0.5, bare_friction=1.0, driving_temperature=1.0,
                           force=200.0, particles=64, duration=3.0, equilibration=0.5, seed=16,
                           pull_slope=0.6180339887498949), None),
    # pulled against -x, no bare friction (no kicks): the sign of the pull, a free-flying host
    "pulled_backwards": (dict(packing_fraction=0.5, restitution=0.8, bare_friction=0.0, force=-300.0,
                              particles=64, duration=2.0, equilibration=0.3, seed=15), None),
}

#: the arrays of a run that its digest covers (the dynamics and the paper's observables)
GOLDEN_ARRAYS = ("final_positions", "final_velocities", "block_intruder_vx", "block_intruder_vy",
                 "block_collisions", "block_host_temperature", "phi_s", "msd_dx2", "psi6_samples")
#: summary entries of the dynamics: the golden digest and ``campaign --verify`` compare them exactly
DYNAMICAL = ("collisions", "events", "kicks", "tc_collisions", "floor_collisions", "intruder_velocity",
             "intruder_velocity_error", "temperature", "friction", "friction_error")


def _number(v: Any) -> str:
    if isinstance(v, (int, np.integer)) and not isinstance(v, bool):
        return str(int(v))
    v = float(v)
    return v.hex() if math.isfinite(v) else repr(v)


def digest(summary: dict, arrays: dict) -> str:
    """SHA-256 of a run's ``GOLDEN_ARRAYS`` (dtype, shape, bytes) and ``DYNAMICAL`` numbers (exact)."""
    h = hashlib.sha256()
    for name in GOLDEN_ARRAYS:
        a = np.ascontiguousarray(arrays[name])
        h.update(name.encode() + str(a.dtype).encode() + str(a.shape).encode() + a.tobytes())
    h.update(json.dumps({k: _number(summary[k]) for k in DYNAMICAL}, sort_keys=True).encode())
    return h.hexdigest()


def hash_digests(digests: dict[str, str]) -> str:
    """16 hex digits of the SHA-256 of a set of golden digests (name -> digest)."""
    return hashlib.sha256(json.dumps(digests, sort_keys=True).encode()).hexdigest()[:16]


def fingerprint_of(digests: dict[str, str]) -> str:
    """The engine fingerprint of a full set of golden digests (one for every ``GOLDEN_RUNS`` entry)."""
    missing = sorted(set(GOLDEN_RUNS) - set(digests))
    if missing:
        raise ValueError(f"digests: the golden runs {missing} are missing")
    return hash_digests({k: digests[k] for k in GOLDEN_RUNS})


def committed() -> dict:
    """golden.json: {"simulator_version", "runs": {name: {"sha256", "numbers"}}, "aliases": {...}}."""
    return json.loads(GOLDEN_FILE.read_text())


def committed_fingerprint() -> str:
    """The fingerprint of the digests in golden.json (today's engine, if test_golden passes)."""
    return fingerprint_of({k: v["sha256"] for k, v in committed()["runs"].items()})


def canonical_fingerprint(recorded: str | None) -> str | None:
    """The golden fingerprint of the engine a record names: itself, or, for a fingerprint of an
    earlier engine listed in golden.json's aliases (its golden runs gave the digests listed there,
    all equal to today's), today's committed fingerprint. None stays None (not recorded)."""
    if recorded is None:
        return None
    data = committed()
    alias = data.get("aliases", {}).get(recorded)
    if alias is not None:
        today = {k: v["sha256"] for k, v in data["runs"].items()}
        if all(today.get(k) == d for k, d in alias["runs"].items()) and set(alias["runs"]) <= set(today):
            return fingerprint_of(today)
    return recorded
