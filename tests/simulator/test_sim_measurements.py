"""The measurement units: names and columns are unique, and what a unit backfills from a run's
stored arrays (for runs cached before it) is what it reports for a run made now."""
import math

import pytest

from microrheology.campaign import tables
from microrheology.simulator import SimulationParameters, measurements, simulate
from microrheology.track import GOLDEN_SLOPE


def test_registry_names_and_columns_are_unique():
    names = [m.name or type(m).__name__ for m in measurements.REGISTRY]
    assert len(names) == len(set(names))
    cols = [c.name for c in measurements.columns()]
    assert len(cols) == len(set(cols)) and not set(cols) & set(tables.BASE_COLUMNS)
    assert set(measurements.OPTIONAL) == {"maps", "transverse_current"}


@pytest.mark.parametrize("slope", [0.0, GOLDEN_SLOPE])
def test_backfill_from_the_arrays_equals_the_summary_of_a_run_made_now(slope):
    """For every measurement that backfills (stationarity, perpendicular error, lap time)."""
    p = SimulationParameters(packing_fraction=0.6, restitution=0.9, driving_temperature=1.0, force=100.0,
                             particles=150, duration=6.0, equilibration=1.0, seed=21, pull_slope=slope)
    r = simulate(p, show_progress=False)
    record = {"parameters": p.to_dict(), "summary": r.summary}
    for m in measurements.REGISTRY:
        filled = m.backfill(record, r.arrays)
        assert set(filled) == set(m.backfill_keys)
        for k, v in filled.items():  # the same quantity, to rounding (block means against first/last samples)
            assert v == pytest.approx(r.summary[k], rel=1e-12, nan_ok=True), k
    # the perpendicular velocity vanishes within its error (pulled along e_F, any direction)
    assert abs(r.summary["intruder_velocity_perpendicular"]) < 4 * r.summary["intruder_velocity_perpendicular_error"]


def test_lap_time_is_the_box_over_the_velocity_along_x():
    from microrheology.simulator.measurements.laps import lap_time

    p = SimulationParameters(packing_fraction=0.6, restitution=0.9, driving_temperature=1.0, force=100.0,
                             particles=150, duration=6.0, equilibration=1.0, seed=21, pull_slope=GOLDEN_SLOPE)
    r = simulate(p, show_progress=False).summary
    vx = r["intruder_velocity"] / math.hypot(1.0, GOLDEN_SLOPE) - r["intruder_velocity_perpendicular"] * GOLDEN_SLOPE \
        / math.hypot(1.0, GOLDEN_SLOPE)
    assert r["lap_time"] == pytest.approx(r["box_side"] / vx, rel=1e-9)
    assert lap_time(100.0, -4.0) == 25.0 and math.isnan(lap_time(100.0, 0.0))


def test_one_friction_for_a_run_and_for_a_state_point():
    """F/<v> was computed in motion.reduce (valid when F v > 0) and again in tables.friction_rows
    (valid when v > 0): one function now, defined where the intruder moves the way it is pulled."""
    from microrheology.simulator.measurements.motion import friction

    assert friction(3.0, 1.5, 0.15) == (2.0, 3.0 * 0.15 / 1.5**2)
    assert friction(-3.0, -1.5, 0.15) == (2.0, 3.0 * 0.15 / 1.5**2)  # pulled against -x: the same zeta, error > 0
    for force, v in ((3.0, -1.5), (0.0, 1.5), (3.0, 0.0), (3.0, math.nan)):
        assert all(math.isnan(x) for x in friction(force, v, 0.1)), (force, v)
    run = {"summary": {"intruder_velocity": 1.5, "intruder_velocity_error": 0.15, "simulated_time": 10.0,
                       "temperature": 1.0, "driving_temperature": 1.0, "tc_fraction": 0.0, "max_overlap": 0.0}}
    rec = {"parameters": dict(packing_fraction=0.8, restitution=0.9, bare_friction=1.0, pulling_force=3.0,
                              particles=1000, equilibration=50.0), "seed": 1, **run}
    row = tables.friction_rows([rec, dict(rec, seed=2)])[0]
    assert (row["friction"], row["friction_error"]) == friction(3.0, row["intruder_velocity"],
                                                                 row["intruder_velocity_error"])
    assert row["friction"] == 2.0
