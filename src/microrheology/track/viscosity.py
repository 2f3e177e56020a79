"""The host's viscosity and the flow the pull drives in it: the decay rates of the transverse current's
modes (``current_autocorrelation``, ``decay_rates``), the kinematic viscosity nu from rate = a + nu k^2
(``kinematic_viscosity``), the Brinkman length over which the bare friction screens the flow
(``brinkman_length``) and the screened Stokes flow of a point force in the periodic box
(``brinkman_flow``; physics notes Sec. 6). Units: R_s = m_s = 1, T = 1 at F = 0."""
from __future__ import annotations

import math
from typing import Sequence

import numpy as np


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
