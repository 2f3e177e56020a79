"""Claims part "schematic model" (paper Sec. II A, Fig. 1, Eqs. 2-6): the text's statements about
Fig. 1 as tests on computed friction curves, and the stability condition nu_s > F (Eq. 5).

Fig. 1's v_A and sigma are not printed: the curves use v_A = 200 (the paper's Fig. 2 fit at
eps = 0.9) and sigma = -0.1, -0.05, -0.01, -0.001. The printed Eq. (2) diverges: that is one
error of the printed text (``printed_equation_claim``, where and how much). The text's claims
about Fig. 1 are judged on the reconstructed equation (``FIGURE_FORMULATION``, chosen in the MCT
section because it reproduces the text) and marked RECONSTRUCTED: "reproduced with the
reconstructed Eq. (2)", counted apart from the claims judged on the paper's own equations.
Each rule is yes / partly / no with the thresholds below, named after the paper's words.
"""
from __future__ import annotations

import math

import numpy as np

from microrheology.mct import friction_curve
from microrheology.mct.correlators import BLOCK_SIZE, solve_host, solve_probe
from microrheology.mct.equations import FIGURE_FORMULATION
from microrheology.mct.fig1_claims import ONSET_DROP, Curves, compute_curves
from microrheology.report.claims import margins
from microrheology.report.claims.margins import Estimate, Margin
from microrheology.report.claims.registry import PRINTED, RECONSTRUCTED, Claim

PART = "Schematic model"
V_A = 200.0  # Fig. 1's v_A is not printed: the paper's Fig. 2 fit at eps = 0.9
SIGMAS = (-0.1, -0.05, -0.01, -0.001)
FORCES = np.logspace(-2, 4, 31)
# "constant for small forces ... extends to forces of order unity"
PLATEAU_F = 0.3  # |zeta(F)/zeta(0.01) - 1| below PLATEAU_TOL for F <= PLATEAU_F
PLATEAU_TOL = 0.05
GLASS_FACTOR = 100.0  # "increases drastically": zeta(F_min) grows by more than this over the sigma set
# "starting around F ~ 1": the first F with zeta < ONSET_DROP zeta(F_min) (``fig1_claims``) ...
ONSET_AROUND = 3.0  # ... within a factor 3 of 1: yes; within ONSET_PARTLY: partly (say where)
ONSET_PARTLY = 10.0
# "approaches the limiting value zeta0 and remains there": flat last decade (max/min < 1 + BARE_FLAT) ...
BARE_FLAT = 0.1
BARE_NEAR = 0.1  # ... at zeta(F_max) < (1 + BARE_NEAR) zeta0: yes; below (1 + BARE_PARTLY) zeta0: partly
BARE_PARTLY = 0.5
# "a minimum around F ~ 100 and starts increasing": within half a decade of 100 (a decade: partly) ...
MIN_RANGE = (10 ** 1.5, 10 ** 2.5)
MIN_PARTLY = (10.0, 1000.0)
RISE_FACTOR = 2.0  # ... and zeta(F_max) > RISE_FACTOR zeta_min
EQUIV_F = 10.0  # "(a) and (b) almost equivalent in linear-response and thinning regimes"
EQUIV_TOL = 0.05
# Eq. (5): the memoryless probe, nu_s = (1 +- STABILITY_STEP) F on STABILITY_FORCES
STABILITY_FORCES = np.logspace(-2, 4, 25)
STABILITY_STEP = 0.01


