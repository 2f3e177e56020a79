"""Maps of the host: time-averaged fields around the intruder and over the box (``maps=True``).

Every MAP_INTERVAL the whole configuration is binned twice (host disks only):
  * in the intruder's frame, a window of WINDOW_BEHIND .. WINDOW_AHEAD along the pull e_F and
    +-WINDOW_HALF_WIDTH across it (units R_s, cut to the box: at most L/2 - 1), bins of MAP_BIN;
    velocities as (along e_F, across);
  * in the box frame, BOX_BINS x BOX_BINS bins over [0, L)^2 (where a track the intruder keeps is
    a stripe along its path); velocities as (x, y).
Per bin the sums over samples of CHANNELS: the disk count, sum m, sum m v_1, sum m v_2, sum m |v|^2
and sum |psi6_j| (``observables.local_psi6``). ``track.map_fields`` turns them into the number
density, temperature (mass-weighted velocity variance per degree of freedom about the local mean),
mean velocity and local order. Velocities are in the lab frame.
"""
from __future__ import annotations


import numpy as np

from .. import layout as S
from ..forcing import pull_direction
from ..observables import local_psi6
from .base import Measurement
from .order import PSI6_CUTOFF

MAP_INTERVAL = 0.1
WINDOW_BEHIND, WINDOW_AHEAD, WINDOW_HALF_WIDTH, MAP_BIN = 80.0, 40.0, 40.0, 2.0
BOX_BINS = 100
CHANNELS = ("count", "mass", "momentum_1", "momentum_2", "twice_kinetic", "psi6")


def window(L: float) -> tuple[float, float, float, int, int]:
    """(behind, ahead, half width, bins along, bins across) of the intruder-frame window in a box L."""
    cap = 0.5 * L - 1.0
    behind, ahead, half = min(WINDOW_BEHIND, cap), min(WINDOW_AHEAD, cap), min(WINDOW_HALF_WIDTH, cap)
    return behind, ahead, half, max(1, int((behind + ahead) // MAP_BIN)), max(1, int((2 * half) // MAP_BIN))


def _bin_sums(index: np.ndarray, nbins: int, m, v1, v2, psi) -> np.ndarray:
    out = np.empty((nbins, len(CHANNELS)))
    for c, w in enumerate((None, m, m * v1, m * v2, m * (v1 * v1 + v2 * v2), psi)):
        out[:, c] = np.bincount(index, weights=w, minlength=nbins)
    return out


def map_sums(pos, vel, mass, radii, intr: int, L: float, force: float, pull_slope: float):
    """(window sums, box sums) of one configuration (host disks; arrays of shape (bins, CHANNELS))."""
    re, im = local_psi6(pos, radii, L, intr, PSI6_CUTOFF)
    host = np.ones(pos.shape[0], dtype=bool)
    if intr >= 0:
        host[intr] = False
    m, psi = mass[host], np.hypot(re, im)[host]
    p, v = np.mod(pos[host], L), vel[host]
    nb = BOX_BINS
    cell = np.minimum((p / (L / nb)).astype(np.int64), nb - 1)
    box = _bin_sums(cell[:, 1] * nb + cell[:, 0], nb * nb, m, v[:, 0], v[:, 1], psi)
    behind, ahead, half, na, nc = window(L)
    if intr < 0:
        return np.zeros((na * nc, len(CHANNELS))), box
    ex, ey = pull_direction(pull_slope)
    sign = 1.0 if force >= 0 else -1.0
    d = p - np.mod(pos[intr], L)
    d -= L * np.rint(d / L)
    along = sign * (d[:, 0] * ex + d[:, 1] * ey)
    across = sign * (-d[:, 0] * ey + d[:, 1] * ex)
    sel = (along >= -behind) & (along < -behind + na * MAP_BIN) & (across >= -half) & (across < -half + nc * MAP_BIN)
    ia = ((along[sel] + behind) / MAP_BIN).astype(np.int64)
    ic = ((across[sel] + half) / MAP_BIN).astype(np.int64)
    va = sign * (v[sel, 0] * ex + v[sel, 1] * ey)
    vc = sign * (-v[sel, 0] * ey + v[sel, 1] * ex)
    win = _bin_sums(ic * na + ia, na * nc, m[sel], va, vc, psi[sel])
    return win, box


class Maps(Measurement):
    name, optional = "maps", True
    keys = ("map_window", "map_box", "map_samples")

    def interval(self, p) -> float:
        return MAP_INTERVAL

    def begin(self, run, t0, pos, vel):
        _, _, _, na, nc = window(float(run.st["par"][S.L_]))
        return {"map_window": np.zeros((nc, na, len(CHANNELS))),
                "map_box": np.zeros((BOX_BINS, BOX_BINS, len(CHANNELS))), "map_samples": np.array(0)}

    def probe(self, run, t, pos, vel):
        st, o = run.st, run.obs
        win, box = map_sums(pos, vel, st["P"][:, S.M], np.ascontiguousarray(st["P"][:, S.R]), int(st["ipar"][S.INTR]),
                            float(st["par"][S.L_]), run.p.force, run.p.pull_slope)
        o["map_window"] = o["map_window"] + win.reshape(o["map_window"].shape)
        o["map_box"] = o["map_box"] + box.reshape(o["map_box"].shape)
        o["map_samples"] = np.array(int(o["map_samples"]) + 1)

    def reduce(self, run):
        L = float(run.st["par"][S.L_])
        behind, ahead, half, na, nc = window(L)
        return ({"map_samples": int(run.obs["map_samples"]),
                 "map_window_geometry": [-behind, -behind + na * MAP_BIN, -half, -half + nc * MAP_BIN, MAP_BIN],
                 "map_box_bin": L / BOX_BINS, "map_channels": list(CHANNELS)},
                {"map_window": run.obs["map_window"], "map_box": run.obs["map_box"]})
