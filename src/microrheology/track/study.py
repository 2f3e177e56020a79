"""The large-force friction without the intruder's own track: the track sweep's analysis.

Reads friction-table rows, run records with their arrays and the plan's tasks, all through the
campaign's one reader (``campaign.reader``):
  * ``direction_pairs``: per (F, N) the friction pulled along x against pulled along the golden
    slope, their difference in standard errors and whether each point is stationary;
  * ``lap_frictions`` / ``switch_on_laps``: the friction lap by lap from the moment the pull starts
    (switch-on runs), averaged over seeds: whether the intruder feels the track it left on its
    earlier laps;
  * ``track_width``: the width of the lane the intruder leaves behind, from the intruder-frame map
    (full width at half maximum of the excess temperature across the pull, behind it);
  * ``approach``: how far a tilted run's intruder travels before its path first comes within a track
    width of its own earlier path, against the straight path (``track.geometry.approach_distance``);
  * ``tilted_limits`` / ``tilted_exponents``: the N -> infinity limit (``large_force.limit_table``,
    its justification rule) and the local exponent d ln zeta / d ln F, on stationary tilted runs;
  * what the report picks from the sweep: its tilted restitutions (``tilted_restitutions``), its
    control along x (``control_key``), the lap series, maps runs, viscosity run and approaches of
    its records (``lap_series``, ``maps_runs``, ``viscosity_run``, ``approaches``);
  * the numbers the report's text quotes (``report.track`` formats them): the inelastic host beside
    the reference (``inelastic_rows``), the perpendicular velocity, the stationarity failures, the
    split runs' changes, the decisive point's approaches, the lane and stripe of the maps, the lap
    drop, the dilute hosts' rate ratios along x and tilted, and the sweep's footprint.
Units: R_s = m_s = 1, T = 1 at F = 0.
"""
from __future__ import annotations

import math
from typing import Callable, Sequence

import numpy as np

from microrheology import large_force
from microrheology.track import fields, geometry
from microrheology.track import viscosity as host_viscosity
from microrheology.campaign import reader as campaign_data
from microrheology.campaign.reader import (AXIAL_SLOPE, BARE_FRICTION, PACKING_FRACTION, REFERENCE_RESTITUTION,
                                          StatePoint, axial)
from microrheology.simulator.stored import stored_value


def direction_pairs(rows: Sequence, restitution: float = REFERENCE_RESTITUTION,
                    packing_fraction: float = PACKING_FRACTION, bare_friction: float = BARE_FRICTION,
                    slope: float = geometry.GOLDEN_SLOPE) -> list[dict]:
    """Per (force, N) cached both along x and along ``slope``: the two frictions with errors, the
    ratio tilted / axial, z = (tilted - axial) / combined error, and the stationarity flags."""
    match = dict(packing_fraction=packing_fraction, restitution=restitution, bare_friction=bare_friction)
    axial = {(r["force"], r["particles"]): r for r in campaign_data.select(rows, **match)}
    out = []
    for t in campaign_data.select(rows, pull_slope=slope, **match):
        a = axial.get((t["force"], t["particles"]))
        if a is None or not (a["friction"] > 0 and t["friction"] > 0):
            continue
        err = math.hypot(a["friction_error"], t["friction_error"])
        out.append({"force": t["force"], "particles": t["particles"], "axial": a["friction"],
                    "axial_error": a["friction_error"], "tilted": t["friction"], "tilted_error": t["friction_error"],
                    "ratio": t["friction"] / a["friction"], "z": (t["friction"] - a["friction"]) / err,
                    "axial_stationary": a["stationary"], "tilted_stationary": t["stationary"]})
    return sorted(out, key=lambda d: (d["force"], d["particles"]))


