"""Friction, driving, restitution: free particle, homogeneous cooling, determinism, bad input."""
import math

import numpy as np
import pytest

from microrheology.simulator import SimulationParameters, simulate


def free_particle(force, kick_interval, duration=20000.0, seed=2):
    p = SimulationParameters(packing_fraction=0.01, restitution=0.9, bare_friction=1.0, driving_temperature=1.5,
                             force=force, particles=1, intruder=True, duration=duration,
                             equilibration=20.0, kick_interval=kick_interval, block_time=10.0, seed=seed)
    return simulate(p, show_progress=False).summary


@pytest.mark.parametrize("force,dt", [(0.0, 0.02), (3.0, 0.02), (-3.0, 0.02), (200.0, 1.0)])
def test_free_particle_mean_velocity_and_temperature(force, dt):
    """<v> = F/zeta0 and <v_x^2> - <v_x>^2 = T_dr/m_0 for any kick interval (the kicks are exact).

    dt = 1 (zeta0 dt/m_0 = 1/4) would bias <v> by x^2/12 = 0.5 percent (= 1.0 at F = 200, 30 error
    bars) without the drift correction of the kick (driving.py).
    The velocity variance is exact at kick times; the time average adds the sawtooth of the exact
    parabolic flight between kicks, (F dt/m_0)^2/12 (exact for this scheme: 208.3 at F = 200, dt = 1;
    3e-4 at F = 3, dt = 0.02). In a dense host the collisions, not the bare friction, carry the
    drag, and the sawtooth amplitude is the bare-friction loss zeta0 v dt/m_0 instead.
    """
    s = free_particle(force, dt)
    # statistical error of a variance estimated from an OU series of duration D: sqrt(2 tau_c/D)
    rel = 4 * math.sqrt(2 * 4.0 / s["simulated_time"])
    v, err = s["intruder_velocity"], s["intruder_velocity_error"]
    assert abs(v - force / 1.0) < 4 * err, (v, err)
    assert err < 0.1
    assert s["intruder_vx_variance"] == pytest.approx(1.5 / 4.0 + (force * dt / 4.0) ** 2 / 12, rel=rel)
    assert s["intruder_vy_variance"] == pytest.approx(1.5 / 4.0, rel=rel)
    assert s["collisions"] == 0


def test_homogeneous_cooling_law():
    """No driving, no friction: T(c) = T0 exp(-(1 - eps^2) c/2), c = collisions per particle (dilute)."""
    eps = 0.9
    n = 2000
    p = SimulationParameters(packing_fraction=0.05, restitution=eps, bare_friction=0.0, particles=n,
                             intruder=False, small_fraction=1.0, duration=60.0, equilibration=0.0,
                             block_time=0.5, seed=4)
    r = simulate(p, show_progress=False)
    c = 2 * r.arrays["block_collisions"] / n
    T = r.arrays["block_host_temperature_instant"]
    sel = c <= 8.0
    assert c[sel].max() > 6.0
    slope = np.polyfit(c[sel], np.log(T[sel]), 1)[0]
    assert slope == pytest.approx(-(1 - eps**2) / 2, rel=0.03)
    assert r.summary["energy_dissipated"] > 0


def small_driven(**kw):
    base = dict(packing_fraction=0.6, restitution=0.8, bare_friction=1.0, driving_temperature=1.3,
                force=2.0, particles=120, duration=4.0, equilibration=1.0, seed=11)
    base.update(kw)
    return simulate(SimulationParameters(**base), show_progress=False)


def test_same_seed_same_output_bit_for_bit():
    a, b = small_driven(), small_driven()
    for k in a.arrays:
        assert np.array_equal(a.arrays[k], b.arrays[k], equal_nan=True), k
    for k in ("collisions", "kicks", "temperature", "intruder_velocity", "compressibility_factor"):
        assert a.summary[k] == b.summary[k]
    c = small_driven(seed=12)
    assert c.summary["collisions"] != a.summary["collisions"]
    assert a.summary["max_overlap"] < 1e-9


