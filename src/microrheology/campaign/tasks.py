"""Sweeps of state points over a ``concurrent.futures.Executor``, cached by content key.

A *task* is one state point: a runner name, its keyword parameters and a seed. Its content key is
the SHA-256 of (runner, parameters, seed, runner version), so a changed parameter, seed or
simulator version is a new cache entry, and an unchanged one is skipped. Each task writes
``<cache>/<key>.json`` (summary + provenance, always last and atomically) and optional array files
named in it, with their SHA-256. A cache entry is *valid* only if the JSON parses, names the same
key, says ``"complete": true`` and every listed file exists with the recorded hash; anything else
(a killed run, a truncated file, a hand-edited one) is redone.

Runners are looked up by name in ``RUNNERS`` ("module:function" strings, imported on the worker),
so tasks pickle as plain data and the same sweep runs on a local process pool or a Dask cluster
(``executors.executor_for(scheduler_address)``, the ``Client.get_executor()`` interface).

A runner is ``f(parameters: dict, seed: int, out_stem: pathlib.Path) -> dict``: it writes whatever
array files it wants as ``out_stem.<suffix>`` (atomically) and returns a JSON-ready summary with a
``"files"`` list of the file names it wrote.
"""
from __future__ import annotations

import contextlib
import fcntl
import hashlib
import importlib
import json
import numbers
import os
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterable

from microrheology import paths
from microrheology.provenance import (RecordError, atomic_write_json, content_hash, provenance,
                                      read_record, to_json)

#: runner name -> ("module:function", "module:VERSION_CONSTANT"[, "module:fingerprint function"]);
#: the version is part of every key, the fingerprint of the code (if given) is recorded in every record
RUNNERS: dict[str, tuple[str, ...]] = {
    "simulate": ("microrheology.campaign.tasks:simulate_point",
                 "microrheology.simulator.version:SIMULATOR_VERSION",
                 "microrheology.simulator.fingerprint:engine_fingerprint"),
}


def _resolve(path: str):
    module_name, attr = path.split(":")
    return getattr(importlib.import_module(module_name), attr)


def runner_version(name: str) -> str:
    """Version of a runner's code (e.g. ``simulator.SIMULATOR_VERSION``): bump it when results change."""
    _check_runner(name)
    return str(_resolve(RUNNERS[name][1]))


def engine_fingerprint(name: str) -> str | None:
    """The fingerprint of a runner's code, if its RUNNERS entry names a fingerprint function."""
    entry = RUNNERS[name]
    return str(_resolve(entry[2])()) if len(entry) > 2 else None


def _check_runner(name: str) -> None:
    if name not in RUNNERS:
        raise ValueError(f"runner must be one of {sorted(RUNNERS)}, got {name!r}")


def _canonical(obj: Any) -> str:
    return json.dumps(obj, sort_keys=True, separators=(",", ":"), allow_nan=False)


@dataclass(frozen=True)
class Task:
    """One state point: ``runner`` name, keyword ``parameters`` (JSON-ready) and ``seed``."""

    runner: str
    parameters: dict = field(hash=False)
    seed: int = 0

    def __post_init__(self):
        """Checked when made, each bad field named: a NaN, an infinity or a value JSON cannot hold
        (a set, an object) has no content key, and a seed is an integer in [0, 2**64)."""
        if not isinstance(self.runner, str):
            raise ValueError(f"Task runner must be a string naming one of {sorted(RUNNERS)}, got {self.runner!r}")
        if not isinstance(self.parameters, dict):
            raise ValueError(f"Task parameters must be a dict of name -> value, got {type(self.parameters).__name__}")
        for name, value in self.parameters.items():
            if not isinstance(name, str):
                raise ValueError(f"Task parameter names must be strings, got {name!r}")
            try:
                _canonical(value)
            except (TypeError, ValueError):
                raise ValueError(f"Task parameter {name!r} must be a finite JSON value (number, string, bool, "
                                 f"None, or a list or dict of them), got {value!r}") from None
        if (isinstance(self.seed, bool) or not isinstance(self.seed, numbers.Integral)
                or not 0 <= int(self.seed) < 2**64):
            raise ValueError(f"Task seed must be an integer in [0, 2**64), got {self.seed!r}")

    def key(self, version: str | None = None) -> str:
        version = runner_version(self.runner) if version is None else version
        payload = {"runner": self.runner, "parameters": self.parameters, "seed": int(self.seed),
                   "version": version}
        return hashlib.sha256(_canonical(payload).encode()).hexdigest()[:20]


