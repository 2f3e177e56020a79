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
# outputs: paper/figures/report_dilute_host.pdf
# outputs: paper/generated/dilute_host_table.tex paper/generated/dilute_host_numbers.tex
# outputs: paper/generated/dilute_lane_table.tex paper/generated/dilute_lane_numbers.tex

# %% [markdown]
# # Dilute hosts in growing boxes (report section "Large forces")
#
# At phi = 0.05 and 0.2 the `density` sweep's N = 1000 boxes heat to T ~ 6 ... 600 under the
# pull. The `dilute_host` sweep repeats eps = 0.9, F = 250 ... 20000 at N = 4000, 16000 and
# 64000; `microrheology.large_force` gives the N -> infinity limit where the stationary boxes
# justify one (else the largest of them stands for it, `dilute_host.stationary_estimates`), and the
# three low-density theories of a fast intruder in a cold host (`report.references.cold_host_frictions`:
# the paper's kinetic theory, the Boltzmann and the Enskog drag) are drawn for the far-field host at T = 1.
# Temperatures per run: the box average, the intruder's collision partners, and its "fresh"
# partners (not hit by it within 8 m_b / zeta0).

# %%
import numpy as np

from microrheology import dilute_host, dilute_lane
from microrheology import large_force as lf
from microrheology.campaign import reader as campaign_data
from microrheology import paths
from microrheology.paths import FULL_CACHE
from microrheology.plotting import figure, placeholder_figure, save_figure, write_generated
from microrheology.report import claims
from microrheology.report import dilute_host as dilute_report

FRICTION = paths.FRICTION_TABLE
PHIS = claims.DILUTE_PACKING_FRACTIONS
rows = campaign_data.read_table(FRICTION) if FRICTION.exists() else []
records = claims.campaign_records() if FRICTION.exists() else []
table = {phi: lf.limit_table(rows, 0.9, packing_fraction=phi) for phi in PHIS}
big = [t for phi in PHIS for t in table[phi] if max(t["sizes"]) > campaign_data.FULL.particles]
if not big:
    print("no dilute-host runs beyond N = 1000 yet (make data SWEEPS=dilute_host)")
    placeholder_figure("report_dilute_host", "dilute hosts vs N", "make data SWEEPS=dilute_host")
    write_generated("dilute_host_table.tex", "no dilute-host data\n")
    write_generated("dilute_host_numbers.tex", dilute_report.NUMBERS.placeholder())

# %%
MARK = {1000: "o", 4000: "s", 16000: "^", 64000: "D"}
if big:
    fig = figure(4.6)
    forces = np.logspace(np.log10(200), np.log10(25000), 50)
    theory = {phi: dilute_host.theory_curves(phi, forces) for phi in PHIS}
    for k, phi in enumerate(PHIS):
        ax = fig.add_subplot(2, 1, k + 1)
        for n, m in MARK.items():
            pts = dilute_host.box_points(table[phi], n)
            if pts:
                ax.errorbar(*map(np.array, zip(*pts)), fmt=m, ms=3, mfc="none", label=f"$N={n}$")
        best = dilute_host.stationary_estimates(rows, phi, min_sizes=2)
        for kind, fmt, lab in ((True, "k*", r"$N\to\infty$ (justified)"), (False, "kx", "largest box (no limit)")):
            sel = [(f, v, e) for f, (v, e, what) in best.items() if (what == "limit") == kind]
            if sel:
                ax.errorbar(*map(np.array, zip(*sel)), fmt=fmt, ms=5, label=lab)
        for (name, curve), style in zip(theory[phi].items(), ("C7:", "C0--", "C3-")):
            ax.loglog(forces, curve, style, lw=0.8, label=f"{name}, cold host")
        ax.set_ylabel(r"$\zeta$")
        ax.text(0.97, 0.06, rf"$\varphi={phi:g}$", transform=ax.transAxes, ha="right")
        if k == 0:
            ax.legend(frameon=False, fontsize=5.5, loc="upper left")
    ax.set_xlabel(r"$F_{ex}$")
    save_figure(fig, "report_dilute_host")

# %% [markdown]
# Table: per (phi, F, N) the friction, the box temperature, the fresh partners' temperature, the
# intruder's collision rate over the Boltzmann rate n 2 (R_0 + R) V of an undisturbed host
# (`dilute_host.rate_ratios`: per state point (phi, F, N, pull direction), so runs pulled along x
# and tilted are never averaged together); on the largest box's line the estimate for
# N -> infinity and its ratio to the Enskog drag and to the paper's kinetic theory
# (`dilute_host.table_rows`, formatted by `report.dilute_host`).

# %%
if big:
    keys = {t.key() for t in campaign_data.plan()["dilute_host"]}
    dilute = dilute_host.table_rows(rows, records, PHIS)
    cache_bytes = dilute_host.cache_bytes(FULL_CACHE, keys)
    write_generated("dilute_host_table.tex", dilute_report.table_tex(dilute))
    write_generated("dilute_host_numbers.tex", dilute_report.numbers_tex(dilute_host.numbers(dilute, records, keys,
                                                                                            cache_bytes)))
    print(dilute_report.table_tex(dilute))

# %% [markdown]
# The lane: the dilute points rerun after a longer equilibration (sweep `dilute_lane`) against the
# runs they superseded (`dilute_lane.rerun_rows`), how long the runs of each point need before their
# velocity profile over the run is flat (`settling`, `dilute_lane.settling_rows`: seeds x windows),
# and the dilute exponent between the reruns' two larger forces along x before and after.

# %%
lane_tasks = campaign_data.plan()["dilute_lane"]
lane = dilute_lane.scope(lane_tasks)
reruns = dilute_lane.rerun_rows(records, cache_dir=FULL_CACHE)
if reruns:
    old, after = dilute_lane.split_settling(
        dilute_lane.settling_rows(records, dilute_lane.block_arrays(FULL_CACHE), lane.packing_fractions,
                                  lane.min_force, lane.min_particles), lane.equilibration)
    exponents = dilute_lane.exponents(reruns, lane)
    write_generated("dilute_lane_table.tex", dilute_report.lane_table_tex(reruns, after))
    write_generated("dilute_lane_numbers.tex", dilute_report.lane_numbers_tex(reruns, old, exponents,
                                                                                 lane.equilibration))
    print(dilute_report.lane_table_tex(reruns, after))
else:
    write_generated("dilute_lane_table.tex", "no dilute reruns yet\n")
    write_generated("dilute_lane_numbers.tex", dilute_report.LANE_NUMBERS.placeholder())
