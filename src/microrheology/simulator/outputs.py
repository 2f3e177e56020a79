"""What a run writes and says: the checked output stem, OUT.npz + OUT.json, checkpoints (key, write,
read, period) and the progress lines of a long run (``simulation.simulate`` uses them all)."""
from __future__ import annotations

import errno
import hashlib
import io
import json
import math
import os
import sys
import time
import zipfile
from pathlib import Path
import numpy as np

from microrheology.provenance import atomic_save_npz, atomic_write_group, check_writable, progress, to_json

from . import cost, limits
from .parameters import SimulationParameters

#: layout of the checkpointed state arrays, part of the checkpoint key: a checkpoint written by an
#: engine with another layout is not resumed but started afresh; bump it with any change of the
#: arrays ``layout.allocate`` makes or of what their columns mean
CHECKPOINT_FORMAT = 5
#: seconds between checkpoints when neither the argument nor $MICRORHEOLOGY_CHECKPOINT_SECONDS says
CHECKPOINT_SECONDS = 60.0
#: a run expected to take longer than this (CPU seconds) says so before it starts, and prints a
#: progress line every PROGRESS_SECONDS to stderr (stage, chunk, ETA), also while the packing grows
LOUD_SECONDS = 60.0
PROGRESS_SECONDS = 30.0


def _hash(d: dict) -> str:
    return hashlib.sha256(json.dumps(d, sort_keys=True, default=str).encode()).hexdigest()[:16]


def checkpoint_key(p: SimulationParameters, driving_temperature: float | None) -> str:
    """The key of a run's checkpoint: its parameters, its T_dr and CHECKPOINT_FORMAT (a checkpoint
    with another key is not resumed)."""
    return _hash({"params": p.to_dict(), "td": driving_temperature, "format": CHECKPOINT_FORMAT})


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


def say(line: str) -> None:
    print(line, file=sys.stderr, flush=True)


class SetupProgress:
    """The progress lines of a loud run's set-up (``initial_state``), every PROGRESS_SECONDS, in the
    format of the run's own (``run_chunks``): called with (disks placed, disks) by the insertion."""

    def __init__(self) -> None:
        self.t0 = self.last = time.perf_counter()

    def elapsed(self) -> float:
        return time.perf_counter() - self.t0

    def __call__(self, done: int, total: int) -> None:
        now = time.perf_counter()
        if now - self.last >= PROGRESS_SECONDS:
            eta = (now - self.t0) * (total - done) / max(done, 1)
            say(f"simulate: placing disks, {done}/{total}, {cost.text(now - self.t0)} so far, ETA {cost.text(eta)}")
            self.last = now

    def note(self, line: str) -> None:
        say(line)


def announce(p: SimulationParameters) -> bool:
    """Print the cost estimate of a run expected to take over LOUD_SECONDS; True if it did."""
    estimate, basis = cost.seconds(p)
    if estimate < LOUD_SECONDS:
        return False
    say(f"simulate: {p.particles} disks for {limits.growth_time(p):.3g} (growth) + {p.equilibration:g} + "
        f"{p.duration:g} time units: about {cost.text(estimate)} of CPU ({basis}); progress every "
        f"{PROGRESS_SECONDS:g} s")
    return True


def run_chunks(run, ck: Path | None, key: str, every: float, show_progress: bool, loud: bool) -> None:
    """Step ``run`` (a ``run.Run``) to its end, checkpointing to ``ck`` every ``every`` seconds (0: every chunk)."""
    last_ck = t0 = time.perf_counter()
    first = run.chunks_done()
    last_note = [t0]

    def note(within: float = 0.0) -> None:
        """A progress line if PROGRESS_SECONDS have passed; ``within``: the fraction of the chunk done."""
        now = time.perf_counter()
        if loud and now - last_note[0] >= PROGRESS_SECONDS:
            done = run.chunks_done() + min(max(within, 0.0), 0.99) if within else run.chunks_done()
            eta = (now - t0) * (run.total_chunks() - done) / max(done - first, 0.01 if within else 1)
            say(f"simulate: {('growth', 'equilibration', 'measurement', 'done')[run.stage]}, chunk "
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
            write_checkpoint(ck, key, run)
            last_ck = now
        note()
    bar.close()


def write_checkpoint(ck: Path, key: str, run) -> None:
    """Write the checkpoint of ``run`` (a ``run.Run``); if the disk is full, keep the previous one, say so and go on."""
    try:
        atomic_save_npz(ck, key=np.array(key), **run.state_arrays())
    except OSError as exc:
        if exc.errno not in (errno.ENOSPC, errno.EDQUOT):
            raise
        say(f"simulate: checkpoint not written ({exc.strerror}); the previous one is kept, the run goes on")


def write_outputs(out: Path, summary: dict, arrays: dict) -> list[Path]:
    """OUT.npz and OUT.json, together or not at all (``atomic_write_group``; the JSON, which says
    the run is complete, renamed last)."""
    buf = io.BytesIO()
    np.savez_compressed(buf, **arrays)
    return atomic_write_group({out.with_name(out.name + ".npz"): buf.getvalue(),
                               out.with_name(out.name + ".json"): (to_json(summary) + "\n").encode()})


def read_checkpoint(ck: Path | None, restart: bool) -> dict[str, np.ndarray] | None:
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
