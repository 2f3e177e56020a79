"""Numba time-doubling solver for memory equations with inertia (Fuchs et al. 1991 scheme).

Solves, for a complex correlator phi(t) with phi(0) = 1, phi'(0) = 0,

    phi'' + nu phi' + W phi + int_0^t K(t - s) phi'(s) ds = 0,          K = P m,

where W (the stiffness in front of phi) and P (the prefactor in front of the memory integral) are
complex numbers and the kernel ``m`` is selected by an integer code, so that one compiled function
serves every closure, formulation and state point (no recompilation per parameter set):

* ``KERNEL_F12``        m = v1 phi + v2 phi^2 (real phi: the host)  params = [v1, v2]
* ``KERNEL_EXP``        m = K0 exp(-t / tau)  (prescribed)         params = [K0, tau]
* ``KERNEL_PROBE_RE``   m = v_A phi_host(t) Re[phi]                params = [v_A]
* ``KERNEL_PROBE_ABS``  m = v_A phi_host(t) |phi|                  params = [v_A]

Discretisation (all second order in h): the grid has N points per block, t_i = i h. Derivatives by
second-order backward differences; the memory integral is split at i/2 and integrated by parts,

    I_i = K_{i-j} phi_j - K_i phi_0 + sum_{k=1}^{j} dPhi_k (K_{i-k+1} - K_{i-k})
          + sum_{k=1}^{i-j} dK_k (phi_{i-k+1} - phi_{i-k}),              j = i // 2,

with dPhi_k, dK_k the mean values of phi and K on [t_{k-1}, t_k] (trapezoid when a point is
solved, averaged pairwise when the grid is halved). Each new point then solves

    C1 phi_i - C2 K_i = C3,   C1 = 2/h^2 + 3 nu/(2h) + W + dK_1,   C2 = phi_0 - dPhi_1,

in closed form: a quadratic for F12, a 2x2 real linear system in (Re phi, Im phi) for the Re-kernel,
and a quadratic in |phi| for the |phi|-kernel (so no kernel here needs an iterative fallback). After a
block the grid keeps every second point, averages neighbouring moments, and doubles h.

The kernel m is real for every code (K = P m), which halves the work of the O(N) sums.
Start: points 0..3 from the Taylor series phi = 1 - W t^2/2 + nu W t^3/6 (exact to O(t^4)).
Units: times in units of 1/Omega (Omega = 1).
"""
from __future__ import annotations

import cmath
import math

import numpy as np
from numba import njit

KERNEL_F12 = 0
KERNEL_EXP = 1
KERNEL_PROBE_RE = 2
KERNEL_PROBE_ABS = 3

STATUS_OK = 0
STATUS_DIVERGED = 1


@njit(cache=True)
def _kernel_value(kind, phi, params, ext, t):
    """The real kernel m(phi) at one point (K = P m; used for the Taylor start)."""
    if kind == KERNEL_F12:
        x = phi.real
        return params[0] * x + params[1] * x * x
    if kind == KERNEL_EXP:
        return params[0] * math.exp(-t / params[1])
    if kind == KERNEL_PROBE_RE:
        return params[0] * ext * phi.real
    return params[0] * ext * abs(phi)


