"""Claims part "fits" (paper Sec. II B, Figs. 2 and 3): the schematic model fitted to the simulated
intruder correlator phi_s (``fit.campaign_fits``: the paper's two parameters with model time =
simulation time, and with a free time scale s) and to the friction curves (``fit.fit_friction``),
and how fast phi_s decays at large force."""
from __future__ import annotations

import math

import numpy as np

from microrheology import fit
from microrheology.campaign import reader as campaign_data
from microrheology.report import latex
from microrheology.report.claims import margins
from microrheology.report.claims.data import RESTITUTIONS, unstationary_points_note
from microrheology.report.claims.margins import Estimate
from microrheology.report.claims.registry import Claim

PART = "Fits"
FIT_RMS_MAX = 0.05  # "fits quite well": rms(250) below this and below rms(1)
#: a free time scale within this factor of 1 is no rescaling; beyond it the fit is "partly"
TIME_SCALE_FACTOR = 2.0
ORDER_SIGMAS = 2.0  # an ordering of fitted |sigma| is decided where neighbours differ by this many sigma
V_A_FACTOR = 1.5  # fitted v_A "equals" the paper's within this factor
#: "phi_s decays relatively quickly at large forces" (Fig. 2, eps = 0.9): the 1/e time of |phi_s|
#: (q = pi along F) at F = DECAY_FORCES[1] below DECAY_RATIO_MAX times the one at DECAY_FORCES[0]
DECAY_FORCES = campaign_data.CORRELATOR_FORCES  # Fig. 2's two forces, those the campaign records phi_s at
DECAY_RATIO_MAX = 0.1
VARIANTS = {"two-parameter": "model time = simulation time", "time-scale": "free time scale"}


def ordered_verdict(values, errors) -> str:
    """|values| should grow along the list: yes if every neighbouring step grows by more than
    ORDER_SIGMAS combined errors, no if one falls by that much, partly if every step grows and some
    but not all are resolved, open otherwise (or a NaN error)."""
    a, e = np.abs(np.asarray(values, float)), np.asarray(errors, float)
    if not np.all(np.isfinite(e)):
        return "open"
    z = np.diff(a) / np.hypot(e[:-1], e[1:])
    if np.any(z < -ORDER_SIGMAS):
        return "no"
    return "yes" if np.all(z > ORDER_SIGMAS) else "partly" if np.all(z > 0) and np.any(z > ORDER_SIGMAS) else "open"


def _quality(f, name: str) -> tuple[str, str]:
    """(verdict, number) of one correlator fit against "fits quite well at 250, deviations at 1"."""
    r1, r250 = f.rms_by_force[1.0], f.rms_by_force[250.0]
    good = r250 < r1 and r250 < FIT_RMS_MAX
    rescaled = name == "time-scale" and abs(math.log(f.time_scale)) > math.log(TIME_SCALE_FACTOR)
    scale = (f", $s={f.time_scale:.2g}$: model time $\\times{latex.sig(1 / f.time_scale, 2)}$"
             if name == "time-scale" else "")
    return (("partly" if rescaled else "yes") if good else "no",
            f"rms {r250:.3f} at 250, {r1:.3f} at 1 ({VARIANTS[name]}{scale})")


def fit_quality_claim(fits_09: dict) -> Claim:
    """One row: the verdict on the paper's fit (model time = simulation time); the fit with a free
    time scale (our extension) is its context."""
    verdict, number = _quality(fits_09["two-parameter"], "two-parameter")
    extra = ""
    if "time-scale" in fits_09:
        v, n = _quality(fits_09["time-scale"], "time-scale")
        extra = f"; our extension, {n}: {v}"
    return Claim("fit.quality", PART, "Sec.~II\\,B, Fig.~2",
                 r"model fits $\phi_s$ quite well at $F_{ex}=250$, deviations at $F_{ex}=1$ ($\varepsilon=0.9$)",
                 number + extra, verdict,
                 f"Re $\\phi_s$, $q=\\pi$ along $F$, the paper's two parameters; yes if rms(250) $<$ rms(1) and"
                 f" $<{FIT_RMS_MAX:g}$; with a free time scale: partly if that needs a rescaling by more than a factor"
                 f" {TIME_SCALE_FACTOR:g} (the paper mentions none)")


def _sigmas(f: dict) -> str:
    return ", ".join(f"{x.sigma:.3g}$\\pm${x.sigma_error:.1g}" for x in f.values())


