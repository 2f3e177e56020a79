"""Inputs of a run are checked before anything is computed: one-line errors naming the parameter."""
import collections

import pytest

from microrheology.cli import build_parser, main
from microrheology.simulator import SimulationParameters, simulate
from microrheology.simulator import setup, simulation

from tiny_run import CLI_TINY, TINY  # pytest puts this folder (no __init__.py) on sys.path


@pytest.mark.parametrize("out, message", [
    ("", "out must be a non-empty path"),
    ("/proc/nonexistent/run", "does not exist"),
    (".", "not an existing directory"),
])
def test_bad_out_is_refused_before_the_run(out, message, no_run):
    """``--out /proc/x/run`` and ``--out ""`` failed only after the whole run; a directory wrote dir.json."""
    with pytest.raises(ValueError, match=message):
        simulate(SimulationParameters(**TINY), out=out)


def test_bad_out_is_one_line_and_exit_code_2_on_the_command_line(tmp_path, no_run, capsys):
    assert main([*CLI_TINY, "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: out") and len(err.strip().splitlines()) == 1
    assert not (tmp_path.parent / f"{tmp_path.name}.json").exists()


def test_corrupt_checkpoint_is_named_and_restart_discards_it(tmp_path, monkeypatch, capsys):
    """A truncated OUT.checkpoint.npz made every rerun fail with BadZipFile / EOFError."""
    ck = tmp_path / "run.checkpoint.npz"
    ck.write_bytes(b"PK\x03\x04 truncated")
    with monkeypatch.context() as m:
        m.setattr(simulation, "Run", lambda *a, **k: pytest.fail("the run started before the check"))
        with pytest.raises(ValueError, match=f"checkpoint {ck} is unreadable.*--restart"):
            simulate(SimulationParameters(**TINY), out=tmp_path / "run")
        assert main([*CLI_TINY, "--out", str(tmp_path / "run")]) == 2
        err = capsys.readouterr().err
        assert str(ck) in err and len(err.strip().splitlines()) == 1
    assert main([*CLI_TINY, "--out", str(tmp_path / "run"), "--restart"]) == 0
    assert (tmp_path / "run.json").exists() and not ck.exists()


@pytest.mark.parametrize("flags", [["--overwrite"], ["--restart"], ["--checkpoint-seconds", "5"]])
def test_flags_that_act_on_out_are_refused_without_it(flags, no_run, capsys):
    """``simulate ... --checkpoint-seconds 5`` (or --overwrite, --restart) without --out: exit 0, no word."""
    assert main([*CLI_TINY, *flags]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"error: {flags[0]} needs --out") and len(err.strip().splitlines()) == 1


def test_checkpoint_seconds_is_checked_before_the_complete_out(tmp_path, monkeypatch, capsys):
    """``--checkpoint-seconds -1`` was refused on a fresh --out but accepted ("complete; nothing to
    do") on a complete one."""
    assert main([*CLI_TINY, "--out", str(tmp_path / "run")]) == 0
    monkeypatch.setattr(simulation, "Run", lambda *a, **k: pytest.fail("the run started before the check"))
    assert main([*CLI_TINY, "--out", str(tmp_path / "run")]) == 0
    assert "complete" in capsys.readouterr().err
    for bad in ("-1", "nan"):
        assert main([*CLI_TINY, "--out", str(tmp_path / "run"), "--checkpoint-seconds", bad]) == 2
        err = capsys.readouterr().err
        assert err.startswith("error: checkpoint_seconds must be") and "complete" not in err


def test_too_few_particles_for_the_box_give_the_smallest_number():
    """--particles 1 was a SimulationStuckError traceback after 1.8 s."""
    with pytest.raises(ValueError, match=r"particles must be >= 11 at packing_fraction 0.8 with the intruder"):
        SimulationParameters(particles=1).validate()
    SimulationParameters(particles=11).validate()
    SimulationParameters(particles=1, packing_fraction=0.05).validate()  # a lone intruder fits a dilute box
    with pytest.raises(ValueError, match=r"particles must be >= 3 at packing_fraction 0.3"):
        SimulationParameters(particles=2, packing_fraction=0.3).validate()


def test_a_run_larger_than_the_memory_is_refused_naming_particles(monkeypatch, no_run):
    """--particles 10000000 and 1000000000 ended in allocation tracebacks."""
    with pytest.raises(ValueError, match=r"particles: 1000000000 disks need about 689 GiB"):
        simulate(SimulationParameters(**dict(TINY, particles=10**9, packing_fraction=0.8)))
    import psutil

    mem = collections.namedtuple("mem", "available")
    monkeypatch.setattr(psutil, "virtual_memory", lambda: mem(2 * 2**30))
    with pytest.raises(ValueError, match=r"particles: 10000000 disks need .* GiB, more than the 2 GiB available"):
        simulate(SimulationParameters(**dict(TINY, particles=10**7, packing_fraction=0.8)))
    assert setup.memory_estimate(SimulationParameters(particles=1000)) < 1e6


def test_sample_and_lag_counts_are_bounded():
    """sample_interval=1e-9 was accepted and ran for more than 10 min at 3.3 GB."""
    with pytest.raises(ValueError, match=r"sample_interval must be >= duration / 1e\+08 = 1e-06"):
        SimulationParameters(sample_interval=1e-9, block_time=1e-9).validate()
    with pytest.raises(ValueError, match="max_lag / sample_interval must be <= 1e"):
        SimulationParameters(duration=1e6, max_lag=1e6).validate()
    SimulationParameters(duration=1e5).validate()  # the campaign's long runs stay inside


def test_seed_is_below_2_to_the_64():
    """seed 2**64 was accepted and was the same run as seed 0."""
    SimulationParameters(seed=2**64 - 1).validate()
    for bad in (2**64, -1):
        with pytest.raises(ValueError, match=r"seed must be an integer in \[0, 2\*\*64\)"):
            SimulationParameters(seed=bad).validate()


def test_negative_numbers_in_any_notation_are_values_and_the_options_are_described(capsys):
    """argparse took -5 but not -inf or -1e3 ("expected one argument")."""
    args = build_parser().parse_args(["simulate", "--packing-fraction", "0.8", "--restitution", "0.9",
                                      "--bare-friction", "1", "--force", "-1e3"])
    assert args.force == -1000.0
    args = list(CLI_TINY)
    args[args.index("--force") + 1] = "-inf"
    assert main(args) == 2
    assert "force must be a finite number" in capsys.readouterr().err
    sub = build_parser()._subparsers._group_actions[0].choices["simulate"]
    assert sub.description and "checkpoint" in sub.description
    assert next(a for a in sub._actions if a.dest == "seed").help


def test_each_input_is_checked_once(tmp_path, monkeypatch):
    """Each input checked once, where it enters (issue 32): validate(), check_out and
    checkpoint_period ran in the command line and again in simulate()."""
    from microrheology.simulator import outputs

    calls = collections.Counter()

    def counting(name, f):
        def wrapped(*args, **kwargs):
            calls[name] += 1
            return f(*args, **kwargs)
        return wrapped

    monkeypatch.setattr(SimulationParameters, "validate", counting("validate", SimulationParameters.validate))
    for module in (outputs, simulation):
        for name in ("check_out", "checkpoint_period"):
            monkeypatch.setattr(module, name, counting(name, getattr(module, name)))
    assert main([*CLI_TINY, "--out", str(tmp_path / "run"), "--checkpoint-seconds", "0"]) == 0
    assert calls == {"validate": 1, "check_out": 1, "checkpoint_period": 1}
    calls.clear()
    simulate(SimulationParameters(**TINY), out=tmp_path / "lib", show_progress=False)
    assert calls == {"validate": 1, "check_out": 1, "checkpoint_period": 1}
