"""A run of the event-driven simulator: set-up, the stage machine, checkpoints and ``simulate``.

Model (paper Eq. 1, Sec. II B): 2D periodic square box; host = the paper's bidisperse smooth hard
disks (``system``; fraction ``small_fraction`` small); optional intruder, pulled along x by ``pulling_force`` (negative: along -x), or along a tilted
direction (``pull_slope``); normal restitution ``restitution`` with
the TC model; bare friction ``bare_friction`` and random driving at ``driving_temperature``
on every particle (exact OU kicks every ``kick_interval``, see ``forcing``). Units: R_s = m_s = 1,
time such that the host temperature is T = 1 at F_ex = 0 (``driving_temperature="auto"``).

Stages: random insertion at phi = 0.35, Lubachevsky-Stillinger growth to the target phi
(elastic, velocities rescaled to T = 1 every ``growth_chunk``), Maxwellian T = 1, then
``equilibration`` with the full dynamics (driving, force), then ``duration`` of measurement.
The run is cut into fixed chunks; a checkpoint (all state arrays + RNG + accumulators) can be
written at any chunk end, and resuming from it gives bit-identical output.
"""
from __future__ import annotations

import dataclasses
import errno
import functools
import hashlib
import io
import json
import math
import os
import sys
import time
import zipfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

import numpy as np

from microrheology.provenance import (atomic_save_npz, atomic_write_group, atomic_write_json, check_space,
                                     check_writable, progress, provenance, to_json)
from microrheology.system import M_BIG, R_BIG, R_INTRUDER, R_SMALL, box_side, composition

from . import calibration, cost, golden, layout as S, limits, measurements
from .cells import cell_geometry
from .events import advance_state, positions_at, reorder_state, synchronise_state
from .forcing import intruder_acceleration, kick_coefficients
from .layout import NSCOL
from .neighbours import max_neighbours
from .packing import INSERTION_PACKING, random_insertion
from .parameters import SimulationParameters
from .results import reduce
from .rng import normal_rows, seed_state, uniform
from .version import SIMULATOR_VERSION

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
#: engine with another layout is not resumed but started afresh (2: neighbour lists ``NB``;
#: 3: collision-partner sums in ``par``; 4: fresh-partner sums and the LASTI stamps; 5: AY in
#: place of the kick drift column, which moved to par)
CHECKPOINT_FORMAT = 5


class SimulationStuckError(ArithmeticError):
    """The event loop processed MAX_EVENTS_PER_CALL events without simulated time advancing.

    Seen (before the resting-contact floor ``min_bounce`` existed) at eps = 0.1, phi = 0.8 with a
    pulled intruder: the accelerated intruder and a host disk at a grazing contact that the force
    drives into overlap, normal relative velocity ~1e-16, re-predicted to collide after zero time,
    forever (the TC model cannot help: an elastic collision reverses a ~1e-16 velocity). With
    ``min_bounce > 0`` this is not expected; the check stays as a guard against hangs.
    """



def _hash(d: dict) -> str:
    return hashlib.sha256(json.dumps(d, sort_keys=True, default=str).encode()).hexdigest()[:16]


def neighbour_skin(radii: np.ndarray, L: float) -> float:
    """Neighbourhood half side h for this composition and box (see SKIN_DENSE), at most
    0.45 (L/2 - largest contact distance), so that the minimum image of two neighbourhood
    centres is the image in which their disks can touch."""
    top = float(np.sum(np.sort(radii)[-2:])) if radii.size >= 2 else 2.0 * float(radii.max())
    return min(_free_skin(radii.size, float(np.mean(radii)), L), 0.45 * (0.5 * L - top))


def _free_skin(count: int, mean_radius: float, L: float) -> float:
    free = max(0.0, 1.0 / math.sqrt(count / L**2) - 2.0 * mean_radius)
    return max(SKIN_DENSE, SKIN_FREE * free)


