"""The large-force claims of the paper judged on the paper's system: a large host at T = 1,
stationary, with an intruder that does not run in its own track, i.e. the N -> infinity limits of
the stationary runs pulled along the golden slope (``track_study``; report Sec. "The intruder's own
track"). One crossover for every row (``paper_crossover``: where the local exponent of the largest
tilted box stays within CROSSOVER_TOL of 1/2); a law is judged above it, never inside it.

"zeta ~ sqrt(F)" and "independent of zeta0" are one measurement: under the ballistic scaling
zeta = sqrt(F) Phi(zeta0 / sqrt(F)), a = d ln zeta / d ln zeta0 = 1 - 2 d ln zeta / d ln F, and
both claims say a -> 0. ``ballistic_measurement`` gives the estimate of a both rows are judged on
(today the exponent of the two largest tilted limits; the zeta0 ratio in the largest tilted box is
its check); an estimate from the zeta0 ladder replaces it as an input, the rows stay as they are.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from microrheology import dilute_host, large_force
from microrheology.track import study as track_study
from microrheology.track.geometry import GOLDEN_SLOPE
from microrheology.campaign import reader as campaign_data
from microrheology.report.claims import margins
from microrheology.report.claims.data import unstationary_note, unstationary_points_note
from microrheology.report.claims.margins import Estimate
from microrheology.report.claims.registry import OWN, Claim

PART = "Large forces"
#: the force at which the tilted runs compare bare frictions (the largest with zeta0 = 0.5, 1, 2)
TRACK_WINDOW = 5000.0
#: the crossover ends where every local exponent of the largest box is this close to 1/2 (a tenth
#: of the exponent: wider than the scatter of neighbouring local exponents above it, 0.01-0.03)
CROSSOVER_TOL = 0.1
#: "close to a square root": an exponent within 0.05 of 1/2, i.e. a = 1 - 2 x exponent within
#: A_TOL of 0 (the paper calls its simulated exponent "close to a square root" without a number;
#: a tenth of 1/2 is the loosest reading that still tells 1/2 from 2/5)
SQRT_TOL = 0.05
A_TOL = 2 * SQRT_TOL
#: the large-force law "independent of packing fraction": the exponents of two densities differ by
#: less than SQRT_TOL (the same tolerance as the law itself)
DENSITY_TOL = SQRT_TOL
FALL_Z = 3.0  # a fall with N is real beyond this many errors
MIN_PARTICLES = 4000  # the tilted limits use boxes from N = 4000 on (N = 1000 is heated, Sec. host heating)
#: the asymptote: zeta ~ sqrt(F) as F -> infinity (and a -> 0, so zeta0 drops out) exactly when
#: Phi(0) = lim zeta / sqrt(F) is finite and nonzero; "yes" if Phi(0) lies above this by more than
#: one total error (statistical and the spread between the fit forms of Phi(x))
PHI0_MIN = 0.0
#: the reference host's restitution and bare friction, as ``select`` keywords (the dense tilted runs)
HOST = dict(restitution=campaign_data.REFERENCE_RESTITUTION, bare_friction=campaign_data.BARE_FRICTION)


def crossover_end(entries) -> tuple[float, int] | None:
    """(F_x, N): the box size N with the most forces (largest N on ties) and the smallest force F_x
    from which every local exponent of that box lies within CROSSOVER_TOL of 1/2; None if none."""
    sizes = {n for t in entries for n in t["sizes"]}
    best = max(sizes, key=lambda n: (sum(n in t["sizes"] for t in entries), n), default=None)
    pts = [(t["force"], t["friction"][t["sizes"].index(best)], t["error"][t["sizes"].index(best)])
           for t in entries if best in t["sizes"]]
    if len(pts) < 3:
        return None
    _, s, _ = large_force.local_exponent(*map(np.array, zip(*pts)))
    start = next((k for k in range(len(s)) if np.all(np.abs(s[k:] - 0.5) <= CROSSOVER_TOL)), None)
    return None if start is None else (pts[start][0], best)


def paper_crossover(table) -> tuple[float, int] | None:
    """The one crossover every large-force row uses: ``crossover_end`` of the stationary tilted
    runs at phi = 0.8, eps = 0.9, zeta0 = 1 (the paper's system)."""
    return crossover_end(track_study.tilted_limits(table, min_particles=MIN_PARTICLES))


@dataclass(frozen=True)
class BallisticMeasurement:
    """The estimate of a = d ln zeta / d ln zeta0 = 1 - 2 d ln zeta / d ln F both the sqrt(F) and
    the zeta0 rows are judged on (``a``, over x = zeta0/sqrt(F) in ``x_range``, from ``source``),
    and the direct zeta0 ratios at TRACK_WINDOW in the largest tilted box (``zeta0_checks``:
    (zeta0 from, zeta0 to, N, a, x range)) as its check."""

    a: Estimate
    x_range: tuple[float, float]
    source: str
    exponent: Estimate
    zeta0_checks: tuple = ()


def zeta0_checks(table) -> list[tuple]:
    """a from the friction at neighbouring bare frictions, F = TRACK_WINDOW, in the largest stationary
    tilted box with zeta0 = 1 and another zeta0: (z0 from, z0 to, N, Estimate a, x range)."""
    match = dict(packing_fraction=campaign_data.PACKING_FRACTION, restitution=campaign_data.REFERENCE_RESTITUTION,
                 force=TRACK_WINDOW)
    rows = {(r["bare_friction"], r["particles"]): r for r in _tilted(table, **match)}
    sizes = sorted({n for z0, n in rows if z0 != 1.0 and (1.0, n) in rows})
    if not sizes:
        return []
    n = sizes[-1]
    z0s = sorted(z0 for z0, m in rows if m == n)
    out = []
    for a, b in zip(z0s, z0s[1:]):
        ra, rb = rows[(a, n)], rows[(b, n)]
        span = math.log(b / a)
        value = math.log(rb["friction"] / ra["friction"]) / span
        err = math.hypot(ra["friction_error"] / ra["friction"], rb["friction_error"] / rb["friction"]) / span
        out.append((a, b, n, Estimate(value, err), (a / math.sqrt(TRACK_WINDOW), b / math.sqrt(TRACK_WINDOW))))
    return out


def ballistic_measurement(table) -> BallisticMeasurement | None:
    """a from the exponent between the two largest justified tilted limits above the crossover,
    with its statistical error and its systematic one (the spread between the extrapolation forms,
    ``track_study.limit_exponent_estimate``), and the zeta0 checks; None without two such limits."""
    cross = paper_crossover(table)
    limits = track_study.tilted_limits(table, min_particles=MIN_PARTICLES)
    between = track_study.limit_exponent_estimate(limits, cross[0]) if cross else None
    if between is None:
        return None
    f1, f2 = between.force_low, between.force_high
    return BallisticMeasurement(Estimate(1 - 2 * between.value, 2 * between.stat, 2 * between.sys),
                                (1 / math.sqrt(f2), 1 / math.sqrt(f1)),
                                f"tilted $N\\to\\infty$ limits, $F={f1:g}\\to{f2:g}$ at $\\zeta_0=1$",
                                Estimate(between.value, between.stat, between.sys), tuple(zeta0_checks(table)))


def asymptote_estimate(table) -> tuple[Estimate, object] | None:
    """Phi(0) of the collapse zeta = sqrt(F) Phi(zeta0 / sqrt(F)) through the tilted N -> infinity
    limits (``report.asymptote.study``) as an Estimate with its systematic error, and the fit
    (``asymptote.Phi0Estimate``); None with fewer than three limits or a central fit form that fails
    its chi^2 test."""
    from microrheology.report import asymptote

    e = asymptote.phi0_from_limits(asymptote.limit_points(track_study.stationary_rows(table)))
    if e is None or not e.valid:
        return None
    return Estimate(e.value, e.stat, e.sys), e


def _asymptote_text(table, m) -> tuple[str, str] | None:
    """(number text, verdict) of the asymptote, with the measured window as context; None without it."""
    found = asymptote_estimate(table)
    if found is None:
        return None
    phi0, fit = found
    g = margins.above(phi0, PHI0_MIN)
    margin = g.text("\\Phi(0)>")
    window = (f"; the measured window ({m.source}): exponent {m.exponent.text()}, $a$ = {m.a.text()}"
              f" ({_x(m.x_range)}), inside the crossover to it" if m else "")
    return (f"$\\Phi(0)$ = {phi0.text()} through the tilted $N\\to\\infty$ limits ($\\Phi(0)+cx$,"
            f" $c={fit.fits['linear'].params[1]:.1f}$; $Ax^a$, no finite limit, worse by"
            f" $\\Delta\\chi^2={fit.power_delta_chi2:.1f}$); {margin}" + window,
            g.verdict)


def _asymptote_rule(what: str) -> str:
    return (f"{what}, judged as the asymptote: with $\\zeta=\\sqrt{{F}}\\,\\Phi(x)$, $x=\\zeta_0/\\sqrt{{F}}$,"
            f" the law holds for $F\\to\\infty$ exactly when $\\Phi(0)$ is finite and nonzero"
            f" (then $a=d\\ln\\Phi/d\\ln x\\to0$ and"
            f" $\\zeta_0$ drops out): yes if $\\Phi(0)>{PHI0_MIN:g}$ by more than {margins.AT_THRESHOLD_ERRORS:g} total"
            " error; the measured window's $a$ is context (one measurement for both rows)")


def _x(r) -> str:
    return f"$x={r[0]:.3g}$--{r[1]:.3g}"


def _tilted(table, **match):
    return track_study.stationary_rows(campaign_data.select(table, pull_slope=GOLDEN_SLOPE, **match))


def _ballistic_rule(what: str) -> str:
    return (f"{what}; the paper's system (tilted, stationary, $N\\to\\infty$), above the crossover; with"
            f" $\\zeta=\\sqrt{{F}}\\,\\Phi(\\zeta_0/\\sqrt{{F}})$ the $\\sqrt{{F}}$ law and the $\\zeta_0$"
            f" independence are one measurement, $a=d\\ln\\zeta/d\\ln\\zeta_0=1-2\\,d\\ln\\zeta/d\\ln F$: yes if"
            f" $|a|<{A_TOL:g}$ (exponent within {SQRT_TOL:g} of 1/2) by more than"
            f" {margins.AT_THRESHOLD_ERRORS:g} total error, no if above it by as much")


ZETA0_CLAIM = r"at large forces $\zeta$ is independent of the bare friction $\zeta_0$"


def sqrt_claim(table, context: str = "") -> list[Claim]:
    """zeta ~ sqrt(F) for F >> 1, judged on ``ballistic_measurement`` (``context``: the numbers of
    other systems, for the row)."""
    m = ballistic_measurement(table)
    asym = _asymptote_text(table, m)
    if asym is not None:
        return [Claim("lf.sqrt", PART, "Sec.~I", r"$\zeta\propto\sqrt{F_{ex}}$ for $F_{ex}\gg1$", asym[0] + context,
                      asym[1], _asymptote_rule("$\\zeta\\propto\\sqrt{F}$ for $F\\gg1$"))]
    if m is None:
        return [Claim("lf.sqrt", PART, "Sec.~I", r"$\zeta\propto\sqrt{F_{ex}}$ for $F_{ex}\gg1$",
                      "fewer than two justified tilted limits above the crossover" + context, "open",
                      _ballistic_rule("exponent between two tilted limits"))]
    g = margins.within(m.a, 0.0, A_TOL)
    return [Claim("lf.sqrt", PART, "Sec.~I", r"$\zeta\propto\sqrt{F_{ex}}$ for $F_{ex}\gg1$",
                  f"{m.source}: exponent {m.exponent.text()}, $a$ = {m.a.text()} ({_x(m.x_range)}); {g.text('|a|<')}"
                  + context, g.verdict, _ballistic_rule("the measured window only"))]


def zeta0_claim(table, context: str = "") -> list[Claim]:
    """Independent of zeta0 at large forces: the same estimate of a as ``sqrt_claim``; the direct
    zeta0 ratios in the largest tilted box beside it, with their distance from it."""
    m = ballistic_measurement(table)
    if m is None:
        return []
    g = margins.within(m.a, 0.0, A_TOL)
    asym = _asymptote_text(table, m)
    checks = "; ".join(f"$\\zeta_0={a:g}\\to{b:g}$, $N={n}$, $F={TRACK_WINDOW:g}$: $a$ = {e.text()} ({_x(x)},"
                       f" {(e.value - m.a.value) / math.hypot(e.total, m.a.total):+.1f}$\\sigma$ from the limits' $a$)"
                       for a, b, n, e, x in m.zeta0_checks)
    if asym is not None:
        return [Claim("lf.zeta0", PART, "Sec.~III", ZETA0_CLAIM,
                      asym[0] + (f"; direct: {checks}" if checks else "") + context, asym[1],
                      _asymptote_rule("independent of $\\zeta_0$ at large forces"))]
    return [Claim("lf.zeta0", PART, "Sec.~III", ZETA0_CLAIM,
                  f"$a$ = {m.a.text()} ({m.source}, {_x(m.x_range)}); {g.text('|a|<')}"
                  + (f"; direct: {checks}" if checks else "") + context, g.verdict,
                  "the estimate and the rule of the $\\sqrt{F}$ row (one measurement, $a$; yes if $|a|<"
                  f"{A_TOL:g}$ by more than {margins.AT_THRESHOLD_ERRORS:g} total error); the direct $\\zeta_0$"
                  " ratios in the largest tilted box check it")]


def density_claim(table, records, context: str = "") -> list[Claim]:
    """The exponent over F = 1000 -> TRACK_WINDOW of the stationary tilted N = 16000 boxes at every
    density, with nu/nu_B of the dilute ones (``dilute_host.rate_ratios``, tilted runs only): open
    where the window starts inside ``paper_crossover``, else every pair of densities within
    DENSITY_TOL (``margins.within``; the worst pair decides)."""
    f0 = 1000.0
    rows = {}
    for r in _tilted(table, **HOST, particles=16000):
        rows.setdefault(r["packing_fraction"], {})[r["force"]] = r
    ratios = dilute_host.rate_ratios(records)
    expo, parts = {}, []
    for phi, by_f in sorted(rows.items()):
        if f0 in by_f and TRACK_WINDOW in by_f:
            a, b = by_f[f0], by_f[TRACK_WINDOW]
            span = math.log(TRACK_WINDOW / f0)
            rel = math.hypot(a["friction_error"] / a["friction"], b["friction_error"] / b["friction"])
            expo[phi] = Estimate(math.log(b["friction"] / a["friction"]) / span, rel / span)
            nu = dilute_host.ratio_at(ratios, phi, TRACK_WINDOW, 16000, GOLDEN_SLOPE)
            parts.append(f"$\\varphi={phi:g}$: {expo[phi].text(2)}"
                         + (f", $\\nu/\\nu_B={nu:.2f}$" if phi < campaign_data.PACKING_FRACTION and math.isfinite(nu)
                            else ""))
    if len(parts) < 2:
        return []
    points = [r for r in campaign_data.select(table, pull_slope=GOLDEN_SLOPE, **HOST, particles=16000)
              if r["force"] in (f0, TRACK_WINDOW)]
    cross = paper_crossover(table)
    rule = (f"tilted, stationary, $N=16000$ (the only box with every density), exponent $F={f0:g}\\to{TRACK_WINDOW:g}$;"
            f" open if the window starts inside the crossover ($F_x$, shared by every row), else yes if every pair"
            f" of densities differs by less than {DENSITY_TOL:g} (margin rule)")
    number = f"exponent $F={f0:g}\\to{TRACK_WINDOW:g}$: " + "; ".join(parts)
    if cross is None or f0 < cross[0]:
        verdict = "open"
        number += (f"; the window starts inside the crossover ($F_x={cross[0]:g}$)" if cross
                   else "; no crossover resolved")
    else:
        phis = sorted(expo)
        worst = min((margins.within(Estimate(expo[p].value - expo[q].value, math.hypot(expo[p].stat, expo[q].stat)),
                                    0.0, DENSITY_TOL) for p in phis for q in phis if p < q), key=lambda g: g.errors)
        verdict = worst.verdict
        number += "; worst pair: " + worst.text(r"|\Delta s|<")
    return [Claim("lf.density", PART, "Sec.~III", r"the scaling law is independent of the packing fraction",
                  number + unstationary_points_note(points, "left out, not stationary") + context, verdict, rule)]


def track_fall_claim(table) -> list[Claim]:
    """Own check: the axial ln N fall at TRACK_WINDOW is the intruder's own track (tilted: no fall
    from N = 16000 to 64000; along x: a fall)."""
    match = dict(packing_fraction=campaign_data.PACKING_FRACTION, **HOST, force=TRACK_WINDOW)
    t = {r["particles"]: r for r in _tilted(table, **match)}
    x = {r["particles"]: r for r in campaign_data.select(table, **match)}
    if not ({16000, 64000} <= set(t) and {16000, 64000} <= set(x)):
        return []

    def z(rows):
        a, b = rows[16000], rows[64000]
        return (b["friction"] - a["friction"]) / math.hypot(a["friction_error"], b["friction_error"])

    zt, zx = z(t), z(x)
    verdict = "yes" if abs(zt) < FALL_Z and zx < -FALL_Z else "no"
    return [Claim("lf.track.fall", PART, "--", r"the $\ln N$ fall pulled along $x$ is the intruder's own track",
                  f"$N=16000\\to64000$ at $F={TRACK_WINDOW:g}$: tilted {t[16000]['friction']:.1f}$\\to$"
                  f"{t[64000]['friction']:.1f} ($z={zt:+.1f}$), along $x$ {x[16000]['friction']:.1f}$\\to$"
                  f"{x[64000]['friction']:.1f} ($z={zx:+.1f}$)"
                  + unstationary_note([x[16000], x[64000]]).replace("left out, not stationary",
                                                                   "along $x$ not stationary"),
                  verdict, f"yes if the tilted friction does not move ($|z|<{FALL_Z:g}$) while along $x$ it falls"
                  f" ($z<-{FALL_Z:g}$)", OWN)]


def claims(c) -> list[Claim]:
    """The three large-force claims of the paper on the paper's system, then the own track check."""
    t = c.table
    return sqrt_claim(t) + zeta0_claim(t) + density_claim(t, c.records) + track_fall_claim(t)
