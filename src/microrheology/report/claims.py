"""The claims table: one row per claim of the paper's text, with our number and a computed verdict.

A row is ``(section, claim, our number, verdict, note)``; verdicts ``yes``, ``no``, ``partly``,
``open`` (our data cannot decide) and ``note`` (a number of ours, no claim). The thresholds that
turn prose into a test are stated in the rows. Besides the rows, the campaign's numbers for the
report: its cost, the small-force error budget, the host-drift comparison, the error-bar check
and the fits table. Frictions are in units of zeta0, forces in the paper's units.
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from microrheology import fit, kinetic, large_force, paths
from microrheology.campaign import plan as campaign_plan, point, tables
from microrheology.campaign import tasks as campaign_tasks
from microrheology.mct.equations import FIGURE_FORMULATION
from microrheology import drift as drift_model
from microrheology.mct import fig1_claims as evidence
from microrheology.paths import DATA_DIR
from microrheology.report import latex, references
from microrheology.simulator import SimulationParameters
from microrheology.system import M_INTRUDER

RESTITUTIONS = (0.9, 0.7, 0.1)
EPS_NAMES = {0.9: "Nine", 0.7: "Seven", 0.1: "One"}  # LaTeX macro names take letters only
MIN_FORCES_FOR_FIT = 6  # a (v_A, sigma) friction fit needs the plateau/thinning regime too
OWN_ERROR_RUNS = 10  # a point's own error sizes its runs from this many runs on (budget)
ERRCHECK_MIN_RUNS = 8  # state points with this many runs enter the error-bar check

CAMPAIGN_NUMBERS = latex.MacroFile(
    ("CampRuns", "CampCpuHours", "CampSimTime", "CampCollisions", "CampErrLarge", "CampHottest", "CampMissing",
     "CampCollRatioLow", "CampCollRatioHigh", "CampCollForceLow", "CampCollForceHigh", "CampCollRatioZero",
     "CampTcLow", "CampTcHigh", "CampFloorFraction", "CampOverFive"),
    {"CampMissing": r"all (no campaign data: run \texttt{make data})"}, "% no campaign data\n")
SMALL_FORCE_NUMBERS = latex.MacroFile(
    ("CampExtraRuns", "CampFiveMoreHours") + tuple(f"CampNoiseRatio{n}" for n in EPS_NAMES.values()))
COST_NUMBERS = latex.MacroFile(("CampCoreWallHours", "CampAllWallHours"))
DRIFT_NUMBERS = latex.MacroFile(
    ("DriftShareNineFive", "DriftShareNineFifty", "DriftShareNineLarge", "DriftShareOneFive",
     "DriftShareSevenFive", "DriftHostRatioNineFive", "DriftSmallBoxRatioNine", "DriftPooledSigma",
     "DriftResidualLow", "DriftResidualHigh"))
#: generated files that need campaign data, and their text without it
PLACEHOLDERS = {"campaign_numbers.tex": CAMPAIGN_NUMBERS.placeholder(),
                "small_force_numbers.tex": SMALL_FORCE_NUMBERS.placeholder(),
                "campaign_cost_numbers.tex": COST_NUMBERS.placeholder(),
                "drift_numbers.tex": DRIFT_NUMBERS.placeholder(),
                **{name: latex.NO_DATA for name in ("fits_table.tex", "small_force_budget.tex", "campaign_cost.tex",
                                                    "error_check.tex", "drift_table.tex")}}
NO_DATA_ROWS = [("Sim", "all simulation claims", "no campaign data", "open", "run \\texttt{make data}")]


def yesno(ok) -> str:
    return "yes" if ok else "no"


def shorten(detail: str, width: int = 80) -> str:
    """The leading "; "-separated parts of ``detail`` that fit in ``width`` characters, then \\ldots."""
    parts, out = detail.split("; "), []
    for p in parts:
        if len("; ".join(out + [p])) > width:
            return "; ".join(out) + "; \\ldots"
        out.append(p)
    return "; ".join(out)


# ----------------------------------------------------------------------------- campaign data
@dataclass
class Campaign:
    """The committed campaign: ``table`` (friction.csv rows), ``main`` (main-sweep rows per eps, eps
    with data only), ``fits`` (``fit.campaign_fits`` of correlators.csv), ``records`` (cached runs)."""

    table: list
    main: dict
    fits: dict
    records: list


def campaign_paths(data_dir: Path = DATA_DIR) -> tuple[Path, Path]:
    return data_dir / "campaign" / paths.TABLE_NAMES["friction"], data_dir / "campaign" / paths.TABLE_NAMES["correlators"]


def campaign_records(cache_dir: Path = paths.FULL_CACHE) -> list[dict]:
    """The valid cached runs of the full campaign plan, in plan order (``campaign_tasks.load_valid``)."""
    keys = dict.fromkeys(t.key() for tasks in campaign_plan.plan().values() for t in tasks)
    return [r for k in keys if (r := campaign_tasks.load_valid(cache_dir, k)) is not None]


def main_by_restitution(table) -> dict:
    return {eps: rows for eps in RESTITUTIONS if (rows := campaign_plan.main_sweep(table, eps))}


def load_campaign(data_dir: Path = DATA_DIR) -> Campaign:
    friction, correlators = campaign_paths(data_dir)
    table = tables.read_table(friction)
    return Campaign(table, main_by_restitution(table), fit.campaign_fits(correlators),
                    campaign_records(data_dir / "campaign" / "runs"))


def friction_points(rows) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(F, zeta, its error) of the rows with a finite positive friction."""
    sel = [r for r in rows if np.isfinite(r["friction"]) and r["friction"] > 0]
    return (np.array([r["force"] for r in sel]), np.array([r["friction"] for r in sel]),
            np.array([r["friction_error"] for r in sel]))


def friction_fit(rows, restitution: float):
    """``fit.fit_friction`` of one eps's main-sweep rows, started at the paper's (v_A, sigma);
    None with fewer than MIN_FORCES_FOR_FIT usable forces."""
    F, z, dz = friction_points(rows)
    if len(F) < MIN_FORCES_FOR_FIT:
        return None
    return fit.fit_friction(F, z, dz, p0=fit.PAPER_PARAMETERS[restitution])


# ----------------------------------------------------------------------------- model and theory
def mct_rows(v_A: float = 200.0, sigmas=(-0.1, -0.05, -0.01, -0.001), forces=np.logspace(-2, 4, 31)) -> list:
    """Fig. 1's claims on the report's formulation, with the printed Eq. (2)'s verdict as a note."""
    verdicts = {form: {key: (text, ok, detail) for key, text, ok, detail
                       in evidence.claims(evidence.compute_curves(form, v_A, sigmas, forces))}
                for form in (FIGURE_FORMULATION, "printed")}
    return [("MCT", text, shorten(detail), yesno(ok), f"printed Eq.~(2): {yesno(verdicts['printed'][key][1])}")
            for key, (text, ok, detail) in verdicts[FIGURE_FORMULATION].items()]


