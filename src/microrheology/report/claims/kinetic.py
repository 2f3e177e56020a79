"""Claims part "kinetic theory" (paper Sec. III, Eqs. 7-16, Fig. 4): exact properties of the
paper's model (``microrheology.kinetic``), its printed free path, and the granular/colloidal
separation by zeta0. Fig. 4 uses m = 4 (the intruder's mass) and l0 = 1 (neither is printed; as
analysis/fig4_kinetic_theory.py)."""
from __future__ import annotations

import numpy as np

from microrheology import kinetic
from microrheology.report.claims.registry import PRINTED, Claim

PART = "Kinetic theory"
FIG4_MASS, FIG4_FREE_PATH = 4.0, 1.0
COLLAPSE_ZETA0 = (0.1, 1.0, 10.0, 50.0)  # Fig. 4's bare frictions
COLLAPSE_TOL = 1e-10  # the collapse is exact: spread at round-off
BALLISTIC_TOL = 0.01  # the ballistic law within 1 % at y = 10^6
#: "zeta0 = 1 in the granular simulation and zeta0 = 50 in the colloidal one" separate the regimes:
#: a window of forces where zeta(zeta0 = 1) is within REGIME_TOL of the ballistic law while
#: zeta(zeta0 = 50) is within REGIME_TOL of zeta0
GRANULAR_ZETA0, COLLOIDAL_ZETA0 = 1.0, 50.0
REGIME_TOL = 0.1
SIMULATED_FORCE = 5000.0  # the largest force of the paper's Fig. 3


def collapse_claim() -> Claim:
    y = np.logspace(-3, 5, 41)
    curves = [kinetic.friction(y * z0**2 * FIG4_FREE_PATH / FIG4_MASS, z0, FIG4_MASS, FIG4_FREE_PATH) / z0
              for z0 in COLLAPSE_ZETA0]
    spread = float(np.max(np.ptp(np.array(curves), axis=0) / np.min(curves, axis=0)))
    return Claim("kt.collapse", PART, "Fig.~4 inset", r"$\zeta/\zeta_0$ collapses as a function of $F_{ex}/\zeta_0^2$",
                 f"spread {spread:.0e}", "yes" if spread < COLLAPSE_TOL else "no",
                 "exact: depends on $F_{ex}m/(\\zeta_0^2l_0)$ only; yes if the spread over $\\zeta_0="
                 + ", ".join(f"{z:g}" for z in COLLAPSE_ZETA0) + f"$ is below {COLLAPSE_TOL:g}")


def ballistic_claim() -> Claim:
    big = np.array([1e6])
    ratio = float((kinetic.friction(big, 1.0, 4.0, 1.0) / kinetic.friction_ballistic_limit(big, 1.0, 4.0, 1.0))[0])
    return Claim("kt.ballistic", PART, "Sec.~III, Eq.~(16)",
                 r"ballistic limit $\zeta=\sqrt{2mF_{ex}/l_0}$, independent of $\zeta_0$",
                 f"ratio {ratio:.4f} at $y=10^6$", "yes" if abs(ratio - 1) < BALLISTIC_TOL else "no",
                 f"yes if within {100 * BALLISTIC_TOL:g}\\%")


def free_path_claim() -> Claim:
    return Claim("kt.free-path", PART, "Sec.~III", r"free path $l_0=\rho^{-1}\sigma_{cr}$", "not a length",
                 "error", r"a typo in a definition: the code uses"
                          r" $l_0=1/(\rho\sigma_{cr})$, $\sigma_{cr}=2(R_0+R)$ in 2D",
                 PRINTED)


def regime_window(mass=FIG4_MASS, free_path=FIG4_FREE_PATH, tol=REGIME_TOL) -> tuple[float, float]:
    """(lowest F where zeta at GRANULAR_ZETA0 is within ``tol`` of the ballistic law, highest F where
    zeta at COLLOIDAL_ZETA0 is within ``tol`` of zeta0); a window if the first is below the second."""
    F = np.logspace(-4, 8, 2401)
    z_g = kinetic.friction(F, GRANULAR_ZETA0, mass, free_path)
    ball = np.abs(z_g / kinetic.friction_ballistic_limit(F, GRANULAR_ZETA0, mass, free_path) - 1) <= tol
    over = kinetic.friction(F, COLLOIDAL_ZETA0, mass, free_path) / COLLOIDAL_ZETA0 - 1 <= tol
    lo = F[np.argmax(ball)] if ball.any() else np.inf  # ballistic from there on (monotonic)
    hi = F[len(over) - 1 - np.argmax(over[::-1])] if over.any() else 0.0
    return float(lo), float(hi)


def separation_claim() -> Claim:
    lo, hi = regime_window()
    ratio = float(kinetic.friction(SIMULATED_FORCE, COLLOIDAL_ZETA0, FIG4_MASS, FIG4_FREE_PATH) / COLLOIDAL_ZETA0)
    return Claim("kt.separation", PART, "Sec.~III, Fig.~4",
                 r"$\zeta_0=1$ (granular) against 50 (colloidal) separates"
                 r" the square-root rise from a constant friction",
                 f"ballistic at $\\zeta_0=1$ from $F={lo:.2g}$, overdamped at $\\zeta_0=50$ up to $F={hi:.2g}$;"
                 f" at $F={SIMULATED_FORCE:g}$, $\\zeta_0=50$: $\\zeta={ratio:.2g}\\,\\zeta_0$",
                 "yes" if lo < hi else "no",
                 f"$m={FIG4_MASS:g}$, $l_0={FIG4_FREE_PATH:g}$ (Fig.~4's); yes if a window of forces has"
                 f" $\\zeta_0=1$ within {100 * REGIME_TOL:g}\\% of the ballistic law and $\\zeta_0=50$ within"
                 f" {100 * REGIME_TOL:g}\\% of $\\zeta_0$")


def claims(_campaign=None) -> list[Claim]:
    return [collapse_claim(), ballistic_claim(), free_path_claim(), separation_claim()]