# The numerical error of a rule's value (the curves are computed, not measured): the change of the
# value when the solver's blocks are doubled (``fine`` curves, FINE_BLOCK_SIZE points per block, half
# the time step everywhere) and, for the onset and the minimum, which fall between grid forces, the
# change when every second force is dropped (the error of the coarser grid: an upper bound for
# FORCES), added in quadrature. A verdict within one such error of its threshold is "open (at the
# threshold)" (``margins``).
FINE_BLOCK_SIZE = 2 * BLOCK_SIZE
#: verdict ranks for the worst curve of a rule: at the threshold ranks half-way above its bad side
PLATEAU_WHAT = "|\\zeta/\\zeta(10^{-2})-1|<"  # the quantities the margins are on (LaTeX math)
EQUIV_WHAT = "|\\zeta_a/\\zeta_b-1|<"
GLASS_WHAT = "\\zeta_{\\rm near}/\\zeta_{\\rm far}>"
RANK = {"no": 0.0, "partly": 1.0, "yes": 2.0, "open": -1.0}


def _rank(m: Margin) -> float:
    return RANK[m.sides[1]] + 0.5 if m.at_threshold else RANK[m.verdict]


def _margin(item) -> Margin:
    """A rule's entry per curve: its Margin, or (Margin, the value as shown in the table)."""
    return item[0] if isinstance(item, tuple) else item


def _worst(per_curve: dict) -> tuple[str, Margin]:
    """(label, margin) of the curve whose verdict is worst."""
    def key(item):  # the worst verdict; among equal ones the value furthest on the bad side
        m = _margin(item[1])
        v = m.estimate.value
        return _rank(m), (-v if m.good_side == "below" else v) if math.isfinite(v) else -math.inf
    label, item = min(per_curve.items(), key=key)
    return label, _margin(item)


def crossing_force(forces, z, level: float) -> float:
    """The force where zeta first falls below ``level``, interpolated linearly in (ln F, ln zeta)
    between the grid forces around it (NaN if never, or after a non-finite point)."""
    below = np.nonzero(np.isfinite(z) & (z < level))[0]
    if below.size == 0 or below[0] == 0 or not np.all(np.isfinite(z[:below[0] + 1])):
        return math.nan
    k = below[0]
    lf, lz = np.log(forces[k - 1:k + 1]), np.log(z[k - 1:k + 1])
    return float(np.exp(lf[0] + (math.log(level) - lz[0]) * (lf[1] - lf[0]) / (lz[1] - lz[0])))


def minimum_force(forces, z) -> float:
    """The force of the minimum of zeta, the vertex of the parabola in (ln F, ln zeta) through the
    lowest grid point and its neighbours (the grid point itself at an end of the grid)."""
    k = int(np.argmin(z))
    if k == 0 or k == len(z) - 1:
        return float(forces[k])
    x, y = np.log(forces[k - 1:k + 2]), np.log(z[k - 1:k + 2])
    a, b, _ = np.polyfit(x, y, 2)
    return float(np.exp(-b / (2 * a)))


def onset_value(forces, z) -> float:
    """log10 of the thinning onset (the ONSET_DROP crossing of zeta(F_min)), NaN without one."""
    if not np.isfinite(z[0]):
        return math.nan
    return math.log10(crossing_force(forces, z, ONSET_DROP * z[0]))


def _estimate(value, fine_value, coarse_value=None) -> Estimate:
    """``value`` with its numerical error (block doubling, and the every-second-force grid)."""
    solver = abs(fine_value - value) if fine_value is not None else 0.0
    grid = abs(coarse_value - value) if coarse_value is not None else 0.0
    err = math.hypot(solver, grid)
    return Estimate(value, math.inf if math.isnan(err) else err)  # a diverged refinement decides nothing


def _diverged(what: str) -> Margin:
    return Margin(Estimate(math.nan, 0.0), math.nan, math.nan, math.nan, "no", ("yes", "no"), what=what)


def _coarse(c: Curves) -> Curves:
    """The curves on every second force (for the force-grid error)."""
    return Curves(c.formulation, c.v_A, c.sigmas, c.forces[::2],
                  {cl: {s: z[::2] for s, z in zs.items()} for cl, zs in c.friction.items()})


