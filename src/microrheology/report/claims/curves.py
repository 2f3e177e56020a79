"""Claims part "simulated curves" (paper Sec. II B, Fig. 3): the shape of the main sweep's friction
curves (phi = 0.8, N = 1000, zeta0 = 1, pull along x): the collapse at large forces, the minimum
(simulation and model), the small-force plateau in the lab and the host frame, and the
small-force friction against eps. Only stationary state points enter (``data.stationary``)."""
from __future__ import annotations

import functools
import math

import numpy as np

from microrheology import fit
from microrheology.mct import friction_curve
from microrheology.mct.correlators import BLOCK_SIZE
from microrheology.mct.equations import FIGURE_CLOSURE, FIGURE_FORMULATION
from microrheology.report.claims.data import (RESTITUTIONS, friction_points, log_slope, runs_at, stationary,
                                              unstationary_note)
from microrheology.report.claims import margins
from microrheology.report.claims.margins import Estimate
from microrheology.report.claims.registry import OWN, RECONSTRUCTED, Claim
from microrheology.system import M_INTRUDER

PART = "Simulated curves"
COLLAPSE_FORCE = 500.0  # "follow the same curve for F >~ 500"
COLLAPSE_TOL = 0.1  # max/min - 1 at every such force
MIN_REL_ERROR = 0.1  # the minimum over the points resolved to 10 %
MIN_FACTOR = 2.5  # "similar": the minima within a factor 2.5 (one to two grid steps)
MIN_BELOW_SIGMAS = 2.0  # a less precise point this far below the minimum counts against it
MODEL_FORCES = np.logspace(0, 4, 33)  # the model's minimum, nu_s = 1 + F^2, at the paper's (v_A, sigma)
#: "the schematic model exhibits different limits": the model's frictions at the largest force differ
#: by more than the simulation's "same curve" tolerance (COLLAPSE_TOL), i.e. by what the figure shows apart
MODEL_LIMITS_APART = 0.1
MODEL_LIMITS_WORDS = r"the schematic model exhibits different large-force limits for the three $\varepsilon$"
MODEL_LIMITS_RULE = (r"the paper's $(v_A,\sigma)$, $\nu_s=1+F^2$, on the reconstructed Eq.~(2); yes if the frictions at"
                     r" $F=10^4$ differ by more than 10\% (the simulation's ``same curve'' tolerance); error: the"
                     r" change under block doubling")
#: the plateau: over the PLATEAU_POINTS smallest forces resolved to PLATEAU_MAX_ERROR, the weighted
#: log-log slope is within 2 sigma of 0 and resolved to PLATEAU_RESOLUTION ("visible"), or below
#: -2 sigma ("falls": still thinning); otherwise unresolved
PLATEAU_POINTS = 3
PLATEAU_MAX_ERROR = 0.2
PLATEAU_RESOLUTION = 0.1
FRAMES = {"host": ("friction_host_frame", "friction_host_frame_error"), "lab": ("friction", "friction_error")}
SMALL_FORCE = 5.0
#: error bars "comparable to the result": a relative error above one half
COMPARABLE_ERROR = 0.5
#: the small-force lab friction is the box's where the host drifts at more than this fraction of the
#: intruder's speed (u/v): the lab friction is then bounded by N zeta0 and changes with N
#: (Sec. "host drift": at N = 1000, F = 5 the small box differs severalfold)
DRIFT_SHARE_MAX = 0.1


def collapse_claim(main: dict) -> Claim:
    """Do the eps curves coincide for F >= COLLAPSE_FORCE? The largest max/min - 1 over those
    forces, with its error from the two points', below COLLAPSE_TOL (margin rule)."""
    rows = {e: stationary(main[e]) for e in main}
    worst = None
    for F in sorted({r["force"] for r in main[0.9] if r["force"] >= COLLAPSE_FORCE}):
        pts = [(z, dz) for e in main for z, dz in [dict((f, (a, b)) for f, a, b in zip(*friction_points(rows[e])))
                                                  .get(F, (math.nan, math.nan))] if math.isfinite(z)]
        if len(pts) < 2:
            continue
        (hi, dhi), (lo, dlo) = max(pts), min(pts)
        spread = Estimate(hi / lo - 1, hi / lo * math.hypot(dhi / hi, dlo / lo))
        if worst is None or spread.value > worst[1].value:
            worst = (F, spread)
    if worst is None:
        return Claim("sim.collapse", PART, "Sec.~II\\,B, Fig.~3",
                     r"simulated $\zeta$ for $\varepsilon=0.9,0.7,0.1$ follow the same curve for $F_{ex}\gtrsim500$",
                     "no stationary forces to compare", "open", f"$F\\ge{COLLAPSE_FORCE:g}$")
    g = margins.below(worst[1], COLLAPSE_TOL)
    return Claim("sim.collapse", PART, "Sec.~II\\,B, Fig.~3",
                 r"simulated $\zeta$ for $\varepsilon=0.9,0.7,0.1$ follow the same curve for $F_{ex}\gtrsim500$",
                 f"max spread {100 * worst[1].value:.1f}$\\pm${100 * worst[1].stat:.1f}\\% at $F={worst[0]:g}$; "
                 + g.text(r"\max/\min-1<", 3), g.verdict if len(main) == 3 else "open",
                 f"yes if max/min $-1<{100 * COLLAPSE_TOL:.0f}\\%$ at every $F\\ge{COLLAPSE_FORCE:g}$ (margin rule)")


