"""The pulled intruder: kick-interval convergence of the friction, dilute limit vs Boltzmann drag,
calibrated driving (T = 1 at F = 0), fluid host at phi = 0.8.

Boltzmann drag (physics.md Sec. 2, derived there): a fast intruder (speed V, radius R_0, mass M)
in a dilute host feels F_coll = kappa V^2, kappa = (4/3)(1 + eps) sum_a n_a mu_a (R_0 + R_a);
with bare friction F = zeta0 V + kappa V^2, so zeta/zeta0 = [1 + sqrt(1 + 4 kappa F/zeta0^2)]/2.
Enskog: n_a -> n_a g_0a (Jenkins-Mancini contact values).
"""
import math

import numpy as np
import pytest

from microrheology.report.references import boltzmann_drag as boltzmann_friction
from microrheology.simulator import SimulationParameters, simulate


def run(**kw):
    base = dict(packing_fraction=0.8, restitution=0.9, bare_friction=1.0, driving_temperature=1.0,
                force=5000.0, particles=300, duration=10.0, equilibration=3.0, seed=7)
    base.update(kw)
    return simulate(SimulationParameters(**base), show_progress=False).summary


def test_kick_interval_halving_at_large_force():
    """F = 5000 at phi = 0.8: halving dt does not move the friction beyond its error bar."""
    a = run(kick_interval=0.02)
    b = run(kick_interval=0.01)
    for s in (a, b):
        assert s["max_overlap"] < 1e-9
        assert s["intruder_collisions"] > 1000
        assert s["friction_error"] < 0.05 * s["friction"]
    diff = abs(a["friction"] - b["friction"])
    assert diff < 2 * math.hypot(a["friction_error"], b["friction_error"]), (a["friction"], b["friction"])


def test_dilute_intruder_against_boltzmann_drag():
    """phi = 0.02, F = 1000 (V ~ 150 >> host thermal speed): zeta within 10 percent of the Boltzmann drag.

    Measured (N = 2000, 200 time units, 4 seeds): phi = 0.02: zeta/zeta_B = 0.95, 0.96, 0.96, 1.03;
    phi = 0.05: 0.77-0.96. The intruder's collision rate is ~10 percent below n 2 sigma V at its
    measured speed (no collisions are missed: brute-force overlap checks every 0.002 find none): a
    finite-box effect (the intruder sweeps the periodic box faster than the frictional host refills its
    track); with N = 16000 at phi = 0.02 the ratio is 1.00-1.04 (slow validation). Short runs scatter by
    more than their batch-means error bars, hence 200 time units and a 10 percent criterion here.
    """
    p = SimulationParameters(packing_fraction=0.02, restitution=0.9, bare_friction=1.0, driving_temperature=1.0,
                             force=1000.0, particles=2000, duration=200.0, equilibration=5.0, seed=3)
    s = simulate(p, show_progress=False).summary
    zb = boltzmann_friction(p)
    assert s["max_overlap"] < 1e-9
    assert s["intruder_collisions"] > 100
    assert abs(s["friction"] / zb - 1) < 0.10, (s["friction"], s["friction_error"], zb)


def test_auto_driving_gives_unit_temperature_at_phi_08():
    """eps = 0.9, phi = 0.8, T_dr from the (cached) calibration: host T = 1 within 2 percent; host is a fluid.

    The grown packing relaxes slowly at phi = 0.8: after 4 time units T is still ~1.5 percent low,
    after 30 it is 1.00 with a packing-to-packing spread of 0.7 percent at N = 1000 (1.7 at N = 500).
    """
    s = run(driving_temperature="auto", force=0.0, particles=1000, duration=10.0, equilibration=30.0,
            seed=21)
    assert s["temperature"] == pytest.approx(1.0, rel=0.02)
    assert s["driving_temperature"] > 1.0
    assert s["psi6"] < 0.2            # global hexatic order of a fluid: O(1/sqrt(N)); crystal ~ 1
    assert s["psi6_local"] < 0.8      # local |psi6_j|: hexagonal crystal ~ 0.95
    assert s["max_overlap"] < 1e-9