def _plateau(c: Curves, fine: Curves | None) -> dict:
    out = {}
    m = c.forces <= PLATEAU_F

    def dev(z):
        return float(np.max(np.abs(z[m] / z[0] - 1))) if np.all(np.isfinite(z[m])) else math.nan
    for cl, zs in c.friction.items():
        for s, z in zs.items():
            v = dev(z)
            est = _estimate(v, dev(fine.friction[cl][s]) if fine else None)
            out[f"{cl} {s:g}"] = (margins.below(est, PLATEAU_TOL, what=PLATEAU_WHAT) if math.isfinite(v)
                                  else _diverged(PLATEAU_WHAT))
    return out


def _glass(c: Curves, fine: Curves | None) -> dict:
    out = {}
    order = np.argsort(np.abs(np.array(c.sigmas)))[::-1]  # far -> near the transition

    def ratio(cl, curves):
        z0 = np.array([curves.friction[cl][s][0] for s in c.sigmas])[order]
        return float(z0[-1] / z0[0]) if np.all(np.isfinite(z0)) and np.all(np.diff(z0) > 0) else math.nan
    for cl in c.friction:
        v = ratio(cl, c)
        out[cl] = (margins.above(_estimate(v, ratio(cl, fine) if fine else None), GLASS_FACTOR, what=GLASS_WHAT)
                   if math.isfinite(v) else _diverged(GLASS_WHAT))
    return out


def _thinning(c: Curves, fine: Curves | None) -> dict:
    out, coarse = {}, _coarse(c)
    edges = ((math.log10(ONSET_AROUND), "yes"), (math.log10(ONSET_PARTLY), "partly"))
    for cl, zs in c.friction.items():
        for s, z in zs.items():
            v = onset_value(c.forces, z)
            if not math.isfinite(v):
                out[f"{cl} {s:g}"] = _diverged("|\\log_{10}F_o|<")
                continue
            est = _estimate(v, onset_value(fine.forces, fine.friction[cl][s]) if fine else None,
                            onset_value(coarse.forces, coarse.friction[cl][s]))
            out[f"{cl} {s:g}"] = (margins.graded(Estimate(abs(est.value), est.stat), edges, what="|\\log_{10}F_o|<"),
                                  f"{10 ** v:.2g}")
    return out


def _bare(c: Curves, fine: Curves | None) -> dict:
    out = {}
    edges = ((1 + BARE_NEAR, "yes"), (1 + BARE_PARTLY, "partly"))
    last = c.forces >= c.forces[-1] / 10

    def flat(z):
        t = z[last]
        return float(t.max() / t.min() - 1) if np.all(np.isfinite(t)) else math.nan
    for s, z in c.friction["linear"].items():
        if not math.isfinite(flat(z)):
            out[f"{s:g}"] = _diverged("\\zeta(F_{max})<")
            continue
        zf = fine.friction["linear"][s] if fine else None
        flatness = margins.below(_estimate(flat(z), flat(zf) if fine else None), BARE_FLAT, what="\\max/\\min-1<")
        near = margins.graded(_estimate(float(z[-1]), float(zf[-1]) if fine else None), edges,
                              what="\\zeta(F_{max})<")
        out[f"{s:g}"] = min((near, flatness), key=_rank)
    return out


def _minimum(c: Curves, fine: Curves | None) -> dict:
    out, coarse = {}, _coarse(c)
    half = math.log10(MIN_RANGE[1] / 100.0)  # half a decade: yes; a decade: partly
    edges = ((half, "yes"), (math.log10(MIN_PARTLY[1] / 100.0), "partly"))

    def position(forces, z):
        return abs(math.log10(minimum_force(forces, z) / 100.0))

    def rise(z):
        return float(z[-1] / z.min())
    for s, z in c.friction["quadratic"].items():
        if not np.all(np.isfinite(z)):
            out[f"{s:g}"] = _diverged("|\\log_{10}(F_{min}/100)|<")
            continue
        zf = fine.friction["quadratic"][s] if fine else None
        where = margins.graded(_estimate(position(c.forces, z), position(c.forces, zf) if fine else None,
                                         position(coarse.forces, coarse.friction["quadratic"][s])),
                               edges, what="|\\log_{10}(F_{min}/100)|<")
        up = margins.above(_estimate(rise(z), rise(zf) if fine else None), RISE_FACTOR,
                           what="\\zeta(F_{max})/\\zeta_{min}>")
        out[f"{s:g}"] = (min((where, up), key=_rank), f"min at {minimum_force(c.forces, z):.3g}, rise x{rise(z):.3g}")
    return out


