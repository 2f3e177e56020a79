"""Large forces in the thermodynamic limit: friction against box size, its N -> infinity limit, the
local exponent d ln zeta / d ln F, and the hard-disk scaling of a heated host.

The pulled intruder heats the periodic host: the pull injects F v per time unit, which the bare
friction and the inelastic collisions of N disks remove, so the box-average temperature rises
by an amount ~ F v / N (at fixed F). The friction at finite N is therefore taken as a smooth
function of x = 1/N (or of the excess temperature of the host the intruder meets, T_partner - 1)
and extrapolated linearly to x = 0: ``extrapolate`` is a weighted straight-line fit with its
intercept's error, its chi^2, and the z-score of the largest box against the intercept (the
check that the largest box already agrees with the limit within the errors).

Hard disks have no energy scale: a host at temperature T is the host at T = 1 with time rescaled
by sqrt(T) and forces by T, so without bare friction and driving zeta(F; T) = sqrt(T) zeta(F/T; 1).
``heated_host_scaling`` maps runs onto that form, ``collapse_spread`` measures how far runs at
different N fall on one curve.

How hot the box gets, from the energy balance (``heating_bound``): in a steady state the pull
injects F V (V = <v> = F / zeta); the intruder's own bare friction takes zeta0 V^2 (m dv = -zeta0 v
dt) plus (2 zeta0 / M)(T_I - T_dr) for its thermal motion, the inelastic collisions take Q >= 0,
and each host disk i removes (2 zeta0 / m_i)(T_i - T_dr) (2D, exact for the OU driving). So
    sum_i (2 zeta0 / m_i)(T_i - T_dr) = V (F - zeta0 V) - (2 zeta0 / M)(T_I - T_dr) - Q,
and with equal species temperatures T, T_I >= T_dr and Q >= 0:
    T - T_dr <= V (F - zeta0 V) / (2 zeta0 N_host <1/m>),
with equality for an elastic host and a cold intruder. ``size_for_heating`` inverts it: the
number of host disks that keeps the box within a given excess temperature. Units: R_s = m_s = 1,
T = 1 at F = 0.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from microrheology.campaign.point import AXIAL_SLOPE, BARE_FRICTION, PACKING_FRACTION, StatePoint
from microrheology.simulator import SimulationParameters, cost
from microrheology.system import HOST_MASSES, SMALL_FRACTION


@dataclass(frozen=True)
class Extrapolation:
    """Weighted straight line y = intercept + slope x through points (x, y +- dy)."""

    intercept: float
    intercept_error: float
    slope: float
    slope_error: float
    chi2: float
    dof: int
    #: (y - intercept) / sqrt(dy^2 + intercept_error^2) at the smallest x (the largest box)
    z_smallest_x: float

    @property
    def consistent(self) -> bool:
        """The point nearest the limit agrees with the intercept within two standard errors (a test
        of the straight line only with three or more points, dof >= 1)."""
        return abs(self.z_smallest_x) <= 2.0


def _as_arrays(*cols, names):
    out = [np.asarray(c, dtype=float) for c in cols]
    n = out[0].size
    for name, a in zip(names, out):
        if a.ndim != 1 or a.size != n:
            raise ValueError(f"{name} must be a 1-d sequence of the same length as {names[0]}")
        if not np.all(np.isfinite(a)):
            raise ValueError(f"{name} must be finite, got {a.tolist()}")
    return out


def extrapolate(x: Sequence[float], y: Sequence[float], dy: Sequence[float]) -> Extrapolation:
    """Weighted least-squares line through (x, y +- dy), extrapolated to x = 0.

    Needs >= 2 points with dy > 0. With 2 points the line is exact (chi^2 = 0, dof = 0) and the
    errors are the propagated point errors. The intercept error is the fit's (not rescaled by
    chi^2/dof: a bad chi^2 is reported, not hidden).
    """
    x, y, dy = _as_arrays(x, y, dy, names=("x", "y", "dy"))
    if x.size < 2:
        raise ValueError(f"x needs at least 2 points, got {x.size}")
    if np.any(dy <= 0):
        raise ValueError(f"dy must be > 0, got {dy.tolist()}")
    if np.ptp(x) == 0:
        raise ValueError("x must take at least two different values")
    w = 1.0 / dy**2
    a = np.array([[w.sum(), (w * x).sum()], [(w * x).sum(), (w * x * x).sum()]])
    b = np.array([(w * y).sum(), (w * x * y).sum()])
    cov = np.linalg.inv(a)
    c0, c1 = cov @ b
    chi2 = float(np.sum(w * (y - c0 - c1 * x) ** 2))
    k = int(np.argmin(x))
    e0 = math.sqrt(cov[0, 0])
    z = float((y[k] - c0) / math.sqrt(dy[k] ** 2 + e0**2))
    return Extrapolation(float(c0), e0, float(c1), math.sqrt(cov[1, 1]), chi2, x.size - 2, z)


def local_exponent(force: Sequence[float], friction: Sequence[float],
                   error: Sequence[float]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """d ln zeta / d ln F between neighbouring forces: (geometric-mean force, exponent, error).

    Forces must increase strictly; the points are independent, so the error of
    (ln z2 - ln z1) / (ln F2 - ln F1) is sqrt((e1/z1)^2 + (e2/z2)^2) / ln(F2/F1).
    """
    f, z, e = _as_arrays(force, friction, error, names=("force", "friction", "error"))
    if f.size < 2:
        raise ValueError(f"force needs at least 2 points, got {f.size}")
    if np.any(f <= 0) or np.any(z <= 0) or np.any(e < 0):
        raise ValueError("force and friction must be > 0 and error >= 0")
    if np.any(np.diff(f) <= 0):
        raise ValueError(f"force must increase strictly, got {f.tolist()}")
    dl = np.diff(np.log(f))
    slope = np.diff(np.log(z)) / dl
    err = np.sqrt((e[:-1] / z[:-1]) ** 2 + (e[1:] / z[1:]) ** 2) / dl
    return np.sqrt(f[:-1] * f[1:]), slope, err


def heated_host_scaling(force, friction, temperature) -> tuple[np.ndarray, np.ndarray]:
    """(F / T, zeta / sqrt(T)): the run mapped onto a host at T = 1 (exact for hard disks without
    bare friction and driving; see the module docstring)."""
    f, z, t = _as_arrays(np.atleast_1d(force), np.atleast_1d(friction), np.atleast_1d(temperature),
                         names=("force", "friction", "temperature"))
    if np.any(t <= 0):
        raise ValueError(f"temperature must be > 0, got {t.tolist()}")
    return f / t, z / np.sqrt(t)


def collapse_spread(curves: Sequence[tuple[Sequence[float], Sequence[float]]]) -> float:
    """How far curves (x_k, y_k) fall on one: rms over the x where two or more curves overlap of the
    relative deviation of each curve (log-log interpolation) from their mean. 0 for a perfect collapse."""
    logs = []
    for x, y in curves:
        x, y = _as_arrays(x, y, names=("x", "y"))
        if np.any(x <= 0) or np.any(y <= 0):
            raise ValueError("collapse_spread needs x, y > 0")
        order = np.argsort(x)
        logs.append((np.log(x[order]), np.log(y[order])))
    grid = np.unique(np.concatenate([lx for lx, _ in logs]))
    dev = []
    for g in grid:
        vals = [np.interp(g, lx, ly) for lx, ly in logs if lx[0] <= g <= lx[-1]]
        if len(vals) >= 2:
            vals = np.array(vals)
            dev.extend(np.exp(vals - vals.mean()) - 1.0)
    if not dev:
        raise ValueError("the curves do not overlap in x")
    return float(np.sqrt(np.mean(np.square(dev))))


def limit_table(rows: Sequence[dict], restitution: float, packing_fraction: float = PACKING_FRACTION,
                bare_friction: float = BARE_FRICTION, min_particles: int = 1000, min_force: float = 250.0,
                pull_slope: float = AXIAL_SLOPE) -> list[dict]:
    """Per force F >= ``min_force``, the friction (pulled along ``pull_slope``, default x) at each box
    size N >= ``min_particles`` (friction-table rows) and its N -> infinity limit from ``extrapolate``
    in x = 1/N (None where fewer than two sizes are cached; with two the line is exact and says
    nothing about its form).

    Each entry: ``force``, ``sizes`` (sorted N), ``friction`` and ``error`` at those N,
    ``temperature``, ``ahead_temperature``, ``collision_partner_temperature`` and
    ``fresh_partner_temperature`` there (NaN where a run did not measure it), ``stationary`` (the rows'
    flags: True, False or None where unknown), ``limit`` (the 1/N ``Extrapolation`` or None),
    ``forms`` (the limit in each of ``LIMIT_FORMS``) and ``justified`` (``justified_limit``: the
    limit only where the data support it, else None) and ``estimate`` (``limit_estimate``: the
    limit with its statistical and systematic error, None below two sizes)."""
    sel = [r for r in rows if math.isclose(r["packing_fraction"], packing_fraction)
           and math.isclose(r["restitution"], restitution) and math.isclose(r["bare_friction"], bare_friction)
           and r["particles"] >= min_particles and r["force"] >= min_force
           and r["friction"] > 0 and r["friction_error"] > 0
           and math.isclose(r.get("pull_slope", AXIAL_SLOPE), pull_slope)]
    out = []
    for force in sorted({r["force"] for r in sel}):
        here = sorted((r for r in sel if r["force"] == force), key=lambda r: r["particles"])
        n = np.array([r["particles"] for r in here], float)
        z = np.array([r["friction"] for r in here])
        e = np.array([r["friction_error"] for r in here])
        out.append({"force": force, "sizes": n.astype(int).tolist(), "friction": z, "error": e,
                    "temperature": np.array([r["temperature"] for r in here]),
                    "stationary": [r.get("stationary") for r in here],
                    **{k: np.array([math.nan if r.get(k) is None else r[k] for r in here], float)
                       for k in ("ahead_temperature", "collision_partner_temperature", "fresh_partner_temperature")}})
        forms = out[-1]["forms"] = form_limits(out[-1])
        out[-1]["limit"] = forms["1/N"]  # None below two sizes
        out[-1]["justified"] = justified_limit(forms)
        out[-1]["estimate"] = limit_estimate(out[-1])
    return out


def best_estimate(entry: dict) -> tuple[float, float, str]:
    """(value, error, what) for the friction of an entry of ``limit_table`` in a large host: the
    justified N -> infinity limit (what = "limit"), else the largest box cached (what = "N=...";
    no extrapolation the data do not support)."""
    lim = entry.get("justified")
    if lim is not None:
        return lim.intercept, lim.intercept_error, "limit"
    k = int(np.argmax(entry["sizes"]))
    return float(entry["friction"][k]), float(entry["error"][k]), f"N={int(entry['sizes'][k])}"


def exponent_bounds(entries: Sequence[dict]) -> list[dict]:
    """Upper bounds on the N -> infinity exponent beyond the justified limits of a ``limit_table``.

    Where the friction falls with N at every step cached (two sizes or more) and no limit is
    justified, the limit lies below the largest box if the fall goes on (the box heating only
    shrinks with N); then ln(zeta_largest(F) / zeta_inf(F_j)) / ln(F / F_j), from the largest
    justified force F_j, bounds the mean exponent between F_j and F from above. One dict per such
    force: ``force``, ``from_force`` (F_j), ``size`` (the largest N), ``bound`` and ``error``
    (propagated); [] without a justified limit."""
    base = [t for t in entries if t.get("justified") is not None]
    if not base:
        return []
    ref = max(base, key=lambda t: t["force"])
    z0, e0 = ref["justified"].intercept, ref["justified"].intercept_error
    out = []
    for t in entries:
        z = np.asarray(t["friction"], float)
        if t["force"] <= ref["force"] or t.get("justified") is not None or z.size < 2 or np.any(np.diff(z) >= 0):
            continue
        k = int(np.argmax(t["sizes"]))
        dl = math.log(t["force"] / ref["force"])
        out.append({"force": t["force"], "from_force": ref["force"], "size": int(t["sizes"][k]),
                    "bound": math.log(z[k] / z0) / dl,
                    "error": math.hypot(t["error"][k] / z[k], e0 / z0) / dl})
    return out


def log_size_fit(entries: Sequence[dict]) -> tuple[dict, Extrapolation] | None:
    """The entry of a ``limit_table`` without a justified limit that has the most sizes, and the
    straight line of its friction against ln N (``extrapolate`` with x = ln N: ``slope`` is
    d zeta / d ln N; the intercept means nothing here); None if no such entry has two sizes."""
    open_ = [t for t in entries if t.get("justified") is None and len(t["sizes"]) >= 2]
    if not open_:
        return None
    t = max(open_, key=lambda t: (len(t["sizes"]), t["force"]))
    return t, extrapolate(np.log(np.asarray(t["sizes"], float)), t["friction"], t["error"])


#: finite-size variables tried for the N -> infinity limit, each -> 0 there: the heating of the box
#: falls as 1/N; the box temperature T -> 1 (T = 1 at F = 0); hard-disk scaling zeta ~ sqrt(T)
LIMIT_FORMS = ("1/N", "T-1", "sqrt(T)-1")


def form_limits(entry: dict) -> dict:
    """``extrapolate`` of an entry of ``limit_table`` in each of ``LIMIT_FORMS`` (None where fewer
    than two sizes, or the variable takes one value only)."""
    n, t = np.asarray(entry["sizes"], float), np.asarray(entry["temperature"], float)
    xs = {"1/N": 1.0 / n, "T-1": t - 1.0, "sqrt(T)-1": np.sqrt(np.clip(t, 0.0, None)) - 1.0}
    return {name: (extrapolate(xs[name], entry["friction"], entry["error"])
                   if n.size >= 2 and np.all(np.isfinite(xs[name])) and np.ptp(xs[name]) > 0 else None)
            for name in LIMIT_FORMS}


def justified_limit(forms: dict, p_min: float = 0.01) -> Extrapolation | None:
    """The N -> infinity limit the data justify, or None: at least two of the forms are tested
    (dof >= 1, i.e. three or more sizes) and pass their chi^2 test at level ``p_min``, and their
    limits agree pairwise within two combined standard errors. Returned: the 1/N line if it
    passes, else the first passing form."""
    from scipy import stats

    ok = {k: f for k, f in forms.items() if f is not None and f.dof >= 1 and stats.chi2.sf(f.chi2, f.dof) >= p_min}
    if len(ok) < 2:
        return None
    fits = list(ok.values())
    if any(abs(a.intercept - b.intercept) > 2.0 * math.hypot(a.intercept_error, b.intercept_error)
           for i, a in enumerate(fits) for b in fits[i + 1:]):
        return None
    return ok.get("1/N", fits[0])


#: a form whose straight line has a chi^2 p-value below this fails its test (1 %, as ``justified_limit``)
FORM_P_MIN = 0.01


def form_passes(fit: Extrapolation | None, p_min: float = FORM_P_MIN) -> bool | None:
    """True / False: the line passes / fails its chi^2 test at level ``p_min``; None: untested
    (two points, dof 0) or not fitted."""
    from scipy import stats

    if fit is None or fit.dof < 1:
        return None
    return bool(stats.chi2.sf(fit.chi2, fit.dof) >= p_min)


@dataclass(frozen=True)
class LimitEstimate:
    """An N -> infinity limit with a statistical and a systematic error.

    ``value`` and ``stat`` are the central form's intercept and its error; ``sys`` is the largest
    distance of another admitted form's intercept from ``value``: the choice of extrapolation
    variable, which the boxes cannot decide; ``total`` = sqrt(stat^2 + sys^2). ``forms`` maps every
    fitted form to its intercept; ``admitted`` are those that enter the spread (passing their chi^2
    test, or untested with two boxes), ``failing`` those that fail it (left out of the spread,
    named); ``sys_all`` is the spread with the failing forms too. Where the central form is the only
    one admitted, ``sys`` is ``sys_all`` (``sys_from_failing``): one form left measures no spread,
    and an unmeasured systematic error is not zero (as ``asymptote.Phi0Estimate``)."""

    value: float
    stat: float
    sys: float
    central: str
    forms: dict
    admitted: tuple
    failing: tuple
    sizes: tuple
    sys_all: float
    sys_from_failing: bool = False

    @property
    def total(self) -> float:
        return math.hypot(self.stat, self.sys)


def limit_estimate(entry: dict, p_min: float = FORM_P_MIN) -> LimitEstimate | None:
    """The ``LimitEstimate`` of an entry of ``limit_table`` (its ``forms``, fitted to the same boxes):
    the central form is 1/N (the box heating falls as 1/N) unless it fails its chi^2 test, then
    the first admitted form of ``LIMIT_FORMS``; None with fewer than two boxes or no admitted form."""
    forms = entry.get("forms") or form_limits(entry)
    fitted = {k: f for k, f in forms.items() if f is not None}
    if not fitted:
        return None
    verdict = {k: form_passes(f, p_min) for k, f in fitted.items()}
    admitted = tuple(k for k in LIMIT_FORMS if k in fitted and verdict[k] is not False)
    failing = tuple(k for k in LIMIT_FORMS if k in fitted and verdict[k] is False)
    if not admitted:
        return None
    central = "1/N" if "1/N" in admitted else admitted[0]
    c = fitted[central]

    def spread(names):
        return max(abs(fitted[k].intercept - c.intercept) for k in names)

    alone = len(admitted) == 1 and len(fitted) > 1
    return LimitEstimate(c.intercept, c.intercept_error, spread(tuple(fitted) if alone else admitted), central,
                         {k: f.intercept for k, f in fitted.items()}, admitted, failing,
                         tuple(int(n) for n in entry["sizes"]), spread(tuple(fitted)), sys_from_failing=alone)


@dataclass(frozen=True)
class ExponentEstimate:
    """d ln zeta_inf / d ln F between two limits: ``value`` from the central forms, ``stat`` from
    their statistical errors (independent runs), ``sys`` the largest distance from ``value`` of the
    exponent in another form admitted at both forces (the same variable at both ends: the choice is
    one choice), ``per_form`` the exponent in every form fitted at both."""

    force_low: float
    force_high: float
    value: float
    stat: float
    sys: float
    per_form: dict

    @property
    def total(self) -> float:
        return math.hypot(self.stat, self.sys)


def exponent_estimate(low: dict, high: dict, p_min: float = FORM_P_MIN) -> ExponentEstimate | None:
    """``ExponentEstimate`` between two entries of ``limit_table`` (forces low < high), None where
    either has no ``limit_estimate`` or their central forms differ."""
    a, b = limit_estimate(low, p_min), limit_estimate(high, p_min)
    if a is None or b is None or a.central != b.central:
        return None
    if not high["force"] > low["force"]:
        raise ValueError(f"high force must exceed low force, got {low['force']!r} and {high['force']!r}")
    span = math.log(high["force"] / low["force"])
    both = [k for k in LIMIT_FORMS if k in a.forms and k in b.forms]
    per_form = {k: math.log(b.forms[k] / a.forms[k]) / span for k in both if a.forms[k] > 0 and b.forms[k] > 0}
    value = math.log(b.value / a.value) / span
    shared = [k for k in a.admitted if k in b.admitted and k in per_form]
    sys = max(abs(per_form[k] - value) for k in shared) if shared else 0.0
    return ExponentEstimate(low["force"], high["force"], value,
                            math.hypot(a.stat / a.value, b.stat / b.value) / span, sys, per_form)


def mean_inverse_host_mass(small_fraction: float = SMALL_FRACTION) -> float:
    """<1/m> over the host disks (small and big in the ratio ``small_fraction``)."""
    if not 0.0 <= small_fraction <= 1.0:
        raise ValueError(f"small_fraction must be in [0, 1], got {small_fraction}")
    return small_fraction / HOST_MASSES[0] + (1.0 - small_fraction) / HOST_MASSES[1]


def _heating_power(force, friction, bare_friction):
    f, z = np.asarray(force, dtype=float), np.asarray(friction, dtype=float)
    if bare_friction <= 0:
        raise ValueError(f"bare_friction must be > 0 (it removes the heat), got {bare_friction}")
    if np.any(z <= 0):
        raise ValueError("friction must be > 0")
    v = f / z
    return v * (f - bare_friction * v)


def heating_bound(force, friction, bare_friction: float, host_particles,
                  small_fraction: float = SMALL_FRACTION):
    """Upper bound on the box's excess temperature T - T_dr for an intruder pulled by ``force``
    at friction ``friction`` = F / <v> (module docstring: equality for an elastic host and a cold
    intruder, equal species temperatures assumed)."""
    n = np.asarray(host_particles, dtype=float)
    if np.any(n < 1):
        raise ValueError("host_particles must be >= 1")
    return _heating_power(force, friction, bare_friction) / (2.0 * bare_friction * n
                                                             * mean_inverse_host_mass(small_fraction))


def size_for_heating(force, friction, bare_friction: float, excess: float,
                     small_fraction: float = SMALL_FRACTION):
    """Host disks that keep the bound on T - T_dr at or below ``excess`` (e.g. 0.1 for a host
    within 10 % of T = 1): the inverse of ``heating_bound``."""
    if excess <= 0:
        raise ValueError(f"excess must be > 0, got {excess}")
    return _heating_power(force, friction, bare_friction) / (2.0 * bare_friction * excess
                                                             * mean_inverse_host_mass(small_fraction))


#: the bound is checked on the runs pulled this hard or harder: the large-force sweeps' smallest
#: force, where the box heats measurably (at smaller forces T - T_dr is lost in the noise)
HEATING_CHECK_MIN_FORCE = 250.0
#: hosts at or below this packing fraction are "dilute" (the density sweep's 0.05 and 0.2): their
#: collisions lose least, so the bound comes nearest to equality there
DILUTE_PACKING_FRACTION = 0.2
#: a run of the host-size plan is affordable on this machine at or below two CPU hours
AFFORDABLE_CPU_HOURS = 2.0


def heated_rows(rows: Sequence, min_force: float = HEATING_CHECK_MIN_FORCE,
                packing_fractions: Sequence[float] | None = None, **match) -> list:
    """The friction-table rows pulled along x at force >= ``min_force``, in the table's order; with
    ``packing_fractions`` only those at one of them, with ``match`` (column=value) only those whose
    columns equal the values (isclose)."""
    def keep(r):
        return (r["force"] >= min_force and StatePoint.of_row(r).is_axial()
                and (packing_fractions is None
                     or any(math.isclose(r["packing_fraction"], p) for p in packing_fractions))
                and all(math.isclose(r[k], v) for k, v in match.items()))
    return [r for r in rows if keep(r)]


def heating_ratios(rows: Sequence, min_force: float = HEATING_CHECK_MIN_FORCE) -> dict:
    """Per friction-table row of ``heated_rows``: the measured excess temperature T - T_dr over its
    ``heating_bound`` (the bound holds where the ratio is <= 1), keyed by the row's ``StatePoint``;
    the host is the N - 1 disks besides the intruder."""
    return {StatePoint.of_row(r): (r["temperature"] - r["driving_temperature"])
            / heating_bound(r["force"], r["friction"], r["bare_friction"], r["particles"] - 1)
            for r in heated_rows(rows, min_force)}


@dataclass(frozen=True)
class HeatingCheck:
    """The check of the heating bound on the friction table: ``ratios`` (``heating_ratios``), their
    ``largest``, and their range over the dilute hosts (packing fraction <= ``DILUTE_PACKING_FRACTION``),
    ``dilute_low`` .. ``dilute_high`` (NaN without a dilute host)."""

    ratios: dict
    largest: float
    dilute_low: float
    dilute_high: float


def heating_check(rows: Sequence, min_force: float = HEATING_CHECK_MIN_FORCE,
                  dilute: float = DILUTE_PACKING_FRACTION) -> HeatingCheck | None:
    """The ``HeatingCheck`` of friction-table rows; None where no row is pulled along x at
    force >= ``min_force``."""
    ratios = heating_ratios(rows, min_force)
    if not ratios:
        return None
    thin = [v for k, v in ratios.items() if k.packing_fraction <= dilute]
    return HeatingCheck(ratios, max(ratios.values()), min(thin, default=math.nan), max(thin, default=math.nan))


def set_up_share(records: Sequence[dict]) -> float:
    """Share of the runs' CPU time spent before the equilibration (growth of the packing and
    set-up): wall - measurement wall x (1 + equilibration / duration), the equilibration priced at
    the measurement's rate; NaN without records."""
    total = sum(r["wall_seconds"] for r in records)
    if not records or total <= 0:
        return math.nan
    before = sum(r["summary"]["wall_seconds"] - r["summary"]["measurement_wall_seconds"]
                 * (1.0 + r["parameters"]["equilibration"] / r["parameters"]["duration"]) for r in records)
    return before / total


