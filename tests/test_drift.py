"""The host-drift relations (microrheology.drift): exact identities and limits."""
import math

import numpy as np
import pytest

from microrheology import drift


def test_summed_velocity_is_the_momentum_balance():
    f, v, n, z0 = 5.0, 0.0075, 1000, 1.0
    u = drift.host_velocity(f, v, n, z0)
    assert v + (n - 1) * u == pytest.approx(f / z0, rel=1e-14)


@pytest.mark.parametrize("n", [2, 250, 1000, 10**6])
def test_round_trip_lab_host_lab(n):
    zeta, f = min(300.0, 0.3 * n), 5.0  # below the bound zeta < N zeta0 (see below)
    zh, dzh = drift.host_frame_friction(f, f / zeta, 0.01 * f / zeta, n)
    back, dback = drift.lab_friction(zh, dzh, f, n)
    assert back == pytest.approx(zeta, rel=1e-12)
    assert dback == pytest.approx(0.01 * zeta, rel=1e-9)  # the error maps back too


def test_large_box_limit_and_bound():
    # N -> inf: no drift, host frame = lab frame
    zh, _ = drift.host_frame_friction(5.0, 5.0 / 664.0, 0.0, 10**9)
    assert zh == pytest.approx(664.0, rel=1e-5)
    # the lab friction of N disks stays below N zeta0 for any positive host-frame friction
    for zh in (1.0, 1e3, 1e6, 1e12):
        z, _ = drift.lab_friction(zh, 0.0, 5.0, 1000, bare_friction=2.0)
        assert z < 1000 * 2.0
    assert drift.lab_friction(1e12, 0.0, 5.0, 1000)[0] == pytest.approx(1000.0, rel=1e-6)
    # an intruder slower than the host mean has no host-frame friction
    assert math.isnan(drift.host_frame_friction(5.0, 0.001, 0.0, 1000)[0])


def test_negative_force_mirrors():
    a = drift.host_frame_friction(5.0, 0.0075, 0.0003, 1000)
    b = drift.host_frame_friction(-5.0, -0.0075, 0.0003, 1000)
    assert a == pytest.approx(b)


@pytest.mark.parametrize("kw,name", [(dict(particles=1), "particles"), (dict(bare_friction=0.0), "bare_friction"),
                                     (dict(force=0.0), "force"), (dict(force=math.nan), "force")])
def test_bad_input_names_the_parameter(kw, name):
    args = dict(force=5.0, velocity=0.01, particles=1000, bare_friction=1.0) | kw
    with pytest.raises(ValueError, match=name):
        drift.host_velocity(**args)


def test_frame_points_keep_the_positive_frictions_and_mark_the_resolved_host_frame():
    def row(f, z, zh, dzh):
        return dict(force=f, friction=z, friction_error=0.1 * z, friction_host_frame=zh,
                    friction_host_frame_error=dzh)

    rows = [row(1.0, 50.0, 40.0, 10.0), row(2.0, -3.0, 1.0, 0.1), row(5.0, 20.0, 10.0, 6.0),
            row(10.0, 10.0, math.nan, 1.0), row(20.0, 8.0, -1.0, 0.1)]
    pts = drift.frame_points(rows)
    assert pts["force"].tolist() == [1.0, 5.0, 10.0, 20.0]  # the negative lab friction dropped
    assert pts["friction_error"].tolist() == pytest.approx([5.0, 2.0, 1.0, 0.8])
    # resolved: error below half the value (10/40 yes, 6/10 no), finite, positive
    assert pts["resolved"].tolist() == [True, False, False, False]
    assert all(isinstance(v, np.ndarray) for v in pts.values())
    assert drift.frame_points([])["force"].size == 0
