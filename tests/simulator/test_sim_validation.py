"""Long validations of the simulator (``make validate``; pytest -m slow). Each prints its numbers."""
import math

import numpy as np
import pytest

from microrheology.report.references import boltzmann_drag as boltzmann_friction, henderson
from microrheology.simulator import SimulationParameters, simulate

pytestmark = pytest.mark.slow


@pytest.mark.parametrize("phi", [0.3, 0.4, 0.5, 0.6])
def test_henderson_and_virial_identity_large(phi):
    p = SimulationParameters(packing_fraction=phi, restitution=1.0, bare_friction=0.0, particles=2000,
                             small_fraction=1.0, intruder=False, duration=60.0 * 0.6 / phi, equilibration=10.0, seed=5)
    s = simulate(p, show_progress=False).summary
    z = s["compressibility_factor"]
    omega_v = 4 / math.sqrt(math.pi) * (z - 1) * math.sqrt(s["temperature"]) / 2
    print(f"phi={phi}: Z={z:.4f} Henderson={henderson(phi):.4f} ({z / henderson(phi) - 1:+.2%}); "
          f"omega={s['collision_rate_per_particle']:.4f} virial={omega_v:.4f} "
          f"({s['collision_rate_per_particle'] / omega_v - 1:+.3%}); psi6={s['psi6']:.3f}")
    assert abs(z / henderson(phi) - 1) < 0.02
    assert abs(s["collision_rate_per_particle"] / omega_v - 1) < 0.01
    assert s["energy_end"] == pytest.approx(s["energy_start"], rel=1e-11)
    assert s["max_overlap"] < 1e-9


@pytest.mark.parametrize("eps", [0.9, 0.7, 0.1])
def test_auto_driving_unit_temperature(eps):
    p = SimulationParameters(packing_fraction=0.8, restitution=eps, force=0.0, particles=2000, intruder=False,
                             duration=40.0, equilibration=50.0, seed=31)
    s = simulate(p, show_progress=False).summary
    print(f"eps={eps}: T_dr={s['driving_temperature']:.4f} T={s['temperature']:.4f}+-{s['temperature_error']:.4f} "
          f"psi6={s['psi6']:.3f} psi6_local={s['psi6_local']:.3f} tc_fraction={s['tc_fraction']:.4f} "
          f"omega={s['collision_rate_per_particle']:.2f}")
    assert s["temperature"] == pytest.approx(1.0, rel=0.02)
    assert s["psi6"] < 0.2
    assert s["max_overlap"] < 1e-9


# F = 1 runs at phi = 0.2 with a fixed driving temperature: at phi = 0.8 the friction error bar at
# F = 1 exceeds 100 percent even after 600 time units (the test could not fail), while at phi = 0.2
# 4000 time units give ~5 percent, and kicks outnumber collisions ~200 : 1 there, so the kick
# discretisation matters most. F = 5000 runs at phi = 0.8 (calibrated driving).
# Three seeds per kick interval, pooled, compared at 3 sigma: one seed per interval at 2 sigma
# failed by chance (seed 41 after a round-off change of the engine: 2.514 +- 0.105 vs
# 2.815 +- 0.095, 2.1 sigma), while seven seeds gave 2.636 +- 0.042 vs 2.680 +- 0.034 (0.8 sigma),
# with a seed scatter equal to the per-run error bars. The pooled test resolves ~0.27 (10 percent)
# at F = 1, as the single-seed 2-sigma test did, with a false-alarm rate of 0.3 instead of 5 percent.
HALVING_SEEDS = (41, 42, 43)


@pytest.mark.parametrize("force,phi,n,duration,driving", [(1.0, 0.2, 200, 4000.0, 1.0),
                                                          (5000.0, 0.8, 2000, 20.0, "auto")])
def test_kick_interval_halving(force, phi, n, duration, driving):
    res = {}
    for dt in (0.02, 0.01):
        runs = []
        for seed in HALVING_SEEDS:
            p = SimulationParameters(packing_fraction=phi, restitution=0.9, force=force, particles=n,
                                     driving_temperature=driving, duration=duration, equilibration=10.0,
                                     seed=seed, kick_interval=dt)
            runs.append(simulate(p, show_progress=False).summary)
        zeta = sum(s["friction"] for s in runs) / len(runs)
        err = math.sqrt(sum(s["friction_error"] ** 2 for s in runs)) / len(runs)
        res[dt] = (zeta, err, [s["friction"] for s in runs])
    (a, ea, za), (b, eb, zb) = res[0.02], res[0.01]
    print(f"F={force} phi={phi}: zeta(dt=0.02)={a:.3f}+-{ea:.3f} {za} zeta(dt=0.01)={b:.3f}+-{eb:.3f} {zb}")
    for z, e in ((a, ea), (b, eb)):
        assert e < 0.05 * z  # the comparison must be able to fail
    assert abs(a - b) < 3 * math.hypot(ea, eb)


def test_dilute_intruder_boltzmann_large_host():
    """phi = 0.02, F = 1000, N = 16000 (two seeds): zeta within 5 percent of the Boltzmann drag.

    Smaller hosts fall short (finite box: the intruder sweeps the box faster than the frictional host
    refills its track, and heats the host): measured zeta/zeta_B at phi = 0.05, N = 2000 was 0.77-0.96
    depending on seed and run length; at phi = 0.02 it rises from ~0.95-0.99 (N = 1000) to 1.00-1.04
    (N = 16000).
    """
    ratios = []
    for seed in (2, 3):
        p = SimulationParameters(packing_fraction=0.02, restitution=0.9, bare_friction=1.0, driving_temperature=1.0,
                                 force=1000.0, particles=16000, duration=60.0, equilibration=5.0, seed=seed)
        s = simulate(p, show_progress=False).summary
        ratios.append(s["friction"] / boltzmann_friction(p))
        print(f"dilute phi=0.02 N=16000 seed={seed}: zeta={s['friction']:.3f}+-{s['friction_error']:.3f} "
              f"Boltzmann={boltzmann_friction(p):.3f} ratio={ratios[-1]:.4f} host T={s['temperature']:.2f}")
        assert s["max_overlap"] < 1e-9
    assert abs(np.mean(ratios) - 1) < 0.05


def test_homogeneous_cooling_large():
    eps, n = 0.9, 10000
    p = SimulationParameters(packing_fraction=0.05, restitution=eps, bare_friction=0.0, particles=n, intruder=False,
                             small_fraction=1.0, duration=60.0, equilibration=0.0, block_time=0.5, seed=8)
    r = simulate(p, show_progress=False)
    c = 2 * r.arrays["block_collisions"] / n
    T = r.arrays["block_host_temperature_instant"]
    sel = c <= 8.0
    slope = np.polyfit(c[sel], np.log(T[sel]), 1)[0]
    print(f"cooling: slope={slope:.5f} exact={-(1 - eps**2) / 2:.5f} ({slope / (-(1 - eps**2) / 2) - 1:+.2%})")
    assert slope == pytest.approx(-(1 - eps**2) / 2, rel=0.02)
