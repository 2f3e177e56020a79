"""The probe equation's formulations compared, for the report's section on the schematic model.

Which form of the probe equation reproduces the paper's text about Fig. 1? Per formulation: a
stability map over (F, v_A) from actual solutions against the frozen-memory criteria, friction
curves at v_A = 200 and the text's claims as verdicts (``report.claims.schematic``), the glass-side
delocalisation force; plus the solver's accuracy numbers and the v_A dependence of the regimes.
Units as in ``microrheology.mct`` (zeta in zeta0).
"""
from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_ivp

from microrheology.mct import DivergenceError, converged_friction_curve, solve_host, solve_probe, solver
from microrheology.mct import equations as mct_equations
from microrheology.mct.correlators import BLOCK_SIZE
from microrheology.mct.equations import EXPONENT_A, F_C, GAMMA, nonergodicity_parameter
from microrheology.mct.fig1_claims import (Curves, compute_curves, criterion_maps, delocalisation_check,
                                        onset_force, stability_map)
from microrheology.report import latex
from microrheology.report.claims.schematic import fig1_verdicts as claims

FORMULATIONS = ["printed", "printed-abs", "real-prefactor", "real-prefactor-abs"]  # the order of its tables
assert set(FORMULATIONS) == set(mct_equations.FORMULATIONS)
CLOSURES = mct_equations.PAPER_CLOSURES
CHOSEN = mct_equations.FIGURE_FORMULATION  # the formulation the report uses
SIGMAS = (-0.1, -0.05, -0.01, -0.001)
SIG_TAG = {-0.1: "A", -0.05: "B", -0.01: "C", -0.001: "D"}  # LaTeX names take letters only
V_A = 200.0
FORCES = np.logspace(-2, 4, 61)
MAP_SIGMA = -0.05
MAP_F = np.logspace(-2, 4, 31)
MAP_V = np.logspace(0, 3, 13)
FINE_FACTOR = 8  # block-size factor for the map's unexpected stable points
GLASS_SIGMA, GLASS_V_A = 0.05, 10.0
VA_SCAN = (10.0, 50.0, 100.0, 200.0, 600.0)


def tag(formulation: str) -> str:
    """LaTeX-name form of a formulation: ``real-prefactor-abs`` -> ``RealPrefactorAbs``."""
    return formulation.replace("-", " ").title().replace(" ", "")


def closure_label(closure: str) -> str:
    return mct_equations.CLOSURES[closure].label()


# ----------------------------------------------------------------------------- stability
def stability_maps(host=None, sigma=MAP_SIGMA, forces=MAP_F, v_As=MAP_V):
    """Per (formulation, closure): (diverged, short-time margin, plateau margin) on the (v_A, F)
    grid, and the counts (both criteria unstable, of those diverged, both stable, of those not
    diverged, diverged in all)."""
    host = solve_host(sigma) if host is None else host
    maps, agree = {}, {}
    for form in FORMULATIONS:
        for cl in CLOSURES:
            div = stability_map(form, cl, sigma, forces, v_As, host=host)
            short, plateau = criterion_maps(form, cl, forces, v_As)
            maps[form, cl] = (div, short, plateau)
            both_unst = (short < 0) & (plateau < 0)
            both_st = (short > 0) & (plateau > 0)
            agree[form, cl] = (int(both_unst.sum()), int((div & both_unst).sum()),
                               int(both_st.sum()), int((~div & both_st).sum()), int(div.sum()))
    return maps, agree


def unstable_exceptions(maps, sigma=MAP_SIGMA, forces=MAP_F, v_As=MAP_V, factor=FINE_FACTOR):
    """Printed-formulation points called unstable by both criteria that do not diverge at the
    default block size, rerun at ``factor`` x the block size (a slowly growing oscillatory mode
    is damped on a coarse grid): (how many, how many diverge then, the fine block size)."""
    fine_n = factor * BLOCK_SIZE
    fine_host = solve_host(sigma, block_size=fine_n)
    exceptions, diverged = 0, 0
    for cl in CLOSURES:
        div, short, plateau = maps["printed", cl]
        for j, k in zip(*np.nonzero((short < 0) & (plateau < 0) & ~div)):
            exceptions += 1
            try:
                solve_probe(sigma, v_As[j], forces[k], cl, "printed", host=fine_host)
            except DivergenceError:
                diverged += 1
    return exceptions, diverged, fine_n


