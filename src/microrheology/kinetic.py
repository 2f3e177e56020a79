"""Kinetic theory of a pulled intruder in the low-density, large-force limit (paper Sec. III).

Units: lengths in R_s, masses in m_s, forces in m_s R_s / t^2 (t the simulation time unit),
friction coefficients in m_s / t. Nothing here depends on temperature: the host is cold
compared with the driven intruder.

The paper's model (Eqs. "key" and "key2")
-----------------------------------------
Between collisions the intruder (mass m) accelerates from rest under the pulling force F against
the bare friction zeta0; after a mean collision time t_c it has covered one mean free path l0 and
loses its momentum. With tau_v = m/zeta0 and x = t_c/tau_v these two equations give exactly

    F m / (zeta0^2 l0) = 1 / g(x),        zeta / zeta0 = x / g(x),       g(x) = x - 1 + e^{-x},

so zeta/zeta0 depends on F only through the reduced force y = F m / (zeta0^2 l0) (the collapse
of the paper's Fig. 4 inset). Limits: y -> 0 (overdamped) zeta -> zeta0 [1 + y + ...];
y -> inf (ballistic) zeta -> sqrt(2 m F / l0) + zeta0/3 + ....

Free path: the paper prints l0 = rho^-1 sigma_cr, which is not a length; the code uses the
dimensionally correct l0 = 1 / (rho sigma_cr), with sigma_cr = 2 (R_0 + R) in 2D (the collision
length) and pi (R_0 + R)^2 in 3D.

Beyond the paper: Boltzmann drag on a fast intruder
---------------------------------------------------
A fast intruder (speed V, radius R_0, mass M) in a cold dilute host of species a (number density
n_a, radius R_a, mass m_a, restitution eps) receives the mean collisional force kappa V^2 with

    kappa = (4/3) (1 + eps) sum_a n_a mu_a (R_0 + R_a),     mu_a = M m_a / (M + m_a)     (2D),

from integrating the momentum transfer (1 + eps) mu V cos^2(theta) over impact parameters.
With bare friction, F = zeta0 V + kappa V^2, so zeta/zeta0 = [1 + sqrt(1 + 4 kappa F / zeta0^2)]/2.
The Enskog correction multiplies each n_a by the pair contact value g_0a. This is the project's
own extension (derived in the reproduction report, section on the kinetic theory), not part of the paper.
"""
from __future__ import annotations

import numpy as np

__all__ = [
    "free_path",
    "reduced_force",
    "collision_time",
    "friction",
    "friction_overdamped_limit",
    "friction_ballistic_limit",
    "crossover_force",
    "friction_parametric",
    "boltzmann_kappa",
    "boltzmann_friction",
    "contact_value_jenkins_mancini",
    "scaled_friction",
    "scaled_friction_limit",
    "boltzmann_scaled_friction",
]


# ----------------------------------------------------------------------------- input checks
def _as_numbers(name: str, value) -> np.ndarray:
    """``value`` as a float array; a string or other non-number is named as given (numpy turned
    "abc" into an error about NaN)."""
    if isinstance(value, (str, bytes)) or (isinstance(value, np.ndarray) and value.dtype.kind in "USO"):
        raise ValueError(f"{name} must be a number (or an array of numbers), got {value!r}")
    try:
        return np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number (or an array of numbers), got {value!r}") from None


def _check_nonnegative(name: str, value, *, allow_zero: bool = True) -> np.ndarray:
    arr = _as_numbers(name, value)
    if np.any(np.isnan(arr)):
        raise ValueError(f"{name} must be a number, got {value!r}")
    bad = arr < 0 if allow_zero else arr <= 0
    if np.any(bad):
        rng = "[0, inf)" if allow_zero else "(0, inf)"
        raise ValueError(f"{name} must be in {rng}, got {value!r}")
    if np.any(np.isinf(arr)):
        raise ValueError(f"{name} must be finite, got {value!r}")
    return arr


def _check_force(force) -> np.ndarray:
    arr = _as_numbers("force", force)
    if np.any(np.isnan(arr)):
        raise ValueError(f"force must be a number, got {force!r}")
    if np.any(np.isinf(arr)):
        raise ValueError("force must be finite, got inf")
    return arr


