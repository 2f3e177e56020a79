"""Fixtures shared by the simulator's tests."""
import pytest

from microrheology.simulator import simulation


@pytest.fixture()
def no_run(monkeypatch):
    """Fail if a run gets as far as its set-up (an input check must come first)."""
    monkeypatch.setattr(simulation, "Run", lambda *a, **k: pytest.fail("the run started before the check"))
    monkeypatch.setattr(simulation, "resolve_driving_temperature",
                        lambda *a, **k: pytest.fail("the calibration started before the check"))