@pytest.mark.parametrize("kw,name", [
    (dict(packing_fraction=0.0), "packing_fraction"),
    (dict(packing_fraction=0.9), "packing_fraction"),
    (dict(packing_fraction=0.75, small_fraction=1.0), "packing_fraction"),
    (dict(packing_fraction=math.nan), "packing_fraction"),
    (dict(restitution=1.1), "restitution"),
    (dict(restitution=-0.1), "restitution"),
    (dict(bare_friction=-1.0), "bare_friction"),
    (dict(particles=-5), "particles"),
    (dict(particles=0), "particles"),
    (dict(force=math.nan), "force"),
    (dict(driving_temperature=math.inf), "driving_temperature"),
    (dict(driving_temperature="hot"), "driving_temperature"),
    (dict(duration=0.0), "duration"),
    (dict(small_fraction=1.5), "small_fraction"),
])
def test_bad_input_names_the_parameter(kw, name):
    with pytest.raises(ValueError, match=name):
        simulate(SimulationParameters(**kw), show_progress=False)


def test_negative_force_pulls_along_minus_x_with_positive_friction():
    s = simulate(SimulationParameters(packing_fraction=0.5, restitution=0.9, driving_temperature=1.0,
                                      force=-50.0, particles=80, duration=20.0, equilibration=5.0,
                                      seed=4), show_progress=False).summary
    assert s["intruder_velocity"] < -4 * s["intruder_velocity_error"]
    assert s["friction"] > 1.0  # at least the bare friction
    assert s["friction"] == pytest.approx(-50.0 / s["intruder_velocity"])


def _resting_contact_run(min_bounce):
    """Intruder pulled along +x with one host disk resting in exact contact ahead of it (NVE)."""
    import numpy as np

    from microrheology.simulator import layout as S
    from microrheology.simulator.events import synchronise
    from microrheology.simulator.run import Run

    p = SimulationParameters(packing_fraction=0.1, particles=2, restitution=0.1, bare_friction=0.0,
                             force=1.0, duration=1.0, equilibration=1.0, seed=1, min_bounce=min_bounce)
    run = Run(p, None)
    while run.stage < 1:
        run.step()
    st = run.st
    P, par = st["P"], st["par"]
    t, L = float(par[S.TNOW]), float(par[S.L_])
    P[:, S.PT] = t
    P[:, [S.VX, S.VY]] = 0.0
    P[0, [S.X, S.Y]] = [0.5 * L, 0.5 * L]
    P[1, [S.X, S.Y]] = [0.5 * L + P[0, S.R] + P[1, S.R], 0.5 * L]
    synchronise(t, P, st["I"], st["NB"], st["head"], par, st["ipar"], st["H"], st["HK"])
    return run, t, np.zeros((16, 8))


def test_zero_time_collision_cascade_raises_instead_of_hanging(monkeypatch):
    """Without the resting-contact floor (min_bounce = 0) a contact that the force presses shut
    (normal velocity 0, here exactly) repeats after zero time forever: it must fail loudly."""
    import microrheology.simulator.run as simulation
    from microrheology.simulator import SimulationStuckError

    monkeypatch.setattr(simulation, "MAX_EVENTS_PER_CALL", 1 << 16)  # the check runs between calls
    run, t, buf = _resting_contact_run(0.0)
    with pytest.raises(SimulationStuckError, match="stuck at t = "):
        run._advance(t + 1.0, buf)
    run, t, buf = _resting_contact_run(1e-6)  # the floor lifts the same contact off: time advances
    run._advance(t + 1.0, buf)
    from microrheology.simulator import layout as S
    assert run.st["ipar"][S.NFLOOR] > 0
    assert run.st["par"][S.TNOW] == t + 1.0


def test_resting_contact_floor_removes_the_cascade():
    """The same state point with the default floor runs through, with the floor in use and no overlap."""
    p = SimulationParameters(restitution=0.1, force=0.5, particles=256, duration=8.0,
                             equilibration=2.0, seed=1)
    s = simulate(p, show_progress=False).summary
    assert s["floor_collisions"] > 0
    assert s["max_overlap"] < 1e-9
    assert s["floor_collisions"] < 0.05 * s["collisions"]


