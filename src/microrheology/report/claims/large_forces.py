"""Claims part "large forces" (paper Secs. I, II B and III: zeta ~ sqrt(F) for F >> 1, independent of
packing fraction and of zeta0, exact for dilute hosts).

The paper's three large-force claims are judged once each, on the paper's system (``claims.track``:
the stationary tilted N -> infinity limits); the dilute law on the dilute boxes whose intruder
meets an undisturbed host (nu/nu_B >= NU_RATIO_MIN, ``dilute_host``). Every other system, the
campaign's N = 1000 box, the host frame and the pull along x for N -> infinity (sweeps
``large_force``, ``dilute_host``, ``bare_friction_large``), gives "own" rows beside them. One
crossover for every row (``track.paper_crossover``); a law is judged above it, never inside it.
An N -> infinity limit is used where ``large_force.justified_limit`` accepts it on stationary
state points.
"""
from __future__ import annotations

import math

import numpy as np

from microrheology import dilute_host, large_force
from microrheology.campaign import reader as campaign_data
from microrheology.report.claims import margins, track
from microrheology.report.claims.data import combine, log_slope, stationary, unstationary_note
from microrheology.report.claims.margins import Estimate
from microrheology.report.claims.registry import OWN, Claim
from microrheology.report.claims.track import SQRT_TOL, paper_crossover
from microrheology.report.references import cold_host_frictions
from microrheology.simulator import SimulationParameters

PART = "Large forces"
EXPONENT_FORCE = 500.0  # N = 1000: the log-log fit over the forces >= this that every eps has
#: "independent of zeta0" in one box (own rows): within 10 %, about what a = 0.1 (the sqrt rows'
#: tolerance) gives between zeta0 = 1 and 0.5 or 2 (2^0.1 - 1 = 7 %)
ZETA0_TOL = 0.1
NU_RATIO_MIN = dilute_host.UNDISTURBED_RATE  # a dilute box meets an undisturbed host
DILUTE = campaign_data.DILUTE_HOST.packing_fractions
#: the restitution of every row but the large-force sweep's own (density, zeta0, dilute hosts)
EPS = campaign_data.REFERENCE_RESTITUTION
DENSITY_WINDOW = (1000.0, 5000.0)  # N = 1000: the forces every density has (own row)
PREFACTOR_TOL = 0.1  # a theory's prefactor "is" the simulation's within 10 %


def near_half(exponent: float, error: float, tolerance: float = SQRT_TOL) -> margins.Margin:
    """The margin of |exponent - 1/2| < tolerance (``margins.within``)."""
    return margins.within(Estimate(exponent, error), 0.5, tolerance)  # own rows: one box or one limit


def limits(table, eps: float = EPS, **kw) -> list[dict]:
    """``large_force.limit_table`` of the stationary state points."""
    return large_force.limit_table(stationary(table), eps, **kw)


def box_exponents(entries, size: int, f0: float, f1: float):
    """(exponent, error) of one box size between forces f0 and f1; None if either is missing."""
    z = {t["force"]: (t["friction"][t["sizes"].index(size)], t["error"][t["sizes"].index(size)])
         for t in entries if size in t["sizes"]}
    if f0 not in z or f1 not in z:
        return None
    (a, da), (b, db) = z[f0], z[f1]
    dl = math.log(f1 / f0)
    return math.log(b / a) / dl, math.hypot(da / a, db / b) / dl


def justified_exponents(entries, min_force: float = 0.0):
    """Local exponents of the justified limits at F >= min_force: (forces, mids, exponents, errors), or None."""
    lim = [(t["force"], t["justified"].intercept, t["justified"].intercept_error) for t in entries
           if t["justified"] is not None and t["force"] >= min_force]
    if len(lim) < 2:
        return None
    F, z, dz = map(np.array, zip(*lim))
    return (F, *large_force.local_exponent(F, z, dz))


