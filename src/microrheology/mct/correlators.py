"""Public solvers: the host correlator phi(t) and the complex probe correlator phi_s(t).

Units: R_s = m_s = 1, T = 1 at F = 0, zeta0 = 1, Omega = 1; time in 1/Omega, friction in zeta0,
velocity v = F / zeta in the paper's units.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from microrheology.mct import solver
from microrheology.mct.equations import ProbeEquation, check_real, check_sigma, couplings
from microrheology.mct.friction import friction_integral

BLOCK_SIZE = 512  # points per block; friction converged to < 1e-4 relative (tests, report)
H0_HOST = 2.0 ** -17  # ~7.6e-6: first step of the host (physics.md: 1e-6..1e-4, not 1e-9)
H0_RESOLUTION = 0.05  # probe: h0 <= H0_RESOLUTION / max(nu_s, sqrt|Omega_s^2|)
TAU_LEVEL = 0.1  # tau_alpha: first time the host correlator reaches 0.1
TAU_FACTOR = 1.0e3  # default t_max = TAU_FACTOR * tau_alpha (liquid)
T_MAX_GLASS = 1.0e12  # default t_max where phi never reaches TAU_LEVEL (glass, critical point)
T_CAP_LIQUID = 1.0e30  # liquid default: the run stops at TAU_FACTOR * tau_alpha, long before this
DIVERGENCE_BOUND = 1.0 + 1.0e-6  # |phi_s| above this is a divergence


class DivergenceError(ArithmeticError):
    """The probe correlator grew past |phi_s| = 1 (or became non-finite): no physical solution."""

    def __init__(self, message: str, *, time: float, force: float, sigma: float, v_A: float,
                 closure: str, formulation: str):
        super().__init__(message)
        self.time = time
        self.force = force
        self.sigma = sigma
        self.v_A = v_A
        self.closure = closure
        self.formulation = formulation


@dataclass
class HostSolution:
    """F12 host correlator on the time-doubling grid."""

    sigma: float
    v1: float
    v2: float
    t: np.ndarray
    phi: np.ndarray
    tau_alpha: float  # first time phi = TAU_LEVEL (nan if never, e.g. glass)
    block_size: int
    h0: float
    blocks: np.ndarray = field(repr=False)  # blocks[b, i] = phi(i h0 2^b)

    @property
    def n_blocks(self) -> int:
        return self.blocks.shape[0]

    @property
    def t_max(self) -> float:
        return float(self.t[-1])


@dataclass
class ProbeSolution:
    """Probe correlator with its friction zeta/zeta0 = 1 + int Re[phi_s] phi dt and v = F/zeta."""

    sigma: float
    v_A: float
    force: float
    closure: str
    formulation: str
    t: np.ndarray
    phi: np.ndarray  # host correlator on the probe grid
    phi_s: np.ndarray  # complex
    friction: float
    velocity: float
    friction_truncation: float  # estimate of the neglected int_{t_max}^inf Re[phi_s] phi dt (bound)
    h0: float
    block_size: int


def _validate_grid(block_size, h0, t_max):
    if not isinstance(block_size, (int, np.integer)) or block_size < 16 or block_size % 4:
        raise ValueError(f"block_size must be an integer >= 16 divisible by 4, got {block_size!r}")
    h0 = check_real("h0", h0, lo=0.0, hi=1e-2, lo_open=True)
    if t_max is not None:
        t_max = check_real("t_max", t_max, lo=block_size * h0, hi=1e300)
    return int(block_size), h0, t_max


def solve_host(sigma: float, *, block_size: int = BLOCK_SIZE, t_max: float | None = None,
               h0: float = H0_HOST) -> HostSolution:
    """Solve the F12 host at distance sigma in [-1, SIGMA_MAX = 10] from the transition (sigma < 0: liquid).

    t_max=None runs until TAU_FACTOR * tau_alpha (tau_alpha: phi(tau_alpha) = 0.1) in the liquid
    (sigma < 0), and to T_MAX_GLASS for sigma >= 0. Units: t in 1/Omega.
    """
    v1, v2 = couplings(sigma)
    block_size, h0, t_max = _validate_grid(block_size, h0, t_max)
    if t_max is None:
        t_end = T_CAP_LIQUID if sigma < 0 else T_MAX_GLASS
    else:
        t_end = t_max
    n_blocks = max(1, int(math.ceil(math.log2(t_end / ((block_size - 1) * h0)))) + 1)
    out = np.zeros((n_blocks, block_size), dtype=np.complex128)
    params = np.array([v1, v2])
    no_host = np.zeros((n_blocks, block_size))  # the F12 kernel reads no host; integrate's loop indexes it per block
    status, done, _, _, tau = solver.integrate(
        solver.KERNEL_F12, 1.0, 1.0 + 0j, 1.0 + 0j, params, no_host, block_size, h0, n_blocks,
        10.0, TAU_LEVEL if t_max is None else 0.0, TAU_FACTOR, out)
    if status != solver.STATUS_OK:  # the host is a bounded correlator: this is a solver failure
        raise ArithmeticError(f"host solve failed at sigma={sigma}")
    blocks = out[:done].real.copy()
    t, phi = solver.flatten(blocks, block_size, h0, done)
    if t_max is None and tau < 0:
        tau = _crossing(t, phi, TAU_LEVEL)
    elif t_max is not None:
        tau = _crossing(t, phi, TAU_LEVEL)
    return HostSolution(float(sigma), v1, v2, t, phi, tau, block_size, h0, blocks)


def _crossing(t, y, level):
    idx = np.nonzero(y <= level)[0]
    if idx.size == 0:
        return math.nan
    i = idx[0]
    if i == 0:
        return float(t[0])
    return float(t[i] - (t[i] - t[i - 1]) * (level - y[i]) / (y[i - 1] - y[i]))


def probe_h0(eq: ProbeEquation, h0_host: float) -> tuple[float, int]:
    """First probe step: h0_host / 2^shift <= H0_RESOLUTION / max(nu_s, sqrt|W|), and the shift."""
    scale = max(eq.nu, math.sqrt(abs(eq.W)), abs(eq.P) * eq.v_A / max(eq.nu, 1.0), 1.0)
    need = H0_RESOLUTION / scale
    shift = max(0, int(math.ceil(math.log2(h0_host / need))))
    return h0_host / 2.0 ** shift, shift


def solve_probe(sigma: float, v_A: float, force: float, closure: str, formulation: str = "printed",
                *, host: HostSolution | None = None, block_size: int | None = None,
                h0: float | None = None, t_max: float | None = None,
                bound: float = DIVERGENCE_BOUND) -> ProbeSolution:
    """Solve the probe correlator phi_s(t) (complex) and its friction.

    sigma: host state in [-1, 10]; v_A in [0, 1e6]: probe-host coupling; force: F_ex in the closure's
    range; closure: the name of an ``equations.CLOSURES`` record (its nu_s and force range: 'linear',
    nu_s = 1 + F, F >= 0; 'quadratic', nu_s = 1 + F^2; both |F| <= 1e8); formulation: see
    ``equations.FORMULATIONS``. host: a precomputed ``solve_host(sigma)`` to reuse (fits, curves).
    h0: first probe step (default from the parameters, ``probe_h0``); it must be h0_host / 2^k.
    Raises DivergenceError if |phi_s| exceeds ``bound`` or becomes non-finite.
    """
    eq = ProbeEquation.build(force, v_A, closure, formulation)
    sigma = check_sigma(sigma)
    if host is None:
        host = solve_host(sigma, block_size=BLOCK_SIZE if block_size is None else block_size,
                          t_max=t_max)
    else:
        if not isinstance(host, HostSolution):
            raise ValueError("host must be a HostSolution from solve_host")
        if host.sigma != sigma:
            raise ValueError(f"host was solved at sigma={host.sigma}, not sigma={sigma}")
        if block_size is not None and block_size != host.block_size:
            raise ValueError(f"block_size={block_size} differs from the host's {host.block_size}")
    N = host.block_size
    if h0 is None:
        h0p, shift = probe_h0(eq, host.h0)
    else:
        h0 = check_real("h0", h0, lo=0.0, hi=host.h0, lo_open=True)
        shift = int(round(math.log2(host.h0 / h0)))
        if not math.isclose(host.h0 / 2.0 ** shift, h0, rel_tol=1e-12):
            raise ValueError(f"h0 must be the host's h0={host.h0} divided by a power of 2, got {h0}")
        h0p = host.h0 / 2.0 ** shift
    n_blocks = host.n_blocks + shift
    ext = solver.host_on_grid(host.blocks, N, shift, n_blocks, host.h0)
    out = np.zeros((n_blocks, N), dtype=np.complex128)
    params = np.array([eq.v_A])
    status, done, b_fail, i_fail, _ = solver.integrate(
        eq.kernel, eq.nu, eq.W, eq.P, params, ext, N, h0p, n_blocks, float(bound), 0.0, 1.0, out)
    if status != solver.STATUS_OK:
        t_fail = i_fail * h0p * 2.0 ** b_fail
        raise DivergenceError(
            f"probe correlator diverged (|phi_s| > {bound:g} or non-finite) at t = {t_fail:.4g} "
            f"for F = {force:g} (sigma = {sigma:g}, v_A = {v_A:g}, closure = {closure}, "
            f"formulation = {formulation})",
            time=t_fail, force=force, sigma=sigma, v_A=v_A, closure=closure,
            formulation=formulation)
    t, phi_s = solver.flatten(out, N, h0p, done)
    _, phi = solver.flatten(ext.astype(np.complex128), N, h0p, done)
    phi = phi.real.copy()
    friction, truncation = friction_integral(t, phi_s, phi)
    return ProbeSolution(sigma, eq.v_A, eq.force, closure, formulation, t, phi, phi_s, friction,
                         eq.force / friction, truncation, h0p, N)
