"""The committed campaign tables: ``friction.csv`` (Fig. 3), ``correlators.csv`` (Fig. 2) and ``runs.csv``
(one row per run: its stationarity), reduced from the cached runs, read back, and the checksums of
everything under data/.

friction.csv has one row per state point (``POINT_KEYS``: phi, eps, zeta0, F, N, pull slope): the lab friction F/<v> (the
paper's definition), the host's mean drift and the friction relative to it (``drift``).
"""
from __future__ import annotations

import csv
import dataclasses
import hashlib
import io
import math
from pathlib import Path
from typing import Iterable, Sequence

import numpy as np

from microrheology import drift
from microrheology.campaign.point import BARE_FRICTION, PACKING_FRACTION
from microrheology.paths import TABLE_NAMES
from microrheology.provenance import atomic_write_text, check_writable, committed, read_csv_table
from microrheology.simulator import measurements
from microrheology.simulator.measurements.motion import STATIONARITY_KEYS, friction
from microrheology.simulator.observables import Z_STATIONARY


#: the parameters that name a state point (one row of friction.csv); pull_slope is 0 (along x) in
#: the records made before the tilted pull existed
POINT_KEYS = ("packing_fraction", "restitution", "bare_friction", "pulling_force", "particles", "pull_slope")
POINT_DEFAULTS = {"pull_slope": 0.0}


def point_of(parameters: dict) -> tuple:
    """The state point (``POINT_KEYS``) of a run's parameters."""
    return tuple(parameters.get(k, POINT_DEFAULTS.get(k)) for k in POINT_KEYS)


#: a state point fails the combined stationarity test if |Z| > this, Z = sum z_k / sqrt(n) over its
#: runs' halves z-scores (Stouffer: standard normal for stationary runs, as each z_k is): the same
#: 3 sigma as a single run's test, so n runs drifting together at z ~ 3/sqrt(n) each are caught
POINT_Z_STATIONARY = Z_STATIONARY


def point_stationarity(z_values: Sequence[float]) -> tuple[float | None, float | None, bool | None]:
    """(combined Z = sum z_k / sqrt(n), mean z, |Z| <= POINT_Z_STATIONARY) over the finite run
    z-scores ``z_values`` of one state point; (None, None, None) if none is finite."""
    z = np.asarray([v for v in z_values if v is not None and math.isfinite(v)], float)
    if z.size == 0:
        return None, None, None
    combined = float(z.sum() / math.sqrt(z.size))
    return combined, float(z.mean()), bool(abs(combined) <= POINT_Z_STATIONARY)


def superseded_runs(records: Iterable[dict], superseding: Iterable[str]) -> dict[str, list[str]]:
    """The runs superseded by reruns: at every state point (``POINT_KEYS``) where at least one record
    has its key in ``superseding`` (the reruns: ``plan.superseding_keys``), each other record whose
    equilibration is shorter than the shortest rerun's there. Returned as {superseded key: the keys
    of the reruns at its point}; a point without a cached rerun keeps all its runs."""
    superseding = set(superseding)
    out: dict[str, list[str]] = {}
    for group in _group(records, POINT_KEYS).values():
        new = [r for r in group if r["key"] in superseding]
        if not new:
            continue
        eq = min(r["parameters"]["equilibration"] for r in new)
        names = sorted(r["key"] for r in new)
        out.update({r["key"]: names for r in group
                    if r["key"] not in superseding and r["parameters"]["equilibration"] < eq})
    return out


def steady_state(record: dict) -> bool:
    """A run measured after an equilibration (every run but the switch-on runs of the track sweep,
    which measure from the moment the pull starts and so never enter friction.csv)."""
    return record["parameters"].get("equilibration", math.inf) > 0
#: friction.csv: the state point, the friction combined over its runs and the host's drift (name ->
#: cell type); then the columns the measurements declare (``simulator.measurements``: stationarity,
#: partners, ...). Every column is a float unless listed in _TYPES.
_TYPES = {"particles": int, "seeds": str, "key": str, "seed": int, "stationary": bool, "superseded": bool}
BASE_COLUMNS = ["packing_fraction", "restitution", "bare_friction", "force", "friction", "friction_error",
                "intruder_velocity", "intruder_velocity_error", "temperature", "driving_temperature",
                "particles", "simulated_time", "seeds", "tc_fraction", "max_overlap",
                "host_velocity", "friction_host_frame", "friction_host_frame_error", "pull_slope"]
