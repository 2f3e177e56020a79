# outputs: paper/figures/mct_stability_map.pdf paper/figures/mct_formulations.pdf paper/generated/mct_numbers.tex paper/generated/mct_claims.tex paper/generated/mct_accuracy.tex paper/generated/mct_va_dependence.tex
# %% [markdown]
# # The probe equation: printed formulation versus variants
#
# Which form of the probe equation reproduces the paper's text about Fig. 1? For each formulation:
# a stability map over (F, v_A) from actual solutions against the frozen-memory criterion, friction
# curves at v_A = 200, the glass-side delocalisation force, and the text's claims as computed
# verdicts. Solver accuracy numbers for the report are computed here as well.

# %%
import math
import time

import numpy as np
from scipy.integrate import solve_ivp

from microrheology.mct import (DivergenceError, converged_friction_curve, solve_host, solve_probe,
                               solver)
from microrheology.mct.correlators import BLOCK_SIZE
from microrheology.mct.equations import (EXPONENT_A, F_C, GAMMA, delocalisation_force,
                                          nonergodicity_parameter)
from microrheology.mct.fig1_claims import (claims, compute_curves, criterion_maps,
                                        delocalisation_check, stability_map)
from microrheology.plotting import figure, save_figure, write_generated

FORMULATIONS = ["printed", "printed-abs", "real-prefactor", "real-prefactor-abs"]
SIGMAS = (-0.1, -0.05, -0.01, -0.001)
V_A = 200.0
FORCES = np.logspace(-2, 4, 61)
numbers = {}
t_start = time.time()

# %% [markdown]
# ## Stability maps at sigma = -0.05

# %%
MAP_F = np.logspace(-2, 4, 31)
MAP_V = np.logspace(0, 3, 13)
host = solve_host(-0.05)
maps = {}
agree = {}
for form in FORMULATIONS:
    for cl in ("linear", "quadratic"):
        div = stability_map(form, cl, -0.05, MAP_F, MAP_V, host=host)
        short, plateau = criterion_maps(form, cl, MAP_F, MAP_V)
        maps[form, cl] = (div, short, plateau)
        both_unst = (short < 0) & (plateau < 0)
        both_st = (short > 0) & (plateau > 0)
        agree[form, cl] = (int(both_unst.sum()), int((div & both_unst).sum()),
                           int(both_st.sum()), int((~div & both_st).sum()), int(div.sum()))
for k, v in agree.items():
    print(k, "both-unstable: %d, diverged %d | both-stable: %d, stable %d | diverged total %d" % v)

# printed points called unstable by both criteria that do not diverge at the default block size:
# rerun them with 8x the block size (a slowly growing oscillatory mode is damped on a coarse grid)
fine_N = 8 * BLOCK_SIZE
fine_host = solve_host(-0.05, block_size=fine_N)
exceptions, exceptions_div = 0, 0
for cl in ("linear", "quadratic"):
    div, short, plateau = maps["printed", cl]
    for j, k in zip(*np.nonzero((short < 0) & (plateau < 0) & ~div)):
        exceptions += 1
        try:
            solve_probe(-0.05, MAP_V[j], MAP_F[k], cl, "printed", host=fine_host)
        except DivergenceError:
            exceptions_div += 1
print("exceptions", exceptions, "diverge at N =", fine_N, ":", exceptions_div)

# %%
fig = figure(5.6)
axes = fig.subplots(4, 2, sharex=True, sharey=True)
for r, form in enumerate(FORMULATIONS):
    for c, cl in enumerate(("linear", "quadratic")):
        ax = axes[r, c]
        div, short, plateau = maps[form, cl]
        ax.pcolormesh(MAP_F, MAP_V, div, cmap="Greys", vmin=0, vmax=1.6, shading="nearest")
        if np.any(short < 0) and np.any(short > 0):
            ax.contour(MAP_F, MAP_V, short, levels=[0], colors="C3", linewidths=0.8)
        if np.any(plateau < 0) and np.any(plateau > 0):
            ax.contour(MAP_F, MAP_V, plateau, levels=[0], colors="C0", linewidths=0.8,
                       linestyles="--")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_title(f"{form}, $\\nu_s=1+F{'^2' if cl == 'quadratic' else ''}$", fontsize=6.5)
        if c == 0:
            ax.set_ylabel("$v_A$")
        if r == 3:
            ax.set_xlabel("$F$")
fig.tight_layout(pad=0.3)
save_figure(fig, "mct_stability_map")

# %% [markdown]
# ## Friction curves per formulation at v_A = 200