def _sha256(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for chunk in iter(lambda: fh.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


#: the fields every cache record has, with their JSON types (``check_record``; what the tables,
#: the status and the verification read of a record)
RECORD_FIELDS = {"key": str, "complete": bool, "runner": str, "runner_version": str, "parameters": dict,
                 "seed": int, "summary": dict, "wall_seconds": float, "file_sha256": dict}


def check_record(cache_dir: Path, key: str) -> tuple[dict | None, str | None]:
    """(record, None) if the cache entry of ``key`` is complete and intact, else (None, why).

    Intact: a JSON object with ``RECORD_FIELDS`` (``provenance.read_record``), named ``key``,
    complete, whose runner, parameters, seed and runner version give that key (a record whose
    parameters were edited, or that belongs to another task, is refused), whose array files match
    their recorded hashes and, for records that carry one, that matches its ``content_sha256``
    (records made before that existed are covered by the committed checksums, see
    ``checksums.changed_inputs``)."""
    path = Path(cache_dir) / f"{key}.json"
    if not path.exists():
        return None, "missing"
    try:
        record = read_record(path, RECORD_FIELDS)
    except RecordError as exc:
        return None, exc.problem
    if record["key"] != key or record["complete"] is not True:
        return None, "incomplete or another key"
    try:
        own = Task(record["runner"], record["parameters"], record["seed"]).key(record["runner_version"])
    except ValueError as exc:
        return None, f"not a task ({exc})"
    if own != key:
        return None, "its runner, parameters, seed and version do not give its key (edited?)"
    if "content_sha256" in record and record["content_sha256"] != content_hash(record):
        return None, "content does not match its content_sha256 (edited after it was written)"
    for name, digest in record["file_sha256"].items():
        if not plain_name(name):
            return None, f"array name {name!r} is not a plain file name inside the cache folder"
        f = Path(cache_dir) / name
        if not f.is_file() or _sha256(f) != digest:
            return None, f"{name} missing or does not match its recorded SHA-256"
    return record, None


def plain_name(name) -> bool:
    """A record's array file name must name a file in its own cache folder: no folder part, no
    '..', not absolute, not hidden (a record naming ``../../x`` or ``/etc/hostname`` made
    ``check_record`` read and hash a file outside the cache)."""
    return (isinstance(name, str) and name not in ("", ".", "..") and not name.startswith(".")
            and "/" not in name and "\\" not in name and "\0" not in name and Path(name).name == name)


#: the cache's lock file: every campaign holds it shared, ``campaign --prune`` exclusively
LOCK_NAME = ".campaign.lock"


@contextlib.contextmanager
def cache_lock(cache_dir: Path, exclusive: bool = False, purpose: str = "campaign"):
    """Hold the cache's lock (``LOCK_NAME``, an fcntl lock: released when the process ends, also
    by kill -9). Campaigns share it (two campaigns on one cache split the work through the task
    claims of ``run_task``); ``exclusive`` (``--prune``) refuses while any campaign holds it."""
    cache_dir = paths.writable_dir(cache_dir, None, "campaign cache")
    fd = os.open(cache_dir / LOCK_NAME, os.O_CREAT | os.O_RDWR, 0o666)
    try:
        try:
            fcntl.flock(fd, (fcntl.LOCK_EX if exclusive else fcntl.LOCK_SH) | fcntl.LOCK_NB)
        except BlockingIOError:
            other = "a campaign (run, --tables-only or --verify)" if exclusive else "campaign --prune"
            raise ValueError(f"{purpose}: {other} is using {cache_dir} (it holds {cache_dir / LOCK_NAME}); "
                             "wait until it ends") from None
        yield
    finally:
        os.close(fd)


@contextlib.contextmanager
def claim(cache_dir: Path, key: str):
    """Claim task ``key`` in ``cache_dir`` (an fcntl lock on ``.KEY.claim``): a second process
    that claims it waits until the first is done, then finds its record. The claim file is
    removed on release (a process still waiting on it then holds an unlinked file and re-checks
    the cache, which is all it needs)."""
    path = Path(cache_dir) / f".{key}.claim"
    fd = os.open(path, os.O_CREAT | os.O_RDWR, 0o666)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX)
        yield
    finally:
        try:
            os.unlink(path)
        except FileNotFoundError:
            pass
        os.close(fd)


def load_valid(cache_dir: Path, key: str) -> dict | None:
    """The cached record of ``key`` if it is complete and intact (``check_record``), else None."""
    return check_record(cache_dir, key)[0]


def cached_records(tasks: Iterable[Task], cache_dir: Path) -> list[dict]:
    """The valid cached records (``load_valid``) of ``tasks``, in task order, each content key once
    (two sweeps may plan the same run)."""
    keys = dict.fromkeys(t.key() for t in tasks)
    return [r for k in keys if (r := load_valid(cache_dir, k)) is not None]


def run_task(task: Task, cache_dir: str | os.PathLike) -> dict:
    """Run one task unless a valid cache entry exists; return its record (with ``"cached"``)."""
    cache_dir = Path(cache_dir)
    version = runner_version(task.runner)
    key = task.key(version)
    cached = load_valid(cache_dir, key)
    if cached is not None:
        return dict(cached, cached=True)
    paths.writable_dir(cache_dir, None, "campaign cache")
    with claim(cache_dir, key):  # the same task in flight in another campaign: wait for it
        cached = load_valid(cache_dir, key)
        if cached is not None:
            return dict(cached, cached=True)
        return _run_claimed(task, cache_dir, key, version)


def _run_claimed(task: Task, cache_dir: Path, key: str, version: str) -> dict:
    func = _resolve(RUNNERS[task.runner][0])
    t0 = time.perf_counter()
    summary = func(dict(task.parameters), int(task.seed), cache_dir / key)
    wall = time.perf_counter() - t0
    files = list(summary.pop("files", []))
    record = provenance(task.parameters, runner=task.runner, runner_version=version, seed=task.seed,
                        key=key, wall_seconds=wall, summary=summary,
                        file_sha256={n: _sha256(cache_dir / n) for n in files}, complete=True,
                        engine_fingerprint=engine_fingerprint(task.runner))
    # JSON-normalised (NaN -> None, numpy -> Python), as a later read sees it, then hashed
    record = json.loads(to_json(record))
    record["content_sha256"] = content_hash(record)
    atomic_write_json(cache_dir / f"{key}.json", record)
    return dict(record, cached=False)


def simulate_point(parameters: dict, seed: int, out_stem: Path) -> dict:
    """Runner ``"simulate"``: one event-driven simulation, written as ``<stem>.sim.npz/.sim.json``."""
    from microrheology.simulator import SimulationParameters, simulate

    from microrheology import paths

    stem = Path(str(out_stem) + ".sim")
    # a calibration the full campaign needs is committed with it; any other run's goes to the user's cache
    committed = Path(out_stem).parent.resolve() == paths.FULL_CACHE.resolve()
    result = simulate(SimulationParameters.from_dict(parameters, seed=seed), out=stem, show_progress=False,
                      calibrate_into=paths.calibration_dir() if committed else None)
    summary = {k: v for k, v in result.summary.items() if k != "provenance"}
    summary["files"] = [stem.name + ".npz", stem.name + ".json"]
    return summary


def stale_entries(cache: Path, plan: dict) -> list[Path]:
    """Files in ``cache`` whose content key belongs to no task of ``plan`` (old versions, old plans).
    A file's key is its name up to the first dot, a leading dot aside: the temporary files
    ``.KEY.json.XXXX.tmp`` and claims ``.KEY.claim`` of a planned task in flight are not stale;
    the cache's lock file is no entry."""
    keys = {t.key() for tasks in plan.values() for t in tasks}
    if not cache.is_dir():
        return []
    return sorted(f for f in cache.iterdir() if f.is_file() and f.name != LOCK_NAME
                  and f.name.lstrip(".").split(".")[0] not in keys)
