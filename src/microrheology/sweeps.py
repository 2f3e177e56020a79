"""The simulation campaign behind Figs. 2 and 3: named sweeps of state points and their tables.

Sweeps (each a list of ``campaign.Task``):

* ``friction``   phi = 0.8, eps in {0.9, 0.7, 0.1}, zeta0 = 1, T = 1 at F = 0 ("auto" driving),
                 forces 0.5 ... 5000 (13 values incl. 1 and 250), two seeds each (Fig. 3); eps = 0.1
                 2x shorter runs (about ten times the collisions per time unit of eps = 0.9);
                 the runs at F = 1 and 250 also give the intruder correlators (Fig. 2).
* ``finite_size`` eps = 0.9, F = 250 and 5000 at N and 4 N (the wake of a fast intruder in a
                 periodic box).
* ``density``    eps = 0.9 at phi = 0.5, 0.2, 0.05 and large forces (sqrt(F) law vs density,
                 kinetic theory and Boltzmann drag).
* ``bare_friction`` eps = 0.9, phi = 0.8, zeta0 = 0.5 and 2 at large forces (independence of zeta0).
* ``small_force`` extra long runs at 2 <= F <= 50 (eps = 0.9, 0.7, 0.1), merged into the friction rows,
                 for 5 percent error bars there (``SMALL_FORCE_EXTRA``; full campaign only).
* ``small_box``  N = 250 instead of 1000 at F = 5 (all eps): the N dependence of the small-force
                 friction (``SMALL_BOX_RUNS``; full campaign only).

``plan(quick=False)`` returns the sweeps; ``quick=True`` is a reduced version (smaller N, shorter
runs, fewer forces) that runs in minutes and goes into a separate cache folder.
``friction_table(records)`` and ``correlator_table(records, ...)`` reduce cached runs to the
committed CSV tables. Units: R_s = m_s = 1, T = 1 at F = 0, time in R_s sqrt(m_s/T).
"""
from __future__ import annotations

import csv
import io
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Iterable, Sequence

import numpy as np

from microrheology import drift
from microrheology.campaign import Task

DATA_DIR = Path(__file__).resolve().parents[2] / "data"
FULL_CACHE = DATA_DIR / "campaign" / "runs"
QUICK_CACHE = DATA_DIR / "quick" / "runs"

SWEEP_NAMES = ("friction", "finite_size", "density", "bare_friction", "small_force", "small_box")
#: the campaign proper (Figs. 2, 3, the claims); ``small_force`` (5 percent error bars at small F)
#: and ``small_box`` are extensions. ``make data SWEEPS="..."`` runs a selection.
CORE_SWEEPS = ("friction", "finite_size", "density", "bare_friction")
RESTITUTIONS = (0.9, 0.7, 0.1)
FORCES = (0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0, 250.0, 500.0, 1000.0, 2000.0, 5000.0)
CORRELATOR_FORCES = (1.0, 250.0)


@dataclass(frozen=True)
class SweepSettings:
    particles: int
    duration: float  # measured simulated time per run (forces >= SLOW_FORCE)
    slow_duration: float  # measured simulated time per run for forces < SLOW_FORCE (small v, large errors)
    equilibration: float
    seeds: tuple[int, ...]
    forces: tuple[float, ...]
    restitutions: tuple[float, ...] = RESTITUTIONS
    density_forces: tuple[float, ...] = (250.0, 1000.0, 5000.0)
    densities: tuple[float, ...] = (0.5, 0.2, 0.05)
    bare_frictions: tuple[float, ...] = (0.5, 2.0)
    large_forces: tuple[float, ...] = (1000.0, 5000.0)
    finite_size_forces: tuple[float, ...] = (250.0, 5000.0)


