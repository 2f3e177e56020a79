"""settling (when the seeds' velocity profile is flat) and dilute_lane (settling per state point, the
reruns against the runs they superseded, the exponent before and after) on synthetic runs of known
answer."""
import math

import numpy as np
import pytest

from microrheology import dilute_lane, settling
from microrheology.report.references import boltzmann_collision_rate
from microrheology.simulator import SimulationParameters

BLOCK = 0.1


def runs(n_runs, duration, tau=0.0, drop=0.0, slope=0.0, noise=0.05, seed=1):
    """Block series v(t) = 1 - drop exp(-t / tau) + slope t + white noise, one per run."""
    rng = np.random.default_rng(seed)
    t = np.arange(int(round(duration / BLOCK))) * BLOCK
    shape = 1.0 - (drop * np.exp(-t / tau) if tau > 0 else 0.0) + slope * t
    return [shape + noise * rng.normal(size=t.size) for _ in range(n_runs)]


def test_a_stationary_set_of_runs_is_flat_from_the_start():
    p = settling.profile(runs(10, 80.0), BLOCK)
    assert p.width == pytest.approx(10.0) and p.runs == 10 and settling.settled_from(p) == 0.0
    assert np.allclose(p.mean, 1.0, atol=5 * p.error.max())


def test_a_transient_ends_where_it_falls_below_the_seeds_error():
    # drop 0.3, tau 5: window k (length 10) lies 0.3 (tau / 10) (1 - e^-2) e^{-2k} = 0.13 e^{-2k} low
    # (0.13, 0.018, 2.4e-3, 3.2e-4); the error of a window's seed mean is ~0.05 / sqrt(100 blocks) /
    # sqrt(10 runs) = 1.6e-3: window 1 stands out by 11 errors, window 2 by 1.5, window 3 by 0.2, so
    # the profile is flat from window 2 or 3 on, never from 1, always by 3
    p = settling.profile(runs(10, 80.0, tau=5.0, drop=0.3), BLOCK)
    assert p.mean[0] < 0.9 and 20.0 <= settling.settled_from(p) <= 30.0


def test_runs_that_drift_to_their_end_never_settle():
    p = settling.profile(runs(10, 80.0, slope=0.002), BLOCK)
    assert settling.settled_from(p) is None


def test_more_seeds_resolve_more_of_the_transient():
    # noise 0.5: a window's seed mean has error 0.05 / sqrt(runs); window 1 (0.018 low) is resolved by
    # 40 seeds (2.3 errors each, with windows 0 and 2 beside it) but not by 2, window 0 (0.13) by both
    few = [settling.settled_from(settling.profile(runs(2, 80.0, tau=5.0, drop=0.3, noise=0.5, seed=s), BLOCK))
           for s in range(20)]
    many = [settling.settled_from(settling.profile(runs(40, 80.0, tau=5.0, drop=0.3, noise=0.5, seed=s), BLOCK))
            for s in range(20)]
    assert np.mean([f if f is not None else 80.0 for f in few]) < np.mean(many)
    assert min(many) >= 10.0


@pytest.mark.parametrize("series, windows, message", [
    (runs(1, 80.0), 8, "at least 2 runs"),
    (runs(5, 80.0), 4, "windows must be an integer >= 5"),
    (runs(5, 0.4), 8, "at least windows = 8 blocks"),
    ([np.ones(800)] * 4, 8, "no scatter"),
])
def test_bad_input_is_named(series, windows, message):
    with pytest.raises(ValueError, match=message):
        settling.profile(series, BLOCK, windows)


def record(key, force=1000.0, n=16000, eq=10.0, v=50.0, err=0.5, t=100.0, ratio=0.8, z=0.0, slope=None):
    p = {"packing_fraction": 0.2, "restitution": 0.9, "bare_friction": 1.0, "pulling_force": force,
         "particles": n, "equilibration": eq, "duration": t}
    if slope is not None:
        p["pull_slope"] = slope
    rate = boltzmann_collision_rate(SimulationParameters.from_dict(p), v)
    return {"key": key, "seed": len(key), "parameters": p,
            "summary": {"intruder_velocity": v, "intruder_velocity_error": err, "simulated_time": t,
                        "intruder_collisions": ratio * rate * t, "stationarity_z": z, "stationary": abs(z) <= 3,
                        "box_side": 300.0, "temperature": 1.0, "driving_temperature": 1.0, "tc_fraction": 0.0,
                        "max_overlap": 0.0}}


def test_settling_rows_give_the_time_since_the_pull_started_and_the_laps():
    series = dict(zip("abcde", runs(5, 80.0, tau=5.0, drop=0.3, seed=3)))
    recs = [record(k, v=60.0, t=80.0, eq=10.0) for k in "abcde"]
    recs += [record("x", n=64000)]  # a group of one run: no profile
    recs += [record("s", n=1000)]  # below min_particles

    def arrays_of(r):
        return {"block_times": np.arange(800) * BLOCK, "block_intruder_vx": series[r["key"]],
                "block_intruder_vy": np.zeros(800)}

    (row,) = dilute_lane.settling_rows(recs, arrays_of, (0.2,), 1000.0, 16000)
    assert row.runs == 5 and row.equilibration == 10.0 and row.lap_time == pytest.approx(5.0)
    old, after = dilute_lane.split_settling([row], 150.0)
    assert old == [row] and after == {}
    assert dilute_lane.split_settling([row], 10.0) == ([], {row.point: row})
    assert 10.0 + 20.0 <= row.settled <= 10.0 + 30.0 and row.laps == pytest.approx(row.settled / 5.0)
    assert row.first_window < 0.9