def memory_estimate(p: SimulationParameters) -> int:
    """Bytes a run of ``p`` needs at its peak, computed from the particle counts alone (nothing of
    size N is allocated): the arrays of ``layout.allocate`` sized as ``initial_state`` sizes them
    (P and I rows of 128 bytes, neighbour lists of ``max_neighbours`` int32, heap). An upper bound:
    at phi = 0.8 it is 740 bytes per particle, and a run of N = 2e5 (with checkpoints) peaked at
    550 bytes per particle above the interpreter's own memory (the neighbour lists are never full)."""
    n = int(p.particles)
    nhost = n - (1 if p.intruder else 0)
    nsmall = int(round(p.small_fraction * nhost))
    counts = {R_SMALL: nsmall, R_BIG: nhost - nsmall, R_INTRUDER: 1 if p.intruder else 0}
    present = [r for r, c in counts.items() if c > 0]
    sum_r2 = sum(c * r * r for r, c in counts.items())
    L = math.sqrt(math.pi * sum_r2 / p.packing_fraction)
    skin = _free_skin(n, sum(c * r for r, c in counts.items()) / n, L)  # no cap: an upper bound
    s0 = math.sqrt(min(p.packing_fraction, INSERTION_PACKING) / p.packing_fraction)
    hmax = max([r for r in present if r != R_INTRUDER] or present)
    ncell, _ = cell_geometry(L, 2 * hmax + 2 * skin)
    maxnb = max(1, min(max_neighbours(max(present), max(present), min(present), skin, s0), n - 1))
    state = n * (S.NP * 8 + S.NI * 8 + 4 * maxnb + 2 * 8 + 8) + ncell * ncell * 8
    return int(state)


def check_memory(p: SimulationParameters) -> None:
    """Refuse a run that cannot fit into this machine's available memory (instead of an
    allocation traceback, perhaps after a calibration)."""
    import psutil

    need, have = memory_estimate(p), psutil.virtual_memory().available
    if need > have:
        fit = int(p.particles * have / need)
        raise ValueError(f"particles: {p.particles} disks need about {need / 2**30:.3g} GiB, more than the "
                         f"{have / 2**30:.3g} GiB available on this machine; use at most about {fit}")


def check_out(out: str | os.PathLike | None) -> Path | None:
    """``out``, checked before a run: a non-empty stem (OUT.npz, OUT.json and OUT.checkpoint.npz
    are written beside it), in an existing writable folder, neither it nor any of those files an
    existing directory or non-regular file (``--out /dev/null`` wrote /dev/null.npz)."""
    if out is None:
        return None
    stem = check_writable(out, "out")
    for suffix in (".npz", ".json", ".checkpoint.npz"):
        check_writable(stem.with_name(stem.name + suffix), "out")
    return stem


