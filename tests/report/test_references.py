"""Closed-form reference curves: Henderson, the cooling law, the Boltzmann / Enskog drag."""
import math

import numpy as np
import pytest

from microrheology import kinetic
from microrheology.report import references
from microrheology.simulator import SimulationParameters
from microrheology.system import box_side, composition


@pytest.mark.parametrize("phi, z", [(0.0, 1.0), (0.5, (1 + 1 / 32) / 0.25), (0.2, 1.005 / 0.64)])
def test_henderson_known_values(phi, z):
    assert references.henderson(phi) == pytest.approx(z, rel=1e-14)


def test_henderson_second_virial_coefficient():
    # Z = 1 + 2 phi + O(phi^2) for hard disks (B2 = 2 in units of the disk area)
    phi = 1e-6
    assert (references.henderson(phi) - 1) / phi == pytest.approx(2.0, rel=1e-5)


def test_cooling_law():
    assert references.cooling_slope(1.0) == 0.0
    assert references.cooling_slope(0.9) == pytest.approx(-0.095, rel=1e-14)
    c = np.array([0.0, 1.0, 10.0])
    assert np.allclose(references.cooling_temperature(c, 0.9), np.exp(-0.095 * c), rtol=1e-14)


def test_virial_collision_rate():
    assert references.virial_collision_rate(1.0, 2.0) == 0.0
    assert references.virial_collision_rate(2.0, 1.0) == pytest.approx(2 / math.sqrt(math.pi), rel=1e-14)


def dilute(**kw):
    base = dict(packing_fraction=0.02, restitution=0.9, bare_friction=1.0, driving_temperature=1.0,
                force=1000.0, particles=2000, duration=1.0)
    return SimulationParameters(**dict(base, **kw))


def test_host_species_counts_the_box():
    p = dilute()
    n, r, m = references.host_species(p)
    assert r == [1.0, 1.25] and m == [1.0, 25 / 16]
    area = box_side(p, composition(p)[0]) ** 2
    assert sum(na * area for na in n) == pytest.approx(p.particles - 1, rel=1e-12)  # the intruder excluded
    # the host covers phi of the box less the intruder's share pi R_0^2 / area
    assert sum(na * math.pi * ra**2 for na, ra in zip(n, r)) == pytest.approx(0.02 - math.pi * 4 / area, rel=1e-12)


def test_drag_is_kinetic_drag():
    """boltzmann_drag is kinetic.boltzmann_friction with kinetic.boltzmann_kappa of the box's densities."""
    p = dilute(bare_friction=2.0)
    n, r, m = references.host_species(p)
    kappa = kinetic.boltzmann_kappa(n, r, m, 2.0, 4.0, 0.9)
    assert references.boltzmann_kappa(p) == kappa
    assert references.boltzmann_drag(p) == kinetic.boltzmann_friction(1000.0, kappa, 2.0)
    # the closed form: zeta = [zeta0 + sqrt(zeta0^2 + 4 kappa F)]/2, kappa = (4/3)(1+eps) sum n mu (R0 + R)
    k = 4 / 3 * 1.9 * sum(na * 4 * ma / (4 + ma) * (2 + ra) for na, ra, ma in zip(n, r, m))
    assert kappa == pytest.approx(k, rel=1e-14)
    assert references.boltzmann_drag(p) == pytest.approx((2 + math.sqrt(4 + 4 * k * 1000)) / 2, rel=1e-14)


def test_enskog_contact_values_exceed_one_and_raise_the_drag():
    p = dilute(packing_fraction=0.2)
    g = references.contact_values(p)
    assert len(g) == 2 and all(x > 1 for x in g)
    assert references.boltzmann_drag(p, enskog=True) > references.boltzmann_drag(p)
    assert references.contact_values(dilute(packing_fraction=1e-9)) == pytest.approx([1.0, 1.0], abs=1e-8)


def test_collision_rate_is_density_times_cross_section_times_speed():
    p = dilute()
    n, r, _ = references.host_species(p)
    assert references.boltzmann_collision_rate(p, 3.0) == pytest.approx(
        3.0 * sum(na * 2 * (2.0 + ra) for na, ra in zip(n, r)), rel=1e-14)


def test_kinetic_theory_friction_uses_the_box_free_path_and_the_intruder_mass():
    """The paper's theory at large force tends to its ballistic law sqrt(2 M F / l0), with l0 from
    the box's host densities and M = 4; the three cold-host theories come in a fixed order."""
    p = dilute(force=1e7)
    n, r, _ = references.host_species(p)
    l0 = 1.0 / sum(na * 2 * (2.0 + ra) for na, ra in zip(n, r))
    assert references.kinetic_theory_friction(p) == pytest.approx(math.sqrt(2 * 4.0 * 1e7 / l0), rel=1e-3)
    theories = references.cold_host_frictions(dilute())
    assert list(theories) == ["kinetic theory", "Boltzmann", "Enskog"]
    assert theories["Boltzmann"] == references.boltzmann_drag(dilute())
    assert theories["Boltzmann"] < theories["Enskog"]


def test_collision_rate_ratio_is_one_for_the_boltzmann_count():
    p = dilute()
    params = {**p.to_dict(), "seed": 5}
    rate = references.boltzmann_collision_rate(p, 40.0)
    summary = {"intruder_velocity": 40.0, "intruder_collisions": round(rate * 100.0), "simulated_time": 100.0}
    assert references.collision_rate_ratio(params, summary) == pytest.approx(1.0, abs=1.0 / (rate * 100))
    assert math.isnan(references.collision_rate_ratio(params, dict(summary, intruder_velocity=-1.0)))
