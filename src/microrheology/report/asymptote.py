"""The report's section "The large-force asymptote": the collapse zeta = sqrt(F) Phi(zeta0 / sqrt F)
of the tilted dense-host runs, Phi(0), the local exponent against x, and the tilted friction
against F with its N -> infinity limits (``microrheology.asymptote``, ``large_force``).

``study(rows)`` gathers it from friction-table rows; ``numbers(study)`` gives the macros the
section quotes (``NUMBER_NAMES``); the notebook ``analysis/report_asymptote.py`` draws it.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Sequence

from microrheology import asymptote, large_force, track
from microrheology.campaign import reader as campaign_data
from microrheology.report import latex

# the host of the collapse: the main sweep's (campaign_data.PACKING_FRACTION, REFERENCE_RESTITUTION: the
# paper's phi = 0.8 at eps = 0.9), pulled along the golden slope
#: the smallest box that enters an N -> infinity limit (N = 1000 heats beyond the 1/N regime)
MIN_LIMIT_PARTICLES = 4000

NUMBER_NAMES = ("AsBoxPoints", "AsLimitPoints", "AsLeftOut", "AsXMin", "AsXMax", "AsEffectiveForce",
                "AsPhiZero", "AsPhiZeroStat", "AsPhiZeroSys", "AsPhiZeroForms", "AsSlope", "AsPowerDeltaChi",
                "AsSpreadRms", "AsSpreadChi", "AsSpreadWorst", "AsPairs", "AsPaperPhi", "AsBoltzmannPhi",
                "AsEnskogPhi", "AsExpTop", "AsExpTopStat", "AsExpTopSys", "AsDriftMax", "AsPhiZeroVerdict")


@dataclass
class Study:
    """What the section shows: the per-box collapse points, the limit points, Phi(0) (None with
    fewer than three non-driven limits), the collapse spread per box size, the equal-x pairs, the local
    exponents along the zeta0 ladder and between the limits, the low-density theories' Phi(0)
    and the tilted limit table at zeta0 = 1 (for the friction against F)."""

    points: list
    limits: list
    phi0: asymptote.Phi0Estimate | None
    spread: dict
    pairs: list
    ladder_exponents: list
    limit_exponents: list
    theory: dict
    tilted: list = field(default_factory=list)


def study(rows: Sequence) -> Study:
    points = asymptote.collapse_points(rows, campaign_data.PACKING_FRACTION, campaign_data.REFERENCE_RESTITUTION)
    limits = limit_points(rows)
    phi0 = phi0_from_limits(limits)
    spread = box_spreads(points)
    stationary = [r for r in rows if r["stationary"] is True]
    tilted = large_force.limit_table(stationary, campaign_data.REFERENCE_RESTITUTION, campaign_data.PACKING_FRACTION,
                                     campaign_data.BARE_FRICTION, MIN_LIMIT_PARTICLES, 0.0, track.GOLDEN_SLOPE)
    return Study(points, limits, phi0, spread, asymptote.equal_x_pairs(points), asymptote.local_exponents(points),
                 limit_exponents(tilted),
                 asymptote.kinetic_phi0(campaign_data.PACKING_FRACTION, campaign_data.REFERENCE_RESTITUTION), tilted)


#: a box's collapse is judged on at least this many non-driven points (the quadratic form has 3 parameters)
MIN_SPREAD_POINTS = 4


def box_spreads(points: Sequence[dict]) -> dict:
    """``asymptote.collapse_spread`` per box size N (the box's heating differs between N, so the
    points collapse per box, and across boxes only in the limit), for the N with at least
    ``MIN_SPREAD_POINTS`` non-driven points."""
    boxes: dict[int, list] = {}
    for p in points:
        boxes.setdefault(p["particles"], []).append(p)
    return {n: asymptote.collapse_spread(sel) for n, sel in sorted(boxes.items())
            if sum(not p["driven"] for p in sel) >= MIN_SPREAD_POINTS}


def limit_points(rows: Sequence) -> list:
    """The collapse's N -> infinity limit points of the section's host (``asymptote.limit_points``)."""
    return asymptote.limit_points(rows, campaign_data.PACKING_FRACTION, campaign_data.REFERENCE_RESTITUTION,
                                  min_particles=MIN_LIMIT_PARTICLES)


def fitted_limits(limits: Sequence[dict]) -> list[dict]:
    """The limit points Phi(0) is fitted through: the non-driven ones, in order."""
    return [p for p in limits if not p["driven"]]


def phi0_from_limits(limits: Sequence[dict]) -> asymptote.Phi0Estimate | None:
    """Phi(0) through the non-driven limit points (``asymptote.phi0_estimate``), None below three."""
    kept = fitted_limits(limits)
    if len(kept) < 3:
        return None
    return asymptote.phi0_estimate([p["x"] for p in kept], [p["phi"] for p in kept], [p["phi_error"] for p in kept])


def worst_limit(s: Study) -> tuple[int, dict]:
    """(index, limit) of the non-driven limit furthest from the linear fit, in its errors."""
    k = max(range(len(s.phi0.residuals)), key=lambda i: abs(s.phi0.residuals[i]))
    return k, fitted_limits(s.limits)[k]


def box_points(s: Study, particles: int) -> list[dict]:
    """The collapse points of one box size (for the figure: one colour per box)."""
    return [p for p in s.points if p["particles"] == particles]


def box_series(s: Study, particles: int) -> tuple[list, list, list]:
    """(forces, friction, error) of the tilted zeta0 = 1 limit table at one box size, by force."""
    pts = [(t["force"], t["friction"][t["sizes"].index(particles)], t["error"][t["sizes"].index(particles)])
           for t in s.tilted if particles in t["sizes"]]
    return tuple(list(c) for c in zip(*pts)) if pts else ([], [], [])


def limit_exponents(entries: Sequence[dict]) -> list[large_force.ExponentEstimate]:
    """d ln zeta_inf / d ln F between neighbouring forces of a limit table, with both errors."""
    have = [t for t in entries if t["estimate"] is not None]
    return [e for a, b in zip(have, have[1:]) if (e := large_force.exponent_estimate(a, b)) is not None]


def _fmt(x: float, digits: int = 3) -> str:
    return f"{x:.{digits}f}" if math.isfinite(x) else "--"


def numbers(s: Study) -> dict:
    """The section's macros (``NUMBER_NAMES``), ``--`` where the data do not give one."""
    xs = [p["x"] for p in s.points if not p["driven"]] or [math.nan]
    e = s.phi0
    fits = "; ".join(f"{k}: {_fmt(f.phi0)} ($\\chi^2$ {f.chi2:.1f}/{f.dof}"
                     + (", fails" if k in e.failing or (k == "linear" and not e.valid) else "")
                     + ")" for k, f in e.fits.items() if k != "power") if e else "--"
    if e and e.sys_from_failing:
        fits += " (no second form passes its $\\chi^2$ test: the systematic error is the spread to those that fail)"
    if e and not e.valid:
        k, worst = worst_limit(s)
        fits += (f". The central form fails its $\\chi^2$ test, so these limits give no $\\Phi(0)$ and the claims"
                 f" row judges the measured window only; the limit furthest from the line is that of"
                 f" $F_{{ex}}={worst['force']:g}$, $\\zeta_0={worst['bare_friction']:g}$ ($x={worst['x']:.4f}$,"
                 f" {e.residuals[k]:+.1f} errors)")
    top = s.limit_exponents[-1] if s.limit_exponents else None
    n_spread = max(s.spread, default=None)  # the largest box with enough points
    sp = s.spread.get(n_spread)
    worst = sp["worst"] if sp else None
    return dict(zip(NUMBER_NAMES, (
        len(s.points), len(s.limits), len([p for p in s.points if p["driven"]]),
        f"{min(xs):.5f}", f"{max(xs):.4f}", f"{1.0 / min(xs) ** 2:.0f}" if math.isfinite(min(xs)) else "--",
        _fmt(e.value) if e else "--", _fmt(e.stat) if e else "--", _fmt(e.sys) if e else "--", fits,
        f"{e.fits['linear'].params[1]:.1f}" if e else "--", f"{e.power_delta_chi2:.1f}" if e else "--",
        f"{100 * sp['rms_relative']:.1f} ($N={n_spread}$)" if sp else "--",
        f"{sp['chi2']:.1f}/{sp['dof']}" if sp else "--",
        (f"$F_{{ex}}={worst[0]:g}$, $\\zeta_0={worst[1]:g}$, $N={worst[2]}$ ($z={worst[3]:+.1f}$)" if worst else "--"),
        "; ".join(f"$N={p['particles']}$, $x={p['x']:.5f}$: {latex.measured(p['phi'][0], math.nan)} "
                  f"($F_{{ex}}={p['forces'][0]:g}$) against {p['phi'][1]:.4g} ($F_{{ex}}={p['forces'][1]:g}$), "
                  f"$z={p['z']:+.1f}$" for p in s.pairs) or "--",
        _fmt(s.theory["paper"], 2), _fmt(s.theory["boltzmann"], 2), _fmt(s.theory["enskog"], 2),
        _fmt(top.value) if top else "--", _fmt(top.stat) if top else "--", _fmt(top.sys) if top else "--",
        f"{100 * max(p['drift_fraction'] for p in s.points):.1f}" if s.points else "--", phi0_verdict(e))))


