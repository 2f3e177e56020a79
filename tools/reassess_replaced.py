"""Re-assess replaced campaign records whose comparison had no z (issue 15).

The first ``campaign --verify --dirty --replace`` (at ecd2ee9) compared only the friction; where a
small-force run's new mean velocity came out <= 0 the friction F/<v> is None, so z was NaN and the
verdict "inconsistent". ``verify.compare`` now falls back to the intruder velocity. This script
finds each such record's predecessor in the git history (the blob whose SHA-256 the record names
in ``replaces.json_sha256``), recomputes z and the verdict with ``verify.compare``, writes them
into ``replaces`` (with the old velocity, and a note), re-hashes the record, and updates
``verification.csv``. The records' dynamics and arrays are untouched. Afterwards the tables and
SHA256SUMS need ``campaign --tables-only --accept-changed`` (the corrected records differ from
their listed digests; the flag says so).

    .venv/bin/python tools/reassess_replaced.py [--dry-run]
"""
from __future__ import annotations

import argparse
import hashlib
import json
import math
import subprocess
import sys

from microrheology import paths
from microrheology.campaign import tasks, verify
from microrheology.provenance import atomic_write_json

ROOT = paths.REPO_ROOT


def _git(*args: str) -> bytes:
    return subprocess.run(["git", *args], cwd=ROOT, capture_output=True, check=True).stdout


def predecessor(rel: str, digest: str) -> dict:
    """The version of ``rel`` in the git history whose SHA-256 is ``digest``."""
    for commit in _git("log", "--all", "--format=%H", "--", rel).decode().split():
        try:
            blob = _git("show", f"{commit}:{rel}")
        except subprocess.CalledProcessError:
            continue
        if hashlib.sha256(blob).hexdigest() == digest:
            return json.loads(blob)
    raise LookupError(f"{rel}: no version with SHA-256 {digest} in the git history")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--dry-run", action="store_true", help="print what would change, write nothing")
    args = parser.parse_args()
    cache = paths.FULL_CACHE
    log = cache.parent / "verification.csv"
    rows = verify.read_verification(log)
    fixed = []
    for path in sorted(cache.glob("*.json")):
        if path.name.endswith(".sim.json"):
            continue
        rec = json.loads(path.read_text())
        old_info = rec.get("replaces")
        if old_info is None or old_info.get("z") is not None:
            continue
        rel = path.relative_to(ROOT).as_posix()
        old = predecessor(rel, old_info["json_sha256"])
        z, compared = verify.compare(old["summary"], rec["summary"])
        verdict = verify.statistical_verdict(z)
        print(f"{rec['key']}: was {old_info['verdict']} (z {old_info.get('z')}), now {verdict} "
              f"(z = {z:+.2f} of the {compared})")
        old_info.update({k: old["summary"].get(k) for k in ("intruder_velocity", "intruder_velocity_error")})
        old_info.update(compared=compared, z=z if math.isfinite(z) else None, verdict=verdict,
                        reassessed="tools/reassess_replaced.py: the first comparison had no z "
                                   "(friction undefined); compared again from the predecessor in git")
        rec.pop("content_sha256", None)
        rec["content_sha256"] = tasks.content_hash(rec)
        if rec["key"] in rows:
            rows[rec["key"]].update(verdict=verdict, z=f"{z:.3f}" if math.isfinite(z) else "",
                                    compared=compared)
        fixed.append((path, rec))
    if args.dry_run or not fixed:
        print(f"{len(fixed)} record(s) {'would be ' if args.dry_run else ''}re-assessed")
        return 0
    for path, rec in fixed:
        atomic_write_json(path, rec)
        assert tasks.load_valid(cache, rec["key"]) is not None
    verify.write_verification(log, [dict(r, z=float(r["z"]) if r.get("z") else math.nan,
                                         wall_seconds=float(r["wall_seconds"])) for r in rows.values()])
    print(f"{len(fixed)} record(s) re-assessed; now: python -m microrheology campaign --tables-only --accept-changed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
