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
# depends: data/campaign/correlators.csv
# outputs: paper/figures/fig2_correlators.pdf paper/figures/report_correlators.pdf paper/generated/fig2_numbers.tex

# %% [markdown]
# # Fig. 2: the intruder's density correlator, simulation vs schematic model
#
# phi = 0.8, eps = 0.9, F_ex = 1 and 250. Simulation (dashed): our event-driven runs,
# phi_s(q, t) = <exp(i q . (r(t) - r(0)))> at |q| = pi = 2 pi/(2 R_s) along F, averaged over time
# origins and seeds (`data/campaign/correlators.csv`). Model (solid): nu_s = 1 + F^2,
# formulation `real-prefactor-abs`, at the (v_A, sigma) fitted to these curves with model time =
# simulation time (the paper's procedure); thin dotted: the fit with a free time-scale factor.
# The paper's figure shows one real curve per force; we plot Re phi_s. The imaginary part (the
# drift phase) and the perpendicular q go to the report figure.

# %%
import numpy as np

from microrheology import fit
from microrheology import paths
from microrheology.plotting import figure, placeholder_figure, save_figure, write_generated
from microrheology.report import latex

CORRELATORS = paths.CORRELATOR_TABLE
EPS, FORCES = 0.9, (1.0, 250.0)
FITS = (("two-parameter", "Two"), ("time-scale", "Scaled"), ("perpendicular", "Perp"))
NUMBERS = latex.MacroFile(tuple(f"CorrFit{k}{q}" for _, k in FITS
                                for q in ("VA", "Sigma", "Scale", "RmsOne", "RmsTwoFifty")))
have_data = CORRELATORS.exists()
if not have_data:
    print("missing campaign data (run `make data`): data/campaign/correlators.csv")
    for name in ("fig2_correlators", "report_correlators"):
        placeholder_figure(name, "Fig. 2 (intruder correlators)", "no campaign data: make data")
    write_generated("fig2_numbers.tex", NUMBERS.placeholder())

# %%
if have_data:
    fits = fit.campaign_fits(CORRELATORS, restitutions=(EPS,))[EPS]
    par = fit.load_correlators(CORRELATORS, EPS, FORCES, fit.Q_ALONG_FORCE)
    perp = fit.load_correlators(CORRELATORS, EPS, FORCES, fit.Q_PERPENDICULAR)
    tt = np.logspace(-2, 3, 300)
    f2, f3 = fits["two-parameter"], fits["time-scale"]
    fig = figure(2.5)
    ax = fig.add_subplot(111)
    for F, c in zip(FORCES, ("C0", "C3")):
        t, re, _ = par[F]
        ax.semilogx(t, re, "--", color=c, label=rf"simulation $F_{{ex}}={F:g}$")
        ax.semilogx(tt, fit.model_correlator(tt, F, f2.v_A, f2.sigma), "-", color=c,
                    label=rf"model $F_{{ex}}={F:g}$")
        ax.semilogx(tt, fit.model_correlator(tt, F, f3.v_A, f3.sigma, time_scale=f3.time_scale), ":",
                    color=c, lw=0.7, label=rf"model, free time scale, $F_{{ex}}={F:g}$")
    ax.set_xlabel(r"$t$")
    ax.set_ylabel(r"Re $\phi_s(t)$")
    ax.set_xlim(1e-2, 1e3)
    ax.legend(frameon=False, fontsize=6)
    save_figure(fig, "fig2_correlators")

    # report figure: real and imaginary parts along F, and the perpendicular q
    fig = figure(2.6, width_in=6.8)
    axes = fig.subplots(1, 3, sharex=True)
    for F, c in zip(FORCES, ("C0", "C3")):
        t, re, im = par[F]
        tp, rep, imp = perp[F]
        sol_t = tt
        model = {"re": fit.model_correlator(sol_t, F, f2.v_A, f2.sigma)}
        axes[0].semilogx(t, re, "--", color=c, label=rf"$F={F:g}$")
        axes[0].semilogx(sol_t, model["re"], "-", color=c)
        axes[1].semilogx(t, im, "--", color=c)
        axes[2].semilogx(tp, rep, "--", color=c)
        axes[2].semilogx(sol_t, fit.model_correlator(sol_t, F, fits["perpendicular"].v_A,
                                                     fits["perpendicular"].sigma), "-", color=c)
    axes[0].set_title(r"Re $\phi_s$, $q\parallel F$", fontsize=7)
    axes[1].set_title(r"Im $\phi_s$, $q\parallel F$ (simulation)", fontsize=7)
    axes[2].set_title(r"Re $\phi_s$, $q\perp F$", fontsize=7)
    axes[0].legend(frameon=False)
    for a in axes:
        a.set_xlabel(r"$t$")
    save_figure(fig, "report_correlators")

    values = {}
    for name, k in FITS:
        f = fits[name]
        values.update({f"CorrFit{k}VA": f"{f.v_A:.3g}", f"CorrFit{k}Sigma": f"{f.sigma:.3g}",
                       f"CorrFit{k}Scale": f"{f.time_scale:.3g}", f"CorrFit{k}RmsOne": f"{f.rms_by_force[1.0]:.3f}",
                       f"CorrFit{k}RmsTwoFifty": f"{f.rms_by_force[250.0]:.3f}"})
        print(name, f.as_dict())
    write_generated("fig2_numbers.tex", NUMBERS.text(values))
