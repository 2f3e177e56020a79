# outputs: paper/figures/fig1_friction_models.pdf
# %% [markdown]
# # Fig. 1 (friction from the schematic MCT model): placeholder
#
# The computation behind this figure has not landed yet (MCT solver issue). This notebook writes a clearly
# labelled placeholder so that the paper builds; the issue replaces it with the real figure.

# %%
from microrheology.plotting import placeholder_figure

placeholder_figure("fig1_friction_models", "Fig. 1 (friction from the schematic MCT model)", "MCT solver issue")
