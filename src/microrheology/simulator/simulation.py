"""``simulate``: one run of the simulator with its checks, files, checkpoints, progress and provenance."""
from __future__ import annotations

import dataclasses
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Collection

import numpy as np

from microrheology import interrupts
from microrheology.provenance import check_space, provenance

from . import cost, limits
from .calibration import enskog_driving_temperature
from .fingerprint import engine_fingerprint
from .outputs import (SetupProgress, announce, check_checkpoint, check_out, checkpoint_key, checkpoint_period,
                      output_lock, read_checkpoint, remove_temporaries, run_chunks, say, write_outputs)
from .packing import INSERTION_PACKING
from .parameters import SimulationParameters
from .run import Run, resolve_driving_temperature
from .setup import check_memory, memory_estimate
from .version import SIMULATOR_VERSION


@dataclass
class SimulationResult:
    summary: dict[str, Any]
    arrays: dict[str, np.ndarray]


@dataclass(frozen=True)
class CheckedInputs:
    """The inputs of one run, each checked once where it enters (``check_inputs``): what
    ``run_checked`` runs."""
    params: SimulationParameters
    out: Path | None
    checkpoint_seconds: float


def check_inputs(params: SimulationParameters | None = None, out: str | os.PathLike | None = None,
                 checkpoint_seconds: float | None = None, fixed: Collection[str] = (), **kwargs) -> CheckedInputs:
    """Check the inputs of ``simulate`` (same arguments), without computing anything: the parameters
    (``validate``; ``fixed``: the fields the caller cannot set, as there), the clock of an "auto"
    run at the Enskog estimate its calibration starts from, ``out`` (``check_out``) and the
    checkpoint period (``checkpoint_period``). ``params`` is a ``SimulationParameters`` (a dict is
    a TypeError: pass its fields as keywords)."""
    if params is not None and not isinstance(params, SimulationParameters):
        raise TypeError(f"simulate takes a SimulationParameters (or its fields as keyword arguments), got "
                        f"{type(params).__name__}: simulate(SimulationParameters(**d)) or simulate(**d)")
    p = params if params is not None else SimulationParameters(**kwargs)
    if params is not None and kwargs:
        p = dataclasses.replace(p, **kwargs)
    p.validate(fixed)
    if p.driving_temperature == "auto" and p.bare_friction > 0:  # before the calibration's runs
        limits.check_auto_clock(p, float(enskog_driving_temperature(p.packing_fraction, p.restitution,
                                                                    p.bare_friction, p.small_fraction)))
    return CheckedInputs(p, check_out(out), checkpoint_period(checkpoint_seconds))


def simulate(params: SimulationParameters | None = None, out: str | os.PathLike | None = None,
             checkpoint_seconds: float | None = None, show_progress: bool = True, restart: bool = False,
             calibrate_into: str | os.PathLike | None = None, **kwargs) -> SimulationResult:
    """Run one simulation; with ``out``, write OUT.npz + OUT.json (checkpoint OUT.checkpoint.npz).

    The inputs are checked first (``check_inputs``), then run (``run_checked``). A checkpoint left
    by an interrupted run with the same parameters is resumed; the output is then bit-identical to
    an uninterrupted run (wall times aside). ``restart=True`` discards it (an unreadable
    checkpoint, or one that fails ``check_checkpoint``, is an error naming the file, not silently
    replaced). The run holds OUT's lock (``output_lock``: a second writer of the same ``out`` is
    refused) and first removes the temporary files a killed run left beside OUT; an interrupt
    (Ctrl-C, or SIGTERM through ``cli``; every one counts, ``interrupts``) leaves the last
    checkpoint and says where the run was (``interrupted_at`` and ``kept`` on the exception).
    ``checkpoint_seconds``: between checkpoints (default $MICRORHEOLOGY_CHECKPOINT_SECONDS, else
    60; 0: after every chunk). OUT.npz and OUT.json appear together or not at all; a checkpoint
    that a full disk refuses keeps the previous one and the run goes on. With ``show_progress``,
    a run expected to take over a minute prints its cost estimate and progress lines to stderr.
    ``calibrate_into``: where a missing calibration of an "auto" run is written (the campaign's
    data/calibration/; default the user's calibration folder, ``calibration``).
    """
    return run_checked(check_inputs(params, out, checkpoint_seconds, **kwargs), show_progress, restart,
                       calibrate_into)


