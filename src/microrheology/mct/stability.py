"""Linear stability of the probe equation with frozen memory (derived in the report, physics.md).

If the kernel stays at a value M over the growth time, int_0^t M phi_s' ds = M (phi_s - 1) and the
probe equation becomes phi_s'' + nu_s phi_s' + c phi_s = const with c = W + P M, W = 1 - iF and P the
memory prefactor (P = W as printed, P = 1 for the real-prefactor variants). Both roots of
lambda^2 + nu_s lambda + c = 0 have Re lambda < 0 iff

    Re(c) nu_s^2 > Im(c)^2        (this needs Re c > 0).

For M = 0 and the printed model this is the paper's Eq. (5), nu_s > F. With M = m_s(0) = v_A (the
short-time kernel: phi = Re phi_s = 1) the printed model gives F^2 (1 + v_A) < nu_s^2; the
real-prefactor variants give F^2 < (1 + v_A) nu_s^2, always true for nu_s > F.
"""
from __future__ import annotations

import numpy as np

from microrheology.mct.equations import check_closure, check_formulation


def stability_margin(force, v_A, closure: str, formulation: str = "printed", memory=None):
    """Re(c) - Im(c)^2 / nu_s^2 for c = (1 - iF) + P M: > 0 stable, < 0 a growing mode.

    memory: the frozen kernel value M (default v_A, the kernel at t = 0). Arrays broadcast.
    The margin has the units of a stiffness (Omega^2 = 1).
    """
    closing = check_closure(closure)
    form = check_formulation(formulation)
    force = closing.check_forces(force, "force")
    v_A = np.asarray(v_A, dtype=float)
    if not np.all(np.isfinite(v_A)) or np.any(v_A < 0):
        raise ValueError("v_A must be finite and >= 0")
    M = v_A if memory is None else np.asarray(memory, dtype=float)
    nu = np.asarray(closing.nu_s(force), dtype=float)
    W = 1.0 - 1j * force
    P = W if form.memory_prefactor == "omega_s2" else np.ones_like(W)
    c = W + P * M
    margin = c.real - c.imag ** 2 / nu ** 2
    return margin if margin.ndim else float(margin)