# %%
hosts = {}
curves = {form: compute_curves(form, V_A, SIGMAS, FORCES, hosts) for form in FORMULATIONS}
verdicts = {form: claims(curves[form]) for form in FORMULATIONS}
for form in FORMULATIONS:
    print(form)
    for key, text, ok, det in verdicts[form]:
        print("   ", key, ok, det)

# %%
fig = figure(5.6)
axes = fig.subplots(4, 2, sharex=True)
for r, form in enumerate(FORMULATIONS):
    for c, cl in enumerate(("linear", "quadratic")):
        ax = axes[r, c]
        for n, s in enumerate(SIGMAS):
            z = curves[form].friction[cl][s]
            ax.loglog(FORCES, z, color=f"C{n}", label=f"$\\sigma={s:g}$")
            bad = np.isnan(z)
            if bad.any():
                ax.plot(FORCES[bad], np.full(bad.sum(), 1.0 + 0.3 * n), "x", color=f"C{n}", ms=2)
        ax.set_title(f"{form}, $\\nu_s=1+F{'^2' if cl == 'quadratic' else ''}$", fontsize=6.5)
        ax.set_ylim(0.8, 2e7)
        if c == 0:
            ax.set_ylabel(r"$\zeta/\zeta_0$")
        if r == 3:
            ax.set_xlabel("$F$")
axes[0, 0].legend(fontsize=5, loc="upper right", frameon=False)
fig.tight_layout(pad=0.3)
save_figure(fig, "mct_formulations")

# %% [markdown]
# ## Verdicts with converged curves for the chosen formulation
# The claim table uses the default block size; for the chosen formulation the verdicts are
# recomputed from curves refined by block doubling (relative change < 1e-3).

# %%
CHOSEN = "real-prefactor-abs"
refined = {"linear": {}, "quadratic": {}}
max_change = 0.0
for cl in refined:
    for s in SIGMAS:
        rc = converged_friction_curve(s, V_A, FORCES, cl, CHOSEN, rtol=1e-3)
        refined[cl][s] = rc.friction
        max_change = max(max_change, float(np.nanmax(rc.change)))
from microrheology.mct.fig1_claims import Curves  # noqa: E402

v_ref = claims(Curves(CHOSEN, V_A, SIGMAS, FORCES, refined))
same = [a[2] == b[2] for a, b in zip(v_ref, verdicts[CHOSEN])]
print("verdicts unchanged by refinement:", all(same), "max last change", max_change)

# %% [markdown]
# ## Claims table (generated LaTeX)

# %%
keys = [k for k, *_ in verdicts[FORMULATIONS[0]]]
texts = {k: t for k, t, *_ in verdicts[FORMULATIONS[0]]}
mark = {True: "yes", False: "no"}
rows = []
for k in keys:
    cells = [mark[dict((kk, ok) for kk, _, ok, _ in verdicts[f])[k]] for f in FORMULATIONS]
    rows.append(f"{texts[k]} & " + " & ".join(cells) + r" \\")
n_yes = {f: sum(ok for _, _, ok, _ in verdicts[f]) for f in FORMULATIONS}
table = "\n".join([
    r"\begin{tabular}{p{0.40\columnwidth}cccc}",
    r"\hline",
    r"claim (paper text on Fig.~1) & printed & printed-abs & real-pref. & real-pref.-abs \\",
    r"\hline",
    *rows,
    r"\hline",
    f"reproduced & " + " & ".join(f"{n_yes[f]}/{len(keys)}" for f in FORMULATIONS) + r" \\",
    r"\hline",
    r"\end{tabular}",
])
write_generated("mct_claims.tex", table + "\n")
print(table)

# %% [markdown]
# ## Delocalisation force in the glass (sigma = 0.05, v_A = 10)

# %%
fc_rows = {}
glass_host = solve_host(0.05)
for form in ("real-prefactor", "real-prefactor-abs"):
    Fc, rows_ = delocalisation_check(0.05, 10.0, form, host=glass_host)
    fc_rows[form] = (Fc, rows_)
    print(form, Fc, rows_)
# numerical F_c by bisection on localisation (|phi_s(t_max)| > 1e-3) for the abs variant
def localised(F, form):
    try:
        p = solve_probe(0.05, 10.0, F, "quadratic", form, host=glass_host)
        return abs(p.phi_s[-1]) > 1e-3, True
    except DivergenceError:
        return False, False


