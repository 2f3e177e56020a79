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
# depends: data/campaign/friction.csv data/campaign/correlators.csv
# outputs: paper/figures/fig3_friction_fit.pdf paper/generated/fig3_numbers.tex paper/generated/fig3_fits.tex
# outputs: paper/generated/fig3_dropped.tex

# %% [markdown]
# # Fig. 3: friction of the intruder, simulation vs schematic model
#
# Simulation points: our event-driven simulations at phi = 0.8, zeta0 = 1, T = 1 at F = 0,
# N = 1000 host particles (`data/campaign/friction.csv`, made by `make data`), error bars one
# standard error (batch means within runs, combined over seeds). Curves: the schematic model with
# nu_s = 1 + F^2 in the formulation the report justifies (`real-prefactor-abs`), at the (v_A, sigma)
# fitted to these friction data (solid, `report.claims.friction_fit`, weighted in log zeta) and at the paper's
# printed values (dotted). The fits to the correlators (`fit.campaign_fits`) are compared in the
# report.

# %%

import numpy as np

from microrheology import fit, mct
from microrheology.campaign import reader as campaign_data
from microrheology import paths
from microrheology.paths import DATA_DIR
from microrheology.plotting import figure, placeholder_figure, save_figure, write_generated
from microrheology.report import claims, latex

FRICTION = paths.FRICTION_TABLE
EPS_WORDS = {0.9: "Nine", 0.7: "Seven", 0.1: "One"}
FIT_MACROS = latex.MacroFile(tuple(f"FigThree{q}{w}" for w in EPS_WORDS.values() for q in ("VA", "Sigma")))
MAX_DRAWN_ERROR = 1.0  # points whose error exceeds their value are not drawn (they would cross the panel)
DROPPED = latex.MacroFile(("FigThreeDroppedForces", "FigThreeDroppedErrors"), {"FigThreeDroppedForces": "no force"},
                          "% no campaign data\n")
CORRELATORS = paths.CORRELATOR_TABLE
missing = [str(p.relative_to(DATA_DIR.parent)) for p in (FRICTION, CORRELATORS) if not p.exists()]
if missing:
    print("missing campaign data (run `make data`):", ", ".join(missing))
    placeholder_figure("fig3_friction_fit", "Fig. 3 (friction, simulation vs model)",
                       "no campaign data: make data")
    write_generated("fig3_numbers.tex", "% no campaign data\n")
    write_generated("fig3_fits.tex", FIT_MACROS.placeholder())
    write_generated("fig3_dropped.tex", DROPPED.placeholder())

# %%
if not missing:
    rows = campaign_data.read_table(FRICTION)
    forces_model = np.logspace(-1, np.log10(5000), 40)
    colors = {0.9: "C0", 0.7: "C1", 0.1: "C2"}
    fig = figure(2.8)
    ax = fig.add_subplot(111)
    lines, dropped = [], []
    friction_fits = {}
    for eps, c in colors.items():
        main = campaign_data.main_sweep(rows, eps)
        if not main:
            print(f"no campaign data for eps = {eps} yet")
            continue
        F, z, dz = claims.friction_points(main)
        drawn = dz <= MAX_DRAWN_ERROR * z
        dropped += [(f, e) for f, e in zip(F[~drawn], dz[~drawn] / z[~drawn])]
        ax.errorbar(F[drawn], z[drawn], yerr=dz[drawn], fmt="o", color=c, ms=3, capsize=1.5,
                    label=rf"$\varepsilon={eps}$")
        if (ff := claims.friction_fit(main, eps)) is not None:
            friction_fits[eps] = ff
        else:
            print(f"eps = {eps}: only {len(F)} forces simulated so far, no friction fit")
        for (v_A, sigma), ls in ((((ff.v_A, ff.sigma), "-"),) if eps in friction_fits else ()) + (
                (fit.PAPER_PARAMETERS[eps], ":"),):
            curve = mct.converged_friction_curve(sigma, v_A, forces_model, mct.FIGURE_CLOSURE,
                                                 mct.FIGURE_FORMULATION, rtol=1e-3, max_block_size=4096)
            ax.loglog(forces_model, curve.friction, ls, color=c, lw=0.9)
        if eps in friction_fits:
            lines.append(rf"$\varepsilon={eps}$: fitted $v_A={ff.v_A:.3g}$, $\sigma={ff.sigma:.3g}$ "
                         rf"(paper {fit.PAPER_PARAMETERS[eps][0]:g}, {fit.PAPER_PARAMETERS[eps][1]:g})")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(r"$F_{ex}$")
    ax.set_ylabel(r"$\zeta/\zeta_0$")
    ax.legend(frameon=False, loc="lower left")
    save_figure(fig, "fig3_friction_fit")
    print("\n".join(lines))
    rows_tex = [rf"{eps} & {ff.v_A:.3g} $\pm$ {ff.v_A_error:.2g} & {ff.sigma:.3g} $\pm$ {ff.sigma_error:.2g} & "
                rf"{ff.chi2_per_dof:.2g} & {fit.PAPER_PARAMETERS[eps][0]:g}, {fit.PAPER_PARAMETERS[eps][1]:g}\\"
                for eps, ff in friction_fits.items()]
    write_generated("fig3_numbers.tex", "% friction fits used in Fig. 3 (eps & v_A & sigma & chi2/dof & paper)\n"
                    + "\n".join(rows_tex) + "\n")
    # the fitted parameters of the solid curves, quoted in the caption of Fig. 3 (main.tex)
    write_generated("fig3_fits.tex", FIT_MACROS.text({f"FigThree{q}{word}": (
        f"{getattr(friction_fits[eps], attr):.3g}" if eps in friction_fits else "--")
        for eps, word in EPS_WORDS.items() for q, attr in (("VA", "v_A"), ("Sigma", "sigma"))}))
    forces = sorted({f for f, _ in dropped})
    write_generated("fig3_dropped.tex", DROPPED.text({
        "FigThreeDroppedForces": ("$F_{ex}=" + ", ".join(f"{f:g}" for f in forces) + "$") if forces else "no force",
        "FigThreeDroppedErrors": (f"{100 * min(e for _, e in dropped):.0f}--{100 * max(e for _, e in dropped):.0f}\\%"
                                  if dropped else "0\\%")}))
