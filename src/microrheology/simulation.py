"""Public entry point of the event-driven simulator: parameters, ``simulate``, output, checkpoints.

Model (paper Eq. 1, Sec. II B): 2D periodic square box; host = bidisperse smooth hard disks
R_s = 1, R_b = 5/4, m_s = 1, m_b = 25/16 (fraction ``small_fraction`` small); optional intruder
R_0 = 2, m_0 = 4, pulled along x by ``pulling_force`` (negative: along -x); normal restitution ``restitution`` with
the TC model; bare friction ``bare_friction`` and random driving at ``driving_temperature``
on every particle (exact OU kicks every ``kick_interval``, see ``driving``). Units: R_s = m_s = 1,
time such that the host temperature is T = 1 at F_ex = 0 (``driving_temperature="auto"``).

Stages: random insertion at phi = 0.35, Lubachevsky-Stillinger growth to the target phi
(elastic, velocities rescaled to T = 1 every ``growth_chunk``), Maxwellian T = 1, then
``equilibration`` with the full dynamics (driving, force), then ``duration`` of measurement.
The run is cut into fixed chunks; a checkpoint (all state arrays + RNG + accumulators) can be
written at any chunk end, and resuming from it gives bit-identical output.
"""
from __future__ import annotations

import dataclasses
import hashlib
import json
import math
import os
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from . import state as S
from .cells import cell_geometry
from .neighbours import max_neighbours
from .driving import kick_coefficients, seed_state, uniform  # noqa: F401  (uniform: numba RNG)
from .events import (NSCOL, S_KHOST, S_KINT, S_NCOLL, S_T, S_VX, S_VY, S_X, S_Y, advance, positions_at, reorder,
                     synchronise, worst_overlap)
from .observables import accumulate, batch_means, hexatic_order, log_lags, q_vectors
from .packing import INSERTION_PACKING, max_packing_fraction, random_insertion
from .provenance import atomic_save_npz, atomic_write_json, progress, provenance

R_SMALL, R_BIG, R_INTRUDER = 1.0, 1.25, 2.0
M_SMALL, M_BIG, M_INTRUDER = 1.0, 25.0 / 16.0, 4.0
SAMPLE_CAPACITY = 20000
#: neighbourhood half side h (units R_s) of the neighbour lists, an engine setting, not a model
#: parameter (results change only through round-off): h = max(SKIN_DENSE, SKIN_FREE x free
#: spacing), the free spacing 1/sqrt(n) - 2 <R> between the host disks (n = number density), so
#: dense fluids get short lists and dilute gases, whose disks fly far, rare rebuilds.
SKIN_DENSE = S.SKIN_DENSE
SKIN_FREE = 0.5
# events per compiled call; between calls the run checks that simulated time advances (a Zeno
# cascade at a grazing contact would otherwise hang silently, see SimulationStuckError)
MAX_EVENTS_PER_CALL = 1 << 24
#: events per particle between two renumberings in spatial order (``events.reorder``, ~0.85 us per
#: particle, the cost of ~1.3 collisions): at phi = 0.8 a disk moves less than its cage size in
#: 500 events, so memory order decays slowly; 50 (before) spent 3 percent of the run on it
REORDER_EVENTS = 500
#: layout of the checkpointed state arrays, part of the checkpoint key: a checkpoint written by an
#: engine with another layout is not resumed but started afresh (2: neighbour lists ``NB``)
CHECKPOINT_FORMAT = 2


