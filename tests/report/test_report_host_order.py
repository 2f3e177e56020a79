"""The host-order section's reductions (report.host_order) on synthetic runs and configurations."""
import math

import numpy as np
import pytest

from microrheology import host_order as ho
from microrheology.report import host_order as report


def record(n=1000, force=5.0, duration=4000.0, slope=0.0, eps=0.9, psi=(0.03, 0.6)):
    return {"parameters": {"packing_fraction": 0.8, "restitution": eps, "bare_friction": 1.0, "pull_slope": slope,
                           "particles": n, "pulling_force": force, "duration": duration},
            "summary": {"psi6": psi[0], "psi6_local": psi[1]}}


def test_host_runs_are_the_main_sweeps_small_force_runs_of_one_box():
    recs = [record(), record(n=250), record(force=50.0), record(slope=0.618), record(eps=0.1),
            record(duration=1000.0)]
    assert report.host_runs(recs, 1000) == [recs[0], recs[5]]
    assert report.host_runs(recs, 1000, 4000.0) == [recs[0]]
    assert report.host_runs(recs, 250) == [recs[1]]
    assert report.psi_values([recs[0], recs[1]]) == pytest.approx(np.array([[0.03, 0.6], [0.03, 0.6]]))
    assert report.psi_values([]).shape == (0, 2)


def lattice_snapshot(n_side=16, spacing=2.2):
    """A triangular lattice in a square periodic box (stretched ~15 %), two species alternating."""
    i, j = np.meshgrid(np.arange(n_side), np.arange(n_side), indexing="ij")
    pos = np.stack([spacing * (i + 0.5 * (j % 2)), spacing * math.sqrt(3) / 2 * j], axis=-1).reshape(-1, 2)
    L = spacing * n_side
    pos[:, 1] *= 2 / math.sqrt(3)
    radii = np.where(np.arange(len(pos)) % 2 == 0, 1.0, 1.25)
    return pos, radii, L, -1


def test_structure_averages_the_snapshots():
    s = lattice_snapshot()
    one, two = report.structure([s], np.linspace(0, 15, 31)), report.structure([s, s], np.linspace(0, 15, 31))
    assert np.allclose(one["g6"], two["g6"], equal_nan=True) and one["like"] == pytest.approx(two["like"])
    assert one["r"] == pytest.approx(np.arange(0.25, 15, 0.5))
    assert np.allclose(one["gr"]["ss"], ho.pair_correlations(*s, np.linspace(0, 15, 31))["ss"])


def test_numbers_from_known_arrays():
    psi = {250: np.array([[0.1, 0.5], [0.3, 0.7]]), 1000: np.array([[0.05, 0.6]])}
    history = np.vstack([np.full((10, 2), 0.1), np.full((10, 2), 0.3)])
    st = {"xi": 3.14, "xi_error": 0.26, "like": (0.512, 0.5)}
    n = report.numbers(psi, history, 40, st, 61.4)
    assert set(n) == set(report.NUMBERS.names)
    assert n["HORunsSmall"] == 2 and n["HOPsiSmall"] == "0.20" and n["HOScaledSmall"] == f"{math.sqrt(250) * 0.2:.1f}"
    assert n["HOPsiEarly"] == "0.100" and n["HOPsiLate"] == "0.300" and n["HOXi"] == "3.1" and n["HOBox"] == "61"