def kinetic_rows() -> list:
    y = np.logspace(-3, 5, 41)
    curves = [kinetic.friction(y * z0**2 / 4.0, z0, 4.0, 1.0) / z0 for z0 in (0.1, 1, 10, 50)]
    spread = float(np.max(np.ptp(np.array(curves), axis=0) / np.min(curves, axis=0)))
    big = np.array([1e6, 1e8])
    ratio = kinetic.friction(big, 1.0, 4.0, 1.0) / kinetic.friction_ballistic_limit(big, 1.0, 4.0, 1.0)
    return [("KT", r"$\zeta/\zeta_0$ collapses as a function of $F_{ex}/\zeta_0^2$", f"spread {spread:.0e}", "yes",
             "exact: depends on $F_{ex}m/(\\zeta_0^2l_0)$ only"),
            ("KT", r"ballistic limit $\zeta=\sqrt{2mF_{ex}/l_0}$, independent of $\zeta_0$",
             f"ratio {ratio[0]:.4f} at $y=10^6$", yesno(abs(ratio[0] - 1) < 0.01), ""),
            ("KT", r"free path $l_0=\rho^{-1}\sigma_{cr}$", "not a length", "no",
             r"code uses $l_0=1/(\rho\sigma_{cr})$, $\sigma_{cr}=2(R_0+R)$ in 2D")]


# ----------------------------------------------------------------------------- fits
def correlator_fit_rows(fits: dict) -> list:
    """Fit quality at F = 250 vs 1, and the fitted (sigma, v_A) against eps, per fit variant."""
    rows = []
    complete = all(e in fits for e in RESTITUTIONS)
    missing = [e for e in RESTITUTIONS if e not in fits]
    for name, label in (("two-parameter", "model time = simulation time"), ("time-scale", "free time scale")):
        if 0.9 not in fits:
            break
        f = fits[0.9][name]
        r1, r250 = f.rms_by_force[1.0], f.rms_by_force[250.0]
        scale = f", $s={f.time_scale:.2g}$" if name == "time-scale" else ""
        rows.append(("Fit", r"model fits $\phi_s$ well at $F_{ex}=250$, with deviations at $F_{ex}=1$ ($\varepsilon=0.9$)",
                     f"rms {r250:.3f} at 250, {r1:.3f} at 1 ({label}{scale})", yesno(r250 < r1 and r250 < 0.05),
                     "Re $\\phi_s$, $q=\\pi$ along $F$; yes if rms(250) $<$ rms(1) and $<0.05$"))
    for name in ("two-parameter", "time-scale"):
        s_fit = {e: fits[e][name].sigma for e in RESTITUTIONS if e in fits}
        v_fit = {e: fits[e][name].v_A for e in RESTITUTIONS if e in fits}
        txt = ", ".join(f"{s_fit[e]:.3g}$\\pm${fits[e][name].sigma_error:.1g}" for e in s_fit)
        ordered = complete and abs(s_fit[0.9]) < abs(s_fit[0.7]) < abs(s_fit[0.1])
        rows.append(("Fit", r"fitted $|\sigma|$ grows as $\varepsilon$ decreases (0.9, 0.7, 0.1)", f"{txt} ({name})",
                     yesno(ordered) if complete else "open", "paper: $-0.05, -0.09, -0.13$"
                     + (f"; no data for $\\varepsilon$={missing}" if missing else "")))
        rows.append(("Fit", r"fitted $v_A$ = 200, 300, 600 for $\varepsilon=0.9, 0.7, 0.1$",
                     ", ".join(f"{v_fit[e]:.3g}" for e in v_fit) + f" ({name})",
                     yesno(all(abs(math.log(v_fit[e] / fit.PAPER_PARAMETERS[e][0])) < math.log(1.5) for e in v_fit))
                     if complete else "open", "yes if within a factor 1.5 of the paper's"))
    return rows


def fits_table(c: Campaign) -> str:
    """Correlator fits (three variants) and the friction fit per eps, against the paper's values."""
    frows = []
    for eps in c.fits:
        ff = friction_fit(c.main.get(eps, []), eps)
        if ff is None:
            continue
        cells = []
        for name in ("two-parameter", "time-scale", "perpendicular"):
            f = c.fits[eps][name]
            cells.append(f"{f.v_A:.3g}, {f.sigma:.3g}" + (f", $s$={f.time_scale:.2g}" if name == "time-scale" else ""))
        frows.append(f"{eps} & " + " & ".join(cells) + f" & {ff.v_A:.3g}, {ff.sigma:.3g} ($\\chi^2$/dof {ff.chi2_per_dof:.2g})"
                     + f" & {fit.PAPER_PARAMETERS[eps][0]:g}, {fit.PAPER_PARAMETERS[eps][1]:g}\\\\")
    return latex.booktabs("llllll", r"$\varepsilon$ & $\phi_s$, $q\parallel F$ & $\phi_s$, $q\parallel F$, time scale"
                          r" & $\phi_s$, $q\perp F$ & friction & paper", frows)


# ----------------------------------------------------------------------------- friction curves
def collapse_row(main: dict) -> tuple:
    """Do the eps curves coincide for F >= 500 (max/min - 1 < 10 % at every such force)?"""
    spreads = []
    for F in sorted({r["force"] for r in main[0.9] if r["force"] >= 500}):
        z = [dict(zip(*friction_points(main[e])[:2])).get(F, math.nan) for e in main]
        spreads.append(np.nanmax(z) / np.nanmin(z) - 1)
    coll = float(np.max(spreads)) if spreads else math.nan
    return ("Sim", r"simulated $\zeta$ for $\varepsilon=0.9,0.7,0.1$ follow one curve for $F_{ex}\gtrsim500$",
            f"max spread {100 * coll:.0f}\\%", yesno(coll < 0.1) if len(main) == 3 else "open",
            "yes if max/min $-1<10\\%$ at every $F\\ge500$")


def minimum_row(main: dict) -> tuple:
    """The friction minimum over the resolved points (relative error <= 10 %); an unresolved point
    counts against it only 2 sigma below it (an argmin over 50 % error bars is noise)."""
    minima, below = {}, {}
    for eps in main:
        F, z, dz = friction_points(main[eps])
        ok = dz / z <= 0.1
        minima[eps] = F[ok][int(np.argmin(z[ok]))] if ok.any() else math.nan
        zmin = z[ok].min() if ok.any() else math.nan
        below[eps] = [f for f, zz, d in zip(F[~ok], z[~ok], dz[~ok]) if zz + 2 * d < zmin]
    ratio_min = max(minima.values()) / min(minima.values())
    significant = any(below.values())
    return ("Sim", r"the friction minimum is similar for all $\varepsilon$",
            ", ".join(f"$\\varepsilon={e}$: $F_{{min}}={minima[e]:g}$" for e in minima),
            yesno(ratio_min <= 2.5 and not significant) if len(main) == 3 else "open",
            "minimum over points with relative error $\\le10\\%$; yes if the minima lie within a factor 2.5 "
            "(one to two grid steps) and no less precise point lies $2\\sigma$ below"
            + ("; below: " + ", ".join(f"$\\varepsilon={e}$: $F=" + ",".join(f"{x:g}" for x in b) + "$"
                                       for e, b in below.items() if b) if significant else ""))