class SimulationStuckError(ArithmeticError):
    """The event loop processed MAX_EVENTS_PER_CALL events without simulated time advancing.

    Seen (before the resting-contact floor ``min_bounce`` existed) at eps = 0.1, phi = 0.8 with a
    pulled intruder: the accelerated intruder and a host disk at a grazing contact that the force
    drives into overlap, normal relative velocity ~1e-16, re-predicted to collide after zero time,
    forever (the TC model cannot help: an elastic collision reverses a ~1e-16 velocity). With
    ``min_bounce > 0`` this is not expected; the check stays as a guard against hangs.
    """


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

    def validate(self) -> None:
        def finite(name, lo, hi, lo_open=False, hi_open=False):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise ValueError(f"{name} must be a finite number in {_rng(lo, hi, lo_open, hi_open)}, got {v!r}")
            if (v < lo or (lo_open and v == lo)) or (v > hi or (hi_open and v == hi)):
                raise ValueError(f"{name} must be in {_rng(lo, hi, lo_open, hi_open)}, got {v!r}")

        finite("small_fraction", 0.0, 1.0)
        phimax = max_packing_fraction(self.small_fraction)
        finite("packing_fraction", 0.0, phimax, lo_open=True)
        finite("restitution", 0.0, 1.0)
        finite("bare_friction", 0.0, math.inf, hi_open=True)
        finite("pulling_force", -math.inf, math.inf, lo_open=True, hi_open=True)  # sign: +x or -x
        finite("duration", 0.0, math.inf, lo_open=True, hi_open=True)
        finite("equilibration", 0.0, math.inf, hi_open=True)
        finite("kick_interval", 0.0, math.inf, lo_open=True, hi_open=True)
        finite("tc", 0.0, math.inf, hi_open=True)
        finite("min_bounce", 0.0, 1e-3)
        finite("sample_interval", 0.0, math.inf, lo_open=True, hi_open=True)
        finite("block_time", 0.0, math.inf, lo_open=True, hi_open=True)
        finite("growth_rate", 0.0, math.inf, lo_open=True, hi_open=True)
        finite("growth_chunk", 0.0, math.inf, lo_open=True, hi_open=True)
        if isinstance(self.particles, bool) or not isinstance(self.particles, (int, np.integer)) or self.particles < 1:
            raise ValueError(f"particles must be an integer >= 1, got {self.particles!r}")
        if not isinstance(self.seed, (int, np.integer)) or isinstance(self.seed, bool) or self.seed < 0:
            raise ValueError(f"seed must be an integer >= 0, got {self.seed!r}")
        if not isinstance(self.origin_stride, (int, np.integer)) or self.origin_stride < 1:
            raise ValueError(f"origin_stride must be an integer >= 1, got {self.origin_stride!r}")
        if self.max_lag is not None:
            finite("max_lag", 0.0, math.inf, lo_open=True, hi_open=True)
        td = self.driving_temperature
        if isinstance(td, str):
            if td != "auto":
                raise ValueError(f"driving_temperature must be 'auto' or a number > 0, got {td!r}")
        else:
            finite("driving_temperature", 0.0, math.inf, lo_open=True, hi_open=True)
        if not self.intruder and self.particles < 2:
            raise ValueError("particles must be >= 2 without an intruder")
        if self.block_time < self.sample_interval:
            raise ValueError("block_time must be >= sample_interval")
        if self.duration < 10 * self.sample_interval:
            raise ValueError(f"duration must be >= 10 sample intervals ({10 * self.sample_interval}), got {self.duration}")

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)


def _rng(lo, hi, lo_open, hi_open):
    return f"{'(' if lo_open else '['}{lo}, {hi}{')' if hi_open else ']'}"


# ---------------------------------------------------------------- set-up
def composition(p: SimulationParameters) -> tuple[np.ndarray, np.ndarray, int]:
    """Radii, masses and the intruder index (0, or -1 without intruder)."""
    nhost = p.particles - (1 if p.intruder else 0)
    nsmall = int(round(p.small_fraction * nhost))
    radii = [R_SMALL] * nsmall + [R_BIG] * (nhost - nsmall)
    masses = [M_SMALL] * nsmall + [M_BIG] * (nhost - nsmall)
    if p.intruder:
        radii = [R_INTRUDER] + radii
        masses = [M_INTRUDER] + masses
    return np.array(radii), np.array(masses), (0 if p.intruder else -1)


def box_side(p: SimulationParameters, radii: np.ndarray) -> float:
    return float(np.sqrt(np.pi * np.sum(radii**2) / p.packing_fraction))


def _hash(d: dict) -> str:
    return hashlib.sha256(json.dumps(d, sort_keys=True, default=str).encode()).hexdigest()[:16]


def neighbour_skin(radii: np.ndarray, L: float) -> float:
    """Neighbourhood half side h for this composition and box (see SKIN_DENSE), at most
    0.45 (L/2 - largest contact distance), so that the minimum image of two neighbourhood
    centres is the image in which their disks can touch."""
    n = radii.size / L**2
    free = max(0.0, 1.0 / math.sqrt(n) - 2.0 * float(np.mean(radii)))
    h = max(SKIN_DENSE, SKIN_FREE * free)
    top = float(np.sum(np.sort(radii)[-2:])) if radii.size >= 2 else 2.0 * float(radii.max())
    return min(h, 0.45 * (0.5 * L - top))