def bisect_fc(form):
    """Delocalisation force by bisection between 0.5 and 1.5 times the predicted F_c."""
    lo, hi = 0.5 * fc_rows[form][0], 1.5 * fc_rows[form][0]
    for _ in range(30):
        mid = 0.5 * (lo + hi)
        if localised(mid, form)[0]:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


Fc_num_abs = bisect_fc("real-prefactor-abs")
Fc_num_re = bisect_fc("real-prefactor")
print("F_c numeric: abs", Fc_num_abs, "re", Fc_num_re)

# %% [markdown]
# ## Solver accuracy numbers

# %%
# no memory (exact)
out = np.zeros((30, BLOCK_SIZE), dtype=np.complex128)
st = solver.integrate(solver.KERNEL_F12, 1.0, 1 + 0j, 1 + 0j, np.array([0.0, 0.0]),
                      np.zeros((30, BLOCK_SIZE)), BLOCK_SIZE, 2.0 ** -17, 30, 1e6, 0.0, 1.0, out)
t_, y_ = solver.flatten(out, BLOCK_SIZE, 2.0 ** -17, st[1])
exact = np.exp(-t_ / 2) * (np.cos(math.sqrt(3) * t_ / 2) + np.sin(math.sqrt(3) * t_ / 2) / math.sqrt(3))
err_nomem = float(np.max(np.abs(y_ - exact)))


# exponential memory vs ODE: errors for N = 128, 256, 512 (h0 and h halve together)
def exp_err(N, W=1 - 2j, P=1 - 2j, nu=4.0, K0=2.0, tau=3.0):
    h0 = 0.02 * 64 / N
    nb = int(math.ceil(math.log2(30 / ((N - 1) * h0)))) + 1
    o = np.zeros((nb, N), dtype=np.complex128)
    s_ = solver.integrate(solver.KERNEL_EXP, nu, W, P, np.array([K0, tau]), np.zeros((nb, N)), N,
                          h0, nb, 1e6, 0.0, 1.0, o)
    tt, yy = solver.flatten(o, N, h0, s_[1])
    sol = solve_ivp(lambda _, v: [v[1], -nu * v[1] - W * v[0] - v[2], -v[2] / tau + K0 * P * v[1]],
                    (0, tt[-1]), np.array([1, 0, 0], dtype=complex), method="DOP853", rtol=1e-12,
                    atol=1e-14, dense_output=True)
    m = tt <= 30
    return float(np.max(np.abs(yy[m] - sol.sol(tt[m])[0])))


exp_errs = [exp_err(N) for N in (128, 256, 512)]
exp_order = math.log2(exp_errs[1] / exp_errs[2])

# critical decay exponent a, gamma, sum rule
hc = solve_host(0.0, t_max=1e13)
i8, i12 = np.searchsorted(hc.t, 1e8), np.searchsorted(hc.t, 1e12)
a_num = -math.log((hc.phi[i12] - F_C) / (hc.phi[i8] - F_C)) / math.log(hc.t[i12] / hc.t[i8])
tau4, tau5 = solve_host(-1e-4).tau_alpha, solve_host(-1e-5).tau_alpha
gamma_num = math.log(tau5 / tau4) / math.log(10.0)
hs = solve_host(-0.05)
sum_rule = solver.trapezoid(hs.t, hs.phi) / (1 + solver.trapezoid(hs.t, hs.v1 * hs.phi + hs.v2 * hs.phi ** 2)) - 1

# block doubling at v_A = 200, sigma = -0.05 (real-prefactor-abs), and the requested number
doubling = []
for cl, F in (("linear", 0.0), ("linear", 3.0), ("quadratic", 100.0), ("quadratic", 1e4)):
    z = [solve_probe(-0.05, 200.0, F, cl, CHOSEN, host=solve_host(-0.05, block_size=N)).friction
         for N in (BLOCK_SIZE, 2 * BLOCK_SIZE)]
    doubling.append(abs(z[1] / z[0] - 1))
zeta10 = [solve_probe(-0.05, 10.0, 0.0, "linear", host=solve_host(-0.05, block_size=N)).friction
          for N in (BLOCK_SIZE, 2 * BLOCK_SIZE, 4 * BLOCK_SIZE)]
print(err_nomem, exp_errs, exp_order, a_num, gamma_num, sum_rule, doubling, zeta10)

# %% [markdown]
# ## Where the regimes sit as a function of v_A (chosen formulation, sigma = -0.05)

# %%
from microrheology.mct.fig1_claims import onset_force  # noqa: E402

