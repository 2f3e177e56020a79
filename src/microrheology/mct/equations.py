"""The equations of the schematic model (paper Eqs. 2-6), separate from the solver.

Host (F12): phi'' + nu phi' + Omega^2 [phi + int m(t-s) phi'(s) ds] = 0, m = v1 phi + v2 phi^2,
nu = Omega = 1, (v1, v2) = (v1c (1 + sigma), v2c (1 + sigma)), v2c = 2, v1c = v2c (2/sqrt(v2c) - 1).

Probe: phi_s'' + nu_s phi_s' + W phi_s + P int m_s(t-s) phi_s'(s) ds = 0 with W = Omega_s^2 = 1 - iF.
A *closure* gives the damping nu_s(F); a *formulation* gives the prefactor P of the memory integral
and the kernel m_s. Adding a closure (a ``Closure`` record) or a formulation is one entry in the
tables below; the figures draw the closures they name (``PAPER_CLOSURES``).

Units: R_s = m_s = 1, T = 1 at F = 0, zeta0 = 1, Omega = 1 (times in 1/Omega, forces in the paper's
F_ex units as they enter Omega_s^2 = 1 - iF).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

import numpy as np

from microrheology.mct import solver

V2C = 2.0
V1C = V2C * (2.0 / math.sqrt(V2C) - 1.0)  # = 2 sqrt(2) - 2
F_C = 1.0 - 1.0 / math.sqrt(V2C)  # critical nonergodicity parameter, 1 - 1/sqrt(2)
LAMBDA = 1.0 / math.sqrt(V2C)  # exponent parameter, (1 - f_c)^3 v2c
EXPONENT_A = 0.3239622576  # critical exponent, Gamma(1-a)^2/Gamma(1-2a) = lambda
EXPONENT_B = 0.6289380793  # von Schweidler exponent, Gamma(1+b)^2/Gamma(1+2b) = lambda
GAMMA = 1.0 / (2.0 * EXPONENT_A) + 1.0 / (2.0 * EXPONENT_B)  # tau_alpha ~ |sigma|^-gamma

# --- input ranges: the model is used near the transition (|sigma| << 1, Fig. 1: sigma = -0.05,
# v_A = 200, 1e-2 <= F <= 1e4); far outside, the coefficients overflow in the solver (sigma,
# v_A or F ~ 1e300 ended in ZeroDivisionError / ArithmeticError). The bounds leave orders of
# magnitude of room and keep every coefficient (v1, v2 ~ 30, v_A, and nu_s <= NU_MAX through each
# closure's force_max) and the step sizes (~1/nu_s) well inside float64.
SIGMA_MAX = 10.0   # couplings 11x their critical values: deep in the glass
V_A_MAX = 1e6      # 5000x the Fig. 1 coupling
FORCE_MAX = 1e8    # 1e4x the largest Fig. 1 force: the force_max of the paper's two closures
NU_MAX = 1e16      # the largest probe damping a closure may reach inside its force range


# --- closures: the probe damping nu_s(F) ---------------------------------------------------------
@dataclass(frozen=True)
class Closure:
    """A closure of the probe equation: its damping nu_s(F) and where it is defined.

    ``nu_s`` maps a force (a float or an array) to the damping; ``text`` is nu_s as plain text and
    ``tex`` as TeX with ``{F}`` for the force symbol (``label``); the force range is
    |F| <= ``force_max`` (nu_s <= NU_MAX there), and ``nonnegative``: the sign rule, F >= 0 only
    (nu_s = 1 + F would fall below 0 at F < -1). ``check_force``/``check_forces`` are the one check.
    """

    name: str
    nu_s: Callable
    text: str
    tex: str
    force_max: float = FORCE_MAX
    nonnegative: bool = False

    def label(self, force_symbol: str = "F") -> str:
        """$\\nu_s=...$ for a figure, with the force written ``force_symbol``."""
        return "$\\nu_s=" + self.tex.format(F=force_symbol) + "$"

    def check_force(self, force, name: str = "force") -> float:
        """``force`` as a float in this closure's range, or a ValueError naming ``name`` and the range."""
        x = check_real(name, force, lo=-self.force_max, hi=self.force_max)
        if self.nonnegative and x < 0.0:
            raise ValueError(f"{name} must be >= 0 for closure={self.name!r} (nu_s = {self.text}), got {force!r}")
        return x

    def check_forces(self, forces, name: str = "forces", given=None) -> np.ndarray:
        """An array of forces, each in this closure's range (``check_force``), as floats; an error
        quotes ``given`` (what the user wrote, default the forces)."""
        arr = np.asarray(forces, dtype=float)
        forces = forces if given is None else given
        if not np.all(np.isfinite(arr)):
            raise ValueError(f"{name} must be finite, got {forces!r}")
        if np.any(np.abs(arr) > self.force_max):
            raise ValueError(f"{name} must lie in [-{self.force_max:g}, {self.force_max:g}], got {forces!r}")
        if self.nonnegative and np.any(arr < 0.0):
            raise ValueError(f"{name} must be >= 0 for closure={self.name!r} (nu_s = {self.text}), got {forces!r}")
        return arr


