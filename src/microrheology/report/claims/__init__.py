"""The claims table: one typed ``Claim`` per statement of the paper (or check of our own, or error of
the printed text), with our number, the verdict and the rule that gave it.

``PARTS`` is the registry, one module per part of the paper: ``schematic`` (Sec. II A, Fig. 1),
``kinetic`` (Sec. III, Fig. 4), ``fits`` (Figs. 2, 3), ``curves`` (Fig. 3), ``large_forces``
(the sqrt(F) law at N = 1000 and N -> infinity) and ``host`` (host drift and box size); each has
its thresholds as named constants at its top. ``all_claims(campaign)`` runs them in order;
``numbers`` has the campaign's numbers for the report that are not claims.
"""
from __future__ import annotations

from microrheology.report.claims import curves, fits, host, kinetic, large_forces, schematic
from microrheology.report.claims.data import (EPS_NAMES, MIN_FORCES_FOR_FIT, RESTITUTIONS, Campaign, campaign_paths,
                                              campaign_records, friction_fit, friction_points, load_campaign,
                                              main_by_restitution, runs_at)
from microrheology.report.claims.host import drift_comparisons, drift_residuals, drift_share, drift_sigma, small_box
from microrheology.report.claims.large_forces import DILUTE as DILUTE_PACKING_FRACTIONS
from microrheology.report.claims.numbers import (CAMPAIGN_NUMBERS, COST_NUMBERS, DRIFT_NUMBERS, ERRCHECK_MIN_RUNS,
                                                 OWN_ERROR_RUNS, PLACEHOLDERS, SMALL_FORCE_NUMBERS, campaign_cost,
                                                 campaign_numbers, drift_numbers, drift_table, error_check, fits_table,
                                                 small_force_budget, small_force_budget_table, small_force_numbers)
from microrheology.report.claims.registry import (KINDS, OWN, PAPER, PRINTED, Claim, Part, claims_table, collect,
                                                  count_macros)

PARTS = (Part(schematic.PART, schematic.claims, needs_data=False),
         Part(kinetic.PART, kinetic.claims, needs_data=False),
         Part(fits.PART, fits.claims),
         Part(curves.PART, curves.claims),
         Part(large_forces.PART, large_forces.claims),
         Part(host.PART, host.claims))


def all_claims(campaign: Campaign | None) -> list[Claim]:
    """The claims of every part, in table order (``campaign`` None: no campaign data)."""
    return collect(PARTS, campaign)


__all__ = ["PARTS", "all_claims", "Claim", "Part", "KINDS", "PAPER", "OWN", "PRINTED", "claims_table", "count_macros",
           "Campaign", "load_campaign", "campaign_paths", "campaign_records", "main_by_restitution", "friction_points",
           "friction_fit", "runs_at", "RESTITUTIONS", "EPS_NAMES", "MIN_FORCES_FOR_FIT", "DILUTE_PACKING_FRACTIONS",
           "drift_comparisons", "drift_residuals", "drift_share", "drift_sigma", "small_box", "CAMPAIGN_NUMBERS",
           "COST_NUMBERS", "DRIFT_NUMBERS", "SMALL_FORCE_NUMBERS", "PLACEHOLDERS", "OWN_ERROR_RUNS",
           "ERRCHECK_MIN_RUNS",
           "campaign_cost", "campaign_numbers", "drift_numbers", "drift_table", "error_check", "fits_table",
           "small_force_budget", "small_force_budget_table", "small_force_numbers"]