#: the state point's combined stationarity test (``point_stationarity``; ``stationary`` then means
#: every run passes and so does the point)
POINT_STATIONARITY_COLUMNS = ["stationarity_combined_z", "stationarity_mean_z"]
FRICTION_COLUMNS = BASE_COLUMNS + [c.name for c in measurements.columns()] + POINT_STATIONARITY_COLUMNS
#: one row per cached run (runs.csv): its state point, seed, friction and stationarity
RUN_COLUMNS = ["key", "packing_fraction", "restitution", "bare_friction", "force", "particles", "pull_slope",
               "seed", "equilibration", "simulated_time", "friction", "friction_error", "friction_first_half",
               "friction_second_half", "stationarity_z", "stationary", "velocity_trend_over_run",
               "velocity_trend_z", "intruder_velocity_perpendicular", "intruder_velocity_perpendicular_error",
               "intruder_velocity_error", "temperature",
               "box_side", "wall_seconds", "superseded"]
CORRELATOR_COLUMNS = ["packing_fraction", "restitution", "force", "particles", "qx", "qy", "time",
                      "re_phi_s", "im_phi_s", "seeds"]


class _Row:
    """Read access by name as well (``row["force"]``, ``row.get``), for code written against dict rows."""

    __slots__ = ()

    def __getitem__(self, name: str):
        try:
            return getattr(self, name)
        except AttributeError:
            raise KeyError(name) from None

    def get(self, name: str, default=None):
        return getattr(self, name, default)

    def keys(self) -> list[str]:
        return [f.name for f in dataclasses.fields(self)]


def _row_type(name: str, columns: Sequence[str], types: dict[str, type], doc: str) -> type:
    fields = [(c, types.get(c, _TYPES.get(c, float))) for c in columns]
    return dataclasses.make_dataclass(name, fields, bases=(_Row,), frozen=True, slots=True, namespace={"__doc__": doc})


#: one row of friction.csv, typed (floats, particles int, seeds str, stationary bool or None)
FrictionRow = _row_type("FrictionRow", FRICTION_COLUMNS, {c.name: c.type for c in measurements.columns()},
                        "One state point of friction.csv (``FRICTION_COLUMNS``), read by ``read_table``.")
#: one row of runs.csv
RunRow = _row_type("RunRow", RUN_COLUMNS, {}, "One run of runs.csv (``RUN_COLUMNS``), read by ``read_table``.")
#: one row of correlators.csv (seeds: the number of runs averaged)
CorrelatorRow = _row_type("CorrelatorRow", CORRELATOR_COLUMNS, {"seeds": int},
                          "One lag of one wave vector of correlators.csv, read by ``read_table``.")
ROW_TYPES = (FrictionRow, RunRow, CorrelatorRow)


def _group(records: Iterable[dict], keys: Sequence[str]) -> dict[tuple, list[dict]]:
    groups: dict[tuple, list[dict]] = {}
    for r in records:
        p = r["parameters"]
        groups.setdefault(tuple(p.get(k, POINT_DEFAULTS.get(k)) for k in keys), []).append(r)
    return groups


def complete(records: Iterable[dict], cache_dir: Path | None) -> list[dict]:
    """The records, each summary completed with what the measurements can compute from its stored
    arrays (``Measurement.backfill``) where a run was cached before they recorded it; records as
    they are without a cache to read from."""
    out = []
    for r in records:
        summary = r["summary"]
        missing = [m for m in measurements.REGISTRY if any(k not in summary for k in m.backfill_keys)]
        if missing and cache_dir is not None:
            with np.load(Path(cache_dir) / f"{r['key']}.sim.npz") as d:
                arrays = {k: d[k] for k in d.files}
            extra = {k: v for m in missing for k, v in m.backfill(r, arrays).items()}
            summary = {**extra, **summary}
        out.append(dict(r, summary=summary))
    return out


def combine_velocity(velocities: Sequence[float], errors: Sequence[float],
                     times: Sequence[float] | None = None) -> tuple[float, float]:
    """Mean over independent runs weighted by their simulated ``times`` (equal weights if None):
    the total displacement over the total time. Error = max(propagated batch-means error,
    weighted seed scatter / sqrt(n_eff)), the scatter used from 3 runs on."""
    v = np.asarray(velocities, float)
    e = np.asarray(errors, float)
    w = np.ones_like(v) if times is None else np.asarray(times, float)
    w = w / w.sum()
    mean = float(np.sum(w * v))
    err = float(np.sqrt(np.sum((w * e) ** 2)))
    if v.size >= 3:
        n_eff = 1.0 / np.sum(w**2)
        var = np.sum(w * (v - mean) ** 2) * n_eff / (n_eff - 1.0)  # unbiased for equal weights
        err = max(err, float(math.sqrt(var / n_eff)))
    return mean, err