# ----------------------------------------------------------------------------- curves and claims
def formulation_curves(hosts=None, v_A=V_A, forces=FORCES):
    """Friction curves (``evidence.Curves``) and the claims' verdicts per formulation."""
    hosts = {} if hosts is None else hosts
    curves = {form: compute_curves(form, v_A, SIGMAS, forces, hosts) for form in FORMULATIONS}
    return curves, {form: claims(curves[form]) for form in FORMULATIONS}


def refined_curves(formulation=CHOSEN, v_A=V_A, forces=FORCES, rtol=1e-3):
    """Curves refined by block doubling (relative change < rtol): friction[closure][sigma], and
    the largest last change."""
    refined, max_change = {cl: {} for cl in CLOSURES}, 0.0
    for cl in refined:
        for s in SIGMAS:
            rc = converged_friction_curve(s, v_A, forces, cl, formulation, rtol=rtol)
            refined[cl][s] = rc.friction
            max_change = max(max_change, float(np.nanmax(rc.change)))
    return refined, max_change


def verdicts_unchanged(refined, verdicts, formulation=CHOSEN, v_A=V_A, forces=FORCES) -> bool:
    """Do the refined curves give the default block size's verdicts?"""
    v_ref = claims(Curves(formulation, v_A, SIGMAS, forces, refined))
    return all(a[2] == b[2] for a, b in zip(v_ref, verdicts))


def claims_table(verdicts) -> str:
    keys = [k for k, *_ in verdicts[FORMULATIONS[0]]]
    texts = {k: t for k, t, *_ in verdicts[FORMULATIONS[0]]}
    ok = {f: {k: o for k, _, o, _ in verdicts[f]} for f in FORMULATIONS}
    rows = [f"{texts[k]} & " + " & ".join(ok[f][k] for f in FORMULATIONS) + r" \\" for k in keys]
    n_yes = {f: sum(o == "yes" for _, _, o, _ in verdicts[f]) for f in FORMULATIONS}
    n_partly = {f: sum(o == "partly" for _, _, o, _ in verdicts[f]) for f in FORMULATIONS}
    return latex.hline_table(
        r"p{0.40\columnwidth}cccc",
        r"claim (paper text on Fig.~1) & printed & printed-abs & real-pref. & real-pref.-abs \\", rows,
        ["reproduced (partly) & " + " & ".join(f"{n_yes[f]}/{len(keys)} ({n_partly[f]})" for f in FORMULATIONS)
         + r" \\"])


# ----------------------------------------------------------------------------- delocalisation
def delocalisation(sigma=GLASS_SIGMA, v_A=GLASS_V_A, formulations=("real-prefactor", CHOSEN),
                   steps=30):
    """Per formulation: (predicted F_c, ``delocalisation_check`` rows, numerical F_c), the latter by
    bisection on localisation (|phi_s(t_max)| > 1e-3) between 0.5 and 1.5 times the prediction."""
    host = solve_host(sigma)

    def localised(F, form):
        try:
            return abs(solve_probe(sigma, v_A, F, "quadratic", form, host=host).phi_s[-1]) > 1e-3
        except DivergenceError:
            return False

    out = {}
    for form in formulations:
        Fc, rows = delocalisation_check(sigma, v_A, form, host=host)
        lo, hi = 0.5 * Fc, 1.5 * Fc
        for _ in range(steps):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if localised(mid, form) else (lo, mid)
        out[form] = (Fc, rows, 0.5 * (lo + hi))
    return out


# ----------------------------------------------------------------------------- solver accuracy
def error_no_memory() -> float:
    """Max deviation from the exact damped oscillator without memory (nu = 1, W = 1)."""
    out = np.zeros((30, BLOCK_SIZE), dtype=np.complex128)
    st = solver.integrate(solver.KERNEL_F12, 1.0, 1 + 0j, 1 + 0j, np.array([0.0, 0.0]),
                          np.zeros((30, BLOCK_SIZE)), BLOCK_SIZE, 2.0 ** -17, 30, 1e6, 0.0, 1.0, out)
    t, y = solver.flatten(out, BLOCK_SIZE, 2.0 ** -17, st[1])
    exact = np.exp(-t / 2) * (np.cos(math.sqrt(3) * t / 2) + np.sin(math.sqrt(3) * t / 2) / math.sqrt(3))
    return float(np.max(np.abs(y - exact)))


