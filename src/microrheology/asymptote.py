"""The large-force law as an asymptote: zeta = sqrt(F) Phi(x), x = zeta0 / sqrt(F) (physics notes Sec. 7).

Once the intruder is much faster than the host's thermal speed the driving temperature drops out;
hard disks pulled by F against the bare friction zeta0 then have one dimensionless group left
(units R_s = m_s = 1), so Phi = zeta / sqrt(F) is a function of x alone (and of phi, eps), and
  * the local exponent d ln zeta / d ln F = 1/2 - a/2 with a = d ln Phi / d ln x (``local_exponents``);
  * zeta ~ sqrt(F) as F -> infinity exactly when Phi(0) is finite and nonzero (``phi0_estimate``).

``collapse_points`` maps the stationary tilted friction-table rows onto (x, Phi) per box, in the lab
frame (the paper's F/<v>) and relative to the host's drift u = (F/zeta0 - V)/(N - 1)
(``drift.host_velocity``; it is ~V zeta / (zeta0 N), 4.5 % of V at zeta0 = 0.125, F = 5000,
N = 16000); ``limit_points`` does it for the N -> infinity limits (``large_force.limit_estimate``),
where the drift has gone (u -> 0 as 1/N). Points where the driving still matters, intruder speed
V < ``MIN_SPEED_RATIO`` times the host's thermal speed sqrt(T / m_s), are kept but flagged
``driven`` and left out of the spread and the fits. ``kinetic_phi0`` gives Phi(0) of the paper's
kinetic theory and of the Boltzmann / Enskog drag.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from microrheology import drift, kinetic, large_force, track

#: the scaling needs V >> the host's thermal speed: at V = 10 sqrt(T/m_s) the thermal motion's
#: correction to the drag of a fast intruder, ~(thermal speed / V)^2, is ~1 %, the size of the errors
MIN_SPEED_RATIO = 10.0


def scaling_variables(force, friction, error, bare_friction):
    """(x, Phi, dPhi) = (zeta0 / sqrt(F), zeta / sqrt(F), dzeta / sqrt(F)), elementwise."""
    f, z, e, z0 = (np.asarray(a, float) for a in (force, friction, error, bare_friction))
    if np.any(f <= 0) or np.any(z0 <= 0):
        raise ValueError("force and bare_friction must be > 0")
    r = np.sqrt(f)
    return z0 / r, z / r, e / r


def _point(force, z0, n, zeta, err, temperature, host_frame=math.nan, host_frame_error=math.nan, **extra):
    x, phi, dphi = (float(v) for v in scaling_variables(force, zeta, err, z0))
    speed_ratio = (force / zeta) / math.sqrt(temperature) if temperature > 0 else math.nan
    return {"force": force, "bare_friction": z0, "particles": n, "x": x, "phi": phi, "phi_error": dphi,
            "phi_host_frame": host_frame / math.sqrt(force),
            "phi_host_frame_error": host_frame_error / math.sqrt(force),
            "speed_ratio": speed_ratio, "driven": not speed_ratio >= MIN_SPEED_RATIO, **extra}


def collapse_points(rows: Sequence, packing_fraction: float = 0.8, restitution: float = 0.9,
                    slope: float = track.GOLDEN_SLOPE) -> list[dict]:
    """Every stationary friction-table row pulled along ``slope`` at (phi, eps), all F, zeta0 and N,
    as a point of the collapse: ``x``, ``phi`` (lab frame) and ``phi_host_frame`` with errors,
    ``drift_fraction`` u / V, ``speed_ratio`` V / sqrt(T) and ``driven`` (speed ratio below
    ``MIN_SPEED_RATIO``), ``driving_share`` T_dr / T (the box's heating, a finite-N effect, scales
    with F at fixed x and N only where the driving's share of the host temperature is small: per
    box the collapse is exact only there); sorted by (N, F, x)."""
    out = []
    for r in rows:
        if not (math.isclose(r["packing_fraction"], packing_fraction) and math.isclose(r["restitution"], restitution)
                and math.isclose(r["pull_slope"], slope) and r["stationary"] is True and r["friction"] > 0):
            continue
        v = r["force"] / r["friction"]
        u = drift.host_velocity(r["force"], v, r["particles"], r["bare_friction"])
        out.append(_point(r["force"], r["bare_friction"], r["particles"], r["friction"], r["friction_error"],
                          r["temperature"], r["friction_host_frame"], r["friction_host_frame_error"],
                          drift_fraction=u / v, driving_share=r["driving_temperature"] / r["temperature"]))
    return sorted(out, key=lambda p: (p["particles"], p["force"], p["x"]))


def limit_points(rows: Sequence, packing_fraction: float = 0.8, restitution: float = 0.9,
                 slope: float = track.GOLDEN_SLOPE, min_particles: int = 4000) -> list[dict]:
    """The N -> infinity limits (``large_force.limit_table`` of the stationary rows at each zeta0,
    ``large_force.limit_estimate``) as points of the collapse: ``phi_error`` the total error
    (statistical and systematic), ``phi_stat``, ``phi_sys``, ``justified`` (the limit rule's
    verdict) and ``sizes``; ``speed_ratio`` from the largest box. Sorted by x."""
    stat = [r for r in rows if r["stationary"] is True]
    out = []
    for z0 in sorted({r["bare_friction"] for r in stat}):
        for t in large_force.limit_table(stat, restitution, packing_fraction, z0, min_particles, 0.0, slope):
            est = t["estimate"]
            if est is None:
                continue
            k = int(np.argmax(t["sizes"]))
            out.append(_point(t["force"], z0, math.inf, est.value, est.total, float(t["temperature"][k]),
                              phi_stat=est.stat / math.sqrt(t["force"]), phi_sys=est.sys / math.sqrt(t["force"]),
                              justified=t["justified"] is not None, sizes=est.sizes, failing=est.failing))
            out[-1]["speed_ratio"] = (t["force"] / t["friction"][k]) / math.sqrt(t["temperature"][k])
            out[-1]["driven"] = not out[-1]["speed_ratio"] >= MIN_SPEED_RATIO
    return sorted(out, key=lambda p: p["x"])


def equal_x_pairs(points: Sequence[dict], rtol: float = 1e-9) -> list[dict]:
    """Pairs of points of one box size (N) at the same x from different forces (e.g. F, zeta0 and
    4F, 2 zeta0: zeta(4F, 2 zeta0) = 2 zeta(F, zeta0) if the scaling holds): both Phi, the
    difference (larger F minus smaller) and its z."""
    out = []
    for i, a in enumerate(points):
        for b in points[i + 1:]:
            if (a["particles"] == b["particles"] and a["force"] != b["force"]
                    and math.isclose(a["x"], b["x"], rel_tol=rtol)):
                lo, hi = sorted((a, b), key=lambda p: p["force"])
                d, e = hi["phi"] - lo["phi"], math.hypot(hi["phi_error"], lo["phi_error"])
                out.append({"x": lo["x"], "particles": lo["particles"], "forces": (lo["force"], hi["force"]),
                            "phi": (lo["phi"], hi["phi"]), "difference": d, "error": e,
                            "z": d / e if e > 0 else math.nan})
    return out


@dataclass(frozen=True)
class FormFit:
    """A weighted least-squares fit of Phi(x): ``form`` (a key of ``FORMS``), its parameters and
    covariance, chi^2, dof, p-value and Phi(0) with its error (0 and 0 for the power law)."""

    form: str
    params: tuple
    cov: np.ndarray
    chi2: float
    dof: int
    p: float
    phi0: float
    phi0_error: float


#: the fit forms of Phi(x): "linear" Phi0 + c x (the bare friction adds zeta0 V to the collisional
#: drag, so Phi's first correction is linear in x: + x/3 in the paper's model, + x/2 for the
#: Boltzmann drag); "quadratic" and "sqrt" the second forms for the systematic error; "power"
#: A x^a, the alternative without a finite limit (Phi(0) = 0), fitted as ln Phi = ln A + a ln x
FORMS = ("linear", "quadratic", "sqrt", "power")
#: the second forms whose spread from "linear" is Phi(0)'s systematic error
SECOND_FORMS = ("quadratic", "sqrt")


def _check_points(x, phi, dphi):
    x, phi, dphi = (np.asarray(a, float) for a in (x, phi, dphi))
    if not (x.ndim == 1 and x.shape == phi.shape == dphi.shape):
        raise ValueError("x, phi and phi_error must be 1-d sequences of one length")
    if np.any(x <= 0) or np.any(phi <= 0) or np.any(dphi <= 0) or not np.all(np.isfinite(np.r_[x, phi, dphi])):
        raise ValueError("x, phi and phi_error must be finite and > 0")
    return x, phi, dphi


def fit_form(x, phi, dphi, form: str) -> FormFit:
    """``FormFit`` of one of ``FORMS`` to the points (x, Phi +- dPhi); needs more points than
    parameters (dof >= 1)."""
    from scipy import stats

    x, phi, dphi = _check_points(x, phi, dphi)
    design = {"linear": lambda: [np.ones_like(x), x], "quadratic": lambda: [np.ones_like(x), x, x * x],
              "sqrt": lambda: [np.ones_like(x), np.sqrt(x)], "power": lambda: [np.ones_like(x), np.log(x)]}
    if form not in design:
        raise ValueError(f"form must be one of {FORMS}, got {form!r}")
    a = np.column_stack(design[form]())
    y, dy = (np.log(phi), dphi / phi) if form == "power" else (phi, dphi)
    dof = x.size - a.shape[1]
    if dof < 1:
        raise ValueError(f"form {form!r} needs at least {a.shape[1] + 1} points, got {x.size}")
    w = 1.0 / dy**2
    cov = np.linalg.inv(a.T @ (a * w[:, None]))
    params = cov @ (a.T @ (w * y))
    chi2 = float(np.sum(w * (y - a @ params) ** 2))
    p = float(stats.chi2.sf(chi2, dof))
    phi0, e0 = (0.0, 0.0) if form == "power" else (float(params[0]), math.sqrt(cov[0, 0]))
    return FormFit(form, tuple(float(v) for v in params), cov, chi2, dof, p, phi0, e0)


#: a fit whose chi^2 p-value is below this fails (1 %, as the N -> infinity forms: ``large_force.FORM_P_MIN``)
FORM_P_MIN = large_force.FORM_P_MIN


@dataclass(frozen=True)
class Phi0Estimate:
    """Phi(0) from the "linear" form (``value``, ``stat``); the systematic error ``sys`` = the
    largest distance of a second form's Phi(0) from it, over the second forms that pass their
    chi^2 test (``failing`` names those that do not, ``unfitted`` those with too few points for
    dof >= 1; ``sys_all`` counts the failing too); where no second form passes, ``sys`` is
    ``sys_all`` (``sys_from_failing``): with one form left the spread is unmeasured, not zero;
    ``total``; every fit in ``fits``;
    ``power_delta_chi2`` = chi^2(power) - chi^2(linear) (both have two parameters: > 0 favours the
    finite Phi(0)); ``residuals``: each point's (Phi - linear fit) / dPhi, in the order given."""

    value: float
    stat: float
    sys: float
    fits: dict
    power_delta_chi2: float
    failing: tuple
    sys_all: float
    unfitted: tuple = ()
    sys_from_failing: bool = False
    residuals: tuple = ()

    @property
    def total(self) -> float:
        return math.hypot(self.stat, self.sys)

    @property
    def valid(self) -> bool:
        """The central ("linear") form passes its chi^2 test: otherwise Phi(0) means nothing."""
        return self.fits["linear"].p >= FORM_P_MIN