def law_in_window(entries, cross) -> tuple[str, str]:
    """The sqrt law above the crossover for one eps: (verdict, detail). On justified limits above
    F_x if there are two; else on the largest box: its local exponent between the two largest
    forces, and the exponent over the three largest forces against N (rising: the finite size
    lowers it)."""
    if cross is None:  # no box reaches 1/2: judge the three largest forces of the box with the most
        top = max({n for t in entries for n in t["sizes"]}, key=lambda n: (sum(n in t["sizes"] for t in entries), n))
        fx = sorted(t["force"] for t in entries if top in t["sizes"])[-3:][0]
    else:
        fx, top = cross
    just = justified_exponents(entries, fx)
    if just is not None:
        _, _, s, e = just
        m = near_half(s[-1], e[-1])
        return m.verdict, f"justified limits above $F={fx:g}$: {s[-1]:.2f}$\\pm${e[-1]:.2f}, {m.text('|s-1/2|<')}"
    forces = sorted(t["force"] for t in entries if t["force"] >= fx and top in t["sizes"])[-3:]
    if len(forces) < 3:
        return "open", f"fewer than three forces above $F_x={fx:g}$ in $N={top}$"
    s_top = box_exponents(entries, top, forces[-2], forces[-1])
    sizes = sorted({n for t in entries for n in t["sizes"] if box_exponents(entries, n, forces[0], forces[-1])})
    window = [box_exponents(entries, n, forces[0], forces[-1])[0] for n in sizes]
    rising = len(window) >= 2 and all(np.diff(window) > 0)
    m = near_half(*s_top).verdict
    verdict = ("partly" if m == "yes" and rising else "no" if m == "no" and not rising and len(window) >= 2 else "open")
    where = f"above $F_x={fx:g}$" if cross else "(crossover not passed in any box)"
    return verdict, (f"no justified limit {where}; $N={top}$: {s_top[0]:.3f}$\\pm${s_top[1]:.3f}"
                     f" ($F={forces[-2]:g}\\to{forces[-1]:g}$); $F={forces[0]:g}\\to{forces[-1]:g}$: "
                     + ", ".join(f"{x:.2f}" for x in window) + " for $N=" + ", ".join(map(str, sizes)) + "$")


def shared_cross(table, entries) -> tuple[float, int] | None:
    """(F_x of ``paper_crossover``, the box of ``entries`` with the most forces): the one crossover,
    applied to another system's boxes."""
    px = paper_crossover(table)
    sizes = {n for t in entries for n in t["sizes"]}
    if px is None or not sizes:
        return None
    return px[0], max(sizes, key=lambda n: (sum(n in t["sizes"] for t in entries), n))


def sqrt_law_claims(table) -> list[Claim]:
    """zeta ~ sqrt(F) for N -> infinity (each restitution of the large_force sweep), and the force
    above which the justified limits' local exponent is within SQRT_TOL of 1/2 (a note)."""
    per, parts, onset = {}, [], []
    for eps in campaign_data.LARGE_FORCE.restitutions:
        entries = limits(table, eps)
        if not entries:
            continue
        cross = shared_cross(table, entries)
        per[eps] = law_in_window(entries, cross)
        just = justified_exponents(entries)
        crossing = (f"justified limits end at $F={just[0][-1]:g}$ ({just[2][-1]:.2f}$\\pm${just[3][-1]:.2f}); "
                    if just else "")
        parts.append(f"$\\varepsilon={eps}$: {crossing}{per[eps][1]}")
        if just is not None:
            close = np.abs(just[2] - 0.5) <= SQRT_TOL
            tail = next((k for k in range(len(close)) if close[k:].all()), None)
            onset.append(f"$\\varepsilon={eps}$: " + (f"$F\\gtrsim{just[0][tail]:g}$" if tail is not None else
                         f"none up to $F={just[0][-1]:g}$ (" + ", ".join(f"{v:.2f}" for v in just[2]) + ")"))
    if not per:
        return [Claim("lf.sqrt-axial", PART, "--", r"$\zeta\propto\sqrt{F_{ex}}$, $N\to\infty$, pulled along $x$",
                      "no large-box runs cached", "open", r"\texttt{make data SWEEPS=large\_force}", OWN)]
    rows = [Claim("lf.sqrt-axial", PART, "Sec.~\\ref{sec:large-force}", r"$\zeta\propto\sqrt{F_{ex}}$, $N\to\infty$,"
                  r" pulled along $x$ (the intruder meets its own track)", "; ".join(parts) + unstationary_note(
                      [r for r in table if r["packing_fraction"] == campaign_data.PACKING_FRACTION
                       and r["force"] >= min(campaign_data.LARGE_FORCE.forces)
                       and r["bare_friction"] == campaign_data.BARE_FRICTION
                       and r["particles"] > campaign_data.FULL.particles
                       and campaign_data.axial(r["pull_slope"])]),
                  combine(v for v, _ in per.values()),
                  "above the crossover $F_x$ of the paper's system (tilted limits; else the three largest forces):"
                  f" on justified limits, the margin of $|s-1/2|<{SQRT_TOL:g}$; partly if only"
                  " the largest box is near 1/2 (two largest forces) and the exponent over the three largest forces"
                  " rises with $N$; no if neither, in two boxes or more; open otherwise", OWN)]
    if onset:
        rows.append(Claim("lf.onset", PART, "--",
                          r"force above which $d\ln\zeta/d\ln F$ of the limit is within 0.05 of 1/2",
                          "; ".join(onset), "note", "on the justified limits only", OWN))
    return rows + exponent_bound_claims(table)


