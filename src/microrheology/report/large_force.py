"""The large-force section of the report (analysis/report_large_force.py): the points per box size
drawn in its figures, its table of N -> infinity limits with the runs that are not stationary
flagged, the local exponent at the largest box and the numbers the text quotes. Everything here
reduces ``microrheology.large_force.limit_table`` entries (runs pulled along x at phi = 0.8).
"""
from __future__ import annotations

import math
from typing import Callable, Sequence

import numpy as np

from microrheology import large_force as lf
from microrheology.report import latex

#: the box sizes of the sweep, in the order the figures draw them
SIZES = (1000, 4000, 16000, 64000)
#: the text's numbers (paper/sections/large_force.tex)
NUMBERS = latex.MacroFile(("LFRuns", "LFSizes", "LFLimits", "LFConsistent", "LFExpTop", "LFExpTopErr",
                           "LFExpTopSize", "LFExpTopForces", "LFExpTopWhat", "LFFlagged",
                           "LFAheadTop", "LFTempTop", "LFSpreadRaw", "LFSpreadBox", "LFSpreadAhead", "LFJustified",
                           "LFJustifiedTop", "LFMegabytes", "LFSetUpShare",
                           "LFLnForce", "LFLnSizes", "LFLnSlope", "LFLnSlopeErr", "LFLnChi", "LFLnFlagged"))
#: the macros of ``large_force.log_size_fit`` (dashes where no force qualifies)
LN_NAMES = ("LFLnForce", "LFLnSizes", "LFLnSlope", "LFLnSlopeErr", "LFLnChi", "LFLnFlagged")
#: a box's run is flagged in the table where its state point is known not to be stationary
FLAG = "$^*$"