# ----------------------------------------------------------------------------- free path
def free_path(density, intruder_radius=2.0, host_radius=1.0, dimension: int = 2):
    """Mean free path l0 = 1 / sum_a (n_a sigma_cr,a) of the intruder (units of R_s).

    ``density`` is the host number density n (particles per R_s^dimension); ``density`` and
    ``host_radius`` may be equal-length sequences for a mixture (one entry per species).
    sigma_cr = 2 (R_0 + R) in 2D, pi (R_0 + R)^2 in 3D. The paper prints l0 = rho^-1 sigma_cr,
    which has the wrong dimension; this is the kinetic-theory free path 1/(rho sigma_cr).
    """
    n = _check_nonnegative("density", density)
    r0 = _check_nonnegative("intruder_radius", intruder_radius)
    r = _check_nonnegative("host_radius", host_radius)
    if dimension == 2:
        cross = 2.0 * (r0 + r)
    elif dimension == 3:
        cross = np.pi * (r0 + r) ** 2
    else:
        raise ValueError(f"dimension must be 2 or 3, got {dimension!r}")
    total = np.sum(n * cross)
    if total == 0:
        raise ValueError("density must be positive for a finite free path")
    return float(1.0 / total)


# ----------------------------------------------------------------------------- paper's model
def _g(x: np.ndarray) -> np.ndarray:
    """g(x) = x - 1 + exp(-x), without the cancellation at small x (series below x = 0.1)."""
    x = np.asarray(x, dtype=float)
    out = np.empty_like(x)
    small = x < 0.1
    xs = x[small]
    # x^2/2 - x^3/6 + x^4/24 - ... = sum_{k>=2} (-x)^k / k!; 14 terms: error < 0.1^16/16! relative
    term = xs * xs / 2.0
    acc = term.copy()
    for k in range(3, 17):
        term = term * (-xs) / k
        acc += term
    out[small] = acc
    xl = x[~small]
    out[~small] = xl + np.expm1(-xl)
    return out


def _dg(x: np.ndarray) -> np.ndarray:
    return -np.expm1(-x)


def reduced_force(force, bare_friction=1.0, mass=1.0, free_path=1.0):
    """y = |F| m / (zeta0^2 l0), the single variable zeta/zeta0 depends on (inf if zeta0 = 0)."""
    f = np.abs(_check_force(force))
    z0 = _check_nonnegative("bare_friction", bare_friction)
    m = _check_nonnegative("mass", mass, allow_zero=False)
    l0 = _check_nonnegative("free_path", free_path, allow_zero=False)
    with np.errstate(divide="ignore", invalid="ignore"):
        y = f * m / (z0 * z0 * l0)
    return np.where(f == 0, 0.0, y)


def _broadcast_inputs(force, bare_friction, mass, free_path):
    """Validated (y, |F|, zeta0, m, l0), broadcast to one shape."""
    y = reduced_force(force, bare_friction, mass, free_path)
    f = np.abs(np.asarray(force, dtype=float))
    return np.broadcast_arrays(y, f, *(np.asarray(a, dtype=float) for a in (bare_friction, mass, free_path)))


def _solve_x(y: np.ndarray) -> np.ndarray:
    """Solve g(x) = 1/y for x = t_c / tau_v > 0 (y > 0 finite), Newton on log g."""
    c = 1.0 / y
    # asymptotic starts: ballistic x ~ sqrt(2c) (c small), overdamped x ~ c + 1 (c large)
    x = np.where(c < 1.0, np.sqrt(2.0 * c), c + 1.0)
    logc = np.log(c)
    for _ in range(60):
        gx = _g(x)
        step = (np.log(gx) - logc) * gx / _dg(x)
        x_new = x - step
        # keep positive: halve towards zero if Newton overshoots
        x_new = np.where(x_new <= 0, 0.5 * x, x_new)
        done = np.abs(x_new - x) <= 1e-14 * x  # round-off level (limit cycles of ~2e-15 occur)
        x = x_new
        if np.all(done):
            break
    residual = np.abs(np.log(_g(x)) - logc)
    if not np.all(residual < 1e-12):  # pragma: no cover - quadratic convergence from these starts
        raise ArithmeticError(f"collision-time equation did not converge (residual {residual.max():.1e})")
    return x