def initial_state(p: SimulationParameters) -> dict[str, np.ndarray]:
    """Random insertion at low density, Maxwellian velocities at T = 1, growth set up (not run)."""
    radii, masses, intr = composition(p)
    n = radii.size
    L = box_side(p, radii)
    host = radii if intr < 0 else radii[1:]
    hmax = host.max() if host.size else radii.max()
    if n > 1 and L <= 2 * (2 * radii.max()):
        raise ValueError(f"particles: {p.particles} disks give a box L = {L:.3g} smaller than twice the largest "
                         "contact distance; use more particles")
    phi0 = min(p.packing_fraction, INSERTION_PACKING)
    s0 = math.sqrt(phi0 / p.packing_fraction)
    skin = neighbour_skin(radii, L)
    ncell, cs = cell_geometry(L, 2 * hmax + 2 * skin)
    maxnb = max_neighbours(float(radii.max()), float(radii.max()), float(radii.min()), skin, s0)
    st = S.allocate(n, ncell, maxnb)
    P, I, par, ipar = st["P"], st["I"], st["par"], st["ipar"]
    st["rng"][:] = seed_state(p.seed)
    pos, ok = random_insertion(radii * s0, L, st["rng"], 100000)
    if not ok:
        raise ValueError("packing_fraction: random insertion failed")
    P[:, S.X] = pos[:, 0]
    P[:, S.Y] = pos[:, 1]
    P[:, S.R] = radii
    P[:, S.M] = masses
    vel = np.empty((n, 2))
    for i in range(n):  # Maxwellian from the numba RNG (deterministic, checkpointable)
        vel[i] = _normals(st["rng"])
    vel /= np.sqrt(masses)[:, None]
    P[:, S.VX] = vel[:, 0]
    P[:, S.VY] = vel[:, 1]
    _rescale(P, intr, 1.0)
    par[S.L_] = L
    par[S.CS] = cs
    par[S.SKIN] = skin
    par[S.EPS] = 1.0
    par[S.KDT] = p.kick_interval
    par[S.SREF] = s0
    par[S.GROW] = p.growth_rate if s0 < 1.0 else 0.0
    par[S.NEXTS] = math.inf
    par[S.SDT] = p.sample_interval
    par[S.MAXOV] = -math.inf
    ipar[S.NCELL] = ncell
    ipar[S.INTR] = intr
    ipar[S.KINTR] = int(math.ceil((R_INTRUDER + hmax + 2 * skin) / cs)) if intr >= 0 else 1
    ipar[S.KHOSTN] = int(math.ceil((2 * hmax + 2 * skin) / cs))
    synchronise(0.0, P, I, st["NB"], st["head"], par, ipar, st["H"], st["HK"])
    return st


def _normals(rng):
    from .driving import normal_pair
    return np.array(normal_pair(rng))


def _rescale(P, intr, T):
    """Remove the total momentum (N > 1) and rescale velocities to kinetic temperature T."""
    n = P.shape[0]
    m = P[:, S.M]
    if n > 1:
        vcm = (m[:, None] * P[:, S.VX:S.VY + 1]).sum(0) / m.sum()
        P[:, S.VX:S.VY + 1] -= vcm
    k = 0.5 * np.sum(m * (P[:, S.VX] ** 2 + P[:, S.VY] ** 2))
    if k > 0:
        P[:, S.VX:S.VY + 1] *= math.sqrt(T * n / k)


def _host_kinetic(P, intr):
    k = 0.5 * P[:, S.M] * (P[:, S.VX] ** 2 + P[:, S.VY] ** 2)
    if intr >= 0:
        k[intr] = 0.0
    return float(k.sum())