SLOW_FORCE = 10.0
#: Small-force extension (full campaign only): extra runs of SMALL_FORCE_RUN time units, seeds
#: 101, 102, ..., merged with the friction sweep's runs (time-weighted). The intruder's mean-velocity
#: error behaves as sqrt(2 D / T), so a relative friction error e after T time units needs
#: T (e / 0.05)^2 for 5 percent; the counts are that, times 1.25 (the error estimates are noisy),
#: from the errors measured after the second campaign (eps 0.9: F 5 9.1 %, 10 9.1 %; eps 0.7: F 5
#: 7.5 %, 10 12.6 %, 20 5.7 %; eps 0.1: F 5 24.8 %, 10 22.5 %, 20 13.7 %, 50 5.8 %), cheapest
#: first; then +3 (eps 0.7, F 5: 5.1 %) and +2 (eps 0.1, F 5: 5.7 %) after the third; then (fourth)
#: +6 at eps 0.1, F 20 (12.1 % after 4.2e3 time units) and 30 at eps 0.1, F 2. The F = 2 count is not
#: from its own error (31 % after 600 time units, itself uncertain by ~50 %) but from the diffusion
#: measured at F = 5, sigma_v^2 T = 0.133, with zeta(2) ~ zeta(5) = 96: T = 1.2e5 time units;
#: +4 after 26 of them (5.4 % at 1.05e5 time units).
#: Estimated the same way, F = 2 at eps 0.9 and 0.7 needs 6.8e5 and 3.9e5 time units (~5 CPU h
#: each here) and F = 1 needs 2.7e6, 1.5e6 and 4.8e5 (eps 0.9, 0.7, 0.1). Fifth campaign: the
#: 6.8e5 at eps 0.9, F = 2 (170 runs, the count already includes the 1.25; 5.0e5 would have done).
#: Sixth: eps 0.7, F = 2, from sigma_v^2 T = 0.113 at F = 5 and zeta ~ 185 there: 3.9e5 time units,
#: times 1.1: 106 runs (it reached 4.5 % after 44; sigma_v^2 T = 0.048 there, 0.43 of the F = 5 value).
#: Seventh: eps 0.7, F = 1, from sigma_v^2 T = 0.048 at F = 2 (the nearest force; linear response,
#: zeta(1) ~ zeta(2) = 172): 5.7e5 time units, times 1.25: 177 runs.
#: Eighth: eps 0.9, F = 1, in stages: from sigma_v^2 T = 0.0092 at F = 2 and zeta(1) ~ zeta(2) = 730,
#: 5 percent needs 2.0e6 time units (~14 CPU h here); the first stage is half of that, 250 runs
#: (~7 percent expected, less if sigma_v^2 T falls again from F = 2 to 1 as it did at eps 0.7),
#: to be re-sized from its own error. (eps 0.7, F = 1 came out at 4.6 % after its 177 runs, with
#: sigma_v^2 T = 0.045 against 0.048 at F = 2: flat below F = 2, so expect the full 2.0e6 here.)
SMALL_FORCE_RUN = 4000.0
SMALL_FORCE_EXTRA = {(0.7, 20.0): 2, (0.1, 50.0): 1, (0.1, 20.0): 7, (0.1, 10.0): 2,
                     (0.7, 5.0): 18, (0.7, 10.0): 17, (0.1, 5.0): 7, (0.9, 10.0): 25, (0.9, 5.0): 39,
                     (0.9, 20.0): 2, (0.9, 50.0): 1, (0.1, 2.0): 34,
                     (0.9, 2.0): 170, (0.7, 2.0): 106, (0.7, 1.0): 177,
                     (0.9, 1.0): 250}
#: Small-box check (full campaign only): N = SMALL_BOX_PARTICLES at F = SMALL_BOX_FORCE, runs of
#: SMALL_FORCE_RUN time units, seeds 201, 202, ..., against the N = 1000 friction there. Planned as a
#: cheaper route to F <= 2 (a quarter of the host, a quarter of the cost); the first ten runs
#: (eps 0.9: zeta 235 vs 664) showed instead how strongly the small-force friction depends on N:
#: momentum balance makes the whole host drift along F with mean velocity (F/zeta0 - v)/N_host
#: (report, finite-size section). Counts: enough for ~3 percent per eps at N = 250.
SMALL_BOX_PARTICLES = 250
SMALL_BOX_FORCE = 5.0
SMALL_BOX_RUNS = {0.9: 10, 0.7: 8, 0.1: 4}
STRONGLY_INELASTIC = (0.1,)  # restitutions run STRONGLY_INELASTIC_SHORTEN x shorter
STRONGLY_INELASTIC_SHORTEN = 2.0
FULL = SweepSettings(particles=1000, duration=200.0, slow_duration=600.0, equilibration=50.0,
                     seeds=(1, 2), forces=FORCES)
