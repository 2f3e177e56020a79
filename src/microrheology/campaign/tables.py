"""The committed campaign tables: ``friction.csv`` (Fig. 3), ``correlators.csv`` (Fig. 2) and ``runs.csv``
(one row per run: its stationarity), reduced from the cached runs. Their columns and typed rows,
read back, are ``rows`` (``read_table``, ``select`` and the column lists are importable from here
too, as the notebooks and the report read them); the checksums of data/ are ``checksums``.

friction.csv has one row per state point (``point.StatePoint``: phi, eps, zeta0, F, N, pull slope): the
lab friction F/<v> (the paper's definition), the host's mean drift and the friction relative to it
(``drift``).
"""
from __future__ import annotations

import csv
import io
import math
from pathlib import Path
from typing import Callable, Iterable, Sequence

import numpy as np

from microrheology import drift
from microrheology.campaign.point import BARE_FRICTION, PACKING_FRACTION, StatePoint
from microrheology.paths import TABLE_NAMES
from microrheology.campaign.rows import (BASE_COLUMNS, CORRELATOR_COLUMNS, FRICTION_COLUMNS,  # noqa: F401
                                         POINT_STATIONARITY_COLUMNS, RUN_COLUMNS, ROW_TYPES, CorrelatorRow,
                                         FrictionRow, RunRow, read_table, select)
from microrheology.provenance import atomic_write_text
from microrheology.simulator import measurements
from microrheology.simulator.measurements.motion import STATIONARITY_KEYS, friction
from microrheology.simulator.observables import Z_STATIONARY
from microrheology.simulator.stored import stored_value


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


#: from this many runs on, ``combine_velocity``'s error includes the seeds' scatter; below it (two
#: runs) the error is the propagated one alone, so two runs that disagree must fail the point's test
SCATTER_MIN_RUNS = 3
#: two runs disagree if the chi^2 of their velocities about their weighted mean has a p-value below
#: this: the two-sided 3 sigma of a single run's halves test (``Z_STATIONARY``)
SEED_P_MIN = 0.0027


def seed_agreement(velocities: Sequence[float], errors: Sequence[float]) -> tuple[float | None, int, bool | None]:
    """(chi^2 of the runs' velocities about their inverse-variance mean, its degrees of freedom n - 1,
    whether they agree: p >= SEED_P_MIN); (None, 0, None) with fewer than two finite runs."""
    pairs = [(v, e) for v, e in zip(velocities, errors)
             if v is not None and e is not None and math.isfinite(v) and math.isfinite(e) and e > 0]
    if len(pairs) < 2:
        return None, 0, None
    v, e = np.array(pairs).T
    w = 1.0 / e**2
    chi2 = float(np.sum(w * (v - np.sum(w * v) / np.sum(w)) ** 2))
    return chi2, len(pairs) - 1, not _disagree(chi2, len(pairs) - 1)


def _disagree(chi2: float, dof: int) -> bool:
    """The runs' chi^2 about their mean has a p-value below SEED_P_MIN."""
    from scipy import stats

    return bool(stats.chi2.sf(chi2, dof) < SEED_P_MIN)


def runs_disagree(row) -> bool:
    """Whether a friction.csv row failed its point test because its runs disagree (``seed_agreement``
    on fewer than SCATTER_MIN_RUNS runs), rather than by a run's or the combined halves test."""
    chi2, dof = row.get("seed_chi2"), row.get("seed_dof")
    if chi2 is None or not dof or not math.isfinite(chi2) or dof + 1 >= SCATTER_MIN_RUNS:
        return False
    return _disagree(chi2, dof)


