"""The interface of a measurement (``measurements``) and the column aggregations it declares."""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Callable, Sequence

import numpy as np


@dataclass(frozen=True)
class Column:
    """A friction.csv column: ``name`` and how the summaries of a state point's runs combine into it."""

    name: str
    aggregate: Callable[[Sequence[dict]], Any]
    #: the type of its cells (``campaign.tables.read_table``): float (empty: nan), bool (empty: None)
    type: type = float


def weighted_mean(key: str, weight: str) -> Callable[[Sequence[dict]], float | None]:
    """Mean of ``key`` over the runs that measured it, weighted by their ``weight`` (a sample count or
    the simulated time); None (an empty cell) where no run did (runs made before the observable)."""

    def aggregate(summaries: Sequence[dict]) -> float | None:
        have = [(x[key], x[weight]) for x in summaries if x.get(key) is not None and math.isfinite(x[key])]
        if not have:
            return None
        w = np.array([c for _, c in have], float)
        return float(np.sum(w * np.array([v for v, _ in have])) / np.sum(w))

    return aggregate


def combined_error(key: str, weight: str) -> Callable[[Sequence[dict]], float | None]:
    """The error of the ``weight``-weighted mean of independent runs, sqrt(sum (w_i e_i)^2) / sum w_i,
    over the runs that measured ``key`` (the errors); None where none did."""

    def aggregate(summaries: Sequence[dict]) -> float | None:
        have = [(x[key], x[weight]) for x in summaries if x.get(key) is not None and math.isfinite(x[key])]
        if not have:
            return None
        w = np.array([c for _, c in have], float)
        return float(np.sqrt(np.sum((w * np.array([e for e, _ in have])) ** 2)) / np.sum(w))

    return aggregate


class Measurement:
    """One observable of a run (see the package docstring). Subclasses override what they use."""

    #: its name; an ``optional`` one is made only when a run asks for it (``SimulationParameters.measure``)
    name: str = ""
    optional: bool = False
    #: entries of ``Run.obs`` this measurement owns
    keys: tuple[str, ...] = ()
    #: its friction.csv columns
    columns: tuple[Column, ...] = ()

    def enabled(self, p) -> bool:
        """Whether a run of parameters ``p`` makes this measurement."""
        return not self.optional or self.name in p.measure

    def begin(self, run, t0: float, pos: np.ndarray, vel: np.ndarray) -> dict[str, np.ndarray]:
        """Its initial ``Run.obs`` entries at the start of the measurement (unwrapped positions at t0)."""
        return {}

    def samples(self, run, buf: np.ndarray, ns: int) -> None:
        """Take the event loop's samples buf[:ns] (the run's first sample has index run.obs["nsamples"])."""

    def chunk_end(self, run, t: float, pos: np.ndarray, vel: np.ndarray) -> None:
        """Take the configuration at the end of a measurement chunk (positions wrapped into the box)."""

    def interval(self, p) -> float | None:
        """Time between two ``probe`` calls (None: never probed). The run stops the event loop at
        t_meas0 + k interval to probe, which does not change the dynamics (bit for bit)."""
        return None

    def probe(self, run, t: float, pos: np.ndarray, vel: np.ndarray) -> None:
        """Take the configuration at a probe time (positions as ``chunk_end``)."""

    def reduce(self, run) -> tuple[dict[str, Any], dict[str, np.ndarray]]:
        """Its summary entries and arrays of the finished run."""
        return {}, {}

    #: summary entries that ``backfill`` can compute for runs made before the measurement had them
    backfill_keys: tuple[str, ...] = ()

    def backfill(self, record: dict, arrays: dict) -> dict[str, Any]:
        """The ``backfill_keys`` of a cached run (its record and stored arrays) that lacks them."""
        return {}
