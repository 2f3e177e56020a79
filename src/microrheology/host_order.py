"""Is the dense host a fluid? Bond-orientational order, species-resolved pair correlations and
demixing of the bidisperse host (phi = 0.8) from the committed runs' final configurations and
their psi6 samples (``simulator.measurements.order``).

A fluid has |<psi6>| ~ N^-1/2 (sqrt(N) |<psi6>| independent of N), an orientational correlation
g6(r) = <psi6_j psi6_k*> that decays exponentially with a length xi much smaller than the box, and,
if it does not demix, as many like-species neighbours as a random assignment of the species to
the same positions. A hexatic host has g6 ~ r^-1/4 and a crystal g6 -> const, both with |<psi6>|
falling slower than N^-1/2. Units: R_s = 1.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from microrheology.simulator.measurements.order import PSI6_CUTOFF
from microrheology.simulator.observables import local_psi6


def snapshot(cache_dir: Path, record: dict) -> tuple[np.ndarray, np.ndarray, float, int]:
    """(positions folded into the box, radii, box side, intruder index or -1) of a run's final state."""
    L = float(record["summary"]["box_side"])
    with np.load(Path(cache_dir) / f"{record['key']}.sim.npz") as d:
        pos, radii = np.mod(d["final_positions"], L), np.asarray(d["radii"], float)
    intr = int(np.argmax(radii)) if record["parameters"].get("intruder", True) else -1
    return pos, radii, L, intr


def psi6(pos, radii, L: float, skip: int) -> np.ndarray:
    """Local psi6_j (complex) of every disk, 0 for ``skip`` (``observables.local_psi6``)."""
    re, im = local_psi6(pos, radii, L, skip, PSI6_CUTOFF)
    return re + 1j * im


def _pairs(pos, L: float, keep: np.ndarray):
    """Minimum-image distances r_jk (j < k) among the disks ``keep``, and the index pairs."""
    p = pos[keep]
    j, k = np.triu_indices(len(p), 1)
    d = p[j] - p[k]
    d -= L * np.rint(d / L)
    return np.hypot(d[:, 0], d[:, 1]), j, k


def orientational_correlation(pos, radii, L: float, skip: int, bins) -> np.ndarray:
    """g6(r) = <Re psi6_j psi6_k*> over host pairs at distance r in each bin (NaN in empty bins)."""
    keep = np.arange(len(radii)) != skip
    p6 = psi6(pos, radii, L, skip)[keep]
    r, j, k = _pairs(pos, L, keep)
    num, _ = np.histogram(r, bins, weights=(p6[j] * np.conj(p6[k])).real)
    den, _ = np.histogram(r, bins)
    return np.where(den > 0, num / np.maximum(den, 1), np.nan)


def pair_correlations(pos, radii, L: float, skip: int, bins) -> dict[str, np.ndarray]:
    """Species-resolved g(r) of the host: "ss", "sb", "bb" (s: the smaller radius), normalised by
    the pair density of an ideal gas of the same species in the box."""
    keep = np.arange(len(radii)) != skip
    small = radii[keep] == radii[keep].min()
    r, j, k = _pairs(pos, L, keep)
    shell = math.pi * np.diff(np.asarray(bins, float) ** 2)
    n_s, n_b = small.sum(), (~small).sum()
    out = {}
    for name, mask, pairs in (("ss", small[j] & small[k], n_s * (n_s - 1) / 2),
                              ("bb", ~small[j] & ~small[k], n_b * (n_b - 1) / 2),
                              ("sb", small[j] != small[k], n_s * n_b)):
        h, _ = np.histogram(r[mask], bins)
        out[name] = h / (pairs * shell / L**2)
    return out


def like_neighbour_fraction(pos, radii, L: float, skip: int, shuffles: int = 20, seed: int = 0) -> tuple[float, float]:
    """(fraction of neighbour pairs (closer than PSI6_CUTOFF (R_j + R_k)) of equal species, the
    same for the species shuffled over the same positions, averaged over ``shuffles``): equal
    for a mixed host, larger for a demixing one."""
    keep = np.arange(len(radii)) != skip
    rad = radii[keep]
    r, j, k = _pairs(pos, L, keep)
    rng = np.random.default_rng(seed)

    def like(rr):
        near = r < PSI6_CUTOFF * (rr[j] + rr[k])
        return float(np.mean(rr[j][near] == rr[k][near]))
    return like(rad), float(np.mean([like(rng.permutation(rad)) for _ in range(shuffles)]))


def correlation_length(r, g6, r_min: float) -> tuple[float, float]:
    """(xi, its standard error) of a straight-line fit of ln g6 against r over r >= r_min where g6 > 0."""
    r, g6 = np.asarray(r, float), np.asarray(g6, float)
    m = (r >= r_min) & np.isfinite(g6) & (g6 > 0)
    (slope, _), cov = np.polyfit(r[m], np.log(g6[m]), 1, cov=True)
    return -1.0 / slope, math.sqrt(cov[0, 0]) / slope**2


def psi6_history(cache_dir: Path, records) -> np.ndarray:
    """psi6 samples (global, local) averaged over ``records`` (runs of one length), sample by sample."""
    rows = []
    for rec in records:
        with np.load(Path(cache_dir) / f"{rec['key']}.sim.npz") as d:
            rows.append(d["psi6_samples"])
    return np.mean(rows, axis=0)