def plateau_row(main: dict) -> tuple:
    """Linear-response plateau: the two smallest forces with <= 10 % error agree within 2 sigma."""
    rel = {eps: [r["friction_error"] / r["friction"] for r in main[eps] if r["force"] <= 2 and r["friction"] > 0]
           for eps in main}
    worst = {e: (max(v) if v else math.inf) for e, v in rel.items()}
    plateau = {}
    for e in main:
        good = sorted((r for r in main[e] if r["friction"] > 0 and r["friction_error"] <= 0.1 * r["friction"]),
                      key=lambda r: r["force"])[:2]
        if len(good) == 2:
            a, b = good
            zs = (a["friction"] - b["friction"]) / math.hypot(a["friction_error"], b["friction_error"])
            zh = ((a["friction_host_frame"] - b["friction_host_frame"])
                  / math.hypot(a["friction_host_frame_error"], b["friction_host_frame_error"]))
            plateau[e] = (a["force"], b["force"], zs, zh)
    seen = {e: abs(p[2]) < 2 for e, p in plateau.items()}
    return ("Sim", r"a linear-response plateau at small forces, visible only for $\varepsilon=0.1$",
            "; ".join(f"$\\varepsilon={e:g}$: $\\zeta({p[0]:g})-\\zeta({p[1]:g})$ = {p[2]:+.1f}$\\sigma$"
                      f" (host frame {p[3]:+.1f}$\\sigma$)" for e, p in plateau.items())
            + "; rel.\\ error at $F\\le2$: " + ", ".join(f"{100 * worst[e]:.0f}\\%" for e in worst),
            ("yes" if seen.get(0.1) and not any(seen.get(e) for e in (0.9, 0.7)) else "no")
            if len(plateau) == 3 else "open",
            "plateau seen where the two smallest forces with $\\le10\\%$ error agree within $2\\sigma$;"
            " at $N=1000$ the small-force friction is set largely by the host's drift, Sec.~\\ref{sec:drift}:"
            " the lab friction is compressed toward $N\\zeta_0$ ($\\zeta\\approx\\zeta_h/(1+\\zeta_h/N_h\\zeta_0)$),"
            " so a flat lab friction close to $N\\zeta_0$ is no proof of linear response")


def large_force_exponent(F, z, dz, min_force: float = 500.0):
    """(slope, error) of a log-log fit of z(F) over F >= min_force, weighted by the relative errors
    (floored at 1e-3), the error scaled by sqrt(chi2/dof) when that exceeds 1; None below 3 points."""
    F, z, dz = (np.asarray(a, float) for a in (F, z, dz))
    m = F >= min_force
    if m.sum() < 3:
        return None
    w = 1.0 / np.maximum(dz[m] / z[m], 1e-3) ** 2
    A = np.vstack([np.log(F[m]), np.ones(m.sum())]).T
    cov = np.linalg.inv(A.T @ (A * w[:, None]))
    coef = cov @ (A.T @ (w * np.log(z[m])))
    resid = np.log(z[m]) - A @ coef
    chi2 = float(np.sum(w * resid**2) / max(m.sum() - 2, 1))
    return coef[0], math.sqrt(cov[0, 0] * max(chi2, 1.0))


def exponent_rows(main: dict) -> list:
    """zeta ~ sqrt(F) at large forces, in the lab and in the host frame."""
    expo, expo_host = {}, {}
    for eps in main:
        if (e := large_force_exponent(*friction_points(main[eps]))) is not None:
            expo[eps] = e
        big = [r for r in main[eps] if r["force"] >= 500 and r["friction_host_frame"] > 0]
        if (e := large_force_exponent([r["force"] for r in big], [r["friction_host_frame"] for r in big],
                                      [r["friction_host_frame_error"] for r in big])) is not None:
            expo_host[eps] = e
    rows = [("Sim", r"$\zeta\propto\sqrt{F_{ex}}$ at large forces",
             ", ".join(f"{a:.2f}$\\pm${b:.2f}" for a, b in expo.values()) + " ($F\\ge500$)",
             yesno(all(abs(a - 0.5) < max(2 * b, 0.05) for a, b in expo.values())),
             "exponent of a weighted log-log fit per $\\varepsilon$; yes if within $2\\sigma$ (or 0.05) of 1/2")]
    if expo_host:
        rows.append(("Ours", r"\ldots in the host frame (Sec.~\ref{sec:drift})",
                     ", ".join(f"{a:.2f}$\\pm${b:.2f}" for a, b in expo_host.values()) + " ($F\\ge500$)",
                     yesno(all(abs(a - 0.5) < max(2 * b, 0.05) for a, b in expo_host.values())),
                     "the drift share grows with $\\zeta$ and lowers the lab exponent; the host heats too"
                     " (Sec.~\\ref{sec:campaign})"))
    return rows


def justified_exponents(entries: list[dict]):
    """Local exponents of the justified N -> infinity limits of a ``large_force.limit_table``:
    (their forces, the mid forces, exponents, errors, the largest N used, (lowest, highest) force
    above the last justified one or None), or None below two justified limits."""
    lim = [(t["force"], t["justified"].intercept, t["justified"].intercept_error, max(t["sizes"]))
           for t in entries if t["justified"] is not None]
    if len(lim) < 2:
        return None
    F, z, dz, nmax = map(np.array, zip(*lim))
    x, s, e = large_force.local_exponent(F, z, dz)
    beyond = [t["force"] for t in entries if t["force"] > F[-1]]
    return F, x, s, e, int(nmax.max()), (min(beyond), max(beyond)) if beyond else None


def large_force_rows(table) -> list:
    """The large-force claims on the N -> infinity limit of the ``large_force`` sweep (phi 0.8,
    zeta0 1), where the data justify one (``large_force.justified_limit``: three or more sizes, two
    forms of the finite-size correction pass their chi^2 test and agree): the local exponent
    between the two largest such forces, and the force above which every local exponent of the
    limit is within 0.05 of 1/2. The verdict on the law is open while the justified limits stop
    below the largest force cached. Density and zeta0 are open: the sweep has neither in large
    boxes yet."""
    law, onset, missing = [], [], []
    for eps in (0.9, 0.1):
        ex = justified_exponents(large_force.limit_table(table, eps))
        if ex is None:
            missing.append(eps)
            continue
        F, x, s, e, nmax, beyond = ex
        law.append((eps, s[-1], e[-1], x[-1], nmax, beyond))
        close = np.abs(s - 0.5) <= 0.05
        tail = next((k for k in range(len(s)) if close[k:].all()), None)
        onset.append((eps, None if tail is None else F[tail], F[-1], s))
    label = r"$\zeta\propto\sqrt{F_{ex}}$ for $N\to\infty$ (Sec.~\ref{sec:large-force})"
    if not law:
        return [("Sim", label, "no limit justified by the sizes cached yet", "open",
                 "\\texttt{make data SWEEPS=large\\_force}; a limit needs three sizes and two forms of "
                 "the finite-size correction that fit and agree")]
    near = all(abs(a - 0.5) < max(2 * b, 0.05) for _, a, b, *_ in law)
    verdict = "open" if any(top is not None for *_, top in law) else yesno(near)
    detail = "; ".join(
        f"$\\varepsilon={eps}$: {a:.2f}$\\pm${b:.2f} at $F\\approx{f:.0f}$ ($N\\le{n}$"
        + (f"; none justified at $F={top[0]:g}$--{top[1]:g}" if top is not None else "") + ")"
        for eps, a, b, f, n, top in law) + "".join(
        f"; $\\varepsilon={eps}$: no limit justified (fewer than three sizes or no fitting form)" for eps in missing)
    rows = [("Sim", label, detail, verdict,
             "local exponent of the justified limit between its two largest forces; yes if within $2\\sigma$ "
             "(or 0.05) of 1/2; open while the limits stop below the largest force"),
            ("Ours", r"force above which $d\ln\zeta/d\ln F$ of the limit is within 0.05 of 1/2",
             "; ".join(f"$\\varepsilon={eps}$: " + (f"$F\\gtrsim{f0:g}$" if f0 is not None else
                       f"none up to $F={fmax:g}$ (" + ", ".join(f"{v:.2f}" for v in s) + ")")
                       for eps, f0, fmax, s in onset), "note", "on the justified limits only"),
            exponent_bound_row(table),
            bare_friction_limit_row(table)]
    return rows