def collision_time(force, bare_friction=1.0, mass=1.0, free_path=1.0):
    """Mean collision time t_c from paper Eq. (key): l0 = (F/zeta0)[t_c - tau_v(1 - e^{-t_c/tau_v})].

    Units of the time unit (R_s sqrt(m_s/T) in the paper's normalisation). inf at F = 0.
    """
    y, f, z0, m, l0 = _broadcast_inputs(force, bare_friction, mass, free_path)
    out = np.full(y.shape, np.inf)
    ballistic = ((z0 == 0) | np.isinf(y)) & (f > 0)  # y = inf: zeta0^2 underflowed (zeta0 < ~1e-154)
    out[ballistic] = np.sqrt(2.0 * m[ballistic] * l0[ballistic] / f[ballistic])
    regular = (y > 0) & np.isfinite(y)
    if np.any(regular):
        out[regular] = _solve_x(y[regular]) * m[regular] / z0[regular]
    return out[()] if out.ndim == 0 else out


def friction(force, bare_friction=1.0, mass=1.0, free_path=1.0):
    """Friction coefficient zeta = F/<v> of the intruder, exact solution of Eqs. (key, key2).

    Parameters (numpy-broadcast): ``force`` F (any sign; zeta is even in F), ``bare_friction``
    zeta0 >= 0, ``mass`` m > 0 of the intruder, ``free_path`` l0 > 0. Returns zeta in units of
    m_s / t. At F = 0 the limit zeta0 is returned; for zeta0 = 0 the ballistic law
    sqrt(2 m |F| / l0). Relative accuracy better than 1e-12 over y = F m/(zeta0^2 l0) in
    [1e-8, 1e8] (tested against a 50-digit evaluation).
    """
    y, f, z0, m, l0 = _broadcast_inputs(force, bare_friction, mass, free_path)
    out = np.array(z0, dtype=float, copy=True)  # F = 0 limit
    ballistic = ((z0 == 0) | np.isinf(y)) & (f > 0)  # y = inf: zeta0^2 underflowed (zeta0 < ~1e-154)
    out[ballistic] = np.sqrt(2.0 * m[ballistic] * f[ballistic] / l0[ballistic])
    regular = (y > 0) & np.isfinite(y)
    if np.any(regular):
        x = _solve_x(y[regular])
        out[regular] = z0[regular] * x / _g(x)
    return out[()] if out.ndim == 0 else out


def friction_parametric(x):
    """The exact curve in parametric form: (y, zeta/zeta0) for x = t_c/tau_v > 0."""
    x = _check_nonnegative("x", x, allow_zero=False)
    gx = _g(np.atleast_1d(x))
    y, ratio = 1.0 / gx, np.atleast_1d(x) / gx
    return (y[0], ratio[0]) if np.ndim(x) == 0 else (y, ratio)


def friction_overdamped_limit(force, bare_friction=1.0, mass=1.0, free_path=1.0):
    """Overdamped limit t_c >> m/zeta0 (F/zeta0^2 << l0/m): zeta = zeta0."""
    _check_force(force)
    z0 = _check_nonnegative("bare_friction", bare_friction)
    _check_nonnegative("mass", mass, allow_zero=False)
    _check_nonnegative("free_path", free_path, allow_zero=False)
    return np.broadcast_to(z0, np.broadcast(np.asarray(force), z0).shape).astype(float)[()]


def friction_ballistic_limit(force, bare_friction=1.0, mass=1.0, free_path=1.0):
    """Ballistic limit t_c << m/zeta0 (F/zeta0^2 >> 2 l0/m): zeta = sqrt(2 m |F| / l0)."""
    f = np.abs(_check_force(force))
    z0 = _check_nonnegative("bare_friction", bare_friction)
    m = _check_nonnegative("mass", mass, allow_zero=False)
    l0 = _check_nonnegative("free_path", free_path, allow_zero=False)
    return (np.sqrt(2.0 * m * f / l0) + 0.0 * z0)[()]


def crossover_force(bare_friction=1.0, mass=1.0, free_path=1.0):
    """Force at which the two limits meet, zeta0 = sqrt(2 m F / l0): F_x = zeta0^2 l0 / (2 m)."""
    z0 = _check_nonnegative("bare_friction", bare_friction)
    m = _check_nonnegative("mass", mass, allow_zero=False)
    l0 = _check_nonnegative("free_path", free_path, allow_zero=False)
    return (z0 * z0 * l0 / (2.0 * m))[()]