def _equivalent(c: Curves, fine: Curves | None) -> dict:
    out = {}
    m = c.forces <= EQUIV_F

    def dev(curves, s):
        za, zb = curves.friction["linear"][s][m], curves.friction["quadratic"][s][m]
        return float(np.max(np.abs(za / zb - 1))) if np.all(np.isfinite(za) & np.isfinite(zb)) else math.nan
    for s in c.sigmas:
        v = dev(c, s)
        out[f"{s:g}"] = (margins.below(_estimate(v, dev(fine, s) if fine else None), EQUIV_TOL, what=EQUIV_WHAT)
                         if math.isfinite(v) else _diverged(EQUIV_WHAT))
    return out


def _digits(x: float) -> int:
    """Decimals that show about three significant digits of ``x``."""
    return 3 if not abs(x) >= 1 else max(0, 2 - int(math.floor(math.log10(abs(x)))))


def _detail(per_curve: dict) -> str:
    """The worst curve's value and margin first, then every curve's value."""
    label, m = _worst(per_curve)
    e = m.estimate
    head = (f"worst ({label}): {e.value:.4g}$\\pm${e.stat:.2g}, " + m.text(digits=_digits(m.distance))
            if math.isfinite(e.value) else f"worst ({label}): diverges")

    def shown(item):
        if isinstance(item, tuple):
            return item[1]
        return f"{item.estimate.value:.3g}" if math.isfinite(item.estimate.value) else "diverges"
    return head + "; " + "; ".join(f"{k}: {shown(v)}" for k, v in per_curve.items())


#: (key, the text's words with the rule's thresholds, the per-curve rule) of Fig. 1's claims
RULES = (
    ("plateau", f"constant friction up to $F\\approx {PLATEAU_F:g}$ (within {PLATEAU_TOL * 100:.0f}\\%)", _plateau),
    ("glass", "linear-response friction grows drastically towards the transition (by"
     f" $>{GLASS_FACTOR:g}$)", _glass),
    ("thinning", f"shear thinning starts around $F\\approx 1$ ({100 * (1 - ONSET_DROP):.0f}\\% drop within a"
     f" factor {ONSET_AROUND:g} of 1; partly within a factor {ONSET_PARTLY:g})", _thinning),
    ("bare", f"(a) $\\nu_s=1+F$: $\\zeta\\to\\zeta_0$ at large $F$ and stays there (within"
     f" {100 * BARE_NEAR:.0f}\\%; partly within {100 * BARE_PARTLY:.0f}\\%)", _bare),
    ("minimum", "(b) $\\nu_s=1+F^2$: minimum near $F\\approx 100$, then a rise", _minimum),
    ("equivalent", f"(a) and (b) agree for $F\\le {EQUIV_F:g}$ (within {EQUIV_TOL * 100:.0f}\\%)", _equivalent),
)


def fig1_verdicts(c: Curves, fine: Curves | None = None) -> list[tuple[str, str, str, str]]:
    """The text's claims about Fig. 1 as (key, text, verdict, detail) for the curves of one
    formulation; verdicts yes / partly / no, or open at the threshold where the worst curve's value
    lies within its numerical error (``fine``: the same curves at FINE_BLOCK_SIZE; None: no
    solver error, only the force grid's) of the rule's edge."""
    n_div = sum(int(np.isnan(z).sum()) for cl in c.friction.values() for z in cl.values())
    out = [("solvable", "a solution exists at every $F\\in[10^{-2},10^4]$ (no divergence)",
            "yes" if n_div == 0 else "no", f"{n_div} diverged points")]
    for key, text, rule in RULES:
        per_curve = rule(c, fine)
        out.append((key, text, _worst(per_curve)[1].verdict, _detail(per_curve)))
    return out


