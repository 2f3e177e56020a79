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
from microrheology.report import claims, host_order as report

records = claims.campaign_records()
psi = {n: report.psi_values(report.host_runs(records, n)) for n in report.SIZES}
history = {n: ho.psi6_history(FULL_CACHE, report.host_runs(records, n, report.LONG_RUN)) for n in report.SIZES}
print({n: (len(p), p.mean(axis=0), np.sqrt(n) * p[:, 0].mean()) for n, p in psi.items()})

# %%
snaps = report.snapshots(FULL_CACHE, report.host_runs(records, 1000, report.LONG_RUN))
st = report.structure(snaps)
r, g6, gr, xi = st["r"], st["g6"], st["gr"], st["xi"]
print("xi", xi, st["xi_error"], "like", st["like"])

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
x0 = report.XI_FROM
ax.semilogy(r, g6[np.searchsorted(r, x0)] * np.exp(-(r - x0) / xi), "C3-", lw=0.8, label=rf"$\xi={xi:.1f}$")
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
write_generated("host_order_numbers.tex", report.NUMBERS.text(report.numbers(psi, history[1000], len(snaps), st, L)))