def superseded_runs(records: Iterable[dict], superseding: Iterable[str]) -> dict[str, list[str]]:
    """The runs superseded by reruns: at every state point (``StatePoint``) where at least one record
    has its key in ``superseding`` (the reruns: ``plan.superseding_keys``), each other record whose
    equilibration is shorter than the shortest rerun's there. Returned as {superseded key: the keys
    of the reruns at its point}; a point without a cached rerun keeps all its runs."""
    superseding = set(superseding)
    out: dict[str, list[str]] = {}
    for group in _group(records).values():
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
def _group(records: Iterable[dict], key: Callable[[dict], tuple] = StatePoint.of) -> dict[tuple, list[dict]]:
    """The records by ``key(parameters)`` (default: their state point)."""
    groups: dict[tuple, list[dict]] = {}
    for r in records:
        groups.setdefault(key(r["parameters"]), []).append(r)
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
    cached before them) and the point's combined stationarity test (``point_stationarity``; two
    runs must also agree, ``seed_agreement``: their combined error does not carry their scatter):
    ``stationary`` is True where every run passes its own test and the point passes the combined one,
    None where a run has no test."""
    rows = []
    superseded = set(superseded)
    records = [r for r in records if steady_state(r) and r.get("key") not in superseded]
    for point, group in sorted(_group(records).items()):
        s = [g["summary"] for g in group]
        force, n, z0 = point.force, point.particles, point.bare_friction
        v, verr = combine_velocity([x["intruder_velocity"] for x in s],
                                   [x["intruder_velocity_error"] for x in s],
                                   [x["simulated_time"] for x in s])
        fr, frerr = friction(force, v, verr)
        zh, dzh = drift.host_frame_friction(force, v, verr, n, z0)  # relative to the host's drift
        rows.append({
            **point._asdict(), "friction": fr,
            "friction_error": frerr, "intruder_velocity": v, "intruder_velocity_error": verr,
            "temperature": float(np.mean([x["temperature"] for x in s])),
            "driving_temperature": float(np.mean([x["driving_temperature"] for x in s])),
            "simulated_time": float(sum(x["simulated_time"] for x in s)),
            "seeds": " ".join(str(g["seed"]) for g in sorted(group, key=lambda g: g["seed"])),
            "tc_fraction": float(np.mean([x["tc_fraction"] for x in s])),
            "max_overlap": float(max(x["max_overlap"] for x in s)),
            "host_velocity": drift.host_velocity(force, v, n, z0),
            "friction_host_frame": zh, "friction_host_frame_error": dzh,
            **{c.name: c.aggregate(s) for c in measurements.columns()},
        })
        combined, mean_z, passes = point_stationarity([x.get("stationarity_z") for x in s])
        chi2, dof, agree = seed_agreement([x["intruder_velocity"] for x in s],
                                          [x["intruder_velocity_error"] for x in s])
        if len(s) < SCATTER_MIN_RUNS and agree is False:  # the error does not carry the two runs' disagreement
            passes = False
        every_run = rows[-1]["stationary"]
        rows[-1].update(stationarity_combined_z=combined, stationarity_mean_z=mean_z, seed_chi2=chi2, seed_dof=dof,
                        stationary=None if every_run is None else bool(every_run and passes))
    return rows


def run_rows(records: Iterable[dict], superseded: Iterable[str] = ()) -> list[dict]:
    """One row per run (``RUN_COLUMNS``), sorted by state point and seed; records with ``stationarity``.
    ``superseded`` (keys, ``superseded_runs``): those runs are listed with superseded True (they are
    in no friction.csv row), the others False."""
    rows = []
    superseded = set(superseded)
    for r in sorted(records, key=lambda r: (StatePoint.of(r["parameters"]), r["seed"], r["key"])):
        p, s = r["parameters"], r["summary"]
        rows.append({"key": r["key"], **StatePoint.of(p)._asdict(), "seed": r["seed"],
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
    def key(p):
        return p["packing_fraction"], p["restitution"], stored_value(p, "force"), p["particles"]

    for (phi, eps, force, n), group in sorted(_group(records, key).items()):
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



def write_tables(records: list[dict], folder: Path, cache: Path, particles: int,
                 superseding: Iterable[str] = ()) -> list[Path]:
    """friction.csv (every cached run but those ``superseding`` reruns supersede: ``superseded_runs``),
    runs.csv (every cached run, the superseded flagged) and correlators.csv (phi = 0.8, zeta0 = 1,
    N = ``particles``, the friction sweep's N) in ``folder``."""
    friction = complete([r for r in records if stored_value(r["parameters"], "force", 0) > 0], cache)
    old = superseded_runs(friction, superseding)
    out = [atomic_write_text(folder / TABLE_NAMES["friction"],
                             rows_to_csv(friction_rows(friction, old), FRICTION_COLUMNS)),
           atomic_write_text(folder / TABLE_NAMES["runs"], rows_to_csv(run_rows(friction, old), RUN_COLUMNS))]
    corr = [r for r in records if r["parameters"]["packing_fraction"] == PACKING_FRACTION
            and r["parameters"]["bare_friction"] == BARE_FRICTION and r["parameters"]["particles"] == particles
            and steady_state(r) and StatePoint.of(r["parameters"]).is_axial()]
    out.append(atomic_write_text(folder / TABLE_NAMES["correlators"],
                                 rows_to_csv(correlator_rows(corr, cache), CORRELATOR_COLUMNS)))
    return out
