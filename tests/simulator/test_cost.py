"""The one cost model (simulator/cost.py) on synthetic run records of known answer: events x seconds
per event, the events from the cached state points, the seconds per event their median at N."""
import ast
import json
import math
from pathlib import Path

import pytest

from microrheology import paths
from microrheology.simulator import SimulationParameters, cost
from microrheology.simulator.limits import growth_time

KICKS = 50.0  # per particle and time unit: kick_interval 0.02


def params(**kw) -> SimulationParameters:
    base = dict(packing_fraction=0.8, restitution=0.9, bare_friction=1.0, force=250.0, particles=1000,
                duration=200.0, equilibration=50.0)
    return SimulationParameters(**{**base, **kw})


def record(measured=30.0, before=20.0, per_event=3e-7, resumed=False, key="k", **kw) -> dict:
    """A run record whose measurement had ``measured`` events other than kicks per particle and
    time unit, its growth and equilibration ``before``, and that took ``per_event`` wall seconds
    per event (a resumed one: its record times a tenth of the run, its summary all of it)."""
    p = params(**kw)
    n, growth = p.particles, growth_time(p)
    events = n * (measured + KICKS) * p.duration
    total = events + n * before * (growth + p.equilibration)
    wall = per_event * total
    summary = dict(events=events, events_total=total, kicks=n * KICKS * p.duration, simulated_time=p.duration,
                   growth_time=growth, equilibration_time=p.equilibration, wall_seconds=wall,
                   driving_temperature=2.5)
    return dict(key=key, parameters=p.to_dict(), summary=summary, wall_seconds=wall / 10 if resumed else wall)


def model(*records) -> cost.Model:
    return cost.Model(cost.observations(records))


def expected(p, measured, before, per_event) -> float:
    return p.particles * ((measured + KICKS) * p.duration + before * (growth_time(p) + p.equilibration)) * per_event


def test_a_tenfold_scatter_of_wall_seconds_prices_at_the_median_not_the_minimum():
    """Five runs of one state point, the same events, 1x to 10x the seconds (load): the median."""
    m = model(*(record(per_event=s, key=str(s)) for s in (1e-7, 2e-7, 3e-7, 6e-7, 1e-6)))
    p = params(duration=500.0)
    estimate, basis = m.seconds(p)
    assert estimate == pytest.approx(expected(p, 30.0, 20.0, 3e-7))
    assert "its state point" in basis and "300 ns per event" in basis and "N = 1000: 5" in basis


def test_a_resumed_run_counts_its_events_but_not_its_seconds():
    """A resumed run's record times only its last process: its events count, its seconds do not
    (here they would set the price at a tenth)."""
    timed = [record(per_event=3e-7, key=str(i)) for i in range(5)]
    resumed = record(measured=90.0, before=40.0, per_event=3e-7, resumed=True, force=5000.0, key="r")
    assert math.isnan(cost.Observation.of(resumed).seconds_per_event)
    m = model(*timed, *[dict(resumed, key=f"r{i}") for i in range(6)])
    p = params(force=5000.0)
    assert m.seconds(p)[0] == pytest.approx(expected(p, 90.0, 40.0, 3e-7))
    assert m.sizes == [(1000, pytest.approx(3e-7), 5)]


def test_seconds_per_event_interpolate_in_log_n_and_hold_beyond_the_sizes():
    """Medians at N = 1000 and 4000 (five runs each), a size with fewer runs ignored."""
    runs = [record(per_event=2e-7, key=f"a{i}") for i in range(5)]
    runs += [record(per_event=8e-7, particles=4000, key=f"b{i}") for i in range(5)]
    runs += [record(per_event=1e-4, particles=16000, key=f"c{i}") for i in range(cost.MIN_TIMED_RUNS - 1)]
    m = model(*runs)
    assert m.seconds_per_event(2000) == pytest.approx(4e-7)  # the geometric mean half way in log N
    assert m.seconds_per_event(16000) == pytest.approx(8e-7) and m.seconds_per_event(100) == pytest.approx(2e-7)


