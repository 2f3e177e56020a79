"""Claims part "schematic model" (paper Sec. II A, Fig. 1, Eqs. 2-6): the text's statements about
Fig. 1 as tests on computed friction curves, and the stability condition nu_s > F (Eq. 5).

Fig. 1's v_A and sigma are not printed: the curves use v_A = 200 (the paper's Fig. 2 fit at
eps = 0.9) and sigma = -0.1, -0.05, -0.01, -0.001. The printed Eq. (2) diverges: that is one
error of the printed text (``printed_equation_claim``, where and how much). The text's claims
about Fig. 1 are judged on the reconstructed equation (``FIGURE_FORMULATION``, chosen in the MCT
section because it reproduces the text) and marked RECONSTRUCTED: "reproduced with the
reconstructed Eq. (2)", counted apart from the claims judged on the paper's own equations.
Each rule is yes / partly / no with the thresholds below, named after the paper's words.
"""
from __future__ import annotations

import math

import numpy as np

from microrheology.mct.equations import FIGURE_FORMULATION
from microrheology.mct.fig1_claims import ONSET_DROP, Curves, compute_curves, onset_force
from microrheology.report.claims.registry import PRINTED, RECONSTRUCTED, Claim

PART = "Schematic model"
V_A = 200.0  # Fig. 1's v_A is not printed: the paper's Fig. 2 fit at eps = 0.9
SIGMAS = (-0.1, -0.05, -0.01, -0.001)
FORCES = np.logspace(-2, 4, 31)
# "constant for small forces ... extends to forces of order unity"
PLATEAU_F = 0.3  # |zeta(F)/zeta(0.01) - 1| below PLATEAU_TOL for F <= PLATEAU_F
PLATEAU_TOL = 0.05
GLASS_FACTOR = 100.0  # "increases drastically": zeta(F_min) grows by more than this over the sigma set
# "starting around F ~ 1": the first F with zeta < ONSET_DROP zeta(F_min) (``fig1_claims``) ...
ONSET_AROUND = 3.0  # ... within a factor 3 of 1: yes; within ONSET_PARTLY: partly (say where)
ONSET_PARTLY = 10.0
# "approaches the limiting value zeta0 and remains there": flat last decade (max/min < 1 + BARE_FLAT) ...
BARE_FLAT = 0.1
BARE_NEAR = 0.1  # ... at zeta(F_max) < (1 + BARE_NEAR) zeta0: yes; below (1 + BARE_PARTLY) zeta0: partly
BARE_PARTLY = 0.5
# "a minimum around F ~ 100 and starts increasing": within half a decade of 100 (a decade: partly) ...
MIN_RANGE = (10 ** 1.5, 10 ** 2.5)
MIN_PARTLY = (10.0, 1000.0)
RISE_FACTOR = 2.0  # ... and zeta(F_max) > RISE_FACTOR zeta_min
EQUIV_F = 10.0  # "(a) and (b) almost equivalent in linear-response and thinning regimes"
EQUIV_TOL = 0.05
# Eq. (5): the memoryless probe, nu_s = (1 +- STABILITY_STEP) F on STABILITY_FORCES
STABILITY_FORCES = np.logspace(-2, 4, 25)
STABILITY_STEP = 0.01


def _worst(results):
    """(the worst verdict, details) of (verdict, detail) pairs."""
    order = {"no": 0, "partly": 1, "yes": 2}
    return min((v for v, _ in results), key=order.get), "; ".join(d for _, d in results)


def _graded(x, yes: tuple, partly: tuple) -> str:
    return "yes" if yes[0] <= x <= yes[1] else "partly" if partly[0] <= x <= partly[1] else "no"


def _plateau_and_glass(c: Curves, F) -> list:
    res = []
    for cl, zs in c.friction.items():
        for s, z in zs.items():
            m = F <= PLATEAU_F
            dev = np.nanmax(np.abs(z[m] / z[0] - 1)) if np.all(np.isfinite(z[m])) else math.inf
            res.append(("yes" if dev < PLATEAU_TOL else "no", f"{cl} {s:g}: {dev:.2g}"))
    out = [("plateau", f"constant friction up to $F\\approx {PLATEAU_F:g}$ (within {PLATEAU_TOL * 100:.0f}\\%)",
            *_worst(res))]
    res = []
    for cl, zs in c.friction.items():
        order = np.argsort(np.abs(np.array(c.sigmas)))[::-1]  # far -> near the transition
        z0 = np.array([zs[s][0] for s in c.sigmas])[order]
        good = np.all(np.isfinite(z0)) and np.all(np.diff(z0) > 0) and z0[-1] / z0[0] > GLASS_FACTOR
        res.append(("yes" if good else "no", f"{cl}: x{z0[-1] / z0[0]:.3g}"))
    out.append(("glass", f"linear-response friction grows drastically towards the transition (by $>{GLASS_FACTOR:g}$)",
                *_worst(res)))
    return out