def initial_state(p: SimulationParameters, report: "SetupProgress | None" = None) -> dict[str, np.ndarray]:
    """Random insertion at low density, Maxwellian velocities at T = 1, growth set up (not run);
    ``report`` (a loud run's) prints progress lines through the insertion."""
    radii, masses, intr = composition(p)
    n = radii.size
    L = box_side(p, radii)
    host = radii if intr < 0 else radii[1:]
    hmax = host.max() if host.size else radii.max()
    if L <= 2 * (2 * radii.max()):  # also a lone intruder (parameters.min_particles)
        raise ValueError(f"particles: {p.particles} disks give a box L = {L:.3g} smaller than twice the largest "
                         "contact distance; use more particles")
    phi0 = min(p.packing_fraction, INSERTION_PACKING)
    s0 = math.sqrt(phi0 / p.packing_fraction)
    skin = neighbour_skin(radii, L)
    ncell, cs = cell_geometry(L, 2 * hmax + 2 * skin)
    maxnb = max_neighbours(float(radii.max()), float(radii.max()), float(radii.min()), skin, s0)
    st = S.allocate(n, ncell, maxnb)
    P, par, ipar = st["P"], st["par"], st["ipar"]
    st["rng"][:] = seed_state(p.seed)
    pos, ok = random_insertion(radii * s0, L, st["rng"], 100000, report=report)
    if not ok:
        raise ValueError("packing_fraction: random insertion failed")
    P[:, S.X] = pos[:, 0]
    P[:, S.Y] = pos[:, 1]
    P[:, S.R] = radii
    P[:, S.M] = masses
    vel = normal_rows(st["rng"], n)  # Maxwellian from the numba RNG (deterministic, checkpointable)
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
    if report is not None:
        report.note(f"simulate: {n} disks placed in {cost.text(report.elapsed())}; building the neighbour lists "
                    "and the event queue")
    synchronise_state(st, 0.0)
    return st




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
    synchronise_state(st, t)
    P[:, S.PT] = 0.0
    par[S.SREF], par[S.GROW], par[S.TREF] = 1.0, 0.0, 0.0
    intr = ipar[S.INTR]
    _rescale(P, intr, 1.0)
    par[S.EPS] = p.restitution
    par[S.TC] = p.tc
    par[S.MINB] = p.min_bounce
    ax, ay = intruder_acceleration(P.shape[0], intr, p.pulling_force, p.pull_slope)
    P[:, S.AX] = ax
    P[:, S.AY] = ay
    P[:, S.LASTC] = -math.inf
    I[:, S.LASTI] = 0
    par[S.FRESH_DT] = fresh_time(p.bare_friction)
    if p.bare_friction > 0:
        dec, noi, drx = kick_coefficients(P[:, S.M], p.bare_friction, driving_temperature, p.kick_interval, ax)
        dry = kick_coefficients(P[:, S.M], p.bare_friction, driving_temperature, p.kick_interval, ay)[2]
        P[:, S.KDEC], P[:, S.KNOI] = dec, noi
        if intr >= 0:  # only the intruder's drift is non-zero
            par[S.KDRIX], par[S.KDRIY] = drx[intr], dry[intr]
        P[:, S.KNEXT] = np.array([uniform(st["rng"]) for _ in range(P.shape[0])]) * p.kick_interval
    else:
        P[:, S.KNEXT] = math.inf
    par[S.KHOST] = _host_kinetic(P, intr)
    par[S.KINT] = 0.0
    par[S.TKL] = 0.0
    synchronise_state(st, 0.0)




#: a collision partner is "fresh" if the intruder has not hit it within the last
#: FRESH_RELAXATIONS velocity relaxation times m_b / zeta0 of the heavier host disk: by then the
#: bare friction has taken all but e^-16 ~ 1e-7 of the kinetic energy it gave it (free flight)
FRESH_RELAXATIONS = 8.0


def fresh_time(bare_friction: float) -> float:
    """FRESH_DT: the time after which a disk the intruder hit counts as fresh again (inf without
    bare friction: then a disk is fresh only at its first hit)."""
    return FRESH_RELAXATIONS * M_BIG / bare_friction if bare_friction > 0 else math.inf


