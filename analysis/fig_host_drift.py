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
# depends: data/campaign/friction.csv
# outputs: paper/figures/report_host_drift.pdf

# %% [markdown]
# # Report figure: the host drifts with the intruder
#
# In a periodic box the summed velocity of all disks is F/zeta0 (momentum balance), so the host
# drifts along F with u = (F/zeta0 - v)/(N - 1) (`microrheology.drift`). Filled: the lab friction
# F/v at N = 1000 (Fig. 3's points); open: the friction relative to the host's mean drift,
# F/(v - u), at N = 1000; crosses: the lab friction of the small box (N = 250, F = 5). Dashed: the
# bound N zeta0 that no lab friction of an N = 1000 box can exceed.

# %%
import numpy as np

from microrheology.campaign import reader as campaign_data
from microrheology import drift, paths
from microrheology.plotting import figure, placeholder_figure, save_figure

FRICTION = paths.FRICTION_TABLE
if not FRICTION.exists():
    print("missing campaign data (run `make data`): data/campaign/friction.csv")
    placeholder_figure("report_host_drift", "host drift", "no campaign data: make data")

# %%
if FRICTION.exists():
    rows = campaign_data.read_table(FRICTION)
    fig = figure(2.8)
    ax = fig.add_subplot(111)
    for i, eps in enumerate(campaign_data.RESTITUTIONS):  # the main sweep's restitutions, a colour each
        c = f"C{i}"
        pts = drift.frame_points(campaign_data.main_sweep(rows, eps))
        F, z, dz = pts["force"], pts["friction"], pts["friction_error"]
        zh, dzh, ok = pts["friction_host_frame"], pts["friction_host_frame_error"], pts["resolved"]
        ax.errorbar(F, z, yerr=np.minimum(dz, 0.95 * z), fmt="o", color=c, ms=3, capsize=1.5,
                    label=rf"$\varepsilon={eps}$")
        ax.errorbar(F[ok], zh[ok], yerr=dzh[ok], fmt="o", mfc="none", color=c, ms=3.5, capsize=1.5)
        small = drift.frame_points(campaign_data.select(
            rows, packing_fraction=campaign_data.PACKING_FRACTION, restitution=eps,
            bare_friction=campaign_data.BARE_FRICTION, particles=campaign_data.SMALL_BOX_PARTICLES))
        for f, zs, dzs in zip(small["force"], small["friction"], small["friction_error"]):
            ax.errorbar([f * 1.08], [zs], yerr=[dzs], fmt="x", color=c, ms=4)
    ax.axhline(campaign_data.FULL.particles * campaign_data.BARE_FRICTION, ls="--", color="0.5", lw=0.8)  # N zeta0
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(r"$F_{ex}$")
    ax.set_ylabel(r"$\zeta/\zeta_0$")
    ax.legend(frameon=False, loc="lower left")
    save_figure(fig, "report_host_drift")
