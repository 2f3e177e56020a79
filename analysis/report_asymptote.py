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
# outputs: paper/figures/report_asymptote.pdf paper/figures/report_tilted.pdf
# outputs: paper/generated/asymptote_table.tex paper/generated/asymptote_numbers.tex

# %% [markdown]
# # The large-force asymptote (report section "The large-force asymptote")
#
# Once the intruder is much faster than the host's thermal speed, zeta = sqrt(F) Phi(x) with
# x = zeta0 / sqrt(F) (physics notes Sec. 7). The tilted dense-host runs at every F and zeta0 (the
# `track` sweep, the `zeta0_ladder` and `track_free` sweeps) are mapped onto (x, Phi) per box and
# for the N -> infinity limits; Phi(0) is the limit x -> 0 (`microrheology.asymptote`,
# `microrheology.report.asymptote`). Second figure: the tilted friction against F with its limits
# and their total errors, and the local exponent.

# %%
import numpy as np

from microrheology import kinetic, large_force
from microrheology.campaign import reader as campaign_data
from microrheology.paths import FRICTION_TABLE
from microrheology.plotting import figure, placeholder_figure, save_figure, write_generated
from microrheology.report import asymptote as report, latex
from microrheology.report.references import boltzmann_drag
from microrheology.simulator import SimulationParameters

NUMBERS = latex.MacroFile(report.NUMBER_NAMES)
study = report.study(campaign_data.read_table(FRICTION_TABLE) if FRICTION_TABLE.exists() else [])
if not study.points:
    print("no tilted dense-host runs yet (make data SWEEPS=\"track zeta0_ladder track_free\")")
    for name in ("report_asymptote", "report_tilted"):
        placeholder_figure(name, "the large-force asymptote", "make data SWEEPS=zeta0_ladder")

# %% [markdown]
# Figure: (a) Phi = zeta / sqrt(F) against x per box (colour) and in the N -> infinity limit (stars,
# total error), the fit Phi(0) + c x, the Boltzmann drag of a cold host; (b) the local exponent
# 1/2 - a/2 along the zeta0 ladder (per box) and between the limits at zeta0 = 1.

# %%
COLOUR = {4000: "C0", 16000: "C1", 64000: "C2", 256000: "C3"}
if study.points:
    fig = figure(4.4)
    fig.subplots_adjust(hspace=0.35)
    ax = fig.add_subplot(2, 1, 1)
    for n, c in COLOUR.items():
        pts = report.box_points(study, n)
        for driven in (False, True):
            sel = [p for p in pts if p["driven"] is driven]
            if sel:
                ax.errorbar([p["x"] for p in sel], [p["phi"] for p in sel], [p["phi_error"] for p in sel], fmt="o",
                            color=c, ms=3, mfc="none" if driven else c, label=None if driven else f"$N={n}$")
    if study.limits:
        ax.errorbar([p["x"] for p in study.limits], [p["phi"] for p in study.limits],
                    [p["phi_error"] for p in study.limits], fmt="k*", ms=6, label=r"$N\to\infty$ (total error)")
    x = np.linspace(0.0, 1.1 * max(p["x"] for p in study.points), 100)
    if study.phi0 is not None:
        a, b = study.phi0.fits["linear"].params
        ax.plot(x, a + b * x, "k--", lw=0.8, label=rf"$\Phi(0)+cx$, $\Phi(0)={study.phi0.value:.3f}$")
    ax.plot(x, kinetic.boltzmann_scaled_friction(x, study.theory["kappa_boltzmann"]), "C5-.", lw=0.8,
            label="Boltzmann drag, cold host")
    ax.set_xlim(0.0, x[-1])
    ax.set_xlabel(r"$x=\zeta_0/\sqrt{F_{ex}}$")
    ax.set_ylabel(r"$\Phi=\zeta/\sqrt{F_{ex}}$")
    ax.legend(frameon=False, fontsize=5.5, ncol=2)
    ax = fig.add_subplot(2, 1, 2)
    for n, c in COLOUR.items():
        sel = [q for q in study.ladder_exponents if q["particles"] == n]
        if sel:
            ax.errorbar([q["x"] for q in sel], [q["exponent"] for q in sel], [q["exponent_error"] for q in sel],
                        fmt="o", color=c, ms=3, label=f"$\\zeta_0$ ladder, $N={n}$")
    if study.limit_exponents:
        ex = study.limit_exponents
        ax.errorbar([(e.force_low * e.force_high) ** -0.25 for e in ex], [e.value for e in ex],
                    [e.total for e in ex], fmt="k*", ms=6, label=r"between limits, $\zeta_0=1$")
    ax.axhline(0.5, color="0.5", ls=":", lw=0.8)
    ax.set_xlim(0.0, x[-1])
    ax.set_xlabel(r"$x$")
    ax.set_ylabel(r"$d\ln\zeta/d\ln F_{ex}=1/2-a/2$")
    ax.legend(frameon=False, fontsize=5.5)
    save_figure(fig, "report_asymptote")

# %% [markdown]
# Figure: the tilted friction at zeta0 = 1 against F per box and its N -> infinity limits (total
# error), the Boltzmann drag of a cold host; below, the local exponent per box and between limits.

# %%
MARK = {4000: "s", 16000: "^", 64000: "D", 256000: "p"}
if study.tilted:
    fig = figure(4.0)
    fig.subplots_adjust(hspace=0.3)
    ax = fig.add_subplot(2, 1, 1)
    for n, m in MARK.items():
        forces, friction, error = report.box_series(study, n)
        if forces:
            ax.errorbar(forces, friction, error, fmt=m, ms=3, mfc="none", label=f"$N={n}$")
    lim = [(t["force"], t["estimate"].value, t["estimate"].total) for t in study.tilted
           if t["estimate"] is not None and len(t["sizes"]) >= 3]
    if lim:
        ax.errorbar(*map(np.array, zip(*lim)), fmt="k*-", ms=5, lw=0.8, label=r"$N\to\infty$ (three boxes or more)")
    forces = np.logspace(np.log10(800), np.log10(25000), 40)
    ax.loglog(forces, [boltzmann_drag(SimulationParameters(packing_fraction=0.8, restitution=0.9, force=F))
                       for F in forces], "C5-.", lw=0.8, label="Boltzmann drag, cold host")
    ax.set_ylabel(r"$\zeta$ (tilted)")
    ax.legend(frameon=False, fontsize=5.5)
    ax = fig.add_subplot(2, 1, 2)
    for n, m in MARK.items():
        series = report.box_series(study, n)
        if len(series[0]) >= 2:
            ax.errorbar(*large_force.local_exponent(*series), fmt=m, ms=3, mfc="none", label=f"$N={n}$")
    ex = study.limit_exponents
    if ex:
        ax.errorbar([np.sqrt(e.force_low * e.force_high) for e in ex], [e.value for e in ex], [e.total for e in ex],
                    fmt="k*-", ms=5, lw=0.8, label=r"between limits")
    ax.axhline(0.5, color="0.5", ls=":", lw=0.8)
    ax.set_xscale("log")
    ax.minorticks_off()
    ax.set_xlabel(r"$F_{ex}$")
    ax.set_ylabel(r"$d\ln\zeta/d\ln F_{ex}$")
    ax.legend(frameon=False, fontsize=5.5)
    save_figure(fig, "report_tilted")

# %%
write_generated("asymptote_table.tex", report.limit_table_text(study))
write_generated("asymptote_numbers.tex", NUMBERS.text(report.numbers(study)) if study.points else NUMBERS.placeholder())
print(report.numbers(study))
