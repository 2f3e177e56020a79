"""The host fields of a map (``simulator.measurements.maps``): number density, mean velocity,
temperature and local order per bin, from the bins' sums over the sampled configurations."""
from __future__ import annotations

import numpy as np


def map_fields(sums: np.ndarray, samples: int, bin_area: float) -> dict[str, np.ndarray]:
    """The host fields of a map (``simulator.measurements.maps``: per bin the sums over ``samples``
    configurations of count, m, m v_1, m v_2, m |v|^2, |psi6|): number density, mass-weighted
    mean velocity (v_1, v_2), temperature (velocity variance per degree of freedom about that mean,
    mass-weighted) and local order <|psi6_j|>; nan where a bin saw no disk."""
    s = np.asarray(sums, dtype=float)
    if s.shape[-1] != 6 or samples < 1:
        raise ValueError("sums must have 6 channels and samples must be >= 1")
    n, m, p1, p2, k2, psi = (s[..., c] for c in range(6))
    with np.errstate(invalid="ignore", divide="ignore"):
        v1, v2 = p1 / m, p2 / m
        return {"density": n / (samples * bin_area), "velocity_1": v1, "velocity_2": v2,
                "temperature": (k2 - (p1 * p1 + p2 * p2) / m) / (2.0 * n), "psi6": psi / n}
