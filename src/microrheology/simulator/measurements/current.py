"""The host's transverse momentum current, for its viscosity (``measure=("transverse_current",)``).

Every CURRENT_INTERVAL: j_perp(k) = sum_i m_i v_i,perp exp(i k . r_i) over the host disks for the
wave vectors k = 2 pi j / L (j = 1 .. CURRENT_MODES) along x (v_perp = v_y) and along y
(v_perp = -v_x), stored as a time series. At small k its autocorrelation decays as
exp(-(zeta0/<m> + nu k^2) t) (bare friction plus shear diffusion, nu = eta / rho: physics notes
Sec. 6); ``track.decay_rates`` and ``track.kinematic_viscosity`` read it.
"""
from __future__ import annotations

import numpy as np

from .. import layout as S
from .base import Measurement

CURRENT_INTERVAL = 0.05
CURRENT_MODES = 6


def transverse_current(pos, vel, mass, intr: int, L: float) -> np.ndarray:
    """j_perp for k = 2 pi j / L, j = 1 .. CURRENT_MODES: shape (2, CURRENT_MODES), complex; row 0
    k along x (v_y), row 1 k along y (-v_x); host disks only."""
    host = np.ones(pos.shape[0], dtype=bool)
    if intr >= 0:
        host[intr] = False
    m, p, v = mass[host], pos[host], vel[host]
    k = 2.0 * np.pi * np.arange(1, CURRENT_MODES + 1) / L
    jx = (np.exp(1j * np.outer(k, p[:, 0])) * (m * v[:, 1])).sum(axis=1)
    jy = (np.exp(1j * np.outer(k, p[:, 1])) * (-m * v[:, 0])).sum(axis=1)
    return np.vstack([jx, jy])


class TransverseCurrent(Measurement):
    name, optional = "transverse_current", True
    keys = ("current", "current_count")

    def interval(self, p) -> float:
        return CURRENT_INTERVAL

    def begin(self, run, t0, pos, vel):
        n = int(np.floor(run.p.duration / CURRENT_INTERVAL + 1e-9))  # probes in the run (preallocated)
        return {"current": np.zeros((n, 2, CURRENT_MODES), dtype=complex), "current_count": np.array(0)}

    def probe(self, run, t, pos, vel):
        st, o = run.st, run.obs
        k = int(o["current_count"])
        o["current"][k] = transverse_current(pos, vel, st["P"][:, S.M], int(st["ipar"][S.INTR]), float(st["par"][S.L_]))
        o["current_count"] = np.array(k + 1)

    def reduce(self, run):
        L = float(run.st["par"][S.L_])
        return ({"current_interval": CURRENT_INTERVAL, "current_modes": CURRENT_MODES},
                {"transverse_current": run.obs["current"][: int(run.obs["current_count"])],
                 "current_wave_numbers": 2.0 * np.pi * np.arange(1, CURRENT_MODES + 1) / L})
