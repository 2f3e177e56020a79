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
# outputs: paper/figures/fig4_kinetic_theory.pdf paper/generated/kinetic_numbers.tex
# outputs: paper/generated/kinetic_boltzmann.tex

# %% [markdown]
# # Fig. 4: friction at large forces in the low-density limit
#
# The exact solution of the paper's Eqs. (key) and (key2) (`microrheology.kinetic.friction`) for
# several bare frictions zeta0 = 0.1, 1, 10, 50. The paper prints neither the intruder mass nor
# the free path used for its Fig. 4; we use the simulation's intruder mass **m = m_0 = 4** and a
# free path **l0 = 1** (units of R_s). Because zeta/zeta0 depends on the force only through
# F m/(zeta0^2 l0), other choices of m and l0 only shift the curves along the force axis.
# Dashed lines: the overdamped limit zeta = zeta0 and the ballistic limit zeta = sqrt(2 m F/l0).
# The inset shows the collapse of zeta/zeta0 against F/zeta0^2.

# %%
import numpy as np

from microrheology import kinetic
from microrheology.plotting import figure, save_figure, write_generated
from microrheology.system import HOST_MASSES, HOST_RADII, M_INTRUDER, R_INTRUDER

MASS, FREE_PATH = 4.0, 1.0
BARE_FRICTIONS = [0.1, 1.0, 10.0, 50.0]
force = np.logspace(-4, 7, 400)

# %%
fig = figure(2.7)
ax = fig.add_subplot(111)
colors = ["C0", "C1", "C2", "C3"]
for z0, c in zip(BARE_FRICTIONS, colors):
    ax.loglog(force, kinetic.friction(force, z0, MASS, FREE_PATH), color=c,
              label=rf"$\zeta_0={z0:g}$")
    ax.loglog(force, np.full_like(force, z0), color=c, ls=":", lw=0.7)
ax.loglog(force, kinetic.friction_ballistic_limit(force, 1.0, MASS, FREE_PATH), "k--", lw=0.7,
          label=r"$\sqrt{2mF_{ex}/l_0}$")
ax.set_xlabel(r"$F_{ex}$")
ax.set_ylabel(r"$\zeta$")
ax.set_xlim(force[0], force[-1])
ax.set_ylim(0.05, 2e4)
ax.legend(loc="upper left", frameon=False)

inset = fig.add_axes([0.63, 0.27, 0.31, 0.29])
for z0, c in zip(BARE_FRICTIONS, colors):
    inset.loglog(force / z0**2, kinetic.friction(force, z0, MASS, FREE_PATH) / z0, color=c,
                 ls=["-", "--", "-.", ":"][colors.index(c)])
y = np.logspace(-4, 6, 200)
inset.loglog(y, np.sqrt(2 * MASS * y / FREE_PATH), "k--", lw=0.6)
inset.set_xlim(1e-4, 1e6)
inset.set_ylim(0.5, 3e3)
inset.set_xlabel(r"$F_{ex}/\zeta_0^2$", fontsize=6, labelpad=0)
inset.xaxis.set_label_position("top")
inset.set_ylabel(r"$\zeta/\zeta_0$", fontsize=6, labelpad=1)
inset.tick_params(labelsize=5)
save_figure(fig, "fig4_kinetic_theory")

# %% [markdown]
# Numbers quoted in the reproduction report: the crossover force where the two limits meet,
# F_x = zeta0^2 l0/(2m), the exact friction there, and the spread of the collapse.

# %%
f_x = kinetic.crossover_force(1.0, MASS, FREE_PATH)
ratio_at_crossover = kinetic.friction(f_x, 1.0, MASS, FREE_PATH)
collapse = [kinetic.friction(y * z0**2 * FREE_PATH / MASS, z0, MASS, FREE_PATH) / z0 for z0 in BARE_FRICTIONS]
spread = float(np.max(np.ptp(np.array(collapse), axis=0) / np.min(collapse, axis=0)))
# forces where zeta deviates by 1 percent from each limit (reduced force y)
y_fine = np.logspace(-6, 8, 20001)
r = kinetic.friction(y_fine)
y_over = y_fine[np.argmax(r > 1.01)]
y_ball = y_fine[np.nonzero(np.abs(r / np.sqrt(2 * y_fine) - 1) > 0.01)[0][-1]]
print(f"crossover y=1/2: zeta/zeta0 = {ratio_at_crossover:.4f}; collapse spread {spread:.1e}")
print(f"1% from overdamped at y = {y_over:.3g}, within 1% of ballistic above y = {y_ball:.3g}")
write_generated("kinetic_numbers.tex", "\n".join([
    rf"\newcommand{{\KTmass}}{{{MASS:g}}}",
    rf"\newcommand{{\KTfreepath}}{{{FREE_PATH:g}}}",
    rf"\newcommand{{\KTcrossoverRatio}}{{{ratio_at_crossover:.4f}}}",
    rf"\newcommand{{\KTcollapseSpread}}{{{spread:.0e}}}",
    rf"\newcommand{{\KTyOverdamped}}{{{y_over:.3g}}}",
    rf"\newcommand{{\KTyBallistic}}{{{y_ball:.3g}}}",
]) + "\n")

# %% [markdown]
# Paper's prefactor vs the Boltzmann drag (project extension): for the simulated intruder
# (R_0 = 2, M = 4) in a dilute 50:50 host (R = 1, 5/4; m = 1, 25/16) at eps = 0.9, the ratio of
# sqrt(kappa) to the paper's sqrt(2M/l0). Independent of the density (both scale with n).

# %%
n_total = 1e-3
dens = [n_total / 2, n_total / 2]
l0_mix = kinetic.free_path(dens, R_INTRUDER, HOST_RADII)
kappa_mix = kinetic.boltzmann_kappa(dens, HOST_RADII, HOST_MASSES, R_INTRUDER, M_INTRUDER, restitution=0.9)
prefactor_ratio = np.sqrt(kappa_mix / (2 * M_INTRUDER / l0_mix))
print(f"sqrt(kappa) / sqrt(2M/l0) = {prefactor_ratio:.3f}")
write_generated("kinetic_boltzmann.tex", rf"\newcommand{{\KTprefactorRatio}}{{{prefactor_ratio:.3f}}}" + "\n")