def phi0_verdict(e: asymptote.Phi0Estimate | None) -> str:
    """Whether the limits give Phi(0), as a clause: the value with both errors, or why not."""
    if e is None:
        return "--"
    if e.valid:
        return rf"through the limits $\Phi(0)={_fmt(e.value)}\pm{_fmt(e.stat)}$ (stat.) $\pm{_fmt(e.sys)}$ (syst.)"
    c = e.fits["linear"]
    return (rf"the limits do not answer it yet: the line $\Phi(0)+cx$ through them fails its $\chi^2$ test"
            rf" ({c.chi2:.1f}/{c.dof}; forced through them, $\Phi(0)={_fmt(e.value)}$)")


def limit_table_text(s: Study) -> str:
    """LaTeX rows: each N -> infinity limit of the collapse (F, zeta0, boxes, Phi with its
    statistical and systematic error, the forms left out)."""
    lines = [rf"{p['force']:g} & {p['bare_friction']:g} & {', '.join(map(str, p['sizes']))} & {p['x']:.5f} & "
             rf"{p['phi']:.4f} & {p['phi_stat']:.4f} & {p['phi_sys']:.4f} & {', '.join(p['failing']) or '--'}\\"
             for p in s.limits]
    return latex.booktabs("rrlrrrrl", r"$F_{ex}$ & $\zeta_0$ & $N$ & $x$ &"
                                      r" $\Phi_\infty$ & stat. & syst. & forms left out",
                          lines or [r"\multicolumn{8}{c}{no limit yet}\\"])