#: the parameters of each form (a fit needs one point more)
FORM_PARAMETERS = {"linear": 2, "quadratic": 3, "sqrt": 2, "power": 2}


def phi0_estimate(x, phi, dphi) -> Phi0Estimate:
    """``Phi0Estimate`` from the points (x, Phi +- dPhi): at least 3 (the quadratic form, which
    needs 4, is then ``unfitted``)."""
    x, phi, dphi = _check_points(x, phi, dphi)
    n = x.size
    if n < 3:
        raise ValueError(f"phi0_estimate needs at least 3 points, got {n}")
    unfitted = tuple(f for f in FORMS if FORM_PARAMETERS[f] >= n)
    fits = {f: fit_form(x, phi, dphi, f) for f in FORMS if f not in unfitted}
    c = fits["linear"]
    second = [f for f in SECOND_FORMS if f in fits]
    failing = tuple(f for f in second if fits[f].p < FORM_P_MIN)
    dist = {f: abs(fits[f].phi0 - c.phi0) for f in second}
    passing = [dist[f] for f in second if f not in failing]
    sys_all = max(dist.values(), default=0.0)
    residuals = tuple(float(r) for r in (phi - c.params[0] - c.params[1] * x) / dphi)
    return Phi0Estimate(c.phi0, c.phi0_error, max(passing) if passing else sys_all, fits,
                        fits["power"].chi2 - c.chi2, failing, sys_all, unfitted, sys_from_failing=not passing,
                        residuals=residuals)


