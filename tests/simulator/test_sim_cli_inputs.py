"""The ``simulate`` flags come from the one parameter table (``parameters.INPUTS``): every input
with a flag is on the command line with its help, unit and range, is checked once by
``validate``, and the command line runs what the Python API runs (the tilted pull, the maps)."""
import json

import pytest

from microrheology import track
from microrheology.cli import build_parser, main
from microrheology.cli.simulate import parameters
from microrheology.simulator import SimulationParameters, simulate
from microrheology.simulator.parameters import INPUTS

from tiny_run import CLI_TINY, TINY  # pytest puts this folder (no __init__.py) on sys.path


def _simulate_parser():
    return build_parser()._subparsers._group_actions[0].choices["simulate"]


def test_every_flagged_input_is_a_flag_with_its_help_and_no_other_is():
    actions = {a.dest: a for a in _simulate_parser()._actions}
    for name, inp in INPUTS.items():
        assert (name in actions) == inp.flag, name
        if inp.flag:
            assert inp.help in actions[name].help, name
            if inp.unit:
                assert f"[{inp.unit}]" in actions[name].help, name
    assert "--pull-slope" in actions["pull_slope"].option_strings and "[-1000000.0, 1000000.0]" in actions[
        "pull_slope"].help
    assert actions["measure"].choices and "maps" in actions["measure"].choices
    assert "--no-intruder" in actions["intruder"].option_strings


def test_the_command_line_gives_the_parameters_of_the_api():
    args = build_parser().parse_args([*CLI_TINY, "--pull-slope", "-0.5", "--measure", "maps",
                                      "--measure", "transverse_current", "--no-intruder"])
    p = parameters(args)
    assert p == SimulationParameters(**dict(TINY, pull_slope=-0.5, measure=("maps", "transverse_current"),
                                            intruder=False))
    assert parameters(build_parser().parse_args(CLI_TINY)) == SimulationParameters(**TINY)


def test_pull_slope_and_measure_run_from_the_command_line(capsys):
    """``simulate`` had no flag for pull_slope or measure: the tilted pull and the maps were API-only."""
    slope = track.GOLDEN_SLOPE
    assert main([*CLI_TINY, "--pull-slope", "0.6180339887498949", "--measure", "maps", "--json"]) == 0
    rec = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    api = simulate(SimulationParameters(**dict(TINY, pull_slope=slope, measure=("maps",))), show_progress=False)
    for k in ("collisions", "intruder_velocity", "friction", "map_samples"):
        assert rec[k] == api.summary[k], k
    assert rec["map_samples"] > 0
    along_x = simulate(SimulationParameters(**TINY), show_progress=False)
    assert along_x.summary["collisions"] != api.summary["collisions"]  # the slope reached the run


@pytest.mark.parametrize("flags, message", [
    (["--pull-slope", "2e6"], "pull_slope must be in [-1000000.0, 1000000.0], got 2000000.0"),
    (["--pull-slope", "nan"], "pull_slope must be a finite number in [-1000000.0, 1000000.0], got nan"),
    (["--kick-interval", "0"], "kick_interval must be in (0.0, inf), got 0.0"),
])
def test_a_bad_input_is_one_line_naming_the_parameter_and_its_range(flags, message, no_run, capsys):
    assert main([*CLI_TINY, *flags]) == 2
    err = capsys.readouterr().err
    assert message in err and len(err.strip().splitlines()) == 1


def test_an_unknown_measurement_is_refused_by_the_parser(capsys):
    with pytest.raises(SystemExit) as exc:
        main([*CLI_TINY, "--measure", "mapz"])
    assert exc.value.code == 2 and "invalid choice: 'mapz'" in capsys.readouterr().err


def test_the_renamed_flags_fail_naming_what_they_are_now(tmp_path, no_run, capsys):
    """``--pulling-force`` became ``--force``, and ``--force`` (recompute a complete --out) became
    ``--overwrite``: a command line of before fails with what to write now, never runs or overwrites."""
    old = [a if a != "--force" else "--pulling-force" for a in CLI_TINY]
    with pytest.raises(SystemExit) as exc:
        main(old)
    assert exc.value.code == 2 and "--pulling-force is now --force" in capsys.readouterr().err
    out = tmp_path / "run"
    with pytest.raises(SystemExit) as exc:
        main([*CLI_TINY, "--out", str(out), "--force"])
    err = capsys.readouterr().err
    assert exc.value.code == 2 and "argument --force: expected one argument" in err and "--overwrite" in err
    assert not list(tmp_path.iterdir())
    at = CLI_TINY.index("--force")
    args = build_parser().parse_args([*CLI_TINY[:at], "--force=-7", *CLI_TINY[at + 2:], "--out", str(out),
                                      "--overwrite"])
    assert args.overwrite and parameters(args).force == -7.0
