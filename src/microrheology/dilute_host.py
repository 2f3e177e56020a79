"""Dilute hosts in growing boxes: the intruder's collision rate against an undisturbed host's
(nu/nu_B) per state point, and the rows of the dilute-host table (report Sec. "Large forces").

A state point is ``campaign.point.StatePoint`` (phi, eps, zeta0, F, N, pull direction): a run pulled
along x and one pulled along the golden slope at the same (phi, F, N) meet different hosts (along x
the intruder comes back into its own lane every lap), so their rates are never averaged together.
Only runs after an equilibration (> 0) enter: the switch-on runs start the pull in the host at
T = 1 and measure its first laps.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from microrheology import large_force
from microrheology.campaign.status import in_use
from microrheology.campaign.point import AXIAL_SLOPE, BARE_FRICTION, REFERENCE_RESTITUTION, StatePoint
from microrheology.report.references import cold_host_frictions, collision_rate_ratio
from microrheology.simulator import SimulationParameters

#: a dilute box "meets an undisturbed host" where its intruder's collision rate is at least this
#: fraction of the Boltzmann rate of a cold host at its speed (below it, the host ahead already
#: moves with the intruder or the intruder runs in the lane it cleared on a previous lap)
UNDISTURBED_RATE = 0.9
THEORIES = ("kinetic theory", "Boltzmann", "Enskog")


@dataclass(frozen=True)
class RateRatio:
    """nu/nu_B of one state point: the mean over its runs, the standard error of that mean (NaN
    with one run) and the number of runs."""

    mean: float
    error: float
    runs: int


def rate_ratios(records: Sequence[dict], restitution: float = REFERENCE_RESTITUTION,
                bare_friction: float = BARE_FRICTION,
                packing_fractions: Sequence[float] | None = None) -> dict[StatePoint, RateRatio]:
    """nu/nu_B (``references.collision_rate_ratio``) per ``StatePoint`` of the equilibrated runs
    at (``restitution``, ``bare_friction``) and, if given, ``packing_fractions``; axial and
    tilted runs are separate state points. Runs superseded by reruns are left out, as friction.csv
    leaves them out (``campaign.status.in_use``; ``records`` must hold the reruns beside them)."""
    if not 0.0 <= restitution <= 1.0:
        raise ValueError(f"restitution must be in [0, 1], got {restitution}")
    if not bare_friction > 0:
        raise ValueError(f"bare_friction must be > 0, got {bare_friction}")
    groups: dict[StatePoint, list[float]] = {}
    for r in in_use(records):
        p = r["parameters"]
        if not (math.isclose(p["restitution"], restitution) and math.isclose(p["bare_friction"], bare_friction)
                and p.get("equilibration", 0.0) > 0):
            continue
        if packing_fractions is not None and not any(math.isclose(p["packing_fraction"], x) for x in packing_fractions):
            continue
        ratio = collision_rate_ratio(p, r["summary"])
        if math.isfinite(ratio):
            groups.setdefault(StatePoint.of(p), []).append(ratio)
    out = {}
    for key, v in groups.items():
        v = np.asarray(v)
        err = float(v.std(ddof=1) / math.sqrt(len(v))) if len(v) > 1 else math.nan
        out[key] = RateRatio(float(v.mean()), err, len(v))
    return out


def ratio_at(ratios: dict[StatePoint, RateRatio], phi: float, force: float, particles: int,
             pull_slope: float = AXIAL_SLOPE, restitution: float = REFERENCE_RESTITUTION,
             bare_friction: float = BARE_FRICTION) -> float:
    """The mean nu/nu_B at one state point, NaN where no run was cached."""
    r = ratios.get(StatePoint(phi, restitution, bare_friction, force, particles, pull_slope))
    return r.mean if r is not None else math.nan


def theories(phi: float, force: float, particles: int) -> dict[str, float]:
    """The cold-host frictions (paper's kinetic theory, Boltzmann, Enskog) at one state point,
    with the densities of a box of ``particles`` disks."""
    return cold_host_frictions(SimulationParameters(packing_fraction=phi, restitution=REFERENCE_RESTITUTION,
                                                    force=force,
                                                    particles=particles))


@dataclass(frozen=True)
class TableRow:
    """One line of the dilute-host table: a box at (phi, F, N) pulled along x, its friction, box
    and fresh-partner temperatures, nu/nu_B and whether its state point is stationary; on the
    largest box's line (``largest``) the estimate for N -> infinity (``large_force.best_estimate``
    of the stationary boxes only; None where none is) and its ratio to each theory."""

    packing_fraction: float
    force: float
    particles: int
    friction: float
    error: float
    temperature: float
    fresh_temperature: float
    rate_ratio: float
    largest: bool
    estimate: tuple[float, float, str] | None = None
    over_theory: dict | None = None
    stationary: bool | None = None


def stationary_estimates(rows: Sequence[dict], phi: float, min_sizes: int = 1) -> dict[float, tuple[float, float, str]]:
    """{F: ``large_force.best_estimate``} of the dilute host at ``phi`` pulled along x from its
    stationary boxes only (friction.csv ``rows``), at the forces with at least ``min_sizes`` of them:
    the table's (1) and the figure's (2) N -> infinity values."""
    kept = [r for r in rows if r.get("stationary") is True]
    return {t["force"]: large_force.best_estimate(t)
            for t in large_force.limit_table(kept, REFERENCE_RESTITUTION, packing_fraction=phi)
            if len(t["sizes"]) >= min_sizes}


def table_rows(rows: Sequence[dict], records: Sequence[dict], phis: Sequence[float]) -> list[TableRow]:
    """The table of the dilute hosts pulled along x (friction.csv ``rows``, run ``records``), per
    phi and force, one line per box size; the estimate for N -> infinity rests on the stationary
    boxes only (a box that fails its test is listed, flagged, and enters no limit)."""
    ratios = rate_ratios(records, packing_fractions=phis)
    out = []
    for phi in phis:
        estimates = stationary_estimates(rows, phi)
        for t in large_force.limit_table(rows, REFERENCE_RESTITUTION, packing_fraction=phi):
            k = int(np.argmax(t["sizes"]))
            est = estimates.get(t["force"])
            th = theories(phi, t["force"], max(t["sizes"]))
            for i, n in enumerate(t["sizes"]):
                top = i == k and est is not None
                out.append(TableRow(phi, t["force"], n, float(t["friction"][i]), float(t["error"][i]),
                                    float(t["temperature"][i]), float(t["fresh_partner_temperature"][i]),
                                    ratio_at(ratios, phi, t["force"], n), i == k, est if top else None,
                                    {w: est[0] / th[w] for w in THEORIES} if top else None, t["stationary"][i]))
    return out


def undisturbed_largest(table: Sequence[TableRow]) -> list[TableRow]:
    """The largest boxes whose intruder meets an undisturbed host (nu/nu_B >= UNDISTURBED_RATE)."""
    return [r for r in table if r.largest and r.estimate is not None and r.rate_ratio >= UNDISTURBED_RATE]


def numbers(table: Sequence[TableRow], records: Sequence[dict], keys: set, cache_bytes: int) -> dict:
    """The section's numbers (before formatting): runs and CPU hours of the sweep's ``records``
    (those whose key is in ``keys``), sizes, justified limits, temperature, fresh-partner and
    nu/nu_B ranges, the largest boxes' ratios to the Enskog drag and the kinetic theory, and the
    undisturbed largest boxes."""
    mine = [r for r in records if r["key"] in keys]
    largest = [r for r in table if r.largest]
    judged = [r for r in largest if r.estimate is not None]
    fresh = [r.fresh_temperature for r in largest if math.isfinite(r.fresh_temperature)]
    ratios = [r.rate_ratio for r in table if math.isfinite(r.rate_ratio)]
    return {"runs": len(mine), "cpu_hours": sum(r["wall_seconds"] for r in mine) / 3600, "megabytes": cache_bytes / 1e6,
            "sizes": sorted({r.particles for r in table}),
            "justified": sum(r.estimate[2] == "limit" for r in judged),
            "temperature": (min(r.temperature for r in largest), max(r.temperature for r in largest)),
            "fresh": (min(fresh), max(fresh)) if fresh else None,
            "enskog": _range([r.over_theory["Enskog"] for r in judged]),
            "kinetic": _range([r.over_theory["kinetic theory"] for r in judged]),
            "rate": (min(ratios), max(ratios)) if ratios else None,
            "undisturbed": [(r.packing_fraction, r.force, r.over_theory["Boltzmann"], r.over_theory["Enskog"])
                            for r in undisturbed_largest(table)]}


def _range(values: Sequence[float]) -> tuple[float, float] | None:
    return (min(values), max(values)) if values else None


def box_points(entries: Sequence[dict], particles: int) -> list[tuple[float, float, float]]:
    """(F, zeta, error) of one box size across the entries of a ``large_force.limit_table``."""
    return [(t["force"], float(t["friction"][i]), float(t["error"][i])) for t in entries
            for i, n in enumerate(t["sizes"]) if n == particles]


def theory_curves(phi: float, forces: Sequence[float], particles: int = 64000) -> dict[str, np.ndarray]:
    """``theories`` along ``forces`` (the figure's curves), per theory."""
    out = [theories(phi, f, particles) for f in forces]
    return {k: np.array([o[k] for o in out]) for k in THEORIES}


def cache_bytes(cache, keys) -> int:
    """Bytes the cached runs with these content keys take (every file of each key)."""
    return sum(f.stat().st_size for k in keys for f in cache.glob(k + ".*"))
