"""The state-point type: six keys in the table's order, records before the tilted pull read as
pulled along x, and ordered as the plain tuples it replaces."""
from microrheology.campaign import tables
from microrheology.campaign.point import StatePoint
from microrheology.simulator import SimulationParameters
from microrheology.track import GOLDEN_SLOPE


def test_state_point_of_parameters_old_and_new():
    old = SimulationParameters(pulling_force=5.0, particles=250).to_dict()
    assert "pull_slope" not in old  # a record made before the tilted pull existed
    p = StatePoint.of(old)
    assert p == (0.8, 0.9, 1.0, 5.0, 250, 0.0) and p.is_axial()
    tilted = StatePoint.of(SimulationParameters(pulling_force=5.0, particles=250, pull_slope=GOLDEN_SLOPE).to_dict())
    assert not tilted.is_axial() and tilted.pull_slope == GOLDEN_SLOPE
    assert sorted([tilted, p, StatePoint(0.8, 0.9, 1.0, 1.0, 250)]) == sorted(
        [tuple(tilted), tuple(p), (0.8, 0.9, 1.0, 1.0, 250, 0.0)])
    assert StatePoint._fields == tables.POINT_KEYS  # one list of the keys until tables uses the type
    assert all(StatePoint.of(r) == tables.point_of(r) for r in (old, dict(old, pull_slope=GOLDEN_SLOPE)))
