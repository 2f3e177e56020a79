"""Maps of the host (measurements.maps): binning on hand-made configurations, the fields from the
sums, and that asking for maps leaves the dynamics bit for bit as they are."""
import math

import numpy as np
import pytest

from microrheology import track
from microrheology.simulator import SimulationParameters, simulate
from microrheology.simulator.measurements import maps


def test_window_bins_follow_the_pull_direction_and_rotate_velocities():
    L = 400.0
    s = track.GOLDEN_SLOPE
    ex, ey = 1 / math.hypot(1, s), s / math.hypot(1, s)
    intr = np.array([100.0, 100.0])
    # one host disk 11 ahead along e_F, 5 to the left across it, moving along e_F with speed 2
    host = intr + 11.0 * np.array([ex, ey]) + 5.0 * np.array([-ey, ex])
    pos = np.array([intr, host, [300.0, 300.0]])
    vel = np.array([[0.0, 0.0], [2 * ex, 2 * ey], [0.0, 1.0]])
    mass = np.array([4.0, 1.0, 1.5625])
    radii = np.array([2.0, 1.0, 1.25])
    win, box = maps.map_sums(pos, vel, mass, radii, 0, L, 100.0, s)
    behind, ahead, half, na, nc = maps.window(L)
    ia, ic = int((11.0 + behind) // maps.MAP_BIN), int((5.0 + half) // maps.MAP_BIN)
    row = win[ic * na + ia]
    assert row[0] == 1 and row[1] == 1.0 and row[2] == pytest.approx(2.0) and row[3] == pytest.approx(0.0, abs=1e-12)
    assert win[:, 0].sum() == 1            # the far disk is outside the window, the intruder is not binned
    assert box[:, 0].sum() == 2 and box[:, 1].sum() == pytest.approx(1.0 + 1.5625)
    # pulled the other way (F < 0): the same disk is behind and the velocity points against the pull
    win_back, _ = maps.map_sums(pos, vel, mass, radii, 0, L, -100.0, s)
    ib = int((-11.0 + behind) // maps.MAP_BIN)
    assert win_back[int((-5.0 + half) // maps.MAP_BIN) * na + ib][2] == pytest.approx(-2.0)


def test_fields_from_the_sums():
    # two samples; bin 0 saw disks of mass 1 with velocities (1, 0) and (-1, 0): T = 1/2 per dof, v = 0
    sums = np.array([[2.0, 2.0, 0.0, 0.0, 2.0, 1.2], [0, 0, 0, 0, 0, 0]])
    f = track.map_fields(sums, samples=2, bin_area=4.0)
    assert f["density"][0] == 2 / (2 * 4.0) and f["velocity_1"][0] == 0.0
    assert f["temperature"][0] == pytest.approx(0.5) and f["psi6"][0] == pytest.approx(0.6)
    assert math.isnan(f["temperature"][1])


def test_maps_do_not_change_the_run():
    kw = dict(packing_fraction=0.7, restitution=0.9, driving_temperature=1.0, force=300.0, particles=300,
              duration=2.0, equilibration=0.5, seed=9, pull_slope=track.GOLDEN_SLOPE)
    a = simulate(SimulationParameters(**kw), show_progress=False)
    b = simulate(SimulationParameters(**kw, measure=("maps",)), show_progress=False)
    assert b.summary["map_samples"] == 20
    for k, v in a.arrays.items():
        assert np.array_equal(v, b.arrays[k]), k
    assert b.arrays["map_box"][..., 0].sum() == 20 * 299  # every host disk, every sample
    assert "measure" not in SimulationParameters(**kw).to_dict()
    assert SimulationParameters(**kw, measure=("maps",)).to_dict()["measure"] == ["maps"]
    with pytest.raises(ValueError, match="measure"):
        SimulationParameters(**kw, measure=("mapz",)).validate()
