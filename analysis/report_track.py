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
# outputs: paper/figures/report_track.pdf paper/figures/report_track_maps.pdf paper/generated/track_table.tex
# outputs: paper/generated/track_approach.tex paper/generated/track_failing.tex paper/generated/track_numbers.tex
# outputs: paper/generated/track_split.tex

# %% [markdown]
# # The intruder's own track (report section "Large forces")
#
# Pulled along a box axis the intruder comes back onto its own path every lap. The `track` sweep
# pulls along the golden slope (`track.GOLDEN_SLOPE`), whose straight path stays away from its
# earlier laps for ~L/w laps, and repeats the decisive box along x for 200 time units; switch-on
# runs give the friction lap by lap from the moment the pull starts; maps of the host show the
# track; a host-only run gives the viscosity. The reductions are `microrheology.track.study` and
# `microrheology.report.track`.

# %%
import numpy as np

from microrheology.plotting import colour_range, figure, placeholder_figure, save_figure, write_generated
from microrheology.report import latex, track as report_track

NUMBERS = latex.MacroFile(report_track.NUMBER_NAMES)
study = report_track.load()
if not study.pairs:
    print("no track runs yet (make data SWEEPS=track)")
    placeholder_figure("report_track", "tilted pull vs pull along x", "make data SWEEPS=track")
    placeholder_figure("report_track_maps", "maps of the host", "make data SWEEPS=track")
    write_generated("track_table.tex", "no track data\n")
    write_generated("track_approach.tex", "no track data\n")
    write_generated("track_split.tex", "no track data\n")
    write_generated("track_failing.tex", report_track.failing_table())
    write_generated("track_numbers.tex", NUMBERS.placeholder())

# %% [markdown]
# Figure: (a) the friction against the box size along x (open) and tilted (filled), with the
# justified N -> infinity limits of the tilted runs (bands); (b) the switch-on runs lap by lap.

# %%
COLOUR = {1000.0: "C0", 2000.0: "C4", 5000.0: "C3", 10000.0: "C2", 20000.0: "C1"}
if study.pairs:
    fig = figure(4.6)
    ax = fig.add_subplot(2, 1, 1)
    for f, c in COLOUR.items():
        for tilted, entries in ((False, study.axial_limits), (True, study.limits)):
            t = report_track.entry(entries, f)
            if t is None:
                continue
            ax.errorbar(t["sizes"], t["friction"], t["error"], fmt="o" if tilted else "s", color=c, ms=3,
                        mfc=c if tilted else "none", label=rf"$F_{{ex}}={f:g}$" if tilted else None)
            moving = [i for i, ok in enumerate(t["stationary"]) if ok is not True]
            ax.plot(np.asarray(t["sizes"])[moving], np.asarray(t["friction"])[moving], "x", color=c, ms=5)
            if tilted and t["justified"] is not None:
                lim = t["justified"]
                ax.axhspan(lim.intercept - lim.intercept_error, lim.intercept + lim.intercept_error, color=c,
                           alpha=0.25)
    if study.control is not None:
        ax.errorbar([study.control.particles], [study.control.friction], [study.control.friction_error], fmt="*",
                    color=COLOUR[5000.0], mfc="none", ms=6, label="along $x$, 200 time units")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("$N$")
    ax.set_ylabel(r"$\zeta$")
    ax.legend(frameon=False, fontsize=5, loc="upper left", bbox_to_anchor=(1.0, 1.0))
    ax.set_xticks([4000, 16000, 64000], ["4000", "16000", "64000"])
    ax.minorticks_off()
    ax = fig.add_subplot(2, 1, 2)
    for g in study.laps:
        lap = np.arange(1, g["laps"].size + 1) - 0.5
        ax.errorbar(lap, g["laps"], g["errors"], fmt="o-" if g["tilted"] else "s--", ms=4,
                    mfc=None if g["tilted"] else "none", color="C3" if g["particles"] == 64000 else "C0",
                    label=f"switch-on, $N={g['particles']}$,"
                          f" {'tilted' if g['tilted'] else 'along $x$'} ({g['seeds']} seeds)")
    for (tilted_run, seed), (lap, z) in sorted(study.lap_series.items()):
        ax.plot(lap, z, "." if tilted_run else "x", color="C3", ms=3, lw=0.5, ls="-" if tilted_run else ":",
                label=f"$N=64000$ steady, {'tilted' if tilted_run else 'along $x$'}, seed {seed}")
    ax.set_xscale("log")
    ax.set_xlabel("laps since the pull started")
    ax.set_ylabel(r"$\zeta$ over the lap ($F_{ex}=5000$)")
    ax.legend(frameon=False, fontsize=5, loc="upper left", bbox_to_anchor=(1.0, 1.0))
    save_figure(fig, "report_track")

# %% [markdown]
# Maps at N = 64000, F = 5000: the host's temperature around the intruder (its frame, pull to
# the right) and the number density over the box, along x (left) and tilted (right).

# %%
axial = next((m for (tilted, _), m in sorted(study.maps.items()) if not tilted), None)
tilted = next((m for (t, _), m in sorted(study.maps.items()) if t), None)
if study.pairs and (axial is None or tilted is None):
    placeholder_figure("report_track_maps", "maps of the host, along x and tilted", "make data SWEEPS=track")
elif study.pairs:
    fig = figure(3.6)
    grid = fig.add_gridspec(2, 3, width_ratios=(1, 1, 0.06), height_ratios=(0.7, 1), wspace=0.3, hspace=0.3)
    with np.errstate(divide="ignore", invalid="ignore"):
        log_t = [np.log10(report_track.map_field(m, "window", "temperature")[0]) for m in (axial, tilted)]
    t_lo, t_hi = colour_range(*log_t)  # one scale for both, clipping none
    for col, (m, name) in enumerate(((axial, "along $x$"), (tilted, "tilted"))):
        _, ext = report_track.map_field(m, "window", "temperature")
        ax = fig.add_subplot(grid[0, col])
        hot = ax.imshow(log_t[col], origin="lower", extent=ext, cmap="inferno", vmin=t_lo, vmax=t_hi)
        ax.set_title(rf"$\log_{{10}}T$, {name}", fontsize=6)
        ax.set_xlabel(r"along $\boldsymbol{e}_F$", fontsize=6)
        n, ext = report_track.map_field(m, "box", "density")
        ax = fig.add_subplot(grid[1, col])
        dense = ax.imshow(n, origin="lower", extent=ext, cmap="viridis", vmin=0.1, vmax=0.22)
        ax.set_title(f"density, {name}", fontsize=6)
    fig.colorbar(hot, cax=fig.add_subplot(grid[0, 2]))
    fig.colorbar(dense, cax=fig.add_subplot(grid[1, 2]))
    save_figure(fig, "report_track_maps")

# %%
if study.pairs:
    write_generated("track_table.tex", report_track.table(study))
    write_generated("track_approach.tex", report_track.approach_table(study))
    write_generated("track_split.tex", report_track.split_table(study))
    write_generated("track_failing.tex", report_track.failing_table())
    write_generated("track_numbers.tex", NUMBERS.text(report_track.numbers(study)))
    print(report_track.numbers(study))
    if study.viscosity:
        print({k: study.viscosity[k] for k in ("rates", "errors", "nu", "nu_small_k", "brinkman_length",
                                               "brinkman_length_small_k")})