def local_exponents(points: Sequence[dict]) -> list[dict]:
    """a = d ln Phi / d ln x between neighbouring points in x of each series of one box size and
    force (the zeta0 ladder; limits: one series per force), and the local exponent
    d ln zeta / d ln F = 1/2 - a/2 there, with errors (independent points): dicts with
    ``particles``, ``force``, ``x`` (geometric mean), ``a``, ``a_error``, ``exponent``,
    ``exponent_error``. Driven points are left out."""
    series: dict[tuple, list[dict]] = {}
    for p in points:
        if not p["driven"]:
            series.setdefault((p["particles"], p["force"]), []).append(p)
    out = []
    for (n, f), pts in sorted(series.items()):
        pts = sorted(pts, key=lambda p: p["x"])
        if len(pts) < 2:
            continue
        xm, a, da = large_force.local_exponent([p["x"] for p in pts], [p["phi"] for p in pts],
                                               [p["phi_error"] for p in pts])
        out += [{"particles": n, "force": f, "x": float(xi), "a": float(ai), "a_error": float(ei),
                 "exponent": 0.5 - 0.5 * float(ai), "exponent_error": 0.5 * float(ei)} for xi, ai, ei in zip(xm, a, da)]
    return out


def collapse_spread(points: Sequence[dict], form: str = "quadratic") -> dict:
    """How well the non-driven points fall on one curve Phi(x): the fit ``form`` (``fit_form``;
    "quadratic": the linear law with room for curvature) through them, its chi^2, dof and p-value,
    the rms relative deviation of the points from it, and the point of largest |z| (``worst``:
    force, zeta0, N, z). Driven points are named in ``left_out`` (force, zeta0, N, speed ratio)."""
    kept = [p for p in points if not p["driven"]]
    x = np.array([p["x"] for p in kept])
    y = np.array([p["phi"] for p in kept])
    dy = np.array([p["phi_error"] for p in kept])
    fit = fit_form(x, y, dy, form)
    a = fit.params
    curve = {"linear": lambda: a[0] + a[1] * x, "quadratic": lambda: a[0] + a[1] * x + a[2] * x * x,
             "sqrt": lambda: a[0] + a[1] * np.sqrt(x), "power": lambda: np.exp(a[0]) * x ** a[1]}[form]()
    z = (y - curve) / dy
    k = int(np.argmax(np.abs(z)))
    return {"points": len(kept), "form": form, "chi2": fit.chi2, "dof": fit.dof, "p": fit.p,
            "rms_relative": float(np.sqrt(np.mean((y / curve - 1.0) ** 2))),
            "worst": (kept[k]["force"], kept[k]["bare_friction"], kept[k]["particles"], float(z[k])),
            "left_out": [(p["force"], p["bare_friction"], p["particles"], p["speed_ratio"])
                         for p in points if p["driven"]]}


