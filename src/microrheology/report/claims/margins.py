"""Threshold verdicts with their margins: a measured value with a statistical and (where known) a
systematic error, compared with a threshold; the verdict names how far the value lies from the
threshold in total errors, and a value within AT_THRESHOLD_ERRORS of it is "open (at the
threshold)", with the verdict on each side named.

An ``Estimate``'s systematic error is None where there is none to add (a fit, a model) and where
the code does not yet provide one; ``sys_pending`` marks the latter (an N -> infinity limit before
the spread between extrapolation forms is known), and the margin text then says so.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

#: a value closer to its threshold than this many total errors is decided by neither side: one
#: error is where a 1-sigma shift of the value would flip the verdict
AT_THRESHOLD_ERRORS = 1.0
AT_THRESHOLD = "open (at the threshold)"
#: beyond this many total errors the count says nothing more (a computed curve's numerical error
#: can be 1e-9 of its margin): printed as "> MANY_ERRORS"
MANY_ERRORS = 1000.0


@dataclass(frozen=True)
class Estimate:
    """A measured value, its statistical error and its systematic error (None: not yet known)."""

    value: float
    stat: float
    sys: float | None = None
    sys_pending: bool = False  # a systematic error exists but is not yet included

    def __post_init__(self):
        if not (self.stat >= 0 or math.isnan(self.stat)):
            raise ValueError(f"stat must be >= 0, got {self.stat}")
        if self.sys is not None and not self.sys >= 0:
            raise ValueError(f"sys must be >= 0 or None, got {self.sys}")

    @property
    def total(self) -> float:
        """sqrt(stat^2 + sys^2), the error every verdict uses."""
        return math.hypot(self.stat, self.sys or 0.0)

    def text(self, digits: int = 3) -> str:
        sys = f" (stat) $\\pm${self.sys:.{digits}f} (sys)" if self.sys is not None else ""
        return f"{self.value:.{digits}f}$\\pm${self.stat:.{digits}f}{sys}"


@dataclass(frozen=True)
class Margin:
    """How far ``estimate`` lies on the good side of ``threshold`` (``distance``, positive: the claim
    holds), in total errors (``errors``), and the verdict that gives."""

    estimate: Estimate
    threshold: float
    distance: float
    errors: float
    verdict: str
    sides: tuple[str, str]  # (verdict on the good side, on the bad side)
    good_side: str = "inside"  # the good side in words: inside (``within``), below, above
    what: str = "x<"  # the quantity and relation the threshold is on (LaTeX math)

    @property
    def at_threshold(self) -> bool:
        return self.verdict == AT_THRESHOLD

    def text(self, what: str | None = None, digits: int = 4) -> str:
        """"margin +d (k total errors) to $what threshold$", the systematic error's state, and at
        the threshold the verdict on either side; ``what`` is LaTeX math, e.g. "|a|<"."""
        sys = " (statistical only: systematic error not yet included)" if self.estimate.sys_pending else ""
        side = (f"; {self.sides[0]} if {self.good_side}, {self.sides[1]} if not" if self.at_threshold else "")
        errors = (("no error" if not math.isfinite(self.errors) else f"{self.errors:+.1f} total errors"
                   if abs(self.errors) < MANY_ERRORS else f"{'+' if self.errors > 0 else '-'}$>${MANY_ERRORS:g}"
                   " total errors"))
        return f"margin {self.distance:+.{digits}f} ({errors}) to ${what or self.what}{self.threshold:.3g}${sys}{side}"


def _verdict(distance: float, error: float, good: str, bad: str) -> tuple[str, float]:
    errors = distance / error if error > 0 else (math.copysign(math.inf, distance) if distance else 0.0)
    if not math.isfinite(distance):
        return "open", math.nan
    if abs(errors) < AT_THRESHOLD_ERRORS:
        return AT_THRESHOLD, errors
    return (good if errors > 0 else bad), errors


def within(estimate: Estimate, target: float, tolerance: float, good: str = "yes", bad: str = "no") -> Margin:
    """|value - target| below ``tolerance``: ``good`` where it is so by more than
    AT_THRESHOLD_ERRORS total errors, ``bad`` where it exceeds it by as much, else at the threshold."""
    if not tolerance >= 0:
        raise ValueError(f"tolerance must be >= 0, got {tolerance}")
    d = tolerance - abs(estimate.value - target)
    v, k = _verdict(d, estimate.total, good, bad)
    return Margin(estimate, tolerance, d, k, v, (good, bad), "inside", f"|x-{target:g}|<")


def below(estimate: Estimate, threshold: float, good: str = "yes", bad: str = "no", what: str = "x<") -> Margin:
    """value below ``threshold`` (same margin rule as ``within``); ``what``: the quantity and "<"."""
    d = threshold - estimate.value
    v, k = _verdict(d, estimate.total, good, bad)
    return Margin(estimate, threshold, d, k, v, (good, bad), "below", what)


def above(estimate: Estimate, threshold: float, good: str = "yes", bad: str = "no", what: str = "x>") -> Margin:
    """value above ``threshold`` (same margin rule as ``within``); ``what``: the quantity and ">"."""
    d = estimate.value - threshold
    v, k = _verdict(d, estimate.total, good, bad)
    return Margin(estimate, threshold, d, k, v, (good, bad), "above", what)


def graded(estimate: Estimate, edges, worst: str = "no", what: str = "x<") -> Margin:
    """A graded rule on a value that is better the smaller it is: ``edges`` ((t1, v1), (t2, v2), ...)
    with t1 < t2 < ...: value below t1 gives v1, below t2 (and at or above t1) v2, ..., at or above
    the last edge ``worst``. The margin is to the edge nearest the value (positive: below it); within
    AT_THRESHOLD_ERRORS total errors of that edge the verdict is "open (at the threshold)", with the
    verdicts on both sides of the edge named."""
    ts = [t for t, _ in edges]
    if not ts or any(b <= a for a, b in zip(ts, ts[1:])):
        raise ValueError(f"edges must be a non-empty list of increasing thresholds, got {ts}")
    verdicts = [v for _, v in edges] + [worst]
    if not math.isfinite(estimate.value):
        return Margin(estimate, ts[-1], math.nan, math.nan, "open", (verdicts[-2], worst), "below", what)
    k = min(range(len(ts)), key=lambda i: abs(estimate.value - ts[i]))
    d = ts[k] - estimate.value
    v, errors = _verdict(d, estimate.total, verdicts[k], verdicts[k + 1])
    return Margin(estimate, ts[k], d, errors, v, (verdicts[k], verdicts[k + 1]), "below", what)
