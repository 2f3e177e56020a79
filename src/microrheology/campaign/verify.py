"""Re-simulating cached runs with their own parameters and seed: is the committed campaign what the
code makes?

A record made by the current engine (same golden fingerprint, ``simulator.golden``: its own, or an
earlier engine's listed as an alias because its golden runs gave today's outputs) must come out
bit-identical: every array of its ``.sim.npz`` and every dynamical number of its summary (a newer
engine may add arrays and summary keys: new observables). A record made by
another engine (older code, or from before fingerprints were recorded) is compared statistically:
the z-score of the friction, (zeta_new - zeta_old) / sqrt(err_new^2 + err_old^2), is consistent
within |z| <= 3 (of the intruder velocity where the friction F/<v> is undefined: ``compare``).
Verdicts: ``bit-identical``, ``consistent``, ``inconsistent``, and
``differs`` (current engine, not bit-identical: a bug, or a change that needed a version bump).

Replacement (``replace=True``, ``campaign --verify --replace``): a record that the current code
cannot reproduce bit for bit (made by an older engine, or from a tree with uncommitted changes) is
replaced, under the same content key, by the re-simulated one, made by the current engine from a
clean tree. The new record says what it replaced in ``"replaces"``: the old JSON file's SHA-256,
its git commit and dirty flag, engine, friction and error, and the verdict and z of the
comparison. The array file is written first, the JSON last (both atomically), so a kill between
the two leaves an entry that fails its hash check and is redone, never a mixed one.

Verdicts are kept in a ``verification.csv`` (one row per key, the latest wins,
``write_verification``): beside the cache for ``--replace`` (data/campaign/verification.csv,
from which the report's provenance audit counts records by engine, tree and verdict), in
build/audit/ for an audit (``campaign.workflow.audit_log``).
"""
from __future__ import annotations

import csv
import hashlib
import io
import json
import math
import random
import tempfile
from pathlib import Path

import numpy as np

from microrheology.campaign.tables import rows_to_csv
from microrheology.campaign.tasks import Task, content_hash, run_task
from microrheology.provenance import atomic_write_bytes, atomic_write_json, atomic_write_text, to_json
from microrheology.simulator.golden import DYNAMICAL, canonical_fingerprint
from microrheology.simulator.fingerprint import engine_fingerprint

#: columns of verification.csv, one row per verified key
VERIFICATION_COLUMNS = ("key", "engine", "dirty", "verdict", "z", "compared", "wall_seconds", "replaced",
                        "verified_at_commit")


def _z(old: dict, new: dict, value: str, error: str) -> float:
    x0, e0, x1, e1 = old.get(value), old.get(error), new.get(value), new.get(error)
    if not all(isinstance(x, (int, float)) and math.isfinite(x) for x in (x0, e0, x1, e1)) or e0 + e1 <= 0:
        return math.nan
    return (x1 - x0) / math.hypot(e0, e1)


def compare(old_summary: dict, new_summary: dict) -> tuple[float, str]:
    """(z, quantity): the z-score of the friction, or, where the friction F/<v> is undefined in
    either run (a small force whose mean velocity came out <= 0), of the intruder velocity."""
    for value in ("friction", "intruder_velocity"):
        z = _z(old_summary, new_summary, value, value + "_error")
        if math.isfinite(z):
            return z, value
    return math.nan, "none"


#: largest |z| at which a re-simulation by another engine is consistent with its record
Z_CONSISTENT = 3.0


def statistical_verdict(z: float) -> str:
    """``consistent`` if |z| <= Z_CONSISTENT, else ``inconsistent`` (also for an undefined z)."""
    return "consistent" if math.isfinite(z) and abs(z) <= Z_CONSISTENT else "inconsistent"


def dirty_flag(git: dict | None) -> bool | None:
    """What a record's ``git`` entry says of src/: True (uncommitted changes), False (clean) or
    None (not recorded, or outside git)."""
    return (git or {}).get("dirty")


def reproducible(record: dict) -> bool:
    """Whether a record says it was made from a clean tree (dirty records cannot be rebuilt)."""
    return dirty_flag(record.get("git")) is False


def choose(records: list[dict], sample: int | None, seed: int = 0, dirty_only: bool = False,
           max_seconds: float | None = None) -> list[dict]:
    """All records (or only those made from a dirty tree, or those that took at most
    ``max_seconds`` to make), or ``sample`` of them drawn at random (reproducibly), cheapest first."""
    if dirty_only:
        records = [r for r in records if dirty_flag(r.get("git")) is True]
    if max_seconds is not None:
        records = [r for r in records if r["wall_seconds"] <= max_seconds]
    if sample is not None:
        if sample < 1:
            raise ValueError(f"sample must be >= 1, got {sample}")
        records = random.Random(seed).sample(records, min(sample, len(records)))
    return sorted(records, key=lambda r: r["wall_seconds"])