def fine_curves(c: Curves) -> Curves:
    """``c`` recomputed with FINE_BLOCK_SIZE points per block (half the solver's time step)."""
    fr = {cl: {s: friction_curve(s, c.v_A, c.forces, cl, c.formulation, block_size=FINE_BLOCK_SIZE,
                                 return_status=True)[0] for s in c.sigmas} for cl in c.friction}
    return Curves(c.formulation, c.v_A, c.sigmas, c.forces, fr)


def shorten(detail: str, width: int = 60) -> str:
    """The first "; "-separated part of ``detail`` and the next ones that fit in ``width`` more
    characters, then \\ldots."""
    first, *parts = detail.split("; ")
    out: list = []
    for p in parts:
        if len("; ".join(out + [p])) > width:
            return "; ".join([first] + out) + "; \\ldots"
        out.append(p)
    return "; ".join([first] + out)


def diverged_points(c: Curves) -> dict:
    """Per closure: (diverged points, points, smallest force where a sigma diverges or NaN)."""
    out = {}
    for cl, zs in c.friction.items():
        bad = [c.forces[~np.isfinite(z)] for z in zs.values()]
        first = min((float(b[0]) for b in bad if b.size), default=math.nan)
        out[cl] = (sum(int(b.size) for b in bad), sum(len(z) for z in zs.values()), first)
    return out


def printed_equation_claim(printed: Curves) -> Claim:
    """The printed Eq. (2) as one error of the text: where and how much its friction diverges."""
    div = diverged_points(printed)
    total = sum(d for d, _, _ in div.values())
    where = "; ".join(f"{cl} closure: {d} of {n} points, from $F={f:.2g}$" if d else f"{cl} closure: none"
                      for cl, (d, n, f) in div.items())
    return Claim("mct.printed-equation", PART, "Eq.~(2), Fig.~1",
                 "the probe equation as printed has a bounded solution on Fig.~1's forces",
                 f"diverges: {where}", "error",
                 f"$v_A={V_A:g}$ (not printed for Fig.~1: the Fig.~2 fit at $\\varepsilon=0.9$), $\\sigma="
                 + ", ".join(f"{x:g}" for x in SIGMAS) + "$, $F\\in[10^{-2},10^4]$;"
                 f" {total} diverged points; the report uses the reconstruction \\texttt{{{FIGURE_FORMULATION}}}"
                 " (Sec.~\\ref{sec:mct}), on which the Fig.~1 and Fig.~3 model claims are judged", PRINTED)


def fig1_claims(curves: dict, fine: Curves | None = None, v_A: float = V_A, sigmas=SIGMAS) -> list[Claim]:
    """Fig. 1's claims judged on the reconstructed Eq. (2) (``curves[FIGURE_FORMULATION]``, with
    ``fine`` the same curves at FINE_BLOCK_SIZE for the numerical error), marked RECONSTRUCTED;
    whether the solution exists is not a claim of the text (the printed equation's divergence is
    ``printed_equation_claim``)."""
    rule = (f"on the reconstructed Eq.~(2), $v_A={v_A:g}$, $\\sigma=" + ", ".join(f"{s:g}" for s in sigmas)
            + "$ (as the row above); the worst curve decides; error: the change under block doubling"
            + (" and, for onset and minimum, on every second force" if fine is not None else "")
            + f"; open at the threshold within {margins.AT_THRESHOLD_ERRORS:g} error")
    out = []
    for key, text, v, detail in fig1_verdicts(curves[FIGURE_FORMULATION], fine):
        if key == "solvable":
            continue
        out.append(Claim(f"mct.{key}", PART, "Sec.~II\\,A, Fig.~1", text, shorten(detail), v, rule,
                         basis=RECONSTRUCTED))
    return out


