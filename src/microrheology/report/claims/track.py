"""Claims of part "large forces" judged on the track sweep: stationary runs pulled along the golden
slope, whose intruder does not run in its own track (``track_study``; report Sec. "The intruder's own
track"). The laws are judged in TRACK_WINDOW, above the crossover of the tilted runs, on justified
N -> infinity limits where there are two, else on the largest stationary tilted box at forces
where that box agrees with the justified limit (no finite-size effect left), and never inside the
crossover.
"""
from __future__ import annotations

import math

import numpy as np

from microrheology import track_study
from microrheology.campaign import point
from microrheology.campaign.tables import select
from microrheology.report.claims.data import near_half, unstationary_note, unstationary_points_note
from microrheology.report.claims.registry import OWN, Claim
from microrheology.report.references import collision_rate_ratio

PART = "Large forces"
#: forces of the tilted runs above their crossover (at N = 16000 the local exponent is 0.47 from 5000 on)
TRACK_WINDOW = 5000.0
SQRT_TOL = 0.05  # as the axial rows: an exponent "is" 1/2 within two standard errors or this
ZETA0_TOL = 0.1  # "independent of zeta0": within 10 %
AGREE_Z = 2.0  # the largest box "is" the limit where they differ by less than this many errors
FALL_Z = 3.0  # a fall with N is real beyond this many errors


def _tilted(table, **match):
    return track_study.stationary_rows(select(table, pull_slope=track_study.track.GOLDEN_SLOPE, **match))


def _box_is_limit(entry, size) -> float | None:
    """z of the box ``size`` against the entry's justified limit (None without either)."""
    lim = entry.get("justified") if entry else None
    if lim is None or size not in entry["sizes"]:
        return None
    k = entry["sizes"].index(size)
    return (entry["friction"][k] - lim.intercept) / math.hypot(entry["error"][k], lim.intercept_error)


def sqrt_claim(table) -> list[Claim]:
    """zeta ~ sqrt(F) for N -> infinity, tilted, in TRACK_WINDOW (see the module docstring)."""
    limits = {t["force"]: t for t in track_study.tilted_limits(table, min_particles=4000)}
    between = track_study.limit_exponent(list(limits.values()), TRACK_WINDOW)
    if between is not None:
        f1, f2, s, e = between
        verdict = "yes" if near_half(s, e, SQRT_TOL) else "no"
        number = f"justified limits, $F={f1:g}\\to{f2:g}$: {s:.3f}$\\pm${e:.3f}"
    else:
        sizes = sorted({r["particles"] for r in _tilted(table) if r["force"] >= TRACK_WINDOW})
        box = max(sizes, key=lambda n: (len([r for r in _tilted(table, particles=n) if r["force"] >= TRACK_WINDOW]), n),
                  default=None)
        exps = track_study.tilted_exponents(table, box, min_force=TRACK_WINDOW) if box else None
        if exps is None:
            return [Claim("lf.track.sqrt", PART, "Sec.~I", r"$\zeta\propto\sqrt{F_{ex}}$, $N\to\infty$, no own track",
                          "too few stationary tilted forces", "open", f"tilted runs at $F\\ge{TRACK_WINDOW:g}$")]
        z = _box_is_limit(limits.get(TRACK_WINDOW), box)
        _, s, e = exps
        number = (f"$N={box}$: " + ", ".join(f"{k:.3f}$\\pm${d:.3f}" for k, d in zip(s, e))
                  + (f"; at $F={TRACK_WINDOW:g}$ this box is the justified limit ($z={z:+.1f}$)" if z is not None else ""))
        ok = near_half(s[-1], e[-1], SQRT_TOL)
        verdict = ("partly" if ok else "no") if z is not None and abs(z) < AGREE_Z else "open"
    return [Claim("lf.track.sqrt", PART, "Sec.~I", r"$\zeta\propto\sqrt{F_{ex}}$ for $F_{ex}\gg1$, $N\to\infty$"
                  r" (tilted pull, Sec.~\ref{sec:track})", number, verdict,
                  f"$F\\ge{TRACK_WINDOW:g}$, stationary tilted runs: yes/no on two justified limits (within $2\\sigma$ or"
                  f" {SQRT_TOL:g} of 1/2); else on the largest box where it is the limit ($|z|<{AGREE_Z:g}$): partly"
                  " if its last local exponent is near 1/2, no if not; open otherwise")]


