"""How long the runs of one state point need to settle, from their stored block series.

A single run cannot say it: the intruder's velocity in a dilute box has slow components on the
scale of a lap, so the batch-means error of a window a few laps long is too small, and a window
test on one run fails in late, settled windows as often as in early ones. Several seeds can: each
run is cut into ``windows`` equal windows and each window's mean velocity divided by the run's mean
over its last ``FLAT_WINDOWS`` windows (the ``Profile``). The runs have settled from the first
window on which the windows agree across the seeds (``settled_from``): a two-way analysis of
variance, seeds x windows, whose error is the seeds' scatter about their own levels (so the slow
components are in it, and a seed that sits higher than another throughout does not count as drift).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np
from scipy import stats

#: the error is the runs' scatter about their own levels: it needs two runs
MIN_RUNS = 2
#: a flat tail is at least this many windows (and each run is normalised by its mean over them)
FLAT_WINDOWS = 4
#: the tail is flat if its windows' F statistic has p >= P_FLAT (3 sigma, as the tables' two-run test)
P_FLAT = 0.0027


@dataclass(frozen=True)
class Profile:
    """The runs' window velocities over the run, each relative to the run's late mean."""

    start: np.ndarray  # window start, time since the measurement began
    width: float  # window length (time)
    values: np.ndarray  # (runs, windows): window mean / the run's mean over its last FLAT_WINDOWS windows

    @property
    def runs(self) -> int:
        return self.values.shape[0]

    @property
    def mean(self) -> np.ndarray:
        return self.values.mean(axis=0)

    @property
    def error(self) -> np.ndarray:
        return self.values.std(axis=0, ddof=1) / math.sqrt(self.runs)


def profile(series: Sequence[np.ndarray], block_time: float, windows: int = 8) -> Profile:
    """The ``Profile`` of block series (one per run, blocks of ``block_time``; cut to the shortest)."""
    if len(series) < MIN_RUNS:
        raise ValueError(f"series must hold at least {MIN_RUNS} runs (the error is their scatter), got {len(series)}")
    if not (isinstance(windows, int) and windows >= FLAT_WINDOWS + 1):
        raise ValueError(f"windows must be an integer >= {FLAT_WINDOWS + 1}, got {windows!r}")
    if not block_time > 0:
        raise ValueError(f"block_time must be > 0, got {block_time}")
    n = min(len(s) for s in series) // windows
    if n < 1:
        raise ValueError(f"each series needs at least windows = {windows} blocks")
    means = np.array([np.asarray(s, float)[: n * windows].reshape(windows, n).mean(axis=1) for s in series])
    values = means / means[:, -FLAT_WINDOWS:].mean(axis=1, keepdims=True)
    if _residual(values) == 0:
        raise ValueError("series: the runs move together exactly (no scatter to test against: the same run twice?)")
    return Profile(np.arange(windows) * n * block_time, n * block_time, values)


def _residual(x: np.ndarray) -> float:
    """Sum of squares of x about its row (seed) and column (window) means."""
    return float(np.sum((x - x.mean(axis=1, keepdims=True) - x.mean(axis=0) + x.mean()) ** 2))


def flat_p(values: np.ndarray) -> float:
    """p-value of "the windows (columns) share one mean" in a seeds x windows table: the F test of
    the two-way analysis of variance without replication."""
    runs, windows = values.shape
    between = runs * float(np.sum((values.mean(axis=0) - values.mean()) ** 2)) / (windows - 1)
    dof = (windows - 1) * (runs - 1)
    return float(stats.f.sf(between / (_residual(values) / dof), windows - 1, dof))


def settled_from(p: Profile) -> float | None:
    """The start of the first window from which the windows agree (``flat_p`` >= P_FLAT over at
    least FLAT_WINDOWS of them); None if they never do (the runs drift to their end)."""
    for k in range(p.values.shape[1] - FLAT_WINDOWS + 1):
        if flat_p(p.values[:, k:]) >= P_FLAT:
            return float(p.start[k])
    return None