@njit(cache=True)
def _solve_point(kind, C1, C2, C3, P, params, ext, t):
    """Solve C1 phi - C2 P m(phi) = C3 for the new point; returns (phi, m) with m real."""
    if kind == KERNEL_F12:
        # -C2 P v2 phi^2 + (C1 - C2 P v1) phi - C3 = 0: root continuous with v2 -> 0
        p = C2 * P * params[1]
        q = C1 - C2 * P * params[0]
        s = cmath.sqrt(q * q - 4.0 * p * C3)
        if q.real * s.real + q.imag * s.imag < 0.0:
            s = -s
        phi = 2.0 * C3 / (q + s)
        x = phi.real
        return phi, params[0] * x + params[1] * x * x
    if kind == KERNEL_EXP:
        m = params[0] * math.exp(-t / params[1])
        return (C3 + C2 * P * m) / C1, m
    a = P * params[0] * ext
    if kind == KERNEL_PROBE_RE:
        # K = a x with x = Re phi: (C1 - C2 a) x + i C1 y = C3, a real 2x2 system in (x, y)
        A = C1 - C2 * a
        B = 1j * C1
        det = A.real * B.imag - B.real * A.imag
        x = (C3.real * B.imag - B.real * C3.imag) / det
        y = (A.real * C3.imag - C3.real * A.imag) / det
        return complex(x, y), params[0] * ext * x
    # KERNEL_PROBE_ABS: K = a r with r = |phi|; phi = (C3 + C2 a r)/C1 and |phi| = r give
    # (|C1|^2 - |C2 a|^2) r^2 - 2 Re(conj(C3) C2 a) r - |C3|^2 = 0: one positive root.
    ca = C2 * a
    qa = abs(C1) ** 2 - abs(ca) ** 2
    qb = (C3.conjugate() * ca).real
    qc = abs(C3) ** 2
    if qa <= 0.0:
        return complex(np.nan, np.nan), np.nan
    sq = math.sqrt(qb * qb + qa * qc)
    if qb >= 0.0:
        r = (qb + sq) / qa
    elif sq - qb > 0.0:
        r = qc / (sq - qb)
    else:
        r = 0.0
    return (C3 + ca * r) / C1, params[0] * ext * r


@njit(cache=True, fastmath={"reassoc", "contract", "arcp"})
def integrate(kind, nu, W, P, params, ext, N, h0, n_blocks, bound, tau_level, tau_factor, out):
    """Run up to ``n_blocks`` blocks; block b (step h0 2^b) is written to ``out[b, :]``.

    ext: host correlator on this grid, ext[b, i] (only read by the probe kernels).
    bound: a point with |phi| > bound, or a non-finite point, stops the run as diverged.
    tau_level, tau_factor: when tau_level > 0, stop after the block in which t reaches
    tau_factor * tau, tau being the first time Re phi <= tau_level.
    Returns (status, blocks_done, block_of_failure, index_of_failure, tau).
    """
    # ext[b, i] and out[b, i] are read and written for every block and point (no bounds check in a
    # compiled kernel: a host of one row read past its end and crashed the F12 host solve at random)
    if ext.shape[0] < n_blocks or ext.shape[1] < N or out.shape[0] < n_blocks or out.shape[1] < N:
        raise ValueError("ext and out must have n_blocks rows and N columns")
    phi = np.zeros(N, dtype=np.complex128)
    dphi_ = np.zeros(N, dtype=np.complex128)  # phi_k - phi_{k-1}
    m = np.zeros(N)  # real kernel; K = P m
    dm_ = np.zeros(N)  # m_k - m_{k-1}
    Mphi = np.zeros(N + 1, dtype=np.complex128)  # interval means of phi
    Mm = np.zeros(N + 1)  # interval means of m
    half = N // 2
    h = h0
    tau = -1.0
    for i in range(4):
        t = i * h
        phi[i] = 1.0 - W * t * t / 2.0 + nu * W * t * t * t / 6.0
        m[i] = _kernel_value(kind, phi[i], params, ext[0, i], t)
    for i in range(1, 4):
        Mphi[i] = 0.5 * (phi[i - 1] + phi[i])
        Mm[i] = 0.5 * (m[i - 1] + m[i])
        dphi_[i] = phi[i] - phi[i - 1]
        dm_[i] = m[i] - m[i - 1]
    start = 4
    for b in range(n_blocks):
        inv_h2 = 1.0 / (h * h)
        nu_2h = nu / (2.0 * h)
        C1 = 2.0 * inv_h2 + 3.0 * nu_2h + W + P * Mm[1]
        C2 = phi[0] - Mphi[1]
        for i in range(start, N):
            j = i // 2
            # memory integral without its unknown part, divided by P
            R = m[i - j] * phi[j] - Mphi[1] * m[i - 1] - Mm[1] * phi[i - 1]
            for k in range(2, j + 1):
                R += Mphi[k] * dm_[i - k + 1]
            for k in range(2, i - j + 1):
                R += Mm[k] * dphi_[i - k + 1]
            C3 = -((-5.0 * phi[i - 1] + 4.0 * phi[i - 2] - phi[i - 3]) * inv_h2
                   + (-4.0 * phi[i - 1] + phi[i - 2]) * nu_2h + P * R)
            t = i * h
            p, mm = _solve_point(kind, C1, C2, C3, P, params, ext[b, i], t)
            if not (math.isfinite(p.real) and math.isfinite(p.imag)) or abs(p) > bound:
                for q in range(i, N):
                    phi[q] = complex(np.nan, np.nan)
                out[b, :] = phi
                return STATUS_DIVERGED, b + 1, b, i, tau
            phi[i] = p
            m[i] = mm
            dphi_[i] = p - phi[i - 1]
            dm_[i] = mm - m[i - 1]
            Mphi[i] = 0.5 * (phi[i - 1] + p)
            Mm[i] = 0.5 * (m[i - 1] + mm)
            if tau < 0.0 and tau_level > 0.0 and p.real <= tau_level:
                # linear interpolation of the crossing
                p0 = phi[i - 1].real
                tau = t - h * (tau_level - p.real) / (p0 - p.real) if p0 != p.real else t
        out[b, :] = phi
        if tau > 0.0 and (N - 1) * h >= tau_factor * tau:
            return STATUS_OK, b + 1, -1, -1, tau
        for q in range(1, half):
            Mphi[q] = 0.5 * (Mphi[2 * q - 1] + Mphi[2 * q])
            Mm[q] = 0.5 * (Mm[2 * q - 1] + Mm[2 * q])
        for q in range(half):
            phi[q] = phi[2 * q]
            m[q] = m[2 * q]
        for q in range(1, half):
            dphi_[q] = phi[q] - phi[q - 1]
            dm_[q] = m[q] - m[q - 1]
        h *= 2.0
        start = half
    return STATUS_OK, n_blocks, -1, -1, tau


