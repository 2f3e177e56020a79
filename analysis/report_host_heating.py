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
# outputs: paper/generated/host_heating_table.tex paper/generated/host_heating_numbers.tex

# %% [markdown]
# # How large a box keeps the host at T = 1? (report section "Large forces")
#
# The energy balance (`microrheology.large_force`, module docstring) bounds the box's excess
# temperature by V (F - zeta0 V) / (2 zeta0 N <1/m>). First a check of the bound on every
# committed run with F >= 250 (the ratio measured / bound must be <= 1; it is largest in the dilute
# hosts, where the collisions lose least). Then, for the dilute hosts of the `density` sweep
# (phi = 0.05, 0.2, eps = 0.9, N = 1000), the number of disks that keeps the bound within 10 % of
# T = 1, the run length for a 1 % friction error, and what such a run costs at the committed
# campaign's cost model (`simulator.cost`: events x seconds per event; growth and measurement).

# %%

from microrheology import large_force as lf
from microrheology import paths
from microrheology.plotting import write_generated
from microrheology.campaign import reader as campaign_data
from microrheology.report import latex

FRICTION = paths.FRICTION_TABLE
NUMBERS = latex.MacroFile(("HHDiluteRatioLow", "HHDiluteRatioHigh", "HHMaxRatio", "HHAffordable"),
                          {"HHAffordable": "(no campaign data)"})
rows = campaign_data.read_table(FRICTION) if FRICTION.exists() else []
check = lf.heating_check(rows)

# %%
if check:
    print("largest ratio measured/bound:", check.largest, "dilute:", check.dilute_low, check.dilute_high)

# %%
if check:
    points = lf.heated_rows(rows, packing_fractions=campaign_data.DILUTE_HOST.packing_fractions,
                            restitution=campaign_data.REFERENCE_RESTITUTION,
                            particles=campaign_data.FULL.particles, bare_friction=campaign_data.BARE_FRICTION)
    plan = lf.host_size_plan(points, excess=0.1, target_error=0.01)
    lines = [f"{p['packing_fraction']:g} & {p['force']:g} & {p['friction']:.3g} & ${latex.sci(p['size'])}$ & "
             f"{p['duration']:.0f} & {latex.sig(p['cpu_hours'], 2)}\\\\" for p in plan]
    write_generated("host_heating_table.tex", latex.booktabs(
        "llllll", r"$\varphi$ & $F_{ex}$ & $\zeta$ ($N=1000$) & $N$ for $T\le1.1$ & time units for 1\% & CPU h",
        lines))
    top = lf.largest_affordable(plan)
    write_generated("host_heating_numbers.tex", NUMBERS.text({
        "HHDiluteRatioLow": f"{check.dilute_low:.2f}", "HHDiluteRatioHigh": f"{check.dilute_high:.2f}",
        "HHMaxRatio": f"{check.largest:.2f}",
        "HHAffordable": (rf"up to $F_{{ex}}={top['force']:g}$ ($N\approx{latex.sci(top['size'])}$, "
                         rf"{latex.sig(top['cpu_hours'], 2)} CPU hours)" if top else "at none of the"
                                                                                     " forces of the table")}))
    for p in plan:
        print(p)
else:
    write_generated("host_heating_table.tex", latex.NO_DATA)
    write_generated("host_heating_numbers.tex", NUMBERS.placeholder())