def simulated_minima(main: dict) -> tuple[dict, dict]:
    """Per eps: the force of the minimum over the stationary points resolved to MIN_REL_ERROR, and
    the less precise points lying MIN_BELOW_SIGMAS below it."""
    minima, below = {}, {}
    for eps in main:
        F, z, dz = friction_points(stationary(main[eps]))
        ok = dz / z <= MIN_REL_ERROR
        minima[eps] = F[ok][int(np.argmin(z[ok]))] if ok.any() else math.nan
        zmin = z[ok].min() if ok.any() else math.nan
        below[eps] = [f for f, zz, d in zip(F[~ok], z[~ok], dz[~ok]) if zz + MIN_BELOW_SIGMAS * d < zmin]
    return minima, below


def minimum_claim(main: dict) -> Claim:
    minima, below = simulated_minima(main)
    ratio = max(minima.values()) / min(minima.values())
    significant = any(below.values())
    return Claim("sim.minimum", PART, "Sec.~II\\,B, Fig.~3", r"the friction minimum is similar"
                                                             r" for all $\varepsilon$ (simulation)",
                 ", ".join(f"$\\varepsilon={e}$: $F_{{min}}={minima[e]:g}$" for e in minima),
                 ("yes" if ratio <= MIN_FACTOR and not significant else "no") if len(main) == 3 else "open",
                 f"minimum over points with relative error"
                 f" $\\le{100 * MIN_REL_ERROR:.0f}\\%$; yes if the minima lie within a"
                 f" factor {MIN_FACTOR:g} and no less precise point lies ${MIN_BELOW_SIGMAS:g}\\sigma$ below"
                 + ("; below: " + ", ".join(f"$\\varepsilon={e}$: $F=" + ",".join(f"{x:g}" for x in b) + "$"
                                            for e, b in below.items() if b) if significant else ""))


@functools.lru_cache(maxsize=None)
def model_curves(formulation: str, block_size: int = BLOCK_SIZE) -> dict:
    """The model's zeta(F) on MODEL_FORCES (nu_s = 1 + F^2) at the paper's (v_A, sigma), per eps;
    ``block_size``: the solver's points per block (twice the default: the numerical error)."""
    return {eps: friction_curve(sigma, v_A, MODEL_FORCES, FIGURE_CLOSURE, formulation, return_status=True,
                                block_size=block_size)[0]
            for eps, (v_A, sigma) in fit.PAPER_PARAMETERS.items()}


def model_minima(formulation: str) -> dict:
    """Force of the minimum of the model's zeta(F) (``model_curves``) per eps; NaN where the model
    diverges at one of the forces."""
    return {eps: float(MODEL_FORCES[int(np.argmin(z))]) if np.all(np.isfinite(z)) else math.nan
            for eps, z in model_curves(formulation).items()}