def test_a_state_point_without_runs_is_scaled_along_the_parameters_it_differs_in():
    """The events of zeta0 = 0.5 at N = 1000, which has no run: those of zeta0 = 1 at N = 1000
    times the ratio zeta0 = 0.5 / 1 of the line at N = 16000 (the only one along zeta0); beyond
    the line's end (zeta0 = 0.25) the ratio is held at its end's."""
    runs = [record(measured=30.0, before=20.0, key=f"a{i}") for i in range(5)]
    runs += [record(measured=20.0, before=10.0, particles=16000, key="b"),
             record(measured=40.0, before=30.0, particles=16000, bare_friction=0.5, key="c")]
    m = model(*runs)
    for z0 in (0.5, 0.25):
        p = params(bare_friction=z0)
        estimate, basis = m.seconds(p)
        assert estimate == pytest.approx(expected(p, 30.0 * 2.0, 20.0 * 3.0, 3e-7))
        assert "zeta0 1 F 250 N 1000" in basis and "scaled along bare_friction" in basis
    # another force has no line along it: the nearest state point's events, unscaled, and it says so
    p = params(force=300.0)
    estimate, basis = m.seconds(p)
    assert estimate == pytest.approx(expected(p, 30.0, 20.0, 3e-7)) and "scaled" not in basis


def test_an_explicit_driving_temperature_scales_the_collisions_by_its_square_root():
    m = model(*(record(key=str(i)) for i in range(5)))
    p = params(driving_temperature=10.0)  # four times the runs' 2.5
    assert m.seconds(p)[0] == pytest.approx(expected(p, 60.0, 20.0, 3e-7))


def test_without_records_a_typical_rate_and_records_without_counts_price_nothing():
    p = params()
    for m in (model(), model({"key": "x", "parameters": p.to_dict(), "wall_seconds": 5.0, "summary": {}})):
        estimate, basis = m.seconds(p)
        assert estimate == pytest.approx(cost.DEFAULT_RATE * 1000 * (growth_time(p) + 250.0))
        assert "no run records" in basis


def test_the_committed_model_reads_the_complete_records_of_the_cache(tmp_path, monkeypatch):
    for i in range(5):
        (tmp_path / f"k{i}.json").write_text(json.dumps(dict(record(key=f"k{i}"), complete=True)))
    (tmp_path / "k0.sim.json").write_text("{}")  # a simulator output, not a record
    (tmp_path / "k9.json").write_text(json.dumps(dict(record(per_event=1.0, key="k9"), complete=False)))
    monkeypatch.setattr(paths, "FULL_CACHE", tmp_path)
    cost.committed_model.cache_clear()
    try:
        assert cost.seconds(params())[0] == pytest.approx(expected(params(), 30.0, 20.0, 3e-7))
        (tmp_path / "k5.json").write_text("{not json")
        cost.committed_model.cache_clear()
        with pytest.raises(ValueError, match=f"^{tmp_path / 'k5.json'}: not a readable run record"):
            cost.seconds(params())
    finally:
        cost.committed_model.cache_clear()


def test_the_state_point_is_the_campaigns():
    """cost.POINT_PARAMETERS are campaign.point.StatePoint's fields (the simulator cannot import
    the campaign, which imports it)."""
    from microrheology.campaign.point import StatePoint

    assert cost.POINT_PARAMETERS == StatePoint._fields


#: divisions of a run's wall seconds by something that is not a constant (a rate) outside
#: simulator/cost.py: none (a new one fails)
OTHER_RATES: set = set()


def test_only_the_cost_model_makes_a_rate_of_wall_seconds():
    """The one-model rule: a second rate model (wall seconds over events, time units, particle-time
    units, ...) outside simulator/cost.py fails here."""
    root = Path(cost.__file__).parents[1]
    found = set()
    for path in sorted(root.rglob("*.py")):
        tree = ast.parse(path.read_text())
        for fn in (n for n in ast.walk(tree) if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef))):
            for node in ast.walk(fn):
                if (isinstance(node, ast.BinOp) and isinstance(node.op, ast.Div) and "wall" in ast.unparse(node.left)
                        and not isinstance(node.right, ast.Constant)):
                    found.add((path.relative_to(root).as_posix(), fn.name))
    assert {f for f in found if f[0] != "simulator/cost.py"} == OTHER_RATES
    assert ("simulator/cost.py", "of") in found
