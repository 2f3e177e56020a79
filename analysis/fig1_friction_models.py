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
# outputs: paper/figures/fig1_friction_models.pdf paper/generated/fig1_numbers.tex

# %% [markdown]
# # Fig. 1: friction and velocity of the schematic model, nu_s = 1 + F and nu_s = 1 + F^2
#
# The formulation is the one the report (section "Schematic mode-coupling model") justifies:
# real prefactor in front of the memory integral and kernel m_s = v_A phi |phi_s|
# ("real-prefactor-abs"); v_A = 200 (the paper does not state the v_A of its Fig. 1; 200 is its fit
# value for eps = 0.9). Every point is refined by block doubling until zeta changes by < 1e-3.

# %%
import numpy as np

from microrheology import mct
from microrheology.mct import converged_friction_curve
from microrheology.plotting import figure, save_figure, write_generated

FORMULATION = mct.FIGURE_FORMULATION
V_A = 200.0
SIGMAS = (-0.1, -0.05, -0.01, -0.001)
FORCES = np.logspace(-2, 4, 61)
RTOL = 1e-3
CLOSURES = mct.PAPER_CLOSURES  # panels (a) and (b)

curves = {}
for closure in CLOSURES:
    for s in SIGMAS:
        curves[closure, s] = converged_friction_curve(s, V_A, FORCES, closure, FORMULATION, rtol=RTOL)
n_div = sum(int(np.isnan(c.friction).sum()) for c in curves.values())
max_change = max(float(np.nanmax(c.change)) for c in curves.values())
print("diverged points:", n_div, "largest last change:", max_change)

# %%
fig = figure(3.9)
axes = fig.subplots(2, len(CLOSURES), sharex=True)
for col, closure in enumerate(CLOSURES):
    for n, s in enumerate(SIGMAS):
        c = curves[closure, s]
        axes[0, col].loglog(FORCES, c.friction, color=f"C{n}", label=f"$\\sigma={s:g}$")
        axes[1, col].loglog(FORCES, c.velocity, color=f"C{n}")
    axes[1, col].loglog(FORCES, FORCES, ":", color="0.5", lw=0.7)  # v = F/zeta0
    axes[0, col].set_title(f"({chr(ord('a') + col)}) " + mct.CLOSURES[closure].label("F_{ex}"), fontsize=8)
    axes[1, col].set_xlabel("$F_{ex}$")
    axes[0, col].set_ylim(0.7, 2e7)
    axes[1, col].set_ylim(1e-9, 3e4)
axes[0, 0].set_ylabel(r"$\zeta/\zeta_0$")
axes[1, 0].set_ylabel("$v$")
axes[0, 0].legend(frameon=False, fontsize=5.5, loc="lower left")
axes[1, 1].text(0.03, 0.92, f"$v_A={V_A:g}$", transform=axes[1, 1].transAxes, fontsize=6.5,
                va="top")
fig.tight_layout(pad=0.3, h_pad=0.2, w_pad=0.4)
save_figure(fig, "fig1_friction_models")

# %%
write_generated("fig1_numbers.tex", "".join([
    f"\\newcommand{{\\FigOneVA}}{{{V_A:g}}}\n",
    f"\\newcommand{{\\FigOneFormulation}}{{{FORMULATION}}}\n",
    f"\\newcommand{{\\FigOneDiverged}}{{{n_div}}}\n",
    f"\\newcommand{{\\FigOneMaxChange}}{{{max_change:.1e}}}\n",
]))