def parameter_claim(fits: dict) -> list[Claim]:
    """The printed fit parameters (v_A, sigma per eps): judged on v_A of the paper's two-parameter
    correlator fit; the free-time-scale fit's beside it."""
    complete = all(e in fits for e in RESTITUTIONS)
    missing = "" if complete else f"; no data for $\\varepsilon$={[e for e in RESTITUTIONS if e not in fits]}"
    f = {name: {e: fits[e][name] for e in RESTITUTIONS if e in fits and name in fits[e]} for name in VARIANTS}
    if not f["two-parameter"]:
        return []
    # |ln(v_A / paper's)| below ln V_A_FACTOR, per eps with the fit's error (margin rule); the worst decides
    per = {e: margins.within(Estimate(math.log(x.v_A / fit.PAPER_PARAMETERS[e][0]), abs(x.v_A_error / x.v_A)
                                      if math.isfinite(x.v_A_error) else math.inf), 0.0, math.log(V_A_FACTOR))
           for e, x in f["two-parameter"].items()}
    worst = min(per.values(), key=lambda g: g.errors if math.isfinite(g.errors) else -math.inf)
    number = "; ".join(f"{name}: $v_A$ " + ", ".join(f"{x.v_A:.3g}" for x in f[name].values())
                       + f", $\\sigma$ {_sigmas(f[name])}"
                       for name in VARIANTS if f[name])
    return [Claim("fit.parameters", PART, "Sec.~II\\,B",
                  r"fitted $v_A$ = 200, 300, 600 ($\sigma=-0.05,-0.09,-0.13$) for $\varepsilon=0.9, 0.7, 0.1$",
                  number + "; worst: " + worst.text(r"|\ln(v_A/v_A^{\rm paper})|<", 3),
                  worst.verdict if complete else "open",
                  f"on the paper's two-parameter fit: yes if every $v_A$ is within a factor {V_A_FACTOR:g}"
                  " of the paper's"
                  " (margin rule on $\\ln v_A$)" + missing)]


def sigma_order_claim(ffits: dict, fits: dict, main: dict | None = None, ffits_all: dict | None = None) -> list[Claim]:
    """"The data can be described only by choosing points closer to the glass transition" (|sigma|
    grows as eps decreases): judged on the friction-curve fit (Fig. 3) of the stationary state
    points (``ffits``); the fit with every point (``ffits_all``, naming the points that are not
    stationary) and the correlator fits are its context."""
    if not all(e in ffits for e in RESTITUTIONS):
        return []
    f = [ffits[e] for e in RESTITUTIONS]
    parts = [_sigmas(dict(enumerate(f))) + r" ($v_A$ " + ", ".join(f"{x.v_A:.3g}" for x in f) + ")"]
    if ffits_all and all(e in ffits_all for e in RESTITUTIONS):
        used = [r for e in RESTITUTIONS for r in (main or {}).get(e, [])
                if math.isfinite(r["friction"]) and r["friction"] > 0]
        g = [ffits_all[e] for e in RESTITUTIONS]
        parts.append("with every point: " + _sigmas(dict(enumerate(g))) + ": "
                     + ordered_verdict([x.sigma for x in g], [x.sigma_error for x in g])
                     + unstationary_points_note(used, "of which not stationary"))
    for name in VARIANTS:
        if all(e in fits and name in fits[e] for e in RESTITUTIONS):
            c = [fits[e][name] for e in RESTITUTIONS]
            parts.append(f"correlators ({name}): " + _sigmas(dict(enumerate(c))) + ": "
                         + ordered_verdict([x.sigma for x in c], [x.sigma_error for x in c]))
    return [Claim("fit.sigma-order", PART, "Sec.~II\\,B, Fig.~3",
                  r"fitted $|\sigma|$ grows as $\varepsilon$ decreases (0.9, 0.7, 0.1): closer to the transition",
                  "; ".join(parts), ordered_verdict([x.sigma for x in f], [x.sigma_error for x in f]),
                  f"fit of $\\zeta(F_{{ex}})$ (Fig.~3) on the stationary points, relative errors floored at"
                  " 10\\%; yes if"
                  f" each step is resolved (${ORDER_SIGMAS:g}\\sigma$), partly if ordered with some resolved,"
                  " open if none")]


def decay_time(rows, restitution: float, force: float, q=fit.Q_ALONG_FORCE) -> float:
    """First lag where |phi_s(q)| of correlators.csv falls below 1/e (NaN if it never does)."""
    sel = sorted((r for r in rows if r["restitution"] == restitution and r["force"] == force
                  and math.isclose(r["qx"], q[0], abs_tol=1e-9) and math.isclose(r["qy"], q[1], abs_tol=1e-9)),
                 key=lambda r: r["time"])
    below = [r["time"] for r in sel if math.hypot(r["re_phi_s"], r["im_phi_s"]) < math.exp(-1)]
    return below[0] if below else math.nan


def decay_claim(rows) -> list[Claim]:
    t = [decay_time(rows, 0.9, F) for F in DECAY_FORCES]
    if not rows or not all(math.isfinite(x) for x in t):
        return []
    ratio = t[1] / t[0]
    return [Claim("fit.decay", PART, "Sec.~III, Fig.~2", r"for large forces $\phi_s$ decays relatively quickly",
                  f"1/e time of $|\\phi_s|$: {t[1]:.2g} at $F={DECAY_FORCES[1]:g}$,"
                  f" {t[0]:.3g} at $F={DECAY_FORCES[0]:g}$"
                  f" (ratio {ratio:.2g})", "yes" if ratio < DECAY_RATIO_MAX else "no",
                  f"simulation, $\\varepsilon=0.9$, $q=\\pi$ along $F$; yes if the ratio is below {DECAY_RATIO_MAX:g}")]


def claims(c) -> list[Claim]:
    out = [fit_quality_claim(c.fits[0.9])] if 0.9 in c.fits and "two-parameter" in c.fits[0.9] else []
    out += parameter_claim(c.fits) if c.fits else []
    return (out + sigma_order_claim(c.stationary_friction_fits(), c.fits, c.main, c.friction_fits())
            + decay_claim(c.correlators))
