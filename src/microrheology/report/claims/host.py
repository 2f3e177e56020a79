"""Claims part "host drift and box size": the host's drift with the intruder in a periodic box
(``microrheology.drift``: zeta_host = F/(v - u) does not depend on N) and the box-size checks.
The paper says nothing about either: every row is a check of our own model and runs."""
from __future__ import annotations

import math

from microrheology import drift as drift_model
from microrheology.campaign import reader as campaign_data
from microrheology.report.claims import margins
from microrheology.report.claims.data import RESTITUTIONS
from microrheology.report.claims.margins import Estimate
from microrheology.report.claims.registry import OWN, Claim

PART = "Host drift and box size"
#: the small box's friction "equals" N = 1000's within this relative difference
SAME_FRICTION_TOL = 0.05
#: the drift model holds if the pooled deviation is within this many standard errors ...
POOLED_SIGMA_MAX = 2.0
#: ... partly if not, but every relative residual is below this
RESIDUAL_PARTLY = 0.15
FINITE_SIZE_FORCES = (250.0, 5000.0)


def drift_share(row) -> float:
    """u/v: the host's drift over the intruder's velocity."""
    return row["host_velocity"] / row["intruder_velocity"]


def drift_comparisons(table) -> list[dict]:
    """The lab friction at another N (small box at SMALL_BOX_FORCE, N = 4000 at 250, 5000) against
    the drift model's prediction from the N = 1000 friction (zeta_host does not depend on N)."""
    pairs = [(eps, campaign_data.SMALL_BOX_FORCE, campaign_data.SMALL_BOX_PARTICLES) for eps in RESTITUTIONS]
    pairs += [(0.9, F, 4000) for F in (250.0, 5000.0)]
    out = []
    for eps, F, n_other in pairs:
        a = campaign_data.select(campaign_data.main_sweep(table, eps), force=F)
        b = campaign_data.select(table, packing_fraction=campaign_data.PACKING_FRACTION, restitution=eps,
                                 bare_friction=campaign_data.BARE_FRICTION, force=F, particles=n_other)
        if a and b and a[0]["friction_host_frame"] > 0 and b[0]["friction"] > 0:
            zh, dzh = a[0]["friction_host_frame"], a[0]["friction_host_frame_error"]
            pred, dpred = drift_model.lab_friction(zh, dzh, F, n_other, 1.0)
            out.append(dict(eps=eps, F=F, n_other=n_other, ref=a[0], other=b[0], zh=zh, dzh=dzh,
                            share=drift_share(a[0]), zh2=b[0]["friction_host_frame"],
                            dzh2=b[0]["friction_host_frame_error"], pred=pred, dpred=dpred))
    return out


def drift_sigma(d: dict) -> float:
    """Measured minus predicted lab friction, in combined standard errors."""
    return (d["other"]["friction"] - d["pred"]) / math.hypot(d["other"]["friction_error"], d["dpred"])


def small_box(drift: list[dict]) -> list[dict]:
    return [d for d in drift if d["F"] == campaign_data.SMALL_BOX_FORCE]


def drift_residuals(small: list[dict]) -> tuple[float, list[float]]:
    """(pooled deviation in standard errors, relative residuals) of the small-box predictions."""
    return (sum(drift_sigma(d) for d in small) / math.sqrt(len(small)),
            [d["other"]["friction"] / d["pred"] - 1 for d in small])



def drift_claims(drift: list[dict]) -> list[Claim]:
    """Small box against N = 1000, and the drift model there (at large forces the host's heating
    dominates instead, so the model is tested at small force only)."""
    small = small_box(drift)
    if not small:
        return []
    pooled, resid = drift_residuals(small)
    verdict = ("yes" if abs(pooled) < POOLED_SIGMA_MAX else
               "partly" if all(abs(r) < RESIDUAL_PARTLY for r in resid) else "no")
    n, f = campaign_data.SMALL_BOX_PARTICLES, campaign_data.SMALL_BOX_FORCE
    def rel(d):  # the small box's friction over N = 1000's, minus 1, with its error
        q = d["other"]["friction"] / d["ref"]["friction"]
        return Estimate(q - 1, q * math.hypot(d["other"]["friction_error"] / d["other"]["friction"],
                                              d["ref"]["friction_error"] / d["ref"]["friction"]))
    worst = min((margins.within(rel(d), 0.0, SAME_FRICTION_TOL) for d in small), key=lambda g: g.errors)
    return [Claim("host.small-box", PART, "Sec.~\\ref{sec:drift}", rf"small box: $N={n}$ vs 1000 at $F_{{ex}}={f:g}$",
                  "; ".join(f"$\\varepsilon={d['eps']:g}$:"
                            f" {d['other']['friction']:.3g}$\\pm${d['other']['friction_error']:.2g}"
                            f" vs {d['ref']['friction']:.3g}$\\pm${d['ref']['friction_error']:.2g}" for d in small)
                  + "; worst: " + worst.text(r"|\zeta_N/\zeta_{1000}-1|<", 3), worst.verdict,
                  f"same friction within {100 * SAME_FRICTION_TOL:.0f}\\%? (the lab friction depends on $N$ through the"
                  " host drift)", OWN),
            Claim("host.drift-model", PART, "Sec.~\\ref{sec:drift}",
                  r"drift model at small force: $\zeta_{\rm host}=F/(v-u)$ independent of $N$",
                  "; ".join(f"$\\varepsilon={d['eps']:g}$: {100 * r:+.0f}\\% ({drift_sigma(d):+.1f}$\\sigma$)"
                            for d, r in zip(small, resid)) + f"; pooled {pooled:+.1f}$\\sigma$",
                  verdict, f"measured vs predicted lab friction at $N={n}$ (from $N=1000$); yes if the pooled deviation"
                  f" is within {POOLED_SIGMA_MAX:g} standard errors, partly if not but every residual is below"
                  f" {100 * RESIDUAL_PARTLY:.0f}\\%", OWN)]


def finite_size_claims(table) -> list[Claim]:
    """N = 4000 against N = 1000 at F = 250 and 5000 (eps = 0.9), with the box temperatures."""
    fs = []
    for F in FINITE_SIZE_FORCES:
        a = campaign_data.select(campaign_data.main_sweep(table, 0.9), force=F)
        b = campaign_data.select(table, packing_fraction=campaign_data.PACKING_FRACTION, restitution=0.9,
                                 bare_friction=campaign_data.BARE_FRICTION, force=F, particles=4000)
        if a and b:
            fs.append((F, b[0]["friction"] / a[0]["friction"] - 1, a[0]["temperature"], b[0]["temperature"]))
    if not fs:
        return []
    return [Claim("host.finite-size", PART, "--", r"finite size: $N=4000$ vs $1000$ ($\varepsilon=0.9$)",
                  "; ".join(f"$F={F:g}$: {100 * d:+.0f}\\%, $T$={t4:.3g} vs {t1:.3g}" for F, d, t1, t4 in fs),
                  "note", "the intruder heats the host: $T$ at $F_{ex}=0$ is 1, not at large $F_{ex}$", OWN)]


def claims(c) -> list[Claim]:
    return drift_claims(drift_comparisons(c.table)) + finite_size_claims(c.table)
