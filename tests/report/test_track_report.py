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


def test_perpendicular_text_gives_the_rms_and_the_largest_z_of_the_tilted_points():
    def row(slope, vp, err, v=100.0, phi=0.8, force=5000.0, n=16000):
        return {"pull_slope": slope, "intruder_velocity_perpendicular": vp,
                "intruder_velocity_perpendicular_error": err, "intruder_velocity": v,
                "packing_fraction": phi, "force": force, "particles": n}
    rows = [row(0.618, 1.0, 1.0), row(0.618, -2.0, 0.5, v=50.0, phi=0.2), row(0.0, 30.0, 1.0)]  # along x: left out
    text = report_track.perpendicular_text(rows)
    assert text.startswith("over the 2 tilted state points")
    assert f"rms of {math.sqrt((1 + 16) / 2):.2f}" in text and "at most -4.0 ($\\varphi=0.2$" in text
    assert "4.0\\% of the velocity" in text and "at most 4.0\\% at any point" in text
    assert report_track.perpendicular_text([row(0.0, 1.0, 1.0)]) == "no tilted state points yet"


def test_dilute_rates_average_the_seeds_and_count_a_run_once():
    from test_dilute_host import run
    from microrheology.track import GOLDEN_SLOPE

    def frow(slope, z, stationary):
        return dict(packing_fraction=0.2, restitution=0.9, bare_friction=1.0, force=5000.0, particles=16000,
                    pull_slope=slope, friction=z, friction_error=0.35, stationary=stationary)
    axial = [run(0.2, seed=1), run(0.3, seed=2)]
    tilted = [run(0.8, slope=GOLDEN_SLOPE, seed=3)]
    study = SimpleNamespace(records=tilted + axial[:1], axial_dilute=axial,
                            rows=[frow(0.0, 12.84, False), frow(GOLDEN_SLOPE, 35.0, True)])
    text = report_track.dilute_rates(study)
    assert text.startswith("$\\varphi=0.2$, $F_{ex}=5000$: 0.25 along $x$ (2 runs) against 0.80 tilted (1)")
    assert "($\\zeta$ 12.84$\\pm$0.35$^*$ against 35.00$\\pm$0.35)" in text and text.endswith("$^*$: not stationary")


def test_split_summary_counts_the_runs_the_range_of_the_change_and_those_beyond_3_sigma():
    def split(before, after, z):
        return {"before": {"friction": before}, "difference": after - before, "z": z}

    study = report_track.TrackStudy([], [])
    assert report_track.split_summary(study).startswith("no tilted run")
    study.splits = [split(100.0, 98.0, -1.0), split(50.0, 52.0, 2.9)]
    text = report_track.split_summary(study)
    assert text.startswith("2 runs, changes from -2.0\\% to +4.0\\%") and "|z|$ 2.9" in text
    assert text.endswith("none beyond $3\\sigma$")
    study.splits.append(split(10.0, 12.0, -3.5))
    assert report_track.split_summary(study).endswith("1 beyond $3\\sigma$")


def test_pre_approach_text_quotes_each_limit_with_both_errors_and_its_boxes():
    from microrheology.large_force import LimitEstimate

    est = LimitEstimate(199.5, 0.7, 1.2, "1/N", {}, ("1/N", "T-1"), (), (16000, 64000), 1.2)
    study = report_track.TrackStudy([], [])
    assert report_track.pre_approach_text(study).startswith("not available")
    study.pre_approach = [{"force": 20000.0, "estimate": est}, {"force": 1000.0, "estimate": est}]
    text = report_track.pre_approach_text(study)
    assert text.startswith("$F_{ex}=20000$: $\\zeta_\\infty=$199.50$\\pm$0.70 (stat) $\\pm$1.20 (sys, 1/N form")
    assert text.endswith("$N=16000$, $64000$)") and "1000" not in text.replace("16000", "").replace("64000", "")
