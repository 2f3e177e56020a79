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
# depends: data/campaign/friction.csv data/campaign/runs/*.json
# outputs: paper/figures/report_large_force.pdf paper/figures/report_large_force_exponent.pdf
# outputs: paper/generated/large_force_table.tex paper/generated/large_force_numbers.tex

# %% [markdown]
# # Report figures: large forces in growing boxes
#
# The pulled intruder heats the periodic host by ~F v / N, so the friction at N = 1000 is that of
# a hot host. The `large_force` sweep repeats the large forces at N = 1000, 4000, 16000 (64000 at
# a few forces); `microrheology.large_force` extrapolates zeta to N -> infinity in 1/N, T - 1 and
# sqrt(T) - 1, calls the limit justified where two of them fit and agree, and gives the local
# exponent d ln zeta / d ln F. Curves: the paper's kinetic theory (free path at phi = 0.8) and the
# Enskog drag on a cold host at phi = 0.8 (``report.references``; both low-density theories, for
# scale). Temperatures: the box average and the host in a window ahead of the intruder.

# %%
import numpy as np

from microrheology import kinetic
from microrheology import large_force as lf
from microrheology.paths import FRICTION_TABLE, FULL_CACHE
from microrheology.plotting import figure, placeholder_figure, save_figure, write_generated
from microrheology.campaign import reader as campaign_data
from microrheology.report import claims, large_force as report
from microrheology.report.claims.track import paper_crossover
from microrheology.report.references import boltzmann_drag
from microrheology.simulator import SimulationParameters
from microrheology.system import HOST_RADII, M_INTRUDER, R_INTRUDER, host_number_densities

rows = campaign_data.read_table(FRICTION_TABLE) if FRICTION_TABLE.exists() else []
RESTITUTIONS = campaign_data.LARGE_FORCE.restitutions  # the sweep's (campaign/plan.py)
table = {eps: lf.limit_table(rows, eps) for eps in RESTITUTIONS}
big = any(max(t["sizes"]) > 1000 for eps in table for t in table[eps])
if not big:
    print("no large-force runs beyond N = 1000 yet (make data SWEEPS=large_force)")
    for name in ("report_large_force", "report_large_force_exponent"):
        placeholder_figure(name, "large forces vs N", "make data SWEEPS=large_force")
    write_generated("large_force_table.tex", "no large-force data\n")
    write_generated("large_force_numbers.tex", report.NUMBERS.placeholder())

# %%
MARK = dict(zip(report.SIZES, "os^D"))
if big:
    fig = figure(4.6)
    forces = np.logspace(np.log10(200), np.log10(25000), 60)
    l0 = kinetic.free_path(host_number_densities(0.8), R_INTRUDER, list(HOST_RADII))
    for k, eps in enumerate(RESTITUTIONS):
        ax = fig.add_subplot(len(RESTITUTIONS), 1, k + 1)
        for n, m in MARK.items():
            f, z, e = report.size_points(table[eps], n)
            if f.size:
                ax.errorbar(f, z, e, fmt=m, ms=3, mfc="none", label=f"$N={n}$")
        lim = report.limit_points(table[eps])
        if lim[0].size:
            ax.errorbar(*lim, fmt="k*-", ms=5, lw=0.8, label=r"$N\to\infty$, justified limit")
        for enskog, style, name in ((True, "C3--", "Enskog"), (False, "C5-.", "Boltzmann")):
            drag = [boltzmann_drag(SimulationParameters(packing_fraction=0.8, restitution=eps, force=F),
                                   enskog=enskog) for F in forces]
            ax.loglog(forces, drag, style, lw=0.8, label=f"{name} drag, cold host")
        ax.loglog(forces, kinetic.friction(forces, 1.0, M_INTRUDER, l0), "C7:", lw=0.8, label="paper's kinetic theory")
        ax.set_ylabel(r"$\zeta$")
        ax.text(0.03, 0.9, rf"$\varepsilon={eps}$", transform=ax.transAxes)
        if k == 0:
            ax.legend(frameon=False, fontsize=5.5, loc="upper left", bbox_to_anchor=(0.0, 0.88))
    ax.set_xlabel(r"$F_{ex}$")
    save_figure(fig, "report_large_force")

# %%
if big:
    fig = figure(2.6)
    ax = fig.add_subplot(111)
    for eps, c in zip(RESTITUTIONS, ("C0", "C2", "C1", "C3")):
        for n, m in MARK.items():
            series = report.exponent_series(table[eps], n)
            if series is not None:
                ax.errorbar(*series, fmt=m, color=c, ms=3, mfc="none", lw=0.6, label=rf"$\varepsilon={eps}$, $N={n}$")
        series = report.exponent_series(table[eps], None)
        if series is not None:
            ax.errorbar(*series, fmt="*-", color=c, ms=5, lw=0.9, label=rf"$\varepsilon={eps}$, justified limit")
    ax.axhline(0.5, color="0.5", ls="--", lw=0.8)
    ax.set_xscale("log")
    ax.set_xlabel(r"$F_{ex}$")
    ax.set_ylabel(r"$d\ln\zeta/d\ln F_{ex}$")
    ax.legend(frameon=False, fontsize=5, ncol=2)
    save_figure(fig, "report_large_force_exponent")

# %% [markdown]
# Table: friction at each N ($^*$: the run is not stationary), the 1/N limit with its error, chi^2 and the z-score
# of the largest box against it, whether the limit is justified (`large_force.justified_limit`); numbers quoted in
# the report (`report.large_force.numbers`).

# %%
if big:
    write_generated("large_force_table.tex", report.table_tex(table))
    tasks = campaign_data.plan()["large_force"]
    share = lf.set_up_share(report.sweep_records(claims.campaign_records(), tasks))
    numbers = report.numbers(table, (paper_crossover(rows) or (None,))[0], report.cached_megabytes(tasks, FULL_CACHE),
                             share)
    write_generated("large_force_numbers.tex", report.NUMBERS.text(numbers))
