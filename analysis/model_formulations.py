# ---
# jupyter:
#   jupytext:
#     formats: ipynb,py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
#       format_version: '1.3'
#       jupytext_version: 1.19.7
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %%
# outputs: paper/figures/mct_stability_map.pdf paper/figures/mct_formulations.pdf paper/generated/mct_numbers.tex
# outputs: paper/generated/mct_claims.tex paper/generated/mct_accuracy.tex paper/generated/mct_va_dependence.tex

# %% [markdown]
# # The probe equation: printed formulation versus variants
#
# Which form of the probe equation reproduces the paper's text about Fig. 1? For each formulation:
# a stability map over (F, v_A) from actual solutions against the frozen-memory criterion, friction
# curves at v_A = 200, the glass-side delocalisation force, and the text's claims as computed
# verdicts. Solver accuracy numbers for the report are computed here as well. The computations
# are `microrheology.report.formulations`.

# %%
import time

import numpy as np

from microrheology.plotting import figure, save_figure, write_generated
from microrheology.report import formulations as fm
from microrheology.report import latex

t_start = time.time()

# %% [markdown]
# ## Stability maps at sigma = -0.05
# Grey: diverged solutions; red: the short-time criterion's boundary, blue dashed: the plateau's.
# Printed-formulation points that both criteria call unstable but that do not diverge are rerun
# at 8x the block size.

# %%
maps, agree = fm.stability_maps()
for k, v in agree.items():
    print(k, "both-unstable: %d, diverged %d | both-stable: %d, stable %d | diverged total %d" % v)
exceptions = fm.unstable_exceptions(maps)
print("exceptions", exceptions[0], "diverge at N =", exceptions[2], ":", exceptions[1])

# %%
fig = figure(5.6)
axes = fig.subplots(4, 2, sharex=True, sharey=True)
for r, form in enumerate(fm.FORMULATIONS):
    for c, cl in enumerate(fm.CLOSURES):
        ax = axes[r, c]
        div, short, plateau = maps[form, cl]
        ax.pcolormesh(fm.MAP_F, fm.MAP_V, div, cmap="Greys", vmin=0, vmax=1.6, shading="nearest")
        if np.any(short < 0) and np.any(short > 0):
            ax.contour(fm.MAP_F, fm.MAP_V, short, levels=[0], colors="C3", linewidths=0.8)
        if np.any(plateau < 0) and np.any(plateau > 0):
            ax.contour(fm.MAP_F, fm.MAP_V, plateau, levels=[0], colors="C0", linewidths=0.8, linestyles="--")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_title(f"{form}, {fm.closure_label(cl)}", fontsize=6.5)
        if c == 0:
            ax.set_ylabel("$v_A$")
        if r == 3:
            ax.set_xlabel("$F$")
fig.tight_layout(pad=0.3)
save_figure(fig, "mct_stability_map")

# %% [markdown]
# ## Friction curves per formulation at v_A = 200
# Crosses: diverged points.

# %%
hosts = {}
curves, verdicts = fm.formulation_curves(hosts)
for form in fm.FORMULATIONS:
    print(form)
    for key, text, ok, det in verdicts[form]:
        print("   ", key, ok, det)

# %%
fig = figure(5.6)
axes = fig.subplots(4, 2, sharex=True)
for r, form in enumerate(fm.FORMULATIONS):
    for c, cl in enumerate(fm.CLOSURES):
        ax = axes[r, c]
        for n, s in enumerate(fm.SIGMAS):
            z = curves[form].friction[cl][s]
            ax.loglog(fm.FORCES, z, color=f"C{n}", label=f"$\\sigma={s:g}$")
            bad = np.isnan(z)
            if bad.any():
                ax.plot(fm.FORCES[bad], np.full(bad.sum(), 1.0 + 0.3 * n), "x", color=f"C{n}", ms=2)
        ax.set_title(f"{form}, {fm.closure_label(cl)}", fontsize=6.5)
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
refined, max_change = fm.refined_curves()
same = fm.verdicts_unchanged(refined, verdicts[fm.CHOSEN])
print("verdicts unchanged by refinement:", same, "max last change", max_change)
table = fm.claims_table(verdicts)
write_generated("mct_claims.tex", table)
print(table)

# %% [markdown]
# ## Delocalisation force in the glass (sigma = 0.05, v_A = 10), solver accuracy, and where the
# regimes sit as a function of v_A (chosen formulation, sigma = -0.05)

# %%
fc = fm.delocalisation()
print({form: (Fc, rows, Fc_num) for form, (Fc, rows, Fc_num) in fc.items()})
acc = fm.solver_accuracy()
print(acc)
sens = fm.va_dependence(hosts)
print(sens)

# %% [markdown]
# ## Generated numbers

# %%
macros = fm.mct_numbers(agree, exceptions, curves, verdicts, refined, max_change, same, fc, acc, sens, maps)
text = latex.macros(macros)
write_generated("mct_numbers.tex", text)
print(text)
write_generated("mct_accuracy.tex", fm.accuracy_table(acc))
write_generated("mct_va_dependence.tex", fm.va_table(sens))
print("runtime %.0f s" % (time.time() - t_start))