# ---------------------------------------------------------------- the run
class Run:
    """State machine over the stages growth -> equilibration -> measurement -> done."""

    def __init__(self, p: SimulationParameters, driving_temperature: float | None,
                 report: "SetupProgress | None" = None):
        self.p = p
        self.td = driving_temperature
        self.st = initial_state(p, report)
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
        self.measurements = measurements.active(p)
        self.obs: dict[str, np.ndarray] = {}
        #: called (with the fraction of the interval done) between two compiled calls of a chunk
        self.tick: Callable[[float], None] | None = None
        if self.n_growth == 0:
            self._begin_equilibration()

    # -- stage transitions
    def _begin_equilibration(self):
        start_dynamics(self.p, self.st, self.td if self.td is not None else 1.0)
        self.stage, self.chunk = 1, 0
        if self.n_eq == 0:
            self._begin_measurement()

    def _begin_measurement(self):
        st = self.st
        par, ipar = st["par"], st["ipar"]
        t0 = par[S.TNOW]
        par[S.NEXTS] = t0
        self.t_meas0 = t0
        pos, vel = positions_at(t0, st["P"], st["I"], par[S.L_], True)
        m = st["P"][:, S.M]
        self.obs = {"t_meas0": np.array(t0), "nsamples": np.array(0, dtype=np.int64), "par0": par.copy(),
                    "ipar0": ipar.copy(), "momentum0": (m[:, None] * vel).sum(0),
                    "energy0": np.array(0.5 * np.sum(m[:, None] * vel**2))}
        for meas in self.measurements:
            self.obs.update(meas.begin(self, t0, pos, vel))
        self.stage, self.chunk = 2, 0

    # -- one chunk
    def step(self) -> None:
        p, st = self.p, self.st
        P, I, par, ipar = st["P"], st["I"], st["par"], st["ipar"]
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
            synchronise_state(st, t_stop)
            _rescale(P, ipar[S.INTR], 1.0)
            synchronise_state(st, t_stop)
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
            t_prev = self.t_meas0 + p.duration * (k - 1) / self.n_meas
            for t_probe, meas in self._probes(t_prev, t_stop):
                self._advance(t_probe, buf, measure=True)
                pos, vel = positions_at(t_probe, P, I, par[S.L_], False)
                meas.probe(self, t_probe, pos, vel)
            self._advance(t_stop, buf, measure=True)
            self.wall_meas += time.perf_counter() - tw
            pos, vel = positions_at(t_stop, P, I, par[S.L_], False)
            for meas in self.measurements:
                meas.chunk_end(self, t_stop, pos, vel)
            self.chunk = k
            if k == self.n_meas:
                self.stage = 3
        self.wall += time.perf_counter() - t0w

    def _probes(self, t_prev: float, t_stop: float) -> list[tuple[float, object]]:
        """(time, measurement) of every probe in (t_prev, t_stop], in time order: t_meas0 + j interval."""
        out = []
        for meas in self.measurements:
            iv = meas.interval(self.p)
            if iv:
                j0 = int(math.floor((t_prev - self.t_meas0) / iv)) + 1
                j1 = int(math.floor((t_stop - self.t_meas0) / iv + 1e-9))
                out += [(self.t_meas0 + j * iv, meas) for j in range(j0, j1 + 1) if self.t_meas0 + j * iv <= t_stop]
        return sorted(out, key=lambda x: x[0])

    def _maybe_reorder(self):
        """Renumber particles cell by cell (memory locality) once REORDER_EVENTS N events have passed since the last time."""
        st = self.st
        ne = int(st["ipar"][S.NEVENT])
        if self.last_reorder < 0 or ne - self.last_reorder >= REORDER_EVENTS * st["P"].shape[0]:
            reorder_state(st)
            self.last_reorder = ne

    def _advance(self, t_stop, buf, measure=False):
        st = self.st
        t_entry = float(st["par"][S.TNOW])
        while True:
            t_before = float(st["par"][S.TNOW])
            code = advance_state(st, t_stop, MAX_EVENTS_PER_CALL, buf)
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
            if self.tick is not None:  # a long chunk (N = 1e7: minutes) reports inside it too
                self.tick((float(st["par"][S.TNOW]) - t_entry) / max(t_stop - t_entry, 1e-300))

    def _consume(self, buf, ns):
        for meas in self.measurements:
            meas.samples(self, buf, ns)
        self.obs["nsamples"] = np.array(int(self.obs["nsamples"]) + ns, dtype=np.int64)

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
        self.obs = {k[4:]: np.array(d[k]) for k in d if k.startswith("obs_")}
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
        """(summary, arrays) of a finished run (``results.reduce``)."""
        return reduce(self)


