"""The track sweep's analysis on synthetic data with known answers."""
import collections
import math

import numpy as np
import pytest

from microrheology import track
from microrheology.track import study as track_study
from microrheology.simulator.forcing import pull_direction
from microrheology.simulator.measurements import maps

S = track.GOLDEN_SLOPE


def row(force, n, friction, slope=0.0, err=1.0, stationary=True, T=1.0):
    return {"packing_fraction": 0.8, "restitution": 0.9, "bare_friction": 1.0, "force": force, "particles": n,
            "friction": friction, "friction_error": err, "pull_slope": slope, "stationary": stationary,
            "temperature": T, "ahead_temperature": math.nan, "collision_partner_temperature": math.nan,
            "fresh_partner_temperature": math.nan}


def test_direction_pairs_match_the_same_point_along_x_and_tilted():
    rows = [row(5000.0, 16000, 100.0), row(5000.0, 16000, 108.0, S), row(5000.0, 64000, 86.0),
            row(1000.0, 4000, 57.0, S)]
    (p,) = track_study.direction_pairs(rows)
    assert (p["force"], p["particles"]) == (5000.0, 16000)
    assert p["ratio"] == pytest.approx(1.08) and p["z"] == pytest.approx(8 / math.sqrt(2))


def test_lap_frictions_of_a_run_whose_velocity_changes_lap_by_lap():
    L, F, bt = 100.0, 50.0, 0.1
    v_laps = np.array([5.0, 4.0, 4.0, 4.0])       # the first lap fast, then slower
    lap = L / 4.0                                   # lap time at the mean velocity 4 (the block mean)
    nblocks = int(round(4 * lap / bt))
    t = bt * np.arange(1, nblocks + 1)
    v = np.repeat(v_laps, nblocks // 4)
    ex, ey = pull_direction(S)
    rec = {"parameters": {"pull_slope": S, "pulling_force": F, "equilibration": 0.0, "particles": 1000},
           "summary": {"box_side": L * ex, "intruder_velocity": 4.0}, "seed": 1}
    arrays = {"block_times": t, "block_intruder_vx": v * ex, "block_intruder_vy": v * ey}
    lap, z = track_study.lap_frictions(rec, arrays)
    assert z[:4] == pytest.approx(F / v_laps) and lap[:4] == pytest.approx([0.5, 1.5, 2.5, 3.5])
    other = dict(rec, seed=2)
    (g,) = track_study.switch_on_laps([rec, other], lambda r: arrays, laps=3)
    assert g["tilted"] and g["seeds"] == 2 and g["laps"] == pytest.approx(F / v_laps[:3])
    assert np.all(g["errors"] == 0.0)


def test_track_width_is_the_fwhm_of_a_gaussian_excess_temperature():
    behind, ahead, half, na, nc = maps.window(400.0)
    geometry = [-behind, -behind + na * maps.MAP_BIN, -half, -half + nc * maps.MAP_BIN, maps.MAP_BIN]
    across = -half + maps.MAP_BIN * (np.arange(nc) + 0.5)
    sigma = 4.0
    T = 1.0 + 5.0 * np.exp(-across**2 / (2 * sigma**2))  # excess temperature across the pull
    sums = np.zeros((nc, na, 6))
    count, m = 100.0, 100.0
    sums[..., 0], sums[..., 1] = count, m
    sums[..., 4] = (2.0 * count * T)[:, None]          # sum m |v|^2 with zero mean velocity: 2 n T
    w = track_study.track_width(sums, 10, geometry)
    assert w == pytest.approx(2 * math.sqrt(2 * math.log(2)) * sigma, rel=0.05)
    flat = sums.copy()
    flat[..., 4] = 2.0 * count
    assert math.isnan(track_study.track_width(flat, 10, geometry))


def test_approach_of_a_straight_tilted_run():
    L, w, bt, V = 300.0, 8.0, 0.1, 50.0
    ex, ey = pull_direction(S)
    nb = 20000
    rec = {"parameters": {"pull_slope": S, "pulling_force": 1000.0, "particles": 16000, "block_time": bt,
                          "restitution": 0.9, "bare_friction": 1.0},
           "summary": {"box_side": L}, "seed": 1}
    arrays = {"block_intruder_vx": np.full(nb, V * ex), "block_intruder_vy": np.full(nb, V * ey)}
    a = track_study.approach(rec, arrays, w)
    assert a["travelled"] == pytest.approx(nb * bt * V)
    assert a["measured"] == pytest.approx(a["straight"], rel=0.1)


def test_tilted_limits_and_exponents_use_stationary_tilted_rows_only():
    rows = [row(f, n, 10 * math.sqrt(f) * (1 + 2000 / n), S, err=0.5, T=1 + 2000 / n)
            for f in (1000.0, 5000.0) for n in (4000, 16000, 64000)]
    rows += [row(5000.0, n, 50.0) for n in (4000, 16000, 64000)]    # along x: not used
    limits = track_study.tilted_limits(rows, min_particles=4000)
    assert [t["force"] for t in limits] == [1000.0, 5000.0]
    for t in limits:
        assert t["justified"] is not None
        assert t["justified"].intercept == pytest.approx(10 * math.sqrt(t["force"]), rel=1e-6)
    f, k, e = track_study.tilted_exponents(rows, 64000)
    assert k[0] == pytest.approx(0.5)
    assert track_study.tilted_exponents(rows, 1000) is None
    # the largest box at F = 5000 fails its stationarity test (and is off): it is left out, so the
    # F = 5000 limit rests on two sizes and is not justified, and N = 64000 has one force left
    bad = [dict(r, friction=1.0, stationary=False)
           if (r["force"], r["particles"], r["pull_slope"]) == (5000.0, 64000, S) else r for r in rows]
    limits = {t["force"]: t for t in track_study.tilted_limits(bad, min_particles=4000)}
    assert limits[1000.0]["justified"] is not None and limits[5000.0]["justified"] is None
    assert list(limits[5000.0]["sizes"]) == [4000, 16000]
    assert track_study.tilted_exponents(bad, 64000) is None


def test_limit_exponent_between_the_two_largest_justified_limits():
    """zeta_inf = 3 F^0.45 at three justified forces and one unjustified above: the exponent between
    the two largest justified ones, its error the limits' relative errors over ln(F2/F1)."""
    Lim = collections.namedtuple("Lim", "intercept intercept_error")
    limits = [{"force": f, "justified": Lim(3 * f**0.45, 0.01 * 3 * f**0.45)} for f in (1000.0, 5000.0, 20000.0)]
    limits.append({"force": 40000.0, "justified": None})
    f1, f2, k, e = track_study.limit_exponent(limits, 5000.0)
    assert (f1, f2) == (5000.0, 20000.0)
    assert k == pytest.approx(0.45, rel=1e-12)
    assert e == pytest.approx(math.sqrt(2) * 0.01 / math.log(4.0), rel=1e-12)
    assert track_study.limit_exponent(limits, 10000.0) is None        # one justified force left
    assert track_study.limit_exponent(limits[:1], 0.0) is None


def _axial_run(v, L=100.0, bt=1.0, eq=0.0, F=50.0, seed=1, slope=0.0, n=1000):
    ex, ey = pull_direction(slope)
    v = np.asarray(v, float)
    rec = {"parameters": {"pull_slope": slope, "pulling_force": F, "equilibration": eq, "particles": n,
                          "block_time": bt, "restitution": 0.9, "bare_friction": 1.0, "packing_fraction": 0.8},
           "summary": {"box_side": L}, "seed": seed}
    arrays = {"block_times": bt * np.arange(1, v.size + 1), "block_intruder_vx": v * ex, "block_intruder_vy": v * ey,
              "block_host_temperature": np.full(v.size, 1.5)}
    return rec, arrays


def test_block_friction_is_the_force_over_the_mean_velocity_with_batch_means_errors():
    from microrheology.simulator.observables import batch_means

    v = 2.0 + 0.1 * np.sin(np.arange(200))
    rec, arrays = _axial_run(v)
    b = track_study.block_friction(rec, arrays, 10, 150)
    m, e = batch_means(v[10:150])
    assert b["blocks"] == 140 and b["time"] == 140.0
    assert b["friction"] == pytest.approx(50.0 / m) and b["error"] == pytest.approx(50.0 * e / m**2)
    assert math.isnan(track_study.block_friction(rec, arrays, 0, 1)["friction"])


def test_the_split_at_the_first_approach_of_a_pull_along_x():
    # along x in a box of side 100 the path comes within w = 10 of its own start after ~L - w = 90
    # (the path resampled every w/2); 1 length unit per block before, slower after
    alt = 0.01 * (-1.0) ** np.arange(300)
    v = np.concatenate([1.0 + alt[:120], 0.8 + alt[120:]])
    rec, arrays = _axial_run(v)
    d, k = track_study.approach_block(rec, arrays, 10.0)
    ends = np.cumsum(v)
    assert 90.0 <= d <= 95.0 and ends[k - 1] <= d < ends[k]
    s = track_study.approach_split(rec, arrays, 10.0)
    assert s["before"]["blocks"] == k and s["before"]["friction"] == pytest.approx(50.0 / np.mean(v[:k]))
    assert s["after"]["friction"] == pytest.approx(50.0 / np.mean(v[k:]))
    assert s["difference"] == pytest.approx(s["after"]["friction"] - s["before"]["friction"])
    assert s["error"] == pytest.approx(math.hypot(s["before"]["error"], s["after"]["error"])) and s["z"] > 3
    # with the equilibration's path (30 time units at the mean velocity) the approach comes that much earlier
    rec["parameters"]["equilibration"] = 30.0
    d_eq, _ = track_study.approach_block(rec, arrays, 10.0, with_equilibration=True)
    assert d_eq == pytest.approx(d - 30.0 * np.mean(v), abs=5.0)
    rec["parameters"]["equilibration"] = 200.0  # the equilibration already met its track
    assert track_study.approach_block(rec, arrays, 10.0, with_equilibration=True) == (0.0, 0)


def test_pre_approach_rows_combine_the_seeds_and_track_free_rows_need_every_run_clear():
    far = [_axial_run(np.full(100, 2.0) + 0.01 * (-1.0) ** np.arange(100), L=1e5, seed=s, slope=S, n=256000)
           for s in (1, 2)]
    # the straight golden path in a box of 100 comes within 10 of itself after 5 laps (~588): 1000 blocks do
    near = _axial_run(np.full(1000, 1.0) + 0.01 * (-1.0) ** np.arange(1000), L=100.0, seed=1, slope=S, n=4000)
    runs = far + [near, _axial_run(np.ones(50), seed=3)]  # the last is along x: not a tilted run
    load = {id(r): a for r, a in runs}
    rows = track_study.pre_approach_rows([r for r, _ in runs], lambda r: load[id(r)], 10.0)
    big, small = sorted(rows, key=lambda r: -r["particles"])
    assert len(rows) == 2 and big["track_free"] and not small["track_free"]
    assert big["friction"] == pytest.approx(25.0) and big["simulated_time"] == 200.0 and big["temperature"] == 1.5
    d, k = track_study.approach_block(*near, 10.0)
    along = near[1]["block_intruder_vx"][:k] / pull_direction(S)[0]
    assert small["simulated_time"] == k and small["friction"] == pytest.approx(50.0 / np.mean(along))
    table = [dict(row(5000.0, 256000, 25.0, S), seeds="1 2"), dict(row(5000.0, 4000, 50.0, S), seeds="1"),
             dict(row(5000.0, 1000, 50.0, 0.0), seeds="3")]
    table.append(dict(row(5000.0, 256000, 25.0, S), seeds="1 2", packing_fraction=0.2))  # no run of its own
    appr = [{"force": 5000.0, "particles": 256000, "restitution": 0.9, "bare_friction": 1.0, "seed": s,
             "measured": math.inf, "packing_fraction": 0.8} for s in (1, 2)]
    appr += [{"force": 5000.0, "particles": 4000, "restitution": 0.9, "bare_friction": 1.0, "seed": 1,
              "measured": 800.0, "packing_fraction": 0.8}]
    free = track_study.track_free_rows(table, appr)
    assert [(r["particles"], r["packing_fraction"]) for r in free] == [(256000, 0.8)]
    assert track_study.track_free_rows(table, appr[:1]) == []  # seed 2 unknown: not shown to be clear


def _params(phi=0.8, eps=0.9, z0=1.0, force=5000.0, n=64000, slope=None, eq=15.0, measure=()):
    p = {"packing_fraction": phi, "restitution": eps, "bare_friction": z0, "pulling_force": force,
         "particles": n, "equilibration": eq}
    if slope is not None:  # a run along x has no pull_slope in its parameters
        p["pull_slope"] = slope
    if measure:
        p["measure"] = list(measure)
    return p


def _task(seed, **kw):
    from types import SimpleNamespace

    return SimpleNamespace(parameters=_params(**kw), seed=seed, key=lambda: f"key-{seed}")


def test_the_sweep_settings_the_report_reads_come_from_its_tasks():
    tasks = [_task(1, slope=S), _task(2, eps=0.1, slope=S), _task(3, eps=0.1, n=4000, slope=S),
             _task(4, eps=0.7),  # along x: not a tilted restitution
             _task(5, phi=0.2, eps=0.5, slope=S), _task(6, z0=2.0, eps=0.3, slope=S),  # another host
             _task(7, eq=0.0), _task(8, measure=("maps",)), _task(9, eps=0.1),  # not the control
             _task(10), _task(11)]
    assert track_study.tilted_restitutions(tasks) == (0.9, 0.1)
    control = track_study.control_task(tasks, 5000.0, 64000)
    assert control.seed == 10 and control.key() == "key-10"
    assert track_study.control_task(tasks, 5000.0, 16000) is None
    assert track_study.tilted_restitutions(tasks[3:4]) == ()
    assert [t.seed for t in track_study.tasks_at(tasks, (0.05, 0.2))] == [5]


def _record(seed, **kw):
    return {"parameters": _params(**kw), "seed": seed, "summary": {"map_samples": 3, "map_window_geometry": [0] * 5}}


def test_the_runs_the_report_picks_from_the_records(monkeypatch):
    recs = [_record(601), _record(601, slope=S), _record(611, eq=0.0), _record(631, measure=("maps",)),
            _record(602, slope=S, measure=("maps",)), _record(601, n=16000, slope=S),
            _record(641, force=0.0, n=4000, measure=("transverse_current",)),
            _record(601, eps=0.1, n=4000, slope=S), _record(601, phi=0.2, n=16000, slope=S)]
    loaded = []

    def load(r):
        loaded.append(r["seed"])
        return {"map_window": r["seed"]}

    monkeypatch.setattr(track_study, "lap_frictions", lambda r, a: ("laps", r["seed"]))
    monkeypatch.setattr(track_study, "track_width", lambda sums, samples, geometry: 0.1 * sums)
    monkeypatch.setattr(track_study, "viscosity", lambda r, a: {"seed": r["seed"]})
    monkeypatch.setattr(track_study, "approach", lambda r, a, w: (r["seed"], r["parameters"]["particles"], w))
    # the equilibrated runs at the decisive point, either direction, the maps run along x included
    series = track_study.lap_series(recs, load, 5000.0, 64000)
    assert series == {(False, 601): ("laps", 601), (True, 601): ("laps", 601), (False, 631): ("laps", 631),
                      (True, 602): ("laps", 602)}
    maps = track_study.maps_runs(recs, load)
    assert sorted(maps) == [(False, 631), (True, 602)] and maps[(True, 602)]["width"] == pytest.approx(60.2)
    assert track_study.viscosity_run(recs, load) == {"seed": 641}
    assert track_study.viscosity_run(recs[:2], load) is None
    # tilted, equilibrated, phi = 0.8 at any restitution, in the records' order
    assert track_study.approaches(recs, load, 7.0) == [(601, 64000, 7.0), (602, 64000, 7.0), (601, 16000, 7.0),
                                                       (601, 4000, 7.0)]


def test_the_exponent_table_keeps_the_sizes_with_two_forces():
    rows = [row(1000.0, 16000, 50.0, S), row(5000.0, 16000, 100.0, S), row(20000.0, 16000, 200.0, S),
            row(500.0, 16000, 40.0, S),  # below the smallest force
            row(5000.0, 64000, 90.0, S), row(1000.0, 4000, 60.0, S), row(5000.0, 4000, 120.0, S, stationary=False)]
    assert [r["force"] for r in track_study.exponent_rows(rows, 16000)] == [1000.0, 5000.0, 20000.0]
    table = track_study.tilted_exponent_table(rows, (4000, 16000, 64000))
    assert list(table) == [16000]  # 4000: one stationary force; 64000: one force
    f, k, _ = table[16000]
    assert k == pytest.approx([math.log(2) / math.log(5), math.log(2) / math.log(4)])


def test_approach_splits_take_the_tilted_runs_that_met_their_track_in_the_small_boxes_only():
    """Issue 28 part 3: the tilted N = 4000 and 16000 runs split at their first approach; a run that
    never met its track, one in a larger box, one along x and a switch-on run are not split."""
    osc = 0.01 * (-1.0) ** np.arange(1000)
    near = _axial_run(np.concatenate([np.full(600, 1.0), np.full(400, 0.8)]) + osc, L=100.0, seed=1, slope=S,
                      n=4000, eq=5.0)
    big = _axial_run(np.full(1000, 1.0) + osc, L=100.0, seed=2, slope=S, n=64000, eq=5.0)
    far = _axial_run(np.full(100, 2.0) + osc[:100], L=1e5, seed=3, slope=S, n=16000, eq=5.0)
    along_x = _axial_run(np.full(1000, 1.0) + osc, L=100.0, seed=4, n=4000, eq=5.0)
    switch_on = _axial_run(np.full(1000, 1.0) + osc, L=100.0, seed=5, slope=S, n=4000)
    runs = [near, big, far, along_x, switch_on]
    load = {id(r): a for r, a in runs}
    splits = track_study.approach_splits([r for r, _ in runs], lambda r: load[id(r)], 10.0, 16000)
    assert [s["seed"] for s in splits] == [1]
    (s,) = splits
    assert s == track_study.approach_split(*near, 10.0) and s["approach"] < 600 and s["difference"] > 0


def test_pre_approach_limits_extrapolate_the_parts_before_the_first_approach_and_tilted_tasks_are_found():
    """Issue 28 part 2: the limit from the runs' parts before they meet their track; a run in a small
    box that meets it slows after the approach, which the whole-run limit would see and this does not."""
    osc = 0.01 * (-1.0) ** np.arange(1000)

    def run(n, L, slow_after, seed):  # zeta = 50 + 2e5/N exactly (1/N is exact) until block slow_after
        v = np.full(1000, 1000.0 / (50.0 + 2e5 / n))
        v[slow_after:] *= 0.5
        return _axial_run(v + osc, L=L, seed=seed, slope=S, n=n, eq=5.0, F=1000.0)

    # the N = 4000 run meets its track (box 100) after ~588 length units, ~59 blocks, and slows from
    # block 300 on; the large boxes never meet theirs and keep their speed
    runs = [run(4000, 100.0, 300, 1), run(16000, 1e5, 1000, 2), run(64000, 1e5, 1000, 3)]
    load = {id(r): a for r, a in runs}
    (lim,) = track_study.pre_approach_limits([r for r, _ in runs], lambda r: load[id(r)], 10.0, min_particles=4000)
    assert lim["sizes"] == [4000, 16000, 64000]
    assert lim["estimate"].value == pytest.approx(50.0, rel=1e-3)
    # the whole N = 4000 run (slowed after block 300) would sit far above the line
    assert track_study.block_friction(*runs[0])["friction"] > 1.4 * (50.0 + 2e5 / 4000)
    tasks = [_task(1, slope=S), _task(2), _task(3, slope=S, phi=0.2)]
    assert [t.seed for t in track_study.tilted_tasks_at(tasks)] == [1]


def test_the_inelastic_rows_pair_each_stationary_tilted_row_with_the_reference_restitutions():
    def at(eps, force, n, slope=S, stationary=True):
        return dict(row(force, n, 50.0 + n / 1000, slope, stationary=stationary), restitution=eps)
    rows = [at(0.1, 1000.0, 16000), at(0.1, 1000.0, 4000), at(0.1, 5000.0, 4000, stationary=False),
            at(0.1, 5000.0, 16000), at(0.1, 1000.0, 4000, slope=0.0), at(0.9, 1000.0, 4000, stationary=False),
            at(0.9, 5000.0, 16000, slope=0.0), dict(at(0.1, 1000.0, 1000), packing_fraction=0.2)]
    assert track_study.inelastic_rows(rows, (0.9, 0.1)) == [
        (1000.0, [(rows[1], rows[5]), (rows[0], None)]),  # by N; the reference row, stationary or not
        (5000.0, [(rows[3], None)])]  # the reference's row at (5000, 16000) is along x: no pair
    assert track_study.inelastic_rows(rows, (0.9,)) == [] and track_study.inelastic_rows(rows, ()) == []
    assert track_study.main_host(0.1) == {"packing_fraction": 0.8, "bare_friction": 1.0, "restitution": 0.1}


def test_the_perpendicular_velocity_of_the_tilted_rows():
    def prow(slope, vp, err, v=100.0):
        return {"pull_slope": slope, "intruder_velocity_perpendicular": vp,
                "intruder_velocity_perpendicular_error": err, "intruder_velocity": v}
    rows = [prow(S, 1.0, 1.0), prow(S, -2.0, 0.5, v=50.0), prow(S, 6.0, 3.0), prow(S, 9.0, 0.0), prow(0.0, 30.0, 1.0)]
    p = track_study.perpendicular_velocity(rows)  # z = 1, -4, 2; the unmeasured and the along-x rows left out
    assert p["points"] == 3 and p["rms"] == pytest.approx(math.sqrt(21 / 3)) and p["z"] == -4.0
    assert p["top"] is rows[1] and p["top_fraction"] == pytest.approx(0.04) and p["max_fraction"] == pytest.approx(0.06)
    assert track_study.perpendicular_velocity(rows[3:]) is None


def test_stationarity_failures_count_the_tested_the_chance_and_the_falling_dilute_runs():
    from types import SimpleNamespace

    def run(phi, z, tested=True):
        return SimpleNamespace(packing_fraction=phi, stationarity_z=z, stationary=abs(z) <= 3.0 if tested else None)
    runs = [run(0.8, 0.1)] * 996 + [run(0.8, -3.5), run(0.2, 4.0), run(0.05, 3.3), run(0.2, -3.1)]
    f = track_study.stationarity_failures(runs + [run(0.2, 5.0, tested=False)] * 5)
    assert (f["tested"], f["failing"], f["dilute"], f["falling"]) == (1000, 4, 3, 2)
    assert f["chance"] == pytest.approx(1000 * 0.0026998, rel=1e-4)  # P(|z| > 3) of a Gaussian: 0.27 %


def test_split_changes_range_largest_z_and_those_beyond_3_sigma():
    def split(before, after, z):
        return {"before": {"friction": before}, "difference": after - before, "z": z}
    c = track_study.split_changes([split(100.0, 98.0, -1.0), split(50.0, 52.0, 2.9), split(10.0, 12.0, -3.5)])
    assert c == {"runs": 3, "change_min": pytest.approx(-2.0), "change_max": pytest.approx(20.0), "z_max": 3.5,
                 "beyond": 1}
    assert track_study.split_changes([]) is None


def test_the_pair_and_the_approaches_at_one_point():
    pairs = [{"force": 5000.0, "particles": 16000}, {"force": 5000.0, "particles": 64000}]
    assert track_study.pair_at(pairs, 5000.0, 64000) is pairs[1] and track_study.pair_at(pairs, 1.0, 64000) is None

    def a(n, measured, travelled, straight=14000.0):
        return {"force": 5000.0, "particles": n, "measured": measured, "travelled": travelled, "straight": straight}
    runs = [a(64000, math.inf, 4000.0), a(64000, 500.0, 3000.0), a(16000, math.inf, 100.0, 900.0)]
    assert track_study.approach_summary(runs, 5000.0, 64000) == {"straight": 14000.0, "travelled": 3000.0,
                                                                 "never": 2, "runs": 3}
    assert track_study.approach_summary(runs, 20000.0, 64000) == {"straight": None, "travelled": None,
                                                                  "never": 2, "runs": 3}


def test_the_mean_track_width_of_the_tilted_maps_runs():
    maps = {(True, 1): {"width": 10.0}, (True, 2): {"width": 14.0}, (True, 3): {"width": math.nan},
            (False, 4): {"width": 100.0}}
    assert track_study.mean_track_width(maps) == 12.0
    assert math.isnan(track_study.mean_track_width({(False, 4): {"width": 100.0}}))


def test_the_footprint_sums_the_wall_time_and_the_files_of_each_key(tmp_path):
    for name, size in (("a.sim.npz", 100), ("a.json", 50), ("b.json", 7), ("ab.json", 1000), ("c.json", 1000)):
        (tmp_path / name).write_bytes(b"x" * size)
    records = [{"key": "a", "wall_seconds": 3600.0}, {"key": "b", "wall_seconds": 1800.0}]
    assert track_study.records_footprint(records, tmp_path) == {"runs": 2, "wall_seconds": 5400.0, "bytes": 157}


def test_the_first_maps_run_of_each_direction_is_the_smallest_seeds():
    maps = {(True, 602): "tilted 602", (True, 601): "tilted 601", (False, 631): "along x"}
    assert track_study.first_maps_run(maps, True) == "tilted 601"
    assert track_study.first_maps_run(maps, False) == "along x" and track_study.first_maps_run({}, True) is None


def test_lap_times_of_the_main_hosts_rows_along_x_at_one_force():
    def lrow(n, lap, **kw):
        return {**row(5000.0, n, 100.0), "lap_time": lap, **kw}
    rows = [lrow(1000, 1.8), lrow(4000, math.nan), lrow(16000, 0.0), lrow(64000, 9.9), lrow(1000, 2.0, pull_slope=S),
            lrow(1000, 3.0, restitution=0.1), lrow(1000, 4.0, force=1000.0), row(5000.0, 256000, 90.0)]
    assert track_study.lap_times(rows, 5000.0) == [(1000, 1.8), (64000, 9.9)]


def test_the_lane_density_behind_the_intruder():
    density = np.full((5, 4), 0.2)  # (across, along); bins centred at -35, -25, -15, -5 along
    density[2] = [0.05, 0.05, 0.05, 0.5]  # the lane behind; the bin within 10 of the intruder is not counted
    centre, far = track_study.lane_density(density, [-40.0, 0.0, -10.0, 10.0])
    assert centre == pytest.approx(0.05) and far == pytest.approx(0.2)


def test_the_stripe_and_the_thermal_speed():
    s = track_study.stripe(np.array([[0.2, 0.2], [0.05, 0.15], [0.3, 0.1]]),
                           np.array([[1.0, 1.0], [20.0, 40.0], [2.0, 2.0]]),
                           np.array([[0.0, 0.0], [2.0, 2.0], [0.5, 0.5]]))
    assert s == pytest.approx({"density": 0.1, "median_density": 0.2, "temperature": 30.0, "median_temperature": 2.0,
                               "velocity": 2.0, "median_velocity": 0.5})
    assert track_study.thermal_speed(4.0 * track_study.viscosity_mean_mass()) == pytest.approx(2.0)


def test_the_lap_drop_from_the_first_switch_on_lap_to_the_controls_late_laps():
    laps = [{"tilted": True, "particles": 64000, "laps": np.array([50.0])},
            {"tilted": False, "particles": 16000, "laps": np.array([200.0])},
            {"tilted": False, "particles": 64000, "laps": np.array([100.0, 90.0])}]
    lap = np.arange(12) + 0.5
    control = (lap, np.where(lap >= 10, 80.0, 200.0))
    assert track_study.lap_drop(laps, control, 64000) == pytest.approx({"first": 100.0, "late": 80.0, "drop": 0.2})
    assert track_study.lap_drop(laps, None, 64000) is None and track_study.lap_drop(laps[:2], control, 64000) is None
    assert track_study.lap_drop(laps, (lap[:5], control[1][:5]), 64000) is None  # no lap from the tenth on


def test_dilute_pairs_take_the_tilted_points_with_a_twin_along_x_and_their_rows():
    from microrheology.campaign.reader import StatePoint

    tilted = StatePoint(0.2, 0.9, 1.0, 5000.0, 16000, S)
    twin = tilted._replace(pull_slope=0.0)
    ratios = {tilted: "r tilted", twin: "r axial", tilted._replace(packing_fraction=0.05): "no twin",
              tilted._replace(particles=4000): "other N", twin._replace(particles=4000): "other N twin"}
    frow = {**row(5000.0, 16000, 12.8), "packing_fraction": 0.2}
    rows = [frow, {**frow, "restitution": 0.1, "pull_slope": S}]  # no tilted row at the reference restitution
    assert track_study.dilute_pairs(ratios, rows, 16000) == [
        {"point": tilted, "axial": "r axial", "tilted": "r tilted", "axial_row": frow, "tilted_row": None}]
    assert track_study.distinct_records([{"key": "a"}, {"key": "b"}, {"key": "a"}]) == [{"key": "a"}, {"key": "b"}]