def start_dynamics(p: SimulationParameters, st: dict, driving_temperature: float) -> None:
    """After growth: shift time to 0, switch on restitution, TC, driving and the pulling force."""
    P, I, par, ipar = st["P"], st["I"], st["par"], st["ipar"]
    t = par[S.TNOW]
    synchronise(t, P, I, st["NB"], st["head"], par, ipar, st["H"], st["HK"])
    P[:, S.PT] = 0.0
    par[S.SREF], par[S.GROW], par[S.TREF] = 1.0, 0.0, 0.0
    intr = ipar[S.INTR]
    _rescale(P, intr, 1.0)
    par[S.EPS] = p.restitution
    par[S.TC] = p.tc
    par[S.MINB] = p.min_bounce
    ax = np.zeros(P.shape[0])
    if intr >= 0:
        ax[intr] = p.pulling_force / M_INTRUDER
    P[:, S.AX] = ax
    P[:, S.LASTC] = -math.inf
    if p.bare_friction > 0:
        dec, noi, dri = kick_coefficients(P[:, S.M], p.bare_friction, driving_temperature, p.kick_interval, ax)
        P[:, S.KDEC], P[:, S.KNOI], P[:, S.KDRI] = dec, noi, dri
        P[:, S.KNEXT] = np.array([_uniform(st["rng"]) for _ in range(P.shape[0])]) * p.kick_interval
    else:
        P[:, S.KNEXT] = math.inf
    par[S.KHOST] = _host_kinetic(P, intr)
    par[S.KINT] = 0.0
    par[S.TKL] = 0.0
    synchronise(0.0, P, I, st["NB"], st["head"], par, ipar, st["H"], st["HK"])


def _uniform(rng):
    return uniform(rng)