def exponent_bound_claims(table) -> list[Claim]:
    """An upper bound on the N -> infinity exponent from a justified limit above the crossover to a
    larger force whose friction still falls with N (``large_force.exponent_bounds``); none without
    such a limit (a bound from inside the crossover is below 1/2 whatever the asymptote)."""
    entries = limits(table, EPS)
    cross = shared_cross(table, entries)
    bounds = large_force.exponent_bounds([t for t in entries if t["force"] >= cross[0]]) if cross else []
    if not bounds:
        return []
    return [Claim("lf.bound", PART, "--", r"upper bound on the exponent for $N\to\infty$ above the crossover",
                  "; ".join(f"$F={b['from_force']:g}\\to{b['force']:g}$: $<${b['bound']:.2f}$\\pm${b['error']:.2f}"
                            f" ($N={b['size']}$)" for b in bounds),
                  "no" if all(b["bound"] + 2 * b["error"] < 0.5 - SQRT_TOL for b in bounds) else "open",
                  f"$\\varepsilon={EPS:g}$, from the largest justified limit above $F_x={cross[0]:g}$; no if every"
                  f" bound"
                  f" $+2\\sigma<{0.5 - SQRT_TOL:g}$", OWN)]


def zeta0_difference(t, r) -> tuple[float, float, str]:
    """(relative difference, error, what) of the friction at another zeta0 (entry t) against zeta0 = 1
    (entry r) at one force: the justified limits, else the largest box both have (error NaN)."""
    if t["justified"] is not None and r["justified"] is not None:
        a, b = t["justified"], r["justified"]
        return (a.intercept / b.intercept - 1, abs(a.intercept / b.intercept) * math.hypot(
            a.intercept_error / a.intercept, b.intercept_error / b.intercept), "limit")
    common = sorted(set(t["sizes"]) & set(r["sizes"]))
    n = common[-1]
    return t["friction"][t["sizes"].index(n)] / r["friction"][r["sizes"].index(n)] - 1, math.nan, f"N={n}"


