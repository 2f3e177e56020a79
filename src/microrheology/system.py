"""The paper's disks (Sec. II B, after Fiege et al. 2012): species, composition, box, densities.

Host: bidisperse smooth hard disks, radii R_s = 1 and R_b = 5/4, masses m_s = 1 and m_b = 25/16
(mass ~ area); the composition is not printed: ``small_fraction`` = 0.5 by default. Intruder:
R_0 = 2 R_s, m_0 = 4 m_s. Units: R_s = m_s = 1. The square periodic box side follows from the
packing fraction phi (every disk counted, the intruder included).
"""
from __future__ import annotations

import numpy as np

R_SMALL, R_BIG, R_INTRUDER = 1.0, 1.25, 2.0
M_SMALL, M_BIG, M_INTRUDER = 1.0, 25.0 / 16.0, 4.0
#: host species (small, big): radii and masses, in this order everywhere
HOST_RADII = (R_SMALL, R_BIG)
HOST_MASSES = (M_SMALL, M_BIG)
SMALL_FRACTION = 0.5


def composition(p) -> tuple[np.ndarray, np.ndarray, int]:
    """Radii, masses and the intruder index (0, or -1 without intruder) of the run ``p``
    (any object with ``particles``, ``intruder`` and ``small_fraction``)."""
    nhost = p.particles - (1 if p.intruder else 0)
    nsmall = int(round(p.small_fraction * nhost))
    radii = [R_SMALL] * nsmall + [R_BIG] * (nhost - nsmall)
    masses = [M_SMALL] * nsmall + [M_BIG] * (nhost - nsmall)
    if p.intruder:
        radii = [R_INTRUDER] + radii
        masses = [M_INTRUDER] + masses
    return np.array(radii), np.array(masses), (0 if p.intruder else -1)


def box_side(p, radii: np.ndarray) -> float:
    """Side L of the square box holding disks of ``radii`` at packing fraction ``p.packing_fraction``."""
    return float(np.sqrt(np.pi * np.sum(radii**2) / p.packing_fraction))


def host_number_densities(packing_fraction: float, small_fraction: float = SMALL_FRACTION) -> np.ndarray:
    """Number densities (small, big) of a host alone at ``packing_fraction``, the intruder neglected."""
    x = np.array([small_fraction, 1.0 - small_fraction])
    n = packing_fraction / (np.pi * np.sum(x * np.array(HOST_RADII) ** 2))
    return n * x
