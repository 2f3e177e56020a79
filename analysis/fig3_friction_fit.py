# outputs: paper/figures/fig3_friction_fit.pdf
# %% [markdown]
# # Fig. 3 (friction, simulation vs model): placeholder
#
# The computation behind this figure has not landed yet (campaign issue). This notebook writes a clearly
# labelled placeholder so that the paper builds; the issue replaces it with the real figure.

# %%
from microrheology.plotting import placeholder_figure

placeholder_figure("fig3_friction_fit", "Fig. 3 (friction, simulation vs model)", "campaign issue")
