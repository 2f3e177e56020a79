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
# depends: data/calibration/*.json benchmarks/event_costs.json
# outputs: paper/figures/simulation_validation.pdf paper/generated/simulation_numbers.tex
# outputs: paper/generated/simulation_henderson.tex paper/generated/event_costs.tex

# %% [markdown]
# # Validation of the event-driven simulator (report section "Event-driven simulation")
#
# Quick runs (about a minute in all) against exact results: Henderson's equation of state and the exact
# virial identity (elastic monodisperse disks), the homogeneous cooling law, a free particle with
# friction and driving, the kick-interval convergence of the intruder friction at F = 5000, the dilute
# intruder against the Boltzmann drag; plus the cached driving-temperature calibrations at phi = 0.8.
# The long versions are `make validate` (tests/test_sim_validation.py).

# %%
import json

import numpy as np

from microrheology.paths import calibration_dir
from microrheology.plotting import figure, save_figure, write_generated
from microrheology.report import event_costs, latex
from microrheology.report.references import (boltzmann_collision_rate, boltzmann_drag, cooling_slope,
                                             cooling_temperature, henderson, virial_collision_rate)
from microrheology.simulator import SimulationParameters, simulate


def run(**kw):
    return simulate(SimulationParameters(**kw), show_progress=False)


# %% Henderson EOS and the exact virial identity
rows = []
for phi in (0.3, 0.4, 0.5, 0.6):
    s = run(packing_fraction=phi, restitution=1.0, bare_friction=0.0, particles=400, small_fraction=1.0,
            intruder=False, duration=45.0 / phi, equilibration=5.0, seed=1).summary
    z = s["compressibility_factor"]
    omega_v = virial_collision_rate(z, s["temperature"])
    rows.append(dict(phi=phi, z=z, zh=henderson(phi), omega=s["collision_rate_per_particle"], omega_v=omega_v,
                     de=abs(s["energy_end"] / s["energy_start"] - 1), ov=s["max_overlap"], psi6=s["psi6"]))
    print(rows[-1])

# %% homogeneous cooling
eps_c, n_c = 0.9, 2000
r = run(packing_fraction=0.05, restitution=eps_c, bare_friction=0.0, particles=n_c, intruder=False,
        small_fraction=1.0, duration=60.0, equilibration=0.0, block_time=0.5, seed=4)
c = 2 * r.arrays["block_collisions"] / n_c
T = r.arrays["block_host_temperature_instant"]
sel = c <= 8.0
slope = np.polyfit(c[sel], np.log(T[sel]), 1)[0]
slope_exact = cooling_slope(eps_c)
print("cooling slope", slope, slope_exact)

# %% free particle (exact OU kicks; dt = 1 would show the 0.5 percent splitting bias without the correction)
free = run(packing_fraction=0.01, bare_friction=1.0, driving_temperature=1.5, pulling_force=200.0, particles=1,
           duration=20000.0, equilibration=20.0, kick_interval=1.0, block_time=10.0, seed=2).summary
print("free particle", free["intruder_velocity"], free["intruder_velocity_error"], free["intruder_vy_variance"])

# %% intruder friction at halved F = 5000: interval kick
halving = {}
for dt in (0.02, 0.01):
    halving[dt] = run(packing_fraction=0.8, restitution=0.9, driving_temperature=1.0, pulling_force=5000.0,
                      particles=300, duration=10.0, equilibration=3.0, seed=7, kick_interval=dt).summary
print({dt: (s["friction"], s["friction_error"]) for dt, s in halving.items()})

# %% dilute intruder against the Boltzmann drag (physics.md Sec. 2)
pd = SimulationParameters(packing_fraction=0.02, restitution=0.9, bare_friction=1.0, driving_temperature=1.0,
                          pulling_force=1000.0, particles=2000, duration=200.0, equilibration=5.0, seed=3)
dil = simulate(pd, show_progress=False).summary
zeta_b = boltzmann_drag(pd)
rate_b = boltzmann_collision_rate(pd, pd.pulling_force / dil["friction"])
rate_meas = dil["intruder_collisions"] / pd.duration
print("dilute", dil["friction"], dil["friction_error"], zeta_b, rate_meas, rate_b)

# %% dilute intruder: finite-size scan (the deficit shrinks with the box)
scan = {}
for n_ in (1000, 4000, 16000):
    q_ = SimulationParameters(packing_fraction=0.02, restitution=0.9, bare_friction=1.0, driving_temperature=1.0,
                              pulling_force=1000.0, particles=n_, duration=60.0, equilibration=5.0, seed=2)
    s_ = simulate(q_, show_progress=False).summary
    scan[n_] = (s_["friction"] / boltzmann_drag(q_), s_["friction_error"] / boltzmann_drag(q_), s_["temperature"])
print("dilute scan", scan)

# %% calibrations at phi=0.8
cal = {eps: json.loads(f.read_text()) if (f := calibration_dir() / f"phi0.8_eps{eps:g}_zeta1_xs0.5_dt0.02_tc1e-05.json")
       .exists() else None for eps in (0.9, 0.7, 0.1)}
print({e: (c_["driving_temperature"], c_["psi6"], c_["tc_fraction"]) for e, c_ in cal.items() if c_})