def test_a_rerun_row_combines_each_side_and_the_exponent_follows_the_frictions():
    # before: zeta = 1000/50 = 20 and 20000/(20000/(20 * 4**0.3)); after: exponent 0.45
    recs = [record("o1", v=50.0, ratio=0.9, z=2.0), record("o2", v=50.0, ratio=0.7, z=1.0),
            record("n1", eq=150.0, v=40.0, ratio=0.6, z=-1.0), record("n2", eq=150.0, v=60.0, ratio=0.4, z=0.0)]
    z_hi = {"before": 20.0 * 20.0**0.3, "after": 1000.0 / 50.0 * 20.0**0.45}
    recs += [record("o3", force=20000.0, v=20000.0 / z_hi["before"]),
             record("n3", force=20000.0, eq=150.0, v=20000.0 / z_hi["after"])]
    superseded = {"o1": ["n1", "n2"], "o2": ["n1", "n2"], "o3": ["n3"]}
    low, high = dilute_lane.rerun_rows(recs, superseded)
    assert low.point.force == 1000.0 and high.point.force == 20000.0
    assert low.before.friction == pytest.approx(20.0) and low.before.runs == 2
    assert low.before.rate_ratio == pytest.approx(0.8) and low.before.mean_z == pytest.approx(1.5)
    assert low.after.friction == pytest.approx(20.0) and low.after.rate_ratio == pytest.approx(0.5)  # 1000 / mean v
    # the reruns' velocities 40 +- 0.5 and 60 +- 0.5 disagree: not stationary, as friction.csv would say
    assert low.before.stationary is True and low.after.stationary is False
    b, a = dilute_lane.exponent_change([low, high], 0.2, 1000.0, 20000.0, 16000, 0.0)
    assert b.value == pytest.approx(0.3) and a.value == pytest.approx(0.45) and b.error > 0 and a.error > 0
    assert b.stationary is True and a.stationary is False  # the low force's reruns disagree
    lane = dilute_lane.Scope((0.2,), 1000.0, 16000, 150.0)
    assert dilute_lane.exponents([low, high], lane) == {0.2: dilute_lane.exponent_change([low, high], 0.2, 1000.0,
                                                                                         20000.0, 16000, 0.0)}
    assert dilute_lane.exponents([low], lane) == {}
    assert dilute_lane.drift([low, high]) == pytest.approx(((-1.0 + 0.0 + 0.0) / 3, -1.0 / math.sqrt(3), 3))
    assert dilute_lane.exponent_change([low], 0.2, 1000.0, 20000.0, 16000, 0.0) is None
    assert dilute_lane.exponent_change([low, high], 0.2, 1000.0, 20000.0, 16000, 0.618) is None
    with pytest.raises(ValueError, match="0 < low < high"):
        dilute_lane.exponent_change([low, high], 0.2, 20000.0, 1000.0, 16000, 0.0)


def test_axial_and_tilted_reruns_are_separate_points():
    recs = [record("o1"), record("n1", eq=150.0), record("o2", slope=0.618), record("n2", eq=150.0, slope=0.618)]
    rows = dilute_lane.rerun_rows(recs, {"o1": ["n1"], "o2": ["n2"]})
    assert sorted(math.isclose(r.point.pull_slope, 0.0) for r in rows) == [False, True]


def test_block_arrays_read_a_run_and_scope_reads_the_plan(tmp_path):
    np.savez(tmp_path / "k.sim.npz", block_times=np.arange(3.0), block_intruder_vx=np.ones(3),
             block_intruder_vy=np.zeros(3), other=np.zeros(2))
    arrays = dilute_lane.block_arrays(tmp_path)({"key": "k"})
    assert sorted(arrays) == sorted(dilute_lane.BLOCK_SERIES) and arrays["block_intruder_vx"].sum() == 3.0
    from microrheology.campaign.plan import plan
    tasks = plan()["dilute_lane"]
    got = dilute_lane.scope(tasks)
    assert got.packing_fractions == (0.05, 0.2) and got.min_force == 1000.0 and got.min_particles == 16000
    assert got.equilibration == max(t.parameters["equilibration"] for t in tasks)
    with pytest.raises(ValueError, match="dilute reruns"):
        dilute_lane.scope([])


def test_finer_windows_move_the_settling_time_by_less_than_a_coarse_window():
    series = runs(10, 80.0, tau=5.0, drop=0.3, seed=7)
    coarse, fine = (settling.settled_from(settling.profile(series, BLOCK, w)) for w in (8, 16))
    assert abs(coarse - fine) < 80.0 / 8