def exponent_bound_row(table) -> tuple:
    """Beyond the justified limits (eps = 0.9): where the friction still falls with N, the limit is
    below the largest box, which bounds the N -> infinity exponent from above
    (``large_force.exponent_bounds``): no if every bound is below 0.45 by two standard errors,
    open otherwise or without bounds."""
    label = r"\ldots beyond the justified limits: upper bound on the exponent for $N\to\infty$"
    bounds = large_force.exponent_bounds(large_force.limit_table(table, 0.9))
    if not bounds:
        return ("Ours", label, "no force beyond the justified limits with a friction falling in $N$", "open",
                "needs a justified limit and larger forces in several boxes")
    detail = "; ".join(f"$F={b['from_force']:g}\\to{b['force']:g}$: $<${b['bound']:.2f}$\\pm${b['error']:.2f}"
                       f" ($N={b['size']}$)" for b in bounds)
    verdict = "no" if all(b["bound"] + 2 * b["error"] < 0.45 for b in bounds) else "open"
    return ("Ours", label, detail, verdict,
            "$\\varepsilon=0.9$; mean exponent from the largest justified limit to the largest box, where"
            " $\\zeta$ falls with $N$ at every step: an upper bound if the fall goes on (the heating only"
            " shrinks with $N$); no if every bound $+2\\sigma<0.45$")


def bare_friction_limit_row(table, bare_frictions=(0.5, 2.0)) -> tuple:
    """zeta at zeta0 = 0.5, 2 against zeta0 = 1 for N -> infinity (sweeps ``bare_friction`` at
    N = 1000, ``bare_friction_large`` and ``large_force``), on justified limits only: yes if every
    relative difference is within 10 % (the N = 1000 row's criterion), open where a limit is not
    justified on either side."""
    label = r"\ldots independent of $\zeta_0$, $N\to\infty$"
    ref = {t["force"]: t for t in large_force.limit_table(table, 0.9)}
    parts, diffs, missing = [], [], False
    for z0 in bare_frictions:
        for t in large_force.limit_table(table, 0.9, bare_friction=z0):
            r = ref.get(t["force"])
            if r is None or len(t["sizes"]) < 2:
                continue
            if t["justified"] is None or r["justified"] is None:
                missing = True
                n = max(t["sizes"])
                same = (f", $N={n}$: {100 * (t['friction'][-1] / r['friction'][r['sizes'].index(n)] - 1):+.1f}\\%"
                        if n in r["sizes"] else "")
                parts.append(f"$\\zeta_0={z0:g}$, $F={t['force']:g}$: no justified limit"
                             + ("" if t["justified"] is None else " at $\\zeta_0=1$") + same)
                continue
            a, b = t["justified"], r["justified"]
            d = a.intercept / b.intercept - 1
            err = abs(a.intercept / b.intercept) * math.hypot(a.intercept_error / a.intercept,
                                                                b.intercept_error / b.intercept)
            diffs.append((d, err))
            parts.append(f"$\\zeta_0={z0:g}$, $F={t['force']:g}$: {100 * d:+.0f}$\\pm${100 * err:.0f}\\%")
    if not parts:
        return ("Sim", label, "no large boxes at $\\zeta_0\\ne1$ yet", "open",
                "\\texttt{make data SWEEPS=bare\\_friction\\_large}")
    if any(abs(d) > 0.1 + 2 * e for d, e in diffs):
        verdict = "no"
    else:
        verdict = "open" if missing or not diffs else yesno(all(abs(d) < 0.1 for d, _ in diffs))
    return ("Sim", label, "; ".join(parts), verdict,
            "justified limits relative to $\\zeta_0=1$; no if one differs by more than 10\\% (by $2\\sigma$),"
            " yes if all are justified and within 10\\%; open otherwise")


DILUTE_PACKING_FRACTIONS = (0.05, 0.2)


def dilute_host_rows(table) -> list:
    """The dilute hosts in growing boxes (sweeps ``density`` at N = 1000 and ``dilute_host``): the
    large-force law's exponent on the justified N -> infinity limits at phi = 0.05, 0.2 and 0.8
    (the paper: independent of packing fraction), and per phi the friction a reader can quote for
    N -> infinity (``large_force.best_estimate``) against the paper's kinetic theory and the
    Boltzmann and Enskog drag on a cold host (``references.cold_host_frictions``)."""
    per_phi = {phi: large_force.limit_table(table, 0.9, packing_fraction=phi)
               for phi in DILUTE_PACKING_FRACTIONS + (point.PACKING_FRACTION,)}
    if not any(max(t["sizes"]) > campaign_plan.FULL.particles for phi in DILUTE_PACKING_FRACTIONS
               for t in per_phi[phi]):
        return []
    lim = {phi: {t["force"]: t["justified"] for t in entries if t["justified"] is not None}
           for phi, entries in per_phi.items()}
    two = {phi: limits for phi, limits in lim.items() if len(limits) >= 2}
    common = sorted(set.intersection(*(set(limits) for limits in two.values()))) if len(two) >= 2 else []
    expo = {}
    if len(common) >= 2:  # the mean exponent over the widest force range justified at every such phi
        f0, f1 = common[0], common[-1]
        for phi, limits in two.items():
            a, b, dl = limits[f0], limits[f1], math.log(f1 / f0)
            expo[phi] = (math.log(b.intercept / a.intercept) / dl,
                         math.hypot(a.intercept_error / a.intercept, b.intercept_error / b.intercept) / dl)
    differ = any(abs(expo[p][0] - expo[q][0]) > max(2 * math.hypot(expo[p][1], expo[q][1]), 0.05)
                 for p in expo for q in expo if p < q)
    verdict = "no" if differ else "yes" if len(expo) == len(per_phi) else "open"
    detail = ((f"$F={common[0]:g}\\to{common[-1]:g}$: " if expo else "")
              + "; ".join(f"$\\varphi={phi:g}$: " + (f"{expo[phi][0]:.2f}$\\pm${expo[phi][1]:.2f}" if phi in expo
                                                    else "no justified limits at two common forces") for phi in per_phi))
    rows = [("Sim", r"the large-force law is independent of packing fraction, $N\to\infty$", detail, verdict,
             "mean exponent between the smallest and largest force where every $\\varphi$ with two justified"
             " limits has one, $\\varepsilon=0.9$; no if two $\\varphi$ differ by more than $2\\sigma$ (and 0.05),"
             " yes if all three agree; open otherwise")]
    for phi in DILUTE_PACKING_FRACTIONS:
        parts = []
        for t in per_phi[phi]:
            if max(t["sizes"]) <= campaign_plan.FULL.particles:
                continue
            value, error, what = large_force.best_estimate(t)
            p = SimulationParameters(packing_fraction=phi, restitution=0.9, bare_friction=point.BARE_FRICTION,
                                     pulling_force=t["force"], particles=max(t["sizes"]))
            theory = " / ".join(f"{v:.3g}" for v in references.cold_host_frictions(p).values())
            what = what if what == "limit" else f"${what}$"
            parts.append(f"$F={t['force']:g}$: {value:.3g}$\\pm${error:.2g} ({what}) vs {theory}")
        if parts:
            rows.append(("Ours", rf"$\varphi={phi:g}$, large boxes: $\zeta$ vs kinetic theory / Boltzmann / Enskog",
                         "; ".join(parts), "note",
                         "simulated: the justified $N\\to\\infty$ limit (limit), else the largest box; theories"
                         " for a cold host; where the intruder still meets its own track ($\\nu/\\nu_B<0.9$,"
                         " Sec.~\\ref{sec:large-force}) the value is the track's"))
    return rows


