"""The committed campaign as the claims read it: friction.csv rows (``campaign_data.read_table``), the
main sweep per eps, the correlator fits and the cached run records; helpers shared by the parts.

Frictions are in units of zeta0, forces in the paper's units. A state point enters a verdict or
an N -> infinity limit only if it is stationary (friction.csv ``stationary``: every run's two
halves agree), unless the claim says otherwise (``stationary``).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from microrheology import fit, paths
from microrheology.campaign import reader as campaign_data
from microrheology.paths import DATA_DIR
from microrheology.simulator.stored import stored_value

RESTITUTIONS = campaign_data.RESTITUTIONS  # the main sweep's (Fig. 3)
EPS_NAMES = {0.9: "Nine", 0.7: "Seven", 0.1: "One"}  # LaTeX macro names take letters only
MIN_FORCES_FOR_FIT = 6  # a (v_A, sigma) friction fit needs the plateau/thinning regime too


@dataclass
class Campaign:
    """The committed campaign: ``table`` (friction.csv rows), ``main`` (main-sweep rows per eps, eps
    with data only), ``fits`` (``fit.campaign_fits`` of correlators.csv), ``records`` (cached runs),
    ``correlators`` (correlators.csv rows, [] if not read)."""

    table: list
    main: dict
    fits: dict
    records: list
    correlators: list = field(default_factory=list)
    _friction_fits: dict | None = field(default=None, repr=False)
    _stationary_fits: dict | None = field(default=None, repr=False)

    def friction_fits(self) -> dict:
        """``friction_fit`` per eps with enough forces (computed once)."""
        if self._friction_fits is None:
            self._friction_fits = {e: f for e in self.fits if (f := friction_fit(self.main.get(e, []), e)) is not None}
        return self._friction_fits

    def stationary_friction_fits(self) -> dict:
        """``friction_fit`` per eps of the stationary state points only (computed once)."""
        if self._stationary_fits is None:
            self._stationary_fits = {e: f for e in self.fits
                                     if (f := friction_fit(stationary(self.main.get(e, [])), e)) is not None}
        return self._stationary_fits


def campaign_paths(data_dir: Path = DATA_DIR) -> tuple[Path, Path]:
    return (data_dir / "campaign" / paths.TABLE_NAMES["friction"],
            data_dir / "campaign" / paths.TABLE_NAMES["correlators"])


def campaign_records(cache_dir: Path = paths.FULL_CACHE) -> list[dict]:
    """The valid cached runs of the full campaign plan, in plan order (``campaign_data.cached_records``)."""
    return campaign_data.cached_records((t for tasks in campaign_data.plan().values() for t in tasks), cache_dir)


def main_by_restitution(table) -> dict:
    return {eps: rows for eps in RESTITUTIONS if (rows := campaign_data.main_sweep(table, eps))}


def load_campaign(data_dir: Path = DATA_DIR) -> Campaign:
    friction, correlators = campaign_paths(data_dir)
    table = campaign_data.read_table(friction)
    return Campaign(table, main_by_restitution(table), fit.campaign_fits(correlators),
                    campaign_records(data_dir / "campaign" / "runs"), campaign_data.read_table(correlators))


def stationary(rows) -> list:
    """The rows whose runs are all stationary (friction.csv ``stationary`` True)."""
    return [r for r in rows if r.get("stationary") is True]


def why_not_stationary(row) -> str:
    """The failed test of a row that is not stationary: its runs' disagreement (``runs_disagree``,
    chi^2/dof) or the halves z-score."""
    if campaign_data.runs_disagree(row):
        return f"runs disagree, $\\chi^2={row['seed_chi2']:.1f}/{row['seed_dof']}$"
    return f"$z={row.get('stationarity_z', math.nan):.1f}$"


def unstationary_note(rows) -> str:
    """"; left out (not stationary): ..." for the rows that are not stationary, else ""."""
    bad = [r for r in rows if r.get("stationary") is not True]
    return ("; left out, not stationary: " + ", ".join(
        f"$N={r['particles']}$, $F={r['force']:g}$ ({why_not_stationary(r)})" for r in bad)
        if bad else "")


def unstationary_points_note(rows, what: str) -> str:
    """"; {what}: ..." naming (phi, eps, F, z) of each row that is not stationary, else "" (where
    ``unstationary_note``'s N and F do not tell the points apart)."""
    bad = [r for r in rows if r.get("stationary") is not True]
    return (f"; {what}: " + ", ".join(
        f"$\\varphi={r['packing_fraction']:g}$, $\\varepsilon={r['restitution']:g}$, $F={r['force']:g}$"
        f" ({why_not_stationary(r)})" for r in bad) if bad else "")


def friction_points(rows) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(F, zeta, its error) of the rows with a finite positive friction."""
    sel = [r for r in rows if np.isfinite(r["friction"]) and r["friction"] > 0]
    return (np.array([r["force"] for r in sel]), np.array([r["friction"] for r in sel]),
            np.array([r["friction_error"] for r in sel]))


def friction_fit(rows, restitution: float):
    """``fit.fit_friction`` of one eps's main-sweep rows, started at the paper's (v_A, sigma);
    None with fewer than MIN_FORCES_FOR_FIT usable forces."""
    F, z, dz = friction_points(rows)
    if len(F) < MIN_FORCES_FOR_FIT:
        return None
    return fit.fit_friction(F, z, dz, p0=fit.PAPER_PARAMETERS[restitution])


def runs_at(records, restitution: float, force: float) -> list[dict]:
    """Runs of the main sweep at one (eps, F)."""
    return [r for r in campaign_data.main_sweep_records(records, restitution)
            if stored_value(r["parameters"], "force") == force]


def combine(verdicts) -> str:
    """One verdict from several (per eps, per frame): no if any is no, yes if all are yes, partly
    if some are yes or partly, else open."""
    verdicts = list(verdicts)
    if "no" in verdicts:
        return "no"
    if verdicts and all(v == "yes" for v in verdicts):
        return "yes"
    return "partly" if any(v in ("yes", "partly") for v in verdicts) else "open"


def log_slope(F, z, dz, min_force: float = 0.0):
    """(slope, error) of a log-log fit of z(F) over F >= min_force, weighted by the relative errors
    (floored at 1e-3), the error scaled by sqrt(chi2/dof) when that exceeds 1; None below 3 points."""
    F, z, dz = (np.asarray(a, float) for a in (F, z, dz))
    m = F >= min_force
    if m.sum() < 3:
        return None
    w = 1.0 / np.maximum(dz[m] / z[m], 1e-3) ** 2
    A = np.vstack([np.log(F[m]), np.ones(m.sum())]).T
    cov = np.linalg.inv(A.T @ (A * w[:, None]))
    coef = cov @ (A.T @ (w * np.log(z[m])))
    resid = np.log(z[m]) - A @ coef
    chi2 = float(np.sum(w * resid**2) / max(m.sum() - 2, 1))
    return coef[0], math.sqrt(cov[0, 0] * max(chi2, 1.0))