def friction_rows(records: Iterable[dict], superseded: Iterable[str] = ()) -> list[dict]:
    """One row per state point (phi, eps, zeta0, F, N, pull slope) of the steady-state runs not in
    ``superseded`` (keys, ``superseded_runs``): friction zeta = F/<v> with its error, seeds combined,
    the host's mean drift u with the friction F/(<v> - u) relative to it (``microrheology.drift``),
    the measurements' columns (``simulator.measurements``; ``complete`` first fills them in for runs
    cached before them) and the point's combined stationarity test (``point_stationarity``):
    ``stationary`` is True where every run passes its own test and the point passes the combined one,
    None where a run has no test."""
    rows = []
    superseded = set(superseded)
    records = [r for r in records if steady_state(r) and r.get("key") not in superseded]
    for (phi, eps, z0, force, n, slope), group in sorted(_group(records, POINT_KEYS).items()):
        s = [g["summary"] for g in group]
        v, verr = combine_velocity([x["intruder_velocity"] for x in s],
                                   [x["intruder_velocity_error"] for x in s],
                                   [x["simulated_time"] for x in s])
        fr, frerr = friction(force, v, verr)
        zh, dzh = drift.host_frame_friction(force, v, verr, n, z0)  # relative to the host's drift
        rows.append({
            "packing_fraction": phi, "restitution": eps, "bare_friction": z0, "force": force, "friction": fr,
            "friction_error": frerr, "intruder_velocity": v, "intruder_velocity_error": verr,
            "temperature": float(np.mean([x["temperature"] for x in s])),
            "driving_temperature": float(np.mean([x["driving_temperature"] for x in s])), "particles": n,
            "simulated_time": float(sum(x["simulated_time"] for x in s)),
            "seeds": " ".join(str(g["seed"]) for g in sorted(group, key=lambda g: g["seed"])),
            "tc_fraction": float(np.mean([x["tc_fraction"] for x in s])),
            "max_overlap": float(max(x["max_overlap"] for x in s)),
            "host_velocity": drift.host_velocity(force, v, n, z0),
            "friction_host_frame": zh, "friction_host_frame_error": dzh,
            "pull_slope": slope,
            **{c.name: c.aggregate(s) for c in measurements.columns()},
        })
        combined, mean_z, passes = point_stationarity([x.get("stationarity_z") for x in s])
        every_run = rows[-1]["stationary"]
        rows[-1].update(stationarity_combined_z=combined, stationarity_mean_z=mean_z,
                        stationary=None if every_run is None else bool(every_run and passes))
    return rows


def run_rows(records: Iterable[dict], superseded: Iterable[str] = ()) -> list[dict]:
    """One row per run (``RUN_COLUMNS``), sorted by state point and seed; records with ``stationarity``.
    ``superseded`` (keys, ``superseded_runs``): those runs are listed with superseded True (they are
    in no friction.csv row), the others False."""
    rows = []
    superseded = set(superseded)
    for r in sorted(records, key=lambda r: (point_of(r["parameters"]), r["seed"], r["key"])):
        p, s = r["parameters"], r["summary"]
        phi, eps, z0, force, n, slope = point_of(p)
        rows.append({"key": r["key"], "packing_fraction": phi, "restitution": eps, "bare_friction": z0,
                     "force": force, "particles": n, "pull_slope": slope, "seed": r["seed"],
                     "equilibration": p["equilibration"], "simulated_time": s["simulated_time"],
                     **{k: s.get(k) for k in ("friction", "friction_error", "intruder_velocity_perpendicular",
                                              "intruder_velocity_error", "temperature", "box_side")},
                     **{k: s.get(k) for k in STATIONARITY_KEYS}, "intruder_velocity_perpendicular_error":
                     s.get("intruder_velocity_perpendicular_error"), "wall_seconds": r["wall_seconds"],
                     "superseded": r.get("key") in superseded})
    return rows


def rows_to_csv(rows: Sequence[dict], columns: Sequence[str]) -> str:
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=list(columns), extrasaction="ignore", lineterminator="\n")
    w.writeheader()
    for r in rows:
        w.writerow({k: (f"{v:.10g}" if isinstance(v, float) else v) for k, v in r.items()})
    return buf.getvalue()