def _thinning_and_bare(c: Curves, F) -> list:
    res = []
    for cl, zs in c.friction.items():
        for s, z in zs.items():
            Fo = onset_force(F, z)
            v = _graded(Fo, (1 / ONSET_AROUND, ONSET_AROUND), (1 / ONSET_PARTLY, ONSET_PARTLY)) if np.isfinite(Fo) else "no"
            res.append((v, f"{cl} {s:g}: {Fo:.2g}"))
    out = [("thinning", f"shear thinning starts around $F\\approx 1$ ({100 * (1 - ONSET_DROP):.0f}\\% drop within a factor"
            f" {ONSET_AROUND:g} of 1; partly within a factor {ONSET_PARTLY:g})", *_worst(res))]
    res = []
    for s, z in c.friction["linear"].items():
        last = z[F >= F[-1] / 10]
        if not (np.all(np.isfinite(last)) and last.max() / last.min() < 1 + BARE_FLAT):
            res.append(("no", f"{s:g}: not flat"))
            continue
        res.append((_graded(last[-1], (0, 1 + BARE_NEAR), (0, 1 + BARE_PARTLY)), f"{s:g}: {z[-1]:.3g}"))
    out.append(("bare", f"(a) $\\nu_s=1+F$: $\\zeta\\to\\zeta_0$ at large $F$ and stays there (within"
                f" {100 * BARE_NEAR:.0f}\\%; partly within {100 * BARE_PARTLY:.0f}\\%)", *_worst(res)))
    return out


def _minimum_and_equivalence(c: Curves, F) -> list:
    res = []
    for s, z in c.friction["quadratic"].items():
        if not np.all(np.isfinite(z)):
            res.append(("no", f"{s:g}: diverges"))
            continue
        k = int(np.argmin(z))
        v = _graded(F[k], MIN_RANGE, MIN_PARTLY) if z[-1] > RISE_FACTOR * z[k] else "no"
        res.append((v, f"{s:g}: min at {F[k]:.3g}, rise x{z[-1] / z[k]:.3g}"))
    out = [("minimum", "(b) $\\nu_s=1+F^2$: minimum near $F\\approx 100$, then a rise", *_worst(res))]
    res = []
    for s in c.sigmas:
        za, zb = c.friction["linear"][s], c.friction["quadratic"][s]
        m = F <= EQUIV_F
        dev = np.nanmax(np.abs(za[m] / zb[m] - 1)) if np.all(np.isfinite(za[m]) & np.isfinite(zb[m])) else math.inf
        res.append(("yes" if dev < EQUIV_TOL else "no", f"{s:g}: {dev:.2g}"))
    out.append(("equivalent", f"(a) and (b) agree for $F\\le {EQUIV_F:g}$ (within {EQUIV_TOL * 100:.0f}\\%)", *_worst(res)))
    return out


def fig1_verdicts(c: Curves) -> list[tuple[str, str, str, str]]:
    """The text's claims about Fig. 1 as (key, text, verdict, detail) for the curves of one
    formulation; verdicts yes / partly / no."""
    F = c.forces
    n_div = sum(int(np.isnan(z).sum()) for cl in c.friction.values() for z in cl.values())
    out = [("solvable", "a solution exists at every $F\\in[10^{-2},10^4]$ (no divergence)",
            "yes" if n_div == 0 else "no", f"{n_div} diverged points")]
    return out + _plateau_and_glass(c, F) + _thinning_and_bare(c, F) + _minimum_and_equivalence(c, F)


def shorten(detail: str, width: int = 60) -> str:
    """The leading "; "-separated parts of ``detail`` that fit in ``width`` characters, then \\ldots."""
    parts, out = detail.split("; "), []
    for p in parts:
        if len("; ".join(out + [p])) > width:
            return "; ".join(out) + "; \\ldots"
        out.append(p)
    return "; ".join(out)


def diverged_points(c: Curves) -> dict:
    """Per closure: (diverged points, points, smallest force where a sigma diverges or NaN)."""
    out = {}
    for cl, zs in c.friction.items():
        bad = [c.forces[~np.isfinite(z)] for z in zs.values()]
        first = min((float(b[0]) for b in bad if b.size), default=math.nan)
        out[cl] = (sum(int(b.size) for b in bad), sum(len(z) for z in zs.values()), first)
    return out


