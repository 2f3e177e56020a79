"""The check that no two disks overlap: the largest overlap seen in a collision (par MAXOV) and in a
full scan of all pairs at every chunk end (``events.worst_overlap``), units R_s (>= 0)."""
from __future__ import annotations

import math

import numpy as np

from microrheology.system import R_SMALL

from .. import layout as S
from ..events import worst_overlap
from .base import Measurement


class Overlap(Measurement):
    keys = ("overlap_scan",)

    def begin(self, run, t0, pos, vel):
        return {"overlap_scan": np.array(-math.inf)}

    def chunk_end(self, run, t, pos, vel):
        st = run.st
        ov = worst_overlap(t, st["P"], st["I"], st["head"], st["par"], st["ipar"])
        run.obs["overlap_scan"] = np.array(max(float(run.obs["overlap_scan"]), ov))

    def reduce(self, run):
        return {"max_overlap": max(float(run.st["par"][S.MAXOV]), float(run.obs["overlap_scan"]), 0.0) / R_SMALL}, {}