CLOSURES: dict[str, Closure] = {
    "linear": Closure("linear", lambda F: 1.0 + F, "1 + F", "1+{F}", nonnegative=True),
    "quadratic": Closure("quadratic", lambda F: 1.0 + F * F, "1 + F^2", "1+{F}^2"),
}


@dataclass(frozen=True)
class Formulation:
    """How Omega_s^2 enters the probe equation and which kernel it uses."""

    name: str
    memory_prefactor: str  # "omega_s2": P = 1 - iF (as printed); "one": P = 1
    kernel: int  # solver.KERNEL_PROBE_RE (v_A phi Re phi_s) or KERNEL_PROBE_ABS (v_A phi |phi_s|)
    description: str

    def prefactor(self, force: float) -> complex:
        return complex(1.0, -force) if self.memory_prefactor == "omega_s2" else complex(1.0, 0.0)


FORMULATIONS = {
    "printed": Formulation(
        "printed", "omega_s2", solver.KERNEL_PROBE_RE,
        "paper Eq. (2) as printed: Omega_s^2 [phi_s + int m_s phi_s'], m_s = v_A phi Re phi_s"),
    "real-prefactor": Formulation(
        "real-prefactor", "one", solver.KERNEL_PROBE_RE,
        "Omega_s^2 phi_s + int m_s phi_s' (real prefactor of the memory term), m_s = v_A phi Re phi_s"),
    "real-prefactor-abs": Formulation(
        "real-prefactor-abs", "one", solver.KERNEL_PROBE_ABS,
        "Omega_s^2 phi_s + int m_s phi_s', m_s = v_A phi |phi_s|"),
    "printed-abs": Formulation(
        "printed-abs", "omega_s2", solver.KERNEL_PROBE_ABS,
        "Omega_s^2 [phi_s + int m_s phi_s'], m_s = v_A phi |phi_s| (control: the |phi_s| kernel alone)"),
}


#: what the figures (Figs. 1-3) and the fits use: the formulation that reproduces the paper's text
#: (the report's formulation section says why) and the closure the paper compares with the simulation
FIGURE_FORMULATION = "real-prefactor-abs"
FIGURE_CLOSURE = "quadratic"
#: the closures of the paper's Fig. 1, panels (a) and (b): what the Fig. 1 and formulation figures draw
PAPER_CLOSURES = ("linear", "quadratic")


def check_closure(closure: str) -> Closure:
    """The closure named ``closure``, or a ValueError listing the known ones."""
    if not isinstance(closure, str) or closure not in CLOSURES:
        raise ValueError(f"closure must be one of {sorted(CLOSURES)}, got {closure!r}")
    return CLOSURES[closure]


def check_formulation(formulation: str) -> Formulation:
    if formulation not in FORMULATIONS:
        raise ValueError(f"formulation must be one of {sorted(FORMULATIONS)}, got {formulation!r}")
    return FORMULATIONS[formulation]


def check_real(name: str, value, *, lo=-math.inf, hi=math.inf, lo_open=False) -> float:
    """``value`` as a float in [lo, hi] (``lo_open``: (lo, hi]); a number, not a string or a bool
    (``solve_probe('-0.05', ...)`` converted the string). Raises ValueError naming ``name``."""
    if isinstance(value, (str, bytes, bool, np.bool_)):
        raise ValueError(f"{name} must be a real number, got {value!r} ({type(value).__name__})")
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a real number, got {value!r}") from None
    if not math.isfinite(x):
        raise ValueError(f"{name} must be finite, got {value!r}")
    if x < lo or x > hi or (lo_open and x == lo):
        bracket = "(" if lo_open else "["
        raise ValueError(f"{name} must lie in {bracket}{lo}, {hi}], got {x!r}")
    return x


