"""The simulator-validation reductions (report.validation) on synthetic simulation results."""
import json
import math
from types import SimpleNamespace

import numpy as np
import pytest

from microrheology.report import validation
from microrheology.report.references import boltzmann_drag, cooling_slope, henderson, virial_collision_rate


def summary(**kw):
    base = dict(compressibility_factor=2.0, temperature=1.0, collision_rate_per_particle=3.0, energy_start=1.0,
                energy_end=1.0 + 1e-9, max_overlap=1e-12, psi6=0.01, friction=10.0, friction_error=0.1,
                intruder_velocity=100.0, intruder_velocity_error=0.5, intruder_vy_variance=1.5, intruder_collisions=500)
    return {**base, **kw}


def fake_run(seen):
    """A ``run`` that records its parameters and returns Henderson's Z, a cooling law and fixed summaries."""
    def run(p):
        seen.append(p)
        c = np.linspace(0.0, 16.0, 33)
        T = np.exp(cooling_slope(p.restitution) * c) if p.bare_friction == 0.0 and p.restitution < 1 else c
        return SimpleNamespace(summary=summary(compressibility_factor=henderson(p.packing_fraction)),
                               arrays={"block_collisions": c * p.particles / 2, "block_host_temperature_instant": T})
    return run


def test_each_check_runs_its_state_point_and_reduces_it():
    seen = []
    rows = validation.henderson_rows(fake_run(seen))
    assert [q["phi"] for q in rows] == list(validation.HENDERSON_PACKINGS) and len(seen) == 4
    assert all(q["z"] == pytest.approx(q["zh"]) for q in rows)
    assert rows[0]["omega_v"] == pytest.approx(virial_collision_rate(henderson(0.3), 1.0))
    cool = validation.cooling(fake_run(seen))
    assert cool["slope"] == pytest.approx(cool["exact"], rel=1e-9)  # an exact exponential
    halved = validation.halving(fake_run(seen))
    assert set(halved) == set(validation.KICK_INTERVALS) and [p.kick_interval for p in seen[-2:]] == [0.02, 0.01]
    dil = validation.dilute(fake_run(seen))
    assert dil["boltzmann"] == pytest.approx(boltzmann_drag(seen[-1]))
    scan = validation.dilute_scan(fake_run(seen))
    assert list(scan) == list(validation.SCAN_SIZES) and scan[1000][0] == pytest.approx(10.0 / boltzmann_drag(seen[-3]))


def test_calibrations_are_read_where_cached(tmp_path):
    (tmp_path / "phi0.8_eps0.9_zeta1_xs0.5_dt0.02_tc1e-05.json").write_text(json.dumps({"driving_temperature": 1.2}))
    cal = validation.calibrations(tmp_path)
    assert cal[0.9] == {"driving_temperature": 1.2} and cal[0.7] is None and cal[0.1] is None


def test_numbers_and_table_from_known_results():
    rows = [dict(phi=0.3, z=2.02, zh=2.0, omega=3.0, omega_v=3.03, de=1e-9, ov=1e-12, psi6=0.01)]
    cool = {"slope": -0.0095, "exact": -0.0095 * 1.01}
    s = summary()
    cal = {0.9: dict(driving_temperature=1.1, uncertainty=0.01, enskog_estimate=1.2, psi6=0.02, psi6_local=0.5,
                     tc_fraction=1e-4), 0.7: None, 0.1: None}
    n = validation.numbers(rows, cool, s, {0.02: s, 0.01: s}, {"summary": s, "boltzmann": 5.0, "rate_ratio": 0.9},
                           {1000: (0.8, 0.01, 3.0), 4000: (0.9, 0.01, 1.5), 16000: (1.0, 0.01, 1.1)}, cal)
    assert n["SimHendersonMaxDev"] == "1.0" and n["SimVirialMaxDev"] == "0.99" and n["SimCoolingDev"] == "-1.0"
    assert n["SimDiluteRatio"] == "2.000" and n["SimScanRatioC"] == "1.000" and n["SimTdrA"] == "1.100"
    assert "SimTdrB" not in n and math.isclose(float(n["SimMaxOverlap"]), 1e-12)
    assert "0.3 & 2.020 & 2.000 & +1.00\\%" in validation.henderson_table(rows)
