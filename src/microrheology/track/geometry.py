"""The intruder's own track in a periodic box: the tilted pull, its laps, and when a path comes back.

A pull along a box axis brings the intruder back onto its own path every lap (after L/V). Pulled
along e_F = (1, s)/sqrt(1 + s^2) it crosses the line x = 0 at heights y_k = k s L (mod L), and the
straight path's lap k runs parallel to lap j at the perpendicular distance ||(k - j) s|| L cos(theta)
(||.|| the distance to the nearest integer, tan(theta) = s). By the three-distance theorem the
heights of k laps split [0, L) into gaps of at most three sizes (``lap_gaps``); for the golden slope
s = (sqrt 5 - 1)/2, the most badly approximable number, the smallest stays ~L/(sqrt 5 k). So the
path first comes within a track width w of an earlier lap after ``laps_before_approach`` laps, a
distance ~L^2/(sqrt 5 w) instead of L (``approach_distance``; physics notes Sec. 5).

The real intruder wanders sideways; ``first_approach`` measures the path length it travels before
it first comes within w of a point of its own earlier path (minimum image), from its positions at
the block ends. ``lap_means`` cuts a run's block series into laps (L / V_x, the time between two
crossings of x = const). Units: R_s = 1; lengths and the box side L in R_s.
"""
from __future__ import annotations

import math
from typing import Sequence

import numpy as np

from microrheology.simulator.forcing import pull_direction

#: the slope of the tilted pull: the golden ratio's fractional part, the most badly approximable number
GOLDEN_SLOPE = (math.sqrt(5.0) - 1.0) / 2.0


def _distance_to_integer(x):
    return np.abs(x - np.rint(x))


def lap_gaps(slope: float, laps: int) -> np.ndarray:
    """The gaps (in units of L) between the heights y_k / L = k s mod 1, k = 0 .. laps - 1, where the
    straight path crosses x = 0, sorted ascending (three distinct sizes at most)."""
    if laps < 1:
        raise ValueError(f"laps must be >= 1, got {laps}")
    y = np.sort(np.mod(np.arange(laps) * float(slope), 1.0))
    return np.sort(np.diff(np.append(y, y[0] + 1.0)))


def laps_before_approach(slope: float, width: float, side: float, max_laps: int = 10**7) -> int:
    """The first lap m >= 1 whose straight path runs within ``width`` of the path m laps earlier:
    the smallest m with ||m s|| L cos(theta) < width (1 for a pull along x). ``max_laps`` if none."""
    if not (width > 0 and side > 0):
        raise ValueError(f"width and side must be > 0, got {width!r}, {side!r}")
    ex, _ = pull_direction(slope)
    m = np.arange(1, max_laps + 1, dtype=float)
    close = np.nonzero(_distance_to_integer(m * slope) * side * ex < width)[0]
    return int(close[0]) + 1 if close.size else max_laps


def approach_distance(slope: float, width: float, side: float) -> float:
    """Path length of the straight path before it first passes within ``width`` of an earlier lap:
    ``laps_before_approach`` laps of length L / cos(theta) (L for a pull along x)."""
    ex, _ = pull_direction(slope)
    return laps_before_approach(slope, width, side) * side / ex


def lap_time(side: float, velocity: float, slope: float = 0.0) -> float:
    """Time between two crossings of x = const: L / (V cos(theta)), V the speed along the pull."""
    ex, _ = pull_direction(slope)
    return side / (abs(velocity) * ex)


def path_from_blocks(block_vx: Sequence[float], block_vy: Sequence[float], block_time: float) -> np.ndarray:
    """The intruder's unwrapped positions at the block ends (the first at the origin), exact there:
    a block's mean velocity times its length is its displacement."""
    d = np.column_stack([np.asarray(block_vx, float), np.asarray(block_vy, float)]) * block_time
    return np.vstack([np.zeros(2), np.cumsum(d, axis=0)])


def first_approach(path: np.ndarray, side: float, width: float, separation: float | None = None) -> float:
    """Path length travelled (along the sampled path, unwrapped positions) until a point lies within
    ``width`` (minimum image in the periodic box of side L) of an earlier point that is more than
    ``separation`` (default 3 w) of path length behind it; inf if it never does. Linear in the
    samples between them (the block ends), which is exact for straight pieces."""
    path = np.asarray(path, dtype=float)
    if path.ndim != 2 or path.shape[1] != 2 or path.shape[0] < 2:
        raise ValueError("path must be an (n >= 2, 2) array of positions")
    sep = 3.0 * width if separation is None else float(separation)
    step = np.hypot(*np.diff(path, axis=0).T)
    s = np.concatenate([[0.0], np.cumsum(step)])
    # resample so that neighbouring points are at most width/2 apart: a crossing between samples is not missed
    fine = np.linspace(0.0, s[-1], max(2, int(math.ceil(s[-1] / (0.5 * width))) + 1))
    pts = np.column_stack([np.interp(fine, s, path[:, 0]), np.interp(fine, s, path[:, 1])])
    wrapped = np.mod(pts, side)
    for k in range(1, fine.size):
        earlier = np.nonzero(fine[:k] < fine[k] - sep)[0]
        if earlier.size == 0:
            continue
        d = wrapped[earlier] - wrapped[k]
        d -= side * np.rint(d / side)
        if np.min(np.hypot(d[:, 0], d[:, 1])) < width:
            return float(fine[k])
    return math.inf


def lap_means(times: Sequence[float], series: Sequence[float], lap: float) -> tuple[np.ndarray, np.ndarray]:
    """(lap start times, mean of the block ``series`` over each complete lap of duration ``lap``),
    laps counted from the first block (blocks assigned by their end times)."""
    t, y = np.asarray(times, dtype=float), np.asarray(series, dtype=float)
    if not lap > 0:
        raise ValueError(f"lap must be > 0, got {lap!r}")
    dt = t[1] - t[0] if t.size > 1 else 0.0
    start = t[0] - dt
    idx = np.floor((t - start) / lap - 1e-9).astype(int)
    n = int((t[-1] - start) // lap) if t.size else 0
    means = np.array([y[idx == k].mean() for k in range(n) if np.any(idx == k)])
    return start + lap * np.arange(means.size), means