QUICK = SweepSettings(particles=256, duration=20.0, slow_duration=20.0, equilibration=10.0, seeds=(1,),
                      forces=(1.0, 250.0, 5000.0), restitutions=(0.9,), density_forces=(1000.0,),
                      densities=(0.2,), bare_frictions=(2.0,), large_forces=(1000.0,),
                      finite_size_forces=(250.0,))


def _task(phi, eps, force, n, duration, equilibration, seed, bare_friction=1.0) -> Task:
    """A simulation task with *every* simulator parameter spelled out (defaults included), so a
    later change of a default cannot silently reuse runs made with the old one."""
    from microrheology.simulation import SimulationParameters

    p = SimulationParameters(packing_fraction=float(phi), restitution=float(eps),
                             bare_friction=float(bare_friction), driving_temperature="auto",
                             pulling_force=float(force), particles=int(n), duration=float(duration),
                             equilibration=float(equilibration))
    params = p.to_dict()
    params.pop("seed")
    return Task("simulate", params, int(seed))


def plan(quick: bool = False) -> dict[str, list[Task]]:
    """The named sweeps of the campaign (``quick``: the reduced version)."""
    s = QUICK if quick else FULL

    def dur(force):
        return s.slow_duration if force < SLOW_FORCE else s.duration

    friction = [_task(0.8, eps, f, s.particles, dur(f), s.equilibration, seed)
                for eps in s.restitutions if eps not in STRONGLY_INELASTIC
                for f in s.forces for seed in s.seeds]
    # eps = 0.1: long-lasting contacts make a time unit about ten times more expensive in
    # collisions than at eps = 0.9 (TC fraction 0.24 ... 0.57; report): shorter runs
    friction += [_task(0.8, eps, f, s.particles, dur(f) / STRONGLY_INELASTIC_SHORTEN,
                       s.equilibration / STRONGLY_INELASTIC_SHORTEN, seed)
                 for eps in s.restitutions if eps in STRONGLY_INELASTIC for f in s.forces for seed in s.seeds]
    # 4x the particles for a quarter of the time: the same cost per run
    finite_size = [_task(0.8, 0.9, f, 4 * s.particles, s.duration / 4, s.equilibration, seed)
                   for f in s.finite_size_forces for seed in s.seeds]
    density = [_task(phi, 0.9, f, s.particles, s.duration, s.equilibration, seed)
               for phi in s.densities for f in s.density_forces for seed in s.seeds]
    bare_friction = [_task(0.8, 0.9, f, s.particles, s.duration, s.equilibration, seed, z0)
                     for z0 in s.bare_frictions for f in s.large_forces for seed in s.seeds]
    small_force = [] if quick else [
        _task(0.8, eps, f, s.particles, SMALL_FORCE_RUN, s.equilibration, 100 + k)
        for (eps, f), count in SMALL_FORCE_EXTRA.items() for k in range(1, count + 1)]
    small_box = [] if quick else [
        _task(0.8, eps, SMALL_BOX_FORCE, SMALL_BOX_PARTICLES, SMALL_FORCE_RUN, s.equilibration, 200 + k)
        for eps, count in SMALL_BOX_RUNS.items() for k in range(1, count + 1)]
    sweeps = {"friction": friction, "finite_size": finite_size, "density": density,
              "bare_friction": bare_friction, "small_force": small_force, "small_box": small_box}
    assert tuple(sweeps) == SWEEP_NAMES
    return sweeps


POINT_KEYS = ("packing_fraction", "restitution", "bare_friction", "pulling_force", "particles")