def zeta0_infinite_claim(table) -> list[Claim]:
    """zeta at zeta0 = 0.5, 2 against zeta0 = 1 for N -> infinity, judged above the crossover:
    yes if every such force has justified limits within ZETA0_TOL, no if one differs by more (by
    2 sigma), partly if only the largest boxes agree there; the crossover's numbers beside it."""
    ref = {t["force"]: t for t in limits(table, EPS)}
    cross = shared_cross(table, list(ref.values()))
    parts, above = [], []
    for z0 in campaign_data.BARE_FRICTION_LARGE.bare_frictions:
        for t in limits(table, EPS, bare_friction=z0):
            r = ref.get(t["force"])
            if r is None or len(t["sizes"]) < 2:
                continue
            d, e, what = zeta0_difference(t, r)
            inside = cross is None or t["force"] < cross[0]
            parts.append(f"$\\zeta_0={z0:g}$, $F={t['force']:g}$: {100 * d:+.1f}"
                         + (f"$\\pm${100 * e:.1f}" if math.isfinite(e) else "") + f"\\% ({what}"
                         + (", crossover)" if inside else ")"))
            if not inside:
                above.append((d, e, what))
    if not parts:
        return []
    if not above:
        verdict = "open"
    elif any(w == "limit" and abs(d) > ZETA0_TOL + 2 * e for d, e, w in above):
        verdict = "no"
    elif all(abs(d) < ZETA0_TOL for d, _, _ in above):
        verdict = "yes" if all(w == "limit" for *_, w in above) else "partly"
    else:
        verdict = "no" if all(w == "limit" for *_, w in above) else "open"
    return [Claim("lf.zeta0-axial", PART, "--", r"\ldots independent of $\zeta_0$, $N\to\infty$, pulled along $x$",
                  "; ".join(parts), verdict,
                  f"relative to $\\zeta_0=1$ above the crossover ($F_x={cross[0]:g}$): yes if justified limits agree"
                  f" within"
                  f" {100 * ZETA0_TOL:.0f}\\%, no if one differs by more ($2\\sigma$), partly if only the largest"
                  f" boxes agree"
                  if cross else "no crossover resolved", OWN)]


def zeta0_small_box_claims(table) -> list[Claim]:
    """zeta at zeta0 = 0.5, 2 against zeta0 = 1 at N = 1000, in the lab and the host frame (the
    host's drift u/v ~ zeta/(zeta0 N) is larger for smaller zeta0)."""
    zdep = []
    for z0 in campaign_data.FULL.bare_frictions:
        for F in campaign_data.FULL.large_forces:
            a = stationary(campaign_data.select(table, packing_fraction=campaign_data.PACKING_FRACTION,
                                                restitution=EPS, bare_friction=z0, force=F,
                                                particles=campaign_data.FULL.particles))
            b = stationary(campaign_data.select(campaign_data.main_sweep(table, EPS), force=F))
            if a and b:
                zdep.append((z0, F, a[0]["friction"] / b[0]["friction"] - 1,
                             a[0]["friction_host_frame"] / b[0]["friction_host_frame"] - 1))
    if not zdep:
        return []
    rule = f"relative to $\\zeta_0=1$; yes if within {100 * ZETA0_TOL:.0f}\\%"
    return [Claim("lf.zeta0-1000", PART, "--", r"\ldots independent of $\zeta_0$ in the campaign's $N=1000$ box",
                  ", ".join(f"$\\zeta_0={z:g}$, $F={F:g}$: {100 * d:+.0f}\\%" for z, F, d, _ in zdep),
                  "yes" if all(abs(d) < ZETA0_TOL for _, _, d, _ in zdep) else "no", rule, OWN),
            Claim("lf.zeta0-1000-host", PART, "Sec.~\\ref{sec:drift}",
                  r"\ldots in the host frame, $\zeta_{\rm host}=F/(v-u)$",
                  ", ".join(f"$\\zeta_0={z:g}$, $F={F:g}$: {100 * h:+.0f}\\%" for z, F, _, h in zdep),
                  "yes" if all(abs(h) < ZETA0_TOL for *_, h in zdep) else "no", rule, OWN)]


