"""The mct-friction subcommand (schematic MCT): table, divergence marking, bad input (exit code 2)."""
import csv

import numpy as np
import pytest

from microrheology.cli import main
from microrheology.mct import friction_curve
from microrheology.cli.mct import parse_forces


def test_csv_matches_api_and_marks_divergence(tmp_path, capsys):
    out = tmp_path / "curve.csv"
    plot = tmp_path / "curve.png"
    rc = main(["mct-friction", "--sigma", "-0.05", "--v-a", "200", "--closure", "quadratic",
               "--formulation", "printed", "--forces", "0.01,1,100", "--csv", str(out), "--plot", str(plot)])
    assert rc == 0
    rows = list(csv.DictReader(out.open()))
    assert [r["status"].split("@")[0] for r in rows] == ["ok", "diverged", "ok"]
    z = friction_curve(-0.05, 200.0, [0.01, 100.0], "quadratic")
    assert float(rows[0]["friction"]) == pytest.approx(z[0], rel=1e-9)
    assert float(rows[2]["velocity"]) == pytest.approx(100.0 / z[1], rel=1e-9)
    assert plot.stat().st_size > 1000
    assert "1 of 3 forces diverged" in capsys.readouterr().err


def test_default_formulation_and_stdout(capsys):
    rc = main(["mct-friction", "--sigma", "-0.3", "--v-a", "5", "--closure", "linear",
               "--formulation", "real-prefactor-abs", "--forces", "1e-2:1e2:3"])
    assert rc == 0
    lines = capsys.readouterr().out.strip().splitlines()
    assert lines[0] == "force,friction,velocity,status" and len(lines) == 4


def test_parse_forces():
    assert np.allclose(parse_forces("1e-2:1e4:61")[[0, 30, 60]], [1e-2, 10.0, 1e4])
    assert np.allclose(parse_forces("0,1.5"), [0.0, 1.5])