def check_sigma(sigma) -> float:
    """sigma in [-1, SIGMA_MAX] (see the input ranges above)."""
    return check_real("sigma", sigma, lo=-1.0, hi=SIGMA_MAX)


def couplings(sigma: float) -> tuple[float, float]:
    """(v1, v2) of the F12 state point at distance sigma (couplings scaled by 1 + sigma)."""
    sigma = check_sigma(sigma)
    return V1C * (1.0 + sigma), V2C * (1.0 + sigma)


@dataclass(frozen=True)
class ProbeEquation:
    """Coefficients of one probe equation: phi_s'' + nu phi_s' + W phi_s + P int m_s phi_s' = 0."""

    force: float
    v_A: float
    closure: str
    formulation: str
    nu: float
    W: complex
    P: complex
    kernel: int

    @classmethod
    def build(cls, force, v_A, closure, formulation) -> "ProbeEquation":
        closing = check_closure(closure)
        form = check_formulation(formulation)
        force = closing.check_force(force)
        v_A = check_real("v_A", v_A, lo=0.0, hi=V_A_MAX)
        nu = float(closing.nu_s(force))
        return cls(force, v_A, closure, formulation, nu, complex(1.0, -force), form.prefactor(force),
                   form.kernel)


# --- exact results -------------------------------------------------------------------------------
def nonergodicity_parameter(sigma: float) -> float:
    """Long-time limit f of the host: largest root of f/(1-f) = v1 f + v2 f^2 (0 in the liquid)."""
    v1, v2 = couplings(sigma)
    disc = (v2 - v1) ** 2 - 4.0 * v2 * (1.0 - v1)
    if v2 <= 0.0 or disc < 0.0:
        return 0.0
    f = ((v2 - v1) + math.sqrt(disc)) / (2.0 * v2)
    return f if f > 0.0 else 0.0


def probe_plateau(sigma: float, v_A: float, force: float, formulation: str) -> complex:
    """Long-time limit f_s of the probe (derived in physics.md and in the report).

    printed:            f_s/(1-f_s) = v_A f Re f_s            -> f_s = 1 - 1/(v_A f), F-independent
    real-prefactor:     f_s/(1-f_s) = v_A f Re f_s/(1 - iF)    -> exists for F <= v_A f / 2
    real-prefactor-abs: f_s/(1-f_s) = v_A f |f_s|/(1 - iF)     -> exists for F <= sqrt((v_A f)^2 - 1)
    printed-abs:        f_s/(1-f_s) = v_A f |f_s|              -> f_s = 1 - 1/(v_A f)
    Returns 0 where only the delocalised solution exists.
    """
    form = check_formulation(formulation)
    A = v_A * nonergodicity_parameter(sigma)
    if A <= 1.0:
        return 0j
    if form.memory_prefactor == "omega_s2":
        return complex(1.0 - 1.0 / A)
    if form.kernel == solver.KERNEL_PROBE_RE:
        disc = A * A - 4.0 * force * force
        if disc < 0.0:
            return 0j
        X = 0.5 * (A + math.sqrt(disc))  # X = 1 + m_inf, larger root of X^2 - A X + F^2 = 0
        m = X - 1.0
    else:
        disc = A * A - force * force
        if disc < 1.0:
            return 0j
        m = math.sqrt(disc) - 1.0  # m_inf = A |f_s|
    if m <= 0.0:
        return 0j
    return m / complex(1.0 + m, -force)


def delocalisation_force(sigma: float, v_A: float, formulation: str) -> float:
    """F_c above which the glass-side probe plateau vanishes (inf where it never does, 0 if none)."""
    form = check_formulation(formulation)
    A = v_A * nonergodicity_parameter(sigma)
    if A <= 1.0:
        return 0.0
    if form.memory_prefactor == "omega_s2":
        return math.inf
    if form.kernel == solver.KERNEL_PROBE_RE:
        return A / 2.0 if A >= 2.0 else 0.0
    return math.sqrt(A * A - 1.0)


def free_probe(t: np.ndarray, force: float, nu: float) -> np.ndarray:
    """Exact memory-free probe: phi_s'' + nu phi_s' + (1 - iF) phi_s = 0, phi_s(0) = 1, phi_s'(0) = 0."""
    W = complex(1.0, -force)
    s = np.sqrt(complex(nu * nu - 4.0 * W))
    l1, l2 = 0.5 * (-nu + s), 0.5 * (-nu - s)
    return (l1 * np.exp(l2 * t) - l2 * np.exp(l1 * t)) / (l1 - l2)