def density_rows(table) -> list:
    """The large-force exponent at lower packing fractions (eps = 0.9, the density sweep's N = 1000)."""
    dens = {}
    for phi in (0.5, 0.2, 0.05):
        sel = [r for r in tables.select(table, packing_fraction=phi, restitution=0.9, bare_friction=point.BARE_FRICTION,
                                        particles=campaign_plan.FULL.particles) if np.isfinite(r["friction"])]
        if len(sel) >= 2:
            F, z = np.array([r["force"] for r in sel]), np.array([r["friction"] for r in sel])
            dens[phi] = float(np.polyfit(np.log(F), np.log(z), 1)[0])
    if not dens:
        return []
    return [("Sim", r"the large-force law is independent of packing fraction ($N=1000$)",
             ", ".join(f"$\\varphi={p:g}$: {e:.2f}" for p, e in dens.items()),
             yesno(all(abs(e - 0.5) < 0.1 for e in dens.values())),
             "log-log slope over $F=250\\ldots5000$, $\\varepsilon=0.9$; yes if within 0.1 of 1/2")]


def bare_friction_rows(table) -> list:
    """zeta at zeta0 = 0.5, 2 against zeta0 = 1 at large forces, in the lab and the host frame (the
    host's drift u/v ~ zeta/(zeta0 N) is larger for smaller zeta0)."""
    zdep = []
    for z0 in (0.5, 2.0):
        for F in (1000.0, 5000.0):
            a = tables.select(table, packing_fraction=point.PACKING_FRACTION, restitution=0.9, bare_friction=z0, force=F,
                              particles=campaign_plan.FULL.particles)
            b = tables.select(campaign_plan.main_sweep(table, 0.9), force=F)
            if a and b:
                zdep.append((z0, F, (a[0]["friction"] - b[0]["friction"]) / b[0]["friction"],
                             a[0]["friction_host_frame"] / b[0]["friction_host_frame"] - 1))
    if not zdep:
        return []
    return [("Sim", r"at large forces $\zeta$ is independent of $\zeta_0$",
             ", ".join(f"$\\zeta_0={z:g}$, $F={F:g}$: {100 * d:+.0f}\\%" for z, F, d, _ in zdep),
             yesno(all(abs(d) < 0.1 for _, _, d, _ in zdep)), "relative to $\\zeta_0=1$; yes if within 10\\%"),
            ("Ours", r"\ldots in the host frame, $\zeta_{\rm host}=F/(v-u)$ (Sec.~\ref{sec:drift})",
             ", ".join(f"$\\zeta_0={z:g}$, $F={F:g}$: {100 * h:+.0f}\\%" for z, F, _, h in zdep),
             yesno(all(abs(h) < 0.1 for *_, h in zdep)), "relative to $\\zeta_0=1$; yes if within 10\\%")]


def finite_size_rows(table) -> list:
    fs = []
    for F in (250.0, 5000.0):
        a = tables.select(campaign_plan.main_sweep(table, 0.9), force=F)
        b = tables.select(table, packing_fraction=point.PACKING_FRACTION, restitution=0.9, bare_friction=point.BARE_FRICTION, force=F, particles=4000)
        if a and b:
            fs.append((F, b[0]["friction"] / a[0]["friction"] - 1, a[0]["temperature"], b[0]["temperature"]))
    if not fs:
        return []
    return [("Ours", r"finite size: $N=4000$ vs $1000$ ($\varepsilon=0.9$)",
             "; ".join(f"$F={F:g}$: {100 * d:+.0f}\\%, $T$={t4:.3g} vs {t1:.3g}" for F, d, t1, t4 in fs),
             "note", "the intruder heats the host: $T$ at $F_{ex}=0$ is 1, not at large $F_{ex}$")]


# ----------------------------------------------------------------------------- host drift
def drift_share(row) -> float:
    """u/v: the host's drift over the intruder's velocity."""
    return row["host_velocity"] / row["intruder_velocity"]


def drift_comparisons(table) -> list[dict]:
    """The lab friction at another N (small box at SMALL_BOX_FORCE, N = 4000 at 250, 5000) against
    the drift model's prediction from the N = 1000 friction (zeta_host does not depend on N)."""
    pairs = [(eps, campaign_plan.SMALL_BOX_FORCE, campaign_plan.SMALL_BOX_PARTICLES) for eps in RESTITUTIONS]
    pairs += [(0.9, F, 4000) for F in (250.0, 5000.0)]
    out = []
    for eps, F, n_other in pairs:
        a = tables.select(campaign_plan.main_sweep(table, eps), force=F)
        b = tables.select(table, packing_fraction=point.PACKING_FRACTION, restitution=eps, bare_friction=point.BARE_FRICTION, force=F, particles=n_other)
        if a and b and a[0]["friction_host_frame"] > 0 and b[0]["friction"] > 0:
            zh, dzh = a[0]["friction_host_frame"], a[0]["friction_host_frame_error"]
            pred, dpred = drift_model.lab_friction(zh, dzh, F, n_other, 1.0)
            out.append(dict(eps=eps, F=F, n_other=n_other, ref=a[0], other=b[0], zh=zh, dzh=dzh,
                            share=drift_share(a[0]), zh2=b[0]["friction_host_frame"],
                            dzh2=b[0]["friction_host_frame_error"], pred=pred, dpred=dpred))
    return out


def drift_sigma(d: dict) -> float:
    """Measured minus predicted lab friction, in combined standard errors."""
    return (d["other"]["friction"] - d["pred"]) / math.hypot(d["other"]["friction_error"], d["dpred"])


