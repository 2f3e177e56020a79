"""Schematic mode-coupling theory: F12 host, complex probe correlator, friction (paper Sec. II A).

Public API: ``solve_host``, ``solve_probe``, ``friction_curve``, ``DivergenceError``,
``stability_margin``; the equations (closures, formulations, exact limits) in ``equations``,
the numba time-doubling solver in ``solver``.
"""
from microrheology.mct.correlators import (
    DivergenceError, FrictionCurve, HostSolution, ProbeSolution, converged_friction_curve,
    friction_curve, solve_host, solve_probe,
)
from microrheology.mct.equations import CLOSURES, FORMULATIONS
from microrheology.mct.stability import stability_margin

__all__ = ["solve_host", "solve_probe", "friction_curve", "DivergenceError", "stability_margin",
           "HostSolution", "ProbeSolution", "FrictionCurve", "converged_friction_curve", "CLOSURES", "FORMULATIONS"]