def error_exponential_memory(N, W=1 - 2j, P=1 - 2j, nu=4.0, K0=2.0, tau=3.0) -> float:
    """Max deviation up to t = 30 from the equivalent ODE with exponential memory, block size N
    (the first step shrinks with N)."""
    h0 = 0.02 * 64 / N
    nb = int(math.ceil(math.log2(30 / ((N - 1) * h0)))) + 1
    o = np.zeros((nb, N), dtype=np.complex128)
    s = solver.integrate(solver.KERNEL_EXP, nu, W, P, np.array([K0, tau]), np.zeros((nb, N)), N, h0, nb, 1e6,
                         0.0, 1.0, o)
    tt, yy = solver.flatten(o, N, h0, s[1])
    sol = solve_ivp(lambda _, v: [v[1], -nu * v[1] - W * v[0] - v[2], -v[2] / tau + K0 * P * v[1]],
                    (0, tt[-1]), np.array([1, 0, 0], dtype=complex), method="DOP853", rtol=1e-12,
                    atol=1e-14, dense_output=True)
    m = tt <= 30
    return float(np.max(np.abs(yy[m] - sol.sol(tt[m])[0])))


def solver_accuracy(formulation=CHOSEN) -> dict:
    """Exact checks of the solver: no memory, exponential memory (errors at N = 128, 256, 512 and
    their order), the critical decay exponent a and gamma, the sum rule at sigma = -0.05, block
    doubling of zeta (v_A = 200) and zeta(F = 0) at v_A = 10 for N, 2N, 4N."""
    exp_errs = [error_exponential_memory(N) for N in (128, 256, 512)]
    hc = solve_host(0.0, t_max=1e13)
    i8, i12 = np.searchsorted(hc.t, 1e8), np.searchsorted(hc.t, 1e12)
    a = -math.log((hc.phi[i12] - F_C) / (hc.phi[i8] - F_C)) / math.log(hc.t[i12] / hc.t[i8])
    tau4, tau5 = solve_host(-1e-4).tau_alpha, solve_host(-1e-5).tau_alpha
    hs = solve_host(-0.05)
    sum_rule = solver.trapezoid(hs.t, hs.phi) / (1 + solver.trapezoid(hs.t, hs.v1 * hs.phi + hs.v2 * hs.phi ** 2)) - 1
    doubling = []
    for cl, F in (("linear", 0.0), ("linear", 3.0), ("quadratic", 100.0), ("quadratic", 1e4)):
        z = [solve_probe(-0.05, 200.0, F, cl, formulation, host=solve_host(-0.05, block_size=N)).friction
             for N in (BLOCK_SIZE, 2 * BLOCK_SIZE)]
        doubling.append(abs(z[1] / z[0] - 1))
    zeta10 = [solve_probe(-0.05, 10.0, 0.0, "linear", host=solve_host(-0.05, block_size=N)).friction
              for N in (BLOCK_SIZE, 2 * BLOCK_SIZE, 4 * BLOCK_SIZE)]
    return dict(err_nomem=error_no_memory(), exp_errs=exp_errs, exp_order=math.log2(exp_errs[1] / exp_errs[2]),
                a=a, gamma=math.log(tau5 / tau4) / math.log(10.0), sum_rule=sum_rule, doubling=doubling,
                zeta10=zeta10)


def accuracy_table(acc: dict) -> str:
    sci = latex.sci
    return latex.hline_table("lll", r"check & computed & exact / target \\", [
        rf"no memory, max $|\phi-\phi_{{\rm exact}}|$ ($N={BLOCK_SIZE}$) & ${sci(acc['err_nomem'])}$ & 0 \\",
        rf"exp.\ memory vs ODE, $N=128,256,512$ & ${', '.join(sci(e) for e in acc['exp_errs'])}$ & order "
        rf"{acc['exp_order']:.2f} (2) \\",
        rf"critical decay exponent $a$ & {acc['a']:.5f} & {EXPONENT_A:.5f} \\",
        rf"$\gamma$ from $\tau_\alpha(\sigma=-10^{{-4}},-10^{{-5}})$ & {acc['gamma']:.3f} & {GAMMA:.3f} \\",
        rf"sum rule $\int\phi/(1+\int m)-1$, $\sigma=-0.05$ & ${sci(abs(acc['sum_rule']))}$ & 0 \\",
        rf"$\zeta$ change, $N\to 2N$ ($F\le 100$) & ${sci(max(acc['doubling'][:3]))}$ & $<10^{{-4}}$ \\",
        rf"$\zeta$ change, $N\to 2N$ ($F=10^4$, $\nu_s=1+F^2$) & ${sci(acc['doubling'][3])}$ & $<10^{{-4}}$ \\"])


