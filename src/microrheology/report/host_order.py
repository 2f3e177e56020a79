"""The host-order section of the report (analysis/report_host_order.py): which runs it uses, their
psi6 per box size and over time, the structure of their final configurations and the numbers the
text quotes; reductions of ``microrheology.host_order``'s measurements."""
from __future__ import annotations

import warnings
from pathlib import Path
from typing import Sequence

import numpy as np

from microrheology import host_order as ho
from microrheology.report import latex
from microrheology.simulator.stored import stored_value

NUMBERS = latex.MacroFile(("HORunsSmall", "HORunsLarge", "HOPsiSmall", "HOPsiLarge", "HOScaledSmall", "HOScaledLarge",
                           "HOLocal", "HOPsiEarly", "HOPsiLate", "HOLocalEarly", "HOLocalLate", "HOSnapshots", "HOXi",
                           "HOXiErr", "HOLike", "HOLikeRandom", "HOBox"))
#: the host at small forces, where the intruder disturbs it least
MAX_FORCE = 10.0
SIZES = (250, 1000)  # the two boxes compared
LONG_RUN = 4000.0  # the runs whose psi6 is followed over time and whose final configurations are analysed
SNAPSHOTS = 40  # final configurations averaged over
BINS = np.linspace(0.0, 35.0, 141)
XI_FROM = 6.0  # g6(r) is fitted by exp(-r/xi) from this distance on (beyond the first shells)


def host_runs(records: Sequence[dict], n: int, min_duration: float = 0.0) -> list[dict]:
    """The main sweep's runs (phi 0.8, eps 0.9, zeta0 1, pulled along x) at F <= MAX_FORCE in a box
    of ``n`` disks lasting at least ``min_duration``."""
    return [r for r in records if (p := r["parameters"])["packing_fraction"] == 0.8
            and p["restitution"] == 0.9 and p["bare_friction"] == 1.0 and p.get("pull_slope", 0.0) == 0.0
            and p["particles"] == n and stored_value(p, "force") <= MAX_FORCE and p["duration"] >= min_duration]


def psi_values(runs: Sequence[dict]) -> np.ndarray:
    """(global psi6, local |psi6|) of each run's summary, one row per run."""
    return np.array([[r["summary"]["psi6"], r["summary"]["psi6_local"]] for r in runs]).reshape(-1, 2)


def snapshots(cache: Path, runs: Sequence[dict], count: int = SNAPSHOTS) -> list:
    """The final configurations of the first ``count`` runs (``host_order.snapshot``)."""
    return [ho.snapshot(cache, r) for r in runs[:count]]


def structure(snaps: Sequence, bins=BINS) -> dict:
    """Averages over the snapshots: g6(r), the species-resolved g(r) ("ss", "sb", "bb"), the
    like-neighbour share (measured, random assignment), the bin centres ``r`` and the correlation
    length of g6 (``xi``, ``xi_error``) from XI_FROM on."""
    with warnings.catch_warnings():  # a bin with no pair in any snapshot stays nan, without a warning
        warnings.simplefilter("ignore", RuntimeWarning)
        g6 = np.nanmean([ho.orientational_correlation(*s, bins) for s in snaps], axis=0)
    gr = {k: np.mean([ho.pair_correlations(*s, bins)[k] for s in snaps], axis=0) for k in ("ss", "sb", "bb")}
    like = np.mean([ho.like_neighbour_fraction(*s) for s in snaps], axis=0)
    r = 0.5 * (bins[1:] + bins[:-1])
    xi, dxi = ho.correlation_length(r, g6, XI_FROM)
    return {"g6": g6, "gr": gr, "like": like, "r": r, "xi": xi, "xi_error": dxi}


def numbers(psi: dict, history: np.ndarray, n_snapshots: int, st: dict, box: float) -> dict:
    """NUMBERS' values: ``psi`` per box size (``psi_values``), the psi6 history of the long runs at
    N = 1000 (first and last tenth), the structure ``st`` and the box side."""
    small, large = psi[SIZES[0]], psi[SIZES[1]]
    tenth = len(history) // 10
    return {"HORunsSmall": len(small), "HORunsLarge": len(large),
            "HOPsiSmall": f"{small[:, 0].mean():.2f}", "HOPsiLarge": f"{large[:, 0].mean():.2f}",
            "HOScaledSmall": f"{np.sqrt(SIZES[0]) * small[:, 0].mean():.1f}",
            "HOScaledLarge": f"{np.sqrt(SIZES[1]) * large[:, 0].mean():.1f}", "HOLocal": f"{large[:, 1].mean():.2f}",
            "HOPsiEarly": f"{history[:tenth, 0].mean():.3f}", "HOPsiLate": f"{history[-tenth:, 0].mean():.3f}",
            "HOLocalEarly": f"{history[:tenth, 1].mean():.3f}", "HOLocalLate": f"{history[-tenth:, 1].mean():.3f}",
            "HOSnapshots": n_snapshots, "HOXi": f"{st['xi']:.1f}", "HOXiErr": f"{st['xi_error']:.1f}",
            "HOLike": f"{st['like'][0]:.3f}", "HOLikeRandom": f"{st['like'][1]:.3f}", "HOBox": f"{box:.0f}"}