def plan_status(plan: dict[str, list[Task]], records: Iterable[dict]) -> list[dict]:
    """How far the campaign ``plan`` is, per sweep and state point (phi, eps, zeta0, F, N).

    ``records`` are cached run records (``campaign.load_valid``; any with a ``key``). Each row:
    ``sweep``, the state point's parameters, ``planned`` and ``cached`` runs, ``cpu_hours`` spent
    (the runs' wall seconds) and ``cpu_hours_left``, an estimate: a missing run costs its length
    (duration + equilibration, time units) times the wall seconds per time unit of the cached runs
    of the same sweep and restitution, else of the whole sweep, else nan (nothing to go by).
    Rows in plan order."""
    by_key = {r["key"]: r for r in records}

    def length(p):
        return p["duration"] + p["equilibration"]

    def seconds_per_time(runs):
        return sum(r["wall_seconds"] for r in runs) / sum(length(r["parameters"]) for r in runs)

    rows = []
    for name, tasks in plan.items():
        found = [(t, by_key.get(t.key())) for t in tasks]
        done = [r for _, r in found if r is not None]
        rate = {eps: seconds_per_time([r for r in done if r["parameters"]["restitution"] == eps])
                for eps in {r["parameters"]["restitution"] for r in done}}
        sweep_rate = seconds_per_time(done) if done else math.nan
        points: dict[tuple, dict] = {}
        for t, record in found:
            point = tuple(t.parameters[k] for k in POINT_KEYS)
            row = points.setdefault(point, dict(zip(POINT_KEYS, point), sweep=name, planned=0, cached=0,
                                                cpu_hours=0.0, cpu_hours_left=0.0))
            row["planned"] += 1
            if record is not None:
                row["cached"] += 1
                row["cpu_hours"] += record["wall_seconds"] / 3600
            else:
                row["cpu_hours_left"] += (length(t.parameters) * rate.get(t.parameters["restitution"], sweep_rate)
                                          / 3600)
        rows += points.values()
    return rows


# ----------------------------------------------------------------------------- tables
FRICTION_COLUMNS = ["packing_fraction", "restitution", "bare_friction", "force", "friction", "friction_error",
                    "intruder_velocity", "intruder_velocity_error", "temperature", "driving_temperature",
                    "particles",
                    "simulated_time", "seeds", "tc_fraction", "max_overlap",
                    "host_velocity", "friction_host_frame", "friction_host_frame_error"]


def _group(records: Iterable[dict], keys: Sequence[str]) -> dict[tuple, list[dict]]:
    groups: dict[tuple, list[dict]] = {}
    for r in records:
        p = r["parameters"]
        groups.setdefault(tuple(p[k] for k in keys), []).append(r)
    return groups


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


def friction_rows(records: Iterable[dict]) -> list[dict]:
    """One row per (phi, eps, F, N): friction zeta = F/<v> with its error, seeds combined, and the
    host's mean drift u with the friction F/(<v> - u) relative to it (``microrheology.drift``)."""
    rows = []
    for (phi, eps, z0, force, n), group in sorted(_group(records, POINT_KEYS).items()):
        s = [g["summary"] for g in group]
        v, verr = combine_velocity([x["intruder_velocity"] for x in s],
                                   [x["intruder_velocity_error"] for x in s],
                                   [x["simulated_time"] for x in s])
        fr = force / v if v > 0 else math.nan
        frerr = force * verr / v**2 if v > 0 else math.nan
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
        })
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


CORRELATOR_COLUMNS = ["packing_fraction", "restitution", "force", "particles", "qx", "qy", "time",
                      "re_phi_s", "im_phi_s", "seeds"]


def read_table(path) -> list[dict]:
    """Rows of a campaign CSV with numbers converted (empty / 'nan' -> nan)."""
    out = []
    with open(path) as fh:
        for row in csv.DictReader(fh):
            conv = {}
            for k, v in row.items():
                try:
                    conv[k] = float(v) if v not in ("", None) else math.nan
                except ValueError:
                    conv[k] = v
            out.append(conv)
    return out


def select(rows: Sequence[dict], **match) -> list[dict]:
    """Rows whose columns equal ``match`` (floats compared with isclose), sorted by force."""
    sel = [r for r in rows if all(math.isclose(float(r[k]), float(v)) for k, v in match.items())]
    return sorted(sel, key=lambda r: r["force"])
