"""A closure is one record (``equations.Closure``): a third one, nu_s = 1 + F^3, added to the
registry of this test only, reaches the solver, the figures' functions, the command line and the
fits, and its range and sign rule are checked in one place."""
import csv

import numpy as np
import pytest

from microrheology import fit, mct
from microrheology.cli import main
from microrheology.mct import equations
from microrheology.mct.fig1_claims import stability_map
from microrheology.report import formulations as fm

#: nu_s = 1 + F^3 falls below 0 at F < -1 (hence the sign rule) and reaches NU_MAX at F = 2e5
CUBIC = equations.Closure("cubic", lambda F: 1.0 + F**3, "1 + F^3", "1+{F}^3", force_max=1e5, nonnegative=True)


@pytest.fixture()
def cubic(monkeypatch):
    monkeypatch.setitem(equations.CLOSURES, "cubic", CUBIC)
    return CUBIC


def test_the_paper_closures_keep_their_labels_and_ranges():
    """The figures' titles are built from the records: the same strings as before the records."""
    lin, quad = (equations.CLOSURES[n] for n in equations.PAPER_CLOSURES)
    assert lin.label("F_{ex}") == "$\\nu_s=1+F_{ex}$" and quad.label("F_{ex}") == "$\\nu_s=1+F_{ex}^2$"
    assert fm.closure_label("linear") == "$\\nu_s=1+F$" and fm.closure_label("quadratic") == "$\\nu_s=1+F^2$"
    assert lin.nu_s(3.0) == 4.0 and quad.nu_s(3.0) == 10.0
    assert quad.nu_s(equations.FORCE_MAX) <= equations.NU_MAX
    with pytest.raises(ValueError, match=r"force must be >= 0 for closure='linear' \(nu_s = 1 \+ F\)"):
        lin.check_force(-2.0)
    assert quad.check_force(-2.0) == -2.0


def test_a_third_closure_reaches_the_solver_and_the_figure_functions(cubic):
    assert cubic.nu_s(cubic.force_max) <= equations.NU_MAX
    assert fm.CLOSURES == equations.PAPER_CLOSURES  # the figures draw the closures they name
    assert fm.closure_label("cubic") == "$\\nu_s=1+F^3$"
    eq = equations.ProbeEquation.build(2.0, 10.0, "cubic", mct.FIGURE_FORMULATION)
    assert eq.nu == 9.0
    F = np.array([0.5, 2.0, 10.0])
    margin = mct.stability_margin(F, 10.0, "cubic", "printed")
    c = (1 - 1j * F) * (1 + 10.0)  # printed: P = W, M = v_A
    assert np.allclose(margin, c.real - c.imag**2 / (1 + F**3) ** 2)
    host = mct.solve_host(-0.05)
    div = stability_map(mct.FIGURE_FORMULATION, "cubic", -0.05, F, np.array([10.0]), host=host)
    assert div.shape == (1, 3) and not div.any()
    cub = mct.solve_probe(-0.05, 10.0, 10.0, "cubic", mct.FIGURE_FORMULATION, host=host).friction
    quad = mct.solve_probe(-0.05, 10.0, 10.0, "quadratic", mct.FIGURE_FORMULATION, host=host).friction
    assert cub != quad  # nu_s(10) = 1001, not 101: the record's damping is the one solved


def test_a_third_closure_checks_its_range_and_sign_once(cubic):
    with pytest.raises(ValueError, match=r"force must be >= 0 for closure='cubic' \(nu_s = 1 \+ F\^3\)"):
        mct.solve_probe(-0.05, 10.0, -2.0, "cubic")
    with pytest.raises(ValueError, match=r"force must lie in \[-100000.0, 100000.0\]"):
        mct.solve_probe(-0.05, 10.0, 2e5, "cubic")
    with pytest.raises(ValueError, match=r"force must be >= 0 for closure='cubic'"):
        mct.friction_curve(-0.05, 10.0, [1.0, -1.0], "cubic")


def test_a_third_closure_on_the_command_line(cubic, tmp_path, capsys):
    out = tmp_path / "cubic.csv"
    assert main(["mct-friction", "--sigma", "-0.05", "--v-a", "10", "--closure", "cubic",
                 "--forces", "0.5,10", "--csv", str(out)]) == 0
    rows = list(csv.DictReader(out.open()))
    z = mct.friction_curve(-0.05, 10.0, [0.5, 10.0], "cubic", mct.FIGURE_FORMULATION)
    assert [float(r["friction"]) for r in rows] == pytest.approx(list(z), rel=1e-9)
    assert main(["mct-friction", "--sigma", "-0.05", "--v-a", "10", "--closure", "cubic", "--forces", "1e6"]) == 2
    assert "forces must lie in [-100000, 100000], got '1e6'" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["mct-friction", "--help"])
    assert "cubic: nu_s = 1 + F^3" in capsys.readouterr().out


def test_a_third_closure_in_the_friction_fit(cubic):
    F = np.array([0.5, 1, 2, 5, 10, 20, 50, 100])
    truth = mct.friction_curve(-0.07, 120.0, F, "cubic", mct.FIGURE_FORMULATION)
    assert not np.allclose(truth, mct.friction_curve(-0.07, 120.0, F, "quadratic", mct.FIGURE_FORMULATION))
    res = fit.fit_friction(F, truth, 0.01 * truth, p0=(200.0, -0.05), closure="cubic")
    assert res.closure == "cubic"
    assert res.v_A == pytest.approx(120.0, rel=0.02) and res.sigma == pytest.approx(-0.07, abs=0.002)
    with pytest.raises(ValueError, match="closure must be one of"):
        fit.fit_correlators({1.0: (np.logspace(-2, 2, 10), np.ones(10))}, closure="quartic")