def density_small_box_claim(table) -> list[Claim]:
    """Own row: the exponent at every density the data have (eps = 0.9, N = 1000), between the
    forces of DENSITY_WINDOW, with where that window lies against the shared crossover; no if two
    densities differ by more than 2 sigma and SQRT_TOL, yes otherwise (the heated N = 1000 boxes
    are not the paper's system)."""
    expo = {}
    for phi in sorted({r["packing_fraction"] for r in table}, reverse=True):
        sel = {r["force"]: r for r in stationary(campaign_data.select(table, packing_fraction=phi, restitution=EPS,
               bare_friction=campaign_data.BARE_FRICTION, particles=campaign_data.FULL.particles))}
        f0, f1 = DENSITY_WINDOW
        if f0 in sel and f1 in sel:
            a, b, dl = sel[f0], sel[f1], math.log(f1 / f0)
            expo[phi] = (math.log(b["friction"] / a["friction"]) / dl,
                         math.hypot(a["friction_error"] / a["friction"], b["friction_error"] / b["friction"]) / dl)
    if len(expo) < 2:
        return []
    differ = any(abs(expo[p][0] - expo[q][0]) > max(2 * math.hypot(expo[p][1], expo[q][1]), SQRT_TOL)
                 for p in expo for q in expo if p < q)
    cross = paper_crossover(table)
    where = ("no crossover resolved" if cross is None else "inside the crossover" if DENSITY_WINDOW[0] < cross[0]
             else "above the crossover") + (f" ($F_x={cross[0]:g}$)" if cross else "")
    return [Claim("lf.density-1000", PART, "--", r"\ldots independent of packing fraction in the $N=1000$ boxes",
                  ", ".join(f"$\\varphi={p:g}$: {e:.2f}$\\pm${d:.2f}" for p, (e, d) in expo.items()),
                  "no" if differ else "yes",
                  f"exponent $F={DENSITY_WINDOW[0]:g}\\to{DENSITY_WINDOW[1]:g}$, {where}, $\\varepsilon={EPS:g}$; the"
                  f" dilute"
                  f" $N=1000$ boxes are hot (Sec.~\\ref{{sec:large-force}}); no if two $\\varphi$ differ by more than"
                  f" $2\\sigma$ and {SQRT_TOL:g}", OWN)]


def rate_ratios(records) -> dict:
    """nu/nu_B per (phi, F, N) of eps = EPS, zeta0 = 1, pulled along x (``dilute_host.rate_ratios``)."""
    return {(k.packing_fraction, k.force, k.particles): v.mean
            for k, v in dilute_host.rate_ratios(records).items() if k.is_axial()}


def undisturbed_values(table, records, phi: float) -> dict:
    """Per force: (value, error, what) of the dilute host's friction where its intruder meets an
    undisturbed host: the justified limit over the boxes with nu/nu_B >= NU_RATIO_MIN (three or
    more), else the largest box if it has that ratio; forces with neither are left out."""
    ratio = rate_ratios(records)
    ok = [r for r in table if ratio.get((r["packing_fraction"], r["force"], r["particles"]), 0.0) >= NU_RATIO_MIN]
    full = {t["force"]: t for t in limits(table, EPS, packing_fraction=phi)}
    out = {}
    for t in limits(ok, EPS, packing_fraction=phi):
        if t["justified"] is not None:
            out[t["force"]] = (t["justified"].intercept, t["justified"].intercept_error, "limit")
    for f, t in full.items():
        n = max(t["sizes"])
        if f not in out and ratio.get((phi, f, n), 0.0) >= NU_RATIO_MIN:
            k = t["sizes"].index(n)
            out[f] = (float(t["friction"][k]), float(t["error"][k]), f"N={n}")
    return dict(sorted(out.items()))


def undisturbed_sys(table, records, phi: float) -> dict:
    """Per force of ``undisturbed_values``: the systematic error of its value, the spread between the
    extrapolation forms for a limit (``large_force.limit_estimate``), 0 for a single box."""
    ratio = rate_ratios(records)
    ok = [r for r in table if ratio.get((r["packing_fraction"], r["force"], r["particles"]), 0.0) >= NU_RATIO_MIN]
    sys = {t["force"]: t["estimate"].sys for t in limits(ok, EPS, packing_fraction=phi)
           if t["justified"] is not None and t["estimate"] is not None}
    return {f: (sys.get(f, 0.0) if w == "limit" else 0.0)
            for f, (_, _, w) in undisturbed_values(table, records, phi).items()}


def _large_boxes(table, phi: float) -> list:
    """The rows along x at ``phi`` (eps 0.9, zeta0 1) in boxes larger than the campaign's N = 1000."""
    return [r for r in campaign_data.select(table, packing_fraction=phi, restitution=EPS,
                                            bare_friction=campaign_data.BARE_FRICTION)
            if r["particles"] > campaign_data.FULL.particles]


