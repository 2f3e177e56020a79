"""The intruder's motion and the host's temperature: the block series, the friction F / <v . e_F> and
the stationarity of the run (the measurement behind friction.csv's first columns).

From the samples: the first and last sample and one row per block of ``block_time``
(``layout.B_*``: the intruder's mean velocity, the host's mean kinetic energy, the collision
rate, ...). <v . e_F> is the total displacement along the pull over the measured time, its error
the batch means of the block velocities; the host temperature is the time integral of its kinetic
energy per disk; the compressibility factor Z = 1 + virial / (2 t N T).
"""
from __future__ import annotations

import math

import numpy as np

from .. import layout as S
from ..forcing import pull_direction
from ..layout import B_KHOST, B_NCOLL, B_RATE, B_TEMP, B_VX, B_VY, NBCOL, NSCOL, S_KINT, S_NCOLL, S_T, S_X, S_Y
from ..observables import Z_STATIONARY, batch_means, halves, trend
from ..stored import stored_value
from .base import Column, Measurement, combined_error, weighted_mean


def friction(force: float, velocity: float, velocity_error: float) -> tuple[float, float]:
    """(zeta, its error) = (F / <v>, |F| d<v> / <v>^2) of a pull ``force`` and the mean velocity along
    it, defined where the intruder moves the way it is pulled (F <v> > 0), else (nan, nan): a run
    and a state point's combined runs (``campaign.tables.friction_rows``) both use it. The error is
    positive for a pull against -x too (F < 0, <v> < 0)."""
    if force != 0 and velocity * force > 0:
        return force / velocity, abs(force) * velocity_error / velocity**2
    return math.nan, math.nan


def stationarity_summary(force: float, times: np.ndarray, v_along: np.ndarray) -> dict[str, float]:
    """Is the run stationary? The mean velocity along the pull in its two halves (``observables.halves``)
    as frictions F / v, their z-score (stationary if |z| <= ``observables.Z_STATIONARY``) and the
    linear trend of the velocity over the run relative to its mean (``observables.trend``)."""
    m1, e1, m2, e2, z = halves(v_along)
    slope, slope_err = trend(times, v_along)
    span = float(times[-1] - times[0]) if times.size > 1 else math.nan
    mean = float(np.mean(v_along)) if v_along.size else math.nan
    return {"friction_first_half": friction(force, m1, 0.0)[0], "friction_second_half": friction(force, m2, 0.0)[0],
            "velocity_first_half": m1, "velocity_first_half_error": e1,
            "velocity_second_half": m2, "velocity_second_half_error": e2,
            "stationarity_z": z, "stationary": bool(math.isfinite(z) and abs(z) <= Z_STATIONARY),
            "velocity_trend_over_run": slope * span / mean if mean else math.nan,
            "velocity_trend_z": slope / slope_err if slope_err and slope_err > 0 else math.nan}


#: the summary entries of ``stationarity_summary``
STATIONARITY_KEYS = ("friction_first_half", "friction_second_half", "velocity_first_half",
                     "velocity_first_half_error", "velocity_second_half", "velocity_second_half_error",
                     "stationarity_z", "stationary", "velocity_trend_over_run", "velocity_trend_z")


def _largest_z(summaries) -> float | None:
    """The stationarity z of largest magnitude among a state point's runs (signed); None if none has one."""
    zs = [x["stationarity_z"] for x in summaries
          if x.get("stationarity_z") is not None and math.isfinite(x["stationarity_z"])]
    return max(zs, key=abs) if zs else None


def _all_stationary(summaries) -> bool | None:
    """Whether every run of a state point is stationary; None if some run has no test (too short)."""
    flags = [x.get("stationary") if x.get("stationarity_z") is not None and math.isfinite(x["stationarity_z"])
             else None for x in summaries]
    return None if any(f is None for f in flags) else all(flags)


def along_across(block_vx, block_vy, pull_slope: float) -> tuple[np.ndarray, np.ndarray]:
    """The block velocities along and across the pull e_F (x and y bit for bit for e_F = e_x)."""
    ex, ey = pull_direction(pull_slope)
    return block_vx * ex + block_vy * ey, -block_vx * ey + block_vy * ex