sens = []
for v in (10.0, 50.0, 100.0, 200.0, 600.0):
    zl = compute_curves(CHOSEN, v, (-0.05,), FORCES, hosts).friction
    k = int(np.nanargmin(zl["quadratic"][-0.05]))
    sens.append((v, zl["linear"][-0.05][0], onset_force(FORCES, zl["linear"][-0.05]), FORCES[k],
                 zl["quadratic"][-0.05][k], zl["linear"][-0.05][-1]))
print(sens)

# %% [markdown]
# ## Generated numbers

# %%
def fmt(x, d=3):
    if not np.isfinite(x):
        return "--"
    if abs(x) >= 10 ** d:
        return f"{x:.0f}"
    return f"{x:.{d}g}"


SIG_TAG = {-0.1: "A", -0.05: "B", -0.01: "C", -0.001: "D"}  # LaTeX names take letters only


def sci(x, d=2):
    m, e = f"{x:.{d - 1}e}".split("e")
    return f"{m}\\times10^{{{int(e)}}}"


ab = agree
macros = {
    "MctVA": fmt(V_A),
    "MctBlockSize": str(BLOCK_SIZE),
    "MctZetaZeroVAten": f"{zeta10[-1]:.2f}",
    "MctZetaZeroVAtenChange": sci(abs(zeta10[-1] / zeta10[-2] - 1)),
    "MctErrNoMemory": sci(err_nomem),
    "MctExpErrs": ", ".join(sci(e) for e in exp_errs),
    "MctExpOrder": f"{exp_order:.2f}",
    "MctExponentA": f"{a_num:.5f}",
    "MctExponentAExact": f"{EXPONENT_A:.5f}",
    "MctGamma": f"{gamma_num:.3f}",
    "MctGammaExact": f"{GAMMA:.3f}",
    "MctSumRule": sci(abs(sum_rule)),
    "MctDoublingMax": sci(max(doubling[:3])),
    "MctDoublingLargeF": sci(doubling[3]),
    "MctRefineMaxChange": sci(max_change),
    "MctRefineSame": "unchanged" if all(same) else "changed",
    "MctFcPredAbs": fmt(fc_rows["real-prefactor-abs"][0], 4),
    "MctFcNumAbs": fmt(Fc_num_abs, 4),
    "MctFcPredRe": fmt(fc_rows["real-prefactor"][0], 4),
    "MctFcNumRe": fmt(Fc_num_re, 4),
    "MctGlassF": fmt(nonergodicity_parameter(0.05), 4),
    "MctPrintedUnstableBoth": str(ab["printed", "quadratic"][0] + ab["printed", "linear"][0]),
    "MctPrintedUnstableBothDiv": str(ab["printed", "quadratic"][1] + ab["printed", "linear"][1]),
    "MctPrintedStableBoth": str(ab["printed", "quadratic"][2] + ab["printed", "linear"][2]),
    "MctPrintedStableBothOk": str(ab["printed", "quadratic"][3] + ab["printed", "linear"][3]),
    "MctMapPoints": str(len(MAP_F) * len(MAP_V)),
    "MctExceptions": str(exceptions),
    "MctExceptionsDiv": str(exceptions_div),
    "MctFineN": str(fine_N),
}
for form in FORMULATIONS:
    tag = form.replace("-", " ").title().replace(" ", "")
    macros[f"MctDiv{tag}"] = str(ab[form, "linear"][4] + ab[form, "quadratic"][4])
    macros[f"MctYes{tag}"] = str(n_yes[form])
for cl in ("linear", "quadratic"):
    for s in SIGMAS:
        macros[f"MctOnset{cl.title()}{SIG_TAG[s]}"] = fmt(onset_force(FORCES, refined[cl][s]), 2)
for s in SIGMAS:
    z = refined["quadratic"][s]
    k = int(np.nanargmin(z))
    macros[f"MctMinF{SIG_TAG[s]}"] = fmt(FORCES[k], 2)
    macros[f"MctMinZeta{SIG_TAG[s]}"] = fmt(z[k], 3)
    macros[f"MctBigFQuad{SIG_TAG[s]}"] = fmt(z[-1], 3)
    macros[f"MctBigF{SIG_TAG[s]}"] = fmt(refined["linear"][s][-1], 3)
    macros[f"MctZetaLR{SIG_TAG[s]}"] = fmt(refined["linear"][s][0], 3)
