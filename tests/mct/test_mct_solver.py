"""The time-doubling solver against exact solutions and independent solvers (no physics fitted)."""
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from microrheology.mct import solver
from microrheology.mct.equations import free_probe

DUMMY = np.zeros((1, 4))


def run(kind, nu, W, P, params, N, h0, n_blocks, ext=None):
    ext = np.zeros((n_blocks, N)) if ext is None else ext
    out = np.zeros((n_blocks, N), dtype=np.complex128)
    status, done, _, _, _ = solver.integrate(kind, nu, W, P, np.asarray(params, float), ext, N, h0,
                                             n_blocks, 1e6, 0.0, 1.0, out)
    assert status == solver.STATUS_OK
    return solver.flatten(out, N, h0, done)


def test_no_memory_damped_oscillator_exact():
    """v1 = v2 = 0: phi = exp(-t/2) [cos(sqrt3 t/2) + sin(sqrt3 t/2)/sqrt3]."""
    t, y = run(solver.KERNEL_F12, 1.0, 1 + 0j, 1 + 0j, [0.0, 0.0], 512, 1e-5, 30)
    exact = np.exp(-t / 2) * (np.cos(math.sqrt(3) * t / 2) + np.sin(math.sqrt(3) * t / 2) / math.sqrt(3))
    assert np.max(np.abs(y - exact)) < 2e-5
    assert np.max(np.abs(y.imag)) == 0.0


@pytest.mark.parametrize("force, nu, resolved", [(0.5, 1.5, True), (3.0, 10.0, True), (30.0, 901.0, False)])
def test_no_memory_complex_probe_exact(force, nu, resolved):
    """Complex Omega_s^2 = 1 - iF without memory against the closed-form two-root solution.

    Second order in h (error ratio ~4 when h0 -> h0/2 and N -> 2N). F = 30, nu = 901 oscillates with
    period ~190 for t ~ 1e3 nu: the time-doubling grid resolves it only to ~1e-2 at N = 1024.
    """
    W = complex(1.0, -force)
    errs = []
    for N in (512, 1024):
        h0 = min(1e-4, 0.05 / nu) * 512 / N
        t, y = run(solver.KERNEL_F12, nu, W, W, [0.0, 0.0], N, h0, 48)
        m = t < 50 * nu
        errs.append(np.max(np.abs(y[m] - free_probe(t[m], force, nu))))
    assert 3.3 < errs[0] / errs[1] < 4.7, errs
    if resolved:
        assert errs[1] < 2e-5, errs


def _exp_memory_error(N, h0, W, P, nu, K0=2.0, tau=3.0, t_end=30.0):
    n_blocks = int(math.ceil(math.log2(t_end / ((N - 1) * h0)))) + 1
    t, y = run(solver.KERNEL_EXP, nu, W, P, [K0, tau], N, h0, n_blocks)

    def rhs(_, s):  # phi' = u, u' = -nu u - W phi - z, z' = -z/tau + K0 P u
        phi, u, z = s
        return [u, -nu * u - W * phi - z, -z / tau + K0 * P * u]

    sol = solve_ivp(rhs, (0, t[-1]), np.array([1, 0, 0], dtype=complex), method="DOP853",
                    rtol=1e-12, atol=1e-14, dense_output=True)
    m = t <= t_end
    return np.max(np.abs(y[m] - sol.sol(t[m])[0]))


# (W, P, nu) with Im(c)^2 < Re(c) nu^2 for c = W + P K0 (stable, see stability.py)
@pytest.mark.parametrize("W, P, nu", [(1 + 0j, 1 + 0j, 1.0), (1 - 2j, 1 + 0j, 3.0), (1 - 2j, 1 - 2j, 4.0)])
def test_exponential_memory_matches_ode_second_order(W, P, nu):
    """Prescribed K = K0 exp(-t/tau) against its equivalent ODE; halving h (h0/2, 2N) gives ~1/4."""
    errs = [_exp_memory_error(N, 0.02 * 64 / N, W, P, nu) for N in (128, 256, 512)]
    assert errs[-1] < 1e-4
    orders = [math.log2(a / b) for a, b in zip(errs[:-1], errs[1:])]
    for p in orders:
        assert 1.8 < p < 2.3, (errs, orders)


def test_host_on_grid_interpolation_is_consistent():
    """Probe grids finer than the host's: interpolated host values equal a direct fine host solve."""
    from microrheology.mct import solve_host

    coarse = solve_host(-0.1, h0=2.0 ** -14, t_max=1e3)
    fine = solve_host(-0.1, h0=2.0 ** -17, t_max=1e3)
    ext = solver.host_on_grid(coarse.blocks, coarse.block_size, 3, coarse.n_blocks + 3, coarse.h0)
    # block 3 of the fine grid coincides with block 0 of the coarse grid; block 1 is interpolated
    assert np.max(np.abs(ext[1] - fine.blocks[1])) < 1e-9
    assert np.array_equal(ext[3], coarse.blocks[0])


def test_a_host_or_output_with_fewer_blocks_than_the_run_is_refused():
    """solve_host passed a one-row host to the F12 kernel, whose loop reads ext[b, i] at every block:
    a read past the array (no bounds check) that crashed the claims notebook at random."""
    out = np.zeros((3, 16), dtype=np.complex128)
    for ext, o in ((np.zeros((1, 16)), out), (np.zeros((3, 8)), out), (np.zeros((3, 16)), out[:2])):
        with pytest.raises(ValueError, match="n_blocks rows and N columns"):
            solver.integrate(solver.KERNEL_F12, 1.0, 1 + 0j, 1 + 0j, np.zeros(2), ext, 16, 1e-3, 3, 1e6, 0.0, 1.0, o)
