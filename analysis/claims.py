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
# depends: data/campaign/friction.csv data/campaign/correlators.csv data/campaign/verification.csv
# depends: data/campaign/runs/*.json data/calibration/*.json
# outputs: paper/generated/claims_table.tex paper/generated/claims_numbers.tex paper/generated/campaign_numbers.tex
# outputs: paper/generated/fits_table.tex paper/generated/small_force_budget.tex paper/generated/small_force_numbers.tex
# outputs: paper/generated/drift_table.tex paper/generated/drift_numbers.tex paper/generated/campaign_cost.tex
# outputs: paper/generated/campaign_cost_numbers.tex paper/generated/error_check.tex
# outputs: paper/generated/provenance_audit.tex paper/generated/provenance_audit_numbers.tex

# %% [markdown]
# # The claims table
#
# One typed claim per statement of the paper (``microrheology.report.claims.Claim``): the paper's
# words and where they are printed, our number, the verdict and the rule with its thresholds, and
# its kind: a claim of the paper, a check of our own model and runs, or an error of the printed
# text. Verdicts: **yes** (reproduced), **no** (contradicted), **partly** (the rule says which
# part), **open** (our data cannot decide), **note** (own checks: a number, no claim), **error**
# (printed text). The registry `claims.PARTS` has one module per part of the paper, each with its
# thresholds at the top; this notebook only loops over it.

# %%
from microrheology import paths
from microrheology.campaign import reader as campaign_data
from microrheology.plotting import write_generated
from microrheology.report import audit, claims, latex

FRICTION, CORRELATORS = claims.campaign_paths()
HAVE_DATA = FRICTION.exists() and CORRELATORS.exists()
camp = claims.load_campaign() if HAVE_DATA else None

# %% [markdown]
# ## The claims, part by part

# %%
rows = []
for part in claims.PARTS:
    new = claims.collect([part], camp)
    rows += new
    print(f"== {part.name}: {len(new)} rows")
    for c in new:
        print(f"   {c.kind:7s} {c.verdict:6s} {c.key}: {c.number}")

# %% [markdown]
# ## The campaign's numbers for the report
# Its size and cost, the error budget at small forces (what 5 percent error bars would still
# cost), the cost of `make data` by sweep, the batch-means error bars against the scatter between
# runs, the host-drift table and the fits table. Without campaign data: placeholders.

# %%
if HAVE_DATA:
    drift = claims.drift_comparisons(camp.table)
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
    verification = campaign_data.read_verification(paths.VERIFICATION_TABLE)
    texts["provenance_audit.tex"] = audit.audit_table(audit.audit_rows(camp.records, verification))
    texts["provenance_audit_numbers.tex"] = audit.AUDIT_NUMBERS.text(audit.audit_numbers(camp.records, verification))
else:
    texts = dict(claims.PLACEHOLDERS, **{"provenance_audit.tex": latex.NO_DATA,
                                         "provenance_audit_numbers.tex": audit.AUDIT_NUMBERS.placeholder()})
for name, text in texts.items():
    write_generated(name, text)

# %% [markdown]
# ## The table and its counts, by kind

# %%
write_generated("claims_table.tex", claims.claims_table(rows))
counts = claims.count_macros(rows)
write_generated("claims_numbers.tex", latex.macros(counts))
print(counts)
