"""The host the intruder meets: its collision partners just before each impact, all of them and the
"fresh" ones it has not hit within the last FRESH_DT (``run.fresh_time``).

Accumulated per collision inside the event loop (``events._partner_sample``, a numba kernel), into
par slots (``layout``: PSM, PSMVX, PSMVY, PSMV2 and FSM, ... over the fresh partners; counts in
ipar NCOLL_INTR and NFRESH); this unit reduces the slots' change over the measurement to the
mass-weighted temperature per degree of freedom about their mean velocity (``sums_temperature``).
Partners are sampled per collision, so faster disks count a little more (by their share of the
relative speed), and they include the disks the intruder itself has just set moving; the fresh
partners leave out the disks it hit itself but not those its recoils set moving.
"""
from __future__ import annotations

import math

from .. import layout as S
from ..forcing import pull_direction
from .base import Column, Measurement, weighted_mean


def sums_temperature(count, sm, smx, smy, sv2, ex=1.0, ey=0.0) -> tuple[float, float]:
    """(temperature, mean velocity along e_F = (ex, ey)) of ``count`` samples of disks from the sums
    of m, m v_x, m v_y and m |v|^2: the mass-weighted velocity variance per degree of freedom about
    the mean velocity (2D). (nan, nan) with fewer than 2 samples or no mass."""
    if count < 2 or not sm > 0:
        return math.nan, math.nan
    return (sv2 - (smx * smx + smy * smy) / sm) / (2.0 * count), (smx * ex + smy * ey) / sm


class Partners(Measurement):
    columns = (Column("collision_partner_temperature",
                      weighted_mean("collision_partner_temperature", "intruder_collisions")),
               Column("fresh_partner_temperature",
                      weighted_mean("fresh_partner_temperature", "fresh_partner_collisions")),
               Column("fresh_partner_fraction", weighted_mean("fresh_partner_fraction", "intruder_collisions")))

    def reduce(self, run):
        par, ipar, par0, ipar0 = run.st["par"], run.st["ipar"], run.obs["par0"], run.obs["ipar0"]
        ex, ey = pull_direction(run.p.pull_slope)
        has = ipar[S.INTR] >= 0
        n_meet = int(ipar[S.NCOLL_INTR] - ipar0[S.NCOLL_INTR])
        sums = [float(par[k] - par0[k]) for k in (S.PSM, S.PSMVX, S.PSMVY, S.PSMV2)]
        partner_t, partner_v = sums_temperature(n_meet, *sums, ex, ey) if has else (math.nan, math.nan)
        n_fresh = int(ipar[S.NFRESH] - ipar0[S.NFRESH])
        sums = [float(par[k] - par0[k]) for k in (S.FSM, S.FSMVX, S.FSMVY, S.FSMV2)]
        fresh_t, fresh_v = sums_temperature(n_fresh, *sums, ex, ey) if has else (math.nan, math.nan)
        return {"collision_partner_temperature": partner_t, "collision_partner_velocity": partner_v,
                "fresh_partner_temperature": fresh_t, "fresh_partner_velocity": fresh_v,
                "fresh_partner_collisions": n_fresh,
                "fresh_partner_fraction": n_fresh / n_meet if n_meet else math.nan}, {}

