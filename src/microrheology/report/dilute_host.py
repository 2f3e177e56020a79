"""The dilute-host section's table and numbers as LaTeX (``microrheology.dilute_host`` reduces)."""
from __future__ import annotations

from typing import Sequence

from microrheology.dilute_host import TableRow
from microrheology.report import latex

NUMBERS = latex.MacroFile(("DHRuns", "DHSizes", "DHJustified", "DHTempLow", "DHTempHigh", "DHFreshLow",
                           "DHFreshHigh", "DHEnskogLow", "DHEnskogHigh", "DHKineticLow", "DHKineticHigh",
                           "DHRateLow", "DHRateHigh", "DHUndisturbed", "DHCpuHours", "DHMegabytes"))


def table_tex(table: Sequence[TableRow]) -> str:
    """One line per box; the estimate for N -> infinity and its ratios on the largest box's line."""
    lines = []
    for r in table:
        tail = "& &"
        if r.largest:
            value, error, what = r.estimate
            what = what if what == "limit" else f"${what}$"
            tail = (rf"{latex.value_error(value, error)} ({what}) & {r.over_theory['Enskog']:.2f} & "
                    rf"{r.over_theory['kinetic theory']:.2f}")
        lines.append(rf"{r.packing_fraction:g} & {r.force:g} & {r.particles} &"
                     rf" {latex.value_error(r.friction, r.error)} & "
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
