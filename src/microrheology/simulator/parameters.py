"""``SimulationParameters``: every input of one run, with its units, default and allowed range.

The fields are the one parameter table: each carries an ``Input`` (kind, unit, range, help,
whether the ``simulate`` command line has a flag for it), from which ``validate`` checks the ranges
and ``cli.simulate`` builds its flags and help, so a new input is one field here.

Units: R_s = m_s = 1, T = 1 at F_ex = 0 (``driving_temperature="auto"``), zeta0 in m_s per time
unit. ``to_dict()`` is what the campaign's content keys hash: a new field must not change it for
the runs already cached (see README, "The simulation campaign").
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any, Callable, Collection, Mapping

import numpy as np

from microrheology.system import box_side, composition

from .limits import MIN_RESTITUTION
from .packing import max_packing_fraction
from .stored import from_stored, to_stored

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
class Input:
    """One input of a run: its kind, unit, allowed range and help.

    kind: "float", "int", "bool", "temperature" ("auto" or a number) or "names" (optional
    measurements); a float is checked against [lo, hi] (``lo_open``/``hi_open``: open ends; ``hi``
    may be a function of the parameters); ``none_ok``: None is allowed (the default). ``flag``: the
    ``simulate`` command line sets it (``--name-with-dashes``), ``required`` there. ``needs``: a
    key of ``NEEDS``, what a value other than the default acts on (a pulling force needs the
    intruder); without it the value would be ignored, so it is refused (``_check_needs``).
    """

    kind: str
    unit: str
    help: str
    lo: float = -math.inf
    hi: float | Callable = math.inf
    lo_open: bool = False
    hi_open: bool = False
    none_ok: bool = False
    flag: bool = True
    required: bool = False
    needs: str | None = None

    def range_text(self, p=None) -> str:
        hi = self.hi(p) if callable(self.hi) and p is not None else self.hi
        return _rng(self.lo, hi if not callable(hi) else "the maximum packing", self.lo_open, self.hi_open)


def _input(default, kind: str, unit: str, help: str, **kw):
    """A ``SimulationParameters`` field with its ``Input`` (the table entry)."""
    return dataclasses.field(default=default, metadata={"input": Input(kind, unit, help, **kw)})


#: what an input other than its default acts on (``Input.needs``): (test, text naming it and how to get it)
NEEDS: dict[str, tuple[Callable, str]] = {
    "intruder": (lambda p: p.intruder is True, "the intruder (intruder=True: drop --no-intruder)"),
    "friction": (lambda p: p.bare_friction != 0, "bare friction (bare_friction > 0: with 0 there is no driving)"),
}

_POSITIVE = dict(lo=0.0, lo_open=True, hi_open=True)
_NONNEGATIVE = dict(lo=0.0, hi_open=True)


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
    pull_slope: direction of the pull, e_F = (1, s)/sqrt(1 + s^2) (``force`` < 0 pulls along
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

    packing_fraction: float = _input(0.8, "float", "", "phi, every disk counted", lo=0.0, lo_open=True,
                                     hi=lambda p: max_packing_fraction(p.small_fraction), required=True)
    restitution: float = _input(0.9, "float", "", f"normal restitution eps (below {MIN_RESTITUTION:g}: refused, "
                                "see simulator/limits.py)", lo=0.0, hi=1.0, required=True)
    bare_friction: float = _input(1.0, "float", "m_s/time", "zeta0 (0: no friction, no driving)", **_NONNEGATIVE,
                                  required=True)
    driving_temperature: float | str = _input("auto", "temperature", "T", "'auto' (T = 1 at F = 0) or T_dr > 0",
                                              **_POSITIVE, needs="friction")
    force: float = _input(0.0, "float", "m_s R_s/time^2", "F_ex on the intruder along +e_F (negative: "
                          "along -e_F, e.g. -5 or --force=-5)", lo_open=True, hi_open=True, needs="intruder")
    particles: int = _input(1000, "int", "", "number of disks, intruder included", lo=1,
                            hi_open=True)
    small_fraction: float = _input(0.5, "float", "", "fraction of small host disks", lo=0.0, hi=1.0)
    intruder: bool = _input(True, "bool", "", "the pulled intruder (--no-intruder: host only)")
    duration: float = _input(100.0, "float", "time", "measured time", **_POSITIVE)
    equilibration: float = _input(50.0, "float", "time", "time before measuring", **_NONNEGATIVE)
    seed: int = _input(0, "int", "", "random seed: same seed and parameters, same run", lo=0, hi=2**64,
                       hi_open=True)
    kick_interval: float = _input(0.02, "float", "time", "OU kick period", **_POSITIVE)
    tc: float = _input(1e-5, "float", "time", "TC-model time", **_NONNEGATIVE, flag=False)
    min_bounce: float = _input(1e-6, "float", "R_s", "resting-contact floor", lo=0.0, hi=1e-3, flag=False)
    sample_interval: float = _input(0.01, "float", "time", "time between samples", **_POSITIVE, flag=False)
    block_time: float = _input(0.5, "float", "time", "block length of the batch means", **_POSITIVE, flag=False)
    max_lag: float | None = _input(None, "float", "time", "longest correlator lag (default: duration / 5, "
                                   "at most 1000)", **_POSITIVE, none_ok=True, flag=False)
    origin_stride: int = _input(10, "int", "samples", "time origins of the correlators, every this many samples",
                                lo=1, flag=False)
    growth_rate: float = _input(0.005, "float", "1/time", "Lubachevsky-Stillinger growth rate", **_POSITIVE,
                                flag=False)
    growth_chunk: float = _input(2.0, "float", "time", "growth time between velocity rescalings", **_POSITIVE,
                                 flag=False)
    pull_slope: float = _input(0.0, "float", "", "direction of the pull, e_F = (1, s)/sqrt(1 + s^2) (0: along x; "
                               "e.g. 0.6180339887498949, the golden slope)", lo=-MAX_PULL_SLOPE, hi=MAX_PULL_SLOPE,
                               needs="intruder")
    measure: tuple = _input((), "names", "", "an optional measurement to make besides the standard ones "
                            "(repeat the flag for several)")

    def validate(self, fixed: Collection[str] = ()) -> None:
        """Every input in its range, named in the error (``_check_numbers``, ``_check_kinds``,
        ``_check_samples``), then what the model and double precision can honour (``limits``).
        ``fixed``: fields the caller cannot set (a command line without their flag), which a
        message then does not offer to change."""
        self._check_numbers()
        self._check_kinds()
        self._check_samples(fixed)
        self._check_needs()
        from . import limits

        limits.check(self)

    def _finite(self, name, lo, hi, lo_open=False, hi_open=False):
        v = getattr(self, name)
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise ValueError(f"{name} must be a finite number in {_rng(lo, hi, lo_open, hi_open)}, got {v!r}")
        if (v < lo or (lo_open and v == lo)) or (v > hi or (hi_open and v == hi)):
            raise ValueError(f"{name} must be in {_rng(lo, hi, lo_open, hi_open)}, got {v!r}")

    def _check_numbers(self) -> None:
        """Every float input in its ``Input`` range (small_fraction first: packing_fraction's bound
        depends on it), and driving_temperature 'auto' or a number."""
        floats = [(name, inp) for name, inp in INPUTS.items() if inp.kind == "float"]
        for name, inp in sorted(floats, key=lambda item: item[0] != "small_fraction"):
            if inp.none_ok and getattr(self, name) is None:
                continue
            hi = inp.hi(self) if callable(inp.hi) else inp.hi
            self._finite(name, inp.lo, hi, inp.lo_open, inp.hi_open)
        td = self.driving_temperature
        if isinstance(td, str):
            if td != "auto":
                raise ValueError(f"driving_temperature must be 'auto' or a number > 0, got {td!r}")
        else:
            finite = INPUTS["driving_temperature"]
            self._finite("driving_temperature", finite.lo, finite.hi, finite.lo_open, finite.hi_open)

    def _check_kinds(self) -> None:
        from .measurements import OPTIONAL

        if isinstance(self.particles, bool) or not isinstance(self.particles, (int, np.integer)) or self.particles < 1:
            raise ValueError(f"particles must be an integer >= 1, got {self.particles!r}")
        nmin = min_particles(self)
        if self.particles < nmin:  # the upper end is the machine's memory (setup.check_memory)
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
            raise ValueError(f"duration must be >= 10 sample intervals ({10 * self.sample_interval}), "
                             f"got {self.duration}")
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

    def _check_needs(self) -> None:
        """An input set to other than its default whose ``Input.needs`` is not met would be ignored
        (a pulling force without the intruder): refused, naming both."""
        for f in dataclasses.fields(self):
            inp = f.metadata["input"]
            if inp.needs and getattr(self, f.name) != f.default and not NEEDS[inp.needs][0](self):
                raise ValueError(f"{f.name} = {getattr(self, f.name)!r} acts only with {NEEDS[inp.needs][1]}; "
                                 f"leave {f.name} at its default ({f.default!r}) or give it what it acts on")

    def to_dict(self) -> dict[str, Any]:
        """Every field under its stored name (``stored.STORED_NAMES``), except those added after the
        campaign began while they keep their default (``OPTIONAL_DEFAULTS``): the content keys of
        the runs cached before stay what they were."""
        d = dataclasses.asdict(self)
        d["measure"] = sorted(d["measure"])  # JSON-ready and order-free
        for name, default in OPTIONAL_DEFAULTS.items():
            if d[name] == default or (isinstance(default, tuple) and not d[name]):
                del d[name]
        return to_stored(d)

    @classmethod
    def from_dict(cls, stored: Mapping[str, Any], **fields) -> "SimulationParameters":
        """The parameters of stored ones (``to_dict``'s, a record's, a campaign task's; the fields
        they lack take their defaults), with ``fields`` (under the fields' names) added."""
        kw = from_stored(stored)
        kw.update(fields)
        if "measure" in kw:
            kw["measure"] = tuple(kw["measure"])
        return cls(**kw)


#: the parameter table: field name -> its ``Input``, in field order
INPUTS: dict[str, Input] = {f.name: f.metadata["input"] for f in dataclasses.fields(SimulationParameters)}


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
