"""What a run writes and says: the checked output stem and its lock, OUT.npz + OUT.json, checkpoints
(key, write, read, check, period) and the progress lines of a long run (``simulation.simulate``
uses them all)."""
from __future__ import annotations

import contextlib
import errno
import fcntl
import glob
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

from microrheology import interrupts
from microrheology.provenance import atomic_save_npz, atomic_write_group, check_writable, progress, to_json

from . import cost, layout as S, limits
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
    if isinstance(out, (str, os.PathLike)) and os.fspath(out).strip():
        _check_name_length(Path(out))
    try:
        stem = check_writable(out, "out")
        for suffix in OUT_SUFFIXES:
            check_writable(stem.with_name(stem.name + suffix), "out")
    except OSError as exc:  # e.g. a path longer than PATH_MAX
        raise ValueError(f"out: {exc.strerror or exc}: {str(out)[:80]}{'...' if len(str(out)) > 80 else ''}") from None
    return stem


#: the files a run with --out OUT writes beside OUT (the last, its checkpoint, has the longest name)
OUT_SUFFIXES = (".npz", ".json", ".checkpoint.npz")
#: what a temporary (or probe) file adds to the name of the file it stands for: ".NAME.XXXXXXXX.probe"
TEMPORARY_EXTRA = len("." + "." + "x" * 8 + ".probe")


def _check_name_length(stem: Path) -> None:
    """OUT's name short enough that OUT.checkpoint.npz's temporary file can be created (an
    over-long --out was an OSError traceback): the file system's NAME_MAX less what the
    suffix and the temporary name add."""
    folder = stem.parent if str(stem.parent) else Path(".")
    try:
        name_max = os.pathconf(folder, "PC_NAME_MAX")
    except (OSError, ValueError):
        name_max = 255
    longest = name_max - len(OUT_SUFFIXES[-1]) - TEMPORARY_EXTRA
    if len(os.fsencode(stem.name)) > longest:
        raise ValueError(f"out: the name {stem.name[:24]}... is {len(os.fsencode(stem.name))} bytes long; at most "
                         f"{longest} here (the file system takes {name_max}, and {stem.name[:8]}...checkpoint.npz's "
                         f"temporary file adds {len(OUT_SUFFIXES[-1]) + TEMPORARY_EXTRA})")


#: the lock file of a run's --out (hidden, beside it): held while the run writes, removed after
def lock_path(stem: Path) -> Path:
    return stem.with_name(f".{stem.name}.lock")


@contextlib.contextmanager
def output_lock(stem: Path | None):
    """Hold OUT's lock (an fcntl lock on ``lock_path``, released when the process ends, also by
    kill -9) for the whole run: a second ``simulate`` with the same --out is refused, not left
    to overwrite the first's checkpoint and results. The file is removed on release; a process
    that opened it just before and then locks the removed file sees that and tries again."""
    if stem is None:
        yield
        return
    path = lock_path(stem)
    while True:
        fd = os.open(path, os.O_CREAT | os.O_RDWR, 0o666)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            os.close(fd)
            raise ValueError(f"out: another simulate is writing {stem} (it holds {path}); wait until it ends, "
                             "or choose another --out") from None
        try:
            if os.stat(path).st_ino == os.fstat(fd).st_ino:
                break
        except FileNotFoundError:
            pass
        os.close(fd)
    try:
        yield
    finally:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(path)
        os.close(fd)


def remove_temporaries(stem: Path) -> list[Path]:
    """Delete the temporary files of OUT's writes (``.OUT.npz.XXXX.tmp``, ``.OUT.checkpoint.npz.XXXX.tmp``,
    ...) that a killed run left; called holding OUT's lock, when no write of them is in flight."""
    gone = []
    for suffix in OUT_SUFFIXES:
        for tmp in stem.parent.glob(f".{glob.escape(stem.name + suffix)}.*.tmp"):
            with contextlib.suppress(FileNotFoundError):
                tmp.unlink()
                gone.append(tmp)
    return gone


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
    with interrupts.deferred():  # as provenance.atomic_save_npz: no half-built zip left to a finalizer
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
                         f"{RESTART}") from None
    return saved


