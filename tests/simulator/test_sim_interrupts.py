"""Every Ctrl-C counts (issue 31): one that lands while numba compiles fell into an llvmlite
finalizer, where Python prints "Exception ignored ... KeyboardInterrupt" and drops it, and the run
went on. ``simulate`` makes each one count and leaves no handler behind; the command line says
it in one line, exit 130."""
import glob
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from microrheology.cli import main
from microrheology.simulator import SimulationParameters, run as run_module, simulate

from tiny_run import CLI_TINY, TINY  # pytest puts this folder (no __init__.py) on sys.path


class _LandsInAFinalizer:
    """Delivers SIGINT while Python runs its finalizer, as it happens to one that arrives while
    numba's compiler frees llvmlite objects: the KeyboardInterrupt cannot leave ``__del__``."""

    def __del__(self):
        signal.raise_signal(signal.SIGINT)


def _drop_an_interrupt_in(monkeypatch, calls: int = 1, kernel: str = "advance_state") -> list:
    """From its ``calls``-th call on, the run's compiled ``kernel`` gets one Ctrl-C that lands in a
    finalizer before it runs (as one during its compilation); returns the SIGINT handlers seen then."""
    real, seen = getattr(run_module, kernel), []

    def wrapped(*args):
        seen.append(signal.getsignal(signal.SIGINT))
        if len(seen) == calls:
            _LandsInAFinalizer()  # made and freed at once
        return real(*args)

    monkeypatch.setattr(run_module, kernel, wrapped)
    return seen


def test_a_ctrl_c_dropped_in_a_finalizer_still_interrupts_the_run(tmp_path, monkeypatch, capsys):
    """On the code before the fix the run went on and exited 0 (the interrupt only printed)."""
    _drop_an_interrupt_in(monkeypatch, calls=3)
    out = tmp_path / "run"
    code = main([*CLI_TINY, "--out", str(out), "--checkpoint-seconds", "0"])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 130, err
    assert len(err) == 1 and err[0].startswith("simulate: interrupted at "), err
    assert "Exception ignored" not in "\n".join(err)
    assert not (tmp_path / "run.json").exists()


def test_a_compiler_error_that_follows_a_dropped_ctrl_c_is_the_ctrl_c(tmp_path, monkeypatch, capsys):
    """numba, interrupted inside a finalizer, can fail at the next use of what it compiled (seen in a
    trial: "RuntimeError: no compiled object yet for <Library 'normal_pair'>", a traceback)."""
    def broken(*args):
        _LandsInAFinalizer()
        raise RuntimeError("no compiled object yet for <Library 'normal_pair' at 0x7f73c29a3890>")

    monkeypatch.setattr(run_module, "advance_state", broken)
    assert main([*CLI_TINY, "--out", str(tmp_path / "run")]) == 130
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("simulate: interrupted at "), err


def test_simulate_makes_every_ctrl_c_count_and_leaves_no_handler_behind(monkeypatch):
    """Library use: simulate() raises KeyboardInterrupt (with where it was) for a dropped one, and
    the caller's SIGINT handler and unraisable hook are its own again afterwards."""
    before = signal.getsignal(signal.SIGINT), sys.unraisablehook
    seen = _drop_an_interrupt_in(monkeypatch, calls=2)
    with pytest.raises(KeyboardInterrupt) as err:
        simulate(SimulationParameters(**TINY), show_progress=False)
    assert err.value.interrupted_at.startswith(("growth", "equilibration", "measurement")), err.value.interrupted_at
    assert seen[0] is not signal.default_int_handler  # a handler of its own while it ran
    assert (signal.getsignal(signal.SIGINT), sys.unraisablehook) == before
    monkeypatch.undo()
    simulate(SimulationParameters(**TINY), show_progress=False)  # an uninterrupted run: restored too
    assert (signal.getsignal(signal.SIGINT), sys.unraisablehook) == before


def test_a_sigint_the_caller_ignores_stays_ignored(monkeypatch):
    """Only Python's own handler is replaced: a program that ignores SIGINT (or handles it) keeps it so."""
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        seen = _drop_an_interrupt_in(monkeypatch, calls=10**9)
        simulate(SimulationParameters(**TINY), show_progress=False)
        assert seen and all(h is signal.SIG_IGN for h in seen)
        assert signal.getsignal(signal.SIGINT) is signal.SIG_IGN
    finally:
        signal.signal(signal.SIGINT, previous)


# ---------------------------------------------------------------- where it failed: while numba compiles
LONG = ["--packing-fraction", "0.6", "--restitution", "0.8", "--bare-friction", "1", "--driving-temperature", "1.3",
        "--force", "2", "--particles", "600", "--duration", "60", "--equilibration", "2", "--seed", "5"]
#: the compiled kernels (numba index files) in the fresh cache before the signal: compilation is under
#: way and goes on (a run compiles ~30; in trials on the code before the fix, signals at 5-12 were
#: dropped in an llvmlite finalizer in some runs)
COMPILED_BEFORE_SIGNAL = 6


def test_ctrl_c_while_numba_compiles_is_one_line_exit_130(tmp_path):
    cache = tmp_path / "numba"
    env = dict(os.environ, MICRORHEOLOGY_NUMBA_CACHE=str(cache), MICRORHEOLOGY_PROGRESS="0",
               MICRORHEOLOGY_CHECKPOINT_SECONDS="0")
    proc = subprocess.Popen([sys.executable, "-m", "microrheology", "simulate", *LONG, "--out", str(tmp_path / "cut")],
                            env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    t0 = time.time()
    compiled = []
    while len(compiled) < COMPILED_BEFORE_SIGNAL and proc.poll() is None and time.time() - t0 < 600:
        time.sleep(0.02)
        compiled = glob.glob(str(cache / "*" / "*" / "*.nbi"))
    running = proc.poll() is None
    if running:
        proc.send_signal(signal.SIGINT)
    err = proc.communicate(timeout=600)[1]
    assert running, f"the run ended before {COMPILED_BEFORE_SIGNAL} kernels were compiled: {err}"
    assert proc.returncode == 130, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("simulate: interrupted at "), err
    assert not (tmp_path / "cut.npz").exists() and not list(tmp_path.glob(".*.tmp"))


def test_an_interrupt_in_the_measurement_stage_leaves_a_checkpoint_that_resumes(tmp_path, monkeypatch):
    """A dropped interrupt in the measurement stage: the kept checkpoint resumes bit-identically."""
    p = SimulationParameters(**TINY)
    whole = simulate(p, show_progress=False)
    _drop_an_interrupt_in(monkeypatch, calls=2, kernel="positions_at")  # the 1st begins the measurement
    with pytest.raises(KeyboardInterrupt) as err:
        simulate(p, out=tmp_path / "run", show_progress=False, checkpoint_seconds=0)
    assert err.value.interrupted_at.startswith("measurement"), err.value.interrupted_at
    assert (tmp_path / "run.checkpoint.npz").exists()
    monkeypatch.undo()
    resumed = simulate(p, out=tmp_path / "run", show_progress=False)
    for k in whole.arrays:
        assert np.array_equal(resumed.arrays[k], whole.arrays[k], equal_nan=True), k
