"""What a finished run reports: the summary (friction, temperature, counts, checks) and the arrays
(correlator, MSD, block series, final configuration), from the run's state and accumulators.

Friction zeta = F_ex / <v . e_F>, the paper's definition, with <v . e_F> the intruder's mean velocity
along the pull (total displacement / time; e_F = e_x unless ``pull_slope`` tilts it) and its
batch-means error over the blocks (``layout.B_*``); ``intruder_velocity_perpendicular`` is the
mean velocity across the pull (zero within its error in a steady state).
``temperature`` is the whole host's; ``collision_partner_temperature`` that of the disks the
intruder hits, just before it hits them (mass-weighted velocity variance per degree of freedom
over its collisions, about their mean velocity ``collision_partner_velocity``): in a periodic
box heated by the pull the two differ when the intruder's hot wake cools before it comes round.
Partners are sampled per collision, so faster disks count a little more (by their share of the
relative speed; negligible for an intruder much faster than the host), and they include the
disks the intruder itself has just set moving: in a dense host it mostly hits the layer it
pushes. ``fresh_partner_temperature`` is the same over the partners the intruder has not hit
within the last ``run.FRESH_RELAXATIONS`` relaxation times (``fresh_partner_fraction`` of its
collisions): without the disks it hit itself, but with those its recoils set moving (in a dilute
host these keep the fresh partners hot in every box; report, dilute hosts).
``ahead_temperature`` is that of the host disks in a window ahead of the intruder, beyond
that layer (``run.ahead_sums``, at every chunk end): the host it is about to meet.
"""
from __future__ import annotations

import math
from typing import Any

import numpy as np

from microrheology.system import R_SMALL

from . import layout as S
from .events import positions_at
from .forcing import pull_direction
from .layout import B_KHOST, B_NCOLL, B_RATE, B_TEMP, B_VX, B_VY, S_KINT, S_T, S_X, S_Y
from .observables import Z_STATIONARY, batch_means, halves, trend


def sums_temperature(count, sm, smx, smy, sv2, ex=1.0, ey=0.0) -> tuple[float, float]:
    """(temperature, mean velocity along e_F = (ex, ey)) of ``count`` samples of disks from the sums
    of m, m v_x, m v_y and m |v|^2: the mass-weighted velocity variance per degree of freedom about
    the mean velocity (2D). (nan, nan) with fewer than 2 samples or no mass."""
    if count < 2 or not sm > 0:
        return math.nan, math.nan
    return (sv2 - (smx * smx + smy * smy) / sm) / (2.0 * count), (smx * ex + smy * ey) / sm


def stationarity_summary(force: float, times: np.ndarray, v_along: np.ndarray) -> dict[str, float]:
    """Is the run stationary? The mean velocity along the pull in its two halves (``observables.halves``)
    as frictions F / v, their z-score (stationary if |z| <= ``observables.Z_STATIONARY``) and the
    linear trend of the velocity over the run relative to its mean (``observables.trend``)."""
    m1, e1, m2, e2, z = halves(v_along)
    slope, slope_err = trend(times, v_along)
    span = float(times[-1] - times[0]) if times.size > 1 else math.nan
    mean = float(np.mean(v_along)) if v_along.size else math.nan

    def friction(v):
        return force / v if force != 0 and v * force > 0 else math.nan

    return {"friction_first_half": friction(m1), "friction_second_half": friction(m2),
            "velocity_first_half": m1, "velocity_first_half_error": e1,
            "velocity_second_half": m2, "velocity_second_half_error": e2,
            "stationarity_z": z, "stationary": bool(math.isfinite(z) and abs(z) <= Z_STATIONARY),
            "velocity_trend_over_run": slope * span / mean if mean else math.nan,
            "velocity_trend_z": slope / slope_err if slope_err and slope_err > 0 else math.nan}