def host_size_plan(rows: Sequence[dict], model=None, excess: float = 0.1,
                   target_error: float = 0.01) -> list[dict]:
    """For each friction-table row (one state point): the host size that keeps the heating bound
    within ``excess``, the run length for a relative friction error ``target_error`` (errors fall
    as 1/sqrt(time) and do not depend on N) and what one such run costs by the one cost model
    (``simulator.cost``; ``model``: the committed campaign's unless given): its growth and its
    measurement, no equilibration (the table prices the measured time)."""
    model = cost.committed_model() if model is None else model
    out = []
    for r in rows:
        size = float(size_for_heating(r["force"], r["friction"], r["bare_friction"], excess))
        duration = r["simulated_time"] * (r["friction_error"] / r["friction"] / target_error) ** 2
        run = SimulationParameters(packing_fraction=r["packing_fraction"], restitution=r["restitution"],
                                   bare_friction=r["bare_friction"], force=r["force"],
                                   particles=max(int(math.ceil(size)), r["particles"]), duration=duration,
                                   equilibration=0.0, pull_slope=r.get("pull_slope") or AXIAL_SLOPE)
        out.append({"packing_fraction": r["packing_fraction"], "restitution": r["restitution"],
                    "force": r["force"], "friction": r["friction"], "particles": r["particles"],
                    "size": size, "duration": duration, "cpu_hours": model.seconds(run)[0] / 3600})
    return out



def largest_affordable(plan: Sequence[dict], cpu_hours: float = AFFORDABLE_CPU_HOURS) -> dict | None:
    """The entry of a ``host_size_plan`` at the largest force (ties: the smallest host) among those
    that cost at most ``cpu_hours``; None where none does."""
    cheap = [p for p in plan if p["cpu_hours"] <= cpu_hours]
    return max(cheap, key=lambda p: (p["force"], -p["size"])) if cheap else None
