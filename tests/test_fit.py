"""Fitting the schematic model to correlators: recovers known parameters from model-made data."""
import numpy as np
import pytest

from microrheology import fit, mct

TIMES = np.logspace(-2, 3, 60)


def _synthetic(v_A, sigma, forces, s=1.0, noise=0.0, seed=0):
    rng = np.random.default_rng(seed)
    host = mct.solve_host(sigma)
    return {F: (TIMES, fit.model_correlator(TIMES, F, v_A, sigma, time_scale=s, host=host)
                + noise * rng.standard_normal(TIMES.size)) for F in forces}


def test_model_correlator_starts_at_one_and_is_bounded():
    y = fit.model_correlator(np.array([1e-9, 1.0, 1e6]), 250.0, 200.0, -0.05)
    assert y[0] == pytest.approx(1.0, abs=1e-6)
    assert np.all(np.abs(y) <= 1.0 + 1e-9)


def test_recovers_parameters_from_noisy_model_data():
    data = _synthetic(120.0, -0.08, (1.0, 250.0), noise=0.005)
    res = fit.fit_correlators(data, p0=(200.0, -0.05))
    assert res.success
    assert res.v_A == pytest.approx(120.0, rel=0.1)
    assert res.sigma == pytest.approx(-0.08, abs=0.01)
    assert res.rms < 0.01  # the noise level, not more
    # the stated errors are consistent with the actual deviation (within 5 sigma)
    assert abs(res.sigma + 0.08) < 5 * res.sigma_error + 1e-4


def test_recovers_time_scale_when_asked():
    data = _synthetic(150.0, -0.06, (1.0, 250.0), s=3.0)
    plain = fit.fit_correlators(data, p0=(200.0, -0.05))
    scaled = fit.fit_correlators(data, p0=(200.0, -0.05, 1.0), time_scale=True)
    assert scaled.time_scale == pytest.approx(3.0, rel=0.05)
    assert scaled.rms < 1e-3
    assert scaled.rms < plain.rms


def test_bad_input():
    with pytest.raises(ValueError, match="data"):
        fit.fit_correlators({})
    with pytest.raises(ValueError, match="closure"):
        fit.fit_correlators(_synthetic(100.0, -0.05, (1.0,)), closure="cubic")
    with pytest.raises(ValueError, match="sigma"):
        fit.fit_correlators(_synthetic(100.0, -0.05, (1.0,)), p0=(100.0, 0.5))


def test_time_scale_start_value_finds_a_distant_scale():
    # model time = simulation time / 2e-3: far from s = 1, reached only through the start guess
    times = np.logspace(-4, 2, 60)
    host = mct.solve_host(-0.06)
    data = {F: (times, fit.model_correlator(times, F, 150.0, -0.06, time_scale=2e-3, host=host))
            for F in (1.0, 250.0)}
    res = fit.fit_correlators(data, p0=(200.0, -0.05), time_scale=True)
    assert res.time_scale == pytest.approx(2e-3, rel=0.05)
    assert res.rms < 1e-3


def test_friction_fit_recovers_parameters_from_model_curve():
    F = np.array([0.5, 1, 2, 5, 10, 20, 50, 100, 250, 500, 1000])
    truth = mct.friction_curve(-0.07, 120.0, F, "quadratic", "real-prefactor-abs")
    rng = np.random.default_rng(1)
    noisy = truth * (1 + 0.01 * rng.standard_normal(F.size))
    res = fit.fit_friction(F, noisy, 0.01 * noisy, p0=(200.0, -0.05))
    assert res.v_A == pytest.approx(120.0, rel=0.05)
    assert res.sigma == pytest.approx(-0.07, abs=0.005)
    assert res.chi2_per_dof < 3
    with pytest.raises(ValueError, match="friction"):
        fit.fit_friction(F, -noisy, noisy)