# ----------------------------------------------------------------------------- Boltzmann drag
def contact_value_jenkins_mancini(packing_fraction, diameter_i, diameter_j, mean_diameter,
                                  mean_diameter_squared):
    """Pair contact value g_ij of a 2D hard-disk mixture (Jenkins & Mancini):

    g_ij = 1/(1 - phi) + (9/16) phi/(1 - phi)^2 (sigma_i sigma_j / sigma_ij) <sigma>/<sigma^2>,
    sigma_ij = (sigma_i + sigma_j)/2, averages over the number fractions. Diameters in R_s.
    """
    phi = float(packing_fraction)
    if not 0.0 <= phi < 1.0 or np.isnan(phi):
        raise ValueError(f"packing_fraction must be in [0, 1), got {packing_fraction!r}")
    si = _check_nonnegative("diameter_i", diameter_i, allow_zero=False)
    sj = _check_nonnegative("diameter_j", diameter_j, allow_zero=False)
    sij = 0.5 * (si + sj)
    return (1.0 / (1.0 - phi) + (9.0 / 16.0) * phi / (1.0 - phi) ** 2
            * (si * sj / sij) * mean_diameter / mean_diameter_squared)


def boltzmann_kappa(densities, host_radii, host_masses, intruder_radius=2.0, intruder_mass=4.0,
                    restitution=1.0, contact_values=1.0):
    """Quadratic drag coefficient kappa of F_coll = kappa V^2 for a fast intruder in a cold 2D host.

    kappa = (4/3)(1 + eps) sum_a chi_a n_a mu_a (R_0 + R_a), mu_a = M m_a/(M + m_a), with
    ``contact_values`` chi_a = 1 (Boltzmann) or the Enskog contact values g_0a. Per-species
    arguments may be scalars or equal-length sequences. Units: m_s / R_s.
    """
    n = _check_nonnegative("densities", densities)
    r = _check_nonnegative("host_radii", host_radii)
    m = _check_nonnegative("host_masses", host_masses, allow_zero=False)
    r0 = _check_nonnegative("intruder_radius", intruder_radius)
    big_m = _check_nonnegative("intruder_mass", intruder_mass, allow_zero=False)
    eps = float(restitution)
    if not 0.0 <= eps <= 1.0 or np.isnan(eps):
        raise ValueError(f"restitution must be in [0, 1], got {restitution!r}")
    chi = _check_nonnegative("contact_values", contact_values)
    mu = big_m * m / (big_m + m)
    return float((4.0 / 3.0) * (1.0 + eps) * np.sum(chi * n * mu * (r0 + r)))


def boltzmann_friction(force, kappa, bare_friction=1.0):
    """Friction zeta = F/V from F = zeta0 V + kappa V^2: zeta = [zeta0 + sqrt(zeta0^2 + 4 kappa |F|)]/2."""
    f = np.abs(_check_force(force))
    k = _check_nonnegative("kappa", kappa)
    z0 = _check_nonnegative("bare_friction", bare_friction)
    return (0.5 * (z0 + np.sqrt(z0 * z0 + 4.0 * k * f)))[()]


# ----------------------------------------------------------------------------- the ballistic scaling
def scaled_friction(x, mass=1.0, free_path=1.0):
    """Phi(x) = zeta / sqrt(F) of the paper's model at x = zeta0 / sqrt(F) (units R_s = m_s = 1):
    the model depends on F and zeta0 only through y = m / (x^2 l0), so zeta(F, zeta0) =
    sqrt(F) Phi(zeta0 / sqrt(F)) exactly and Phi(x) = zeta(F = 1, zeta0 = x). Phi(0) =
    sqrt(2 m / l0) (``scaled_friction_limit``), Phi(x) = Phi(0) + x/3 + ... at small x."""
    return friction(1.0, _check_nonnegative("x", x), mass, free_path)


def scaled_friction_limit(mass=1.0, free_path=1.0):
    """Phi(0) of the paper's model: the ballistic limit zeta = sqrt(2 m F / l0) over sqrt(F)."""
    m = _check_nonnegative("mass", mass, allow_zero=False)
    l0 = _check_nonnegative("free_path", free_path, allow_zero=False)
    return np.sqrt(2.0 * m / l0)[()]


def boltzmann_scaled_friction(x, kappa):
    """Phi(x) = zeta / sqrt(F) of the Boltzmann (Enskog) drag F = zeta0 V + kappa V^2 at
    x = zeta0 / sqrt(F): [x + sqrt(x^2 + 4 kappa)] / 2, exact; Phi(0) = sqrt(kappa), then + x/2."""
    return boltzmann_friction(1.0, kappa, _check_nonnegative("x", x))
