"""The state-point type: six keys in the table's order, records before the tilted pull read as
pulled along x, ordered as the plain tuples it replaces; and the one type every table, status and
sweep groups by, so that a seventh key added in one place only fails here."""
import dataclasses

import pytest

from microrheology.campaign import plan as campaign_plan, point, status, tables
from microrheology.campaign.point import StatePoint
from microrheology.simulator import SimulationParameters
from microrheology.track import GOLDEN_SLOPE

#: columns that carry a simulator parameter's name but are no part of the state point: friction.csv's
#: driving temperature is the runs' mean resolved value ("auto" -> T_dr); runs.csv's equilibration
#: and seed belong to one run (the superseded-runs rule reads the equilibration)
MEASURED_NOT_KEYS = {"friction": {"driving_temperature"}, "runs": {"equilibration", "seed"}}
#: per field: a value other than the one of ``record``'s base parameters (each exact in the tables'
#: ten significant digits, so that a point read back from a CSV compares equal)
OTHER = {"packing_fraction": 0.5, "restitution": 0.7, "bare_friction": 2.0, "force": 7.0, "particles": 60,
         "pull_slope": 0.5}


def test_state_point_of_parameters_old_and_new():
    old = SimulationParameters(force=5.0, particles=250).to_dict()
    assert "pull_slope" not in old  # a record made before the tilted pull existed
    p = StatePoint.of(old)
    assert p == (0.8, 0.9, 1.0, 5.0, 250, 0.0) and p.is_axial()
    tilted = StatePoint.of(SimulationParameters(force=5.0, particles=250, pull_slope=GOLDEN_SLOPE).to_dict())
    assert not tilted.is_axial() and tilted.pull_slope == GOLDEN_SLOPE
    assert sorted([tilted, p, StatePoint(0.8, 0.9, 1.0, 1.0, 250)]) == sorted(
        [tuple(tilted), tuple(p), (0.8, 0.9, 1.0, 1.0, 250, 0.0)])
    assert p.label() == "phi 0.8 eps 0.9 zeta0 1 F 5 N 250" and tilted.label().endswith("N 250 tilted")
    assert point.axial(point.slope_of(old)) and not point.axial(point.slope_of(tilted.parameters()))


def test_the_fields_are_the_tables_columns_and_the_simulators_parameters():
    fields = set(StatePoint._fields)
    parameters = {f.name for f in dataclasses.fields(SimulationParameters)}
    p = StatePoint(0.5, 0.7, 2.0, 7.0, 60, GOLDEN_SLOPE)
    assert fields <= parameters and StatePoint.of(p.parameters()) == p
    assert p.parameters() == {k: v for k, v in SimulationParameters(**p._asdict()).to_dict().items() if k in
                              p.parameters()}  # as a record stores them
    for name, columns in (("friction", tables.FRICTION_COLUMNS), ("runs", tables.RUN_COLUMNS)):
        assert fields <= set(columns), name
        # the other way round: a simulator parameter in a table is a state-point key (or named as measured)
        as_columns = {c for c in columns if c in parameters}
        assert as_columns - MEASURED_NOT_KEYS[name] == fields, name
    assert set(OTHER) == fields  # this test's own list follows the type


def record(key, **change):
    """A steady run at (phi 0.8, eps 0.9, zeta0 1, F 5, N 30, along x), one field of its state point
    changed (``change``, by field name)."""
    base = StatePoint(0.8, 0.9, 1.0, 5.0, 30)._replace(**change)
    p = dict(base.parameters(), duration=10.0, equilibration=1.0)
    if base.is_axial():
        p.pop("pull_slope")  # as SimulationParameters.to_dict leaves it out
    summary = {"intruder_velocity": 1.0, "intruder_velocity_error": 0.1, "temperature": 1.0,
               "driving_temperature": 1.0, "simulated_time": 10.0, "tc_fraction": 0.0, "max_overlap": 0.0}
    return {"key": key, "seed": 1, "wall_seconds": 1.0, "parameters": p, "summary": summary}


def task_of(p: StatePoint):
    return campaign_plan._task(p.packing_fraction, p.restitution, p.force, p.particles, 10.0, 1.0, 1, p.bare_friction,
                               **({} if p.is_axial() else {"pull_slope": p.pull_slope}))


@pytest.mark.parametrize("field", StatePoint._fields)
def test_every_field_keeps_state_points_apart_everywhere(field, tmp_path):
    recs = [record("a"), record("b", **{field: OTHER[field]})]
    points = {StatePoint.of(r["parameters"]) for r in recs}
    assert len(points) == 2
    for rows, columns in ((tables.friction_rows(recs), tables.FRICTION_COLUMNS),
                          (tables.run_rows(recs), tables.RUN_COLUMNS)):
        assert {StatePoint.of_row(r) for r in rows} == points  # one row each, read back to its point
        (tmp_path / "t.csv").write_text(tables.rows_to_csv(rows, columns))
        assert {StatePoint.of_row(r) for r in tables.read_table(tmp_path / "t.csv")} == points
    tasks = [task_of(p) for p in sorted(points)]
    assert {StatePoint.of(t.parameters) for t in tasks} == points  # the plan's tasks carry the point
    rows = status.plan_status({"s": tasks}, [])
    assert {StatePoint.of_row(r) for r in rows} == points and all(r["planned"] == 1 for r in rows)
    assert tables.superseded_runs(recs + [dict(record("c", **{field: OTHER[field]}), key="new",
                                               parameters=dict(recs[1]["parameters"], equilibration=5.0))],
                                  {"new"}) == {"b": ["new"]}  # only the rerun's own point