def two_force_exponent(values: dict, f0: float, f1: float) -> tuple[float, float]:
    (a, da, _), (b, db, _) = values[f0], values[f1]
    dl = math.log(f1 / f0)
    return math.log(b / a) / dl, math.hypot(da / a, db / b) / dl


def density_infinite_claim(table, records) -> list[Claim]:
    """The large-force law against density for N -> infinity, above phi = 0.8's crossover: the dense
    host on justified limits, the dilute ones on ``undisturbed_values``; open without two common
    forces above the crossover."""
    dense = limits(table, EPS)
    if not any(max(t["sizes"]) > campaign_data.FULL.particles for t in dense):
        return []
    cross = paper_crossover(table)
    values = {campaign_data.PACKING_FRACTION: {t["force"]: (t["justified"].intercept, t["justified"].intercept_error,
                                                            "limit")
                                               for t in dense if t["justified"] is not None}}
    values.update({phi: undisturbed_values(table, records, phi) for phi in DILUTE})
    fx = cross[0] if cross else math.inf
    common = sorted(set.intersection(*(set(f for f in v if f >= fx) for v in values.values())))
    parts = [f"$\\varphi={phi:g}$: " + (", ".join(f"$F={f:g}$ ({w})" for f, (_, _, w) in v.items()) or "none")
             for phi, v in values.items()]
    if len(common) < 2:
        return [Claim("lf.density-axial", PART, "--",
                      r"\ldots independent of packing fraction, $N\to\infty$, pulled along $x$",
                      "values for $N\\to\\infty$: " + "; ".join(parts), "open",
                      f"needs two forces above the crossover ($F_x={fx:g}$) with a justified limit at every $\\varphi$"
                      f" (dilute: over boxes with $\\nu/\\nu_B\\ge{NU_RATIO_MIN:g}$, else the largest such box)", OWN)]
    expo = {phi: two_force_exponent(v, common[0], common[-1]) for phi, v in values.items()}
    differ = any(abs(expo[p][0] - expo[q][0]) > max(2 * math.hypot(expo[p][1], expo[q][1]), SQRT_TOL)
                 for p in expo for q in expo if p < q)
    return [Claim("lf.density-axial", PART, "--",
                  r"\ldots independent of packing fraction, $N\to\infty$, pulled along $x$",
                  f"$F={common[0]:g}\\to{common[-1]:g}$: " + ", ".join(f"$\\varphi={p:g}$: {e:.2f}$\\pm${d:.2f}"
                                                                       for p, (e, d) in expo.items()),
                  "no" if differ else "yes",
                  f"above the crossover; no if two $\\varphi$ differ by more than $2\\sigma$ and {SQRT_TOL:g}", OWN)]


def theory_exponent(phi: float, f0: float, f1: float, n: int, which: str) -> float:
    z = [cold_host_frictions(SimulationParameters(packing_fraction=phi, restitution=EPS, force=f,
                                                  particles=n))[which] for f in (f0, f1)]
    return math.log(z[1] / z[0]) / math.log(f1 / f0)


