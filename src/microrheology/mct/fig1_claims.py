"""Evidence for the formulation question: friction curves of Fig. 1, the thinning onset, stability
maps and F_c checks. The text's claims about Fig. 1 are judged on these curves in
``report.claims.schematic``. Units as in ``correlators`` (zeta in zeta0, F in the paper's units).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from microrheology.mct.correlators import DivergenceError, solve_host, solve_probe
from microrheology.mct.equations import F_C, delocalisation_force, probe_plateau
from microrheology.mct.stability import stability_margin

#: the thinning onset: the first force where zeta falls below ONSET_DROP times zeta(F_min)
ONSET_DROP = 0.9


@dataclass
class Curves:
    """Friction curves of one formulation: friction[closure][sigma] on ``forces`` (nan: diverged)."""

    formulation: str
    v_A: float
    sigmas: tuple
    forces: np.ndarray
    friction: dict


def compute_curves(formulation, v_A, sigmas, forces, hosts=None) -> Curves:
    hosts = {} if hosts is None else hosts
    fr = {}
    for closure in ("linear", "quadratic"):
        fr[closure] = {}
        for s in sigmas:
            if s not in hosts:
                hosts[s] = solve_host(s)
            z = np.empty(len(forces))
            for k, F in enumerate(forces):
                try:
                    z[k] = solve_probe(s, v_A, F, closure, formulation, host=hosts[s]).friction
                except DivergenceError:
                    z[k] = np.nan
            fr[closure][s] = z
    return Curves(formulation, v_A, tuple(sigmas), np.asarray(forces), fr)


def onset_force(forces, z):
    """First force where zeta drops below ONSET_DROP * zeta(F_min) (nan if never / diverged)."""
    if not np.isfinite(z[0]):
        return math.nan
    below = np.nonzero(np.isfinite(z) & (z < ONSET_DROP * z[0]))[0]
    if below.size == 0:
        return math.nan
    k = below[0]
    if not np.all(np.isfinite(z[:k + 1])):
        return math.nan  # a divergence before the onset: not a thinning curve
    return float(forces[k])


def stability_map(formulation, closure, sigma, forces, v_As, host=None):
    """diverged[j, k] for v_A = v_As[j], F = forces[k] (bool), from actual solutions."""
    host = solve_host(sigma) if host is None else host
    div = np.zeros((len(v_As), len(forces)), dtype=bool)
    for j, v in enumerate(v_As):
        for k, F in enumerate(forces):
            try:
                solve_probe(sigma, v, F, closure, formulation, host=host)
            except DivergenceError:
                div[j, k] = True
    return div


def criterion_maps(formulation, closure, forces, v_As):
    """Frozen-memory margins on the (v_A, F) grid: short-time (M = v_A) and plateau (M = v_A f_c - 1)."""
    FF, VV = np.meshgrid(forces, v_As)
    short = stability_margin(FF, VV, closure, formulation)
    plateau = stability_margin(FF, VV, closure, formulation, memory=np.maximum(VV * F_C - 1.0, 0.0))
    return short, plateau


def delocalisation_check(sigma, v_A, formulation, closure="quadratic", factors=(0.9, 1.1),
                         host=None):
    """Probe long-time limit just below and above the predicted F_c: (F_c, [(F, phi_s(t_max), exact)])."""
    host = solve_host(sigma) if host is None else host
    Fc = delocalisation_force(sigma, v_A, formulation)
    rows = []
    for fac in factors:
        F = fac * Fc
        try:
            p = solve_probe(sigma, v_A, F, closure, formulation, host=host)
            rows.append((F, complex(p.phi_s[-1]), probe_plateau(sigma, v_A, F, formulation)))
        except DivergenceError:
            rows.append((F, None, probe_plateau(sigma, v_A, F, formulation)))
    return Fc, rows