def _total_velocity(force, seed, duration=500.0):
    """Time average of sum_i v_x,i over the measurement, exactly: the summed unwrapped displacement / time."""
    from microrheology.simulator import layout as S
    from microrheology.simulator.events import positions_at
    from microrheology.simulator.run import Run

    p = SimulationParameters(packing_fraction=0.3, restitution=0.8, bare_friction=1.0, driving_temperature=1.0,
                             force=force, particles=40, duration=duration, equilibration=20.0, seed=seed)
    run = Run(p, 1.0)
    st = run.st

    def summed_x():  # permutation invariant, so the spatial renumbering does not matter
        pos, _ = positions_at(st["par"][S.TNOW], st["P"], st["I"], st["par"][S.L_], True)
        return pos[:, 0].sum(), float(st["par"][S.TNOW])

    while run.stage < 2:
        run.step()
    x0, t0 = summed_x()
    while run.stage < 3:
        run.step()
    x1, t1 = summed_x()
    return (x1 - x0) / (t1 - t0)


def test_momentum_balance_fixes_the_summed_velocity():
    """Collisions conserve momentum, so d<P>/dt = F - zeta0 <sum_i v_i>: in the steady state the summed
    velocity is exactly F/zeta0, whatever the collisions do (the host drifts with the intruder; the
    report's finite-size section rests on this). Same seeds with and without force cancel most of the
    kick noise; the kicks are exact up to O((zeta0 dt/m)^2) ~ 1e-4 here (measured -1.6e-4 +- 0.5e-4),
    so 1e-3 is the bound. A mass-weighted friction (sum m_i v_i = F/zeta0) would miss it by 2x."""
    force = 20.0
    d = [_total_velocity(force, s) - _total_velocity(0.0, s) for s in (1, 2, 3)]
    assert np.mean(d) == pytest.approx(force / 1.0, rel=1e-3), d


def test_free_particle_pulled_along_a_tilted_direction():
    """Pulled along e_F = (1, s)/sqrt(1 + s^2): <v . e_F> = F/zeta0, the mean velocity across the
    pull vanishes within its error, and the friction is F/<v . e_F>."""
    s_golden = (math.sqrt(5.0) - 1.0) / 2.0
    p = SimulationParameters(packing_fraction=0.01, restitution=0.9, bare_friction=1.0, driving_temperature=1.5,
                             force=3.0, particles=1, duration=20000.0, equilibration=20.0,
                             block_time=10.0, seed=2, pull_slope=s_golden)
    s = simulate(p, show_progress=False).summary
    v, err = s["intruder_velocity"], s["intruder_velocity_error"]
    assert abs(v - 3.0) < 4 * err and err < 0.1, (v, err)
    assert abs(s["intruder_velocity_perpendicular"]) < 4 * s["intruder_velocity_perpendicular_error"]
    assert s["intruder_velocity_perpendicular_error"] == pytest.approx(err, rel=0.5)  # isotropic noise
    assert s["friction"] == pytest.approx(3.0 / v)


def test_tilted_pull_enters_the_parameters_only_when_not_along_x():
    base = SimulationParameters(force=5.0)
    assert "pull_slope" not in base.to_dict()
    assert SimulationParameters(force=5.0, pull_slope=0.5).to_dict()["pull_slope"] == 0.5
    with pytest.raises(ValueError, match="pull_slope"):
        SimulationParameters(pull_slope=float("nan")).validate()
    with pytest.raises(ValueError, match="pull_slope"):
        SimulationParameters(pull_slope=1e7).validate()


def test_dense_tilted_run_pulls_along_e_f():
    """phi = 0.5, F = 200 along the golden slope: the intruder moves along e_F, not along x, and the
    run is bit-reproducible."""
    s_golden = (math.sqrt(5.0) - 1.0) / 2.0
    p = SimulationParameters(packing_fraction=0.5, restitution=0.9, driving_temperature=1.0, force=200.0,
                             particles=200, duration=10.0, equilibration=2.0, seed=4, pull_slope=s_golden)
    a = simulate(p, show_progress=False)
    b = simulate(p, show_progress=False)
    s = a.summary
    assert s["max_overlap"] < 1e-9 and s["intruder_collisions"] > 100
    assert s["intruder_velocity"] > 10 * s["intruder_velocity_error"]
    assert abs(s["intruder_velocity_perpendicular"]) < 0.1 * s["intruder_velocity"]
    # the block velocities point along e_F: v_y / v_x ~ s
    vx, vy = a.arrays["block_intruder_vx"].mean(), a.arrays["block_intruder_vy"].mean()
    assert vy / vx == pytest.approx(s_golden, rel=0.1)
    assert np.array_equal(a.arrays["final_positions"], b.arrays["final_positions"])
