"""The intruder's lap: the time between two of its crossings of x = const, L / |<v_x>|; pulled along
x, the time after which it is back on its own path (``track``)."""
from __future__ import annotations

import math

import numpy as np

from .. import layout as S
from ..layout import S_T, S_X
from .base import Column, Measurement, weighted_mean


def lap_time(side: float, vx: float) -> float:
    """L / |v_x|, nan for an intruder that does not move along x."""
    return side / abs(vx) if vx else math.nan


class Laps(Measurement):
    columns = (Column("lap_time", weighted_mean("lap_time", "simulated_time")),)
    backfill_keys = ("lap_time",)

    def reduce(self, run):
        first, last = run.obs["first"], run.obs["last"]
        if run.st["ipar"][S.INTR] < 0:
            return {"lap_time": math.nan}, {}
        vx = (last[S_X] - first[S_X]) / (last[S_T] - first[S_T])
        return {"lap_time": lap_time(float(run.st["par"][S.L_]), vx)}, {}

    def backfill(self, record, arrays):
        vx = arrays["block_intruder_vx"]
        return {"lap_time": lap_time(record["summary"]["box_side"], float(np.mean(vx))) if vx.size else math.nan}