def _driving_temperature(p, calibrate_into):
    """The run's driving temperature (``resolve_driving_temperature``); a calibrated 'auto' value
    is checked against the clock bound before any run."""
    td = resolve_driving_temperature(p, calibrate_into)
    if p.driving_temperature == "auto" and td is not None:
        try:
            limits.check_clock(dataclasses.replace(p, driving_temperature=td))
        except ValueError as exc:
            raise ValueError(f"driving_temperature 'auto' is calibrated to {td:.3g} for this state point, "
                             f"which the run cannot honour ({exc}); check the calibration file") from None
    return td


def _say_where(exc: BaseException, run, ck) -> None:
    """Mark an interrupt with where it landed and what is kept (the one line of ``cli.interrupted``)."""
    exc.interrupted_at = (f"{('growth', 'equilibration', 'measurement', 'the results')[run.stage]}, chunk "
                          f"{run.chunks_done()}/{run.total_chunks()}" if run is not None else "the set-up")
    exc.kept = (f"the checkpoint {ck} is kept, rerun the same command to resume" if ck is not None
                and ck.exists() else "no checkpoint was written yet, rerun the same command to start again"
                if ck is not None else "nothing is kept without --out, rerun the same command to start again")


def run_checked(inputs: CheckedInputs, show_progress: bool = True, restart: bool = False,
                calibrate_into: str | os.PathLike | None = None) -> SimulationResult:
    """``simulate`` of inputs that ``check_inputs`` has checked: the memory and the disk space the
    run needs are checked before anything is computed, then it runs (``simulate``'s docstring)."""
    p, out, every = inputs.params, inputs.out, inputs.checkpoint_seconds
    check_memory(p)
    if out is not None:
        check_space(out.parent, cost.disk_bytes(p, memory_estimate(p)), "out")
    with interrupts.counted(), output_lock(out):
        if out is not None:
            remove_temporaries(out)
        ck = Path(str(out) + ".checkpoint.npz") if out is not None else None
        run = None
        try:
            saved = read_checkpoint(ck, restart)
            loud = show_progress and announce(p)
            td = _driving_temperature(p, calibrate_into)
            if loud:
                say(f"simulate: placing {p.particles} disks (random insertion at phi "
                    f"{min(p.packing_fraction, INSERTION_PACKING):g})")
            run = Run(p, td, SetupProgress() if loud else None)
            key = checkpoint_key(p, td)
            if saved is not None and str(saved["key"]) == key:
                check_checkpoint(ck, saved, run)
                run.load(saved)
            elif saved is not None:
                say(f"simulate: checkpoint {ck} is of other parameters or of another checkpoint format; "
                    "starting afresh (it is overwritten)")
            run_chunks(run, ck, key, every, show_progress, loud)
            summary, arrays = run.results()
            summary["provenance"] = provenance(p.to_dict(), seed=p.seed, driving_temperature=td,
                                               wall_seconds=summary["wall_seconds"], events=summary["events_total"],
                                               collisions=summary["collisions_total"],
                                               tc_collisions=summary["tc_collisions"],
                                               max_overlap=summary["max_overlap"],
                                               simulator_version=SIMULATOR_VERSION,
                                               engine_fingerprint=engine_fingerprint())
            interrupts.check()  # the results' and the fingerprint's compiled calls are done
            if out is not None:
                write_outputs(out, summary, arrays)
                if ck is not None and ck.exists():
                    ck.unlink()
        except BaseException as caught:  # Ctrl-C, SIGTERM: the one line of ``cli.interrupted``
            exc = interrupts.raised_for(caught)  # also a SystemError or compiler error that one caused
            if exc is None:
                raise
            _say_where(exc, run, ck)
            if exc is caught:
                raise
            raise exc from None
    return SimulationResult(summary, arrays)