def small_box(drift: list[dict]) -> list[dict]:
    return [d for d in drift if d["F"] == campaign_plan.SMALL_BOX_FORCE]


def drift_rows(drift: list[dict]) -> list:
    """Small box against N = 1000, and the drift model there (at large forces the host's heating
    dominates instead, so the model is tested at small force only)."""
    small = small_box(drift)
    if not small:
        return []
    pooled, resid = drift_residuals(small)
    verdict = "yes" if abs(pooled) < 2 else "partly" if all(abs(r) < 0.15 for r in resid) else "no"
    n = campaign_plan.SMALL_BOX_PARTICLES
    return [("Ours", rf"small box: $N={n}$ vs 1000 at $F_{{ex}}={campaign_plan.SMALL_BOX_FORCE:g}$",
             "; ".join(f"$\\varepsilon={d['eps']:g}$: {d['other']['friction']:.3g}$\\pm${d['other']['friction_error']:.2g}"
                       f" vs {d['ref']['friction']:.3g}$\\pm${d['ref']['friction_error']:.2g}" for d in small),
             yesno(all(abs(d["other"]["friction"] / d["ref"]["friction"] - 1) < 0.05 for d in small)),
             "same friction within 5\\%? (the lab friction depends on $N$ through the host drift, Sec.~\\ref{sec:drift})"),
            ("Ours", r"drift model at small force: $\zeta_{\rm host}=F/(v-u)$ independent of $N$",
             "; ".join(f"$\\varepsilon={d['eps']:g}$: {100 * r:+.0f}\\% ({drift_sigma(d):+.1f}$\\sigma$)"
                       for d, r in zip(small, resid)) + f"; pooled {pooled:+.1f}$\\sigma$",
             verdict,
             f"measured vs predicted lab friction at $N={n}$ (from $N=1000$); yes if the pooled "
             "deviation is within 2 standard errors, partly if not but every residual is below 15\\%")]


def drift_residuals(small: list[dict]) -> tuple[float, list[float]]:
    """(pooled deviation in standard errors, relative residuals) of the small-box predictions."""
    return (sum(drift_sigma(d) for d in small) / math.sqrt(len(small)),
            [d["other"]["friction"] / d["pred"] - 1 for d in small])


def drift_table(drift: list[dict]) -> str:
    if not drift:
        return "no finite-size data\n"
    pm = latex.value_error
    rows = [f"{d['eps']:g} & {d['F']:g} & {pm(d['ref']['friction'], d['ref']['friction_error'])} & "
            f"{100 * d['share']:.0f} & {pm(d['zh'], d['dzh'])} & {d['n_other']} & "
            f"{pm(d['other']['friction'], d['other']['friction_error'])} & {pm(d['pred'], d['dpred'])} & "
            f"{pm(d['zh2'], d['dzh2'])}\\\\" for d in drift]
    return latex.booktabs("lllllllll", r"$\varepsilon$ & $F_{ex}$ & $\zeta$, $N=1000$ & $u/v$ (\%) & $\zeta_{\rm host}$"
                          r" & $N$ & $\zeta$ at $N$ & predicted & $\zeta_{\rm host}$ at $N$", rows)


def drift_numbers(main: dict, drift: list[dict]) -> dict:
    """The drift share u/v along the N = 1000 curves, and the small-box numbers (``DRIFT_NUMBERS``)."""
    shares = {eps: {r["force"]: drift_share(r) for r in main.get(eps, []) if r["friction"] > 0}
              for eps in RESTITUTIONS}

    def share_at(eps, force):
        return f"{100 * shares[eps][force]:.0f}" if force in shares.get(eps, {}) else "--"

    nine = next((d for d in small_box(drift) if d["eps"] == 0.9), None)
    values = {"DriftShareNineFive": share_at(0.9, 5.0), "DriftShareNineFifty": share_at(0.9, 50.0),
              "DriftShareNineLarge": share_at(0.9, 5000.0), "DriftShareOneFive": share_at(0.1, 5.0),
              "DriftShareSevenFive": share_at(0.7, 5.0),
              "DriftHostRatioNineFive": f"{nine['zh'] / nine['ref']['friction']:.2g}" if nine else "--",
              "DriftSmallBoxRatioNine": f"{nine['other']['friction'] / nine['ref']['friction']:.2g}" if nine else "--",
              "DriftPooledSigma": "--", "DriftResidualLow": "--", "DriftResidualHigh": "--"}
    if small := small_box(drift):
        pooled, resid = drift_residuals(small)
        values.update(DriftPooledSigma=f"{pooled:.1f}", DriftResidualLow=f"{100 * min(resid):.0f}",
                      DriftResidualHigh=f"{100 * max(resid):.0f}")
    return values


# ----------------------------------------------------------------------------- runs of the campaign
def runs_at(records, restitution: float, force: float) -> list[dict]:
    """Runs of the main sweep at one (eps, F)."""
    return [r for r in campaign_plan.main_sweep_records(records, restitution) if r["parameters"]["pulling_force"] == force]


def small_force_rows(main: dict, records) -> list:
    """Small-force friction (F = 5) against eps at host T = 1, with the intruder's temperature."""
    def intruder_temperature(eps, force):  # from the velocity variance across the force
        v = [M_INTRUDER * r["summary"]["intruder_vy_variance"] for r in runs_at(records, eps, force)]
        return float(np.mean(v)) if v else math.nan

    small = []
    for eps in sorted(main, reverse=True):
        r = [x for x in main[eps] if x["force"] == 5.0]
        if r:
            small.append((eps, r[0]["friction"], r[0]["friction_error"], r[0]["driving_temperature"],
                          intruder_temperature(eps, 5.0)))
    if len(small) != 3:
        return []
    falls = small[0][1] > small[1][1] > small[2][1]
    return [("Ours", r"small-force friction ($F_{ex}=5$) against $\varepsilon$ at host $T=1$",
             "; ".join(f"$\\varepsilon={e}$: {z:.3g}$\\pm${dz:.2g} ($T_{{\\rm dr}}$={td:.3g}, intruder $T$={ti:.3g})"
                       for e, z, dz, td, ti in small),
             "note", ("falls" if falls else "does not fall monotonically")
             + " with decreasing $\\varepsilon$ (the paper's fitted $v_A$ grows); every disk, the intruder "
             "too, is kicked at $T_{\\rm dr}$, but the intruder is only slightly hotter than the host")]