def lap_frictions(record: dict, arrays: dict, laps: int | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(lap, friction): the friction F / <v . e_F> over each complete lap (L / V_x, ``track.geometry.lap_time``
    at the run's mean velocity) of one run, from its block series, and the lap's middle in laps
    since the pull started (the dynamics start at t = 0; the measurement after the equilibration);
    the first ``laps`` laps of the measurement (all if None)."""
    from microrheology.simulator.forcing import pull_direction

    p, s = record["parameters"], record["summary"]
    slope = campaign_data.slope_of(p)
    ex, ey = pull_direction(slope)
    v = arrays["block_intruder_vx"] * ex + arrays["block_intruder_vy"] * ey
    lap = geometry.lap_time(s["box_side"], s["intruder_velocity"], slope)
    starts, means = geometry.lap_means(arrays["block_times"], v, lap)
    k = means.size if laps is None else min(laps, means.size)
    return (starts[:k] + 0.5 * lap) / lap, stored_value(p, "force") / means[:k]


def switch_on_laps(records: Sequence[dict], load: Callable[[dict], dict], laps: int = 5) -> list[dict]:
    """The switch-on runs (equilibration 0), grouped by (F, N, pulled along x or tilted): the mean
    friction of lap 1, 2, ... over the seeds with its standard error (the seeds' scatter; None with
    one seed). ``load(record)`` returns the run's arrays."""
    groups: dict[tuple, list[np.ndarray]] = {}
    for r in records:
        p = r["parameters"]
        if p["equilibration"] != 0 or stored_value(p, "force") == 0:
            continue
        key = (stored_value(p, "force"), p["particles"], not axial(campaign_data.slope_of(p)))
        groups.setdefault(key, []).append(lap_frictions(r, load(r), laps)[1])
    out = []
    for (force, n, tilted), series in sorted(groups.items()):
        k = min(len(x) for x in series)
        z = np.array([x[:k] for x in series])
        err = z.std(axis=0, ddof=1) / math.sqrt(len(series)) if len(series) > 1 else np.full(k, np.nan)
        out.append({"force": force, "particles": n, "tilted": tilted, "seeds": len(series),
                    "laps": z.mean(axis=0), "errors": err})
    return out


def track_width(window_sums: np.ndarray, samples: int, geometry: Sequence[float],
                behind: tuple[float, float] = (-40.0, -10.0)) -> float:
    """Width of the lane behind the intruder: the full width at half maximum, across the pull, of
    the host's excess temperature T(across) - T_far averaged along the pull over ``behind`` (units
    R_s, negative: behind the intruder), T_far the mean of the outer fifth on either side. From an
    intruder-frame map (``simulator.measurements.maps``; geometry = [a0, a1, c0, c1, bin]); nan
    where the profile has no peak above its far level."""
    a0, a1, c0, c1, b = geometry
    f = fields.map_fields(window_sums, samples, b * b)["temperature"]  # (across, along)
    along = a0 + b * (np.arange(f.shape[1]) + 0.5)
    across = c0 + b * (np.arange(f.shape[0]) + 0.5)
    cols = (along >= behind[0]) & (along <= behind[1])
    prof = np.nanmean(f[:, cols], axis=1)
    edge = max(1, prof.size // 5)
    far = float(np.nanmean(np.concatenate([prof[:edge], prof[-edge:]])))
    excess = prof - far
    peak = float(np.nanmax(excess))
    if not peak > 0:
        return math.nan
    above = np.nonzero(excess >= 0.5 * peak)[0]
    i0, i1 = above[0], above[-1]  # interpolate the half-maximum crossings on both sides

    def cross(i, j):
        return across[i] + (0.5 * peak - excess[i]) * (across[j] - across[i]) / (excess[j] - excess[i])

    left = cross(i0 - 1, i0) if i0 > 0 else across[0]
    right = cross(i1, i1 + 1) if i1 + 1 < prof.size else across[-1]
    return float(right - left)


def approach(record: dict, arrays: dict, width: float) -> dict:
    """For one tilted run: the path length its intruder travels before first coming within ``width``
    of its own earlier path (``track.geometry.first_approach`` on the block-end positions; inf if not within
    the run) and the straight path's (``track.geometry.approach_distance``), with the path length measured."""
    p, s = record["parameters"], record["summary"]
    path = geometry.path_from_blocks(arrays["block_intruder_vx"], arrays["block_intruder_vy"], p["block_time"])
    L = s["box_side"]
    return {"force": stored_value(p, "force"), "particles": p["particles"], "seed": record["seed"],
            "restitution": p["restitution"], "bare_friction": p["bare_friction"],
            "packing_fraction": p.get("packing_fraction"), "measured": geometry.first_approach(path, L, width),
            "straight": geometry.approach_distance(campaign_data.slope_of(p), width, L),
            "travelled": float(np.sum(np.hypot(*np.diff(path, axis=0).T))), "box_side": L}


def _along(record: dict, arrays: dict) -> np.ndarray:
    """The block velocities along the run's pull direction."""
    from microrheology.simulator.forcing import pull_direction

    ex, ey = pull_direction(campaign_data.slope_of(record["parameters"]))
    return arrays["block_intruder_vx"] * ex + arrays["block_intruder_vy"] * ey


def block_friction(record: dict, arrays: dict, start: int = 0, stop: int | None = None) -> dict:
    """The friction F / <v . e_F> of one run over its blocks [start, stop) with its error (batch
    means of the block velocities, ``observables.batch_means``): ``friction``, ``error``,
    ``blocks`` and ``time`` (their duration); nan friction and error with fewer than 2 blocks."""
    from microrheology.simulator.observables import batch_means

    v = _along(record, arrays)[start:stop]
    force = stored_value(record["parameters"], "force")
    out = {"blocks": int(v.size), "time": float(v.size * record["parameters"]["block_time"]),
           "friction": math.nan, "error": math.nan}
    if v.size >= 2:
        m, e = batch_means(v)
        if m * force > 0:
            out.update(friction=force / m, error=abs(force) * e / m**2)
    return out


def equilibration_path(record: dict, arrays: dict) -> np.ndarray:
    """The path before the measurement as a straight segment (two points, ending at the origin) of
    the measured mean velocity times the equilibration: the intruder was pulled then too, but no
    block series records where it went."""
    t = record["parameters"]["equilibration"]
    v = np.array([np.mean(arrays["block_intruder_vx"]), np.mean(arrays["block_intruder_vy"])])
    return np.vstack([-v * t, np.zeros(2)])


def approach_block(record: dict, arrays: dict, width: float, with_equilibration: bool = False) -> tuple[float, int]:
    """(path length of the measurement travelled before the first approach within ``width`` of the
    intruder's own earlier path (``track.geometry.first_approach``; inf if none), the number of whole
    blocks before it). ``with_equilibration``: the earlier path includes ``equilibration_path``
    (0 and 0 if the first approach came before the measurement started)."""
    p = record["parameters"]
    path = geometry.path_from_blocks(arrays["block_intruder_vx"], arrays["block_intruder_vy"], p["block_time"])
    steps = np.hypot(*np.diff(path, axis=0).T)
    ends = np.cumsum(steps)  # the path length measured at each block end
    offset = 0.0
    if with_equilibration:
        before = equilibration_path(record, arrays)
        offset = float(np.hypot(*before[0]))
        path = np.vstack([before[:1], path])
    d = geometry.first_approach(path, record["summary"]["box_side"], width) - offset
    if d <= 0:
        return 0.0, 0
    return d, int(np.searchsorted(ends, d, side="right"))


def approach_split(record: dict, arrays: dict, width: float, with_equilibration: bool = False) -> dict:
    """One run's friction before and after its first approach within ``width`` of its own track
    (``approach_block``; ``block_friction`` of each part): ``approach`` (path length), ``before``,
    ``after`` (dicts of ``block_friction``), ``difference`` = after - before, its ``error`` and
    ``z`` (the parts are consecutive stretches of one run, independent at batch-means level; nan
    where a part has fewer than 2 blocks)."""
    d, k = approach_block(record, arrays, width, with_equilibration)
    before, after = block_friction(record, arrays, 0, k), block_friction(record, arrays, k)
    diff = after["friction"] - before["friction"]
    err = math.hypot(before["error"], after["error"])
    p = record["parameters"]
    return {"force": stored_value(p, "force"), "particles": p["particles"], "seed": record["seed"],
            "restitution": p["restitution"], "bare_friction": p["bare_friction"], "approach": d,
            "before": before, "after": after, "difference": diff, "error": err,
            "z": diff / err if err > 0 else math.nan}


def pre_approach_rows(records: Sequence[dict], load: Callable[[dict], dict], width: float,
                      with_equilibration: bool = False, min_blocks: int = 10) -> list[dict]:
    """Friction-table-like rows (the keys ``large_force.limit_table`` reads) of the tilted runs'
    parts before their first approach (``approach_split``): per state point the runs' pre-approach
    frictions combined over the seeds (``campaign.reader.combine_velocity``, weighted by their time), the
    host temperature of the block series before the approach, ``stationary``
    None (no halves test on a part) and ``track_free`` True where a run never met its track.
    Runs with fewer than ``min_blocks`` blocks before the approach are left out."""
    from microrheology.simulator.observables import batch_means

    groups: dict[tuple, list] = {}
    for r in records:
        if axial(campaign_data.slope_of(r["parameters"])):
            continue
        a = load(r)
        d, k = approach_block(r, a, width, with_equilibration)
        if k < min_blocks:
            continue
        v, dv = batch_means(_along(r, a)[:k])
        groups.setdefault(StatePoint.of(r["parameters"]), []).append(
            (v, dv, k * r["parameters"]["block_time"], float(np.mean(a["block_host_temperature"][:k])), math.isinf(d)))
    rows = []
    for point, parts in sorted(groups.items()):
        v, dv = campaign_data.combine_velocity([x[0] for x in parts], [x[1] for x in parts], [x[2] for x in parts])
        force = point.force
        rows.append({**point._asdict(), "friction": force / v, "friction_error": force * dv / v**2,
                     "temperature": float(np.average([x[3] for x in parts], weights=[x[2] for x in parts])),
                     "simulated_time": float(sum(x[2] for x in parts)), "stationary": None,
                     "track_free": all(x[4] for x in parts)})
    return rows


def pre_approach_limits(records: Sequence[dict], load: Callable[[dict], dict], width: float,
                        restitution: float = REFERENCE_RESTITUTION, slope: float = geometry.GOLDEN_SLOPE,
                        **kw) -> list[dict]:
    """``large_force.limit_table`` of ``pre_approach_rows``: the N -> infinity limit of the tilted
    friction from the parts of the runs before they first meet their own track (a run that never
    does counts whole), with the same forms and rule as the limits of the whole runs."""
    return large_force.limit_table(pre_approach_rows(records, load, width), restitution, pull_slope=slope, **kw)


def tilted_tasks_at(tasks: Sequence, packing_fraction: float = PACKING_FRACTION) -> list:
    """The tasks pulled tilted in a host at ``packing_fraction`` (any sweep: track, ladder, track_free)."""
    return [t for t in tasks_at(tasks, (packing_fraction,)) if not axial(campaign_data.slope_of(t.parameters))]


def track_free_rows(rows: Sequence, approaches: Sequence[dict]) -> list:
    """The tilted friction-table ``rows`` whose every run (``approach`` dicts, matched by phi, force,
    N, eps, zeta0 and seed) stays clear of its own track within the run (measured approach inf); a
    run without an approach dict is not shown to be clear."""
    keys = ("packing_fraction", "force", "particles", "restitution", "bare_friction")
    runs: dict[tuple, list[bool]] = {}
    for a in approaches:
        runs.setdefault(tuple(a[k] for k in keys) + (a["seed"],), []).append(math.isinf(a["measured"]))
    out = []
    for r in rows:
        if axial(r["pull_slope"]):
            continue
        flags = [f for s in str(r["seeds"]).split() for f in runs.get(tuple(r[k] for k in keys) + (int(s),), [False])]
        if flags and all(flags):
            out.append(r)
    return out


def stationary_rows(rows: Sequence) -> list:
    """The stationary rows (friction.csv ``stationary``: every run passes its test and the state
    point passes the combined one)."""
    return [r for r in rows if r["stationary"] is True]


def tilted_limits(rows: Sequence, restitution: float = REFERENCE_RESTITUTION, slope: float = geometry.GOLDEN_SLOPE,
                  **kw) -> list[dict]:
    """``large_force.limit_table`` of the stationary tilted rows (the N -> infinity limit where the
    data justify one, by its rule)."""
    return large_force.limit_table(stationary_rows(rows), restitution, pull_slope=slope, **kw)


def exponent_rows(rows: Sequence, particles: int, restitution: float = REFERENCE_RESTITUTION,
                  slope: float = geometry.GOLDEN_SLOPE, min_force: float = 1000.0) -> list:
    """The stationary tilted rows of the main host at N = ``particles`` and F >= ``min_force`` with
    a positive friction, by force: those ``tilted_exponents`` takes."""
    here = campaign_data.select(rows, packing_fraction=PACKING_FRACTION, restitution=restitution,
                                bare_friction=BARE_FRICTION, particles=particles, pull_slope=slope)
    return [r for r in stationary_rows(here) if r["force"] >= min_force and r["friction"] > 0]


def tilted_exponents(rows: Sequence, particles: int, restitution: float = REFERENCE_RESTITUTION,
                     slope: float = geometry.GOLDEN_SLOPE, min_force: float = 1000.0):
    """The local exponent d ln zeta / d ln F between neighbouring forces >= ``min_force`` of the
    stationary tilted rows at N = ``particles`` (``exponent_rows``, ``large_force.local_exponent``):
    (forces, exponents, errors), or None with fewer than two forces."""
    sel = exponent_rows(rows, particles, restitution, slope, min_force)
    if len(sel) < 2:
        return None
    return large_force.local_exponent([r["force"] for r in sel], [r["friction"] for r in sel],
                                      [r["friction_error"] for r in sel])


def limit_exponent(limits: Sequence[dict], min_force: float) -> tuple[float, float, float, float] | None:
    """d ln zeta_inf / d ln F between the two largest forces >= ``min_force`` whose N -> infinity
    limit is justified (entries of ``tilted_limits``): (F1, F2, exponent, error), or None with fewer
    than two such forces. The error propagates the limits' errors (independent runs)."""
    just = sorted((t["force"], t["justified"]) for t in limits
                  if t["force"] >= min_force and t["justified"] is not None)
    if len(just) < 2:
        return None
    (f1, a), (f2, b) = just[-2:]
    span = math.log(f2 / f1)
    return (f1, f2, math.log(b.intercept / a.intercept) / span,
            math.hypot(a.intercept_error / a.intercept, b.intercept_error / b.intercept) / span)


def limit_exponent_estimate(limits: Sequence[dict], min_force: float) -> large_force.ExponentEstimate | None:
    """As ``limit_exponent`` (the two largest forces >= ``min_force`` with a justified limit), with
    the statistical and the systematic error (``large_force.exponent_estimate``: the spread over the
    extrapolation forms); None with fewer than two such forces."""
    just = sorted((t for t in limits if t["force"] >= min_force and t["justified"] is not None),
                  key=lambda t: t["force"])
    if len(just) < 2:
        return None
    return large_force.exponent_estimate(just[-2], just[-1])


def viscosity_mean_mass() -> float:
    """The host's number-averaged disk mass <m>."""
    from microrheology.system import HOST_MASSES, SMALL_FRACTION

    return SMALL_FRACTION * HOST_MASSES[0] + (1.0 - SMALL_FRACTION) * HOST_MASSES[1]


def viscosity(record: dict, arrays: dict) -> dict:
    """The host's kinematic viscosity from a run with the transverse current (F = 0): the decay
    rate of each mode (``track.viscosity.decay_rates``), the line rate = a + nu k^2 through them
    (``track.viscosity.kinematic_viscosity``; a should be near zeta0/<m>) and the Brinkman length, for all
    modes and for the SMALL_K_MODES smallest (keys with ``_small_k``): a viscosity that falls with
    k shows as a larger small-k value."""
    s, p = record["summary"], record["parameters"]
    rates, errors = host_viscosity.decay_rates(arrays["transverse_current"], s["current_interval"])
    k = arrays["current_wave_numbers"]
    mean_mass = viscosity_mean_mass()
    out = {"wave_numbers": k, "rates": rates, "errors": errors, "mean_mass": mean_mass,
           "bare_rate": p["bare_friction"] / mean_mass, "temperature": s["temperature"]}
    for tag, m in (("", k.size), ("_small_k", SMALL_K_MODES)):  # all modes, and the hydrodynamic end
        nu, dnu, a, da, fit = host_viscosity.kinematic_viscosity(k[:m], rates[:m], errors[:m])
        out.update({f"nu{tag}": nu, f"nu_error{tag}": dnu, f"intercept{tag}": a, f"intercept_error{tag}": da,
                    f"chi2{tag}": fit.chi2, f"dof{tag}": fit.dof,
                    f"brinkman_length{tag}": (host_viscosity.brinkman_length(nu, mean_mass, p["bare_friction"])
                                              if nu > 0 else math.nan)})
    return out


#: the smallest wave numbers, fitted alone: the hydrodynamic end of the viscosity
SMALL_K_MODES = 3


def flow_comparison(map_run: dict, visc: dict, across: Sequence[float] = (15.0, 25.0, 35.0),
                    along: Sequence[float] = (0.0, 20.0)) -> list[dict]:
    """The host's mean velocity along the pull, measured in the intruder frame (a maps run:
    {"record", "arrays"}), against the screened Stokes flow of the pull F in the periodic box
    (``track.viscosity.brinkman_flow`` with eta = nu rho from the small-k viscosity, alpha = n zeta0), at the
    given distances ``across`` the pull (both sides averaged) and positions ``along`` it."""
    from microrheology.system import host_number_densities

    s, p = map_run["record"]["summary"], map_run["record"]["parameters"]
    a0, a1, c0, c1, b = s["map_window_geometry"]
    v = fields.map_fields(map_run["arrays"]["map_window"], s["map_samples"], b * b)["velocity_1"]
    n = float(np.sum(host_number_densities(p["packing_fraction"])))
    eta, alpha = visc["nu_small_k"] * n * visc["mean_mass"], n * p["bare_friction"]
    L = s["box_side"]
    x, ux, _ = host_viscosity.brinkman_flow(stored_value(p, "force"), eta, alpha, L, points=512)
    h = L / 512
    out = []
    for a in along:
        ia = int((a - a0) // b)
        for c in across:
            meas = 0.5 * (v[int((c - c0) // b), ia] + v[int((-c - c0) // b), ia])
            pred = float(ux[int(round(c / h)) + 256, int(round(a / h)) + 256])
            out.append({"along": a, "across": c, "measured": float(meas), "brinkman": pred})
    return out


def _on_main_host(point: StatePoint, restitution: float = REFERENCE_RESTITUTION) -> bool:
    return (math.isclose(point.packing_fraction, PACKING_FRACTION) and math.isclose(point.bare_friction, BARE_FRICTION)
            and math.isclose(point.restitution, restitution))


def tilted_restitutions(tasks: Sequence) -> tuple[float, ...]:
    """The restitutions at which the track sweep (its ``tasks``: ``campaign.reader.track_tasks``)
    pulls along a tilted direction in the main host (phi, zeta0), largest first."""
    points = [StatePoint.of(t.parameters) for t in tasks]
    return tuple(sorted({p.restitution for p in points if not p.is_axial() and _on_main_host(p, p.restitution)},
                        reverse=True))


def control_task(tasks: Sequence, force: float, particles: int):
    """The track sweep's control at (F, N) among its ``tasks``: its run along x in the main host at
    the reference restitution, after an equilibration, measuring nothing beside the friction (the
    maps runs are its twins); the first such task, None where the plan has none."""
    for t in tasks:
        p, point = t.parameters, StatePoint.of(t.parameters)
        if (point.is_axial() and _on_main_host(point) and point.force == force and point.particles == particles
                and p["equilibration"] > 0 and not p.get("measure")):
            return t
    return None


def lap_series(records: Sequence[dict], load: Callable[[dict], dict], force: float,
               particles: int) -> dict[tuple[bool, int], tuple[np.ndarray, np.ndarray]]:
    """(tilted, seed) -> ``lap_frictions`` of the runs with an equilibration at (F, N) in the main
    host at the reference restitution (either direction)."""
    out = {}
    for r in records:
        point = StatePoint.of(r["parameters"])
        if (point.force, point.particles) == (force, particles) and _on_main_host(point) \
                and r["parameters"]["equilibration"] > 0:
            out[(not point.is_axial(), r["seed"])] = lap_frictions(r, load(r))
    return out


def maps_runs(records: Sequence[dict], load: Callable[[dict], dict]) -> dict[tuple[bool, int], dict]:
    """(tilted, seed) -> {"record", "arrays", "width"} of the runs that measured maps (``width``:
    ``track_width`` of the intruder-frame map)."""
    out = {}
    for r in records:
        if "maps" in r["parameters"].get("measure", ()):
            a = load(r)
            width = track_width(a["map_window"], r["summary"]["map_samples"], r["summary"]["map_window_geometry"])
            out[(not axial(campaign_data.slope_of(r["parameters"])), r["seed"])] = {"record": r, "arrays": a,
                                                                                   "width": width}
    return out


def viscosity_run(records: Sequence[dict], load: Callable[[dict], dict]) -> dict | None:
    """``viscosity`` of the run that recorded the transverse current (the last if several); None
    without one."""
    runs = [r for r in records if "transverse_current" in r["parameters"].get("measure", ())]
    return viscosity(runs[-1], load(runs[-1])) if runs else None


def approaches(records: Sequence[dict], load: Callable[[dict], dict], width: float,
               packing_fraction: float = PACKING_FRACTION) -> list[dict]:
    """``approach`` of every tilted run with an equilibration (a steady run, not a switch-on run) in
    a host at ``packing_fraction``, any restitution and bare friction, in the records' order."""
    return [approach(r, load(r), width) for r in records
            if not axial(campaign_data.slope_of(p := r["parameters"])) and p["equilibration"] > 0
            and math.isclose(p["packing_fraction"], packing_fraction)]


def approach_splits(records: Sequence[dict], load: Callable[[dict], dict], width: float, max_particles: int,
                    packing_fraction: float = PACKING_FRACTION, min_blocks: int = 10) -> list[dict]:
    """``approach_split`` of every steady tilted run (an equilibration, not a switch-on run) at
    ``packing_fraction`` in a box of at most ``max_particles`` that came within ``width`` of its own
    track during its measurement, with both parts of ``min_blocks`` blocks or more (as
    ``pre_approach_rows``: fewer give no batch-means error); sorted by (eps, zeta0, F, N, seed)."""
    out = []
    for r in records:
        p = r["parameters"]
        if (axial(campaign_data.slope_of(p)) or not p["equilibration"] > 0 or p["particles"] > max_particles
                or not math.isclose(p["packing_fraction"], packing_fraction)):
            continue
        s = approach_split(r, load(r), width)
        if math.isfinite(s["approach"]) and min(s["before"]["blocks"], s["after"]["blocks"]) >= min_blocks:
            out.append(s)
    return sorted(out, key=lambda s: (s["restitution"], s["bare_friction"], s["force"], s["particles"], s["seed"]))


def tilted_exponent_table(rows: Sequence, sizes: Sequence[int], **kw) -> dict[int, tuple]:
    """N -> ``tilted_exponents`` at N for each of ``sizes`` where there are two forces or more."""
    return {n: e for n in sizes if (e := tilted_exponents(rows, n, **kw)) is not None}


def tasks_at(tasks: Sequence, packing_fractions: Sequence[float]) -> list:
    """The tasks whose host has one of ``packing_fractions``."""
    return [t for t in tasks if any(math.isclose(t.parameters.get("packing_fraction", math.nan), phi)
                                    for phi in packing_fractions)]


# ---------------------------------------------------------------- what the report's track text quotes
def main_host(restitution: float | None = None) -> dict:
    """The main host's columns for ``campaign.reader.select`` (phi, zeta0; with ``restitution`` where given)."""
    host = dict(packing_fraction=PACKING_FRACTION, bare_friction=BARE_FRICTION)
    return host if restitution is None else {**host, "restitution": restitution}


def mean_track_width(maps: dict) -> float:
    """The track width: the mean ``width`` of the tilted runs of ``maps`` (``maps_runs``) with a
    finite one; nan without."""
    w = [m["width"] for (tilted, _), m in maps.items() if tilted and math.isfinite(m["width"])]
    return float(np.mean(w)) if w else math.nan


def inelastic_rows(rows: Sequence, restitutions: Sequence[float], reference: float = REFERENCE_RESTITUTION,
                   slope: float = geometry.GOLDEN_SLOPE) -> list[tuple[float, list[tuple]]]:
    """The least elastic of ``restitutions`` (the sweep's tilted ones), tilted in the main host:
    per force (ascending) its stationary rows by N, each paired with the ``reference``
    restitution's tilted row at the same (F, N), stationary or not (None where there is none).
    Empty where the least elastic restitution is the reference (or there is none)."""
    eps = min(restitutions, default=reference)
    if eps == reference:
        return []
    by_force: dict[float, list] = {}
    for r in stationary_rows(campaign_data.select(rows, pull_slope=slope, **main_host(eps))):
        by_force.setdefault(r["force"], []).append(r)
    ref = {(r["force"], r["particles"]): r
           for r in campaign_data.select(rows, pull_slope=slope, **main_host(reference))}
    return [(f, [(r, ref.get((r["force"], r["particles"]))) for r in sorted(rs, key=lambda r: r["particles"])])
            for f, rs in sorted(by_force.items())]


def perpendicular_velocity(rows: Sequence) -> dict | None:
    """The tilted friction-table rows with a perpendicular-velocity error (0: not measured): their
    number ``points``, the ``rms`` of z = v_perp / error, the largest ``z`` by magnitude (signed),
    its row ``top``, |v_perp / v| there (``top_fraction``) and the largest |v_perp / v| of any of
    them (``max_fraction``); None without such rows."""
    pts = [r for r in rows if not axial(r["pull_slope"]) and r["intruder_velocity_perpendicular_error"]]
    if not pts:
        return None
    z = np.array([r["intruder_velocity_perpendicular"] / r["intruder_velocity_perpendicular_error"] for r in pts])
    k = int(np.argmax(np.abs(z)))
    top = pts[k]
    return {"points": len(pts), "rms": float(np.sqrt(np.mean(z**2))), "z": float(z[k]), "top": top,
            "top_fraction": abs(top["intruder_velocity_perpendicular"] / top["intruder_velocity"]),
            "max_fraction": max(abs(r["intruder_velocity_perpendicular"] / r["intruder_velocity"]) for r in pts)}


def stationarity_failures(runs: Sequence, packing_fraction: float = PACKING_FRACTION) -> dict:
    """Of the ``runs`` (runs.csv rows) with a stationarity verdict: how many were ``tested``, how
    many ``failing``, how many failures ``chance`` explains (two-sided |z| > Z_STATIONARY of
    independent Gaussian halves), how many failures are ``dilute`` (phi < ``packing_fraction``) and
    how many of those are ``falling`` (the friction of the first half above the second's: z > 0)."""
    from microrheology.simulator.observables import Z_STATIONARY

    tested = [r for r in runs if r.stationary is not None]
    fails = [r for r in tested if r.stationary is False]
    dilute = [r for r in fails if r.packing_fraction < packing_fraction]
    return {"tested": len(tested), "failing": len(fails),
            "chance": len(tested) * math.erfc(Z_STATIONARY / math.sqrt(2.0)),
            "dilute": len(dilute), "falling": sum(r.stationarity_z > 0 for r in dilute)}


def split_changes(splits: Sequence[dict]) -> dict | None:
    """The runs split at their first approach (``approach_splits``) in numbers: how many (``runs``),
    the smallest and largest relative change after - before in percent (``change_min``,
    ``change_max``), the largest |z| (``z_max``) and how many have |z| > Z_STATIONARY (``beyond``);
    None without splits."""
    from microrheology.simulator.observables import Z_STATIONARY

    if not splits:
        return None
    change = [100 * s["difference"] / s["before"]["friction"] for s in splits]
    return {"runs": len(splits), "change_min": min(change), "change_max": max(change),
            "z_max": max(abs(s["z"]) for s in splits), "beyond": sum(abs(s["z"]) > Z_STATIONARY for s in splits)}


def pair_at(pairs: Sequence[dict], force: float, particles: int) -> dict | None:
    """The ``direction_pairs`` entry at (F, N); None where there is none."""
    return next((p for p in pairs if (p["force"], p["particles"]) == (force, particles)), None)


def approach_summary(approaches: Sequence[dict], force: float, particles: int) -> dict:
    """Of the ``approach`` dicts: the straight path (``straight``, the first run's) and the shortest
    path ``travelled`` of the runs at (F, N) (None without one), how many runs ``never`` came
    within the width of their track (measured inf) and how many there are (``runs``)."""
    at = [a for a in approaches if (a["force"], a["particles"]) == (force, particles)]
    return {"straight": at[0]["straight"] if at else None,
            "travelled": min(a["travelled"] for a in at) if at else None,
            "never": sum(math.isinf(a["measured"]) for a in approaches), "runs": len(approaches)}


def records_footprint(records: Sequence[dict], cache) -> dict:
    """The ``runs``, their summed ``wall_seconds`` and the ``bytes`` of their files in ``cache``
    (every file named by a record's content key)."""
    from pathlib import Path

    return {"runs": len(records), "wall_seconds": sum(r["wall_seconds"] for r in records),
            "bytes": sum(f.stat().st_size for r in records for f in Path(cache).glob(r["key"] + ".*"))}


def first_maps_run(maps: dict, tilted: bool) -> dict | None:
    """The maps run (of ``maps_runs``) pulled tilted (or along x) with the smallest seed; None without."""
    return next((m for (t, _), m in sorted(maps.items()) if t == tilted), None)


def lap_times(rows: Sequence, force: float, restitution: float = REFERENCE_RESTITUTION) -> list[tuple[int, float]]:
    """(N, lap time) of the main host's friction-table rows along x at ``force`` that have a lap
    time (non-zero and finite), in the table's order."""
    here = campaign_data.select(rows, force=force, **main_host(restitution))
    return [(r["particles"], r["lap_time"]) for r in here if r.get("lap_time") and math.isfinite(r["lap_time"])]


def lane_density(density: np.ndarray, extent: Sequence[float], behind: float = -10.0) -> tuple[float, float]:
    """(the lane's number density: across the pull, the lowest of the density averaged along it
    over the bins centred before ``behind`` (units R_s, negative: behind the intruder), the
    window's median density) of an intruder-frame density field (across, along) of ``extent``
    [a0, a1, c0, c1]."""
    a0, a1 = extent[0], extent[1]
    b = (a1 - a0) / density.shape[1]
    lane = density[:, (np.arange(density.shape[1]) + 0.5) * b + a0 < behind]
    return np.nanmin(np.nanmean(lane, axis=1)), np.nanmedian(density)


def thermal_speed(temperature: float) -> float:
    """The host's thermal speed sqrt(T / <m>) at ``temperature``."""
    return math.sqrt(temperature / viscosity_mean_mass())


def stripe(density: np.ndarray, temperature: np.ndarray, velocity: np.ndarray) -> dict:
    """The stripe a pull along x leaves in the box: the box-frame fields (y, x) averaged along x;
    the ``density`` of the thinnest row against the ``median_density``, the largest ``temperature``
    and ``velocity`` (along x) of any row against their medians."""
    n, T, v = density.mean(axis=1), temperature.mean(axis=1), velocity.mean(axis=1)
    return {"density": n[int(np.argmin(n))], "median_density": np.median(n), "temperature": T.max(),
            "median_temperature": np.median(T), "velocity": v.max(), "median_velocity": np.median(v)}


def lap_drop(laps: Sequence[dict], control: tuple[np.ndarray, np.ndarray] | None, particles: int,
             from_lap: float = 10.0) -> dict | None:
    """The friction on the first lap of the switch-on runs along x at N = ``particles`` (``laps``:
    ``switch_on_laps``) against the mean over the laps from ``from_lap`` on of the steady run
    ``control`` (its ``lap_frictions``): ``first``, ``late`` and the relative ``drop`` 1 - late /
    first; None where either is missing."""
    first = next((g for g in laps if not g["tilted"] and g["particles"] == particles), None)
    if control is None or first is None:
        return None
    lap, z = control
    late = z[lap >= from_lap]
    if not late.size:
        return None
    return {"first": first["laps"][0], "late": late.mean(), "drop": 1 - late.mean() / first["laps"][0]}


def distinct_records(records: Sequence[dict]) -> list[dict]:
    """The ``records`` with each content key once (a run listed twice counts once), in first-seen order."""
    return list({r["key"]: r for r in records}.values())


def dilute_pairs(ratios: dict, rows: Sequence, particles: int) -> list[dict]:
    """Per tilted state point at N = ``particles`` of ``ratios`` (StatePoint -> rate ratio,
    ``dilute_host.rate_ratios``) that has its along-x twin there, sorted: ``point``, the two ratios
    (``axial``, ``tilted``) and the two friction-table rows at the reference restitution and bare
    friction (``axial_row``, ``tilted_row``; None where the table has none)."""
    out = []
    for key in sorted(k for k in ratios if k.particles == particles and not k.is_axial()):
        twin = key._replace(pull_slope=AXIAL_SLOPE)
        if twin not in ratios:
            continue
        found = {}
        for k in (twin, key):
            sel = campaign_data.select(rows, packing_fraction=k.packing_fraction, restitution=REFERENCE_RESTITUTION,
                                       bare_friction=BARE_FRICTION, force=k.force, particles=k.particles,
                                       pull_slope=k.pull_slope)
            found[k] = sel[0] if sel else None
        out.append({"point": key, "axial": ratios[twin], "tilted": ratios[key], "axial_row": found[twin],
                    "tilted_row": found[key]})
    return out
