"""Closed-form reference results the simulator is checked against (tests and notebooks).

Henderson's equation of state and the homogeneous cooling law (physics.md Sec. 3) for the host
alone; the Boltzmann / Enskog drag on a fast intruder (physics.md Sec. 2) for a simulated state
point, from ``microrheology.kinetic``. Units: R_s = m_s = 1.
"""
from __future__ import annotations

import math

import numpy as np

from microrheology import kinetic
from microrheology.simulator import SimulationParameters
from microrheology.system import box_side, composition


def henderson(phi):
    """Compressibility factor Z = P/(nT) of 2D hard disks: (1 + phi^2/8)/(1 - phi)^2."""
    return (1 + phi**2 / 8) / (1 - phi) ** 2


def cooling_slope(restitution: float) -> float:
    """d ln T / dc of a freely cooling host, c collisions per particle: -(1 - eps^2)/2."""
    return -(1 - restitution**2) / 2


def cooling_temperature(collisions, restitution: float):
    """T/T_0 after ``collisions`` collisions per particle (homogeneous cooling law)."""
    return np.exp(cooling_slope(restitution) * np.asarray(collisions, float))


def host_species(p: SimulationParameters) -> tuple[list[float], list[float], list[float]]:
    """Number densities, radii and masses of the host species of ``p``, present ones only."""
    radii, masses, intr = composition(p)
    area = box_side(p, radii) ** 2
    host_r = np.delete(radii, intr) if intr >= 0 else radii
    host_m = np.delete(masses, intr) if intr >= 0 else masses
    out = ([], [], [])
    for ra in sorted(set(host_r.tolist())):
        out[0].append(float((host_r == ra).sum()) / area)
        out[1].append(ra)
        out[2].append(float(host_m[host_r == ra][0]))
    return out


def contact_values(p: SimulationParameters) -> list[float]:
    """Enskog contact values g_0a of the intruder with each host species (Jenkins-Mancini, the
    intruder counted as a third species in the diameter averages)."""
    radii, _, intr = composition(p)
    sig = 2 * radii
    _, host_r, _ = host_species(p)
    return [float(kinetic.contact_value_jenkins_mancini(p.packing_fraction, 2 * radii[intr], 2 * ra,
                                                        sig.mean(), (sig**2).mean())) for ra in host_r]


def boltzmann_kappa(p: SimulationParameters, enskog: bool = False) -> float:
    """kappa of F_coll = kappa V^2 for the intruder of ``p`` (``kinetic.boltzmann_kappa``)."""
    radii, masses, intr = composition(p)
    n, r, m = host_species(p)
    chi = contact_values(p) if enskog else 1.0
    return kinetic.boltzmann_kappa(n, r, m, radii[intr], masses[intr], p.restitution, chi)


def boltzmann_drag(p: SimulationParameters, enskog: bool = False) -> float:
    """Friction zeta = F/V of the intruder of ``p`` from F = zeta0 V + kappa V^2."""
    return float(kinetic.boltzmann_friction(p.force, boltzmann_kappa(p, enskog), p.bare_friction))


def boltzmann_collision_rate(p: SimulationParameters, speed: float) -> float:
    """Collisions per time unit of an intruder at ``speed`` in a cold dilute host: sum n_a 2(R_0 + R_a) V."""
    radii, _, intr = composition(p)
    n, r, _ = host_species(p)
    return sum(na * 2 * (radii[intr] + ra) for na, ra in zip(n, r)) * speed


def virial_collision_rate(compressibility, temperature, mass: float = 1.0, diameter: float = 2.0):
    """Collision rate per particle of elastic monodisperse disks from the exact virial identity:
    omega = (4/sqrt(pi)) (Z - 1) sqrt(T/m)/sigma, independent of any model of g(sigma)."""
    return 4 / math.sqrt(math.pi) * (compressibility - 1) * math.sqrt(temperature / mass) / diameter


def kinetic_theory_friction(p: SimulationParameters) -> float:
    """The paper's kinetic theory (``kinetic.friction``) for the intruder of ``p``: its mass, and the
    free path 1 / sum_a n_a 2 (R_0 + R_a) in the host of ``p``."""
    radii, masses, intr = composition(p)
    n, r, _ = host_species(p)
    return float(kinetic.friction(p.force, p.bare_friction, masses[intr], kinetic.free_path(n, radii[intr], r)))


def cold_host_frictions(p: SimulationParameters) -> dict[str, float]:
    """The three low-density theories of a fast intruder in a cold host, for the state point ``p``:
    the paper's kinetic theory, the Boltzmann drag and the Enskog drag (in this order)."""
    return {"kinetic theory": kinetic_theory_friction(p), "Boltzmann": boltzmann_drag(p),
            "Enskog": boltzmann_drag(p, enskog=True)}


def collision_rate_ratio(parameters: dict, summary: dict) -> float:
    """A run's intruder collisions per time unit over ``boltzmann_collision_rate`` at its measured
    speed: 1 for an intruder meeting an undisturbed cold host; below 1 where the host ahead is
    already moving with it (disks it knocked forward, a track it cleared on a previous lap)."""
    v = summary["intruder_velocity"]
    if v is None or not (math.isfinite(v) and v > 0):  # None: a host-only run (stored as null)
        return math.nan
    p = SimulationParameters.from_dict({k: v for k, v in parameters.items() if k != "seed"})
    return summary["intruder_collisions"] / summary["simulated_time"] / boltzmann_collision_rate(p, v)
