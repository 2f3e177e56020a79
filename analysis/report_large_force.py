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
# outputs: paper/figures/report_large_force.pdf paper/figures/report_large_force_exponent.pdf paper/generated/large_force_table.tex paper/generated/large_force_numbers.tex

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
from microrheology.campaign import plan as campaign_plan, tables
from microrheology.report import claims, latex
from microrheology.report.references import boltzmann_drag
from microrheology.simulator import SimulationParameters
from microrheology.system import HOST_RADII, M_INTRUDER, R_INTRUDER, host_number_densities

FRICTION = FRICTION_TABLE
NUMBERS = latex.MacroFile(("LFRuns", "LFSizes", "LFLimits", "LFConsistent", "LFExpTop", "LFExpTopErr",
                           "LFAheadTop", "LFTempTop", "LFSpreadRaw", "LFSpreadBox", "LFSpreadAhead", "LFJustified",
                           "LFJustifiedTop", "LFMegabytes", "LFSetUpShare",
                           "LFLnForce", "LFLnSizes", "LFLnSlope", "LFLnSlopeErr", "LFLnChi"))
rows = tables.read_table(FRICTION) if FRICTION.exists() else []
lf_keys = {t.key() for t in campaign_plan.plan()["large_force"]}
table = {eps: lf.limit_table(rows, eps) for eps in (0.9, 0.1)}
big = [t for eps in table for t in table[eps] if max(t["sizes"]) > 1000]
if not big:
    print("no large-force runs beyond N = 1000 yet (make data SWEEPS=large_force)")
    for name in ("report_large_force", "report_large_force_exponent"):
        placeholder_figure(name, "large forces vs N", "make data SWEEPS=large_force")
    write_generated("large_force_table.tex", "no large-force data\n")
    write_generated("large_force_numbers.tex", NUMBERS.placeholder())

# %%
MARK = {1000: "o", 4000: "s", 16000: "^", 64000: "D"}
if big:
    fig = figure(4.6)
    forces = np.logspace(np.log10(200), np.log10(25000), 60)
    dens = host_number_densities(0.8)
    l0 = kinetic.free_path(dens, R_INTRUDER, list(HOST_RADII))
    for k, eps in enumerate((0.9, 0.1)):
        ax = fig.add_subplot(2, 1, k + 1)
        for n, m in MARK.items():
            pts = [(t["force"], t["friction"][i], t["error"][i]) for t in table[eps] for i, s in
                   enumerate(t["sizes"]) if s == n]
            if pts:
                f, z, e = map(np.array, zip(*pts))
                ax.errorbar(f, z, e, fmt=m, ms=3, mfc="none", label=f"$N={n}$")
        # only the justified limits: a 1/N line that fails its chi^2 test is no limit (the table lists it)
        lim = [(t["force"], t["justified"].intercept, t["justified"].intercept_error) for t in table[eps] if t["justified"]]
        if lim:
            ax.errorbar(*map(np.array, zip(*lim)), fmt="k*-", ms=5, lw=0.8, label=r"$N\to\infty$, justified limit")
        for enskog, style, name in ((True, "C3--", "Enskog"), (False, "C5-.", "Boltzmann")):
            ax.loglog(forces, [boltzmann_drag(SimulationParameters(packing_fraction=0.8, restitution=eps, pulling_force=F),
                                              enskog=enskog) for F in forces], style, lw=0.8, label=f"{name} drag, cold host")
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
    for eps, c in ((0.9, "C0"), (0.1, "C2")):
        for n, m in MARK.items():
            pts = [(t["force"], t["friction"][t["sizes"].index(n)], t["error"][t["sizes"].index(n)])
                   for t in table[eps] if n in t["sizes"]]
            if len(pts) >= 2:
                x, s, e = lf.local_exponent(*map(np.array, zip(*pts)))
                ax.errorbar(x, s, e, fmt=m, color=c, ms=3, mfc="none", lw=0.6,
                            label=rf"$\varepsilon={eps}$, $N={n}$")
        lim = [(t["force"], t["justified"].intercept, t["justified"].intercept_error) for t in table[eps] if t["justified"]]
        if len(lim) >= 2:
            x, s, e = lf.local_exponent(*map(np.array, zip(*lim)))
            ax.errorbar(x, s, e, fmt="*-", color=c, ms=5, lw=0.9, label=rf"$\varepsilon={eps}$, justified limit")
    ax.axhline(0.5, color="0.5", ls="--", lw=0.8)
    ax.set_xscale("log")
    ax.set_xlabel(r"$F_{ex}$")
    ax.set_ylabel(r"$d\ln\zeta/d\ln F_{ex}$")
    ax.legend(frameon=False, fontsize=5, ncol=2)
    save_figure(fig, "report_large_force_exponent")