def kinetic_phi0(packing_fraction: float = 0.8, restitution: float = 0.9) -> dict:
    """Phi(0) of the paper's kinetic theory (ballistic limit sqrt(2 m_0 / l0), l0 = 1 / sum n_a
    sigma_cr,a) and of the Boltzmann and Enskog drag (sqrt(kappa); Enskog: Jenkins-Mancini contact
    values of the host, the intruder's own weight in the diameter averages neglected: N -> infinity),
    for the paper's host at ``packing_fraction`` (intruder R_0 = 2, m_0 = 4)."""
    from microrheology.system import (HOST_MASSES, HOST_RADII, M_INTRUDER, R_INTRUDER, SMALL_FRACTION,
                                      host_number_densities)

    if not 0.0 < packing_fraction < 1.0:
        raise ValueError(f"packing_fraction must be in (0, 1), got {packing_fraction!r}")
    n = host_number_densities(packing_fraction)
    l0 = kinetic.free_path(n, R_INTRUDER, np.array(HOST_RADII))
    sig = 2.0 * np.array(HOST_RADII)
    frac = np.array([SMALL_FRACTION, 1.0 - SMALL_FRACTION])
    chi = [float(kinetic.contact_value_jenkins_mancini(packing_fraction, 2 * R_INTRUDER, s, np.sum(frac * sig),
                                                        np.sum(frac * sig**2))) for s in sig]
    kb = kinetic.boltzmann_kappa(n, HOST_RADII, HOST_MASSES, R_INTRUDER, M_INTRUDER, restitution)
    ke = kinetic.boltzmann_kappa(n, HOST_RADII, HOST_MASSES, R_INTRUDER, M_INTRUDER, restitution, chi)
    return {"paper": float(kinetic.scaled_friction_limit(M_INTRUDER, l0)), "free_path": l0,
            "boltzmann": math.sqrt(kb), "enskog": math.sqrt(ke), "kappa_boltzmann": kb, "kappa_enskog": ke}