@pytest.mark.parametrize("argv", [
    ["--sigma", "-0.1", "--v-a", "-1", "--closure", "linear"],
    ["--sigma", "nan", "--v-a", "1", "--closure", "linear"],
    ["--sigma", "-0.1", "--v-a", "1", "--closure", "linear", "--forces", "1:0:3"],
    ["--sigma", "-0.1", "--v-a", "1", "--closure", "linear", "--forces", "a,b"],
    ["--sigma", "-0.1", "--v-a", "1", "--closure", "linear", "--forces=-1,2"],
    # overflow-prone inputs used to end in ZeroDivisionError / ArithmeticError tracebacks
    ["--sigma", "1e300", "--v-a", "1", "--closure", "linear"],
    ["--sigma", "-0.1", "--v-a", "1e300", "--closure", "linear"],
    ["--sigma", "-0.1", "--v-a", "1", "--closure", "quadratic", "--forces", "1e300"],
    ["--sigma", "-0.1", "--v-a", "1", "--closure", "linear", "--csv", "/proc/nonexistent/x.csv"],
])
def test_bad_input_exit_code_2(argv, capsys):
    assert main(["mct-friction", *argv]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error:") and len(err.strip().splitlines()) == 1


def test_unknown_closure_rejected_by_argparse():
    with pytest.raises(SystemExit) as e:
        main(["mct-friction", "--sigma", "-0.1", "--v-a", "1", "--closure", "cubic"])
    assert e.value.code == 2


def test_old_name_friction_curve_still_works_and_says_it_is_deprecated(capsys):
    argv = ["--sigma", "-0.3", "--v-a", "5", "--closure", "linear", "--formulation", "real-prefactor-abs",
            "--forces", "1e-2:1e2:3"]
    assert main(["friction-curve", *argv]) == 0
    old = capsys.readouterr()
    assert "deprecated" in old.err and "mct-friction" in old.err
    assert main(["mct-friction", *argv]) == 0
    new = capsys.readouterr()
    assert new.out == old.out and "deprecated" not in new.err


def test_default_formulation_is_the_one_fig1_uses(capsys):
    """The default used to be "printed", which diverges at 19 of the 61 Fig. 1 forces."""
    assert main(["mct-friction", "--sigma", "-0.05", "--v-a", "200", "--closure", "quadratic",
                 "--forces", "0.01,100"]) == 0
    rows = capsys.readouterr().out.strip().splitlines()[1:]
    z = friction_curve(-0.05, 200.0, [0.01, 100.0], "quadratic", "real-prefactor-abs")
    assert [float(r.split(",")[1]) for r in rows] == pytest.approx(z, rel=1e-9)


def test_unwritable_plot_is_refused_before_anything_is_computed_or_written(tmp_path, capsys, monkeypatch):
    """The CSV used to be written, and then the plot failed."""
    import microrheology.mct as mct

    monkeypatch.setattr(mct, "solve_host", lambda *a, **k: pytest.fail("computed before checking --plot"))
    out = tmp_path / "curve.csv"
    for plot in ("/proc/nonexistent/curve.png", str(tmp_path)):
        assert main(["mct-friction", "--sigma", "-0.05", "--v-a", "200", "--closure", "quadratic",
                     "--csv", str(out), "--plot", plot]) == 2
        err = capsys.readouterr().err
        assert err.startswith("error: --plot") and len(err.strip().splitlines()) == 1
    assert not out.exists()


@pytest.mark.parametrize("call", [
    lambda: __import__("microrheology.mct", fromlist=["solve_host"]).solve_host(1e300),
    lambda: __import__("microrheology.mct", fromlist=["solve_probe"]).solve_probe(-0.05, 1e300, 1.0, "linear"),
    lambda: __import__("microrheology.mct", fromlist=["solve_probe"]).solve_probe(-0.05, 200.0, 1e300, "quadratic"),
])
def test_api_refuses_overflow_prone_inputs_with_the_range(call):
    with pytest.raises(ValueError, match=r"(sigma|v_A|force) must lie in \[-?[0-9.e+]+, [0-9.e+]+\]"):
        call()


def test_strings_for_numbers_are_refused_naming_the_parameter():
    """``solve_probe('-0.05', ...)`` converted the string; ``friction_curve(..., 'abc')`` did not
    name the parameter."""
    from microrheology.mct import solve_probe

    with pytest.raises(ValueError, match="sigma must be a real number, got '-0.05'"):
        solve_probe("-0.05", 200.0, 1.0, "linear")
    with pytest.raises(ValueError, match="force must be a real number"):
        solve_probe(-0.05, 200.0, "1", "linear")
    with pytest.raises(ValueError, match="forces must be"):
        friction_curve(-0.05, 200.0, "abc", "linear")
    with pytest.raises(ValueError, match="forces must be numbers"):
        friction_curve(-0.05, 200.0, ["1", 2.0], "linear")


@pytest.mark.parametrize("curve", ["friction_curve", "converged_friction_curve"])
@pytest.mark.parametrize("args, message", [
    ((-0.05, 1.0, [1.0], "abc"), "closure must be one of"),            # after 0.85 s of host solve
    ((-0.05, 1.0, [1.0], "linear", "xyz"), "formulation must be one of"),
    ((-0.05, 1.0, [1.0, 1e300], "linear"), "force must lie in"),
    ((-0.05, 1e300, [1.0], "linear"), "v_A must lie in"),
    ((1e300, 1.0, [1.0], "linear"), "sigma must lie in"),
])
def test_curves_check_every_argument_before_solving_the_host(curve, args, message, monkeypatch):
    """``friction_curve(-0.05, 1, [1], 'abc')`` checked the closure only after solving the host."""
    from microrheology.mct import curves

    monkeypatch.setattr(curves, "solve_host", lambda *a, **k: pytest.fail("the host was solved before the check"))
    with pytest.raises(ValueError, match=message):
        getattr(curves, curve)(*args)


def test_friction_curve_refuses_an_unknown_keyword_before_solving_the_host(monkeypatch):
    from microrheology.mct import curves

    monkeypatch.setattr(curves, "solve_host", lambda *a, **k: pytest.fail("the host was solved before the check"))
    with pytest.raises(TypeError, match="blok_size"):
        curves.friction_curve(-0.05, 1.0, [1.0], "linear", blok_size=64)


@pytest.mark.parametrize("suffix, magic", [("svg", b"<svg"), ("pdf", b"%PDF"), ("png", b"\x89PNG")])
def test_the_plot_is_written_in_the_format_its_suffix_names(tmp_path, suffix, magic):
    """``--plot x.svg`` wrote a PDF named .svg."""
    plot = tmp_path / f"curve.{suffix}"
    assert main(["mct-friction", "--sigma", "-0.3", "--v-a", "5", "--closure", "linear", "--forces", "0.1,1",
                 "--plot", str(plot)]) == 0
    assert magic in plot.read_bytes()[:400]


def test_a_plot_suffix_matplotlib_cannot_write_is_refused_before_computing(tmp_path, monkeypatch, capsys):
    import microrheology.mct as mct

    monkeypatch.setattr(mct, "solve_host", lambda *a, **k: pytest.fail("computed before checking --plot"))
    assert main(["mct-friction", "--sigma", "-0.3", "--v-a", "5", "--closure", "linear",
                 "--plot", str(tmp_path / "curve.docx")]) == 2
    assert "--plot: the suffix of" in capsys.readouterr().err and not (tmp_path / "curve.docx").exists()


def test_a_long_sweep_prints_its_cost_and_progress_with_unchanged_results(monkeypatch, capsys):
    """``mct-friction --forces 1:1e8:100000`` ran ~20 min without a word."""
    from microrheology.cli import mct as mct_cli

    argv = ["mct-friction", "--sigma", "-0.3", "--v-a", "5", "--closure", "linear", "--forces", "1e-2:1e2:12"]
    assert main(argv) == 0
    quiet = capsys.readouterr()
    assert "mct-friction:" not in quiet.err
    monkeypatch.setattr(mct_cli, "LOUD_SECONDS", 0.0)
    monkeypatch.setattr(mct_cli, "PROGRESS_SECONDS", 0.0)
    assert main(argv) == 0
    loud = capsys.readouterr()
    assert "mct-friction: 12 forces at" in loud.err and "mct-friction: 12/12 forces" in loud.err
    assert loud.out == quiet.out  # the chunked sweep computes the same table


def test_an_empty_csv_path_is_refused_not_ignored(capsys, monkeypatch):
    """``--csv ''`` wrote the table to stdout as if --csv were not given."""
    import microrheology.mct as mct

    monkeypatch.setattr(mct, "solve_host", lambda *a, **k: pytest.fail("solved the host before the check"))
    rc = main(["mct-friction", "--sigma", "-0.3", "--v-a", "5", "--closure", "linear", "--forces", "1", "--csv", ""])
    assert rc == 2
    captured = capsys.readouterr()
    assert captured.err.strip() == "error: --csv must be a non-empty path, got ''" and captured.out == ""


def test_a_pdf_plot_says_nothing_on_success(tmp_path):
    """Each PDF printed four "'created' timestamp seems very low" lines (fontTools reading the
    Computer Modern fonts' headers); a full disk then gave five lines where one would do. In a
    process of its own: pytest's log capture would hide them."""
    import subprocess
    import sys

    r = subprocess.run([sys.executable, "-m", "microrheology", "mct-friction", "--sigma", "-0.3", "--v-a", "5",
                        "--closure", "linear", "--forces", "1,2", "--csv", str(tmp_path / "c.csv"),
                        "--plot", str(tmp_path / "x.pdf")], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0 and (tmp_path / "x.pdf").read_bytes().startswith(b"%PDF")
    assert r.stderr == ""


def test_ctrl_c_is_one_line_exit_130():
    """Ctrl-C was a KeyboardInterrupt traceback."""
    import signal
    import subprocess
    import sys
    import time

    proc = subprocess.Popen([sys.executable, "-m", "microrheology", "mct-friction", "--sigma", "-0.01", "--v-a", "200",
                             "--closure", "quadratic", "--forces", "1e-2:1e4:100000"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    first = proc.stderr.readline()  # the cost line: the sweep is under way (over a minute at 1 ms a force)
    time.sleep(1)
    running = proc.poll() is None
    proc.send_signal(signal.SIGINT)
    err = first + proc.communicate(timeout=120)[1]
    assert running, "the sweep ended before it could be interrupted: make it longer"
    assert proc.returncode == 130, err
    lines = err.strip().splitlines()  # a cost line may come first (a long sweep), then the one line
    assert "Traceback" not in err and lines[-1].startswith("mct-friction: interrupted"), err
    assert lines[-1].endswith("rerun the same command to start again"), err


def test_csv_and_plot_on_one_file_are_refused(tmp_path, capsys, monkeypatch):
    import microrheology.mct as mct

    monkeypatch.setattr(mct, "solve_host", lambda *a, **k: pytest.fail("solved the host before the check"))
    same = str(tmp_path / "x.pdf")
    assert main(["mct-friction", "--sigma", "-0.3", "--v-a", "5", "--closure", "linear", "--csv", same,
                 "--plot", same]) == 2
    assert capsys.readouterr().err.startswith("error: --csv and --plot name the same file")


def test_a_ctrl_c_dropped_in_a_finalizer_still_interrupts_the_sweep(monkeypatch, capsys):
    """A Ctrl-C that lands while numba compiles the solver can fall into an llvmlite finalizer,
    where Python prints and drops it: the sweep went on and exited 0."""
    import signal

    import microrheology.mct as mct

    class LandsInAFinalizer:
        def __del__(self):
            signal.raise_signal(signal.SIGINT)

    real = mct.friction_curve

    def dropped_once(*args, **kwargs):
        LandsInAFinalizer()  # made and freed at once: the interrupt cannot leave __del__
        return real(*args, **kwargs)

    monkeypatch.setattr(mct, "friction_curve", dropped_once)
    assert main(["mct-friction", "--sigma", "-0.3", "--v-a", "5", "--closure", "linear", "--forces", "1,2"]) == 130
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("mct-friction: interrupted at force 1/2"), err
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
