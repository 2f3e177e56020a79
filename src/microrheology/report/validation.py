"""The simulator's validation for the report (analysis/simulation_validation.py): quick runs against
exact results and what the report quotes from them. Henderson's equation of state and the exact
virial identity (elastic monodisperse disks), the homogeneous cooling law, a free particle with
friction and driving, the kick-interval convergence of the intruder friction at F = 5000, the dilute
intruder against the Boltzmann drag and its finite-size scan, and the cached driving-temperature
calibrations at phi = 0.8. Each check takes ``run`` (parameters -> a simulation result), so that
its reduction can be tested on synthetic results; the long versions are ``make validate``.
"""
from __future__ import annotations

import json
from pathlib import Path
from typing import Callable

import numpy as np

from microrheology.report import latex
from microrheology.report.references import (boltzmann_collision_rate, boltzmann_drag, cooling_slope, henderson,
                                             virial_collision_rate)
from microrheology.simulator import SimulationParameters, simulate

HENDERSON_PACKINGS = (0.3, 0.4, 0.5, 0.6)
COOLING_RESTITUTION, COOLING_PARTICLES = 0.9, 2000
#: the cooling law holds while the gas stays homogeneous: the fit stops at this many collisions per particle
COOLING_MAX_COLLISIONS = 8.0
KICK_INTERVALS = (0.02, 0.01)  # the intruder friction at F = 5000 with the kick interval halved
SCAN_SIZES = (1000, 4000, 16000)
CALIBRATED = (0.9, 0.7, 0.1)
CALIBRATION_NAMES = {0.9: "A", 0.7: "B", 0.1: "C"}  # macro suffixes (letters only)


def simulated(params: SimulationParameters):
    """The default ``run``: ``simulate`` without a progress bar."""
    return simulate(params, show_progress=False)


def henderson_rows(run: Callable = simulated) -> list[dict]:
    """Per packing fraction of HENDERSON_PACKINGS: the compressibility factor Z against Henderson's,
    the collision rate against the virial identity's, the energy drift, the largest overlap, psi6."""
    rows = []
    for phi in HENDERSON_PACKINGS:
        s = run(SimulationParameters(packing_fraction=phi, restitution=1.0, bare_friction=0.0, particles=400,
                                     small_fraction=1.0, intruder=False, duration=45.0 / phi, equilibration=5.0,
                                     seed=1)).summary
        z = s["compressibility_factor"]
        rows.append(dict(phi=phi, z=z, zh=henderson(phi), omega=s["collision_rate_per_particle"],
                         omega_v=virial_collision_rate(z, s["temperature"]),
                         de=abs(s["energy_end"] / s["energy_start"] - 1), ov=s["max_overlap"], psi6=s["psi6"]))
    return rows


def cooling(run: Callable = simulated) -> dict:
    """Homogeneous cooling: collisions per particle ``c``, the temperature ``T`` per block, the fitted
    slope of ln T against c up to COOLING_MAX_COLLISIONS and the exact one."""
    r = run(SimulationParameters(packing_fraction=0.05, restitution=COOLING_RESTITUTION, bare_friction=0.0,
                                 particles=COOLING_PARTICLES, intruder=False, small_fraction=1.0, duration=60.0,
                                 equilibration=0.0, block_time=0.5, seed=4))
    c = 2 * r.arrays["block_collisions"] / COOLING_PARTICLES
    T = r.arrays["block_host_temperature_instant"]
    sel = c <= COOLING_MAX_COLLISIONS
    return {"c": c, "T": T, "slope": float(np.polyfit(c[sel], np.log(T[sel]), 1)[0]),
            "exact": cooling_slope(COOLING_RESTITUTION)}


def free_particle(run: Callable = simulated) -> dict:
    """A free particle with friction and driving (exact OU kicks; dt = 1 would show the 0.5 percent
    splitting bias without the correction): its summary."""
    return run(SimulationParameters(packing_fraction=0.01, bare_friction=1.0, driving_temperature=1.5,
                                    force=200.0, particles=1, duration=20000.0, equilibration=20.0,
                                    kick_interval=1.0, block_time=10.0, seed=2)).summary


def halving(run: Callable = simulated) -> dict:
    """The intruder at F = 5000 per kick interval of KICK_INTERVALS: its summary."""
    return {dt: run(SimulationParameters(packing_fraction=0.8, restitution=0.9, driving_temperature=1.0,
                                         force=5000.0, particles=300, duration=10.0, equilibration=3.0,
                                         seed=7, kick_interval=dt)).summary for dt in KICK_INTERVALS}


def dilute(run: Callable = simulated) -> dict:
    """The dilute intruder (phi = 0.02, F = 1000) against the Boltzmann drag and collision rate."""
    p = SimulationParameters(packing_fraction=0.02, restitution=0.9, bare_friction=1.0, driving_temperature=1.0,
                             force=1000.0, particles=2000, duration=200.0, equilibration=5.0, seed=3)
    s = run(p).summary
    return {"summary": s, "boltzmann": boltzmann_drag(p),
            "rate_ratio": (s["intruder_collisions"] / p.duration) / boltzmann_collision_rate(p, p.force
                                                                                             / s["friction"])}