# %% figure: Z vs Henderson, cooling law
fig = figure(2.2, 6.8)
ax1 = fig.add_subplot(121)
ph = np.linspace(0.05, 0.65, 100)
ax1.plot(ph, henderson(ph), "k-", lw=1, label="Henderson")
ax1.plot([q["phi"] for q in rows], [q["z"] for q in rows], "o", ms=4, label="EDMD, $N=400$")
ax1.set_xlabel(r"$\varphi$")
ax1.set_ylabel(r"$Z = P/(nT)$")
ax1.legend(frameon=False)
ax2 = fig.add_subplot(122)
ax2.semilogy(c, T, ".", ms=2, label=r"EDMD, $\varepsilon=0.9$, $\varphi=0.05$")
ax2.semilogy(c, cooling_temperature(c, eps_c), "k-", lw=1, label=r"$e^{-(1-\varepsilon^2)c/2}$")
ax2.set_xlabel("collisions per particle $c$")
ax2.set_ylabel("$T/T_0$")
ax2.legend(frameon=False)
save_figure(fig, "simulation_validation")

# %% generated numbers
def fmt(x, d=3):
    return f"{x:.{d}f}"

tab = [f"{q['phi']:.1f} & {fmt(q['z'])} & {fmt(q['zh'])} & {100 * (q['z'] / q['zh'] - 1):+.2f}\\% & "
       f"{fmt(q['omega'])} & {fmt(q['omega_v'])} & {100 * (q['omega'] / q['omega_v'] - 1):+.2f}\\% \\\\" for q in rows]
write_generated("simulation_henderson.tex", latex.booktabs(
    "lllllll", r"$\varphi$ & $Z$ & Henderson & dev. & $\omega$ & $\omega_{\rm virial}$ & dev.", tab))
write_generated("event_costs.tex", event_costs.latex_table(event_costs.committed()))  # make bench measured them

macros = {
    "SimHendersonMaxDev": f"{100 * max(abs(q['z'] / q['zh'] - 1) for q in rows):.1f}",
    "SimVirialMaxDev": f"{100 * max(abs(q['omega'] / q['omega_v'] - 1) for q in rows):.2f}",
    "SimEnergyDrift": f"{max(q['de'] for q in rows):.0e}",
    "SimMaxOverlap":
        f"{max([q['ov'] for q in rows] + [s_['max_overlap'] for s_ in (halving[0.02], halving[0.01], dil)]):.0e}",
    "SimCoolingSlope": fmt(slope, 4), "SimCoolingExact": fmt(slope_exact, 4),
    "SimCoolingDev": f"{100 * (slope / slope_exact - 1):+.1f}",
    "SimFreeVelocity": fmt(free["intruder_velocity"], 2), "SimFreeVelocityErr": fmt(free["intruder_velocity_error"], 2),
    "SimFreeVarY": fmt(free["intruder_vy_variance"], 3),
    "SimHalvingZetaA": fmt(halving[0.02]["friction"], 1), "SimHalvingErrA": fmt(halving[0.02]["friction_error"], 1),
    "SimHalvingZetaB": fmt(halving[0.01]["friction"], 1), "SimHalvingErrB": fmt(halving[0.01]["friction_error"], 1),
    "SimDiluteZeta": fmt(dil["friction"], 2), "SimDiluteErr": fmt(dil["friction_error"], 2),
    "SimDiluteBoltzmann": fmt(zeta_b, 2), "SimDiluteRatio": fmt(dil["friction"] / zeta_b, 3),
    "SimDiluteHostT": fmt(dil["temperature"], 1), "SimDiluteRateRatio": fmt(rate_meas / rate_b, 3),
    "SimScanRatioA": fmt(scan[1000][0], 3), "SimScanErrA": fmt(scan[1000][1], 3), "SimScanTA": fmt(scan[1000][2], 0),
    "SimScanRatioB": fmt(scan[4000][0], 3), "SimScanErrB": fmt(scan[4000][1], 3), "SimScanTB": fmt(scan[4000][2], 0),
    "SimScanRatioC": fmt(scan[16000][0], 3), "SimScanErrC": fmt(scan[16000][1], 3), "SimScanTC": fmt(scan[16000][2], 0),
    "SimHalvingHostT": fmt(halving[0.02]["temperature"], 0),
}
for eps, name in ((0.9, "A"), (0.7, "B"), (0.1, "C")):
    cc = cal[eps]
    if cc is None:
        continue
    macros[f"SimTdr{name}"] = fmt(cc["driving_temperature"], 3)
    macros[f"SimTdrErr{name}"] = fmt(cc["uncertainty"], 3)
    macros[f"SimTdrEnskog{name}"] = fmt(cc["enskog_estimate"], 3)
    macros[f"SimPsiSix{name}"] = fmt(cc["psi6"], 3)
    macros[f"SimPsiSixLocal{name}"] = fmt(cc["psi6_local"], 3)
    macros[f"SimTcFraction{name}"] = f"{cc['tc_fraction']:.2g}"
text = latex.macros(macros, "% generated by analysis/simulation_validation.py\n")
write_generated("simulation_numbers.tex", text)
print(text)
