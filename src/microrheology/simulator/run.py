"""A run of the event-driven simulator: the stage machine ``Run`` and a run in memory (``run_to_end``).

Model (paper Eq. 1, Sec. II B): 2D periodic square box; host = the paper's bidisperse smooth hard
disks (``system``; fraction ``small_fraction`` small); optional intruder, pulled along x by
``force`` (negative: along -x), or along a tilted direction (``pull_slope``); normal
restitution ``restitution`` with the TC model; bare friction ``bare_friction`` and random driving
at ``driving_temperature`` on every particle (exact OU kicks every ``kick_interval``, see
``forcing``). Units: R_s = m_s = 1, time such that the host temperature is T = 1 at F_ex = 0
(``driving_temperature="auto"``).

Stages: random insertion at phi = 0.35, Lubachevsky-Stillinger growth to the target phi
(elastic, velocities rescaled to T = 1 every ``growth_chunk``), Maxwellian T = 1, then
``equilibration`` with the full dynamics (driving, force), then ``duration`` of measurement.
The run is cut into fixed chunks; a checkpoint (all state arrays + RNG + accumulators) can be
taken at any chunk end (``state_arrays``/``load``), and resuming from it gives bit-identical output.
The set-up is ``setup``; files, checkpoints and progress are ``outputs``; ``simulation.simulate`` runs
one with all of them.
"""
from __future__ import annotations

import io
import math
import time
from typing import Any, Callable

import numpy as np

from microrheology import interrupts

from . import calibration, layout as S, measurements
from .events import advance_state, positions_at, reorder_state, synchronise_state
from .layout import NSCOL
from .parameters import SimulationParameters
from .results import reduce
from .setup import initial_state, rescale, start_dynamics

SAMPLE_CAPACITY = 20000
# events per compiled call; between calls the run checks that simulated time advances (a Zeno
# cascade at a grazing contact would otherwise hang silently, see SimulationStuckError)
MAX_EVENTS_PER_CALL = 1 << 24
#: events per particle between two renumberings in spatial order (``events.reorder``, ~0.85 us per
#: particle, the cost of ~1.3 collisions): at phi = 0.8 a disk moves less than its cage size in
#: 500 events, so memory order decays slowly (every 50 events it cost 3 percent of the run)
REORDER_EVENTS = 500


class SimulationStuckError(ArithmeticError):
    """The event loop processed MAX_EVENTS_PER_CALL events without simulated time advancing.

    A zero-time collision cascade: with ``min_bounce = 0``, a pulled intruder and a host disk at a
    grazing contact that the force drives into overlap (normal relative velocity ~1e-16) are
    re-predicted to collide after zero time, forever (the TC model cannot help: an elastic
    collision reverses a ~1e-16 velocity). With ``min_bounce > 0`` it is not expected; the check
    guards against hangs.
    """


class Run:
    """State machine over the stages growth -> equilibration -> measurement -> done."""

    def __init__(self, p: SimulationParameters, driving_temperature: float | None, report=None):
        """``report``: the ``outputs.SetupProgress`` of a loud run (progress lines of the set-up)."""
        self.p = p
        self.td = driving_temperature
        self.st = initial_state(p, report)
        interrupts.check()  # a Ctrl-C dropped while the insertion compiled (``interrupts``)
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
        par = st["par"]
        t0 = par[S.TNOW]
        par[S.NEXTS] = t0
        self.t_meas0 = t0
        pos, vel = positions_at(t0, st["P"], st["I"], par[S.L_], True)
        self.obs = self.first_observations(t0, pos, vel)
        self.stage, self.chunk = 2, 0

    def first_observations(self, t0: float, pos: np.ndarray, vel: np.ndarray) -> dict[str, np.ndarray]:
        """The measured-data arrays (``obs``, checkpointed as ``obs_<key>``) as the measurement stage
        begins at ``t0`` with positions ``pos`` and velocities ``vel``: the run's own (clock,
        sample count, the state's parameters, momentum, energy) and every measurement's ``begin``.
        Without side effects: ``outputs.check_checkpoint`` takes their dtypes and shapes from it."""
        st = self.st
        m = st["P"][:, S.M]
        obs = {"t_meas0": np.array(t0), "nsamples": np.array(0, dtype=np.int64), "par0": st["par"].copy(),
               "ipar0": st["ipar"].copy(), "momentum0": (m[:, None] * vel).sum(0),
               "energy0": np.array(0.5 * np.sum(m[:, None] * vel**2))}
        for meas in self.measurements:
            obs.update(meas.begin(self, t0, pos, vel))
        return obs

    # -- one chunk
    def step(self) -> None:
        """One chunk of the current stage. An interrupt that Python dropped (``interrupts``) is raised
        after the compiled call it arrived in, at the latest here at the chunk's end (the run is
        resumed from its last checkpoint, taken at a chunk's end)."""
        self._step()
        interrupts.check()

    def _step(self) -> None:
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
            rescale(P, ipar[S.INTR], 1.0)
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
        """Renumber particles cell by cell (memory locality) once REORDER_EVENTS N events have passed
        since the last time."""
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
            interrupts.check()  # after each compiled call: a Ctrl-C numba dropped while compiling it
            if code != 0 and float(st["par"][S.TNOW]) <= t_before:
                raise SimulationStuckError(
                    f"simulated time stuck at t = {t_before!r} after {MAX_EVENTS_PER_CALL} events "
                    f"(restitution = {self.p.restitution}, force = {self.p.force}, "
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
        for k in list(self.st):  # on cache lines, as allocate() puts them (the heap's children share one)
            self.st[k] = S.aligned(np.array(d[f"st_{k}"]), S.HEAP_OFFSET if k == "HK" else 0)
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


def _host_summary(q: SimulationParameters) -> dict[str, Any]:
    """Summary of a quiet run in memory: what the calibration measures its host temperatures with."""
    return run_to_end(q)[0]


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
