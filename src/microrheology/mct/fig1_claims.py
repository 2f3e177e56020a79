"""Evidence for the formulation question: stability maps, F_c checks, and the paper's Fig. 1 claims.

Each claim of the paper's text about Fig. 1 is a function of the computed friction curves that
returns (verdict, detail); the thresholds that turn the prose into a test are stated here, once.
Units as in ``correlators`` (zeta in zeta0, F in the paper's units).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from microrheology.mct.correlators import DivergenceError, solve_host, solve_probe
from microrheology.mct.equations import F_C, delocalisation_force, probe_plateau
from microrheology.mct.stability import stability_margin

# thresholds that make the text testable (quoted in the report)
PLATEAU_F = 0.3  # "constant for small forces ... extends to forces of order unity"
PLATEAU_TOL = 0.05  # |zeta(F)/zeta(0.01) - 1| below this for F <= PLATEAU_F
ONSET_DROP = 0.9  # thinning onset: first F with zeta < ONSET_DROP * zeta(F_min)
ONSET_RANGE = (0.1, 10.0)  # "starting around F ~ 1": onset within a decade of 1
BARE_TOL = 0.5  # "approaches zeta0 and remains there": zeta(F_max) < 1 + BARE_TOL, flat last decade
MIN_RANGE = (10 ** 1.5, 10 ** 2.5)  # "minimum around F ~ 100": within half a decade of 100
RISE_FACTOR = 2.0  # "starts increasing": zeta(F_max) > RISE_FACTOR * zeta_min
EQUIV_F = 10.0  # "(a) and (b) almost equivalent in linear-response and thinning regimes"
EQUIV_TOL = 0.05
GLASS_FACTOR = 100.0  # "increases drastically": zeta(F_min) grows by > this over the sigma set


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


def _all(results):
    ok = all(r for r, _ in results)
    return ok, "; ".join(d for _, d in results)


def claims(c: Curves):
    """The text's claims about Fig. 1 as (key, text, verdict, detail) for one formulation."""
    F, out = c.forces, []
    n_div = sum(int(np.isnan(z).sum()) for cl in c.friction.values() for z in cl.values())
    out.append(("solvable", "a solution exists at every $F\\in[10^{-2},10^4]$ (no divergence)",
                n_div == 0, f"{n_div} diverged points"))
    res = []
    for cl, zs in c.friction.items():
        for s, z in zs.items():
            m = F <= PLATEAU_F
            dev = np.nanmax(np.abs(z[m] / z[0] - 1)) if np.all(np.isfinite(z[m])) else math.inf
            res.append((dev < PLATEAU_TOL, f"{cl} {s:g}: {dev:.2g}"))
    ok, det = _all(res)
    out.append(("plateau", f"constant friction up to $F\\approx {PLATEAU_F:g}$ (within "
                f"{PLATEAU_TOL * 100:.0f}\\%)", ok, det))
    res = []
    for cl, zs in c.friction.items():
        z0 = np.array([zs[s][0] for s in c.sigmas])
        order = np.argsort(np.abs(np.array(c.sigmas)))[::-1]  # far -> near the transition
        z0 = z0[order]
        good = np.all(np.isfinite(z0)) and np.all(np.diff(z0) > 0) and z0[-1] / z0[0] > GLASS_FACTOR
        res.append((bool(good), f"{cl}: x{z0[-1] / z0[0]:.3g}"))
    ok, det = _all(res)
    out.append(("glass", "linear-response friction grows drastically towards the transition",
                ok, det))
    res = []
    for cl, zs in c.friction.items():
        for s, z in zs.items():
            Fo = onset_force(F, z)
            res.append((ONSET_RANGE[0] <= Fo <= ONSET_RANGE[1], f"{cl} {s:g}: {Fo:.2g}"))
    ok, det = _all(res)
    out.append(("thinning", "shear thinning starts around $F\\approx 1$ (10\\% drop within "
                "$0.1\\le F\\le 10$)", ok, det))
    res = []
    for s, z in c.friction["linear"].items():
        last = z[F >= F[-1] / 10]
        good = np.all(np.isfinite(last)) and last[-1] < 1 + BARE_TOL and last.max() / last.min() < 1 + BARE_TOL
        res.append((bool(good), f"{s:g}: {z[-1]:.3g}"))
    ok, det = _all(res)
    out.append(("bare", "(a) $\\nu_s=1+F$: $\\zeta\\to\\zeta_0$ at large $F$ and stays there", ok, det))
    res = []
    for s, z in c.friction["quadratic"].items():
        if np.all(np.isfinite(z)):
            k = int(np.argmin(z))
            good = MIN_RANGE[0] <= F[k] <= MIN_RANGE[1] and z[-1] > RISE_FACTOR * z[k]
            res.append((bool(good), f"{s:g}: min at {F[k]:.3g}, rise x{z[-1] / z[k]:.3g}"))
        else:
            res.append((False, f"{s:g}: diverges"))
    ok, det = _all(res)
    out.append(("minimum", "(b) $\\nu_s=1+F^2$: minimum near $F\\approx 100$, then a rise", ok, det))
    res = []
    for s in c.sigmas:
        za, zb = c.friction["linear"][s], c.friction["quadratic"][s]
        m = F <= EQUIV_F
        dev = np.nanmax(np.abs(za[m] / zb[m] - 1)) if np.all(np.isfinite(za[m]) & np.isfinite(zb[m])) else math.inf
        res.append((dev < EQUIV_TOL, f"{s:g}: {dev:.2g}"))
    ok, det = _all(res)
    out.append(("equivalent", f"(a) and (b) agree for $F\\le {EQUIV_F:g}$ (within {EQUIV_TOL * 100:.0f}\\%)",
                ok, det))
    return out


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