# ---------------------------------------------------------------- the run
class Run:
    """State machine over the stages growth -> equilibration -> measurement -> done."""

    def __init__(self, p: SimulationParameters, driving_temperature: float | None):
        self.p = p
        self.td = driving_temperature
        self.st = initial_state(p)
        par = self.st["par"]
        s0 = par[S.SREF]
        self.t_growth = (1.0 - s0) / p.growth_rate if par[S.GROW] > 0 else 0.0
        self.n_growth = max(1, int(math.ceil(self.t_growth / p.growth_chunk))) if self.t_growth > 0 else 0
        self.n_eq = max(1, int(math.ceil(p.equilibration / 5.0))) if p.equilibration > 0 else 0
        nmin = int(math.ceil(p.duration / (p.sample_interval * (SAMPLE_CAPACITY - 10))))
        self.n_meas = max(nmin, min(100, max(1, int(p.duration / p.block_time))))
        self.stage = 0          # 0 growth, 1 equilibration, 2 measurement, 3 done
        self.chunk = 0
        self.wall = 0.0
        self.wall_meas = 0.0
        self.last_reorder = -1
        self.obs: dict[str, np.ndarray] = {}
        if self.n_growth == 0:
            self._begin_equilibration()

    # -- stage transitions
    def _begin_equilibration(self):
        start_dynamics(self.p, self.st, self.td if self.td is not None else 1.0)
        self.stage, self.chunk = 1, 0
        if self.n_eq == 0:
            self._begin_measurement()

    def _begin_measurement(self):
        p, st = self.p, self.st
        par, ipar = st["par"], st["ipar"]
        t0 = par[S.TNOW]
        par[S.NEXTS] = t0
        self.t_meas0 = t0
        nl = max(1, int(round((p.max_lag if p.max_lag else min(p.duration / 5, 1000.0)) / p.sample_interval)))
        lags = log_lags(nl)
        qv = q_vectors()
        pos, vel = positions_at(t0, st["P"], st["I"], par[S.L_], True)
        m = st["P"][:, S.M]
        self.obs = {
            "t_meas0": np.array(t0),
            "lags": lags,
            "qv": qv,
            "hist": np.zeros((nl + 1, 2)),
            "cre": np.zeros((lags.size, qv.shape[0])),
            "cim": np.zeros((lags.size, qv.shape[0])),
            "ccount": np.zeros(lags.size),
            "msd": np.zeros((lags.size, 3)),
            "nsamples": np.array(0, dtype=np.int64),
            "first": np.full(NSCOL, np.nan),
            "last": np.full(NSCOL, np.nan),
            "block_start": np.full(NSCOL, np.nan),
            "blocks": np.zeros((0, 6)),
            "vsums": np.zeros(5),
            "par0": par.copy(),
            "ipar0": ipar.copy(),
            "momentum0": (m[:, None] * vel).sum(0),
            "energy0": np.array(0.5 * np.sum(m[:, None] * vel**2)),
            "psi6": np.zeros((0, 2)),
            "overlap_scan": np.array(-math.inf),
        }
        self.stage, self.chunk = 2, 0

    # -- one chunk
    def step(self) -> None:
        p, st = self.p, self.st
        P, I, head, par, ipar, rng = st["P"], st["I"], st["head"], st["par"], st["ipar"], st["rng"]
        H, HK = st["H"], st["HK"]
        t0w = time.perf_counter()
        buf = np.zeros((SAMPLE_CAPACITY, NSCOL))
        if self.stage == 0:
            k = self.chunk + 1
            t_stop = self.t_growth * k / self.n_growth
            self._advance(t_stop, buf)
            if k == self.n_growth:
                self.wall += time.perf_counter() - t0w
                self._begin_equilibration()
                return
            synchronise(t_stop, P, I, st["NB"], head, par, ipar, H, HK)
            _rescale(P, ipar[S.INTR], 1.0)
            synchronise(t_stop, P, I, st["NB"], head, par, ipar, H, HK)
            self.chunk = k
        elif self.stage == 1:
            k = self.chunk + 1
            self._maybe_reorder()
            self._advance(p.equilibration * k / self.n_eq, buf)
            self.chunk = k
            if k == self.n_eq:
                self._begin_measurement()
        elif self.stage == 2:
            k = self.chunk + 1
            t_stop = self.t_meas0 + p.duration * k / self.n_meas
            tw = time.perf_counter()
            self._maybe_reorder()
            self._advance(t_stop, buf, measure=True)
            self.wall_meas += time.perf_counter() - tw
            ov = worst_overlap(t_stop, P, I, head, par, ipar)
            self.obs["overlap_scan"] = np.array(max(float(self.obs["overlap_scan"]), ov))
            pos, _ = positions_at(t_stop, P, I, par[S.L_], False)
            if P.shape[0] - (1 if ipar[S.INTR] >= 0 else 0) >= 2:
                g, loc = hexatic_order(pos, P[:, S.R], par[S.L_], ipar[S.INTR], 1.4)
                self.obs["psi6"] = np.vstack([self.obs["psi6"], [[g, loc]]])
            self.chunk = k
            if k == self.n_meas:
                self.stage = 3
        self.wall += time.perf_counter() - t0w

    def _maybe_reorder(self):
        """Renumber particles cell by cell (memory locality) once REORDER_EVENTS N events have passed since the last time."""
        st = self.st
        ne = int(st["ipar"][S.NEVENT])
        if self.last_reorder < 0 or ne - self.last_reorder >= REORDER_EVENTS * st["P"].shape[0]:
            reorder(st["par"][S.TNOW], st["P"], st["I"], st["NB"], st["head"], st["par"], st["ipar"], st["H"], st["HK"])
            self.last_reorder = ne

    def _advance(self, t_stop, buf, measure=False):
        st = self.st
        while True:
            t_before = float(st["par"][S.TNOW])
            code = advance(t_stop, MAX_EVENTS_PER_CALL, st["P"], st["I"], st["NB"], st["head"], st["par"], st["ipar"],
                           st["rng"], buf, st["H"], st["HK"])
            if code != 0 and float(st["par"][S.TNOW]) <= t_before:
                raise SimulationStuckError(
                    f"simulated time stuck at t = {t_before!r} after {MAX_EVENTS_PER_CALL} events "
                    f"(restitution = {self.p.restitution}, pulling_force = {self.p.pulling_force}, "
                    f"seed = {self.p.seed}): a zero-time collision cascade")
            ns = int(st["ipar"][S.NSAMP])
            if measure and ns:
                self._consume(buf, ns)
            if code == 0:
                return

    def _consume(self, buf, ns):
        o = self.obs
        s0 = int(o["nsamples"])
        accumulate(buf, ns, s0, o["hist"], o["lags"], self.p.origin_stride, o["qv"], o["cre"], o["cim"],
                   o["ccount"], o["msd"])
        if s0 == 0:
            o["first"] = buf[0].copy()
            o["block_start"] = buf[0].copy()
        o["last"] = buf[ns - 1].copy()
        bs = max(1, int(round(self.p.block_time / self.p.sample_interval)))
        idx = np.nonzero(((s0 + np.arange(ns)) % bs) == 0)[0]
        rows = []
        for k in idx:
            if s0 + k == 0:
                continue
            a, b = o["block_start"], buf[k]
            dt = b[S_T] - a[S_T]
            rows.append([(b[S_X] - a[S_X]) / dt, (b[S_Y] - a[S_Y]) / dt, (b[S_KINT] - a[S_KINT]) / dt,
                         (b[S_NCOLL] - a[S_NCOLL]) / dt, b[S_KHOST], b[S_NCOLL] - o["first"][S_NCOLL]])
            o["block_start"] = buf[k].copy()
        if rows:
            o["blocks"] = np.vstack([o["blocks"], rows])
        o["nsamples"] = np.array(s0 + ns, dtype=np.int64)
        vx, vy = buf[:ns, S_VX], buf[:ns, S_VY]
        o["vsums"] = o["vsums"] + np.array([vx.sum(), (vx * vx).sum(), vy.sum(), (vy * vy).sum(), ns])

    # -- checkpoint
    def state_arrays(self) -> dict[str, np.ndarray]:
        d = {f"st_{k}": v for k, v in self.st.items()}
        d.update({f"obs_{k}": v for k, v in self.obs.items()})
        d["run_stage"] = np.array(self.stage)
        d["run_chunk"] = np.array(self.chunk)
        d["run_wall"] = np.array(self.wall)
        d["run_wall_meas"] = np.array(self.wall_meas)
        d["run_last_reorder"] = np.array(self.last_reorder)
        d["run_meas0"] = np.array(getattr(self, "t_meas0", np.nan))
        return d

    def load(self, d) -> None:
        for k in list(self.st):
            self.st[k] = np.array(d[f"st_{k}"])
        self.obs = {k[4:]: np.array(d[k]) for k in d.files if k.startswith("obs_")}
        self.stage = int(d["run_stage"])
        self.chunk = int(d["run_chunk"])
        self.wall = float(d["run_wall"])
        self.wall_meas = float(d["run_wall_meas"])
        self.last_reorder = int(d["run_last_reorder"])
        self.t_meas0 = float(d["run_meas0"])

    def total_chunks(self):
        return self.n_growth + self.n_eq + self.n_meas

    def chunks_done(self):
        return [0, self.n_growth, self.n_growth + self.n_eq, self.total_chunks()][self.stage] + (
            self.chunk if self.stage < 3 else 0)

    # -- results
    def results(self) -> tuple[dict[str, Any], dict[str, np.ndarray]]:
        p, st, o = self.p, self.st, self.obs
        P, I, par, ipar = st["P"], st["I"], st["par"], st["ipar"]
        intr = int(ipar[S.INTR])
        n = P.shape[0]
        nhost = n - (1 if intr >= 0 else 0)
        first, last = o["first"], o["last"]
        tau = last[S_T] - first[S_T]
        temp = (last[S_KINT] - first[S_KINT]) / (tau * nhost) if nhost else math.nan
        par0, ipar0 = o["par0"], o["ipar0"]
        ncoll = int(ipar[S.NCOLL] - ipar0[S.NCOLL])
        t_end = self.t_meas0 + p.duration
        virial = par[S.VIRIAL] - par0[S.VIRIAL]
        z = 1.0 + virial / (2.0 * p.duration * n * temp) if nhost else math.nan
        rate = 2.0 * ncoll / (n * p.duration)
        blocks = o["blocks"]
        if intr >= 0:
            v = (last[S_X] - first[S_X]) / tau
            _, verr = batch_means(blocks[:, 0])
            vy = (last[S_Y] - first[S_Y]) / tau
        else:
            v = verr = vy = math.nan
        if intr >= 0 and p.pulling_force != 0 and v * p.pulling_force > 0:  # F and <v> along the same way
            fr = p.pulling_force / v
            frerr = p.pulling_force * verr / v**2
        else:
            fr = frerr = math.nan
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
            "driving_temperature": self.td,
            "simulated_time": float(p.duration),
            "equilibration_time": float(p.equilibration),
            "growth_time": float(self.t_growth),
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
            "temperature_error": batch_means(blocks[:, 2] / max(nhost, 1))[1] if nhost and blocks.size else math.nan,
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
            "wall_seconds": self.wall,
            **summary_intr,
        }
        summary["measurement_wall_seconds"] = self.wall_meas
        summary["collisions_per_second"] = ncoll / self.wall_meas if self.wall_meas > 0 else math.nan
        summary["events_per_second"] = summary["events"] / self.wall_meas if self.wall_meas > 0 else math.nan
        arrays = {
            "lag_times": o["lags"] * p.sample_interval,
            "q_vectors": o["qv"],
            "phi_s": phis,
            "msd_mean_dx": msd[:, 0],
            "msd_dx2": msd[:, 1],
            "msd_dy2": msd[:, 2],
            "block_times": self.t_meas0 + p.block_time * np.arange(1, blocks.shape[0] + 1),
            "block_intruder_vx": blocks[:, 0],
            "block_intruder_vy": blocks[:, 1],
            "block_host_temperature": blocks[:, 2] / max(nhost, 1),
            "block_collision_rate": blocks[:, 3],
            "block_host_temperature_instant": blocks[:, 4] / max(nhost, 1),
            "block_collisions": blocks[:, 5],
            "psi6_samples": psi6,
            "final_positions": pos,
            "final_velocities": vel,
            "radii": P[:, S.R],
        }
        return summary, arrays


