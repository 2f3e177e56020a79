"""``SimulationParameters``: every input of one run, with its units, default and allowed range.

Units: R_s = m_s = 1, T = 1 at F_ex = 0 (``driving_temperature="auto"``), zeta0 in m_s per time
unit. ``to_dict()`` is what the campaign's content keys hash: a new field must not change it for
the runs already cached (see README, "The simulation campaign").
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any, Collection

import numpy as np

from microrheology.system import box_side, composition

from .packing import max_packing_fraction

#: at most this many samples (duration / sample_interval): 1e8 samples take hours of correlation
#: work; the campaign's longest runs use ~1e7
MAX_SAMPLES = 10**8
#: at most this many lags (max_lag / sample_interval) in the lag histogram (16 bytes each: 160 MB)
MAX_LAGS = 10**7
#: |pull_slope| at most this: beyond, the pull is along y within 1e-6 rad (pull along x and swap axes)
MAX_PULL_SLOPE = 1e6
#: fields that ``to_dict`` leaves out while they have these defaults (added after runs were cached)
OPTIONAL_DEFAULTS = {"pull_slope": 0.0, "measure": ()}


@dataclass(frozen=True)
class SimulationParameters:
    """All inputs of one run (units: R_s = m_s = 1, T = 1 at F_ex = 0, zeta0 in units of m_s/time).

    tc: TC-model time (Luding & McNamara 1998): a collision is elastic if either partner collided
        less than tc ago. Default 1e-5, ~1/3000 of the mean free time at phi = 0.8, T = 1
        (omega ~ 30): at eps = 0.9 it touches ~7e-4 of the collisions (chance coincidences, the
        fraction scales with tc and T does not move measurably between tc = 1e-4 and 1e-6); at
        eps = 0.1 it touches a quarter of them, inside the long-lasting contacts it exists for.
        The number of collisions it touched is reported (``tc_collisions``, ``tc_fraction``).
    min_bounce: resting-contact floor (units R_s). A host disk that the pulled intruder pushes
        ahead of it is, in exact hard-disk dynamics with eps < 1, an inelastic collapse (infinitely
        many collisions, then a lasting contact); in floating point it ends in zero-time collisions
        with a normal velocity at round-off. Every collision of a pair that the force drives
        together (normal rate a_n > 0) therefore leaves with a normal velocity of at least
        sqrt(2 a_n min_bounce): the pair separates by min_bounce before it returns. The mean
        momentum flow through such a bouncing contact is the exact contact force mu a_n for any
        floor; the floor adds a little energy (<= mu a_n w_min / 4 per time unit per contact) and
        costs sqrt(a_n / (8 min_bounce)) collisions per time unit per contact (1.2e4 at F = 5000).
        The collisions it raised are counted (``floor_collisions``). 0 switches it off (not
        recommended with a pulling force and eps < 1: see SimulationStuckError).
    equilibration: time with the full dynamics before measuring; the grown packing at phi = 0.8
        needs ~30 time units before the host temperature settles (1.5 percent low after 4).
    kick_interval: OU kick period dt; zeta0 dt/m_s = 0.02 and dt ~ 2/3 of the mean free time at phi = 0.8
        by default; convergence is tested by halving it.
    pull_slope: direction of the pull, e_F = (1, s)/sqrt(1 + s^2) (``pulling_force`` < 0 pulls along
        -e_F). 0 (default) pulls along x, which brings the intruder back onto its own path every
        lap L/V; a badly approximable slope such as ``track.GOLDEN_SLOPE`` keeps the path away
        from its earlier laps for ~L/w laps (w the track width; ``track``). Enters ``to_dict``
        (and so the campaign's content keys) only when it is not 0.
    measure: names of optional measurements to make besides the standard ones
        (``measurements.OPTIONAL``: "maps", the time-averaged host fields around the intruder and
        over the box; "transverse_current", the host's transverse momentum current for its
        viscosity). Each probes the configuration at its own interval, which leaves the dynamics
        unchanged bit for bit. In ``to_dict`` only when not empty.
    """

    packing_fraction: float = 0.8
    restitution: float = 0.9
    bare_friction: float = 1.0
    driving_temperature: float | str = "auto"
    pulling_force: float = 0.0
    particles: int = 1000
    small_fraction: float = 0.5
    intruder: bool = True
    duration: float = 100.0
    equilibration: float = 50.0
    seed: int = 0
    kick_interval: float = 0.02
    tc: float = 1e-5
    min_bounce: float = 1e-6
    sample_interval: float = 0.01
    block_time: float = 0.5
    max_lag: float | None = None
    origin_stride: int = 10
    growth_rate: float = 0.005
    growth_chunk: float = 2.0
    pull_slope: float = 0.0
    measure: tuple = ()

    def validate(self, fixed: Collection[str] = ()) -> None:
        """Every input in its range, named in the error (``_check_numbers``, ``_check_kinds``,
        ``_check_samples``), then what the model and double precision can honour (``limits``).
        ``fixed``: fields the caller cannot set (a command line without their flag), which a
        message then does not offer to change."""
        self._check_numbers()
        self._check_kinds()
        self._check_samples(fixed)
        from . import limits

        limits.check(self)

    def _finite(self, name, lo, hi, lo_open=False, hi_open=False):
        v = getattr(self, name)
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise ValueError(f"{name} must be a finite number in {_rng(lo, hi, lo_open, hi_open)}, got {v!r}")
        if (v < lo or (lo_open and v == lo)) or (v > hi or (hi_open and v == hi)):
            raise ValueError(f"{name} must be in {_rng(lo, hi, lo_open, hi_open)}, got {v!r}")

    def _check_numbers(self) -> None:
        finite = self._finite
        finite("small_fraction", 0.0, 1.0)
        finite("packing_fraction", 0.0, max_packing_fraction(self.small_fraction), lo_open=True)
        finite("restitution", 0.0, 1.0)
        finite("bare_friction", 0.0, math.inf, hi_open=True)
        finite("pulling_force", -math.inf, math.inf, lo_open=True, hi_open=True)  # sign: +e_F or -e_F
        finite("pull_slope", -MAX_PULL_SLOPE, MAX_PULL_SLOPE)
        for name in ("duration", "kick_interval", "sample_interval", "block_time", "growth_rate", "growth_chunk"):
            finite(name, 0.0, math.inf, lo_open=True, hi_open=True)
        finite("equilibration", 0.0, math.inf, hi_open=True)
        finite("tc", 0.0, math.inf, hi_open=True)
        finite("min_bounce", 0.0, 1e-3)
        if self.max_lag is not None:
            finite("max_lag", 0.0, math.inf, lo_open=True, hi_open=True)
        td = self.driving_temperature
        if isinstance(td, str):
            if td != "auto":
                raise ValueError(f"driving_temperature must be 'auto' or a number > 0, got {td!r}")
        else:
            finite("driving_temperature", 0.0, math.inf, lo_open=True, hi_open=True)

    def _check_kinds(self) -> None:
        from .measurements import OPTIONAL

        if isinstance(self.particles, bool) or not isinstance(self.particles, (int, np.integer)) or self.particles < 1:
            raise ValueError(f"particles must be an integer >= 1, got {self.particles!r}")
        nmin = min_particles(self)
        if self.particles < nmin:  # the upper end is the machine's memory (run.check_memory)
            raise ValueError(f"particles must be >= {nmin} at packing_fraction {self.packing_fraction} "
                             f"{'with' if self.intruder else 'without'} the intruder (a smaller box is narrower "
                             f"than twice the largest contact distance), got {self.particles!r}")
        if (not isinstance(self.seed, (int, np.integer)) or isinstance(self.seed, bool) or self.seed < 0
                or self.seed >= 2**64):  # the RNG seeds from 64 bits: 2**64 would be seed 0 again
            raise ValueError(f"seed must be an integer in [0, 2**64), got {self.seed!r}")
        if not isinstance(self.origin_stride, (int, np.integer)) or self.origin_stride < 1:
            raise ValueError(f"origin_stride must be an integer >= 1, got {self.origin_stride!r}")
        if (not isinstance(self.measure, (tuple, list)) or not all(isinstance(m, str) for m in self.measure)
                or not set(self.measure) <= set(OPTIONAL)):
            raise ValueError(f"measure must be a sequence of names from {sorted(OPTIONAL)}, got {self.measure!r}")
        if not isinstance(self.intruder, bool):
            raise ValueError(f"intruder must be True or False, got {self.intruder!r}")
        if not self.intruder and self.particles < 2:
            raise ValueError("particles must be >= 2 without an intruder")

    def _check_samples(self, fixed: Collection[str]) -> None:
        if self.block_time < self.sample_interval:
            raise ValueError("block_time must be >= sample_interval")
        if self.duration < 10 * self.sample_interval:
            raise ValueError(f"duration must be >= 10 sample intervals ({10 * self.sample_interval}), got {self.duration}")
        if self.duration / self.sample_interval > MAX_SAMPLES:
            longest = f"{self.sample_interval * MAX_SAMPLES:.3g}"
            if "sample_interval" in fixed:
                raise ValueError(f"duration must be <= {longest} ({MAX_SAMPLES:.0e} samples, one every "
                                 f"{self.sample_interval:g} time units), got {self.duration!r}")
            raise ValueError(f"duration / sample_interval must be <= {MAX_SAMPLES:.0e} samples, got duration "
                             f"{self.duration!r} / sample_interval {self.sample_interval!r}: duration must be <= "
                             f"{longest} at this sample_interval, or sample_interval must be >= duration / "
                             f"{MAX_SAMPLES:.0e} = {self.duration / MAX_SAMPLES:.3g}")
        lag = self.max_lag if self.max_lag else min(self.duration / 5, 1000.0)  # as Run measures it
        if lag / self.sample_interval > MAX_LAGS:
            raise ValueError(f"max_lag / sample_interval must be <= {MAX_LAGS:.0e} (lag histogram of "
                             f"16 bytes per lag), got {lag!r} / {self.sample_interval!r}")

    def to_dict(self) -> dict[str, Any]:
        """Every field, except those added after the campaign began while they keep their default
        (``OPTIONAL_DEFAULTS``): the content keys of the runs cached before stay what they were."""
        d = dataclasses.asdict(self)
        d["measure"] = sorted(d["measure"])  # JSON-ready and order-free
        for name, default in OPTIONAL_DEFAULTS.items():
            if d[name] == default or (isinstance(default, tuple) and not d[name]):
                del d[name]
        return d


def min_particles(p: SimulationParameters) -> int:
    """Smallest number of disks whose box side L exceeds twice the largest contact distance (the
    periodic cells and neighbour lists need it; a lone intruder in a smaller box is a zero-time
    collision cascade with its images). 1 in a dilute box, 11 at phi = 0.8 with the intruder."""
    n = 1 if p.intruder else 2
    while True:
        q = dataclasses.replace(p, particles=n)
        radii = composition(q)[0]
        if box_side(q, radii) > 2 * (2 * radii.max()):
            return n
        n += 1


def _rng(lo, hi, lo_open, hi_open):
    return f"{'(' if lo_open else '['}{lo}, {hi}{')' if hi_open else ']'}"