@njit(cache=True)
def flatten(blocks, N, h0, n_blocks):
    """Concatenate the blocks into (t, phi): block 0 whole, then the new half of each block."""
    half = N // 2
    n = N + (n_blocks - 1) * half if n_blocks > 0 else 0
    t = np.empty(n)
    y = np.empty(n, dtype=blocks.dtype)
    for i in range(N):
        t[i] = i * h0
        y[i] = blocks[0, i]
    pos = N
    h = h0
    for b in range(1, n_blocks):
        h *= 2.0
        for i in range(half, N):
            t[pos] = i * h
            y[pos] = blocks[b, i]
            pos += 1
    return t, y


@njit(cache=True)
def host_on_grid(host_blocks, N, shift, n_blocks, h0_host):
    """Host correlator on a probe grid whose first step is h0_host / 2**shift.

    Probe block b >= shift coincides with host block b - shift; for b < shift (times below
    N h0_host / 2) the host is interpolated by cubic Lagrange polynomials on host block 0.
    """
    ext = np.zeros((n_blocks, N))
    n_host = host_blocks.shape[0]
    for b in range(n_blocks):
        if b >= shift:
            hb = b - shift
            if hb >= n_host:  # past the host's end (not used by solve_probe): host taken as 0
                continue
            for i in range(N):
                ext[b, i] = host_blocks[hb, i]
        else:
            h = h0_host * 2.0 ** (b - shift)
            for i in range(N):
                x = i * h / h0_host
                k0 = int(x) - 1
                if k0 < 0:
                    k0 = 0
                if k0 > N - 4:
                    k0 = N - 4
                v = 0.0
                for a in range(4):
                    la = 1.0
                    for c in range(4):
                        if c != a:
                            la *= (x - (k0 + c)) / (a - c)
                    v += la * host_blocks[0, k0 + a]
                ext[b, i] = v
    return ext


@njit(cache=True)
def trapezoid(t, y):
    s = 0.0
    for i in range(1, t.shape[0]):
        s += 0.5 * (t[i] - t[i - 1]) * (y[i] + y[i - 1])
    return s