def model_limits_claim(curves: dict | None = None, fine: dict | None = None) -> Claim:
    """"The schematic model exhibits different limits for varying distances from the glass
    transition": the model's friction at the largest force (``curves``: ``model_curves`` of the
    reconstruction) differs between the eps by more than MODEL_LIMITS_APART (max/min - 1); the
    spread's error is its change on ``fine`` (the curves at twice the block size; None: none)."""
    if curves is None:
        curves, fine = model_curves(FIGURE_FORMULATION), model_curves(FIGURE_FORMULATION, 2 * BLOCK_SIZE)
    top = {e: float(z[-1]) for e, z in curves.items()}
    if not all(math.isfinite(v) and v > 0 for v in top.values()):
        return Claim("mct.limits-eps", PART, "Sec.~II\\,B, Fig.~3", MODEL_LIMITS_WORDS, "the model diverges", "no",
                     MODEL_LIMITS_RULE, basis=RECONSTRUCTED)
    spread = max(top.values()) / min(top.values()) - 1
    top_fine = [float(z[-1]) for z in fine.values()] if fine is not None else None
    error = abs(max(top_fine) / min(top_fine) - 1 - spread) if top_fine else 0.0
    g = margins.above(Estimate(spread, error if math.isfinite(error) else math.inf), MODEL_LIMITS_APART)
    return Claim("mct.limits-eps", PART, "Sec.~II\\,B, Fig.~3", MODEL_LIMITS_WORDS,
                 f"$\\zeta(F={MODEL_FORCES[-1]:g})$ at $\\varepsilon=" + ", ".join(f"{e:g}" for e in top) + "$: "
                 + ", ".join(f"{v:.3g}" for v in top.values()) + f"; spread {100 * spread:.0f}\\%, "
                 + g.text(r"\max/\min-1>", 2),
                 g.verdict, MODEL_LIMITS_RULE, basis=RECONSTRUCTED)


#: "the schematic model may only qualitatively fit the simulation data for the friction coefficient
#: in Fig. 3" (Sec. II B, after Fig. 3): qualitatively = the model's friction at the paper's
#: (v_A, sigma) rises and falls with the simulated one; yes where, over every step between
#: neighbouring simulated forces whose change is resolved (beyond QUALITATIVE_Z errors), the model
#: changes in the same direction at QUALITATIVE_SHARE of them (four in five: a curve of the right
#: shape may still miss a step next to its minimum). The rms of ln(model/simulation) says how far
#: the fit is from a quantitative one (context, no threshold: the paper claims none)
QUALITATIVE_Z = 2.0
QUALITATIVE_SHARE = 0.8
QUALITATIVE_WORDS = (r"the schematic model may only qualitatively fit the"
                     r" simulated friction of Fig.~3 (the same rise and"
                     r" fall)")


def shape_agreement(F, z, dz, model_F, model_z) -> tuple[int, int, float]:
    """(steps where the model changes in the direction of the simulation, resolved steps, rms of
    ln(model/simulation)) over the simulated forces inside the model's force range; the model is
    interpolated linearly in (ln F, ln zeta)."""
    F, z, dz = (np.asarray(a, float) for a in (F, z, dz))
    inside = (F >= model_F[0]) & (F <= model_F[-1]) & np.isfinite(z) & (z > 0)
    F, z, dz = F[inside], z[inside], dz[inside]
    m = np.exp(np.interp(np.log(F), np.log(model_F), np.log(model_z)))
    step, err = np.diff(z), np.hypot(dz[1:], dz[:-1])
    resolved = np.abs(step) > QUALITATIVE_Z * err
    same = np.sign(np.diff(m)[resolved]) == np.sign(step[resolved])
    rms = float(np.sqrt(np.mean(np.log(m / z) ** 2))) if F.size else math.nan
    return int(same.sum()), int(resolved.sum()), rms


def qualitative_fit_claim(main: dict, curves: dict | None = None) -> Claim:
    """The model at the paper's (v_A, sigma) (``model_curves`` of the reconstruction) against the
    stationary simulated friction per eps: ``shape_agreement``, pooled over eps (margin on the share)."""
    curves = model_curves(FIGURE_FORMULATION) if curves is None else curves
    res = {}
    for eps, model_z in curves.items():
        if eps in main and np.all(np.isfinite(model_z)):
            res[eps] = shape_agreement(*friction_points(stationary(main[eps])), MODEL_FORCES, model_z)
    same, resolved = sum(r[0] for r in res.values()), sum(r[1] for r in res.values())
    rule = (f"the paper's $(v_A,\\sigma)$, $\\nu_s=1+F^2$, on the reconstructed Eq.~(2), stationary points at"
            f" ${MODEL_FORCES[0]:g}\\le F\\le{MODEL_FORCES[-1]:g}$; yes if the model changes in the simulation's"
            f" direction over at least {100 * QUALITATIVE_SHARE:.0f}\\% of the steps between neighbouring forces"
            f" resolved beyond ${QUALITATIVE_Z:g}\\sigma$; rms of $\\ln$(model/simulation): context")
    if len(res) < 3 or not resolved:
        return Claim("mct.fig3-qualitative", PART, "Sec.~II\\,B, Fig.~3", QUALITATIVE_WORDS, "too few points"
                                                                                             " or the model"
                     " diverges", "open", rule, basis=RECONSTRUCTED)
    g = margins.above(Estimate(same / resolved, 0.0), QUALITATIVE_SHARE)
    number = ("; ".join(f"$\\varepsilon={e:g}$: {a} of {b} steps, rms {r:.2f}" for e, (a, b, r) in res.items())
              + f"; together {same}/{resolved}, " + g.text(r"{\rm share}>", 2))
    return Claim("mct.fig3-qualitative", PART, "Sec.~II\\,B, Fig.~3", QUALITATIVE_WORDS, number, g.verdict, rule,
                 basis=RECONSTRUCTED)


