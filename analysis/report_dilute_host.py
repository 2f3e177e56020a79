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
# outputs: paper/figures/report_dilute_host.pdf paper/generated/dilute_host_table.tex paper/generated/dilute_host_numbers.tex

# %% [markdown]
# # Dilute hosts in growing boxes (report section "Large forces")
#
# At phi = 0.05 and 0.2 the `density` sweep's N = 1000 boxes heat to T ~ 6 ... 600 under the
# pull. The `dilute_host` sweep repeats eps = 0.9, F = 250 ... 20000 at N = 4000, 16000 and
# 64000; `microrheology.large_force` gives the N -> infinity limit where the data justify one
# (else the largest box stands for it, `best_estimate`), and the three low-density theories of
# a fast intruder in a cold host (`report.references.cold_host_frictions`: the paper's kinetic
# theory, the Boltzmann and the Enskog drag) are drawn for the far-field host at T = 1.
# Temperatures per run: the box average, the intruder's collision partners, and its "fresh"
# partners (not hit by it within 8 m_b / zeta0).

# %%
import numpy as np

from microrheology import large_force as lf
from microrheology.campaign import plan as campaign_plan, tables
from microrheology import paths
from microrheology.paths import FULL_CACHE
from microrheology.plotting import figure, placeholder_figure, save_figure, write_generated
from microrheology.report import claims, latex
from microrheology.report.references import cold_host_frictions, collision_rate_ratio
from microrheology.simulator import SimulationParameters

FRICTION = paths.FRICTION_TABLE
PHIS = claims.DILUTE_PACKING_FRACTIONS
NUMBERS = latex.MacroFile(("DHRuns", "DHSizes", "DHJustified", "DHTempLow", "DHTempHigh", "DHFreshLow",
                           "DHFreshHigh", "DHEnskogLow", "DHEnskogHigh", "DHKineticLow", "DHKineticHigh",
                           "DHRateLow", "DHRateHigh", "DHUndisturbed", "DHCpuHours", "DHMegabytes"))
rows = tables.read_table(FRICTION) if FRICTION.exists() else []
table = {phi: lf.limit_table(rows, 0.9, packing_fraction=phi) for phi in PHIS}
big = [t for phi in PHIS for t in table[phi] if max(t["sizes"]) > campaign_plan.FULL.particles]
if not big:
    print("no dilute-host runs beyond N = 1000 yet (make data SWEEPS=dilute_host)")
    placeholder_figure("report_dilute_host", "dilute hosts vs N", "make data SWEEPS=dilute_host")
    write_generated("dilute_host_table.tex", "no dilute-host data\n")
    write_generated("dilute_host_numbers.tex", NUMBERS.placeholder())


def theories(phi, forces, n=64000):
    """The cold-host theories at each force (the box's densities at N = n)."""
    out = [cold_host_frictions(SimulationParameters(packing_fraction=phi, restitution=0.9, pulling_force=f,
                                                    particles=n)) for f in forces]
    return {k: np.array([o[k] for o in out]) for k in out[0]}


# %%
MARK = {1000: "o", 4000: "s", 16000: "^", 64000: "D"}
if big:
    fig = figure(4.6)
    forces = np.logspace(np.log10(200), np.log10(25000), 50)
    for k, phi in enumerate(PHIS):
        ax = fig.add_subplot(2, 1, k + 1)
        for n, m in MARK.items():
            pts = [(t["force"], t["friction"][i], t["error"][i]) for t in table[phi]
                   for i, s in enumerate(t["sizes"]) if s == n]
            if pts:
                ax.errorbar(*map(np.array, zip(*pts)), fmt=m, ms=3, mfc="none", label=f"$N={n}$")
        best = [(t["force"], *lf.best_estimate(t)) for t in table[phi] if len(t["sizes"]) >= 2]
        for kind, fmt, lab in ((True, "k*", r"$N\to\infty$ (justified)"), (False, "kx", "largest box (no limit)")):
            sel = [(f, v, e) for f, v, e, what in best if (what == "limit") == kind]
            if sel:
                ax.errorbar(*map(np.array, zip(*sel)), fmt=fmt, ms=5, label=lab)
        th = theories(phi, forces)
        for (name, curve), style in zip(th.items(), ("C7:", "C0--", "C3-")):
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
# (`references.collision_rate_ratio`, run records); on the largest box's line the estimate for
# N -> infinity and its ratio to the Enskog drag and to the paper's kinetic theory.

