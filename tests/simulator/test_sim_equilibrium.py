"""Elastic NVE monodisperse disks: conservation laws, no overlaps, Henderson EOS, exact virial identity.

Henderson (2D, physics.md Sec. 3): Z = (1 + phi^2/8)/(1 - phi)^2. Exact virial identity for
elastic monodisperse disks: omega = (4/sqrt(pi)) (Z - 1) sqrt(T/m)/sigma, with omega the
collision rate per particle, independent of any model of g(sigma).
"""
import math

import numpy as np
import pytest

from microrheology.report.references import henderson
from microrheology.simulator import SimulationParameters, simulate


def nve(phi, n=400, duration=40.0, seed=1):
    return simulate(SimulationParameters(packing_fraction=phi, restitution=1.0, bare_friction=0.0, particles=n,
                                         small_fraction=1.0, intruder=False, duration=duration,
                                         equilibration=5.0, seed=seed), show_progress=False).summary


@pytest.fixture(scope="module")
def runs():
    # about 2e4 collisions each: the statistical error of omega / omega_virial is ~0.4 percent
    return {phi: nve(phi, duration=dur) for phi, dur in ((0.3, 150.0), (0.5, 60.0), (0.6, 40.0))}


def test_energy_and_momentum_conserved_to_round_off(runs):
    for s in runs.values():
        assert s["energy_end"] == pytest.approx(s["energy_start"], rel=1e-12)
        assert np.allclose(s["momentum_end"], s["momentum_start"], atol=1e-10)
        assert s["temperature"] == pytest.approx(1.0, rel=1e-12)   # elastic: K constant
        assert s["energy_dissipated"] == 0.0


def test_no_overlaps(runs):
    for s in runs.values():
        assert s["max_overlap"] < 1e-9


@pytest.mark.parametrize("phi", [0.3, 0.5, 0.6])
def test_henderson_equation_of_state(runs, phi):
    z = runs[phi]["compressibility_factor"]
    assert abs(z / henderson(phi) - 1) < 0.02, (phi, z, henderson(phi))


@pytest.mark.parametrize("phi", [0.3, 0.5, 0.6])
def test_exact_virial_identity(runs, phi):
    s = runs[phi]
    omega_virial = 4 / math.sqrt(math.pi) * (s["compressibility_factor"] - 1) * math.sqrt(s["temperature"]) / 2.0
    assert abs(s["collision_rate_per_particle"] / omega_virial - 1) < 0.01


def test_host_is_a_fluid(runs):
    # global hexatic order of a fluid of N disks is O(1/sqrt(N)), a crystal has psi6 ~ 1
    for s in runs.values():
        assert s["psi6"] < 0.2
