"""Hexatic order of the host at every chunk end (``observables.hexatic_order``): the global |<psi6>|
and the local <|psi6_j|> (neighbours closer than 1.4 (R_i + R_j))."""
from __future__ import annotations

import math

import numpy as np

from .. import layout as S
from ..observables import hexatic_order
from .base import Measurement

#: neighbour cutoff of the hexatic order, in units of the contact distance
PSI6_CUTOFF = 1.4


class Order(Measurement):
    keys = ("psi6",)

    def begin(self, run, t0, pos, vel):
        return {"psi6": np.zeros((0, 2))}

    def chunk_end(self, run, t, pos, vel):
        P, ipar = run.st["P"], run.st["ipar"]
        if P.shape[0] - (1 if ipar[S.INTR] >= 0 else 0) >= 2:
            # radii as a contiguous copy: read from P's rows, each neighbour's radius costs a cache line
            g, loc = hexatic_order(pos, np.ascontiguousarray(P[:, S.R]), run.st["par"][S.L_], ipar[S.INTR],
                                   PSI6_CUTOFF)
            run.obs["psi6"] = np.vstack([run.obs["psi6"], [[g, loc]]])

    def reduce(self, run):
        psi6 = run.obs["psi6"]
        return ({"psi6": float(psi6[:, 0].mean()) if psi6.size else math.nan,
                 "psi6_local": float(psi6[:, 1].mean()) if psi6.size else math.nan}, {"psi6_samples": psi6})
