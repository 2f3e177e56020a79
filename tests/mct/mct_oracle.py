"""Independent uniform-grid solver for the memory equations, used only as a test oracle.

phi'' + nu phi' + W phi + int_0^t K(t-s) phi'(s) ds = 0 as the system (phi, u = phi'), trapezoid
rule in time and for the convolution. Since u(0) = 0 the newest kernel value K_n never enters step n,
so each step is a 2x2 linear solve. Second order in h, O(n^2): a different discretisation from the
time-doubling scheme under test.
"""
import numpy as np
from numba import njit


@njit
def uniform_solve(nu, W, P, kind, params, host, h, n):
    """kind 0: K = P (v1 phi + v2 phi^2); kind 2: K = P v_A host Re phi; 3: P v_A host |phi|."""
    phi = np.zeros(n, dtype=np.complex128)
    u = np.zeros(n, dtype=np.complex128)
    K = np.zeros(n, dtype=np.complex128)
    phi[0] = 1.0

    def kern(p, hv):
        if kind == 0:
            return P * (params[0] * p + params[1] * p * p)
        if kind == 2:
            return P * params[0] * hv * p.real
        return P * params[0] * hv * abs(p)

    K[0] = kern(phi[0], host[0])
    a_prev = -W * phi[0]
    for m in range(1, n):
        conv = 0.0 + 0.0j
        for j in range(1, m):
            conv += K[m - j] * u[j]
        conv *= h
        # unknowns phi_m, u_m:
        #   phi_m = phi_{m-1} + h/2 (u_{m-1} + u_m)
        #   u_m = u_{m-1} + h/2 (a_{m-1} + a_m),  a_m = -nu u_m - W phi_m - conv - h K_0 u_m / 2
        # substitute phi_m: linear in u_m
        c = h / 2.0
        base_phi = phi[m - 1] + c * u[m - 1]
        # u_m (1 + c nu + c W c + c h K0/2) = u_{m-1} + c a_{m-1} - c (W base_phi + conv)
        lhs = 1.0 + c * nu + c * W * c + c * h * K[0] / 2.0
        um = (u[m - 1] + c * a_prev - c * (W * base_phi + conv)) / lhs
        u[m] = um
        phi[m] = base_phi + c * um
        a_prev = -nu * um - W * phi[m] - conv - h * K[0] * um / 2.0
        K[m] = kern(phi[m], host[m])
    return phi
