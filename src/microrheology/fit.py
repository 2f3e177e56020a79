"""Fit the schematic probe correlator to simulated intruder correlators (paper Sec. II B).

The paper fits (v_A, sigma) of the schematic model to the simulated phi_s(t) of the intruder at
F_ex = 1 and 250, with the model's time unit taken equal to the simulation's. We fit

    Re phi_s^sim(q, t_k; F) ~ Re phi_s^model(t_k / s; v_A, sigma, F)      for every F given,

by least squares over log-spaced lag times, with parameters (v_A, sigma) (``time_scale=False``,
s = 1: the paper's choice) or (v_A, sigma, s) (``time_scale=True``: a free factor between
model and simulation time, reported separately). v_A is fitted in log, s in log; sigma is
bounded to the liquid side (-0.9 <= sigma <= -1e-5) like the paper's fits. A parameter set for
which the model diverges (``DivergenceError``) gets residuals of 2 (|phi_s| <= 1 cannot be
further away), so the optimiser is pushed back.

Uncertainties come from the Gauss-Newton covariance s^2 (J^T J)^-1 with the residual variance
s^2; the residuals of a correlator are correlated in time, so these are lower bounds. A bootstrap
over independent simulation seeds (``bootstrap``) is the honest error bar when seeds are given.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Mapping, Sequence

import numpy as np
from scipy import optimize

from microrheology import mct
from microrheology.mct.equations import FIGURE_CLOSURE, FIGURE_FORMULATION, check_closure, check_formulation
from microrheology.campaign.plan import CORRELATOR_FORCES, RESTITUTIONS
from microrheology.campaign.point import PACKING_FRACTION

SIGMA_BOUNDS = (-0.9, -1e-5)
V_A_BOUNDS = (1.0, 1e4)
TIME_SCALE_BOUNDS = (1e-7, 1e3)


@dataclass
class CorrelatorFit:
    v_A: float
    sigma: float
    time_scale: float
    v_A_error: float
    sigma_error: float
    time_scale_error: float
    rms: float  # root-mean-square residual over all points
    rms_by_force: dict = field(default_factory=dict)
    fitted_time_scale: bool = False
    closure: str = FIGURE_CLOSURE
    formulation: str = FIGURE_FORMULATION
    evaluations: int = 0
    success: bool = True
    message: str = ""

    def as_dict(self) -> dict:
        return {k: getattr(self, k) for k in self.__dataclass_fields__}


def _host_cache(size: int = 64):
    """``host_at(sigma)``: host solutions memoised by the exact sigma (solve_probe insists on it)."""
    hosts: dict[float, mct.HostSolution] = {}

    def host_at(sigma: float) -> mct.HostSolution:
        if sigma not in hosts:
            if len(hosts) >= size:
                hosts.clear()
            hosts[sigma] = mct.solve_host(sigma)
        return hosts[sigma]

    return host_at


def model_correlator(times, force, v_A, sigma, *, time_scale=1.0, closure=FIGURE_CLOSURE,
                     formulation=FIGURE_FORMULATION, host=None) -> np.ndarray:
    """Re phi_s of the model at simulation times ``times`` (model time = times / time_scale)."""
    sol = mct.solve_probe(sigma, v_A, force, closure, formulation, host=host)
    tm = np.asarray(times, float) / time_scale
    t, re = sol.t, sol.phi_s.real
    # phi_s(0) = 1: prepend t = 0 for times below the first grid point; beyond t_max it has decayed
    return np.interp(tm, np.concatenate(([0.0], t)), np.concatenate(([1.0], re)), right=re[-1])


def _check_data(data: Mapping[float, tuple[np.ndarray, np.ndarray]]):
    if not data:
        raise ValueError("data must map at least one force to (times, Re phi_s)")
    out = {}
    for force, (t, y) in data.items():
        t, y = np.asarray(t, float), np.asarray(y, float)
        if t.shape != y.shape or t.ndim != 1 or t.size < 3:
            raise ValueError(f"data[{force}] must be two equal 1-d arrays of >= 3 points")
        if not (np.all(np.isfinite(t)) and np.all(np.isfinite(y))) or np.any(t <= 0):
            raise ValueError(f"data[{force}]: times must be positive and values finite")
        out[float(force)] = (t, y)
    return out


def _half_time(t, y):
    """First time at which y drops below 1/2 (log-interpolated), nan if never."""
    below = np.nonzero(y < 0.5)[0]
    if below.size == 0 or below[0] == 0:
        return math.nan
    k = below[0]
    a, b = y[k - 1], y[k]
    frac = (a - 0.5) / (a - b)
    return float(math.exp(math.log(t[k - 1]) + frac * (math.log(t[k]) - math.log(t[k - 1]))))


def _guess_time_scale(data, v_A, sigma, closure, formulation) -> float:
    """Start value of s: ratio of the half-decay times of simulation and model (median over forces)."""
    ratios = []
    host = mct.solve_host(sigma)
    for force, (t, y) in data.items():
        t_sim = _half_time(t, y)
        sol = mct.solve_probe(sigma, v_A, force, closure, formulation, host=host) if math.isfinite(t_sim) else None
        if sol is not None:
            t_mod = _half_time(sol.t, sol.phi_s.real)
            if math.isfinite(t_mod) and t_mod > 0:
                ratios.append(t_sim / t_mod)
    if not ratios:
        return 1.0
    return float(np.clip(np.exp(np.median(np.log(ratios))), *TIME_SCALE_BOUNDS))


def _start(data, p0, time_scale: bool, closure: str, formulation: str) -> tuple[list, list, list]:
    """(x0, lower, upper): the checked start values and bounds of a correlator fit, in the fit's
    variables (ln v_A, sigma[, ln s])."""
    check_closure(closure)
    check_formulation(formulation)
    v0, s0 = float(p0[0]), float(p0[1])
    if not V_A_BOUNDS[0] <= v0 <= V_A_BOUNDS[1]:
        raise ValueError(f"p0 v_A must be in {V_A_BOUNDS}, got {v0}")
    if not SIGMA_BOUNDS[0] <= s0 <= SIGMA_BOUNDS[1]:
        raise ValueError(f"p0 sigma must be in {SIGMA_BOUNDS}, got {s0}")
    if time_scale:
        scale0 = float(p0[2]) if len(p0) > 2 else _guess_time_scale(data, v0, s0, closure, formulation)
        if not TIME_SCALE_BOUNDS[0] <= scale0 <= TIME_SCALE_BOUNDS[1]:
            raise ValueError(f"p0 time scale must be in {TIME_SCALE_BOUNDS}, got {scale0}")
    x0 = [math.log(v0), s0] + ([math.log(scale0)] if time_scale else [])
    lo = [math.log(V_A_BOUNDS[0]), SIGMA_BOUNDS[0]] + ([math.log(TIME_SCALE_BOUNDS[0])] if time_scale else [])
    hi = [math.log(V_A_BOUNDS[1]), SIGMA_BOUNDS[1]] + ([math.log(TIME_SCALE_BOUNDS[1])] if time_scale else [])
    return x0, lo, hi


def fit_correlators(data: Mapping[float, tuple[np.ndarray, np.ndarray]], *, p0=(200.0, -0.05),
                    time_scale: bool = False, closure: str = FIGURE_CLOSURE,
                    formulation: str = FIGURE_FORMULATION, weights: Mapping[float, float] | None = None
                    ) -> CorrelatorFit:
    """Least-squares fit of (v_A, sigma[, s]) to ``data = {F: (times, Re phi_s)}``.

    ``p0`` = (v_A, sigma[, s]) start values; ``weights`` = {F: w} multiplies each force's residuals.
    """
    data = _check_data(data)
    x0, lo, hi = _start(data, p0, time_scale, closure, formulation)
    w = {f: (1.0 if weights is None else float(weights.get(f, 1.0))) for f in data}
    host_at = _host_cache()
    n_eval = [0]

    def unpack(x):
        return math.exp(x[0]), float(x[1]), (math.exp(x[2]) if time_scale else 1.0)

    def residuals(x):
        n_eval[0] += 1
        v_A, sigma, s = unpack(x)
        host = host_at(sigma)
        parts = []
        for force, (t, y) in data.items():
            try:
                model = model_correlator(t, force, v_A, sigma, time_scale=s, closure=closure,
                                         formulation=formulation, host=host)
                parts.append(w[force] * (model - y))
            except mct.DivergenceError:
                parts.append(np.full(t.size, 2.0 * w[force]))
        return np.concatenate(parts)

    res = optimize.least_squares(residuals, x0, bounds=(lo, hi), x_scale="jac", diff_step=1e-4,
                                 xtol=1e-8, ftol=1e-10, max_nfev=400)
    v_A, sigma, s = unpack(res.x)
    r = res.fun
    dof = max(r.size - res.x.size, 1)
    s2 = float(r @ r) / dof
    try:
        cov = np.linalg.inv(res.jac.T @ res.jac) * s2
        err = np.sqrt(np.clip(np.diag(cov), 0, None))
    except np.linalg.LinAlgError:
        err = np.full(res.x.size, np.nan)
    rms_by_force, i = {}, 0
    for force, (t, _) in data.items():
        rms_by_force[force] = float(np.sqrt(np.mean((r[i:i + t.size] / w[force]) ** 2)))
        i += t.size
    return CorrelatorFit(
        v_A=v_A, sigma=sigma, time_scale=s,
        v_A_error=float(v_A * err[0]), sigma_error=float(err[1]),
        time_scale_error=float(s * err[2]) if time_scale else 0.0,
        rms=float(np.sqrt(np.mean(r**2))), rms_by_force=rms_by_force, fitted_time_scale=time_scale,
        closure=closure, formulation=formulation, evaluations=n_eval[0], success=bool(res.success),
        message=str(res.message))


def bootstrap(datasets: Sequence[Mapping[float, tuple[np.ndarray, np.ndarray]]], *, resamples: int = 20,
              seed: int = 0, **fit_kwargs) -> dict:
    """Bootstrap over independent runs: refit the seed-averaged data of resampled seed sets.

    ``datasets`` is one ``{F: (times, Re phi_s)}`` per simulation seed (same times). Returns the
    standard deviations of v_A, sigma (and s) over the resamples, with the resampled fits.
    """
    if len(datasets) < 2:
        raise ValueError("bootstrap needs datasets from at least 2 seeds")
    rng = np.random.default_rng(seed)
    fits = []
    for _ in range(resamples):
        pick = rng.integers(0, len(datasets), len(datasets))
        avg = {f: (datasets[0][f][0], np.mean([datasets[j][f][1] for j in pick], axis=0))
               for f in datasets[0]}
        fits.append(fit_correlators(avg, **fit_kwargs))
    arr = np.array([[f.v_A, f.sigma, f.time_scale] for f in fits])
    return {"v_A_std": float(arr[:, 0].std(ddof=1)), "sigma_std": float(arr[:, 1].std(ddof=1)),
            "time_scale_std": float(arr[:, 2].std(ddof=1)), "fits": fits}


# ----------------------------------------------------------------------------- campaign data
Q_ALONG_FORCE = (math.pi, 0.0)  # |q| = 2 pi / (2 R_s), along F: the correlator the fits use


def load_correlators(path, restitution: float, forces=CORRELATOR_FORCES, q=Q_ALONG_FORCE,
                     packing_fraction: float = PACKING_FRACTION, bare_friction: float | None = None):
    """``{F: (times, Re phi_s, Im phi_s)}`` from a ``correlators.csv`` of the campaign."""
    import csv

    rows = list(csv.DictReader(open(path)))
    out = {}
    for force in forces:
        sel = [r for r in rows
               if math.isclose(float(r["restitution"]), restitution)
               and math.isclose(float(r["packing_fraction"]), packing_fraction)
               and math.isclose(float(r["force"]), force)
               and math.isclose(float(r["qx"]), q[0], abs_tol=1e-9)
               and math.isclose(float(r["qy"]), q[1], abs_tol=1e-9)]
        if not sel:
            raise ValueError(f"no correlator for restitution={restitution}, force={force}, q={q} in {path}")
        sel.sort(key=lambda r: float(r["time"]))
        out[force] = tuple(np.array([float(r[k]) for r in sel]) for k in ("time", "re_phi_s", "im_phi_s"))
    return out


#: the paper's fitted (v_A, sigma) per restitution (Sec. II B)
PAPER_PARAMETERS = {0.9: (200.0, -0.05), 0.7: (300.0, -0.09), 0.1: (600.0, -0.13)}
Q_PERPENDICULAR = (0.0, math.pi)


def campaign_fits(path, restitutions=RESTITUTIONS, forces=CORRELATOR_FORCES) -> dict:
    """The fits reported for the campaign, per restitution (start values: the paper's).

    ``"two-parameter"``: (v_A, sigma), model time = simulation time (the paper's procedure), on
    Re phi_s at q = pi along F; ``"time-scale"``: (v_A, sigma, s) on the same data;
    ``"perpendicular"``: (v_A, sigma) on Re phi_s at q = pi perpendicular to F (no drift phase).
    Restitutions without correlators in ``path`` are skipped (with a message).
    """
    out = {}
    for eps in restitutions:
        p0 = PAPER_PARAMETERS.get(eps, (200.0, -0.05))
        try:
            par = load_correlators(path, eps, forces, Q_ALONG_FORCE)
        except ValueError as exc:  # that restitution has not been simulated (yet): say so, go on
            print(f"campaign_fits: skipping restitution {eps}: {exc}")
            continue
        perp = load_correlators(path, eps, forces, Q_PERPENDICULAR)
        data = {f: (t, re) for f, (t, re, _) in par.items()}
        out[eps] = {
            "two-parameter": fit_correlators(data, p0=p0),
            "time-scale": fit_correlators(data, p0=p0, time_scale=True),
            "perpendicular": fit_correlators({f: (t, re) for f, (t, re, _) in perp.items()}, p0=p0),
        }
    return out


@dataclass
class FrictionFit:
    v_A: float
    sigma: float
    v_A_error: float
    sigma_error: float
    chi2_per_dof: float
    forces: np.ndarray
    model: np.ndarray
    closure: str = FIGURE_CLOSURE
    formulation: str = FIGURE_FORMULATION


def fit_friction(forces, friction, friction_error, *, p0=(200.0, -0.05), closure: str = FIGURE_CLOSURE,
                 formulation: str = FIGURE_FORMULATION, relative_error_floor: float = 0.1) -> FrictionFit:
    """Fit (v_A, sigma) of the model's zeta/zeta0 to simulated frictions (weighted, in log zeta).

    Points are weighted by their relative error, floored at ``relative_error_floor`` (default 10
    percent: the model is schematic, and with the bare statistical errors of 0.5 percent at large
    forces the fit ignores the plateau and thinning regime entirely; the floor is a choice, and
    chi2/dof is reported with it); points whose
    relative error exceeds 1 carry almost no weight. Diverged model points count as a miss of 10
    (in log zeta).
    """
    F = np.asarray(forces, float)
    z = np.asarray(friction, float)
    dz = np.asarray(friction_error, float)
    if not (F.shape == z.shape == dz.shape) or F.ndim != 1 or F.size < 3:
        raise ValueError("forces, friction, friction_error must be equal 1-d arrays of >= 3 points")
    if not (np.all(np.isfinite(F)) and np.all(z > 0) and np.all(dz >= 0)):
        raise ValueError("friction must be positive and friction_error non-negative and finite")
    sig = np.maximum(dz / z, relative_error_floor)
    host_at = _host_cache()

    def model(v_A, sigma):
        out, _ = mct.friction_curve(sigma, v_A, F, closure, formulation, host=host_at(sigma), return_status=True)
        return out

    def residuals(x):
        m = model(math.exp(x[0]), float(x[1]))
        r = (np.log(np.where(np.isfinite(m), m, 1.0)) - np.log(z)) / sig
        return np.where(np.isfinite(m), r, 10.0 / sig)

    x0 = [math.log(p0[0]), p0[1]]
    lo = [math.log(V_A_BOUNDS[0]), SIGMA_BOUNDS[0]]
    hi = [math.log(V_A_BOUNDS[1]), SIGMA_BOUNDS[1]]
    res = optimize.least_squares(residuals, x0, bounds=(lo, hi), x_scale="jac", diff_step=1e-4, max_nfev=300)
    dof = max(F.size - 2, 1)
    chi2 = float(res.fun @ res.fun) / dof
    try:
        err = np.sqrt(np.diag(np.linalg.inv(res.jac.T @ res.jac)) * max(chi2, 1.0))
    except np.linalg.LinAlgError:
        err = np.full(2, np.nan)
    v_A, sigma = math.exp(res.x[0]), float(res.x[1])
    return FrictionFit(v_A, sigma, v_A * float(err[0]), float(err[1]), chi2, F, model(v_A, sigma),
                       closure, formulation)
