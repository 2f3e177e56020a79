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
# depends: data/campaign/runs/*.json data/campaign/runs/*.sim.npz
# outputs: paper/figures/report_host_order.pdf paper/generated/host_order_numbers.tex

# %% [markdown]
# # Is the host the paper's? Order and demixing of the phi = 0.8, eps = 0.9 host
#
# The composition is not printed (50:50 assumed). From the committed runs of the main sweep at
# small forces (F <= 10, where the intruder disturbs the host least): the global and local psi6
# against N and against time within the 4000-time-unit runs, and from their final
# configurations the orientational correlation g6(r), the species-resolved g(r) and the share of
# like-species neighbours against a random assignment (`microrheology.host_order`).

# %%
import numpy as np

from microrheology import host_order as ho
from microrheology.paths import FULL_CACHE
from microrheology.plotting import figure, save_figure, write_generated
from microrheology.report import claims, latex

NUMBERS = latex.MacroFile(("HORunsSmall", "HORunsLarge", "HOPsiSmall", "HOPsiLarge", "HOScaledSmall", "HOScaledLarge",
                           "HOLocal", "HOPsiEarly", "HOPsiLate", "HOLocalEarly", "HOLocalLate", "HOSnapshots", "HOXi",
                           "HOXiErr", "HOLike", "HOLikeRandom", "HOBox"))
SNAPSHOTS, BINS = 40, np.linspace(0.0, 35.0, 141)


def host_runs(n, min_duration=0.0):
    return [r for r in claims.campaign_records() if (p := r["parameters"])["packing_fraction"] == 0.8
            and p["restitution"] == 0.9 and p["bare_friction"] == 1.0 and p.get("pull_slope", 0.0) == 0.0
            and p["particles"] == n and p["pulling_force"] <= 10 and p["duration"] >= min_duration]


runs = {n: host_runs(n) for n in (250, 1000)}
psi = {n: np.array([[r["summary"]["psi6"], r["summary"]["psi6_local"]] for r in rs]) for n, rs in runs.items()}
long = {n: host_runs(n, 4000.0) for n in (250, 1000)}
history = {n: ho.psi6_history(FULL_CACHE, rs) for n, rs in long.items()}
print({n: (len(rs), psi[n].mean(axis=0), np.sqrt(n) * psi[n][:, 0].mean()) for n, rs in runs.items()})

# %%
snaps = [ho.snapshot(FULL_CACHE, r) for r in long[1000][:SNAPSHOTS]]
g6 = np.nanmean([ho.orientational_correlation(*s, BINS) for s in snaps], axis=0)
gr = {k: np.mean([ho.pair_correlations(*s, BINS)[k] for s in snaps], axis=0) for k in ("ss", "sb", "bb")}
like = np.mean([ho.like_neighbour_fraction(*s) for s in snaps], axis=0)
r = 0.5 * (BINS[1:] + BINS[:-1])
xi, dxi = ho.correlation_length(r, g6, 6.0)
print("xi", xi, dxi, "like", like)

# %%
fig = figure(5.0)
ax = fig.add_subplot(2, 2, 1)
pos, rad, L, intr = snaps[0]
p6 = np.abs(ho.psi6(pos, rad, L, intr))
host = np.arange(len(rad)) != intr
big = rad == rad[host].max()
sc = ax.scatter(pos[host, 0], pos[host, 1], s=(rad[host] * 1.6) ** 2, c=p6[host], cmap="viridis", vmin=0, vmax=1,
                edgecolors=np.where(big[host], "k", "none"), linewidths=0.3)
ax.plot(*pos[intr], "r*", ms=6)
ax.set(xlim=(0, L), ylim=(0, L), xticks=[], yticks=[], aspect="equal", title=r"$|\psi_6|$, rim: large disks")
fig.colorbar(sc, ax=ax, fraction=0.046)
ax = fig.add_subplot(2, 2, 2)
ax.semilogy(r, g6, "k.", ms=3)
ax.semilogy(r, g6[np.searchsorted(r, 6.0)] * np.exp(-(r - 6.0) / xi), "C3-", lw=0.8, label=rf"$\xi={xi:.1f}$")
ax.set(xlabel="$r$", ylabel=r"$g_6(r)$", ylim=(1e-3, 1))
ax.legend(frameon=False, fontsize=6)
ax = fig.add_subplot(2, 2, 3)
for k, c in zip(gr, ("C0", "C2", "C1")):
    ax.plot(r, gr[k], c, lw=0.8, label=k)
ax.set(xlabel="$r$", ylabel="$g(r)$", xlim=(0, 15))
ax.legend(frameon=False, fontsize=6)
ax = fig.add_subplot(2, 2, 4)
for n, c in ((250, "C0"), (1000, "C3")):
    t = np.linspace(0, 4000, len(history[n]) + 1)[1:]
    ax.plot(t, np.sqrt(n) * history[n][:, 0] / 10, c, lw=0.8, label=rf"$\sqrt{{N}}|\langle\psi_6\rangle|/10$, $N={n}$")
    ax.plot(t, history[n][:, 1], c, ls="--", lw=0.8, label=rf"$\langle|\psi_6|\rangle$, $N={n}$")
ax.set(xlabel="time", ylim=(0, 1))
ax.legend(frameon=False, fontsize=5)
fig.tight_layout(pad=0.3)
save_figure(fig, "report_host_order")

# %%
tenth = len(history[1000]) // 10
write_generated("host_order_numbers.tex", NUMBERS.text({
    "HORunsSmall": len(runs[250]), "HORunsLarge": len(runs[1000]),
    "HOPsiSmall": f"{psi[250][:, 0].mean():.2f}", "HOPsiLarge": f"{psi[1000][:, 0].mean():.2f}",
    "HOScaledSmall": f"{np.sqrt(250) * psi[250][:, 0].mean():.1f}",
    "HOScaledLarge": f"{np.sqrt(1000) * psi[1000][:, 0].mean():.1f}", "HOLocal": f"{psi[1000][:, 1].mean():.2f}",
    "HOPsiEarly": f"{history[1000][:tenth, 0].mean():.3f}", "HOPsiLate": f"{history[1000][-tenth:, 0].mean():.3f}",
    "HOLocalEarly": f"{history[1000][:tenth, 1].mean():.3f}", "HOLocalLate": f"{history[1000][-tenth:, 1].mean():.3f}",
    "HOSnapshots": len(snaps), "HOXi": f"{xi:.1f}", "HOXiErr": f"{dxi:.1f}", "HOLike": f"{like[0]:.3f}",
    "HOLikeRandom": f"{like[1]:.3f}", "HOBox": f"{L:.0f}"}))