def resolve_driving_temperature(p: SimulationParameters) -> float | None:
    if p.bare_friction == 0.0:
        return None
    if p.driving_temperature == "auto":
        from .driving import calibrated_driving_temperature
        return calibrated_driving_temperature(p)
    return float(p.driving_temperature)


@dataclass
class SimulationResult:
    summary: dict[str, Any]
    arrays: dict[str, np.ndarray]


def simulate(params: SimulationParameters | None = None, out: str | os.PathLike | None = None,
             checkpoint_seconds: float = 60.0, show_progress: bool = True, **kwargs) -> SimulationResult:
    """Run one simulation; with ``out``, write OUT.npz + OUT.json atomically (checkpoint OUT.checkpoint.npz).

    A checkpoint left by an interrupted run with the same parameters is resumed; the output is then
    bit-identical to an uninterrupted run (wall times aside).
    """
    p = params if params is not None else SimulationParameters(**kwargs)
    if params is not None and kwargs:
        p = dataclasses.replace(p, **kwargs)
    p.validate()
    td = resolve_driving_temperature(p)
    run = Run(p, td)
    key = _hash({"params": p.to_dict(), "td": td, "format": CHECKPOINT_FORMAT})
    ck = Path(str(out) + ".checkpoint.npz") if out is not None else None
    if ck is not None and ck.exists():
        with np.load(ck) as d:
            if str(d["key"]) == key:
                run.load(d)
    checkpoint_seconds = float(os.environ.get("MICRORHEOLOGY_CHECKPOINT_SECONDS", checkpoint_seconds))
    last_ck = time.perf_counter()
    bar = progress(total=run.total_chunks(), initial=run.chunks_done(), desc="simulate", unit="chunk",
                   **({} if show_progress else {"disable": True}))
    while run.stage < 3:
        run.step()
        bar.update(1)
        if ck is not None and (time.perf_counter() - last_ck >= checkpoint_seconds or checkpoint_seconds <= 0):
            atomic_save_npz(ck, key=np.array(key), **run.state_arrays())
            checkpoint_seconds = float(os.environ.get("MICRORHEOLOGY_CHECKPOINT_SECONDS", checkpoint_seconds))
    last_ck = time.perf_counter()
    bar.close()
    summary, arrays = run.results()
    summary["provenance"] = provenance(p.to_dict(), seed=p.seed, driving_temperature=td,
                                       wall_seconds=summary["wall_seconds"], events=summary["events_total"],
                                       collisions=summary["collisions_total"],
                                       tc_collisions=summary["tc_collisions"], max_overlap=summary["max_overlap"])
    if out is not None:
        out = Path(out)
        atomic_save_npz(out.with_name(out.name + ".npz"), **arrays)
        atomic_write_json(out.with_name(out.name + ".json"), summary)
        if ck is not None and ck.exists():
            ck.unlink()
    return SimulationResult(summary, arrays)
