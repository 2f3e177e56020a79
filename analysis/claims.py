# ---
# jupyter:
#   jupytext:
#     formats: ipynb,py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
#       format_version: '1.3'
#       jupytext_version: 1.19.7
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %%
# depends: data/campaign/friction.csv data/campaign/correlators.csv data/campaign/verification.csv data/campaign/runs/*.json data/calibration/*.json
# outputs: paper/generated/claims_table.tex paper/generated/claims_numbers.tex paper/generated/campaign_numbers.tex paper/generated/fits_table.tex paper/generated/small_force_budget.tex paper/generated/small_force_numbers.tex paper/generated/drift_table.tex paper/generated/drift_numbers.tex paper/generated/campaign_cost.tex paper/generated/campaign_cost_numbers.tex paper/generated/error_check.tex paper/generated/provenance_audit.tex paper/generated/provenance_audit_numbers.tex

# %% [markdown]
# # The claims table
#
# One row per claim of the paper's text, each with our number and a verdict computed here from
# the model, the kinetic theory and the committed simulation campaign (never typed by hand).
# Thresholds that turn prose into a test are stated in the row. Verdicts: **yes** (reproduced),
# **no** (contradicted), **partly**, **open** (our data cannot decide, e.g. error bars too large).
# The checks themselves are `microrheology.report.claims`.

# %%
from microrheology import paths
from microrheology.campaign import verify
from microrheology.plotting import write_generated
from microrheology.report import audit, claims, latex

FRICTION, CORRELATORS = claims.campaign_paths()
HAVE_DATA = FRICTION.exists() and CORRELATORS.exists()

# %% [markdown]
# ## Schematic model (Fig. 1) and kinetic theory
# Fig. 1's claims on the formulation the report uses, with the printed one's verdict as a note;
# then the exact properties of the kinetic theory's friction.

# %%
rows = claims.mct_rows() + claims.kinetic_rows()

# %% [markdown]
# ## Simulation and fits
# Correlator fits, the shape of the main sweep's friction curves (collapse at large forces, the
# minimum, the small-force plateau, the sqrt(F) law), its dependence on density, bare friction
# and box size; the host's drift with the intruder (`microrheology.drift`: zeta_host does not
# depend on N, so the lab friction at another N follows from the N = 1000 one); the small-force
# friction against eps; the dilute points against kinetic theory and the Boltzmann / Enskog drag.

# %%
if HAVE_DATA:
    camp = claims.load_campaign()
    drift = claims.drift_comparisons(camp.table)
    rows += claims.correlator_fit_rows(camp.fits)
    rows += [claims.collapse_row(camp.main), claims.minimum_row(camp.main), claims.plateau_row(camp.main)]
    rows += claims.exponent_rows(camp.main) + claims.large_force_rows(camp.table) + claims.density_rows(camp.table)
    rows += claims.dilute_host_rows(camp.table)
    rows += claims.bare_friction_rows(camp.table) + claims.finite_size_rows(camp.table)
    rows += claims.drift_rows(drift)
    rows += claims.small_force_rows(camp.main, camp.records) + claims.low_density_rows(camp.table)
else:
    rows += claims.NO_DATA_ROWS

# %% [markdown]
# ## The campaign's numbers for the report
# Its size and cost, the error budget at small forces (what 5 percent error bars would still
# cost), the cost of `make data` by sweep, the batch-means error bars against the scatter between
# runs, the host-drift table and the fits table. Without campaign data: placeholders.

# %%
if HAVE_DATA:
    budget, more_hours = claims.small_force_budget(camp)
    cost_table, cost_numbers = claims.campaign_cost(camp.records)
    texts = {
        "drift_table.tex": claims.drift_table(drift),
        "drift_numbers.tex": claims.DRIFT_NUMBERS.text(claims.drift_numbers(camp.main, drift)),
        "campaign_numbers.tex": claims.CAMPAIGN_NUMBERS.text(claims.campaign_numbers(camp)),
        "small_force_budget.tex": claims.small_force_budget_table(budget),
        "small_force_numbers.tex": claims.SMALL_FORCE_NUMBERS.text(claims.small_force_numbers(camp, more_hours)),
        "campaign_cost.tex": cost_table,
        "campaign_cost_numbers.tex": claims.COST_NUMBERS.text(cost_numbers),
        "error_check.tex": claims.error_check(camp.records),
        "fits_table.tex": claims.fits_table(camp),
    }
    verification = verify.read_verification(paths.VERIFICATION_TABLE)
    texts["provenance_audit.tex"] = audit.audit_table(audit.audit_rows(camp.records, verification))
    texts["provenance_audit_numbers.tex"] = audit.AUDIT_NUMBERS.text(audit.audit_numbers(camp.records, verification))
else:
    texts = dict(claims.PLACEHOLDERS, **{"provenance_audit.tex": latex.NO_DATA,
                                         "provenance_audit_numbers.tex": audit.AUDIT_NUMBERS.placeholder()})
for name, text in texts.items():
    write_generated(name, text)

# %% [markdown]
# ## The table

# %%
write_generated("claims_table.tex", claims.claims_table(rows))
write_generated("claims_numbers.tex", latex.macros(claims.verdict_counts(rows)))
for r in rows:
    print(r[3], "|", r[1], "|", r[2])