# %% [markdown]
# Table: friction at each N, the 1/N limit with its error, chi^2 and the z-score of the largest box against it,
# whether the limit is justified (`large_force.justified_limit`); numbers quoted in the report.

# %%
if big:
    lines, limits, consistent = [], 0, 0
    for eps in (0.9, 0.1):
        for t in table[eps]:
            at = "; ".join(f"{n}: {latex.value_error(z, e)}" for n, z, e in zip(t["sizes"], t["friction"], t["error"]))
            L = t["limit"]
            tested = L is not None and L.dof >= 1  # two sizes fix the line exactly: nothing to test
            limits += tested
            consistent += bool(tested and L.consistent)
            chi2 = "/".join(f"{f.chi2:.1f}" for f in t["forms"].values() if f is not None)
            lim = (f"{latex.value_error(L.intercept, L.intercept_error)} & "
                   + (f"{chi2} ({L.dof}) & {L.z_smallest_x:+.1f}" if tested else "-- & --") if L else "-- & -- & --")
            lines.append(rf"{eps} & {t['force']:g} & {at} & {lim} & {'yes' if t['justified'] else 'no'}\\")
    write_generated("large_force_table.tex", latex.longtable(
        "llp{5.2cm}llll", r"$\varepsilon$ & $F_{ex}$ & $N$: $\zeta$ & $\zeta_\infty$ ($1/N$) & $\chi^2$ ($1/N$, $T-1$, $\sqrt T-1$; dof) & $z$ & just.", lines))
    top = max((t for t in table[0.9]), key=lambda t: (max(t["sizes"]), t["force"]))
    largest = max(top["sizes"])
    pts = [(t["force"], t["friction"][t["sizes"].index(largest)], t["error"][t["sizes"].index(largest)])
           for t in table[0.9] if largest in t["sizes"]]
    _, s, e = lf.local_exponent(*map(np.array, zip(*pts))) if len(pts) >= 2 else ([np.nan], [np.nan], [np.nan])
    i = top["sizes"].index(largest)

    def spread(temperature):  # eps = 0.9 runs of each N mapped onto T = 1 (hard-disk scaling)
        curves = []
        for n in MARK:
            sel = [(t["force"], t["friction"][k], temperature(t, k)) for t in table[0.9]
                   for k, s in enumerate(t["sizes"]) if s == n and np.isfinite(temperature(t, k))]
            if len(sel) >= 2:
                curves.append(lf.heated_host_scaling(*map(np.array, zip(*sel))))
        return f"{100 * lf.collapse_spread(curves):.0f}" if len(curves) >= 2 else "--"
    ln, fit = lf.log_size_fit(table[0.9]) or (None, None)  # the force with no limit and most sizes, vs ln N
    ln_numbers = ({"LFLnForce": f"{ln['force']:g}", "LFLnSizes": ", ".join(map(str, ln["sizes"])),
                   "LFLnSlope": f"{fit.slope:.1f}", "LFLnSlopeErr": f"{fit.slope_error:.1f}", "LFLnChi": f"{fit.chi2:.1f}/{fit.dof}"}
                  if fit else dict.fromkeys(NUMBERS.names[-5:], "--"))
    write_generated("large_force_numbers.tex", NUMBERS.text({
        "LFRuns": sum(len(t["sizes"]) for eps in table for t in table[eps]),
        "LFSizes": ", ".join(str(n) for n in sorted({n for eps in table for t in table[eps] for n in t["sizes"]})),
        "LFLimits": limits, "LFConsistent": consistent, "LFExpTop": f"{s[-1]:.2f}", "LFExpTopErr": f"{e[-1]:.2f}",
        "LFAheadTop": f"{top['ahead_temperature'][i]:.3g}", "LFTempTop": f"{top['temperature'][i]:.3g}",
        "LFSpreadRaw": spread(lambda t, k: 1.0), "LFSpreadBox": spread(lambda t, k: t["temperature"][k]),
        "LFSpreadAhead": spread(lambda t, k: t["ahead_temperature"][k]),
        "LFJustified": sum(bool(t["justified"]) for eps in table for t in table[eps]),
        "LFJustifiedTop": f"{max([t['force'] for t in table[0.9] if t['justified']] or [0]):g}",
        "LFMegabytes": f"{sum(f.stat().st_size for t in campaign_plan.plan()['large_force'] for f in FULL_CACHE.glob(t.key() + '.*')) / 1e6:.1f}",
        "LFSetUpShare": f"{100 * lf.set_up_share([r for r in claims.campaign_records() if r['key'] in lf_keys]):.0f}",
        **ln_numbers}))