def correlator_rows(records: Iterable[dict], cache_dir: Path) -> list[dict]:
    """Intruder self correlator phi_s(q, t), averaged over seeds, one row per (eps, F, q, lag).

    Runs of different length have different lag grids (the longest lag is a fifth of the run):
    per state point only the runs on one grid are averaged, the grid with the most simulated time.
    """
    rows = []
    keys = ("packing_fraction", "restitution", "pulling_force", "particles")
    for (phi, eps, force, n), group in sorted(_group(records, keys).items()):
        grids: dict[tuple, list] = {}
        for g in group:
            with np.load(Path(cache_dir) / f"{g['key']}.sim.npz") as d:
                lags, qv, phis = d["lag_times"], d["q_vectors"], d["phi_s"]
            grids.setdefault(tuple(lags), []).append((g["summary"]["simulated_time"], qv, phis))
        grid, runs = max(grids.items(), key=lambda kv: sum(r[0] for r in kv[1]))
        lags, qv = np.array(grid), runs[0][1]
        phis = sum(r[2] for r in runs) / len(runs)
        for iq, q in enumerate(qv):
            for it, t in enumerate(lags):
                rows.append({"packing_fraction": phi, "restitution": eps, "force": force,
                             "particles": n, "qx": float(q[0]), "qy": float(q[1]), "time": float(t),
                             "re_phi_s": float(phis[it, iq].real), "im_phi_s": float(phis[it, iq].imag),
                             "seeds": len(runs)})
    return rows



def read_table(path) -> list:
    """The typed rows (``FrictionRow``, ``RunRow`` or ``CorrelatorRow``, chosen by the header) of a
    campaign table, read by ``provenance.read_csv_table``: a file that is no text, a CSV with
    another header, a row with too few or too many cells, a cell that is not of its column's type
    is a ValueError in one line naming the file, the line and the column."""
    kinds = {tuple(f.name for f in dataclasses.fields(t)): t for t in ROW_TYPES}

    def pick(header):
        kind = kinds.get(tuple(header))
        return None if kind is None else {f.name: f.type for f in dataclasses.fields(kind)}

    header, rows = read_csv_table(path, pick, "a campaign table (its header matches none of friction.csv, "
                                              "runs.csv, correlators.csv)")
    kind = kinds[tuple(header)]
    return [kind(**row) for row in rows]


def select(rows: Sequence, pull_slope: float | None = 0.0, **match) -> list:
    """The rows whose columns equal ``match`` (floats compared with isclose), sorted by force; only
    the pull along x (pull_slope 0) unless ``pull_slope`` is given (None: any direction)."""
    if pull_slope is not None:
        match["pull_slope"] = pull_slope

    def same(v, want):
        return math.isclose(v, want) if isinstance(v, float) else v == want

    return sorted((r for r in rows if all(same(r.get(k, POINT_DEFAULTS.get(k)), v) for k, v in match.items())),
                  key=lambda r: r["force"])


def write_tables(records: list[dict], folder: Path, cache: Path, particles: int,
                 superseding: Iterable[str] = ()) -> list[Path]:
    """friction.csv (every cached run but those ``superseding`` reruns supersede: ``superseded_runs``),
    runs.csv (every cached run, the superseded flagged) and correlators.csv (phi = 0.8, zeta0 = 1,
    N = ``particles``, the friction sweep's N) in ``folder``."""
    friction = complete([r for r in records if r["parameters"].get("pulling_force", 0) > 0], cache)
    old = superseded_runs(friction, superseding)
    out = [atomic_write_text(folder / TABLE_NAMES["friction"],
                             rows_to_csv(friction_rows(friction, old), FRICTION_COLUMNS)),
           atomic_write_text(folder / TABLE_NAMES["runs"], rows_to_csv(run_rows(friction, old), RUN_COLUMNS))]
    corr = [r for r in records if r["parameters"]["packing_fraction"] == PACKING_FRACTION
            and r["parameters"]["bare_friction"] == BARE_FRICTION and r["parameters"]["particles"] == particles
            and steady_state(r) and "pull_slope" not in r["parameters"]]
    out.append(atomic_write_text(folder / TABLE_NAMES["correlators"],
                                 rows_to_csv(correlator_rows(corr, cache), CORRELATOR_COLUMNS)))
    return out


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
            key = calibration.calibration_key(SimulationParameters(**r["parameters"], seed=r["seed"]))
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


def stale_entries(cache: Path, plan: dict) -> list[Path]:
    """Files in ``cache`` whose content key belongs to no task of ``plan`` (old versions, old plans).
    A file's key is its name up to the first dot, a leading dot aside: the temporary files
    ``.KEY.json.XXXX.tmp`` and claims ``.KEY.claim`` of a planned task in flight are not stale;
    the cache's lock file is no entry."""
    from microrheology.campaign.tasks import LOCK_NAME

    keys = {t.key() for tasks in plan.values() for t in tasks}
    if not cache.is_dir():
        return []
    return sorted(f for f in cache.iterdir() if f.is_file() and f.name != LOCK_NAME
                  and f.name.lstrip(".").split(".")[0] not in keys)