#: "for large pulling forces, phi_s(t) relaxes to zero rapidly and the integral (6) is dominated by
#: the short-time part": at Fig. 1's largest force |phi_s| falls below RELAXED within SHORT_TIME,
#: and the friction integral up to SHORT_TIME is more than SHORT_SHARE of the whole ("dominated").
#: SHORT_TIME: the host correlator is on its plateau from t ~ 5 (phi(5) = 0.48-0.52 at sigma = -0.1
#: ... -0.001), so t <= 10 is its microscopic regime, generously
SHORT_TIME = 10.0
RELAXED = 0.1
SHORT_SHARE = 0.5
SHORT_WORDS = (r"for large forces $\phi_s(t)$ relaxes to zero rapidly and the friction integral is dominated by"
               r" its short-time part")


def _time(t: float) -> str:
    """A time in LaTeX math: 124, 5.9\\times10^{4}, or \\infty (never on the grid)."""
    if not math.isfinite(t):
        return "\\infty"
    if t < 1e4:
        return f"{t:.3g}"
    k = int(math.floor(math.log10(t)))
    return f"{t / 10 ** k:.2g}\\times10^{{{k}}}"


def short_time_share(t, phi_s, phi, t_short: float = SHORT_TIME) -> tuple[float, float]:
    """(the share of the friction integral int Re[phi_s] phi dt accumulated by ``t_short``, the first
    time |phi_s| < RELAXED, inf if never on the grid)."""
    y = phi_s.real * phi
    cum = np.concatenate([[0.0], np.cumsum(0.5 * (y[1:] + y[:-1]) * np.diff(t))])
    small = np.abs(phi_s) < RELAXED
    return float(np.interp(t_short, t, cum) / cum[-1]), float(t[np.argmax(small)]) if small.any() else math.inf


def short_time_claim(force: float = float(FORCES[-1]), small_force: float = 1.0, v_A: float = V_A,
                     sigmas=SIGMAS) -> Claim:
    """The short-time claim on the reconstructed Eq. (2) at Fig. 1's largest force, per closure the
    worst sigma: yes if both closures relax within SHORT_TIME with more than SHORT_SHARE of the
    integral there (margin on the share, error: block doubling), partly if one, no if none; the
    relaxation time at ``small_force`` for contrast."""
    per, slow = {}, {}
    for cl in ("linear", "quadratic"):
        rows = []
        for s in sigmas:
            res = []
            for n in (BLOCK_SIZE, FINE_BLOCK_SIZE):
                h = solve_host(s, block_size=n)
                p = solve_probe(s, v_A, force, cl, FIGURE_FORMULATION, host=h)
                res.append(short_time_share(p.t, p.phi_s, p.phi))
            (share, tau), (share_f, _) = res
            g = margins.above(Estimate(share, abs(share_f - share)), SHORT_SHARE, what="{\\rm share}>")
            rows.append((g.verdict == "yes" and tau <= SHORT_TIME, share, tau, g, s))
        per[cl] = min(rows, key=lambda r: (r[0], r[1]))  # the worst sigma
        h = solve_host(sigmas[0])
        p = solve_probe(sigmas[0], v_A, small_force, cl, FIGURE_FORMULATION, host=h)
        slow[cl] = short_time_share(p.t, p.phi_s, p.phi)[1]
    ok = sum(r[0] for r in per.values())
    verdict = "yes" if ok == 2 else "partly" if ok == 1 else "no"
    if any(r[3].at_threshold for r in per.values()) and ok < 2:
        verdict = margins.AT_THRESHOLD
    number = "; ".join(f"{cl}: share {r[1]:.2f}, $|\\phi_s|<{RELAXED:g}$ at $t={_time(r[2])}$ ($\\sigma={r[4]:g}$;"
                       f" at $F={small_force:g}$: $t={_time(slow[cl])}$), " + r[3].text(digits=3)
                       for cl, r in per.items())
    return Claim("mct.short-time", PART, "Sec.~II\\,A, after Fig.~1", SHORT_WORDS, number,
                 verdict, f"on the reconstructed Eq.~(2), $v_A={v_A:g}$, $F={force:g}$, worst $\\sigma$ per closure;"
                 f" yes if $|\\phi_s|<{RELAXED:g}$ by $t={SHORT_TIME:g}$ (the host reaches its plateau by $t\\approx5$)"
                 f" and the integral up to there exceeds {SHORT_SHARE:g} of the whole, for both closures (partly: one);"
                 " error of the share: block doubling", basis=RECONSTRUCTED)


