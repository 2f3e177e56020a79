"""The large-force section's reductions (report.large_force) on synthetic limit tables of known answer."""
import math
from types import SimpleNamespace

import numpy as np
import pytest

from microrheology import large_force as lf
from microrheology.report import large_force as report

SIZES = (1000, 4000, 16000, 64000)


def row(force, n, friction, stationary=True, error=0.1, temperature=None):
    return {"packing_fraction": 0.8, "restitution": 0.9, "bare_friction": 1.0, "particles": n, "force": force,
            "friction": friction, "friction_error": error, "pull_slope": 0.0, "stationary": stationary,
            "temperature": 1.0 + 1000.0 / n if temperature is None else temperature, "ahead_temperature": 1.0}


def entries(off_at_64000=0.0, flag=False):
    """zeta = sqrt(F) (10 + 1000/N) at F 1000 and 5000 (a 1/N line of limit 10 sqrt(F)); the
    N = 64000 run at F = 5000 shifted by ``off_at_64000`` and flagged not stationary if ``flag``."""
    rows = [row(F, n, math.sqrt(F) * (10 + 1000.0 / n) - (off_at_64000 if (F, n) == (5000, 64000) else 0.0),
                stationary=not (flag and (F, n) == (5000, 64000)))
            for F in (1000, 5000) for n in SIZES]
    return lf.limit_table(rows, 0.9)


def test_a_run_that_is_not_stationary_is_flagged_and_the_line_refitted_without_it():
    t = entries(off_at_64000=50.0, flag=True)
    assert report.unstationary(t[1]) == [64000] and report.unstationary(t[0]) == []
    s = report.stationary_limit(t[1])
    assert s.intercept == pytest.approx(10 * math.sqrt(5000)) and s.chi2 == pytest.approx(0, abs=1e-9)
    assert t[1]["limit"].chi2 > 100  # the line through the shifted run fails
    assert report.stationary_limit(t[0]) is None  # nothing to drop
    lines, limits, consistent = report.table_lines({0.9: t})
    assert "64000$^*$:" in lines[1] and "$^*$" not in lines[0]
    assert limits == 2 and consistent == 0  # the N = 64000 box lies 0.0156 sqrt(F) (> 2 errors) above its limit
    text = report.flagged_text({0.9: t})
    assert "$F_{ex}=5000$, $N=64000$" in text and "$\\chi^2=0.0$" in text
    assert report.flagged_text({0.9: entries()}) == "none"


def test_the_top_exponent_says_what_pair_it_is():
    t = entries()
    ex = report.top_exponent(t, crossover=2000.0)
    assert ex["size"] == 64000 and ex["forces"] == (1000.0, 5000.0)
    assert ex["exponent"] == pytest.approx(0.5, abs=1e-12)  # zeta ~ sqrt(F) at every N
    assert "inside the crossover" in ex["what"] and "not stationary" not in ex["what"]
    ex = report.top_exponent(entries(flag=True), crossover=500.0)
    assert ex["what"] == "the run at $F_{ex}=5000$ not stationary"
    assert report.top_exponent(entries(), None)["what"] == "above the crossover, stationary runs"
    assert report.top_exponent(t[:1], 2000.0) is None


def test_points_per_box_limits_and_exponent_series():
    t = entries()
    f, z, e = report.size_points(t, 4000)
    assert list(f) == [1000, 5000] and z == pytest.approx(np.sqrt(f) * 10.25)
    assert report.size_points(t, 123)[0].size == 0
    f, z, _ = report.limit_points(t)
    assert z == pytest.approx(10 * np.sqrt(f))  # both limits justified: the three forms agree
    _, s, _ = report.exponent_series(t, None)
    assert s == pytest.approx([0.5])
    assert report.exponent_series(t[:1], 1000) is None


def test_the_collapse_spread_vanishes_for_boxes_on_one_scaled_curve():
    # zeta(F; T) = sqrt(T) g(F/T) with g(x) = x^0.3: each box at its own T, one curve after scaling
    rows = [row(F, n, math.sqrt(T) * (F / T) ** 0.3, temperature=T) for n, T in ((1000, 2.0), (4000, 1.5))
            for F in (1000, 2000, 4000, 8000)]
    t = lf.limit_table(rows, 0.9)
    assert report.collapse_spread(t, report.SPREADS["LFSpreadBox"]) == pytest.approx(0, abs=1e-12)
    assert report.collapse_spread(t, report.SPREADS["LFSpreadRaw"]) > 0.01


def test_sweep_records_and_numbers():
    tasks = [SimpleNamespace(key=lambda: "a")]
    assert report.sweep_records([{"key": "a"}, {"key": "b"}], tasks) == [{"key": "a"}]
    n = report.numbers({0.9: entries(flag=True), 0.1: []}, 2000.0, 1.234, 0.031)
    assert set(n) == set(report.NUMBERS.names)
    assert n["LFExpTop"] == "0.50" and n["LFExpTopSize"] == 64000 and n["LFMegabytes"] == "1.2"
    assert n["LFSetUpShare"] == "3" and n["LFRuns"] == 8
