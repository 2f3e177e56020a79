"""What a finished run reports: the summary and the arrays, from the run's state and counters and
from each of its measurements (``measurements``: the intruder's motion and friction, the
correlator, the collision partners, the host ahead, order, overlaps, ...).

Here: the run itself (box, counts of collisions, kicks, events and rebuilds, energy and momentum,
timing) and its final configuration; everything an observable computes is in its own module.
"""
from __future__ import annotations

from typing import Any

import numpy as np

from . import layout as S
from .events import positions_at


def reduce(run) -> tuple[dict[str, Any], dict[str, np.ndarray]]:
    """(summary, arrays) of the finished ``run.Run``."""
    p, st, o = run.p, run.st, run.obs
    P, I, par, ipar = st["P"], st["I"], st["par"], st["ipar"]
    intr = int(ipar[S.INTR])
    n = P.shape[0]
    par0, ipar0 = o["par0"], o["ipar0"]
    ncoll = int(ipar[S.NCOLL] - ipar0[S.NCOLL])
    pos, vel = positions_at(run.t_meas0 + p.duration, P, I, par[S.L_], True)
    m = P[:, S.M]
    summary = {
        "particles": n,
        "host_particles": n - (1 if intr >= 0 else 0),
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
        "collision_rate_per_particle": 2.0 * ncoll / (n * p.duration),
        "energy_dissipated": float(par[S.ELOST] - par0[S.ELOST]),
        "energy_injected_by_kicks": float(par[S.EKICK] - par0[S.EKICK]),
        "momentum_start": o["momentum0"].tolist(),
        "momentum_end": (m[:, None] * vel).sum(0).tolist(),
        "energy_start": float(o["energy0"]),
        "energy_end": float(0.5 * np.sum(m[:, None] * vel**2)),
        "wall_seconds": run.wall,
    }
    arrays = {}
    for meas in run.measurements:
        s, a = meas.reduce(run)
        summary.update(s)
        arrays.update(a)
    summary["measurement_wall_seconds"] = run.wall_meas
    summary["collisions_per_second"] = ncoll / run.wall_meas if run.wall_meas > 0 else float("nan")
    summary["events_per_second"] = summary["events"] / run.wall_meas if run.wall_meas > 0 else float("nan")
    arrays.update({"final_positions": pos, "final_velocities": vel, "radii": P[:, S.R]})
    return summary, arrays
