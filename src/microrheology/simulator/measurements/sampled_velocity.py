"""The intruder's velocity at the sample times: its mean and the variances of its x and y components
(the free-particle checks: T_dr / m_0 plus the sawtooth of the parabolic flight)."""
from __future__ import annotations

import math

import numpy as np

from .. import layout as S
from ..layout import S_VX, S_VY
from .base import Measurement


class SampledVelocity(Measurement):
    keys = ("vsums",)

    def begin(self, run, t0, pos, vel):
        return {"vsums": np.zeros(5)}

    def samples(self, run, buf, ns):
        vx, vy = buf[:ns, S_VX], buf[:ns, S_VY]
        run.obs["vsums"] = run.obs["vsums"] + np.array([vx.sum(), (vx * vx).sum(), vy.sum(), (vy * vy).sum(), ns])

    def reduce(self, run):
        vs = run.obs["vsums"]
        if run.st["ipar"][S.INTR] >= 0 and vs[4] > 0:
            vmx, vmy = vs[0] / vs[4], vs[2] / vs[4]
            return {"intruder_vx_mean_sampled": vmx, "intruder_vx_variance": vs[1] / vs[4] - vmx**2,
                    "intruder_vy_variance": vs[3] / vs[4] - vmy**2}, {}
        return {"intruder_vx_mean_sampled": math.nan, "intruder_vx_variance": math.nan,
                "intruder_vy_variance": math.nan}, {}