def resolve_driving_temperature(p: SimulationParameters, calibrate_into=None) -> float | None:
    """T_dr of the run: the number given, or ("auto") the host's calibration (``calibration``;
    a missing one is measured into ``calibrate_into``, default the user's calibration folder)."""
    if p.bare_friction == 0.0:
        return None
    if p.driving_temperature == "auto":
        return calibration.calibrated_driving_temperature(p, _host_summary, folder=calibrate_into)
    return float(p.driving_temperature)


@dataclass
class SimulationResult:
    summary: dict[str, Any]
    arrays: dict[str, np.ndarray]


#: a run expected to take longer than this (CPU seconds) says so before it starts, and prints a
#: progress line every PROGRESS_SECONDS to stderr (stage, chunk, ETA), also while the packing grows
LOUD_SECONDS = 60.0
PROGRESS_SECONDS = 30.0
#: seconds between checkpoints when neither the argument nor $MICRORHEOLOGY_CHECKPOINT_SECONDS says
CHECKPOINT_SECONDS = 60.0


def simulate(params: SimulationParameters | None = None, out: str | os.PathLike | None = None,
             checkpoint_seconds: float | None = None, show_progress: bool = True, restart: bool = False,
             calibrate_into: str | os.PathLike | None = None, **kwargs) -> SimulationResult:
    """Run one simulation; with ``out``, write OUT.npz + OUT.json (checkpoint OUT.checkpoint.npz).

    A checkpoint left by an interrupted run with the same parameters is resumed; the output is then
    bit-identical to an uninterrupted run (wall times aside). ``restart=True`` discards it (an
    unreadable checkpoint is an error naming the file, not silently replaced). The parameters,
    ``out``, the memory and the disk space the run needs are checked before anything is computed.
    ``checkpoint_seconds``: between checkpoints (default $MICRORHEOLOGY_CHECKPOINT_SECONDS, else
    60; 0: after every chunk). OUT.npz and OUT.json appear together or not at all; a checkpoint
    that a full disk refuses keeps the previous one and the run goes on. With ``show_progress``,
    a run expected to take over a minute prints its cost estimate and progress lines to stderr.
    ``calibrate_into``: where a missing calibration of an "auto" run is written (the campaign's
    data/calibration/; default the user's calibration folder, ``calibration``).
    """
    p = params if params is not None else SimulationParameters(**kwargs)
    if params is not None and kwargs:
        p = dataclasses.replace(p, **kwargs)
    p.validate()
    check_memory(p)
    out = check_out(out)
    every = checkpoint_period(checkpoint_seconds)
    if out is not None:
        check_space(out.parent, cost.disk_bytes(p, memory_estimate(p)), "out")
    ck = Path(str(out) + ".checkpoint.npz") if out is not None else None
    saved = _read_checkpoint(ck, restart)
    loud = show_progress and _announce(p)
    td = resolve_driving_temperature(p, calibrate_into)
    if loud:
        _note(f"simulate: placing {p.particles} disks (random insertion at phi {min(p.packing_fraction, INSERTION_PACKING):g})")
    run = Run(p, td, SetupProgress() if loud else None)
    key = _hash({"params": p.to_dict(), "td": td, "format": CHECKPOINT_FORMAT})
    if saved is not None and str(saved["key"]) == key:
        run.load(saved)
    _run_chunks(run, ck, key, every, show_progress, loud)
    summary, arrays = run.results()
    summary["provenance"] = provenance(p.to_dict(), seed=p.seed, driving_temperature=td,
                                       wall_seconds=summary["wall_seconds"], events=summary["events_total"],
                                       collisions=summary["collisions_total"],
                                       tc_collisions=summary["tc_collisions"], max_overlap=summary["max_overlap"],
                                       simulator_version=SIMULATOR_VERSION, engine_fingerprint=engine_fingerprint())
    if out is not None:
        write_outputs(out, summary, arrays)
        if ck is not None and ck.exists():
            ck.unlink()
    return SimulationResult(summary, arrays)


