"""The dilute-host section's tables and numbers as LaTeX (``microrheology.dilute_host`` and
``microrheology.dilute_lane`` reduce)."""
from __future__ import annotations

from typing import Sequence

from microrheology.dilute_host import TableRow
from microrheology.dilute_lane import Rerun, Settling, drift
from microrheology.report import latex
from microrheology.report.large_force import FLAG

NUMBERS = latex.MacroFile(("DHRuns", "DHSizes", "DHJustified", "DHTempLow", "DHTempHigh", "DHFreshLow",
                           "DHFreshHigh", "DHEnskogLow", "DHEnskogHigh", "DHKineticLow", "DHKineticHigh",
                           "DHRateLow", "DHRateHigh", "DHUndisturbed", "DHCpuHours", "DHMegabytes"))


def table_tex(table: Sequence[TableRow]) -> str:
    """One line per box (FLAG: its state point is not stationary); the estimate for N -> infinity of
    the stationary boxes and its ratios on the largest box's line."""
    lines = []
    for r in table:
        tail = "& &"
        if r.largest and r.estimate is not None:
            value, error, what = r.estimate
            what = what if what == "limit" else f"${what}$"
            tail = (rf"{latex.value_error(value, error)} ({what}) & {r.over_theory['Enskog']:.2f} & "
                    rf"{r.over_theory['kinetic theory']:.2f}")
        lines.append(rf"{r.packing_fraction:g} & {r.force:g} & {r.particles} &"
                     rf" {latex.value_error(r.friction, r.error)}{FLAG if r.stationary is False else ''} & "
                     rf"{latex.sig(r.temperature)} & {latex.sig(r.fresh_temperature)} & {latex.sig(r.rate_ratio, 2)} & "
                     rf"{tail}\\")
    return latex.longtable("llllllllll", r"$\varphi$ & $F_{ex}$ & $N$ & $\zeta$ &"
                                         r" $T$ & $T_{\rm fresh}$ & $\nu/\nu_B$ & "
                           r"$\zeta_\infty$ & /Enskog & /KT", lines)


def numbers_tex(n: dict) -> str:
    """``NUMBERS`` from ``dilute_host.numbers``."""
    def pair(key, fmt):
        return (fmt(n[key][0]), fmt(n[key][1])) if n[key] else ("--", "--")
    t, fr, en, kt, ra = (pair("temperature", latex.sig), pair("fresh", latex.sig), pair("enskog", "{:.2f}".format),
                         pair("kinetic", "{:.2f}".format), pair("rate", "{:.2f}".format))
    und = "; ".join(rf"$\varphi={phi:g}$, $F_{{ex}}={f:g}$: {b:.2f}, {e:.2f}" for phi, f, b, e in n["undisturbed"])
    return NUMBERS.text({"DHRuns": n["runs"], "DHSizes": ", ".join(map(str, n["sizes"])), "DHJustified": n["justified"],
                         "DHTempLow": t[0], "DHTempHigh": t[1], "DHFreshLow": fr[0], "DHFreshHigh": fr[1],
                         "DHEnskogLow": en[0], "DHEnskogHigh": en[1], "DHKineticLow": kt[0], "DHKineticHigh": kt[1],
                         "DHRateLow": ra[0], "DHRateHigh": ra[1], "DHUndisturbed": und or "none",
                         "DHCpuHours": f"{n['cpu_hours']:.2f}", "DHMegabytes": f"{n['megabytes']:.1f}"})


LANE_NUMBERS = latex.MacroFile(("DLSettleOld", "DLExponents", "DLDrift", "DLReruns", "DLEquilibration"))


def _point(p) -> str:
    pull = "along $x$" if p.is_axial() else "tilted"
    return rf"$\varphi={p.packing_fraction:g}$, $F_{{ex}}={p.force:g}$, $N={p.particles}$ {pull}"


def lane_table_tex(reruns: Sequence[Rerun], after: dict) -> str:
    """One line per rerun state point: friction, nu/nu_B and mean halves z of the superseded runs and
    of the reruns; the reruns' equilibration in laps and whether their velocity profile is flat from
    the start of the measurement (``after``: ``dilute_lane.split_settling``; -- : one rerun); *: the point is not
    stationary."""
    lines = []
    for r in reruns:
        s = after.get(r.point)
        laps, flat = "--", "--"
        if s is not None:
            laps = f"{s.equilibration / s.lap_time:.0f}"
            flat = ("no" if s.settled is None else "yes" if s.settled == s.equilibration
                    else f"from {s.laps:.0f} laps")
        before, now = (latex.measured(x.friction, x.error) + ("" if x.stationary else "$^*$")
                       for x in (r.before, r.after))
        lines.append(rf"{r.point.packing_fraction:g} & {'$x$' if r.point.is_axial() else 'tilted'} & "
                     rf"{r.point.force:g} & {r.point.particles} & {before} ({r.before.runs}) & {now} ({r.after.runs})"
                     rf" & {r.before.rate_ratio:.2f} & {r.after.rate_ratio:.2f} & {r.before.mean_z:+.1f} & "
                     rf"{r.after.mean_z:+.1f} & {laps} & {flat}\\")
    return latex.booktabs("rlrrllrrrrrl", r"$\varphi$ & pull & $F_{ex}$ & $N$ & $\zeta$ before (runs) &"
                                          r" after (runs) & $\nu/\nu_B$ before & after & $\bar z$ before & after &"
                                          r" eq.\ (laps) & flat", lines)


def lane_numbers_tex(reruns: Sequence[Rerun], old: Sequence[Settling], exponents: dict[float, tuple | None],
                     equilibration: float) -> str:
    """``LANE_NUMBERS``: the settling of the runs with the old equilibration (``old``:
    ``dilute_lane.split_settling``), the dilute exponent before and after per packing fraction
    (``dilute_lane.exponent_change``), the reruns' drift (``dilute_lane.drift``) and equilibration."""
    parts = [rf"{_point(s.point)} ({s.runs} runs of {s.duration:g} after {s.equilibration:g}): "
             + ("not flat by their end" if s.settled is None else
                rf"flat from {s.settled:.0f} time units after the pull started ({s.laps:.1f} laps; the first"
                rf" window {100 * (1 - s.first_window):.0f}\% below the late mean)") for s in old]
    ex = []
    for phi, e in exponents.items():
        if e is not None:
            b, a = (rf"{x.value:.2f}$\pm${x.error:.2f}" + ("" if x.stationary else " (a point not stationary)")
                    for x in e)
            ex.append(rf"$\varphi={phi:g}$: {b} before, {a} after")
    mean_z, combined, n = drift(reruns)
    return LANE_NUMBERS.text({"DLSettleOld": "; ".join(parts) or "none", "DLExponents": "; ".join(ex) or "--",
                              "DLDrift": f"mean $z={mean_z:+.2f}$, combined $Z={combined:+.2f}$ over {n} reruns",
                              "DLReruns": str(n), "DLEquilibration": f"{equilibration:g}"})
