"""data/SHA256SUMS and the one check of the campaign tables' inputs (the cached runs and the
calibrations) against what was committed: git HEAD, or data/SHA256SUMS without git
(``provenance.committed``). A changed, missing or (with git) new input is refused before any table
is written, unless accepted explicitly; a record replaced by ``verify --replace`` is vouched for by
its own content hash and the digest of the file it replaced.
"""
from __future__ import annotations

import hashlib
from pathlib import Path
from typing import Iterable

from microrheology.provenance import atomic_write_text, check_writable, committed


def _committed_files(data_dir: Path) -> list[Path]:
    """Every committed data file under ``data_dir``: not the quick cache, checkpoints of runs in
    progress, hidden files and folders (temporary files, locks, a .git) or SHA256SUMS itself."""
    out = []
    for f in sorted(data_dir.rglob("*")):
        rel = f.relative_to(data_dir)
        if (not f.is_file() or rel.parts[0] == "quick" or f.name == "SHA256SUMS"
                or any(part.startswith(".") for part in rel.parts)
                or f.name.endswith(".checkpoint.npz") or f.name.endswith(".tmp")):
            continue
        out.append(f)
    return out


def _replacement(record_path: Path, listed_digest: str | None) -> dict | None:
    """The record at ``record_path`` if it is an intact replacement (``verify --replace``) of the
    file whose committed SHA-256 is ``listed_digest``, else None."""
    from microrheology.campaign.tasks import check_record

    record, _ = check_record(record_path.parent, record_path.name[:-len(".json")])
    if (record is None or listed_digest is None
            or (record.get("replaces") or {}).get("json_sha256") != listed_digest):
        return None
    return record


def _is_input(rel: str) -> bool:
    """Cached runs and calibrations are the tables' inputs; friction.csv and the other tables are
    outputs (rewritten)."""
    return rel != "SHA256SUMS" and not (rel.split("/")[0] == "campaign" and "/runs/" not in f"/{rel}")


def _record_key(rel: str) -> str | None:
    """The content key of a cache record's path (``campaign/runs/KEY.json``), None for any other file."""
    parts = rel.split("/")
    if len(parts) == 3 and parts[:2] == ["campaign", "runs"] and parts[2].endswith(".json") \
            and not parts[2].endswith(".sim.json"):
        return parts[2][:-len(".json")]
    return None


def changed_inputs(data_dir: Path, replacements: bool = False) -> list[str]:
    """Cached runs and calibrations (the inputs of the tables) whose content differs from what
    was committed (``committed``: git HEAD, or data/SHA256SUMS without git): hand-edited or
    corrupted. New files are not changes (``new_inputs``; deleted ones: ``missing_inputs``); the
    tables themselves are outputs and are rewritten.

    With ``replacements`` (``campaign --verify --replace`` only), a record replaced by its
    re-simulation is not a change either: the new record names the SHA-256 of the file it replaced
    (``replaces.json_sha256``, which must be the committed one), is intact (its content hash and
    array hashes hold), and vouches for its array files. Elsewhere such a record is a change like
    any other: its content hash can be recomputed by anyone who edits it."""
    state = committed(data_dir)
    changed = []
    for f in _committed_files(data_dir):
        rel = f.relative_to(data_dir).as_posix()
        if _is_input(rel) and state.matches(rel, f.read_bytes()) is False:
            changed.append(rel)
    if not replacements:
        return changed
    vouched: set[str] = set()
    for rel in changed:
        if _record_key(rel) and (rec := _replacement(data_dir / rel, state.committed_sha256(rel))) is not None:
            folder = rel.rsplit("/", 1)[0]
            vouched |= {rel} | {f"{folder}/{name}" for name in rec.get("file_sha256", {})}
    return [rel for rel in changed if rel not in vouched]


def missing_inputs(data_dir: Path, keys: Iterable[str] | None = None) -> list[str]:
    """Committed inputs (``committed``) that are gone: every committed calibration, and the
    files of the cached runs whose content key is in ``keys`` (the plan's; a run of no planned
    state point may be pruned). Deleting a record must not silently drop its seed from the tables."""
    keys = set(keys or ())
    out = []
    for rel in sorted(committed(data_dir).listed()):
        if not _is_input(rel) or (data_dir / rel).is_file():
            continue
        if rel.startswith("campaign/") and rel.rsplit("/", 1)[-1].split(".")[0] not in keys:
            continue
        out.append(rel)
    return out