def checkpoint_period(seconds: float | None) -> float:
    """Seconds between checkpoints: ``seconds``, else $MICRORHEOLOGY_CHECKPOINT_SECONDS, else
    CHECKPOINT_SECONDS; a finite number >= 0 or a ValueError naming checkpoint_seconds."""
    if seconds is None:
        seconds = os.environ.get("MICRORHEOLOGY_CHECKPOINT_SECONDS", CHECKPOINT_SECONDS)
    try:
        value = float(seconds)
    except (TypeError, ValueError):
        raise ValueError(f"checkpoint_seconds must be a number of seconds >= 0, got {seconds!r}") from None
    if not math.isfinite(value) or value < 0:
        raise ValueError(f"checkpoint_seconds must be a finite number of seconds >= 0, got {seconds!r}")
    return value


def _note(line: str) -> None:
    print(line, file=sys.stderr, flush=True)


class SetupProgress:
    """The progress lines of a loud run's set-up (``initial_state``), every PROGRESS_SECONDS, in the
    format of the run's own (``_run_chunks``): called with (disks placed, disks) by the insertion."""

    def __init__(self) -> None:
        self.t0 = self.last = time.perf_counter()

    def elapsed(self) -> float:
        return time.perf_counter() - self.t0

    def __call__(self, done: int, total: int) -> None:
        now = time.perf_counter()
        if now - self.last >= PROGRESS_SECONDS:
            eta = (now - self.t0) * (total - done) / max(done, 1)
            _note(f"simulate: placing disks, {done}/{total}, {cost.text(now - self.t0)} so far, ETA {cost.text(eta)}")
            self.last = now

    def note(self, line: str) -> None:
        _note(line)


def _announce(p: SimulationParameters) -> bool:
    """Print the cost estimate of a run expected to take over LOUD_SECONDS; True if it did."""
    estimate, basis = cost.seconds(p)
    if estimate < LOUD_SECONDS:
        return False
    _note(f"simulate: {p.particles} disks for {limits.growth_time(p):.3g} (growth) + {p.equilibration:g} + "
          f"{p.duration:g} time units: about {cost.text(estimate)} of CPU ({basis}); progress every "
          f"{PROGRESS_SECONDS:g} s")
    return True


def _run_chunks(run: "Run", ck: Path | None, key: str, every: float, show_progress: bool, loud: bool) -> None:
    """Step ``run`` to its end, checkpointing to ``ck`` every ``every`` seconds (0: every chunk)."""
    last_ck = t0 = time.perf_counter()
    first = run.chunks_done()
    last_note = [t0]

    def note(within: float = 0.0) -> None:
        """A progress line if PROGRESS_SECONDS have passed; ``within``: the fraction of the chunk done."""
        now = time.perf_counter()
        if loud and now - last_note[0] >= PROGRESS_SECONDS:
            done = run.chunks_done() + min(max(within, 0.0), 0.99) if within else run.chunks_done()
            eta = (now - t0) * (run.total_chunks() - done) / max(done - first, 0.01 if within else 1)
            _note(f"simulate: {('growth', 'equilibration', 'measurement', 'done')[run.stage]}, chunk "
                  f"{f'{done:.2f}' if within else done}/{run.total_chunks()}, {cost.text(now - t0)} so far, "
                  f"ETA {cost.text(eta)}")
            last_note[0] = now

    run.tick = note
    bar = progress(total=run.total_chunks(), initial=first, desc="simulate", unit="chunk",
                   **({} if show_progress else {"disable": True}))
    while run.stage < 3:
        run.step()
        bar.update(1)
        now = time.perf_counter()
        if ck is not None and (now - last_ck >= every or every <= 0):
            _checkpoint(ck, key, run)
            last_ck = now
        note()
    bar.close()