def memoryless_probe_max(force: float, nu_s: float, t_max_factor: float = 50.0) -> tuple[float, float]:
    """(max_t |phi_s(t)|, the largest Re of the roots) of phi_s'' + nu_s phi_s' + (1 - iF) phi_s = 0,
    phi_s(0) = 1, phi_s'(0) = 0 (Eq. 2 without memory), on t up to t_max_factor / |Re lambda|."""
    d = np.sqrt(nu_s * nu_s - 4 * (1 - 1j * force) + 0j)
    l1, l2 = (-nu_s + d) / 2, (-nu_s - d) / 2
    rate = max(l1.real, l2.real)
    t = np.linspace(0.0, t_max_factor / max(abs(rate), 1e-3), 20001)
    phi = (l2 * np.exp(l1 * t) - l1 * np.exp(l2 * t)) / (l2 - l1)
    return float(np.abs(phi).max()), float(rate)


def stability_claim(diverged: int) -> Claim:
    """Eq. (5): nu_s > F keeps |phi_s| <= 1. Without memory (how the paper derives it) the condition
    is tested on both sides of nu_s = F; with memory, on the reconstructed Eq. (2) (``diverged``
    points of Fig. 1's curves at nu_s = 1 + F and 1 + F^2 > F; the printed one diverges)."""
    above = [memoryless_probe_max(F, (1 + STABILITY_STEP) * F) for F in STABILITY_FORCES]
    below = [memoryless_probe_max(F, (1 - STABILITY_STEP) * F) for F in STABILITY_FORCES]
    bounded = max(m for m, _ in above) <= 1 + 1e-9 and all(r < 0 for _, r in above)
    grows = all(r > 0 for _, r in below)
    verdict = "no" if not (bounded and grows) else "yes" if diverged == 0 else "partly"
    return Claim("mct.stability", PART, "Eq.~(5)", r"$\nu_s>F_{ex}$ assures $|\phi_s(t)|\le1$",
                 f"no memory: max $|\\phi_s|$ = {max(m for m, _ in above):.4f} at $\\nu_s={1 + STABILITY_STEP:g}F$,"
                 f" growing at $\\nu_s={1 - STABILITY_STEP:g}F$ for all {len(STABILITY_FORCES)} $F$; with memory,"
                 f" $v_A={V_A:g}$, $\\nu_s=1+F$ and $1+F^2$: {diverged} diverged points",
                 verdict, "$10^{-2}\\le F\\le10^4$; yes if the condition is exact without memory and the model"
                 " with memory (both closures) stays bounded wherever it holds, partly if only the former",
                 basis=RECONSTRUCTED)


def claims(_campaign=None) -> list[Claim]:
    hosts: dict = {}
    curves = {form: compute_curves(form, V_A, SIGMAS, FORCES, hosts) for form in ("printed", FIGURE_FORMULATION)}
    diverged = sum(d for d, _, _ in diverged_points(curves[FIGURE_FORMULATION]).values())
    fine = fine_curves(curves[FIGURE_FORMULATION])
    return ([printed_equation_claim(curves["printed"])] + fig1_claims(curves, fine)
            + [short_time_claim(), stability_claim(diverged)])