macros["MctNKeys"] = str(len(keys))
# printed model: short-time instability windows at v_A = V_A (roots of F^2 (1 + v_A) = nu_s^2)
q = np.roots([1.0, 0.0, 2.0 - (1.0 + V_A), 0.0, 1.0])  # (1 + F^2)^2 - (1 + v_A) F^2
q = np.sort(q[(np.abs(q.imag) < 1e-12) & (q.real > 0)].real)
macros["MctPrintedQuadLo"], macros["MctPrintedQuadHi"] = f"{q[0]:.3f}", f"{q[1]:.1f}"
macros["MctPrintedLinLo"] = f"{1.0 / (math.sqrt(1.0 + V_A) - 1.0):.3f}"  # (1 + F) = sqrt(1+v_A) F
# printed model at V_A: force dependence where it is stable, and where it diverges
dev, div_F = 0.0, {"linear": [], "quadratic": []}
for cl in ("linear", "quadratic"):
    for s_ in SIGMAS:
        z = curves["printed"].friction[cl][s_]
        ok = np.isfinite(z)
        dev = max(dev, float(np.max(np.abs(z[ok] / z[0] - 1))))
        div_F[cl] += list(FORCES[~ok])
macros["MctPrintedMaxDev"] = sci(dev)
macros["MctPrintedQuadDivLo"] = fmt(min(div_F["quadratic"]), 2)
macros["MctPrintedQuadDivHi"] = fmt(max(div_F["quadratic"]), 2)
macros["MctPrintedLinDivLo"] = fmt(min(div_F["linear"]), 2)
re_div = [F_ for cl in ("linear", "quadratic") for s_ in SIGMAS
          for F_ in FORCES[np.isnan(curves["real-prefactor"].friction[cl][s_])]]
macros["MctRealPrefDivLo"] = fmt(min(re_div), 2)
for form in ("printed", "printed-abs"):
    vmin = min(MAP_V[np.any(maps[form, cl][0], axis=1)].min() for cl in ("linear", "quadratic"))
    macros["MctMinVDiv" + form.replace("-", " ").title().replace(" ", "")] = fmt(vmin, 2)
ratios = [fm / fo for _, _, fo, fm, _, _ in sens if np.isfinite(fo)]
macros["MctRatioLo"], macros["MctRatioHi"] = fmt(min(ratios), 2), fmt(max(ratios), 2)
text = "".join(f"\\newcommand{{\\{k}}}{{{v}}}\n" for k, v in macros.items())
write_generated("mct_numbers.tex", text)
print(text)

acc = "\n".join([
    r"\begin{tabular}{lll}", r"\hline", r"check & computed & exact / target \\", r"\hline",
    rf"no memory, max $|\phi-\phi_{{\rm exact}}|$ ($N={BLOCK_SIZE}$) & ${sci(err_nomem)}$ & 0 \\",
    rf"exp.\ memory vs ODE, $N=128,256,512$ & ${macros['MctExpErrs']}$ & order {macros['MctExpOrder']} (2) \\",
    rf"critical decay exponent $a$ & {a_num:.5f} & {EXPONENT_A:.5f} \\",
    rf"$\gamma$ from $\tau_\alpha(\sigma=-10^{{-4}},-10^{{-5}})$ & {gamma_num:.3f} & {GAMMA:.3f} \\",
    rf"sum rule $\int\phi/(1+\int m)-1$, $\sigma=-0.05$ & ${sci(abs(sum_rule))}$ & 0 \\",
    rf"$\zeta$ change, $N\to 2N$ ($F\le 100$) & ${macros['MctDoublingMax']}$ & $<10^{{-4}}$ \\",
    rf"$\zeta$ change, $N\to 2N$ ($F=10^4$, $\nu_s=1+F^2$) & ${macros['MctDoublingLargeF']}$ & $<10^{{-4}}$ \\",
    r"\hline", r"\end{tabular}"])
write_generated("mct_accuracy.tex", acc + "\n")

sens_rows = [rf"{v:g} & {fmt(z0, 3)} & {fmt(fo, 2)} & {fmt(fm, 2)} & {fmt(zm, 3)} & {fmt(zb, 3)} \\"
             for v, z0, fo, fm, zm, zb in sens]
write_generated("mct_va_dependence.tex", "\n".join([
    r"\begin{tabular}{rrrrrr}", r"\hline",
    r"$v_A$ & $\zeta(10^{-2})$ & onset $F$ & $F_{\min}$ (b) & $\zeta_{\min}$ (b) & $\zeta(10^4)$ (a) \\",
    r"\hline", *sens_rows, r"\hline", r"\end{tabular}"]) + "\n")
print("runtime %.0f s" % (time.time() - t_start))