def dilute_scan(run: Callable = simulated) -> dict:
    """The dilute intruder per box size of SCAN_SIZES: (friction / Boltzmann drag, its error, host T)."""
    out = {}
    for n in SCAN_SIZES:
        q = SimulationParameters(packing_fraction=0.02, restitution=0.9, bare_friction=1.0, driving_temperature=1.0,
                                 force=1000.0, particles=n, duration=60.0, equilibration=5.0, seed=2)
        s = run(q).summary
        out[n] = (s["friction"] / boltzmann_drag(q), s["friction_error"] / boltzmann_drag(q), s["temperature"])
    return out


def calibrations(folder: Path) -> dict:
    """The cached driving-temperature calibrations at phi = 0.8 per eps of CALIBRATED (None if absent)."""
    files = {eps: folder / f"phi0.8_eps{eps:g}_zeta1_xs0.5_dt0.02_tc1e-05.json" for eps in CALIBRATED}
    return {eps: json.loads(f.read_text()) if f.exists() else None for eps, f in files.items()}


def fmt(x: float, d: int = 3) -> str:
    return f"{x:.{d}f}"


def henderson_table(rows: list[dict]) -> str:
    tab = [f"{q['phi']:.1f} & {fmt(q['z'])} & {fmt(q['zh'])} & {100 * (q['z'] / q['zh'] - 1):+.2f}\\% & "
           f"{fmt(q['omega'])} & {fmt(q['omega_v'])} & {100 * (q['omega'] / q['omega_v'] - 1):+.2f}\\% \\\\"
           for q in rows]
    return latex.booktabs("lllllll", r"$\varphi$ & $Z$ & Henderson & dev. & $\omega$ & $\omega_{\rm virial}$ & dev.",
                          tab)


def numbers(rows, cool, free, halved, dil, scan, cal) -> dict:
    """The macros of simulation_numbers.tex from the checks' results."""
    a, b = (halved[dt] for dt in KICK_INTERVALS)
    s = dil["summary"]
    out = {
        "SimHendersonMaxDev": f"{100 * max(abs(q['z'] / q['zh'] - 1) for q in rows):.1f}",
        "SimVirialMaxDev": f"{100 * max(abs(q['omega'] / q['omega_v'] - 1) for q in rows):.2f}",
        "SimEnergyDrift": f"{max(q['de'] for q in rows):.0e}",
        "SimMaxOverlap": f"{max([q['ov'] for q in rows] + [x['max_overlap'] for x in (a, b, s)]):.0e}",
        "SimCoolingSlope": fmt(cool["slope"], 4), "SimCoolingExact": fmt(cool["exact"], 4),
        "SimCoolingDev": f"{100 * (cool['slope'] / cool['exact'] - 1):+.1f}",
        "SimFreeVelocity": fmt(free["intruder_velocity"], 2),
        "SimFreeVelocityErr": fmt(free["intruder_velocity_error"], 2),
        "SimFreeVarY": fmt(free["intruder_vy_variance"], 3),
        "SimHalvingZetaA": fmt(a["friction"], 1), "SimHalvingErrA": fmt(a["friction_error"], 1),
        "SimHalvingZetaB": fmt(b["friction"], 1), "SimHalvingErrB": fmt(b["friction_error"], 1),
        "SimDiluteZeta": fmt(s["friction"], 2), "SimDiluteErr": fmt(s["friction_error"], 2),
        "SimDiluteBoltzmann": fmt(dil["boltzmann"], 2), "SimDiluteRatio": fmt(s["friction"] / dil["boltzmann"], 3),
        "SimDiluteHostT": fmt(s["temperature"], 1), "SimDiluteRateRatio": fmt(dil["rate_ratio"], 3),
    }
    for n, name in zip(SCAN_SIZES, "ABC"):
        out.update({f"SimScanRatio{name}": fmt(scan[n][0], 3), f"SimScanErr{name}": fmt(scan[n][1], 3),
                    f"SimScanT{name}": fmt(scan[n][2], 0)})
    out["SimHalvingHostT"] = fmt(a["temperature"], 0)
    for eps, name in CALIBRATION_NAMES.items():
        cc = cal.get(eps)
        if cc is None:
            continue
        out.update({f"SimTdr{name}": fmt(cc["driving_temperature"], 3), f"SimTdrErr{name}": fmt(cc["uncertainty"], 3),
                    f"SimTdrEnskog{name}": fmt(cc["enskog_estimate"], 3), f"SimPsiSix{name}": fmt(cc["psi6"], 3),
                    f"SimPsiSixLocal{name}": fmt(cc["psi6_local"], 3),
                    f"SimTcFraction{name}": f"{cc['tc_fraction']:.2g}"})
    return out