# %%
if big:
    keys = {t.key() for t in campaign_plan.plan()["dilute_host"]}
    records = claims.campaign_records()
    meet = {}
    for r in records:
        p = r["parameters"]
        if p["packing_fraction"] in PHIS and p["restitution"] == 0.9 and p["bare_friction"] == 1.0:
            meet.setdefault((p["packing_fraction"], p["pulling_force"], p["particles"]), []).append(
                collision_rate_ratio(p, r["summary"]))
    lines, enskog, kt, fresh, temps, ratios, undisturbed = [], [], [], [], [], [], []
    for phi in PHIS:
        for t in table[phi]:
            th = {k: v[0] for k, v in theories(phi, [t["force"]], max(t["sizes"])).items()}
            value, error, what = lf.best_estimate(t)
            what = what if what == "limit" else f"${what}$"
            enskog.append(value / th["Enskog"])
            kt.append(value / th["kinetic theory"])
            k = int(np.argmax(t["sizes"]))
            fresh.append(t["fresh_partner_temperature"][k])
            temps.append(t["temperature"][k])
            for i, n in enumerate(t["sizes"]):
                ratio = float(np.mean(meet.get((phi, t["force"], n), [np.nan])))
                ratios.append(ratio)
                if i == k and ratio >= 0.9:  # the largest box meets an undisturbed host's rate
                    undisturbed.append(rf"$\varphi={phi:g}$, $F_{{ex}}={t['force']:g}$: "
                                       rf"{value / th['Boltzmann']:.2f}, {value / th['Enskog']:.2f}")
                tail = (rf"{latex.value_error(value, error)} ({what}) & {value / th['Enskog']:.2f} & "
                        rf"{value / th['kinetic theory']:.2f}" if i == k else "& &")
                lines.append(rf"{phi:g} & {t['force']:g} & {n} & {latex.value_error(t['friction'][i], t['error'][i])} & "
                             rf"{latex.sig(t['temperature'][i])} & {latex.sig(t['fresh_partner_temperature'][i])} & {latex.sig(ratio, 2)} & "
                             rf"{tail}\\")
    write_generated("dilute_host_table.tex", latex.longtable(
        "llllllllll", r"$\varphi$ & $F_{ex}$ & $N$ & $\zeta$ & $T$ & $T_{\rm fresh}$ & $\nu/\nu_B$ & "
        r"$\zeta_\infty$ & /Enskog & /KT", lines))
    records = [r for r in records if r["key"] in keys]
    fresh = [x for x in fresh if np.isfinite(x)]
    write_generated("dilute_host_numbers.tex", NUMBERS.text({
        "DHRuns": len(records), "DHSizes": ", ".join(str(n) for n in sorted({n for t in big for n in t["sizes"]})),
        "DHJustified": sum(bool(t["justified"]) for phi in PHIS for t in table[phi]),
        "DHTempLow": latex.sig(min(temps)), "DHTempHigh": latex.sig(max(temps)),
        "DHFreshLow": latex.sig(min(fresh)) if fresh else "--", "DHFreshHigh": latex.sig(max(fresh)) if fresh else "--",
        "DHEnskogLow": f"{min(enskog):.2f}", "DHEnskogHigh": f"{max(enskog):.2f}",
        "DHKineticLow": f"{min(kt):.2f}", "DHKineticHigh": f"{max(kt):.2f}",
        "DHRateLow": f"{np.nanmin(ratios):.2f}", "DHRateHigh": f"{np.nanmax(ratios):.2f}",
        "DHUndisturbed": "; ".join(undisturbed) or "none",
        "DHCpuHours": f"{sum(r['wall_seconds'] for r in records) / 3600:.2f}",
        "DHMegabytes": f"{sum(f.stat().st_size for k in keys for f in FULL_CACHE.glob(k + '.*')) / 1e6:.1f}"}))
    print("\n".join(lines))