def size_points(entries: Sequence[dict], n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(force, friction, error) at box size ``n`` over the entries that have it (empty arrays if none)."""
    pts = [(t["force"], t["friction"][k], t["error"][k]) for t in entries
           for k, s in enumerate(t["sizes"]) if s == n]
    return tuple(np.array(c, float) for c in zip(*pts)) if pts else (np.array([]),) * 3


def limit_points(entries: Sequence[dict]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(force, limit, error) of the justified N -> infinity limits (a 1/N line that fails its chi^2
    test is no limit: the table lists it)."""
    pts = [(t["force"], t["justified"].intercept, t["justified"].intercept_error) for t in entries if t["justified"]]
    return tuple(np.array(c, float) for c in zip(*pts)) if pts else (np.array([]),) * 3


def unstationary(entry: dict) -> list[int]:
    """The box sizes of an entry whose state point is flagged not stationary (False, not None)."""
    return [n for n, ok in zip(entry["sizes"], entry["stationary"]) if ok is False]


def stationary_limit(entry: dict) -> lf.Extrapolation | None:
    """The 1/N line of an entry without its runs that are not stationary; None where none is
    flagged or fewer than two sizes remain."""
    drop = set(unstationary(entry))
    keep = [k for k, n in enumerate(entry["sizes"]) if n not in drop]
    if not drop or len(keep) < 2:
        return None
    sub = {"sizes": [entry["sizes"][k] for k in keep], "friction": entry["friction"][keep],
           "error": entry["error"][keep], "temperature": entry["temperature"][keep]}
    return lf.form_limits(sub)["1/N"]


def table_lines(table: dict) -> tuple[list[str], int, int]:
    """The table's lines (eps, F, each box's friction, the 1/N limit, the chi^2 of the three forms,
    the largest box's z-score, justified); a box whose run is not stationary carries FLAG. Also the
    number of limits tested (three sizes or more) and of those consistent with their largest box."""
    lines, limits, consistent = [], 0, 0
    for eps, entries in table.items():
        for t in entries:
            bad = set(unstationary(t))
            at = "; ".join(f"{n}{FLAG if n in bad else ''}: {latex.value_error(z, e)}"
                           for n, z, e in zip(t["sizes"], t["friction"], t["error"]))
            L = t["limit"]
            tested = L is not None and L.dof >= 1  # two sizes fix the line exactly: nothing to test
            limits += tested
            consistent += bool(tested and L.consistent)
            chi2 = "/".join(f"{f.chi2:.1f}" for f in t["forms"].values() if f is not None)
            lim = (f"{latex.value_error(L.intercept, L.intercept_error)} & "
                   + (f"{chi2} ({L.dof}) & {L.z_smallest_x:+.1f}" if tested else "-- & --") if L else "-- & -- & --")
            lines.append(rf"{eps} & {t['force']:g} & {at} & {lim} & {'yes' if t['justified'] else 'no'}\\")
    return lines, limits, consistent


def table_tex(table: dict) -> str:
    lines = table_lines(table)[0]
    return latex.longtable("llp{5.2cm}llll", r"$\varepsilon$ & $F_{ex}$ & $N$: $\zeta$ & $\zeta_\infty$ ($1/N$) & "
                           r"$\chi^2$ ($1/N$, $T-1$, $\sqrt T-1$; dof) & $z$ & just.", lines)


def flagged_text(table: dict) -> str:
    """The table's flagged runs in words, each with its state point's 1/N line without them."""
    out = []
    for eps, entries in table.items():
        for t in entries:
            bad = unstationary(t)
            if not bad:
                continue
            L, S = t["limit"], stationary_limit(t)
            without = (f"without it {latex.value_error(S.intercept, S.intercept_error)}, $\\chi^2={S.chi2:.1f}$"
                       f" ({S.dof} dof)" if S is not None else "without it no line")
            out.append(f"$\\varepsilon={eps}$, $F_{{ex}}={t['force']:g}$, $N={', '.join(map(str, bad))}$"
                       f" (the 1/N line through it {latex.value_error(L.intercept, L.intercept_error)},"
                       f" $\\chi^2={L.chi2:.1f}$; {without})")
    return "; ".join(out) if out else "none"


def top_exponent(entries: Sequence[dict], crossover: float | None) -> dict | None:
    """The local exponent between the two largest forces cached at the largest box: size, forces,
    exponent and error, and in words what that pair is (inside the crossover, i.e. below the force
    ``crossover`` from which the paper's system follows its law; runs not stationary). None
    below two forces."""
    largest = max((n for t in entries for n in t["sizes"]), default=None)
    here = [t for t in entries if largest in t["sizes"]][-2:]
    if len(here) < 2:
        return None
    f, z, e = (np.array([t[k][t["sizes"].index(largest)] if k != "force" else t[k] for t in here], float)
               for k in ("force", "friction", "error"))
    _, s, ds = lf.local_exponent(f, z, e)
    what = []
    if crossover is not None and f[0] < crossover:
        what.append(f"inside the crossover ($F_{{ex}}<F_\\times={crossover:g}$)")
    bad = [t["force"] for t in here if largest in unstationary(t)]
    if bad:
        what.append(f"the run at $F_{{ex}}={', '.join(f'{x:g}' for x in bad)}$ not stationary")
    return {"size": largest, "forces": (float(f[0]), float(f[1])), "exponent": float(s[-1]), "error": float(ds[-1]),
            "what": "; ".join(what) if what else "above the crossover, stationary runs"}


def collapse_spread(entries: Sequence[dict], temperature: Callable[[dict, int], float]) -> float:
    """rms spread of the boxes' curves mapped onto T = 1 (``large_force.heated_host_scaling``) with
    ``temperature(entry, k)`` of box k (NaN where the curves do not overlap in two boxes)."""
    curves = []
    for n in SIZES:
        sel = [(t["force"], t["friction"][k], temperature(t, k)) for t in entries
               for k, s in enumerate(t["sizes"]) if s == n and np.isfinite(temperature(t, k))]
        if len(sel) >= 2:
            curves.append(lf.heated_host_scaling(*map(np.array, zip(*sel))))
    return lf.collapse_spread(curves) if len(curves) >= 2 else math.nan


#: the three temperatures the scaling is tried with: none, the box average, the host ahead
SPREADS = {"LFSpreadRaw": lambda t, k: 1.0, "LFSpreadBox": lambda t, k: t["temperature"][k],
           "LFSpreadAhead": lambda t, k: t["ahead_temperature"][k]}


def numbers(table: dict, crossover: float | None, megabytes: float, set_up_share: float) -> dict:
    """NUMBERS' values from the limit tables (``table``: eps -> entries, eps = 0.9 first), the
    crossover of the paper's system, the size of the cached runs and their set-up share."""
    main = table[0.9]
    _, limits, consistent = table_lines(table)
    top = max(main, key=lambda t: (max(t["sizes"]), t["force"]))
    i = top["sizes"].index(max(top["sizes"]))
    ex = top_exponent(main, crossover)
    ln, fit = lf.log_size_fit(main) or (None, None)  # the force with no limit and most sizes, vs ln N
    out = {
        "LFRuns": sum(len(t["sizes"]) for eps in table for t in table[eps]),
        "LFSizes": ", ".join(str(n) for n in sorted({n for eps in table for t in table[eps] for n in t["sizes"]})),
        "LFLimits": limits, "LFConsistent": consistent,
        "LFExpTop": f"{ex['exponent']:.2f}" if ex else "--", "LFExpTopErr": f"{ex['error']:.2f}" if ex else "--",
        "LFExpTopSize": ex["size"] if ex else "--",
        "LFExpTopForces": f"{ex['forces'][0]:g} and {ex['forces'][1]:g}" if ex else "--",
        "LFExpTopWhat": ex["what"] if ex else "--", "LFFlagged": flagged_text(table),
        "LFAheadTop": f"{top['ahead_temperature'][i]:.3g}", "LFTempTop": f"{top['temperature'][i]:.3g}",
        **{k: (f"{100 * v:.0f}" if math.isfinite(v := collapse_spread(main, f)) else "--") for k, f in SPREADS.items()},
        "LFJustified": sum(bool(t["justified"]) for eps in table for t in table[eps]),
        "LFJustifiedTop": f"{max([t['force'] for t in main if t['justified']] or [0]):g}",
        "LFMegabytes": f"{megabytes:.1f}", "LFSetUpShare": f"{100 * set_up_share:.0f}"}
    if not fit:
        return {**out, **dict.fromkeys(LN_NAMES, "--"), "LFLnFlagged": ""}
    flagged = unstationary(ln)
    return {**out, "LFLnForce": f"{ln['force']:g}", "LFLnSizes": ", ".join(map(str, ln["sizes"])),
            "LFLnSlope": f"{fit.slope:.1f}", "LFLnSlopeErr": f"{fit.slope_error:.1f}",
            "LFLnChi": f"{fit.chi2:.1f}/{fit.dof}",
            "LFLnFlagged": (f"; it includes the run flagged {FLAG} at $N={', '.join(map(str, flagged))}$"
                            if flagged else "")}


def exponent_series(entries: Sequence[dict], n: int | None) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
    """Local exponents between neighbouring forces at box size ``n`` (None: of the justified limits);
    None below two points."""
    f, z, e = size_points(entries, n) if n is not None else limit_points(entries)
    return lf.local_exponent(f, z, e) if f.size >= 2 else None


def sweep_records(records: Sequence[dict], tasks) -> list[dict]:
    """The run records of a sweep's ``tasks`` (``campaign.plan`` tasks, matched by content key)."""
    keys = {t.key() for t in tasks}
    return [r for r in records if r["key"] in keys]


def cached_megabytes(tasks, cache) -> float:
    """Megabytes the cached files of ``tasks`` take in the folder ``cache`` (every file named by a key)."""
    return sum(f.stat().st_size for t in tasks for f in cache.glob(t.key() + ".*")) / 1e6