def dilute_law_claim(table, records, phi: float = DILUTE[0]) -> list[Claim]:
    """"For dilute systems we derive a square-root law exactly": the law (the simulated exponent over
    the widest window with an undisturbed host against the paper's kinetic theory's over the same
    window, margin rule with SQRT_TOL) and the prefactor (the simulated friction against the paper's
    kinetic theory, within PREFACTOR_TOL) judged separately: yes if both hold, partly if one, no if
    neither; at the threshold if the law is, the prefactor deciding nothing on its own."""
    values = undisturbed_values(table, records, phi)
    if len(values) < 2:
        return []
    f0, f1 = min(values), max(values)
    e, de = two_force_exponent(values, f0, f1)
    n = max(t["sizes"][-1] for t in limits(table, EPS, packing_fraction=phi))
    th = {w: theory_exponent(phi, f0, f1, n, w) for w in ("kinetic theory", "Boltzmann")}
    ratio = [values[f][0] / cold_host_frictions(SimulationParameters(packing_fraction=phi, restitution=EPS,
             force=f, particles=n))["kinetic theory"] for f in (f0, f1)]
    prefactor = all(abs(r - 1) < PREFACTOR_TOL for r in ratio)
    # the law decides between the two verdicts the prefactor leaves (margin rule)
    sys = undisturbed_sys(table, records, phi)  # the forms' spread at each end, in quadrature
    de_sys = math.hypot(sys[f0] / values[f0][0], sys[f1] / values[f1][0]) / math.log(f1 / f0)
    law = margins.within(Estimate(e, de, de_sys),
                         th["kinetic theory"], SQRT_TOL, good="yes" if prefactor else "partly",
                         bad="partly" if prefactor else "no")
    verdict = law.verdict
    return [Claim("lf.dilute-law", PART, "Sec.~III, abstract", r"for dilute systems $\zeta\propto\sqrt{F_{ex}}$ exactly"
                  r" (the paper's kinetic theory)",
                  f"$\\varphi={phi:g}$, $F={f0:g}\\to{f1:g}$ ({values[f0][2]}, {values[f1][2]}): exponent"
                  f" {law.estimate.text()}"
                  f" vs Boltzmann {th['Boltzmann']:.3f}, kinetic theory {th['kinetic theory']:.3f}; simulated/kinetic"
                  f" theory {ratio[0]:.2f}, {ratio[1]:.2f}; the law: {law.text('|s-s_{KT}|<')}"
                  + unstationary_note(_large_boxes(table, phi)), verdict,
                  f"host undisturbed ($\\nu/\\nu_B\\ge{NU_RATIO_MIN:g}$); the law: exponent within {SQRT_TOL:g} of the"
                  f" paper's"
                  f" kinetic theory's (same window, cold host; margin rule); the prefactor: within"
                  f" {100 * PREFACTOR_TOL:.0f}\\% of"
                  " the kinetic theory's; yes if both hold, partly if one, no if neither; the Boltzmann drag (our"
                  " extension)"
                  " beside it")]


def sqrt_small_box_claims(main: dict) -> list[Claim]:
    """Own rows: zeta ~ sqrt(F) in the N = 1000 box (lab and host frame), each eps fitted over the
    same forces (>= EXPONENT_FORCE, stationary at every eps), so that no eps is judged on a
    window the others lack."""
    sets = [{r["force"] for r in stationary(main[eps]) if r["force"] >= EXPONENT_FORCE and r["friction"] > 0}
            for eps in main]
    common = sorted(set.intersection(*sets)) if sets else []
    expo, expo_host = {}, {}
    for eps in main:
        big = [r for r in stationary(main[eps]) if r["force"] in common]
        for key, out in (("friction", expo), ("friction_host_frame", expo_host)):
            if (e := log_slope([r["force"] for r in big], [r[key] for r in big], [r[key + "_error"] for r in big])):
                out[eps] = e

    def verdict(values):
        return combine(near_half(a, b).verdict for a, b in values)

    def number(values):
        return ", ".join(f"$\\varepsilon={e:g}$: {a:.3f}$\\pm${b:.3f} ({near_half(a, b).verdict})"
                         for e, (a, b) in values.items())
    window = f"$F={common[0]:g}$--{common[-1]:g}" if common else "no common forces"
    rule = (f"weighted log-log fit per $\\varepsilon$ over the same forces ({window}); margin of"
            f" $|s-1/2|<{SQRT_TOL:g}$; the heated $N=1000$ box is not the paper's system")
    rows = [Claim("lf.sqrt-1000", PART, "--", r"$\zeta\propto\sqrt{F_{ex}}$ in the campaign's $N=1000$ box",
                  number(expo), verdict(expo.values()), rule, OWN)] if expo else []
    if expo_host:
        rows.append(Claim("lf.sqrt-1000-host", PART, "Sec.~\\ref{sec:drift}", r"\ldots in the host frame",
                          number(expo_host), verdict(expo_host.values()),
                          rule + "; the drift share grows with $\\zeta$ and lowers the lab exponent;"
                          " the host heats too",
                          OWN))
    return rows