RESTART = "--restart (simulate(..., restart=True)) to start afresh"
#: the columns of the particle table that are finite in every state: position, velocity,
#: acceleration, radius, mass and the start of the flight (others, e.g. the time of the last
#: collision or the next kick, may be +-inf)
FINITE_COLUMNS = (S.X, S.Y, S.VX, S.VY, S.AX, S.AY, S.R, S.M, S.PT)


def check_checkpoint(ck: Path, saved: dict[str, np.ndarray], run) -> None:
    """The one checker of a checkpoint (``read_checkpoint``) whose key matches, before ``run`` (a
    new ``run.Run`` of the same parameters) loads it: every array the run holds present with its
    dtype and shape, its stage and chunk in range, its measured data (``obs_*``) exactly the
    arrays this run's measurements keep (``expected_arrays``), positions, velocities and the
    clock finite, and its box, radii and masses those of this run. A bad one is a ValueError
    naming the file, the first fault and --restart (it was resumed silently with a wrong dtype,
    or ended in an IndexError, ZeroDivisionError or KeyError)."""
    def bad(why: str):
        raise ValueError(f"checkpoint {ck} is not a valid checkpoint of this run: {why}; delete it, or rerun with "
                         f"{RESTART}")

    for name in ("run_stage", "run_chunk"):
        if name not in saved:
            bad(f"{name} is missing")
        if saved[name].shape != () or saved[name].dtype.kind not in "iu":
            bad(f"{name} is {saved[name].dtype} {saved[name].shape}, not one integer")
    stage, chunk = int(saved["run_stage"]), int(saved["run_chunk"])
    chunks = (run.n_growth, run.n_eq, run.n_meas, 0)
    if not 0 <= stage <= 3 or not 0 <= chunk <= chunks[stage]:
        bad(f"stage {stage}, chunk {chunk} is outside the run's stages and chunks {chunks}")
    expected = expected_arrays(run, measuring=stage >= 2)
    for name, ref in expected.items():
        if name not in saved:
            bad(f"{name} is missing" + (" (it is measuring)" if name.startswith("obs_") else ""))
        a = saved[name]
        grows = name.startswith("obs_") and ref.ndim > 0 and ref.shape[0] == 0  # rows appended as it measures
        shape_ok = a.shape[1:] == ref.shape[1:] and a.ndim == ref.ndim if grows else a.shape == ref.shape
        if a.dtype != ref.dtype or not shape_ok:
            held = f"{ref.dtype} (any, {', '.join(map(str, ref.shape[1:]))})" if grows else f"{ref.dtype} {ref.shape}"
            bad(f"{name} is {a.dtype} {a.shape}, a run of these parameters holds {held}")
    extra = sorted(k for k in saved if k.startswith("obs_") and k not in expected)
    if extra:
        bad(f"it holds measured data this run does not keep{' before measuring' if stage < 2 else ''}: "
            f"{', '.join(extra[:3])}{' ...' if len(extra) > 3 else ''}")
    P, par = saved["st_P"], saved["st_par"]
    if not np.isfinite(P[:, FINITE_COLUMNS]).all() or not np.isfinite(par[S.TNOW]):
        bad("positions, velocities or the clock are not finite")
    fresh_P, fresh_par = run.st["P"], run.st["par"]
    if (par[S.L_] != fresh_par[S.L_] or not np.array_equal(np.sort(P[:, S.R]), np.sort(fresh_P[:, S.R]))
            or not np.array_equal(np.sort(P[:, S.M]), np.sort(fresh_P[:, S.M]))):
        bad("its box, radii or masses are not those of this run's parameters")


def expected_arrays(run, measuring: bool) -> dict[str, np.ndarray]:
    """What a checkpoint of ``run`` (a new ``run.Run``) holds: its state arrays (``state_arrays``)
    and, once ``measuring``, the measured data as the measurement stage begins
    (``Run.first_observations``: the dtypes, and the shapes but the length of those that grow)."""
    fresh = {k: v for k, v in run.state_arrays().items() if not k.startswith("obs_")}
    if measuring:
        P = run.st["P"]
        obs = run.first_observations(float(run.st["par"][S.TNOW]), P[:, [S.X, S.Y]], P[:, [S.VX, S.VY]])
        fresh.update({f"obs_{k}": np.asarray(v) for k, v in obs.items()})
    return fresh