def made_now(records: Iterable[dict]) -> set[str]:
    """The inputs (paths relative to data/) that the fresh runs ``records`` of this campaign made:
    their records and the calibrations of their hosts ("auto" driving temperature). Only records
    that this process just ran (``cached`` false) by the current engine count, which the caller
    ensures (``workflow.run``)."""
    from microrheology.simulator import SimulationParameters, calibration

    out = set()
    for r in records:
        out.add(f"campaign/runs/{r['key']}.json")
        if r["parameters"].get("driving_temperature") == "auto":
            key = calibration.calibration_key(SimulationParameters.from_dict(r["parameters"], seed=r["seed"]))
            out.add(f"calibration/{calibration.file_name(key)}")
    return out


def new_inputs(data_dir: Path, keys: Iterable[str] | None = None, fresh: Iterable[str] = ()) -> list[str]:
    """With git: the records of planned runs (content key in ``keys``) and the calibrations that
    are not at HEAD, less those ``fresh`` names (made by this campaign now: ``made_now``). A record
    not committed is taken into the tables only when this campaign just made it, or with
    --accept-changed (the runs of an earlier campaign process that the lead has not yet committed,
    or a forged one: git cannot tell them apart). Without git: none (the check is off)."""
    state = committed(data_dir)
    if not state.git:
        return []
    keys, fresh, listed = set(keys or ()), set(fresh), state.listed()
    out = []
    for f in _committed_files(data_dir):
        rel = f.relative_to(data_dir).as_posix()
        if rel in listed or rel in fresh or not _is_input(rel):
            continue
        if _record_key(rel) in keys or rel.startswith("calibration/"):
            out.append(rel)
    return out


def require_unchanged(data_dir: Path, keys: Iterable[str] | None = None, accept_changed: bool = False,
                      replacements: bool = False, fresh: Iterable[str] = ()) -> list[str]:
    """The one check of the tables' inputs against what was committed (``committed``: git HEAD,
    or data/SHA256SUMS without git): raises ValueError naming the first changed
    (``changed_inputs``), missing (``missing_inputs``) or, with git, new (``new_inputs``: not at
    HEAD and not made by this campaign, ``fresh``) one, unless ``accept_changed``; returns them
    (what ``accept_changed`` accepts)."""
    state = committed(data_dir)
    found = ([(r, "changed") for r in changed_inputs(data_dir, replacements)]
             + [(r, "is missing") for r in missing_inputs(data_dir, keys)]
             + [(r, "is new") for r in new_inputs(data_dir, keys, fresh)])
    if found and not accept_changed:
        (first, what), more = found[0], len(found) - 1
        if what == "is new":
            since = "since git HEAD (not committed, and not made by this campaign)"
        else:
            since = "since git HEAD" if state.git else f"since {data_dir / 'SHA256SUMS'} was written"
        raise ValueError(f"{data_dir / first}{f' (and {more} more)' if more else ''} {what} {since}; restore it "
                         "(git checkout), commit it, or accept the change explicitly (campaign --accept-changed)")
    return [r for r, _ in found]


def write_checksums(data_dir: Path, accept_changed: bool = False, keys: Iterable[str] | None = None,
                    replacements: bool = False, fresh: Iterable[str] = ()) -> Path:
    """``data/SHA256SUMS`` over every committed data file. Refuses (``require_unchanged``) to bless
    an input that changed, went missing or (with git) is new and not made by this campaign,
    unless ``accept_changed``."""
    require_unchanged(data_dir, keys, accept_changed, replacements, fresh)
    target = check_writable(Path(data_dir) / "SHA256SUMS", "data/SHA256SUMS")
    lines = [f"{hashlib.sha256(f.read_bytes()).hexdigest()}  {f.relative_to(data_dir).as_posix()}"
             for f in _committed_files(data_dir)]
    return atomic_write_text(target, "\n".join(lines) + "\n")