def low_density_rows(table) -> list:
    """Largest simulated force at phi = 0.05, 0.2 and N = 1000 against kinetic theory, Boltzmann and
    Enskog drag (50:50 host of radii 1, 1.25; intruder radius 2, mass 4; ``dilute_host_rows`` for
    the large boxes)."""
    rows = []
    for phi in (0.05, 0.2):
        sel = [r for r in tables.select(table, packing_fraction=phi, restitution=0.9, bare_friction=point.BARE_FRICTION,
                                        particles=campaign_plan.FULL.particles) if np.isfinite(r["friction"])]
        if not sel:
            continue
        n = 1.0 / (np.pi * (0.5 * 1.0 + 0.5 * 1.5625) / phi)  # phi / mean disk area
        l0 = kinetic.free_path([n / 2, n / 2], 2.0, [1.0, 1.25])
        kap = kinetic.boltzmann_kappa([n / 2, n / 2], [1.0, 1.25], [1.0, 25 / 16], 2.0, 4.0, 0.9)
        mean_d, mean_d2 = 0.5 * (2.0 + 2.5), 0.5 * (4.0 + 6.25)  # contact values (Jenkins-Mancini)
        chi = [kinetic.contact_value_jenkins_mancini(phi, 4.0, d, mean_d, mean_d2) for d in (2.0, 2.5)]
        kap_e = kinetic.boltzmann_kappa([n / 2, n / 2], [1.0, 1.25], [1.0, 25 / 16], 2.0, 4.0, 0.9, chi)
        r = sel[-1]
        kt = kinetic.friction(r["force"], 1.0, 4.0, l0)
        bz = kinetic.boltzmann_friction(r["force"], kap, 1.0)
        en = kinetic.boltzmann_friction(r["force"], kap_e, 1.0)
        rows.append(("Ours", rf"$\varphi={phi:g}$, $F={r['force']:g}$, $N=1000$: simulated $\zeta$ vs kinetic theory / Boltzmann / Enskog",
                     f"{r['friction']:.3g} vs {kt:.3g} / {bz:.3g} / {en:.3g}", "note",
                     f"sim/KT {r['friction'] / kt:.2f}, sim/Boltzmann {r['friction'] / bz:.2f}, sim/Enskog {r['friction'] / en:.2f};"
                     f" host $T$={r['temperature']:.3g} (not cold: the intruder heats the $N=1000$ box)"))
    return rows


def calibration_collision_rate(restitution: float, data_dir: Path = DATA_DIR) -> float:
    """Collision rate per particle at F = 0 from the driving calibration at phi = 0.8."""
    c = json.loads((data_dir / "calibration" / f"phi0.8_eps{restitution:g}_zeta1_xs0.5_dt0.02_tc1e-05.json").read_text())
    return float(np.mean([it["collision_rate_per_particle"] for it in c["iterations"]]))


def campaign_numbers(c: Campaign, data_dir: Path = DATA_DIR) -> dict:
    """Size, cost and precision of the campaign (``CAMPAIGN_NUMBERS``)."""
    recs, main = c.records, c.main
    missing = [e for e in RESTITUTIONS if e not in c.fits]

    def summaries(eps, force):
        return [r["summary"] for r in runs_at(recs, eps, force)]

    def coll_rate(eps, force):
        v = [s["collision_rate_per_particle"] for s in summaries(eps, force)]
        return float(np.mean(v)) if v else math.nan

    def tc_frac(eps, force):
        v = [r["summary"]["tc_fraction"] for r in recs if r["parameters"]["restitution"] == eps
             and r["parameters"]["pulling_force"] == force and r["parameters"]["packing_fraction"] == point.PACKING_FRACTION]
        return float(np.mean(v)) if v else math.nan

    big_err = max((r["friction_error"] / r["friction"] for rs in main.values() for r in rs
                   if r["force"] >= 50 and r["friction"] > 0), default=math.nan)
    hot = max((r["temperature"] for rs in main.values() for r in rs), default=math.nan)
    over = []  # state points at F >= 1 whose friction error is still above 5 percent
    for eps, rs in main.items():
        pts = [f"{r['force']:g} ({100 * r['friction_error'] / r['friction']:.0f}\\%)" for r in rs
               if r["force"] >= 1 and r["friction"] > 0 and r["friction_error"] / r["friction"] > 0.05]
        if pts:
            over.append(f"$\\varepsilon={eps:g}$: $F_{{ex}}=$ " + ", ".join(pts))
    # resting-contact floor: largest fraction of collisions it raised in any eps = 0.1 run
    floor_frac = max((r["summary"].get("floor_collisions", 0) / r["summary"]["collisions"] for r in recs
                      if r["parameters"]["restitution"] == 0.1 and r["summary"]["collisions"]), default=math.nan)
    both = [f for f in campaign_plan.FORCES if np.isfinite(coll_rate(0.1, f) / coll_rate(0.9, f))]
    f_lo, f_hi = (min(both), max(both)) if both else (math.nan, math.nan)
    ratio_lo = coll_rate(0.1, f_lo) / coll_rate(0.9, f_lo) if both else math.nan
    ratio_hi = coll_rate(0.1, f_hi) / coll_rate(0.9, f_hi) if both else math.nan
    zero = calibration_collision_rate(0.1, data_dir) / calibration_collision_rate(0.9, data_dir)
    return {
        "CampRuns": len(recs), "CampCpuHours": f"{sum(r['wall_seconds'] for r in recs) / 3600:.2f}",
        "CampSimTime": f"{sum(r['summary']['simulated_time'] for r in recs):.3g}",
        "CampCollisions": f"{sum(r['summary']['collisions'] for r in recs):.3g}",
        "CampErrLarge": f"{100 * big_err:.1f}", "CampHottest": f"{hot:.3g}",
        "CampMissing": ", ".join(str(e) for e in missing) if missing else "none",
        "CampCollRatioLow": f"{ratio_lo:.2g}", "CampCollRatioHigh": f"{ratio_hi:.2g}",
        "CampCollForceLow": f"{f_lo:g}", "CampCollForceHigh": f"{f_hi:g}", "CampCollRatioZero": f"{zero:.2g}",
        "CampTcLow": f"{tc_frac(0.1, f_lo):.2g}", "CampTcHigh": f"{tc_frac(0.1, f_hi):.2g}",
        "CampFloorFraction": f"{floor_frac:.2g}", "CampOverFive": "; ".join(over) if over else "none",
    }


def small_force_budget(c: Campaign) -> tuple[list[str], float]:
    """What 5 percent friction errors at 1 <= F <= 50 would cost (error ~ T^-1/2): table rows and
    the CPU hours still needed.

    A point's own error sizes its runs once it rests on OWN_ERROR_RUNS runs or more (the scatter
    of n run means fixes the error to 1/sqrt(2(n-1)), 24 % at n = 10); below that linear response
    does: the velocity noise sigma_v^2 T with <v> = F/zeta gives T_5(F) = T_5(F_ref)(F_ref/F)^2,
    from the nearest larger force F_ref whose own error is trusted (where the friction has not
    thinned; sigma_v^2 T falls with F, so the nearest force is the better reference)."""
    rows, more_total = [], 0.0
    for eps in RESTITUTIONS:
        points = sorted((r for r in c.main.get(eps, []) if r["friction"] > 0), key=lambda r: r["force"])
        runs = {r["force"]: runs_at(c.records, eps, r["force"]) for r in points}
        trusted = {r["force"]: r for r in points if len(runs[r["force"]]) >= OWN_ERROR_RUNS}
        for r in points:
            if not (1 <= r["force"] <= 50):
                continue
            e = r["friction_error"] / r["friction"]
            need = r["simulated_time"] * (e / 0.05) ** 2
            ref_force = None if r["force"] in trusted else min((f for f in trusted if f > r["force"]), default=None)
            linear = None
            if ref_force is not None:
                ref = trusted[ref_force]
                need_ref = ref["simulated_time"] * (ref["friction_error"] / ref["friction"] / 0.05) ** 2
                linear = need_ref * (ref_force / r["force"]) ** 2
            # cost per time unit: the point's own runs, or for the linear-response rows those at F_ref
            cost_runs = runs[ref_force] if linear else runs[r["force"]]
            cpu_per_t = (sum(x["wall_seconds"] for x in cost_runs)
                         / sum(x["summary"]["simulated_time"] for x in cost_runs))
            more = max(0.0, (linear or need) - r["simulated_time"]) * cpu_per_t / 3600
            more_total += more
            rows.append(f"{eps:g} & {r['force']:g} & {len(runs[r['force']])} & {r['friction']:.3g}"
                        f" & {100 * e:.1f} & {latex.sci_math(r['simulated_time'])} & {latex.sci_math(need)}"
                        f" & {(latex.sci_math(linear) + f' ({ref_force:g})') if linear else '--'} & {more:.2g}\\\\")
    return rows, more_total


