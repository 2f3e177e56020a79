"""The host ahead of the intruder: the disks in a window in front of it along the pull, beyond the
layer it pushes (AHEAD_START ... AHEAD_START + AHEAD_LENGTH along e_F, |across| <= AHEAD_HALF_WIDTH,
units R_s, at most L/2 - 1 ahead), their temperature and mean velocity, sampled at every chunk end:
the host it is about to meet."""
from __future__ import annotations

import math

import numpy as np

from .. import layout as S
from ..forcing import pull_direction
from .base import Column, Measurement, weighted_mean
from .partners import sums_temperature

AHEAD_START, AHEAD_LENGTH, AHEAD_HALF_WIDTH = 8.0, 16.0, 8.0


def ahead_sums(pos, vel, mass, intr: int, L: float, force: float, pull_slope: float = 0.0) -> np.ndarray:
    """(count, sum m, sum m v_x, sum m v_y, sum m |v|^2) of the host disks in the window ahead of the
    intruder (along the pull e_F)."""
    d = pos - pos[intr]
    d -= L * np.rint(d / L)
    ex, ey = pull_direction(pull_slope)
    along = (d[:, 0] * ex + d[:, 1] * ey) * (1.0 if force >= 0 else -1.0)
    across = -d[:, 0] * ey + d[:, 1] * ex
    far = min(AHEAD_START + AHEAD_LENGTH, 0.5 * L - 1.0)
    sel = (along >= AHEAD_START) & (along <= far) & (np.abs(across) <= AHEAD_HALF_WIDTH)
    sel[intr] = False
    m, v = mass[sel], vel[sel]
    return np.array([sel.sum(), m.sum(), (m * v[:, 0]).sum(), (m * v[:, 1]).sum(), (m * (v**2).sum(1)).sum()])


class Ahead(Measurement):
    keys = ("ahead",)
    columns = (Column("ahead_temperature", weighted_mean("ahead_temperature", "ahead_samples")),)

    def begin(self, run, t0, pos, vel):
        return {"ahead": np.zeros(5)}

    def chunk_end(self, run, t, pos, vel):
        st = run.st
        intr = int(st["ipar"][S.INTR])
        if intr >= 0:
            run.obs["ahead"] = run.obs["ahead"] + ahead_sums(pos, vel, st["P"][:, S.M], intr, st["par"][S.L_],
                                                             run.p.force, run.p.pull_slope)

    def reduce(self, run):
        a = run.obs["ahead"]
        ex, ey = pull_direction(run.p.pull_slope)
        t, v = (sums_temperature(a[0], *a[1:], ex, ey) if run.st["ipar"][S.INTR] >= 0 else (math.nan, math.nan))
        return {"ahead_temperature": float(t), "ahead_velocity": float(v), "ahead_samples": int(a[0])}, {}