def printed_equation_claim(printed: Curves) -> Claim:
    """The printed Eq. (2) as one error of the text: where and how much its friction diverges."""
    div = diverged_points(printed)
    total = sum(d for d, _, _ in div.values())
    where = "; ".join(f"{cl} closure: {d} of {n} points, from $F={f:.2g}$" if d else f"{cl} closure: none"
                      for cl, (d, n, f) in div.items())
    return Claim("mct.printed-equation", PART, "Eq.~(2), Fig.~1",
                 "the probe equation as printed has a bounded solution on Fig.~1's forces",
                 f"diverges: {where}", "error",
                 f"$v_A={V_A:g}$ (not printed for Fig.~1: the Fig.~2 fit at $\\varepsilon=0.9$), $\\sigma="
                 + ", ".join(f"{x:g}" for x in SIGMAS) + "$, $F\\in[10^{-2},10^4]$;"
                 f" {total} diverged points; the report uses the reconstruction \\texttt{{{FIGURE_FORMULATION}}}"
                 " (Sec.~\\ref{sec:mct}), on which the Fig.~1 and Fig.~3 model claims are judged", PRINTED)


def fig1_claims(curves: dict, v_A: float = V_A, sigmas=SIGMAS) -> list[Claim]:
    """Fig. 1's claims judged on the reconstructed Eq. (2) (``FIGURE_FORMULATION``), marked
    RECONSTRUCTED; whether the solution exists is not a claim of the text (the printed equation's
    divergence is ``printed_equation_claim``)."""
    rule = (f"on the reconstructed Eq.~(2), $v_A={v_A:g}$, $\\sigma=" + ", ".join(f"{s:g}" for s in sigmas)
            + "$ (as the row above)")
    out = []
    for key, text, v, detail in fig1_verdicts(curves[FIGURE_FORMULATION]):
        if key == "solvable":
            continue
        out.append(Claim(f"mct.{key}", PART, "Sec.~II\\,A, Fig.~1", text, shorten(detail), v, rule, basis=RECONSTRUCTED))
    return out


def memoryless_probe_max(force: float, nu_s: float, t_max_factor: float = 50.0) -> tuple[float, float]:
    """(max_t |phi_s(t)|, the largest Re of the roots) of phi_s'' + nu_s phi_s' + (1 - iF) phi_s = 0,
    phi_s(0) = 1, phi_s'(0) = 0 (Eq. 2 without memory), on t up to t_max_factor / |Re lambda|."""
    d = np.sqrt(nu_s * nu_s - 4 * (1 - 1j * force) + 0j)
    l1, l2 = (-nu_s + d) / 2, (-nu_s - d) / 2
    rate = max(l1.real, l2.real)
    t = np.linspace(0.0, t_max_factor / max(abs(rate), 1e-3), 20001)
    phi = (l2 * np.exp(l1 * t) - l1 * np.exp(l2 * t)) / (l2 - l1)
    return float(np.abs(phi).max()), float(rate)


def stability_claim(diverged: int) -> Claim:
    """Eq. (5): nu_s > F keeps |phi_s| <= 1. Without memory (how the paper derives it) the condition
    is tested on both sides of nu_s = F; with memory, on the reconstructed Eq. (2) (``diverged``
    points of Fig. 1's curves at nu_s = 1 + F and 1 + F^2 > F; the printed one diverges)."""
    above = [memoryless_probe_max(F, (1 + STABILITY_STEP) * F) for F in STABILITY_FORCES]
    below = [memoryless_probe_max(F, (1 - STABILITY_STEP) * F) for F in STABILITY_FORCES]
    bounded = max(m for m, _ in above) <= 1 + 1e-9 and all(r < 0 for _, r in above)
    grows = all(r > 0 for _, r in below)
    verdict = "no" if not (bounded and grows) else "yes" if diverged == 0 else "partly"
    return Claim("mct.stability", PART, "Eq.~(5)", r"$\nu_s>F_{ex}$ assures $|\phi_s(t)|\le1$",
                 f"no memory: max $|\\phi_s|$ = {max(m for m, _ in above):.4f} at $\\nu_s={1 + STABILITY_STEP:g}F$,"
                 f" growing at $\\nu_s={1 - STABILITY_STEP:g}F$ for all {len(STABILITY_FORCES)} $F$; with memory,"
                 f" $v_A={V_A:g}$, $\\nu_s=1+F$ and $1+F^2$: {diverged} diverged points",
                 verdict, "$10^{-2}\\le F\\le10^4$; yes if the condition is exact without memory and the model"
                 " with memory (both closures) stays bounded wherever it holds, partly if only the former",
                 basis=RECONSTRUCTED)


def claims(_campaign=None) -> list[Claim]:
    hosts: dict = {}
    curves = {form: compute_curves(form, V_A, SIGMAS, FORCES, hosts) for form in ("printed", FIGURE_FORMULATION)}
    diverged = sum(d for d, _, _ in diverged_points(curves[FIGURE_FORMULATION]).values())
    return [printed_equation_claim(curves["printed"])] + fig1_claims(curves) + [stability_claim(diverged)]