def small_force_budget_table(rows: list[str]) -> str:
    return latex.booktabs("lllllllll", r"$\varepsilon$ & $F_{ex}$ & runs & $\zeta$ & error (\%) & time simulated"
                          r" & time for 5\% & lin.\ resp.\ ($F_{\rm ref}$) & CPU h more", rows)


def small_force_numbers(c: Campaign, more_hours: float) -> dict:
    """Extra small-force runs, CPU hours to 5 percent, and the velocity noise sigma_v^2 T at F = 2
    over F = 5 per eps (``SMALL_FORCE_NUMBERS``)."""
    def noise(eps, force):  # (error of <v>)^2 x simulated time
        r = [x for x in c.main.get(eps, []) if x["force"] == force]
        return r[0]["intruder_velocity_error"] ** 2 * r[0]["simulated_time"] if r else math.nan

    extra = sum(1 for r in c.records if r["seed"] > 100 and r["parameters"]["packing_fraction"] == point.PACKING_FRACTION)
    return {"CampExtraRuns": extra, "CampFiveMoreHours": f"{more_hours:.2g}",
            **{f"CampNoiseRatio{name}": f"{noise(eps, 2.0) / noise(eps, 5.0):.2f}" for eps, name in EPS_NAMES.items()}}


def campaign_cost(records, plan=None, workers: int = 2) -> tuple[str, dict]:
    """CPU hours of ``make data`` by sweep, cached and still to run (``campaign_plan.plan_status``), as a
    table, and the wall hours on ``workers`` cores of the core sweeps and of all (``COST_NUMBERS``)."""
    plan = campaign_plan.plan() if plan is None else plan
    status = campaign_plan.plan_status(plan, records)
    rows, core, all_cpu, all_left = [], 0.0, 0.0, 0.0
    for name, tasks in plan.items():
        rows_ = [r for r in status if r["sweep"] == name]
        cpu = 3600 * sum(r["cpu_hours"] for r in rows_)
        left = 3600 * sum(r["cpu_hours_left"] for r in rows_)
        all_cpu += cpu
        all_left += left
        if name in campaign_plan.CORE_SWEEPS:
            core += cpu + left
        rows.append(f"{latex.tt(name)} & {len(tasks)} & {sum(r['cached'] for r in rows_)} & {cpu / 3600:.2f}"
                    f" & {left / 3600:.3g}\\\\")
    rows.append(rf"\midrule all & {sum(r['planned'] for r in status)} & {sum(r['cached'] for r in status)} & "
                rf"{all_cpu / 3600:.2f} & {all_left / 3600:.3g}\\")
    table = latex.booktabs("lrrrr", r"sweep & runs planned & cached & CPU h (cached) & CPU h to finish", rows)
    return table, {"CampCoreWallHours": f"{core / 3600 / workers:.2g}",
                   "CampAllWallHours": f"{(all_cpu + all_left) / 3600 / workers:.3g}"}


def error_check(records) -> str:
    """Each run's batch-means error of <v> against the scatter of <v> between the runs of one state
    point (same length), for points with ERRCHECK_MIN_RUNS runs or more; then pooled over the main
    sweep's points with two runs at F >= 50, one degree of freedom each."""
    def groups(recs):  # steady runs along x, by state point and run length
        out = {}
        for r in recs:
            q = r["parameters"]
            if tables.steady_state(r) and q.get("pull_slope", 0.0) == 0.0:
                out.setdefault((q["packing_fraction"], q["restitution"], q["bare_friction"], q["pulling_force"],
                                q["particles"], q["duration"]), []).append(r["summary"])
        return out

    rows = []
    for (_, eps, _, f, n, dur), ss in sorted(groups(records).items()):
        if len(ss) < ERRCHECK_MIN_RUNS:
            continue
        v = np.array([x["intruder_velocity"] for x in ss])
        be = np.array([x["intruder_velocity_error"] for x in ss])
        ratio = float(np.std(v, ddof=1) / np.sqrt(np.mean(be ** 2)))
        spread = 1.0 / math.sqrt(2.0 * (len(v) - 1))  # relative standard error of a sample std
        rows.append(f"{eps:g} & {f:g} & {n} & {len(v)} & {dur:g} & {ratio:.2f} $\\pm$ {ratio * spread:.2f}\\\\")
    pooled = [(np.var([x["intruder_velocity"] for x in ss], ddof=1),
               np.mean([x["intruder_velocity_error"] ** 2 for x in ss]), dur)
              for (_, _, _, f, _, dur), ss in groups(campaign_plan.main_sweep_records(records)).items() if len(ss) == 2 and f >= 50]
    if pooled:
        ratio = float(np.sqrt(np.mean([a / b for a, b, _ in pooled])))
        durs = sorted({d for _, _, d in pooled})
        rows.append(rf"\midrule all & $\ge50$ & 1000 & 2 each, {len(pooled)} points & "
                    rf"{durs[0]:g}--{durs[-1]:g} & "
                    rf"{ratio:.2f} $\pm$ {ratio / math.sqrt(2.0 * len(pooled)):.2f} (pooled)\\")
    return latex.booktabs("llllll", r"$\varepsilon$ & $F_{ex}$ & $N$ & runs & time units per run"
                          r" & scatter / batch-means error", rows)


# ----------------------------------------------------------------------------- the table
VERDICTS = ("yes", "no", "partly", "open", "note")


def claims_table(rows) -> str:
    body = [f"{sec} & {claim} & {number} & \\textbf{{{verdict}}} & {note}\\\\" for sec, claim, number, verdict, note in rows]
    return latex.longtable(r"p{0.07\textwidth}p{0.33\textwidth}p{0.25\textwidth}p{0.06\textwidth}p{0.2\textwidth}",
                           "part & claim of the paper & our number & verdict & note", body)


def verdict_counts(rows) -> dict:
    """Macros ``\\ClaimsYes`` ... ``\\ClaimsNote``: the number of rows per verdict."""
    return {f"Claims{v.capitalize()}": sum(r[3] == v for r in rows) for v in VERDICTS}