def _same_arrays(old: Path, new: Path) -> bool:
    """Every array of the old file is in the new one, bit for bit (a newer engine may add arrays:
    new observables)."""
    with np.load(old) as x, np.load(new) as y:
        return set(x.files) <= set(y.files) and all(
            x[k].shape == y[k].shape and x[k].dtype == y[k].dtype and x[k].tobytes() == y[k].tobytes()
            for k in x.files)


def verify_record(record: dict, cache_dir: Path, replace: bool = False) -> dict:
    """Re-simulate one cached record in a temporary folder and compare (see the module docstring);
    with ``replace``, install the new record in place of one that is not bit-identical."""
    cache_dir = Path(cache_dir)
    task = Task(record["runner"], record["parameters"], record["seed"])
    if task.key() != record["key"]:
        raise ValueError(f"record {record['key']} does not match the key of its own parameters "
                         f"({task.key()}): made at another runner version, cannot be verified")
    with tempfile.TemporaryDirectory(prefix="verify_") as tmp:
        new = run_task(task, tmp)
        same = _same_arrays(cache_dir / f"{record['key']}.sim.npz", Path(tmp) / f"{new['key']}.sim.npz")
        new_files = {name: (Path(tmp) / name).read_bytes() for name in new.get("file_sha256", {})}
    old_s, new_s = record["summary"], new["summary"]
    same = same and all(old_s.get(k) == new_s.get(k) for k in DYNAMICAL)
    z, compared = compare(old_s, new_s)
    current = canonical_fingerprint(record.get("engine_fingerprint")) == engine_fingerprint()
    verdict = "bit-identical" if same else "differs" if current else statistical_verdict(z)
    result = {"key": record["key"], "engine": record.get("engine_fingerprint") or "unrecorded",
              "current_engine": current, "dirty": dirty_flag(record.get("git")),
              "wall_seconds": new["wall_seconds"], "z": z, "verdict": verdict, "compared": compared, "replaced": False,
              "verified_at_commit": (new.get("git") or {}).get("commit")}
    if replace and verdict != "bit-identical":
        _install(record, new, new_files, cache_dir, result)
        result["replaced"] = True
    return result


def _install(old: dict, new: dict, files: dict[str, bytes], cache_dir: Path, result: dict) -> None:
    if not reproducible(new):
        raise ValueError("replace: the re-simulation was made from a tree with uncommitted changes in "
                         "src/ (or outside git); commit first, a replacement must be reproducible")
    old_json = cache_dir / f"{old['key']}.json"
    record = {k: v for k, v in new.items() if k not in ("cached", "content_sha256")}
    record["replaces"] = {
        "json_sha256": hashlib.sha256(old_json.read_bytes()).hexdigest(),
        "git": old.get("git"), "engine_fingerprint": old.get("engine_fingerprint"),
        **{k: old["summary"].get(k) for k in ("friction", "friction_error", "intruder_velocity",
                                               "intruder_velocity_error")},
        "compared": result["compared"], "verdict": result["verdict"], "z": result["z"],
    }
    record = json.loads(to_json(record))  # JSON-normalised (NaN -> None) as run_task does, then hashed
    record["content_sha256"] = content_hash(record)
    for name, data in files.items():  # arrays first: the old JSON no longer matches them -> redone if killed
        atomic_write_bytes(cache_dir / name, data)
    atomic_write_json(old_json, record)


def read_verification(path: Path) -> dict[str, dict]:
    """key -> the latest verification row (``verification.csv``), {} if there is none."""
    path = Path(path)
    if not path.exists():
        return {}
    return {row["key"]: row for row in csv.DictReader(io.StringIO(path.read_text()))}


def write_verification(path: Path, results: list[dict]) -> Path:
    """Merge verdicts into ``verification.csv`` (one row per key, the newest wins), atomically."""
    rows = read_verification(path)
    for r in results:
        row = {c: r.get(c) for c in VERIFICATION_COLUMNS}
        row["z"] = "" if r.get("z") is None or not math.isfinite(r["z"]) else f"{r['z']:.3f}"
        row["wall_seconds"] = f"{r['wall_seconds']:.1f}"
        rows[r["key"]] = {k: "" if v is None else str(v) for k, v in row.items()}
    return atomic_write_text(path, rows_to_csv([rows[k] for k in sorted(rows)], VERIFICATION_COLUMNS))


def audit(records: list[dict]) -> list[dict]:
    """Records counted by engine fingerprint and clean / dirty tree: the provenance audit."""
    groups: dict[tuple, int] = {}
    for r in records:
        k = (r.get("engine_fingerprint") or "unrecorded", dirty_flag(r.get("git")))
        groups[k] = groups.get(k, 0) + 1
    return [{"engine": e, "dirty": d, "records": n} for (e, d), n in sorted(groups.items(), key=str)]