def reduce(run) -> tuple[dict[str, Any], dict[str, np.ndarray]]:
    """(summary, arrays) of the finished ``run.Run``."""
    p, st, o = run.p, run.st, run.obs
    P, I, par, ipar = st["P"], st["I"], st["par"], st["ipar"]
    intr = int(ipar[S.INTR])
    n = P.shape[0]
    nhost = n - (1 if intr >= 0 else 0)
    first, last = o["first"], o["last"]
    tau = last[S_T] - first[S_T]
    temp = (last[S_KINT] - first[S_KINT]) / (tau * nhost) if nhost else math.nan
    par0, ipar0 = o["par0"], o["ipar0"]
    ncoll = int(ipar[S.NCOLL] - ipar0[S.NCOLL])
    t_end = run.t_meas0 + p.duration
    virial = par[S.VIRIAL] - par0[S.VIRIAL]
    z = 1.0 + virial / (2.0 * p.duration * n * temp) if nhost else math.nan
    rate = 2.0 * ncoll / (n * p.duration)
    blocks = o["blocks"]
    ex, ey = pull_direction(p.pull_slope)
    if intr >= 0:  # along and across the pull e_F (x and y bit for bit when e_F = e_x)
        dx, dy = last[S_X] - first[S_X], last[S_Y] - first[S_Y]
        v = (dx * ex + dy * ey) / tau
        _, verr = batch_means(blocks[:, B_VX] * ex + blocks[:, B_VY] * ey)
        vy = (-dx * ey + dy * ex) / tau
    else:
        v = verr = vy = math.nan
    if intr >= 0 and p.pulling_force != 0 and v * p.pulling_force > 0:  # F and <v> along the same way
        fr = p.pulling_force / v
        frerr = p.pulling_force * verr / v**2
    else:
        fr = frerr = math.nan
    stationarity = stationarity_summary(p.pulling_force, run.t_meas0 + p.block_time * np.arange(1, blocks.shape[0] + 1),
                                        blocks[:, B_VX] * ex + blocks[:, B_VY] * ey) if intr >= 0 else {}
    # the host the intruder meets: its collision partners just before impact, mass-weighted,
    # temperature per degree of freedom about their mean velocity
    n_meet = int(ipar[S.NCOLL_INTR] - ipar0[S.NCOLL_INTR])
    sums = [float(par[k] - par0[k]) for k in (S.PSM, S.PSMVX, S.PSMVY, S.PSMV2)]
    partner_t, partner_v = sums_temperature(n_meet, *sums, ex, ey) if intr >= 0 else (math.nan, math.nan)
    n_fresh = int(ipar[S.NFRESH] - ipar0[S.NFRESH])
    sums = [float(par[k] - par0[k]) for k in (S.FSM, S.FSMVX, S.FSMVY, S.FSMV2)]
    fresh_t, fresh_v = sums_temperature(n_fresh, *sums, ex, ey) if intr >= 0 else (math.nan, math.nan)
    ahead = o["ahead"]
    ahead_t, ahead_v = (sums_temperature(ahead[0], *ahead[1:], ex, ey) if intr >= 0
                        else (math.nan, math.nan))
    vs = o["vsums"]
    if intr >= 0 and vs[4] > 0:
        vmx, vmy = vs[0] / vs[4], vs[2] / vs[4]
        summary_intr = {"intruder_vx_mean_sampled": vmx, "intruder_vx_variance": vs[1] / vs[4] - vmx**2,
                        "intruder_vy_variance": vs[3] / vs[4] - vmy**2}
    else:
        summary_intr = {"intruder_vx_mean_sampled": math.nan, "intruder_vx_variance": math.nan,
                        "intruder_vy_variance": math.nan}
    pos, vel = positions_at(t_end, P, I, par[S.L_], True)
    m = P[:, S.M]
    mom = (m[:, None] * vel).sum(0)
    energy = 0.5 * np.sum(m[:, None] * vel**2)
    psi6 = o["psi6"]
    max_ov = max(float(par[S.MAXOV]), float(o["overlap_scan"]), 0.0) / R_SMALL
    cnt = np.maximum(o["ccount"], 1)
    phis = (o["cre"] + 1j * o["cim"]) / cnt[:, None]
    msd = o["msd"] / cnt[:, None]
    summary = {
        "particles": n,
        "host_particles": nhost,
        "box_side": float(par[S.L_]),
        "cells_per_side": int(ipar[S.NCELL]),
        "neighbour_skin": float(par[S.SKIN]),
        "driving_temperature": run.td,
        "simulated_time": float(p.duration),
        "equilibration_time": float(p.equilibration),
        "growth_time": float(run.t_growth),
        "collisions": ncoll,
        "collisions_total": int(ipar[S.NCOLL]),
        "intruder_collisions": int(ipar[S.NCOLL_INTR] - ipar0[S.NCOLL_INTR]),
        "kicks": int(ipar[S.NKICK] - ipar0[S.NKICK]),
        "events": int(ipar[S.NEVENT] - ipar0[S.NEVENT]),
        "events_total": int(ipar[S.NEVENT]),
        "invalid_events": int(ipar[S.NINVAL] - ipar0[S.NINVAL]),
        "neighbour_rebuilds": int(ipar[S.NREBUILD] - ipar0[S.NREBUILD]),
        "tc_collisions": int(ipar[S.NTC] - ipar0[S.NTC]),
        "tc_fraction": (ipar[S.NTC] - ipar0[S.NTC]) / ncoll if ncoll else 0.0,
        "floor_collisions": int(ipar[S.NFLOOR] - ipar0[S.NFLOOR]),
        "temperature": temp,
        "collision_partner_temperature": partner_t,
        "collision_partner_velocity": partner_v,
        "fresh_partner_temperature": fresh_t,
        "fresh_partner_velocity": fresh_v,
        "fresh_partner_collisions": n_fresh,
        "fresh_partner_fraction": n_fresh / n_meet if n_meet else math.nan,
        "ahead_temperature": float(ahead_t),
        "ahead_velocity": float(ahead_v),
        "ahead_samples": int(ahead[0]),
        "temperature_error": batch_means(blocks[:, B_TEMP] / max(nhost, 1))[1] if nhost and blocks.size else math.nan,
        "compressibility_factor": z,
        "collision_rate_per_particle": rate,
        "intruder_velocity": v,
        "intruder_velocity_error": verr,
        "intruder_velocity_perpendicular": vy,
        "friction": fr,
        "friction_error": frerr,
        "max_overlap": max_ov,
        "psi6": float(psi6[:, 0].mean()) if psi6.size else math.nan,
        "psi6_local": float(psi6[:, 1].mean()) if psi6.size else math.nan,
        "energy_dissipated": float(par[S.ELOST] - par0[S.ELOST]),
        "energy_injected_by_kicks": float(par[S.EKICK] - par0[S.EKICK]),
        "momentum_start": o["momentum0"].tolist(),
        "momentum_end": mom.tolist(),
        "energy_start": float(o["energy0"]),
        "energy_end": float(energy),
        "q_vectors": o["qv"].tolist(),
        "wall_seconds": run.wall,
        **summary_intr,
        **stationarity,
    }
    summary["measurement_wall_seconds"] = run.wall_meas
    summary["collisions_per_second"] = ncoll / run.wall_meas if run.wall_meas > 0 else math.nan
    summary["events_per_second"] = summary["events"] / run.wall_meas if run.wall_meas > 0 else math.nan
    arrays = {
        "lag_times": o["lags"] * p.sample_interval,
        "q_vectors": o["qv"],
        "phi_s": phis,
        "msd_mean_dx": msd[:, 0],
        "msd_dx2": msd[:, 1],
        "msd_dy2": msd[:, 2],
        "block_times": run.t_meas0 + p.block_time * np.arange(1, blocks.shape[0] + 1),
        "block_intruder_vx": blocks[:, B_VX],
        "block_intruder_vy": blocks[:, B_VY],
        "block_host_temperature": blocks[:, B_TEMP] / max(nhost, 1),
        "block_collision_rate": blocks[:, B_RATE],
        "block_host_temperature_instant": blocks[:, B_KHOST] / max(nhost, 1),
        "block_collisions": blocks[:, B_NCOLL],
        "psi6_samples": psi6,
        "final_positions": pos,
        "final_velocities": vel,
        "radii": P[:, S.R],
    }
    return summary, arrays