def model_minimum_claim() -> Claim:
    """The model half of "the minimum is similar for all eps", on the printed Eq. (2) and ours."""
    res = {form: model_minima(form) for form in ("printed", FIGURE_FORMULATION)}

    def verdict(m):
        v = list(m.values())
        return "no" if not all(np.isfinite(v)) else "yes" if max(v) / min(v) <= MIN_FACTOR else "no"

    def text(m):
        return ", ".join(f"{m[e]:.2g}" if np.isfinite(m[e]) else "diverges" for e in RESTITUTIONS)
    return Claim("mct.minimum-eps", PART, "Sec.~II\\,B, Fig.~3",
                 r"the friction minimum is similar for all $\varepsilon$ (schematic model)",
                 f"$F_{{min}}$ at $\\varepsilon=0.9,0.7,0.1$: {text(res[FIGURE_FORMULATION])} (printed Eq.~(2):"
                 f" {text(res['printed'])})",
                 verdict(res[FIGURE_FORMULATION]), f"the paper's $(v_A,\\sigma)$, $\\nu_s=1+F^2$;"
                                                   f" yes if the minima lie within a"
                 f" factor {MIN_FACTOR:g}; on the reconstructed Eq.~(2)", basis=RECONSTRUCTED)


def small_force_errors_claim(main: dict) -> list[Claim]:
    """"For eps = 0.1 ... the simulations become increasingly difficult for small forces (long-lasting
    contacts): the error bars become comparable to the result": at the smallest force the sweep has,
    eps = 0.1's relative error is above COMPARABLE_ERROR and above the other eps' (same run length)."""
    if set(main) != set(RESTITUTIONS):
        return []
    f0 = min(r["force"] for r in main[0.1])
    rel = {}
    for e in RESTITUTIONS:
        r = [x for x in main[e] if x["force"] == f0]
        rel[e] = r[0]["friction_error"] / r[0]["friction"] if r and r[0]["friction"] > 0 else math.nan
    nan_forces = sorted(x["force"] for x in main[0.1] if not math.isfinite(x["friction"]) or x["friction"] <= 0)
    worst = math.isfinite(rel[0.1]) and all(rel[0.1] > v for e, v in rel.items() if e != 0.1 and math.isfinite(v))
    g = margins.above(Estimate(rel[0.1], 0.0), COMPARABLE_ERROR)
    verdict = ("yes" if worst else "partly") if g.verdict == "yes" else "no"
    return [Claim("sim.small-force-errors", PART, "Sec.~II\\,B, Fig.~3",
                  r"at $\varepsilon=0.1$ the error bars at small forces become comparable to the result",
                  f"relative error at $F={f0:g}$: "
                  + ", ".join(f"$\\varepsilon={e:g}$: {v:.2g}" for e, v in rel.items())
                  + ("; $\\varepsilon=0.1$ without a positive mean velocity at $F="
                     + ", ".join(f"{f:g}" for f in nan_forces)
                     + "$" if nan_forces else "") + "; " + g.text(r"\delta\zeta/\zeta>", 2), verdict,
                  f"the smallest force, runs of equal length; yes if $\\varepsilon=0.1$'s relative error exceeds"
                  f" {COMPARABLE_ERROR:g} and the other $\\varepsilon$'s, partly if only the former")]


def plateau_state(rows, frame: str) -> tuple[str, str]:
    """("visible" | "falls" | "unresolved", detail) of the small-force plateau of one eps in one frame."""
    key, err = FRAMES[frame]
    good = sorted((r for r in stationary(rows) if r[key] > 0 and r[err] <= PLATEAU_MAX_ERROR * r[key]),
                  key=lambda r: r["force"])[:PLATEAU_POINTS]
    fit_ = log_slope([r["force"] for r in good], [r[key] for r in good], [r[err] for r in good]) \
        if len(good) == PLATEAU_POINTS else None
    if fit_ is None:
        return "unresolved", "too few points"
    s, e = fit_
    state = ("visible" if abs(s) < 2 * e and e < PLATEAU_RESOLUTION else "falls" if s < -2 * e else "unresolved")
    return state, f"{s:+.2f}$\\pm${e:.2f} ($F={good[0]['force']:g}$--{good[-1]['force']:g})"


