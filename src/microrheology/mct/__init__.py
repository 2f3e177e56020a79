"""Schematic mode-coupling theory: F12 host, complex probe correlator, friction (paper Sec. II A).

Public API: ``solve_host``, ``solve_probe``, ``friction_curve``, ``DivergenceError``,
``stability_margin``. One file per concept: the equations (closures, formulations, exact limits)
in ``equations``, the numba time-doubling solver in ``solver``, the correlators in
``correlators``, the friction integral (Eq. 6) in ``friction``, curves over the force in
``curves``, the stability of the probe equation in ``stability`` and the checks of the paper's
Fig. 1 claims in ``fig1_claims``.
"""
from microrheology.mct.correlators import DivergenceError, HostSolution, ProbeSolution, solve_host, solve_probe
from microrheology.mct.curves import FrictionCurve, converged_friction_curve, friction_curve
from microrheology.mct.equations import (CLOSURES, FIGURE_CLOSURE, FIGURE_FORMULATION, FORMULATIONS, PAPER_CLOSURES,
                                         Closure)
from microrheology.mct.stability import stability_margin

__all__ = ["solve_host", "solve_probe", "friction_curve", "DivergenceError", "stability_margin",
           "HostSolution", "ProbeSolution", "FrictionCurve", "converged_friction_curve", "CLOSURES", "FORMULATIONS",
           "FIGURE_CLOSURE", "FIGURE_FORMULATION", "PAPER_CLOSURES", "Closure"]