def dilute_theory_notes(table) -> list[Claim]:
    """Per dilute phi, the friction a reader can quote for N -> infinity (``large_force.best_estimate``)
    against the paper's kinetic theory and the Boltzmann and Enskog drag on a cold host."""
    rows = []
    for phi in DILUTE:
        parts = []
        for t in limits(table, EPS, packing_fraction=phi):
            if max(t["sizes"]) <= campaign_data.FULL.particles:
                continue
            value, error, what = large_force.best_estimate(t)
            p = SimulationParameters(packing_fraction=phi, restitution=EPS, bare_friction=campaign_data.BARE_FRICTION,
                                     force=t["force"], particles=max(t["sizes"]))
            theory = " / ".join(f"{v:.3g}" for v in cold_host_frictions(p).values())
            where = what if what == "limit" else f"${what}$"
            parts.append(f"$F={t['force']:g}$: {value:.3g}$\\pm${error:.2g} ({where}) vs {theory}")
        if parts:
            rows.append(Claim(f"lf.dilute-theories.{phi:g}", PART, "--",
                              rf"$\varphi={phi:g}$, large boxes: $\zeta$ vs kinetic theory / Boltzmann / Enskog",
                              "; ".join(parts) + unstationary_note(_large_boxes(table, phi)), "note",
                              "simulated: the justified $N\\to\\infty$ limit (limit), else the"
                              " largest box; theories for a cold host; where the intruder still meets its own track"
                              f" ($\\nu/\\nu_B<{NU_RATIO_MIN:g}$, Sec.~\\ref{{sec:large-force}}) the value is the"
                              f" track's", OWN))
    return rows


def dilute_small_box_notes(table) -> list[Claim]:
    """Largest simulated force at phi = 0.05, 0.2 and N = 1000 against the cold-host theories (the
    box is hot: the intruder heats N = 1000 disks)."""
    rows = []
    for phi in DILUTE:
        sel = [r for r in campaign_data.select(table, packing_fraction=phi, restitution=EPS,
                                               bare_friction=campaign_data.BARE_FRICTION,
                                               particles=campaign_data.FULL.particles) if np.isfinite(r["friction"])]
        if not sel:
            continue
        r = sel[-1]
        th = cold_host_frictions(SimulationParameters(packing_fraction=phi, restitution=EPS, force=r["force"],
                                                      particles=campaign_data.FULL.particles))
        kt, bz, en = th["kinetic theory"], th["Boltzmann"], th["Enskog"]
        rows.append(Claim(f"lf.dilute-1000.{phi:g}", PART, "--",
                          rf"$\varphi={phi:g}$, $F={r['force']:g}$, $N=1000$: simulated $\zeta$ vs kinetic theory /"
                          rf" Boltzmann / Enskog",
                          f"{r['friction']:.3g} vs {kt:.3g} / {bz:.3g} / {en:.3g}", "note",
                          f"sim/KT {r['friction'] / kt:.2f}, sim/Boltzmann {r['friction'] / bz:.2f}, sim/Enskog"
                          f" {r['friction'] / en:.2f}; host $T$={r['temperature']:.3g} (not cold: the intruder heats"
                          f" the"
                          " $N=1000$ box)", OWN))
    return rows


def claims(c) -> list[Claim]:
    """The paper's large-force claims on the paper's system (``track``: sqrt(F), zeta0, density),
    the dilute law, then the own rows: N = 1000, the pull along x for N -> infinity, the theories."""
    t = c.table
    return (track.sqrt_claim(t) + track.zeta0_claim(t) + track.density_claim(t, c.records)
            + dilute_law_claim(t, c.records)
            + sqrt_small_box_claims(c.main) + sqrt_law_claims(t) + density_small_box_claim(t)
            + density_infinite_claim(t, c.records) + zeta0_small_box_claims(t) + zeta0_infinite_claim(t)
            + track.track_fall_claim(t) + dilute_theory_notes(t) + dilute_small_box_notes(t))