# ----------------------------------------------------------------------------- v_A dependence
def va_dependence(hosts=None, formulation=CHOSEN, sigma=-0.05, forces=FORCES, v_As=VA_SCAN):
    """Per v_A: (v_A, zeta(F_min) (a), thinning onset (a), F and zeta at the minimum (b), zeta(F_max) (a))."""
    hosts = {} if hosts is None else hosts
    out = []
    for v in v_As:
        z = compute_curves(formulation, v, (sigma,), forces, hosts).friction
        k = int(np.nanargmin(z["quadratic"][sigma]))
        out.append((v, z["linear"][sigma][0], onset_force(forces, z["linear"][sigma]), forces[k],
                    z["quadratic"][sigma][k], z["linear"][sigma][-1]))
    return out


def va_table(sens) -> str:
    fmt = latex.sig
    return latex.hline_table(
        "rrrrrr", r"$v_A$ & $\zeta(10^{-2})$ & onset $F$ & $F_{\min}$ (b) & $\zeta_{\min}$ (b) & $\zeta(10^4)$ (a) \\",
        [rf"{v:g} & {fmt(z0, 3)} & {fmt(fo, 2)} & {fmt(fm, 2)} & {fmt(zm, 3)} & {fmt(zb, 3)} \\"
         for v, z0, fo, fm, zm, zb in sens])


# ----------------------------------------------------------------------------- numbers
def printed_instability_windows(v_A=V_A) -> tuple[float, float, float]:
    """Short-time instability of the printed model: the quadratic closure's window (roots of
    (1 + F^2)^2 = (1 + v_A) F^2) and the linear closure's lower edge ((1 + F) = sqrt(1 + v_A) F)."""
    q = np.roots([1.0, 0.0, 2.0 - (1.0 + v_A), 0.0, 1.0])
    q = np.sort(q[(np.abs(q.imag) < 1e-12) & (q.real > 0)].real)
    return q[0], q[1], 1.0 / (math.sqrt(1.0 + v_A) - 1.0)


