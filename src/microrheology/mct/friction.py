"""The friction of the probe from its correlators, paper Eq. (6):

    zeta / zeta0 = 1 + int_0^inf Re[phi_s(t)] phi(t) dt,

integrated with the solver's trapezoid rule on the time-doubling grid, with a bound on the part
beyond the last grid time.
"""
from __future__ import annotations

import math

import numpy as np

from microrheology.mct import solver


def friction_integral(t: np.ndarray, phi_s: np.ndarray, phi: np.ndarray) -> tuple[float, float]:
    """(zeta/zeta0, truncation bound) from the probe correlator ``phi_s`` (complex) and the host
    correlator ``phi`` on the grid ``t``."""
    integrand = phi_s.real * phi
    friction = 1.0 + solver.trapezoid(t, integrand)
    return friction, _tail_estimate(t, phi)


def _tail_estimate(t, phi):
    """Bound on |int_T^inf Re[phi_s] phi dt| (|phi_s| <= 1), extrapolating |phi| from its last points.

    Exponential extrapolation from the last two grid points if |phi| decays there, otherwise
    |phi(T)| * T (no decay seen: the integral has not converged, e.g. in the glass).
    """
    a, b = abs(phi[-2]), abs(phi[-1])
    if b == 0.0:
        return 0.0
    if a > b:
        tau = (t[-1] - t[-2]) / math.log(a / b)
        return float(b * min(tau, t[-1]))
    return float(b * t[-1])
