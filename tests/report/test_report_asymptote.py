"""The asymptote section's study and numbers on synthetic friction-table rows of known Phi(x)."""
import math

import pytest

from microrheology import track
from microrheology.report import asymptote as report

PHI0, SLOPE = 1.3, 14.0


def _row(force, z0, n, stationary=True, temperature=1.0):
    # Phi(x) = PHI0 + SLOPE x exactly in the limit, with a 1/N correction of the box
    x = z0 / math.sqrt(force)
    zeta = math.sqrt(force) * (PHI0 + SLOPE * x) * (1 + 200.0 / n)
    return {"packing_fraction": 0.8, "restitution": 0.9, "bare_friction": z0, "force": force, "particles": n,
            "pull_slope": track.GOLDEN_SLOPE, "friction": zeta, "friction_error": 1e-3 * zeta,
            "friction_host_frame": zeta, "friction_host_frame_error": 1e-3 * zeta, "temperature": temperature,
            "driving_temperature": 1.0, "stationary": stationary}


def _rows():
    out = [_row(f, 1.0, n) for f in (1000.0, 5000.0, 20000.0) for n in (4000, 16000, 64000)]
    out += [_row(5000.0, z0, n) for z0 in (0.25, 0.5) for n in (16000, 64000)]
    out += [_row(20.0, 1.0, 4000)]  # a slow intruder: the driving matters there (left out)
    out += [_row(2000.0, 1.0, 16000, stationary=False)]  # fails its stationarity test: not a point
    return out


def test_phi0_is_the_intercept_of_the_exact_law_and_the_power_law_is_disfavoured():
    s = report.study(_rows())
    assert s.phi0.value == pytest.approx(PHI0, rel=1e-6)
    assert s.phi0.fits["linear"].params[1] == pytest.approx(SLOPE, rel=1e-5)
    assert s.phi0.power_delta_chi2 > 0
    assert len(s.limits) == 5  # three forces at zeta0 = 1, two ladder rungs (16000, 64000)


def test_the_driven_and_the_unstationary_points_stay_out_and_are_counted():
    s = report.study(_rows())
    assert all(p["force"] != 2000.0 for p in s.points)
    values = report.numbers(s)
    assert list(values) == list(report.NUMBER_NAMES)
    assert values["AsLeftOut"] == 1
    assert values["AsPhiZero"] == f"{PHI0:.3f}"


def test_the_exponent_between_the_top_limits_follows_from_phi():
    s = report.study(_rows())
    top = s.limit_exponents[-1]
    x0, x1 = 1 / math.sqrt(5000.0), 1 / math.sqrt(20000.0)
    expected = 0.5 + math.log((PHI0 + SLOPE * x1) / (PHI0 + SLOPE * x0)) / math.log(4.0)
    assert top.value == pytest.approx(expected, rel=1e-6)


def test_without_data_the_numbers_are_dashes():
    values = report.numbers(report.study([]))
    assert values["AsPhiZero"] == "--" and values["AsSpreadRms"] == "--"


def test_the_figure_series_are_the_boxes_of_the_study():
    s = report.study(_rows())
    assert {p["particles"] for p in report.box_points(s, 16000)} == {16000}
    assert len(report.box_points(s, 16000)) == 5  # F 1000, 5000 (zeta0 0.25, 0.5, 1), 20000; F 2000 not stationary
    forces, friction, error = report.box_series(s, 64000)
    assert forces == [1000.0, 5000.0, 20000.0] and len(friction) == len(error) == 3
    assert report.box_series(s, 256000) == ([], [], [])


def test_a_limit_off_the_line_fails_the_central_form_and_the_numbers_say_which():
    # the F = 5000, zeta0 = 1 boxes (x = 0.0141, inside the others' x range) 5 % above the law
    rows = [dict(r, friction=r["friction"] * (1.05 if (r["force"], r["bare_friction"]) == (5000.0, 1.0) else 1.0))
            for r in _rows()]
    s = report.study(rows)
    assert not s.phi0.valid
    k, worst = report.worst_limit(s)
    assert worst["force"] == 5000.0 and worst["bare_friction"] == 1.0
    assert abs(s.phi0.residuals[k]) == max(abs(r) for r in s.phi0.residuals)
    text = report.numbers(s)["AsPhiZeroForms"]
    assert text.startswith("linear: ") and "/3, fails)" in text.split(";")[0]
    assert "these limits give no $\\Phi(0)$" in text and "$F_{ex}=5000$, $\\zeta_0=1$" in text
    assert "fails its" not in report.numbers(report.study(_rows()))["AsPhiZeroForms"]


def test_the_verdict_clause_gives_phi0_only_where_the_line_holds():
    good = report.numbers(report.study(_rows()))["AsPhiZeroVerdict"]
    assert good.startswith(f"through the limits $\\Phi(0)={PHI0:.3f}\\pm")
    rows = [dict(r, friction=r["friction"] * (1.05 if (r["force"], r["bare_friction"]) == (5000.0, 1.0) else 1.0))
            for r in _rows()]
    bad = report.numbers(report.study(rows))["AsPhiZeroVerdict"]
    assert bad.startswith("the limits do not answer it yet") and "fails its $\\chi^2$ test" in bad
    assert report.numbers(report.study([]))["AsPhiZeroVerdict"] == "--"