def test_collision_partner_temperature_in_equilibrium_is_the_collision_weighted_value():
    """Elastic equilibrium, monodisperse host (m = 1) and the intruder (M = 4) at rest on average:
    a partner is sampled per collision, i.e. weighted by the relative speed |V - v| (2D hard
    disks; the equilibrium contact distribution is Maxwellian). With v = -(mu/m) u + eta
    (u = V - v, eta independent of u), <m |v|^2 |u|> / (2 <|u|>) gives exactly
    T_partner = T (m + 3 M / 2) / (m + M) = 1.4 T, not T: a check of the sampling, not of physics."""
    p = SimulationParameters(packing_fraction=0.5, restitution=1.0, bare_friction=0.0, force=0.0,
                             particles=300, small_fraction=1.0, duration=3000.0, equilibration=20.0, seed=11)
    s = simulate(p, show_progress=False).summary
    m, big_m = 1.0, 4.0
    expected = s["temperature"] * (m + 1.5 * big_m) / (m + big_m)
    print(f"partner T = {s['collision_partner_temperature']:.4f}, expected {expected:.4f}, "
          f"host T = {s['temperature']:.4f}, {s['intruder_collisions']} intruder collisions")
    assert s["intruder_collisions"] > 5000
    assert s["collision_partner_temperature"] == pytest.approx(expected, rel=0.04)
    assert abs(s["collision_partner_velocity"]) < 0.05
    # a snapshot window samples disks, not collisions: the host temperature itself
    print(f"ahead T = {s['ahead_temperature']:.4f} from {s['ahead_samples']} samples")
    assert s["ahead_samples"] > 1000
    assert s["ahead_temperature"] == pytest.approx(s["temperature"], rel=0.08)


def test_ahead_window_selects_the_disks_in_front_along_the_pull_with_periodic_images():
    from microrheology.simulator.measurements.ahead import AHEAD_START, ahead_sums

    L = 100.0
    pos = np.array([[1.0, 50.0],                    # intruder, near the box edge
                    [1.0 + AHEAD_START + 1, 50.0],  # ahead for F > 0
                    [99.0 - AHEAD_START, 52.0],     # ahead for F < 0 (behind for F > 0)
                    [1.0 + AHEAD_START + 1, 70.0],  # too far to the side
                    [1.0 + 2.0, 50.0]])             # the pushed layer, too close
    vel = np.array([[9.0, 0.0], [1.0, 2.0], [3.0, 0.0], [5.0, 5.0], [7.0, 7.0]])
    m = np.array([4.0, 1.0, 2.0, 1.0, 1.0])
    assert ahead_sums(pos, vel, m, 0, L, 10.0).tolist() == [1, 1.0, 1.0, 2.0, 5.0]
    assert ahead_sums(pos, vel, m, 0, L, -10.0).tolist() == [1, 2.0, 6.0, 0.0, 18.0]


def test_fresh_partner_rule_counts_a_disk_again_only_after_fresh_dt():
    """``events._partner_sample``: every hit enters the partner sums; a hit enters the fresh sums if
    the disk was never hit, or last hit at least FRESH_DT ago; every hit restamps the disk (stamp
    resolution 1/1024, rounded so that a disk is never fresh early)."""
    from microrheology.simulator import layout as S
    from microrheology.simulator.events import _partner_sample

    st = S.allocate(2, 1)
    P, I, par, ipar = st["P"], st["I"], st["par"], st["ipar"]
    P[1, S.M], P[1, S.VX], P[1, S.VY] = 2.0, 3.0, -1.0
    par[S.FRESH_DT] = 10.0
    for t, fresh in [(0.3, True), (10.2999, False), (20.4, True), (25.0, False), (34.99, False), (45.0, True)]:
        before = int(ipar[S.NFRESH])
        _partner_sample(1, t, P, I, par, ipar)
        assert int(ipar[S.NFRESH]) - before == int(fresh), t
    assert par[S.PSM] == 12.0 and par[S.PSMV2] == 6 * 2.0 * 10.0
    assert par[S.FSM] == 6.0 and par[S.FSMVX] == 3 * 6.0 and par[S.FSMVY] == -3 * 2.0
    assert par[S.FSMV2] == 3 * 20.0


def test_fresh_partners_in_a_dilute_host_exclude_the_rehits_and_are_still_hot():
    """A fast intruder in a dilute host hits again many disks it has just set moving (they fly
    ahead of it and slow down under the bare friction): the fresh partners exclude those, so they
    are fewer and cooler than all partners. They are still far hotter than the host (measured
    here: host T 2.3, partners 52, fresh partners 34, 86 % of the hits fresh; at N = 16000 the host
    is at 1.3 and the fresh partners at 47): disks set moving by the intruder's recoils, which
    no box size removes (report, dilute hosts)."""
    s = run(packing_fraction=0.05, force=250.0, particles=4000, duration=40.0, equilibration=5.0)
    print({k: s[k] for k in ("temperature", "collision_partner_temperature", "fresh_partner_temperature",
                             "fresh_partner_fraction", "intruder_collisions")})
    assert s["intruder_collisions"] > 100
    assert 0.5 < s["fresh_partner_fraction"] < 1.0
    assert s["fresh_partner_temperature"] < s["collision_partner_temperature"]
    assert s["fresh_partner_temperature"] > 5 * s["temperature"]
