"""What ``simulate`` refuses or survives (issue 31): repeated and conflicting flags, paths it cannot
write, a second writer of --out, corrupted checkpoints, leftover temporary files, Ctrl-C and SIGTERM."""
import argparse
import dataclasses
import json
import os
import re
import signal
import subprocess
import sys
import time
import warnings

import numpy as np
import pytest

from microrheology.cli import build_parser, given_once, main
from microrheology.simulator import SimulationParameters, layout as S, simulate
from microrheology.simulator.outputs import checkpoint_key, lock_path, output_lock, write_checkpoint
from microrheology.simulator.parameters import INPUTS, NEEDS
from microrheology.simulator.run import Run

from tiny_run import CLI_TINY, TINY  # pytest puts this folder (no __init__.py) on sys.path


def _subparsers():
    return build_parser()._subparsers._group_actions[0].choices


def _options(parser):
    """(option string, a value or None) of every option of ``parser`` that takes one value or none."""
    for action in parser._actions:
        if isinstance(action, (argparse._HelpAction, argparse._AppendAction)) or not action.option_strings:
            continue
        value = None if action.nargs == 0 else (action.choices and sorted(action.choices)[0]) or "1"
        yield action.option_strings[-1], value


@pytest.mark.parametrize("command", sorted(_subparsers()))
def test_every_option_given_twice_is_refused(command):
    """The one rule for repeated flags, for every option of every subcommand: argparse lets the
    last one win silently (``--duration 1 ... --duration 5`` ran 5)."""
    parser = _subparsers()[command]
    options = list(_options(parser))
    assert options
    for option, value in options:
        once = [option] if value is None else [option, value]
        given_once(parser, once)  # once is fine
        twice = once + ([f"{option}={value}"] if value is not None else once)
        with pytest.raises(ValueError, match=f"^{option} is given twice"):
            given_once(parser, twice)