def _checkpoint(ck: Path, key: str, run: "Run") -> None:
    """Write the checkpoint; if the disk is full, keep the previous one, say so and go on."""
    try:
        atomic_save_npz(ck, key=np.array(key), **run.state_arrays())
    except OSError as exc:
        if exc.errno not in (errno.ENOSPC, errno.EDQUOT):
            raise
        _note(f"simulate: checkpoint not written ({exc.strerror}); the previous one is kept, the run goes on")


def write_outputs(out: Path, summary: dict, arrays: dict) -> list[Path]:
    """OUT.npz and OUT.json, together or not at all (``atomic_write_group``; the JSON, which says
    the run is complete, renamed last)."""
    buf = io.BytesIO()
    np.savez_compressed(buf, **arrays)
    return atomic_write_group({out.with_name(out.name + ".npz"): buf.getvalue(),
                               out.with_name(out.name + ".json"): (to_json(summary) + "\n").encode()})


def _read_checkpoint(ck: Path | None, restart: bool) -> dict[str, np.ndarray] | None:
    """The arrays of checkpoint ``ck`` (None if there is none, or ``restart``: then it is deleted),
    read in full before the run starts, so that a truncated file is one line naming it, not a
    BadZipFile / EOFError traceback at every rerun."""
    if ck is None or not ck.exists():
        return None
    if restart:
        ck.unlink()
        return None
    try:
        with np.load(ck) as d:
            saved = {k: np.array(d[k]) for k in d.files}
        saved["key"]  # a checkpoint without its key is unreadable too (KeyError)
    except (OSError, ValueError, KeyError, EOFError, zipfile.BadZipFile) as exc:
        raise ValueError(f"checkpoint {ck} is unreadable ({type(exc).__name__}); delete it, or rerun with "
                         "--restart (simulate(..., restart=True)) to start afresh") from None
    return saved


def _host_summary(q: SimulationParameters) -> dict[str, Any]:
    """Summary of a quiet run: what the calibration measures its host temperatures with."""
    return simulate(q, show_progress=False).summary


# ---------------------------------------------------------------- the engine fingerprint (``golden``)
def run_to_end(p: SimulationParameters, resume_after: int | None = None) -> tuple[dict, dict]:
    """(summary, arrays) of ``p`` run in memory, without provenance or files; with ``resume_after``,
    checkpointed after that many chunks (through an in-memory .npz, as ``simulate`` writes it) and
    resumed in a new ``Run``."""
    p.validate()
    td = resolve_driving_temperature(p)
    run = Run(p, td)
    while run.stage < 3:
        if resume_after is not None and run.chunks_done() == resume_after:
            buf = io.BytesIO()
            np.savez(buf, **run.state_arrays())
            buf.seek(0)
            with np.load(buf) as d:
                saved = {k: np.array(d[k]) for k in d.files}
            run = Run(p, td)
            run.load(saved)
            resume_after = None
        run.step()
    return run.results()


def golden_digests() -> dict[str, str]:
    """The digest of every golden run (``golden.GOLDEN_RUNS``), run now."""
    return {name: golden.digest(*run_to_end(SimulationParameters(**kw), resume))
            for name, (kw, resume) in golden.GOLDEN_RUNS.items()}


@functools.lru_cache(maxsize=1)
def engine_fingerprint() -> str:
    """The fingerprint of this engine: the hash of its golden digests (``golden``), computed once
    per source tree (a few seconds) and kept in the source-keyed numba cache folder."""
    import numba

    cache = Path(numba.config.CACHE_DIR) / "engine_fingerprint.json" if numba.config.CACHE_DIR else None
    if cache is not None and cache.is_file():
        try:
            return str(json.loads(cache.read_text())["fingerprint"])
        except (OSError, ValueError, KeyError):
            pass
    digests = golden_digests()
    fp = golden.fingerprint_of(digests)
    if cache is not None:
        try:
            atomic_write_json(cache, {"fingerprint": fp, "digests": digests})
        except OSError:
            pass
    return fp
