"""The margin rule of the claims' threshold verdicts (claims.margins)."""
import math

import pytest

from microrheology.report.claims import margins
from microrheology.report.claims.margins import AT_THRESHOLD, Estimate


def test_total_error_adds_stat_and_sys_in_quadrature():
    assert Estimate(1.0, 0.3, 0.4).total == pytest.approx(0.5)
    assert Estimate(1.0, 0.3).total == pytest.approx(0.3)  # systematic error not yet known
    with pytest.raises(ValueError, match="stat"):
        Estimate(1.0, -0.1)
    with pytest.raises(ValueError, match="sys"):
        Estimate(1.0, 0.1, -0.1)


def test_within_one_total_error_of_the_threshold_is_open():
    # the tilted exponent: 0.4499 +- 0.003 against 1/2 +- 0.05
    knife = margins.within(Estimate(0.4499, 0.003, sys_pending=True), 0.5, 0.05)
    assert knife.verdict == AT_THRESHOLD and knife.distance == pytest.approx(-1e-4)
    assert "yes if inside, no if not" in knife.text() and "to $|x-0.5|<0.05$" in knife.text()
    assert margins.within(Estimate(0.47, 0.003), 0.5, 0.05).verdict == "yes"  # 6.7 errors inside
    assert margins.within(Estimate(0.40, 0.003), 0.5, 0.05).verdict == "no"
    # a systematic error can move a verdict to the threshold
    assert margins.within(Estimate(0.455, 0.003), 0.5, 0.05).verdict == "yes"
    assert margins.within(Estimate(0.455, 0.003, 0.01), 0.5, 0.05).verdict == AT_THRESHOLD
    m = margins.within(Estimate(0.47, 0.003, sys_pending=True), 0.5, 0.05)
    assert m.errors == pytest.approx(0.02 / 0.003) and "systematic error not yet included" in m.text()
    assert "not yet included" not in margins.within(Estimate(0.47, 0.003), 0.5, 0.05).text()  # a fit: none to add
    with pytest.raises(ValueError, match="tolerance"):
        margins.within(Estimate(0.47, 0.003), 0.5, -0.05)


def test_one_sided_thresholds_and_their_own_words():
    assert margins.below(Estimate(1.0, 0.1), 2.0).verdict == "yes"
    assert margins.above(Estimate(1.0, 0.1), 2.0, good="a", bad="b").verdict == "b"
    assert margins.above(Estimate(1.95, 0.1), 2.0).verdict == AT_THRESHOLD
    exact = margins.below(Estimate(1.0, 0.0), 2.0)  # no error: decided by the value
    assert exact.verdict == "yes" and math.isinf(exact.errors)


def test_graded_rules_take_the_band_of_the_value_and_the_margin_to_its_nearest_edge():
    edges = ((1.1, "yes"), (1.5, "partly"))
    assert margins.graded(Estimate(1.05, 0.01), edges).verdict == "yes"
    m = margins.graded(Estimate(1.35, 0.01), edges)
    assert m.verdict == "partly" and m.threshold == 1.5 and m.distance == pytest.approx(0.15)
    assert margins.graded(Estimate(1.2, 0.01), edges).threshold == 1.1  # nearer the yes edge
    assert margins.graded(Estimate(2.0, 0.01), edges).verdict == "no"
    knife = margins.graded(Estimate(1.12, 0.05), edges)
    assert knife.verdict == AT_THRESHOLD and knife.sides == ("yes", "partly")
    assert "yes if below, partly if not" in knife.text()
    assert margins.graded(Estimate(1.48, 0.05), edges).sides == ("partly", "no")
    assert margins.graded(Estimate(math.nan, 0.0), edges).verdict == "open"
    with pytest.raises(ValueError, match="increasing"):
        margins.graded(Estimate(1.0, 0.1), ((1.5, "yes"), (1.1, "partly")))


def test_a_margin_of_very_many_errors_is_printed_as_more_than_a_bound():
    assert "+$>$1000 total errors" in margins.below(Estimate(0.001, 1e-9), 0.05).text()
    assert "+4.0 total errors" in margins.below(Estimate(0.01, 0.01), 0.05).text()