def test_a_list_flag_may_repeat_and_a_repeated_flag_is_one_line(capsys, no_run):
    given_once(_subparsers()["simulate"], ["--measure", "maps", "--measure", "transverse_current"])
    assert main([*CLI_TINY, "--duration", "5"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == ["error: --duration is given twice; give each option once (argparse would silently take the last)"]
    assert main([*CLI_TINY, "--seed=2"]) == 2
    assert capsys.readouterr().err.startswith("error: --seed is given twice")


#: a value other than the default for each input with ``Input.needs``, and what takes the need away
NEEDLESS = {"force": (5.0, dict(intruder=False)), "pull_slope": (0.5, dict(intruder=False, force=0.0)),
            "driving_temperature": (2.0, dict(bare_friction=0.0))}


@pytest.mark.parametrize("name", sorted(n for n, inp in INPUTS.items() if inp.needs))
def test_an_input_that_would_be_ignored_is_refused(name):
    """Conflicting inputs (``--no-intruder --force 5`` ran a host without a pull): every
    input with ``needs`` is refused, naming both, when what it acts on is missing."""
    assert set(NEEDLESS) == {n for n, inp in INPUTS.items() if inp.needs}  # each one of the family
    value, without = NEEDLESS[name]
    p = SimulationParameters(**dict(TINY, **{name: value}))
    p.validate()  # with what it needs: fine
    q = dataclasses.replace(p, **without)
    with pytest.raises(ValueError, match=f"^{name} = .* acts only with {re.escape(NEEDS[INPUTS[name].needs][1])}"):
        q.validate()


def test_no_intruder_with_a_pulling_force_is_one_line(capsys, no_run):
    assert main([*CLI_TINY, "--no-intruder"]) == 2  # CLI_TINY pulls with 5
    assert capsys.readouterr().err.startswith("error: force = 5.0 acts only with the intruder")


def test_simulate_given_a_dict_names_what_it_takes():
    with pytest.raises(TypeError, match="simulate takes a SimulationParameters .* got dict"):
        simulate(dict(TINY))


@pytest.mark.parametrize("out, message", [
    ("", "error: out must be a non-empty path, got ''"),
    ("a" * 300, "error: out: the name aaaa"),
])
def test_out_that_cannot_be_written_is_one_line(tmp_path, monkeypatch, capsys, no_run, out, message):
    """--out '' was "PosixPath('.') has an empty name", an over-long name an OSError traceback."""
    monkeypatch.chdir(tmp_path)
    assert main([*CLI_TINY, "--out", out]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith(message), err


def test_the_longest_name_allowed_is_written(tmp_path):
    """The length bound refuses only what cannot be written: a name one byte shorter runs."""
    from microrheology.simulator.outputs import OUT_SUFFIXES, TEMPORARY_EXTRA

    longest = os.pathconf(tmp_path, "PC_NAME_MAX") - len(OUT_SUFFIXES[-1]) - TEMPORARY_EXTRA
    simulate(SimulationParameters(**TINY), out=tmp_path / ("b" * longest), show_progress=False, checkpoint_seconds=0)
    assert (tmp_path / ("b" * longest + ".json")).is_file()
    with pytest.raises(ValueError, match=f"at most {longest} here"):
        simulate(SimulationParameters(**TINY), out=tmp_path / ("b" * (longest + 1)), show_progress=False)


def test_a_second_writer_of_out_is_refused(tmp_path):
    """Two runs with the same --out both exited 0 and one result was lost."""
    stem = tmp_path / "run"
    with output_lock(stem):
        with pytest.raises(ValueError, match="out: another simulate is writing"):
            simulate(SimulationParameters(**TINY), out=stem, show_progress=False)
    assert not lock_path(stem).exists()  # released and removed
    simulate(SimulationParameters(**TINY), out=stem, show_progress=False)
    assert (tmp_path / "run.json").is_file() and not lock_path(stem).exists()


def test_leftover_temporary_files_are_removed_at_the_next_start(tmp_path):
    stem = tmp_path / "run"
    left = [tmp_path / ".run.checkpoint.npz.k3j4h5g6.tmp", tmp_path / ".run.npz.abcdefgh.tmp",
            tmp_path / ".run.json.12345678.tmp"]
    other = tmp_path / ".runner.npz.abcdefgh.tmp"  # another run's: not touched
    for f in [*left, other]:
        f.write_bytes(b"partial")
    simulate(SimulationParameters(**TINY), out=stem, show_progress=False)
    assert not any(f.exists() for f in left) and other.exists()


# ---------------------------------------------------------------- corrupted checkpoints
def _checkpoint(tmp_path, chunks=3, measure=()):
    """A real checkpoint of TINY after ``chunks`` chunks, as ``simulate`` writes it, and its arrays."""
    p = SimulationParameters(**TINY, measure=measure)
    run = Run(p, 1.0)  # TINY: driving_temperature 1
    for _ in range(chunks):
        run.step()
    ck = tmp_path / "run.checkpoint.npz"
    write_checkpoint(ck, checkpoint_key(p, 1.0), run)
    with np.load(ck) as d:
        return p, ck, {k: np.array(d[k]) for k in d.files}


def _nan_position(a):
    a["st_P"][0, 0] = np.nan


CORRUPTIONS = {
    "wrong dtype": (lambda a: a.update(st_P=a["st_P"].astype(np.float32)), "st_P is float32"),
    "wrong shape": (lambda a: a.update(st_P=a["st_P"][:-1]), "st_P is float64 (29,"),
    "NaN position": (_nan_position, "positions, velocities or the clock are not finite"),
    "missing array": (lambda a: a.pop("st_rng"), "st_rng is missing"),
    "stage out of range": (lambda a: a.update(run_stage=np.array(7)), "stage 7"),
    "other radii": (lambda a: a["st_P"].__setitem__((slice(None), S.R), 1.0), "radii or masses"),
    "text as a measurement": (lambda a: a.update(obs_nsamples=np.array("x")), "obs_nsamples is <U1 ()"),
    # the measured data against what this run's measurements keep (they were checked for numbers only)
    "measured array of a wrong shape": (lambda a: a.update(obs_vsums=a["obs_vsums"][:3]),
                                        "obs_vsums is float64 (3,), a run of these parameters holds float64 (5,)"),
    "measured array of a wrong dtype": (lambda a: a.update(obs_cre=a["obs_cre"].astype(np.float32)),
                                        "obs_cre is float32"),
    "measured rows of a wrong width": (lambda a: a.update(obs_psi6=np.zeros((2, 3))),
                                       "obs_psi6 is float64 (2, 3), a run of these parameters holds float64 (any, 2)"),
    "measured integer of a wrong dtype": (lambda a: a.update(obs_nsamples=a["obs_nsamples"].astype(np.float64)),
                                          "obs_nsamples is float64 ()"),
    "measured array missing": (lambda a: a.pop("obs_hist"), "obs_hist is missing (it is measuring)"),
    "measured data of another run": (lambda a: a.update(obs_map_box=np.zeros((4, 4, 3))),
                                     "measured data this run does not keep: obs_map_box"),
}
MEASURING = {name for name in CORRUPTIONS if "measure" in name}


@pytest.mark.parametrize("name", sorted(CORRUPTIONS))
def test_a_corrupted_checkpoint_is_one_line_naming_restart(tmp_path, name):
    """Each was resumed silently or ended in an IndexError, ZeroDivisionError or KeyError."""
    p, ck, arrays = _checkpoint(tmp_path, chunks=4 if name in MEASURING else 3)
    corrupt, message = CORRUPTIONS[name]
    if name in MEASURING and int(arrays["run_stage"]) != 2:
        pytest.fail("the checkpoint is not measuring: take it later")
    corrupt(arrays)
    np.savez(ck, **arrays)
    with pytest.raises(ValueError) as err:
        simulate(p, out=tmp_path / "run", show_progress=False)
    text = str(err.value)
    assert text.startswith(f"checkpoint {ck} is not a valid checkpoint of this run") and message in text, text
    assert "--restart" in text and "\n" not in text
    simulate(p, out=tmp_path / "run", show_progress=False, restart=True)  # what the line says works


@pytest.mark.parametrize("chunks, measure", [(0, ()), (3, ("maps", "transverse_current"))])
def test_a_sound_checkpoint_passes_the_check_and_resumes_bit_identically(tmp_path, chunks, measure):
    """Also one taken while measuring, with every optional measurement (the rows of the motion
    blocks and of psi6 grow as it measures: only their width is fixed)."""
    p, ck, saved = _checkpoint(tmp_path, chunks, measure)
    assert (int(saved["run_stage"]) == 2) == bool(measure) and (not measure or saved["obs_psi6"].shape[0] > 0)
    resumed = simulate(p, out=tmp_path / "run", show_progress=False)
    whole = simulate(p, show_progress=False)
    assert resumed.arrays.keys() == whole.arrays.keys()
    for k in whole.arrays:
        assert np.array_equal(resumed.arrays[k], whole.arrays[k], equal_nan=True), k
    for k in ("collisions", "kicks", "temperature", "friction", "events_total"):
        assert resumed.summary[k] == whole.summary[k], k


# ---------------------------------------------------------------- Ctrl-C and SIGTERM
LONG = ["--packing-fraction", "0.6", "--restitution", "0.8", "--bare-friction", "1", "--driving-temperature", "1.3",
        "--force", "2", "--particles", "600", "--duration", "60", "--equilibration", "2", "--seed", "5"]


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "microrheology", "simulate", *args], capture_output=True, text=True,
                          env=dict(os.environ, MICRORHEOLOGY_PROGRESS="0"), timeout=300)


def _stage(checkpoint) -> int:
    """The stage of a run's last checkpoint (0 growth, 1 equilibration, 2 measurement), -1 without one."""
    try:
        with np.load(checkpoint) as d:
            return int(d["run_stage"])
    except (OSError, KeyError, ValueError):
        return -1


@pytest.mark.parametrize("sig, code", [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
def test_an_interrupted_run_is_one_line_leaves_no_temporary_file_and_resumes_bit_identically(tmp_path, sig, code):
    """Ctrl-C was a KeyboardInterrupt traceback; SIGTERM left .OUT.checkpoint.npz.*.tmp behind."""
    env = dict(os.environ, MICRORHEOLOGY_PROGRESS="0", MICRORHEOLOGY_CHECKPOINT_SECONDS="0")
    out = tmp_path / "cut"
    proc = subprocess.Popen([sys.executable, "-m", "microrheology", "simulate", *LONG, "--out", str(out)], env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    ck = tmp_path / "cut.checkpoint.npz"
    t0 = time.time()
    # interrupt in the measurement stage, when every kernel is compiled: a signal that lands while
    # numba compiles can fall into an llvmlite finalizer, where Python only prints it ("Exception ignored")
    while _stage(ck) < 2 and proc.poll() is None and time.time() - t0 < 200:
        time.sleep(0.05)
    time.sleep(0.5)
    running = proc.poll() is None
    if running:
        proc.send_signal(sig)
    err = proc.communicate(timeout=200)[1]
    assert running, "the run finished before it could be interrupted: make it longer"
    assert proc.returncode == code, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("simulate: interrupted at "), err
    assert lines[0].endswith(f"the checkpoint {ck} is kept, rerun the same command to resume"), err
    assert ck.exists() and not list(tmp_path.glob(".*.tmp")) and not (tmp_path / "cut.npz").exists()
    res = _cli(*LONG, "--out", str(out))
    assert res.returncode == 0, res.stderr
    ref = _cli(*LONG, "--out", str(tmp_path / "ref"))
    assert ref.returncode == 0, ref.stderr
    with np.load(tmp_path / "ref.npz") as a, np.load(tmp_path / "cut.npz") as b:
        assert sorted(a.files) == sorted(b.files)
        for k in a.files:
            assert np.array_equal(a[k], b[k], equal_nan=True), k
    ra, rb = (json.loads((tmp_path / f"{n}.json").read_text()) for n in ("ref", "cut"))
    for k in ("collisions", "kicks", "temperature", "intruder_velocity", "friction", "events_total"):
        assert ra[k] == rb[k], k


@pytest.mark.parametrize("eps", ["0", "1e-300", "5e-7"])
def test_a_restitution_the_dynamics_cannot_honour_is_refused_up_front(capsys, no_run, eps):
    """``--restitution 0`` (and 1e-300) was accepted, then SimulationStuckError after 16.8 M events."""
    args = list(CLI_TINY)
    args[args.index("--restitution") + 1] = eps
    assert main(args) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: restitution must be >= 1e-06 (below, a collision leaves"), err


def test_the_smallest_restitution_allowed_runs():
    from microrheology.simulator.limits import MIN_RESTITUTION

    s = simulate(SimulationParameters(**dict(TINY, restitution=MIN_RESTITUTION)), show_progress=False).summary
    assert s["collisions"] > 0 and s["simulated_time"] == pytest.approx(TINY["duration"])


def test_too_many_particles_names_particles(capsys, no_run):
    """``--particles 1000000000000`` was refused as "packing_fraction must be >= 4.91"."""
    args = list(CLI_TINY)
    args[args.index("--particles") + 1] = "1000000000000"
    args[args.index("--packing-fraction") + 1] = "0.8"
    assert main(args) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: particles and packing_fraction: 1000000000000 disks"), err
    assert "particles must be <= " in err[0]


def test_a_bare_friction_too_small_for_auto_is_refused_before_the_calibration(capsys, no_run):
    """``--bare-friction 1e-300`` ran the calibration's host runs, then blamed driving_temperature."""
    args = [a for a in CLI_TINY]
    args[args.index("--bare-friction") + 1] = "1e-300"
    args[args.index("--driving-temperature") + 1] = "auto"
    assert main(args) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: bare_friction: the run's clock"), err


def test_a_calibrated_driving_temperature_the_clock_cannot_honour_is_refused_before_the_run(monkeypatch):
    """A user calibration of T_dr = 1e300 (valid hash) ran into SimulationStuckError: the clock
    bound was checked at T = 1, not at the calibrated value."""
    from microrheology.simulator import simulation

    monkeypatch.setattr(simulation, "resolve_driving_temperature", lambda p, into=None: 1e300)
    monkeypatch.setattr(simulation, "Run", lambda *a, **k: pytest.fail("the run started before the check"))
    refused = "^driving_temperature 'auto' is calibrated to 1e[+]300 .*driving_temperature: "
    with pytest.raises(ValueError, match=refused):
        simulate(SimulationParameters(**dict(TINY, driving_temperature="auto")), show_progress=False)


def test_a_pull_so_strong_that_its_friction_overflows_names_force(capsys, no_run):
    """``--force 1e308``: a ZeroDivisionError traceback in the clock check (the friction
    overflowed to inf, the velocity F / zeta to 0); found by tools/adversarial_recount.py."""
    args = list(CLI_TINY)
    args[args.index("--force") + 1] = "1e308"
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # an overflow warning was a second and third line
        assert main(args) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: force: the run's clock"), err