def plateau_claim(main: dict) -> Claim:
    """"Visible only for eps = 0.1", judged in the lab frame (where the paper defines the friction):
    open where the host drifts at more than DRIFT_SHARE_MAX of the intruder's speed at the plateau
    forces (the small-force friction is then the box's, not the host's); else yes if the plateau is
    visible exactly where the paper says (all three eps), partly for two, no otherwise. The host
    frame (our construct) is context."""
    paper = {0.9: False, 0.7: False, 0.1: True}
    states = {f: {e: plateau_state(main[e], f) for e in main} for f in FRAMES}
    small = [r for e in main for r in sorted(stationary(main[e]), key=lambda r: r["force"])[:PLATEAU_POINTS]
             if r.get("intruder_velocity")]
    share = max((r["host_velocity"] / r["intruder_velocity"] for r in small), default=math.nan)
    st = states["lab"]
    if len(st) < 3 or any(s_ == "unresolved" for s_, _ in st.values()):
        verdict = "open"
    elif not share <= DRIFT_SHARE_MAX:
        verdict = "open"
    else:
        match = sum((st[e][0] == "visible") == paper[e] for e in paper)
        verdict = "yes" if match == 3 else "partly" if match == 2 else "no"
    number = "; ".join(f"{f}: " + ", ".join(f"$\\varepsilon={e:g}$ {s_} {d}" for e, (s_, d) in states[f].items())
                       for f in ("lab", "host")) + f"; host drift $u/v$ up to {share:.2f} at these forces"
    return Claim("sim.plateau", PART, "Sec.~II\\,B, Fig.~3",
                 r"a linear-response plateau at small forces, visible only for $\varepsilon=0.1$",
                 number, verdict,
                 f"lab frame; log-log slope over the {PLATEAU_POINTS} smallest forces with"
                 f" $\\le{100 * PLATEAU_MAX_ERROR:.0f}\\%$"
                 f" error; visible if within $2\\sigma$ of 0 and"
                 f" $\\sigma<{PLATEAU_RESOLUTION:g}$; open if the host drifts at"
                 f" more than {DRIFT_SHARE_MAX:g} of the intruder's"
                 f" speed there (the friction is then the $N=1000$ box's,"
                 " Sec.~\\ref{sec:drift}), else yes if visible exactly"
                 " where the paper says, partly for two $\\varepsilon$"
                 + unstationary_note([r for e in main for r in main[e] if r["force"] <= 20]))


def small_force_claim(main: dict, records) -> list[Claim]:
    """Small-force friction (F = 5) against eps at host T = 1, with the intruder's temperature."""
    def intruder_temperature(eps, force):  # from the velocity variance across the force
        v = [M_INTRUDER * r["summary"]["intruder_vy_variance"] for r in runs_at(records, eps, force)]
        return float(np.mean(v)) if v else math.nan

    small = [(eps, r[0]["friction"], r[0]["friction_error"], r[0]["driving_temperature"],
              intruder_temperature(eps, SMALL_FORCE)) for eps in sorted(main, reverse=True)
             if (r := [x for x in main[eps] if x["force"] == SMALL_FORCE])]
    if len(small) != 3:
        return []
    falls = small[0][1] > small[1][1] > small[2][1]
    return [Claim("sim.small-force", PART, "--", r"small-force friction ($F_{ex}=5$)"
                                                 r" against $\varepsilon$ at host $T=1$",
                  "; ".join(f"$\\varepsilon={e}$: {z:.3g}$\\pm${dz:.2g}"
                            f" ($T_{{\\rm dr}}$={td:.3g}, intruder $T$={ti:.3g})"
                            for e, z, dz, td, ti in small),
                  "note", ("falls" if falls else "does not fall monotonically")
                  + " with decreasing $\\varepsilon$ (the paper's fitted $v_A$ grows); every disk, the intruder "
                  "too, is kicked at $T_{\\rm dr}$, but the intruder is only slightly hotter than the host", OWN)]


def claims(c) -> list[Claim]:
    main = c.main
    if not main:
        return []
    return ([collapse_claim(main), model_limits_claim(), minimum_claim(main), model_minimum_claim(),
             qualitative_fit_claim(main), plateau_claim(main)]
            + small_force_errors_claim(main)
            + small_force_claim(main, c.records))
