"""Re-simulating cached runs with their own parameters and seed: is the committed campaign what the
code makes?

A record made by the current engine (same ``engine_fingerprint``) must come out bit-identical:
every array of its ``.sim.npz`` and every dynamical number of its summary. A record made by
another engine (older code, or from before fingerprints were recorded) is compared statistically:
the z-score of the friction, (zeta_new - zeta_old) / sqrt(err_new^2 + err_old^2), is consistent
within |z| <= 3. Verdicts: ``bit-identical``, ``consistent``, ``inconsistent``, and
``differs`` (current engine, not bit-identical: a bug, or a change that needed a version bump).
"""
from __future__ import annotations

import math
import random
import tempfile
from pathlib import Path

import numpy as np

from microrheology.campaign.tasks import Task, run_task
from microrheology.simulator.version import engine_fingerprint

#: summary entries compared for bit-identity (the dynamics; wall times and new observables aside)
DYNAMICAL = ("collisions", "events", "kicks", "tc_collisions", "floor_collisions", "intruder_velocity",
             "intruder_velocity_error", "temperature", "friction", "friction_error")


def choose(records: list[dict], sample: int | None, seed: int = 0) -> list[dict]:
    """All records, or ``sample`` of them drawn at random (reproducibly), cheapest first."""
    if sample is not None:
        if sample < 1:
            raise ValueError(f"sample must be >= 1, got {sample}")
        records = random.Random(seed).sample(records, min(sample, len(records)))
    return sorted(records, key=lambda r: r["wall_seconds"])


def _same_arrays(a: Path, b: Path) -> bool:
    with np.load(a) as x, np.load(b) as y:
        return sorted(x.files) == sorted(y.files) and all(
            x[k].shape == y[k].shape and x[k].dtype == y[k].dtype and x[k].tobytes() == y[k].tobytes()
            for k in x.files)


def verify_record(record: dict, cache_dir: Path) -> dict:
    """Re-simulate one cached record in a temporary folder and compare (see the module docstring)."""
    task = Task(record["runner"], record["parameters"], record["seed"])
    with tempfile.TemporaryDirectory(prefix="verify_") as tmp:
        new = run_task(task, tmp)
        same = _same_arrays(Path(cache_dir) / f"{record['key']}.sim.npz", Path(tmp) / f"{new['key']}.sim.npz")
    old_s, new_s = record["summary"], new["summary"]
    same = same and all(old_s.get(k) == new_s.get(k) for k in DYNAMICAL)
    z0, e0, z1, e1 = (old_s.get("friction"), old_s.get("friction_error"), new_s.get("friction"),
                      new_s.get("friction_error"))
    finite = all(x is not None and math.isfinite(x) for x in (z0, e0, z1, e1)) and (e0 > 0 or e1 > 0)
    z = (z1 - z0) / math.hypot(e0, e1) if finite else math.nan
    current = record.get("engine_fingerprint") == engine_fingerprint()
    if same:
        verdict = "bit-identical"
    elif current:
        verdict = "differs"
    elif finite and abs(z) <= 3.0:
        verdict = "consistent"
    else:
        verdict = "inconsistent"
    return {"key": record["key"], "engine": record.get("engine_fingerprint") or "unrecorded",
            "current_engine": current, "dirty": (record.get("git") or {}).get("dirty"),
            "wall_seconds": new["wall_seconds"], "z": z, "verdict": verdict}


def audit(records: list[dict]) -> list[dict]:
    """Records counted by engine fingerprint and clean / dirty tree: the provenance audit."""
    groups: dict[tuple, int] = {}
    for r in records:
        k = (r.get("engine_fingerprint") or "unrecorded", (r.get("git") or {}).get("dirty"))
        groups[k] = groups.get(k, 0) + 1
    return [{"engine": e, "dirty": d, "records": n} for (e, d), n in sorted(groups.items(), key=str)]