def mct_numbers(agree, exceptions, curves, verdicts, refined, max_change, same, fc, acc, sens, maps) -> dict:
    """The macros of mct_numbers.tex (``Mct...``), from the results of the functions above."""
    fmt, sci = latex.sig, latex.sci
    ab = [agree["printed", "quadratic"][i] + agree["printed", "linear"][i] for i in range(4)]  # both closures
    n_exc, n_exc_div, fine_n = exceptions
    m = {
        "MctVA": fmt(V_A), "MctBlockSize": str(BLOCK_SIZE),
        "MctZetaZeroVAten": f"{acc['zeta10'][-1]:.2f}",
        "MctZetaZeroVAtenChange": sci(abs(acc["zeta10"][-1] / acc["zeta10"][-2] - 1)),
        "MctErrNoMemory": sci(acc["err_nomem"]), "MctExpErrs": ", ".join(sci(e) for e in acc["exp_errs"]),
        "MctExpOrder": f"{acc['exp_order']:.2f}", "MctExponentA": f"{acc['a']:.5f}",
        "MctExponentAExact": f"{EXPONENT_A:.5f}", "MctGamma": f"{acc['gamma']:.3f}", "MctGammaExact": f"{GAMMA:.3f}",
        "MctSumRule": sci(abs(acc["sum_rule"])), "MctDoublingMax": sci(max(acc["doubling"][:3])),
        "MctDoublingLargeF": sci(acc["doubling"][3]), "MctRefineMaxChange": sci(max_change),
        "MctRefineSame": "unchanged" if same else "changed",
        "MctFcPredAbs": fmt(fc["real-prefactor-abs"][0], 4), "MctFcNumAbs": fmt(fc["real-prefactor-abs"][2], 4),
        "MctFcPredRe": fmt(fc["real-prefactor"][0], 4), "MctFcNumRe": fmt(fc["real-prefactor"][2], 4),
        "MctGlassF": fmt(nonergodicity_parameter(GLASS_SIGMA), 4),
        "MctPrintedUnstableBoth": str(ab[0]), "MctPrintedUnstableBothDiv": str(ab[1]),
        "MctPrintedStableBoth": str(ab[2]), "MctPrintedStableBothOk": str(ab[3]),
        "MctMapPoints": str(len(MAP_F) * len(MAP_V)), "MctExceptions": str(n_exc),
        "MctExceptionsDiv": str(n_exc_div), "MctFineN": str(fine_n),
    }
    for form in FORMULATIONS:
        m[f"MctDiv{tag(form)}"] = str(agree[form, "linear"][4] + agree[form, "quadratic"][4])
        m[f"MctYes{tag(form)}"] = str(sum(v == "yes" for _, _, v, _ in verdicts[form]))
        m[f"MctPartly{tag(form)}"] = str(sum(v == "partly" for _, _, v, _ in verdicts[form]))
    for cl in CLOSURES:
        for s in SIGMAS:
            m[f"MctOnset{cl.title()}{SIG_TAG[s]}"] = fmt(onset_force(FORCES, refined[cl][s]), 2)
    for s in SIGMAS:
        z = refined["quadratic"][s]
        k = int(np.nanargmin(z))
        m[f"MctMinF{SIG_TAG[s]}"] = fmt(FORCES[k], 2)
        m[f"MctMinZeta{SIG_TAG[s]}"] = fmt(z[k], 3)
        m[f"MctBigFQuad{SIG_TAG[s]}"] = fmt(z[-1], 3)
        m[f"MctBigF{SIG_TAG[s]}"] = fmt(refined["linear"][s][-1], 3)
        m[f"MctZetaLR{SIG_TAG[s]}"] = fmt(refined["linear"][s][0], 3)
    m["MctNKeys"] = str(len(verdicts[FORMULATIONS[0]]))
    quad_lo, quad_hi, lin_lo = printed_instability_windows(V_A)
    m["MctPrintedQuadLo"], m["MctPrintedQuadHi"] = f"{quad_lo:.3f}", f"{quad_hi:.1f}"
    m["MctPrintedLinLo"] = f"{lin_lo:.3f}"
    m.update(_printed_numbers(curves, maps, sens))
    return m


def _printed_numbers(curves, maps, sens) -> dict:
    """The printed model at V_A: its force dependence where it is stable and where it diverges,
    the smallest diverging v_A of the stability maps, and the sensitivity ratios."""
    fmt, sci = latex.sig, latex.sci
    m = {}
    dev, div_F = 0.0, {cl: [] for cl in CLOSURES}
    for cl in CLOSURES:
        for s in SIGMAS:
            z = curves["printed"].friction[cl][s]
            ok = np.isfinite(z)
            dev = max(dev, float(np.max(np.abs(z[ok] / z[0] - 1))))
            div_F[cl] += list(FORCES[~ok])
    m["MctPrintedMaxDev"] = sci(dev)
    m["MctPrintedQuadDivLo"] = fmt(min(div_F["quadratic"]), 2)
    m["MctPrintedQuadDivHi"] = fmt(max(div_F["quadratic"]), 2)
    m["MctPrintedLinDivLo"] = fmt(min(div_F["linear"]), 2)
    re_div = [F for cl in CLOSURES for s in SIGMAS for F in FORCES[np.isnan(curves["real-prefactor"].friction[cl][s])]]
    m["MctRealPrefDivLo"] = fmt(min(re_div), 2)
    for form in ("printed", "printed-abs"):
        vmin = min(MAP_V[np.any(maps[form, cl][0], axis=1)].min() for cl in CLOSURES)
        m["MctMinVDiv" + tag(form)] = fmt(vmin, 2)
    ratios = [fm / fo for _, _, fo, fm, _, _ in sens if np.isfinite(fo)]
    m["MctRatioLo"], m["MctRatioHi"] = fmt(min(ratios), 2), fmt(max(ratios), 2)
    return m
