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

The package holds the track in one place: this module the geometry of the pull, the maps' fields
(``map_fields``) and the viscosity from the transverse current; ``track.study`` the track sweep's
analysis (friction rows and run records). The report's part is ``report.track`` (its table and
numbers) and ``report.claims.track`` (the claims judged on the tilted runs).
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


def current_autocorrelation(series: np.ndarray, max_lag: int) -> np.ndarray:
    """Normalised autocorrelation Re <j(t) j*(0)> / <|j|^2> of each mode of a transverse-current
    series (time x directions x modes, complex), averaged over the directions: (max_lag + 1, modes)."""
    j = np.asarray(series)
    if j.ndim != 3 or j.shape[0] <= max_lag:
        raise ValueError(f"series must be (time > max_lag = {max_lag}, directions, modes), got {j.shape}")
    n = j.shape[0]
    c = np.array([np.mean((j[lag:] * np.conj(j[: n - lag])).real, axis=0) for lag in range(max_lag + 1)])
    return (c / c[0]).mean(axis=1)


def decay_rates(series: np.ndarray, interval: float, fit_below: float = 0.3,
                blocks: int = 8) -> tuple[np.ndarray, np.ndarray]:
    """(rate, error) per mode: the slope of -ln C(t) (``current_autocorrelation``) over the lags
    where C >= ``fit_below``, in ``blocks`` independent pieces of the series (error: their
    standard error). For C = exp(-Gamma t) the rate is Gamma."""
    j = np.asarray(series)
    size = j.shape[0] // blocks
    rates = []
    for b in range(blocks):
        part = j[b * size:(b + 1) * size]
        max_lag = max(4, min(size // 10, int(5.0 / interval)))
        c = current_autocorrelation(part, max_lag)
        row = []
        for m in range(c.shape[1]):
            keep = np.nonzero(c[:, m] < fit_below)[0]
            last = keep[0] if keep.size else c.shape[0]
            t = interval * np.arange(last)
            y = -np.log(np.clip(c[:last, m], 1e-300, None))
            row.append(float(np.sum(t * y) / np.sum(t * t)) if last >= 3 else math.nan)  # line through 0
        rates.append(row)
    r = np.array(rates)
    return np.nanmean(r, axis=0), np.nanstd(r, axis=0, ddof=1) / np.sqrt(np.sum(np.isfinite(r), axis=0))


def kinematic_viscosity(wave_numbers: Sequence[float], rates: Sequence[float], errors: Sequence[float]):
    """The straight line rate = a + nu k^2 through the modes (``large_force.extrapolate`` in x = k^2):
    (nu, its error, a, its error, the fit). a should be ~zeta0/<m> (the bare friction's rate)."""
    from microrheology.large_force import extrapolate

    k2 = np.asarray(wave_numbers, float) ** 2
    fit = extrapolate(k2, rates, errors)
    return fit.slope, fit.slope_error, fit.intercept, fit.intercept_error, fit


def brinkman_length(nu: float, mean_mass: float, bare_friction: float) -> float:
    """l_B = sqrt(eta / (n zeta0)) = sqrt(nu <m> / zeta0) (eta = nu n <m>): the range of the flow the
    pulled intruder drives before the bare friction screens it (physics notes Sec. 6)."""
    return math.sqrt(nu * mean_mass / bare_friction)


def brinkman_flow(force: float, eta: float, alpha: float, side: float, points: int = 256,
                  core: float = 3.25) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The screened 2D Stokes (Brinkman) flow of a point force along x in a periodic square box:
    eta lap(u) - alpha u - grad p + F delta(r) = 0, div u = 0, solved in Fourier space,
    u(k) = (1 - k k / k^2) F e_x exp(-k^2 core^2 / 2) / ((eta k^2 + alpha) L^2) (the force spread
    over ``core``, the intruder's contact distance; u(0) = F / (alpha L^2), the drift of the whole
    host). Returns (x, u_x, u_y) on a ``points`` x ``points`` grid with the force at the origin,
    x = y in [-L/2, L/2), arrays indexed [y, x]."""
    k1 = 2.0 * np.pi * np.fft.fftfreq(points, d=side / points)
    kx, ky = np.meshgrid(k1, k1)
    k2 = kx * kx + ky * ky
    with np.errstate(invalid="ignore", divide="ignore"):
        proj_xx = np.where(k2 > 0, 1.0 - kx * kx / k2, 1.0)
        proj_yx = np.where(k2 > 0, -ky * kx / k2, 0.0)
    amp = force * np.exp(-0.5 * k2 * core * core) / ((eta * k2 + alpha) * side * side)
    ux = np.real(np.fft.ifft2(proj_xx * amp)) * points * points
    uy = np.real(np.fft.ifft2(proj_yx * amp)) * points * points
    x = (np.arange(points) - points // 2) * side / points
    return x, np.fft.fftshift(ux), np.fft.fftshift(uy)