def zeta0_claim(table) -> list[Claim]:
    """zeta independent of zeta0 at TRACK_WINDOW, tilted, in the box that is the limit there."""
    ref = {r["particles"]: r for r in _tilted(table, packing_fraction=point.PACKING_FRACTION, restitution=0.9,
                                                  bare_friction=1.0, force=TRACK_WINDOW)}
    others = [r for z0 in (0.5, 2.0) for r in _tilted(table, packing_fraction=point.PACKING_FRACTION, restitution=0.9,
                                                      bare_friction=z0, force=TRACK_WINDOW) if r["particles"] in ref]
    if not others:
        return []
    limit = {t["force"]: t for t in track_study.tilted_limits(table, min_particles=4000)}.get(TRACK_WINDOW)
    parts, diffs = [], []
    for r in others:
        a = ref[r["particles"]]
        d = r["friction"] / a["friction"] - 1.0
        e = math.hypot(r["friction_error"] / r["friction"], a["friction_error"] / a["friction"])
        diffs.append((d, e, _box_is_limit(limit, r["particles"])))
        parts.append(f"$\\zeta_0={r['bare_friction']:g}$, $N={r['particles']}$: {100 * d:+.1f}$\\pm${100 * e:.1f}\\%")
    at_limit = all(z is not None and abs(z) < AGREE_Z for *_, z in diffs)
    within = all(abs(d) < ZETA0_TOL for d, _, _ in diffs)
    verdict = ("yes" if within else "no") if at_limit else ("partly" if within else "open")
    return [Claim("lf.track.zeta0", PART, "Sec.~III", r"at large forces $\zeta$ is independent of $\zeta_0$"
                  r" (tilted pull)", "; ".join(parts), verdict,
                  f"$F={TRACK_WINDOW:g}$ against $\\zeta_0=1$ in the same box: yes/no within {100 * ZETA0_TOL:.0f}\\% where"
                  " that box is the justified limit at $\\zeta_0=1$, partly/open if it is not")]


def density_claim(table, records) -> list[Claim]:
    """The exponent over F = 1000 -> 5000 of the tilted N = 16000 boxes at every density, with the
    intruder's collision rate against an undisturbed host's (nu/nu_B)."""
    rows = {}
    for r in _tilted(table, restitution=0.9, bare_friction=1.0, particles=16000):
        rows.setdefault(r["packing_fraction"], {})[r["force"]] = r
    ratio = {}
    for rec in records:
        p = rec["parameters"]
        if p.get("pull_slope") and p["restitution"] == 0.9 and p["particles"] == 16000 and p["equilibration"] > 0:
            ratio.setdefault(p["packing_fraction"], []).append(collision_rate_ratio(p, rec["summary"]))
    parts = []
    for phi, by_f in sorted(rows.items()):
        if 1000.0 in by_f and TRACK_WINDOW in by_f:
            a, b = by_f[1000.0], by_f[TRACK_WINDOW]
            s = math.log(b["friction"] / a["friction"]) / math.log(TRACK_WINDOW / 1000.0)
            nu = f", $\\nu/\\nu_B={np.mean(ratio[phi]):.2f}$" if phi in ratio and phi < point.PACKING_FRACTION else ""
            parts.append(f"$\\varphi={phi:g}$: {s:.2f}{nu}")
    if len(parts) < 2:
        return []
    points = [r for r in select(table, pull_slope=track_study.track.GOLDEN_SLOPE, restitution=0.9, bare_friction=1.0,
                              particles=16000) if r["force"] in (1000.0, TRACK_WINDOW)]
    return [Claim("lf.track.density", PART, "Sec.~III", r"the scaling law is independent of the packing fraction"
                  r" (tilted pull, $N=16000$)", "exponent $F=1000\\to5000$: " + "; ".join(parts)
                  + unstationary_points_note(points, "left out, not stationary"), "open",
                  "the only window the tilted runs have at every density starts inside the dense host's crossover"
                  " (local exponent 0.39 at $F=1000$--2000): no verdict above it")]


def track_fall_claim(table) -> list[Claim]:
    """Own check: the axial ln N fall at TRACK_WINDOW is the intruder's own track (tilted: no fall
    from N = 16000 to 64000; along x: a fall)."""
    match = dict(packing_fraction=point.PACKING_FRACTION, restitution=0.9, bare_friction=1.0, force=TRACK_WINDOW)
    t = {r["particles"]: r for r in _tilted(table, **match)}
    x = {r["particles"]: r for r in select(table, **match)}
    if not ({16000, 64000} <= set(t) and {16000, 64000} <= set(x)):
        return []

    def z(rows):
        a, b = rows[16000], rows[64000]
        return (b["friction"] - a["friction"]) / math.hypot(a["friction_error"], b["friction_error"])

    zt, zx = z(t), z(x)
    verdict = "yes" if abs(zt) < FALL_Z and zx < -FALL_Z else "no"
    return [Claim("lf.track.fall", PART, "--", r"the $\ln N$ fall pulled along $x$ is the intruder's own track",
                  f"$N=16000\\to64000$ at $F={TRACK_WINDOW:g}$: tilted {t[16000]['friction']:.1f}$\\to${t[64000]['friction']:.1f}"
                  f" ($z={zt:+.1f}$), along $x$ {x[16000]['friction']:.1f}$\\to${x[64000]['friction']:.1f} ($z={zx:+.1f}$)"
                  + unstationary_note([x[16000], x[64000]]).replace("left out, not stationary", "along $x$ not stationary"),
                  verdict, f"yes if the tilted friction does not move ($|z|<{FALL_Z:g}$) while along $x$ it falls ($z<-{FALL_Z:g}$)",
                  OWN)]


def claims(c) -> list[Claim]:
    t = c.table
    return sqrt_claim(t) + density_claim(t, c.records) + zeta0_claim(t) + track_fall_claim(t)