class Motion(Measurement):
    keys = ("first", "last", "block_start", "blocks")
    columns = (Column("intruder_velocity_perpendicular",
                      weighted_mean("intruder_velocity_perpendicular", "simulated_time")),
               Column("intruder_velocity_perpendicular_error", combined_error("intruder_velocity_perpendicular_error",
                                                                               "simulated_time")),
               Column("stationarity_z", _largest_z), Column("stationary", _all_stationary, bool))
    backfill_keys = STATIONARITY_KEYS + ("intruder_velocity_perpendicular_error",)

    def backfill(self, record, arrays):
        p = record["parameters"]
        along, across = along_across(arrays["block_intruder_vx"], arrays["block_intruder_vy"],
                                      p.get("pull_slope", 0.0))
        return {**stationarity_summary(stored_value(p, "force"), arrays["block_times"], along),
                "intruder_velocity_perpendicular_error": batch_means(across)[1]}

    def begin(self, run, t0, pos, vel):
        return {"first": np.full(NSCOL, np.nan), "last": np.full(NSCOL, np.nan),
                "block_start": np.full(NSCOL, np.nan), "blocks": np.zeros((0, NBCOL))}

    def samples(self, run, buf, ns):
        o = run.obs
        s0 = int(o["nsamples"])
        if s0 == 0:
            o["first"] = buf[0].copy()
            o["block_start"] = buf[0].copy()
        o["last"] = buf[ns - 1].copy()
        bs = max(1, int(round(run.p.block_time / run.p.sample_interval)))
        rows = []
        for k in np.nonzero(((s0 + np.arange(ns)) % bs) == 0)[0]:
            if s0 + k == 0:
                continue
            a, b = o["block_start"], buf[k]
            dt = b[S_T] - a[S_T]
            rows.append([(b[S_X] - a[S_X]) / dt, (b[S_Y] - a[S_Y]) / dt, (b[S_KINT] - a[S_KINT]) / dt,
                         (b[S_NCOLL] - a[S_NCOLL]) / dt, b[S.S_KHOST], b[S_NCOLL] - o["first"][S_NCOLL]])
            o["block_start"] = buf[k].copy()
        if rows:
            o["blocks"] = np.vstack([o["blocks"], rows])

    def reduce(self, run):
        p, st, o = run.p, run.st, run.obs
        par, ipar = st["par"], st["ipar"]
        intr = int(ipar[S.INTR])
        n = st["P"].shape[0]
        nhost = n - (1 if intr >= 0 else 0)
        first, last, blocks = o["first"], o["last"], o["blocks"]
        tau = last[S_T] - first[S_T]
        temp = (last[S_KINT] - first[S_KINT]) / (tau * nhost) if nhost else math.nan
        virial = par[S.VIRIAL] - o["par0"][S.VIRIAL]
        z = 1.0 + virial / (2.0 * p.duration * n * temp) if nhost else math.nan
        ex, ey = pull_direction(p.pull_slope)
        block_times = run.t_meas0 + p.block_time * np.arange(1, blocks.shape[0] + 1)
        v_along, v_across = along_across(blocks[:, B_VX], blocks[:, B_VY], p.pull_slope)
        if intr >= 0:  # along and across the pull e_F (x and y bit for bit when e_F = e_x)
            dx, dy = last[S_X] - first[S_X], last[S_Y] - first[S_Y]
            v = (dx * ex + dy * ey) / tau
            _, verr = batch_means(v_along)
            vy = (-dx * ey + dy * ex) / tau
        else:
            v = verr = vy = math.nan
        fr, frerr = friction(p.force, v, verr)  # nan without an intruder (v is nan)
        summary = {
            "temperature": temp,
            "temperature_error": (batch_means(blocks[:, B_TEMP] / max(nhost, 1))[1] if nhost and blocks.size
                                  else math.nan),
            "compressibility_factor": z,
            "intruder_velocity": v,
            "intruder_velocity_error": verr,
            "intruder_velocity_perpendicular": vy,
            "intruder_velocity_perpendicular_error": batch_means(v_across)[1] if intr >= 0 else math.nan,
            "friction": fr,
            "friction_error": frerr,
            **(stationarity_summary(p.force, block_times, v_along) if intr >= 0 else {}),
        }
        arrays = {
            "block_times": block_times,
            "block_intruder_vx": blocks[:, B_VX],
            "block_intruder_vy": blocks[:, B_VY],
            "block_host_temperature": blocks[:, B_TEMP] / max(nhost, 1),
            "block_collision_rate": blocks[:, B_RATE],
            "block_host_temperature_instant": blocks[:, B_KHOST] / max(nhost, 1),
            "block_collisions": blocks[:, B_NCOLL],
        }
        return summary, arrays
