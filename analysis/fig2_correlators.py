# outputs: paper/figures/fig2_correlators.pdf
# %% [markdown]
# # Fig. 2 (intruder correlators, simulation vs model): placeholder
#
# The computation behind this figure has not landed yet (campaign issue). This notebook writes a clearly
# labelled placeholder so that the paper builds; the issue replaces it with the real figure.

# %%
from microrheology.plotting import placeholder_figure

placeholder_figure("fig2_correlators", "Fig. 2 (intruder correlators, simulation vs model)", "campaign issue")
