"""The track section's generated text (``report.track``) on small synthetic tables."""
import math
from types import SimpleNamespace

import pytest

from microrheology.report import track as report_track


def _run(phi, z):
    return SimpleNamespace(packing_fraction=phi, stationarity_z=z, stationary=abs(z) <= 3.0)


def test_failing_text_counts_chance_and_the_dilute_runs_falling_within_the_run():
    tested = [_run(0.8, 0.1)] * 996 + [_run(0.8, -3.5), _run(0.2, 4.0), _run(0.05, 3.3), _run(0.2, -3.1)]
    text = report_track.failing_text(tested)
    chance = 1000 * math.erfc(3.0 / math.sqrt(2.0))
    assert chance == pytest.approx(2.7, abs=0.01)
    assert text.startswith("4 of the 1000 runs fail, about 3 expected by chance")
    assert "3 of them are dilute-host runs" in text and "2 of those with the friction of the first half above" in text
