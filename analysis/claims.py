# depends: data/campaign/friction.csv data/campaign/correlators.csv data/campaign/runs/*.json data/calibration/*.json
# outputs: paper/generated/claims_table.tex paper/generated/claims_numbers.tex paper/generated/campaign_numbers.tex paper/generated/fits_table.tex paper/generated/small_force_budget.tex paper/generated/small_force_numbers.tex paper/generated/drift_table.tex paper/generated/drift_numbers.tex paper/generated/campaign_cost.tex paper/generated/campaign_cost_numbers.tex paper/generated/error_check.tex
# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # The claims table
#
# One row per claim of the paper's text, each with our number and a verdict computed here from
# the model, the kinetic theory and the committed simulation campaign (never typed by hand).
# Thresholds that turn prose into a test are stated in the row. Verdicts: **yes** (reproduced),
# **no** (contradicted), **partly**, **open** (our data cannot decide, e.g. error bars too large).

# %%
import math

import numpy as np

from microrheology import drift as drift_model
from microrheology import fit, kinetic
from microrheology.campaign import plan, tables
from microrheology.mct import fig1_claims as evidence
from microrheology.paths import DATA_DIR
from microrheology.plotting import write_generated

FRICTION = DATA_DIR / "campaign" / "friction.csv"
CORRELATORS = DATA_DIR / "campaign" / "correlators.csv"
HAVE_DATA = FRICTION.exists() and CORRELATORS.exists()
rows = []  # (section, claim, our number, verdict, note)


def add(section, claim, number, verdict, note=""):
    rows.append((section, claim, number, verdict, note))


def yesno(ok):
    return "yes" if ok else "no"


# %% [markdown]
# ## Schematic model (Fig. 1): claims checked on the formulation the report uses and on the printed one

# %%
SIGMAS = (-0.1, -0.05, -0.01, -0.001)
FORCES = np.logspace(-2, 4, 31)
V_A = 200.0
verdicts = {}
for form in ("real-prefactor-abs", "printed"):
    curves = evidence.compute_curves(form, V_A, SIGMAS, FORCES)
    verdicts[form] = {key: (text, ok, detail) for key, text, ok, detail in evidence.claims(curves)}
def shorten(detail, width=80):
    parts, out = detail.split("; "), []
    for p in parts:
        if len("; ".join(out + [p])) > width:
            return "; ".join(out) + "; \\ldots"
        out.append(p)
    return "; ".join(out)


for key, (text, ok, detail) in verdicts["real-prefactor-abs"].items():
    ok_printed = verdicts["printed"][key][1]
    add("MCT", text, shorten(detail), yesno(ok),
        f"printed Eq.~(2): {yesno(ok_printed)}")

# %% [markdown]
# ## Kinetic theory

# %%
y = np.logspace(-3, 5, 41)
curves = [kinetic.friction(y * z0**2 / 4.0, z0, 4.0, 1.0) / z0 for z0 in (0.1, 1, 10, 50)]
spread = float(np.max(np.ptp(np.array(curves), axis=0) / np.min(curves, axis=0)))
add("KT", r"$\zeta/\zeta_0$ collapses as a function of $F_{ex}/\zeta_0^2$", f"spread {spread:.0e}", "yes",
    "exact: depends on $F_{ex}m/(\\zeta_0^2l_0)$ only")
big = np.array([1e6, 1e8])
ratio = kinetic.friction(big, 1.0, 4.0, 1.0) / kinetic.friction_ballistic_limit(big, 1.0, 4.0, 1.0)
add("KT", r"ballistic limit $\zeta=\sqrt{2mF_{ex}/l_0}$, independent of $\zeta_0$",
    f"ratio {ratio[0]:.4f} at $y=10^6$", yesno(abs(ratio[0] - 1) < 0.01), "")
add("KT", r"free path $l_0=\rho^{-1}\sigma_{cr}$", "not a length", "no",
    r"code uses $l_0=1/(\rho\sigma_{cr})$, $\sigma_{cr}=2(R_0+R)$ in 2D")

# %% [markdown]
# ## Simulation and fits

# %%
numbers = []
if HAVE_DATA:
    table = tables.read_table(FRICTION)
    main = {eps: [r for r in tables.select(table, packing_fraction=0.8, restitution=eps, bare_friction=1.0,
                                           particles=1000)] for eps in (0.9, 0.7, 0.1)}
    main = {eps: r for eps, r in main.items() if r}
    fits = fit.campaign_fits(CORRELATORS)
    all_eps = (0.9, 0.7, 0.1)
    complete = all(e in fits for e in all_eps)
    missing_eps = [e for e in all_eps if e not in fits]
    # fit quality at F = 250 vs F = 1 (eps = 0.9): the paper's procedure (s = 1) and with a time scale
    for name, label in (("two-parameter", "model time = simulation time"), ("time-scale", "free time scale")):
        if 0.9 not in fits:
            break
        f = fits[0.9][name]
        r1, r250 = f.rms_by_force[1.0], f.rms_by_force[250.0]
        scale = f", $s={f.time_scale:.2g}$" if name == "time-scale" else ""
        add("Fit", r"model fits $\phi_s$ well at $F_{ex}=250$, with deviations at $F_{ex}=1$ ($\varepsilon=0.9$)",
            f"rms {r250:.3f} at 250, {r1:.3f} at 1 ({label}{scale})", yesno(r250 < r1 and r250 < 0.05),
            "Re $\\phi_s$, $q=\\pi$ along $F$; yes if rms(250) $<$ rms(1) and $<0.05$")
    for name in ("two-parameter", "time-scale"):
        s_fit = {e: fits[e][name].sigma for e in all_eps if e in fits}
        v_fit = {e: fits[e][name].v_A for e in all_eps if e in fits}
        txt = ", ".join(f"{s_fit[e]:.3g}$\\pm${fits[e][name].sigma_error:.1g}" for e in s_fit)
        ordered = complete and abs(s_fit[0.9]) < abs(s_fit[0.7]) < abs(s_fit[0.1])
        add("Fit", r"fitted $|\sigma|$ grows as $\varepsilon$ decreases (0.9, 0.7, 0.1)", f"{txt} ({name})",
            yesno(ordered) if complete else "open", "paper: $-0.05, -0.09, -0.13$"
            + (f"; no data for $\\varepsilon$={missing_eps}" if missing_eps else ""))
        add("Fit", r"fitted $v_A$ = 200, 300, 600 for $\varepsilon=0.9, 0.7, 0.1$",
            ", ".join(f"{v_fit[e]:.3g}" for e in v_fit) + f" ({name})",
            yesno(all(abs(math.log(v_fit[e] / fit.PAPER_PARAMETERS[e][0])) < math.log(1.5) for e in v_fit))
            if complete else "open", "yes if within a factor 1.5 of the paper's")

    # collapse for F >~ 500 and the common minimum
    def curve(eps):
        sel = [r for r in main[eps] if np.isfinite(r["friction"]) and r["friction"] > 0]
        return (np.array([r["force"] for r in sel]), np.array([r["friction"] for r in sel]),
                np.array([r["friction_error"] for r in sel]))

    spreads = []
    for F in sorted({r["force"] for r in main[0.9] if r["force"] >= 500}):
        z = [dict(zip(curve(e)[0], curve(e)[1])).get(F, math.nan) for e in main]
        spreads.append(np.nanmax(z) / np.nanmin(z) - 1)
    coll = float(np.max(spreads)) if spreads else math.nan
    add("Sim", r"simulated $\zeta$ for $\varepsilon=0.9,0.7,0.1$ follow one curve for $F_{ex}\gtrsim500$",
        f"max spread {100 * coll:.0f}\\%", yesno(coll < 0.1) if len(main) == 3 else "open", "yes if max/min $-1<10\\%$ at every $F\\ge500$")
    # the minimum over the resolved points (relative error <= 10 %); an unresolved point counts
    # against it only if it lies more than 2 sigma below (an argmin over 50 % error bars is noise)
    minima, below = {}, {}
    for eps in main:
        F, z, dz = curve(eps)
        ok = dz / z <= 0.1
        minima[eps] = F[ok][int(np.argmin(z[ok]))] if ok.any() else math.nan
        zmin = z[ok].min() if ok.any() else math.nan
        below[eps] = [f for f, zz, d in zip(F[~ok], z[~ok], dz[~ok]) if zz + 2 * d < zmin]
    ratio_min = max(minima.values()) / min(minima.values())
    significant = any(below.values())
    add("Sim", r"the friction minimum is similar for all $\varepsilon$",
        ", ".join(f"$\\varepsilon={e}$: $F_{{min}}={minima[e]:g}$" for e in minima),
        yesno(ratio_min <= 2.5 and not significant) if len(main) == 3 else "open",
        "minimum over points with relative error $\\le10\\%$; yes if the minima lie within a factor 2.5 "
        "(one to two grid steps) and no less precise point lies $2\\sigma$ below"
        + ("; below: " + ", ".join(f"$\\varepsilon={e}$: $F=" + ",".join(f"{x:g}" for x in b) + "$" for e, b in below.items() if b) if significant else ""))
    # small-force plateau and error bars
    rel = {eps: [r["friction_error"] / r["friction"] for r in main[eps] if r["force"] <= 2 and r["friction"] > 0]
           for eps in main}
    worst = {e: (max(v) if v else math.inf) for e, v in rel.items()}
    # plateau seen: the two smallest forces with <= 10 % error agree within 2 combined standard errors
    plateau = {}
    for e in main:
        good = sorted((r for r in main[e] if r["friction"] > 0 and r["friction_error"] <= 0.1 * r["friction"]),
                      key=lambda r: r["force"])[:2]
        if len(good) == 2:
            a_, b_ = good
            zs = (a_["friction"] - b_["friction"]) / math.hypot(a_["friction_error"], b_["friction_error"])
            zh = ((a_["friction_host_frame"] - b_["friction_host_frame"])
                  / math.hypot(a_["friction_host_frame_error"], b_["friction_host_frame_error"]))
            plateau[e] = (a_["force"], b_["force"], zs, zh)
    seen = {e: abs(p[2]) < 2 for e, p in plateau.items()}
    add("Sim", r"a linear-response plateau at small forces, visible only for $\varepsilon=0.1$",
        "; ".join(f"$\\varepsilon={e:g}$: $\\zeta({p[0]:g})-\\zeta({p[1]:g})$ = {p[2]:+.1f}$\\sigma$"
                  f" (host frame {p[3]:+.1f}$\\sigma$)" for e, p in plateau.items())
        + "; rel.\\ error at $F\\le2$: " + ", ".join(f"{100 * worst[e]:.0f}\\%" for e in worst),
        ("yes" if seen.get(0.1) and not any(seen.get(e) for e in (0.9, 0.7)) else "no")
        if len(plateau) == 3 else "open",
        "plateau seen where the two smallest forces with $\\le10\\%$ error agree within $2\\sigma$;"
        " at $N=1000$ the small-force friction is set largely by the host's drift, Sec.~\\ref{sec:drift}:"
        " the lab friction is compressed toward $N\\zeta_0$ ($\\zeta\\approx\\zeta_h/(1+\\zeta_h/N_h\\zeta_0)$),"
        " so a flat lab friction close to $N\\zeta_0$ is no proof of linear response")
    # square-root law at large forces
    def large_force_exponent(F, z, dz):  # weighted log-log slope over F >= 500, error scaled by chi2
        m = F >= 500
        if m.sum() < 3:
            return None
        w = 1.0 / np.maximum(dz[m] / z[m], 1e-3) ** 2
        A = np.vstack([np.log(F[m]), np.ones(m.sum())]).T
        cov = np.linalg.inv(A.T @ (A * w[:, None]))
        coef = cov @ (A.T @ (w * np.log(z[m])))
        resid = np.log(z[m]) - A @ coef
        chi2 = float(np.sum(w * resid**2) / max(m.sum() - 2, 1))
        return coef[0], math.sqrt(cov[0, 0] * max(chi2, 1.0))

    expo, expo_host = {}, {}
    for eps in main:
        F, z, dz = curve(eps)
        if (e := large_force_exponent(F, z, dz)) is not None:
            expo[eps] = e
        big = [r for r in main[eps] if r["force"] >= 500 and r["friction_host_frame"] > 0]
        if (e := large_force_exponent(np.array([r["force"] for r in big]),
                                      np.array([r["friction_host_frame"] for r in big]),
                                      np.array([r["friction_host_frame_error"] for r in big]))) is not None:
            expo_host[eps] = e
    add("Sim", r"$\zeta\propto\sqrt{F_{ex}}$ at large forces",
        ", ".join(f"{a:.2f}$\\pm${b:.2f}" for a, b in expo.values()) + " ($F\\ge500$)",
        yesno(all(abs(a - 0.5) < max(2 * b, 0.05) for a, b in expo.values())),
        "exponent of a weighted log-log fit per $\\varepsilon$; yes if within $2\\sigma$ (or 0.05) of 1/2")
    if expo_host:
        add("Ours", r"\ldots in the host frame (Sec.~\ref{sec:drift})",
            ", ".join(f"{a:.2f}$\\pm${b:.2f}" for a, b in expo_host.values()) + " ($F\\ge500$)",
            yesno(all(abs(a - 0.5) < max(2 * b, 0.05) for a, b in expo_host.values())),
            "the drift share grows with $\\zeta$ and lowers the lab exponent; the host heats too (Sec.~\\ref{sec:campaign})")
    # density independence of the exponent
    dens = {}
    for phi in (0.5, 0.2, 0.05):
        sel = [r for r in tables.select(table, packing_fraction=phi, restitution=0.9, bare_friction=1.0)
               if np.isfinite(r["friction"])]
        if len(sel) >= 2:
            F = np.array([r["force"] for r in sel]); z = np.array([r["friction"] for r in sel])
            dens[phi] = float(np.polyfit(np.log(F), np.log(z), 1)[0])
    if dens:
        add("Sim", r"the large-force law is independent of packing fraction",
            ", ".join(f"$\\varphi={p:g}$: {e:.2f}" for p, e in dens.items()), yesno(all(abs(e - 0.5) < 0.1 for e in dens.values())),
            "log-log slope over $F=250\\ldots5000$, $\\varepsilon=0.9$; yes if within 0.1 of 1/2")
    # bare-friction independence at large forces
    zdep = []
    for z0 in (0.5, 2.0):
        for F in (1000.0, 5000.0):
            a = tables.select(table, packing_fraction=0.8, restitution=0.9, bare_friction=z0, force=F)
            b = tables.select(table, packing_fraction=0.8, restitution=0.9, bare_friction=1.0, force=F, particles=1000)
            if a and b:
                zdep.append((z0, F, (a[0]["friction"] - b[0]["friction"]) / b[0]["friction"],
                             a[0]["friction_host_frame"] / b[0]["friction_host_frame"] - 1))
    if zdep:
        # the kinetic theory predicts zeta(z0) - zeta(1) ~ (z0 - 1)/3 at large forces: tiny relative change
        add("Sim", r"at large forces $\zeta$ is independent of $\zeta_0$",
            ", ".join(f"$\\zeta_0={z:g}$, $F={F:g}$: {100 * d:+.0f}\\%" for z, F, d, _ in zdep),
            yesno(all(abs(d) < 0.1 for _, _, d, _ in zdep)), "relative to $\\zeta_0=1$; yes if within 10\\%")
        # the host's drift u/v ~ zeta/(zeta0 N) is larger for smaller zeta0: compare in the host frame
        add("Ours", r"\ldots in the host frame, $\zeta_{\rm host}=F/(v-u)$ (Sec.~\ref{sec:drift})",
            ", ".join(f"$\\zeta_0={z:g}$, $F={F:g}$: {100 * h:+.0f}\\%" for z, F, _, h in zdep),
            yesno(all(abs(h) < 0.1 for *_, h in zdep)), "relative to $\\zeta_0=1$; yes if within 10\\%")
    # finite size
    fs = []
    for F in (250.0, 5000.0):
        a = tables.select(table, packing_fraction=0.8, restitution=0.9, bare_friction=1.0, force=F, particles=1000)
        b = tables.select(table, packing_fraction=0.8, restitution=0.9, bare_friction=1.0, force=F, particles=4000)
        if a and b:
            fs.append((F, b[0]["friction"] / a[0]["friction"] - 1, a[0]["temperature"], b[0]["temperature"]))
    if fs:
        add("Ours", r"finite size: $N=4000$ vs $1000$ ($\varepsilon=0.9$)",
            "; ".join(f"$F={F:g}$: {100 * d:+.0f}\\%, $T$={t1:.3g} vs {t4:.3g}" for F, d, t1, t4 in fs),
            "note", "the intruder heats the host: $T$ at $F_{ex}=0$ is 1, not at large $F_{ex}$")
    # Finite size through the total momentum: the host drifts with the intruder (microrheology.drift;
    # the table's host_velocity and friction_host_frame columns). Drift model: zeta_host does not
    # depend on N, so the lab friction at another N follows from the N = 1000 one.
    def host_frame(row):  # (zeta_host, its error, u / v); "particles" counts the intruder
        zh, dzh = row["friction_host_frame"], row["friction_host_frame_error"]
        return zh, dzh, row["host_velocity"] / row["intruder_velocity"]

    drift = []
    drift_numbers = {"DriftPooledSigma": "--", "DriftResidualLow": "--", "DriftResidualHigh": "--"}
    pairs = [(eps, plan.SMALL_BOX_FORCE, plan.SMALL_BOX_PARTICLES, 1000) for eps in (0.9, 0.7, 0.1)]
    pairs += [(0.9, F, 4000, 1000) for F in (250.0, 5000.0)]
    for eps, F, n_other, n_ref in pairs:
        a_ = tables.select(table, packing_fraction=0.8, restitution=eps, bare_friction=1.0, force=F, particles=n_ref)
        b_ = tables.select(table, packing_fraction=0.8, restitution=eps, bare_friction=1.0, force=F, particles=n_other)
        if a_ and b_ and a_[0]["friction_host_frame"] > 0 and b_[0]["friction"] > 0:
            zh, dzh, share = host_frame(a_[0])
            pred, dpred = drift_model.lab_friction(zh, dzh, F, n_other, 1.0)
            zh2, dzh2, _ = host_frame(b_[0])
            drift.append(dict(eps=eps, F=F, n_other=n_other, ref=a_[0], other=b_[0], zh=zh, dzh=dzh,
                              share=share, zh2=zh2, dzh2=dzh2, pred=pred, dpred=dpred))
    if drift:
        def zsig(d):  # measured minus drift-model prediction, in combined standard errors
            return (d["other"]["friction"] - d["pred"]) / math.hypot(d["other"]["friction_error"], d["dpred"])
        small = [d for d in drift if d["F"] == plan.SMALL_BOX_FORCE]
        if small:
            add("Ours", rf"small box: $N={plan.SMALL_BOX_PARTICLES}$ vs 1000 at $F_{{ex}}={plan.SMALL_BOX_FORCE:g}$",
                "; ".join(f"$\\varepsilon={d['eps']:g}$: {d['other']['friction']:.3g}$\\pm${d['other']['friction_error']:.2g}"
                          f" vs {d['ref']['friction']:.3g}$\\pm${d['ref']['friction_error']:.2g}" for d in small),
                yesno(all(abs(d["other"]["friction"] / d["ref"]["friction"] - 1) < 0.05 for d in small)),
                "same friction within 5\\%? (the lab friction depends on $N$ through the host drift, Sec.~\\ref{sec:drift})")
            # the drift model at small force only: at large forces the host's heating dominates instead
            pooled_sigma = sum(zsig(d) for d in small) / math.sqrt(len(small))
            resid = [d["other"]["friction"] / d["pred"] - 1 for d in small]
            verdict = ("yes" if abs(pooled_sigma) < 2 else
                       "partly" if all(abs(r) < 0.15 for r in resid) else "no")
            add("Ours", r"drift model at small force: $\zeta_{\rm host}=F/(v-u)$ independent of $N$",
                "; ".join(f"$\\varepsilon={d['eps']:g}$: {100 * r:+.0f}\\% ({zsig(d):+.1f}$\\sigma$)"
                          for d, r in zip(small, resid)) + f"; pooled {pooled_sigma:+.1f}$\\sigma$",
                verdict,
                f"measured vs predicted lab friction at $N={plan.SMALL_BOX_PARTICLES}$ (from $N=1000$); yes if the pooled "
                "deviation is within 2 standard errors, partly if not but every residual is below 15\\%")
            drift_numbers = {"DriftPooledSigma": f"{pooled_sigma:.1f}",
                             "DriftResidualLow": f"{100 * min(resid):.0f}", "DriftResidualHigh": f"{100 * max(resid):.0f}"}
        def pm(x, dx):  # value +- error, no exponents
            return (f"{x:.0f}$\\pm${dx:.0f}" if x >= 1000 else f"{x:.3g}$\\pm${dx:.2g}")

        drows = [f"{d['eps']:g} & {d['F']:g} & {pm(d['ref']['friction'], d['ref']['friction_error'])} & "
                 f"{100 * d['share']:.0f} & {pm(d['zh'], d['dzh'])} & {d['n_other']} & "
                 f"{pm(d['other']['friction'], d['other']['friction_error'])} & {pm(d['pred'], d['dpred'])} & "
                 f"{pm(d['zh2'], d['dzh2'])}\\\\" for d in drift]
        write_generated("drift_table.tex", "\n".join(
            [r"\begin{tabular}{lllllllll}\toprule",
             r"$\varepsilon$ & $F_{ex}$ & $\zeta$, $N=1000$ & $u/v$ (\%) & $\zeta_{\rm host}$ & $N$ & $\zeta$ at $N$"
             r" & predicted & $\zeta_{\rm host}$ at $N$\\ \midrule"] + drows + [r"\bottomrule\end{tabular}"]) + "\n")
    else:
        write_generated("drift_table.tex", "no finite-size data\n")
    # drift share of the lab friction along the N = 1000 friction curves: u / v = zeta / (zeta0 N) roughly
    shares = {eps: {r["force"]: host_frame(r)[2] for r in main.get(eps, []) if r["friction"] > 0}
              for eps in (0.9, 0.7, 0.1)}

    def share_at(eps, force):
        return f"{100 * shares[eps][force]:.0f}" if force in shares.get(eps, {}) else "--"

    write_generated("drift_numbers.tex", "".join(rf"\newcommand{{\{k}}}{{{v}}}" + "\n" for k, v in {
        "DriftShareNineFive": share_at(0.9, 5.0), "DriftShareNineFifty": share_at(0.9, 50.0),
        "DriftShareNineLarge": share_at(0.9, 5000.0), "DriftShareOneFive": share_at(0.1, 5.0),
        "DriftShareSevenFive": share_at(0.7, 5.0),
        "DriftHostRatioNineFive": next((f"{d['zh'] / d['ref']['friction']:.2g}" for d in drift
                                        if d["eps"] == 0.9 and d["F"] == plan.SMALL_BOX_FORCE), "--"),
        "DriftSmallBoxRatioNine": next((f"{d['other']['friction'] / d['ref']['friction']:.2g}" for d in drift
                                        if d["eps"] == 0.9 and d["F"] == plan.SMALL_BOX_FORCE), "--"),
        **drift_numbers}.items()))
    # small-force friction against eps at fixed host temperature (every particle is kicked at T_dr)
    import json

    from microrheology.system import M_INTRUDER

    recs = [json.loads(p.read_text()) for p in (DATA_DIR / "campaign" / "runs").glob("*.json")
            if not p.name.endswith(".sim.json")]

    def main_runs(eps, force):  # runs of the main friction sweep: phi = 0.8, zeta0 = 1, N = 1000
        return [r for r in recs
                if r["parameters"]["restitution"] == eps and r["parameters"]["pulling_force"] == force
                and r["parameters"]["packing_fraction"] == 0.8 and r["parameters"]["bare_friction"] == 1.0
                and r["parameters"]["particles"] == 1000]

    def main_summaries(eps, force):
        return [r["summary"] for r in main_runs(eps, force)]

    def intruder_temperature(eps, force):  # from the velocity variance across the force
        v = [M_INTRUDER * s["intruder_vy_variance"] for s in main_summaries(eps, force)]
        return float(np.mean(v)) if v else math.nan

    small = []
    for eps in sorted(main, reverse=True):
        r = [x for x in main[eps] if x["force"] == 5.0]
        if r:
            small.append((eps, r[0]["friction"], r[0]["friction_error"], r[0]["driving_temperature"],
                          intruder_temperature(eps, 5.0)))
    if len(small) == 3:
        falls = small[0][1] > small[1][1] > small[2][1]
        add("Ours", r"small-force friction ($F_{ex}=5$) against $\varepsilon$ at host $T=1$",
            "; ".join(f"$\\varepsilon={e}$: {z:.3g}$\\pm${dz:.2g} ($T_{{\\rm dr}}$={td:.3g}, intruder $T$={ti:.3g})"
                      for e, z, dz, td, ti in small),
            "note", ("falls" if falls else "does not fall monotonically")
            + " with decreasing $\\varepsilon$ (the paper's fitted $v_A$ grows); every disk, the intruder "
            "too, is kicked at $T_{\\rm dr}$, but the intruder is only slightly hotter than the host")
    # low density: kinetic theory vs Boltzmann
    for phi in (0.05, 0.2):
        sel = [r for r in tables.select(table, packing_fraction=phi, restitution=0.9, bare_friction=1.0)
               if np.isfinite(r["friction"])]
        if not sel:
            continue
        area_per = np.pi * (0.5 * 1.0 + 0.5 * 1.5625) / phi  # mean disk area / phi (50:50 host)
        n = 1.0 / area_per
        l0 = kinetic.free_path([n / 2, n / 2], 2.0, [1.0, 1.25])
        kap = kinetic.boltzmann_kappa([n / 2, n / 2], [1.0, 1.25], [1.0, 25 / 16], 2.0, 4.0, 0.9)
        # Enskog: contact values of intruder (diameter 4) with host diameters 2 and 2.5 (Jenkins-Mancini)
        mean_d, mean_d2 = 0.5 * (2.0 + 2.5), 0.5 * (4.0 + 6.25)
        chi = [kinetic.contact_value_jenkins_mancini(phi, 4.0, d, mean_d, mean_d2) for d in (2.0, 2.5)]
        kap_e = kinetic.boltzmann_kappa([n / 2, n / 2], [1.0, 1.25], [1.0, 25 / 16], 2.0, 4.0, 0.9, chi)
        r = sel[-1]
        kt = kinetic.friction(r["force"], 1.0, 4.0, l0)
        bz = kinetic.boltzmann_friction(r["force"], kap, 1.0)
        en = kinetic.boltzmann_friction(r["force"], kap_e, 1.0)
        add("Ours", rf"$\varphi={phi:g}$, $F={r['force']:g}$: simulated $\zeta$ vs kinetic theory / Boltzmann / Enskog",
            f"{r['friction']:.3g} vs {kt:.3g} / {bz:.3g} / {en:.3g}", "note",
            f"sim/KT {r['friction'] / kt:.2f}, sim/Boltzmann {r['friction'] / bz:.2f}, sim/Enskog {r['friction'] / en:.2f};"
            f" host $T$={r['temperature']:.3g} (not cold: the intruder heats the $N=1000$ box)")
    # campaign summary and the fits table for the report
    cpu = sum(r["wall_seconds"] for r in recs)
    sim_time = sum(r["summary"]["simulated_time"] for r in recs)
    colls = sum(r["summary"]["collisions"] for r in recs)
    rel_err = [r["friction_error"] / r["friction"] for rs in main.values() for r in rs
               if r["friction"] > 0 and np.isfinite(r["friction_error"])]
    big_err = max((r["friction_error"] / r["friction"] for rs in main.values() for r in rs
                   if r["force"] >= 50 and r["friction"] > 0), default=math.nan)
    hot = max((r["temperature"] for rs in main.values() for r in rs), default=math.nan)
    # every state point at F >= 1 whose friction error is still above 5 percent
    over = []
    for eps, rs in main.items():
        pts = [f"{r['force']:g} ({100 * r['friction_error'] / r['friction']:.0f}\\%)" for r in rs
               if r["force"] >= 1 and r["friction"] > 0 and r["friction_error"] / r["friction"] > 0.05]
        if pts:
            over.append(f"$\\varepsilon={eps:g}$: $F_{{ex}}=$ " + ", ".join(pts))

    def coll_rate(eps, force):
        v = [s["collision_rate_per_particle"] for s in main_summaries(eps, force)]
        return float(np.mean(v)) if v else math.nan

    def tc_frac(eps, force):
        v = [r["summary"]["tc_fraction"] for r in recs if r["parameters"]["restitution"] == eps
             and r["parameters"]["pulling_force"] == force and r["parameters"]["packing_fraction"] == 0.8]
        return float(np.mean(v)) if v else math.nan

    def calib_rate(eps):  # collision rate per particle at F = 0 from the driving calibration runs
        c = json.loads((DATA_DIR / "calibration" / f"phi0.8_eps{eps:g}_zeta1_xs0.5_dt0.02_tc1e-05.json").read_text())
        return float(np.mean([it["collision_rate_per_particle"] for it in c["iterations"]]))

    # resting-contact floor: largest fraction of collisions it raised in any eps = 0.1 run
    floor_frac = max((r["summary"].get("floor_collisions", 0) / r["summary"]["collisions"] for r in recs
                      if r["parameters"]["restitution"] == 0.1 and r["summary"]["collisions"]), default=math.nan)
    both = [f for f in plan.FORCES if np.isfinite(coll_rate(0.1, f) / coll_rate(0.9, f))]
    f_lo, f_hi = (min(both), max(both)) if both else (math.nan, math.nan)
    ratio_lo = coll_rate(0.1, f_lo) / coll_rate(0.9, f_lo) if both else math.nan
    ratio_hi = coll_rate(0.1, f_hi) / coll_rate(0.9, f_hi) if both else math.nan
    write_generated("campaign_numbers.tex", "".join(rf"\newcommand{{\{k}}}{{{v}}}" + "\n" for k, v in {
        "CampRuns": len(recs), "CampCpuHours": f"{cpu / 3600:.2f}", "CampSimTime": f"{sim_time:.3g}",
        "CampCollisions": f"{colls:.3g}", "CampErrLarge": f"{100 * big_err:.1f}",
        "CampHottest": f"{hot:.3g}",
        "CampMissing": ", ".join(str(e) for e in missing_eps) if missing_eps else "none",
        "CampCollRatioLow": f"{ratio_lo:.2g}", "CampCollRatioHigh": f"{ratio_hi:.2g}",
        "CampCollForceLow": f"{f_lo:g}", "CampCollForceHigh": f"{f_hi:g}",
        "CampCollRatioZero": f"{calib_rate(0.1) / calib_rate(0.9):.2g}",
        "CampTcLow": f"{tc_frac(0.1, f_lo):.2g}", "CampTcHigh": f"{tc_frac(0.1, f_hi):.2g}",
        "CampFloorFraction": f"{floor_frac:.2g}",
        "CampOverFive": "; ".join(over) if over else "none",
    }.items()))
    def _sci(x):  # 2 significant digits, powers of ten as LaTeX
        m, ex = f"{x:.2g}e0".split("e")[:2]
        return f"${m}\\times10^{{{int(ex)}}}$" if abs(int(ex)) >= 3 else f"{x:.3g}"

    # error budget at small forces: what 5 percent would cost (error ~ T^-1/2), per state point
    extra_runs = sum(1 for r in recs if r["seed"] > 100 and r["parameters"]["packing_fraction"] == 0.8)
    # A point's own error sizes its runs once it rests on OWN_ERROR_RUNS runs or more (the scatter of
    # n run means fixes the error to 1/sqrt(2(n-1)), 24 % at n = 10); below that (31-200 % errors
    # after 600-1200 time units) linear response does: the velocity noise sigma_v^2 T with
    # <v> = F / zeta gives T_5(F) = T_5(F_ref) (F_ref / F)^2 (zeta(F) / zeta(F_ref))^2, at least
    # T_5(F_ref) (F_ref / F)^2 where the friction has not thinned, from the nearest larger force
    # F_ref whose own error is trusted (sigma_v^2 T itself falls from F = 5 to 2 at eps 0.9 and
    # 0.7, so the nearest force is the better reference).
    OWN_ERROR_RUNS = 10
    brows, more_total = [], 0.0
    for eps in (0.9, 0.7, 0.1):
        points = sorted((r for r in main.get(eps, []) if r["friction"] > 0), key=lambda r: r["force"])
        runs_at = {r["force"]: main_runs(eps, r["force"]) for r in points}
        trusted = {r["force"]: r for r in points if len(runs_at[r["force"]]) >= OWN_ERROR_RUNS}
        for r in points:
            if not (1 <= r["force"] <= 50):
                continue
            e = r["friction_error"] / r["friction"]
            need = r["simulated_time"] * (e / 0.05) ** 2
            ref_force = (None if r["force"] in trusted
                         else min((f for f in trusted if f > r["force"]), default=None))
            linear = None
            if ref_force is not None:
                ref = trusted[ref_force]
                need_ref = ref["simulated_time"] * (ref["friction_error"] / ref["friction"] / 0.05) ** 2
                linear = need_ref * (ref_force / r["force"]) ** 2
            # cost per time unit: the point's own runs, or for the linear-response rows those at
            # F_ref (the long runs of the current engine; the cost hardly depends on F down there)
            runs = runs_at[ref_force] if linear else runs_at[r["force"]]
            cpu_per_t = sum(x["wall_seconds"] for x in runs) / sum(x["summary"]["simulated_time"] for x in runs)
            more = max(0.0, (linear or need) - r["simulated_time"]) * cpu_per_t / 3600
            more_total += more
            brows.append(f"{eps:g} & {r['force']:g} & {len(runs_at[r['force']])} & {r['friction']:.3g}"
                         f" & {100 * e:.1f} & {_sci(r['simulated_time'])} & {_sci(need)}"
                         f" & {(_sci(linear) + f' ({ref_force:g})') if linear else '--'} & {more:.2g}\\\\")
    write_generated("small_force_budget.tex", "\n".join(
        [r"\begin{tabular}{lllllllll}\toprule",
         r"$\varepsilon$ & $F_{ex}$ & runs & $\zeta$ & error (\%) & time simulated & time for 5\%"
         r" & lin.\ resp.\ ($F_{\rm ref}$)"
         r" & CPU h more\\ \midrule"]
        + brows + [r"\bottomrule\end{tabular}"]) + "\n")
    def noise(eps, force):  # velocity noise sigma_v^2 T = (error of <v>)^2 x simulated time
        r = [x for x in main.get(eps, []) if x["force"] == force]
        return r[0]["intruder_velocity_error"] ** 2 * r[0]["simulated_time"] if r else math.nan
    noise_ratio = {eps: noise(eps, 2.0) / noise(eps, 5.0) for eps in (0.9, 0.7, 0.1)}
    write_generated("small_force_numbers.tex", rf"\newcommand{{\CampExtraRuns}}{{{extra_runs}}}" + "\n"
                    + rf"\newcommand{{\CampFiveMoreHours}}{{{more_total:.2g}}}" + "\n"
                    + "".join(rf"\newcommand{{\CampNoiseRatio{name}}}{{{noise_ratio[eps]:.2f}}}" + "\n"
                              for eps, name in ((0.9, "Nine"), (0.7, "Seven"), (0.1, "One"))))
    # cost of `make data` by sweep: CPU hours of the cached runs, and of the planned runs not yet
    # cached (plan.plan_status: at the cost per time unit of the cached runs of the same sweep
    # and restitution)
    full_plan = plan.plan()
    status = plan.plan_status(full_plan, recs)
    crows, core_cpu, all_cpu, all_left = [], 0.0, 0.0, 0.0
    for name, tasks in full_plan.items():
        rows_ = [r for r in status if r["sweep"] == name]
        cpu_sweep = 3600 * sum(r["cpu_hours"] for r in rows_)
        left = 3600 * sum(r["cpu_hours_left"] for r in rows_)
        all_cpu += cpu_sweep
        all_left += left
        if name in plan.CORE_SWEEPS:
            core_cpu += cpu_sweep + left
        crows.append(f"\\texttt{{{name.replace('_', chr(92) + '_')}}} & {len(tasks)} & "
                     f"{sum(r['cached'] for r in rows_)} & {cpu_sweep / 3600:.2f} & {left / 3600:.3g}\\\\")
    crows.append(rf"\midrule all & {sum(r['planned'] for r in status)} & {sum(r['cached'] for r in status)} & "
                 rf"{all_cpu / 3600:.2f} & {all_left / 3600:.3g}\\")
    write_generated("campaign_cost.tex", "\n".join(
        [r"\begin{tabular}{lrrrr}\toprule",
         r"sweep & runs planned & cached & CPU h (cached) & CPU h to finish\\ \midrule"]
        + crows + [r"\bottomrule\end{tabular}"]) + "\n")
    write_generated("campaign_cost_numbers.tex",  # wall hours on this machine's two cores
                    rf"\newcommand{{\CampCoreWallHours}}{{{core_cpu / 3600 / 2:.2g}}}" + "\n"
                    + rf"\newcommand{{\CampAllWallHours}}{{{(all_cpu + all_left) / 3600 / 2:.3g}}}" + "\n")
    # error bars: each run's batch-means error of <v> against the scatter of <v> between the runs
    # of one state point (same length), for the points with at least ERRCHECK_MIN_RUNS runs
    ERRCHECK_MIN_RUNS = 8
    groups = {}
    for r in recs:
        q = r["parameters"]
        groups.setdefault((q["packing_fraction"], q["restitution"], q["bare_friction"], q["pulling_force"],
                           q["particles"], q["duration"]), []).append(r["summary"])
    erows = []
    for (phi_, eps_, z0_, f_, n_, dur_), ss in sorted(groups.items()):
        if len(ss) < ERRCHECK_MIN_RUNS:
            continue
        v = np.array([x["intruder_velocity"] for x in ss])
        be = np.array([x["intruder_velocity_error"] for x in ss])
        ratio = float(np.std(v, ddof=1) / np.sqrt(np.mean(be ** 2)))
        spread = 1.0 / math.sqrt(2.0 * (len(v) - 1))  # relative standard error of a sample std
        erows.append(f"{eps_:g} & {f_:g} & {n_} & {len(v)} & {dur_:g} & {ratio:.2f} $\\pm$ {ratio * spread:.2f}\\\\")
    # the points of the main sweep with two runs at F >= 50 (phi = 0.8, zeta0 = 1): pooled, each point
    # one degree of freedom (var = (v1 - v2)^2 / 2 against the mean squared batch-means error)
    pooled = [(np.var([x["intruder_velocity"] for x in ss], ddof=1),
               np.mean([x["intruder_velocity_error"] ** 2 for x in ss]), dur_)
              for (phi_, eps_, z0_, f_, n_, dur_), ss in groups.items()
              if len(ss) == 2 and f_ >= 50 and phi_ == 0.8 and z0_ == 1.0 and n_ == 1000]
    if pooled:
        ratio = float(np.sqrt(np.mean([a / b for a, b, _ in pooled])))
        durs = sorted({d for _, _, d in pooled})
        erows.append(rf"\midrule all & $\ge50$ & 1000 & 2 each, {len(pooled)} points & "
                     rf"{durs[0]:g}--{durs[-1]:g} & "
                     rf"{ratio:.2f} $\pm$ {ratio / math.sqrt(2.0 * len(pooled)):.2f} (pooled)\\")
    write_generated("error_check.tex", "\n".join(
        [r"\begin{tabular}{llllll}\toprule",
         r"$\varepsilon$ & $F_{ex}$ & $N$ & runs & time units per run & scatter / batch-means error\\ \midrule"]
        + erows + [r"\bottomrule\end{tabular}"]) + "\n")
    frows = []
    for eps in fits:
        sel = [r for r in main.get(eps, []) if np.isfinite(r["friction"]) and r["friction"] > 0]
        if len(sel) < 6:  # as in fig3: a fit needs the small-force regime too
            continue
        ff = fit.fit_friction([r["force"] for r in sel], [r["friction"] for r in sel],
                              [r["friction_error"] for r in sel], p0=fit.PAPER_PARAMETERS[eps])
        cells = []
        for name in ("two-parameter", "time-scale", "perpendicular"):
            f = fits[eps][name]
            cells.append(f"{f.v_A:.3g}, {f.sigma:.3g}" + (f", $s$={f.time_scale:.2g}" if name == "time-scale" else ""))
        frows.append(f"{eps} & " + " & ".join(cells) + f" & {ff.v_A:.3g}, {ff.sigma:.3g} ($\\chi^2$/dof {ff.chi2_per_dof:.2g})"
                     + f" & {fit.PAPER_PARAMETERS[eps][0]:g}, {fit.PAPER_PARAMETERS[eps][1]:g}\\\\")
    write_generated("fits_table.tex", "\n".join(
        [r"\begin{tabular}{llllll}\toprule",
         r"$\varepsilon$ & $\phi_s$, $q\parallel F$ & $\phi_s$, $q\parallel F$, time scale & $\phi_s$, $q\perp F$ & friction & paper\\ \midrule"]
        + frows + [r"\bottomrule\end{tabular}"]) + "\n")
else:
    add("Sim", "all simulation claims", "no campaign data", "open", "run \\texttt{make data}")
    write_generated("campaign_numbers.tex", "% no campaign data\n" + "".join(
        rf"\newcommand{{\{k}}}{{--}}" + "\n" for k in ("CampRuns", "CampCpuHours", "CampSimTime",
                                                      "CampCollisions", "CampErrLarge",
                                                      "CampHottest", "CampCollRatioLow",
                                                      "CampCollRatioHigh", "CampTcLow", "CampTcHigh",
                                                      "CampCollForceLow", "CampCollForceHigh",
                                                      "CampCollRatioZero", "CampFloorFraction",
                                                      "CampOverFive"))
        + r"\newcommand{\CampMissing}{all (no campaign data: run \texttt{make data})}" + "\n")
    write_generated("fits_table.tex", "no campaign data\n")
    write_generated("small_force_budget.tex", "no campaign data\n")
    write_generated("campaign_cost.tex", "no campaign data\n")
    write_generated("campaign_cost_numbers.tex", "".join(
        rf"\newcommand{{\{k}}}{{--}}" + "\n" for k in ("CampCoreWallHours", "CampAllWallHours")))
    write_generated("error_check.tex", "no campaign data\n")
    write_generated("small_force_numbers.tex", r"\newcommand{\CampExtraRuns}{--}" + "\n"
                    + r"\newcommand{\CampFiveMoreHours}{--}" + "\n"
                    + "".join(rf"\newcommand{{\CampNoiseRatio{n}}}{{--}}" + "\n" for n in ("Nine", "Seven", "One")))
    write_generated("drift_table.tex", "no campaign data\n")
    write_generated("drift_numbers.tex", "".join(rf"\newcommand{{\{k}}}{{--}}" + "\n" for k in (
        "DriftShareNineFive", "DriftShareNineFifty", "DriftShareNineLarge", "DriftShareOneFive",
        "DriftShareSevenFive", "DriftHostRatioNineFive", "DriftSmallBoxRatioNine", "DriftPooledSigma",
        "DriftResidualLow", "DriftResidualHigh")))

# %%
def esc(s):
    return s.replace("&", "\\&")


lines = [r"\begin{longtable}{p{0.07\textwidth}p{0.33\textwidth}p{0.25\textwidth}p{0.06\textwidth}p{0.2\textwidth}}",
         r"\toprule part & claim of the paper & our number & verdict & note\\ \midrule \endhead"]
for sec, claim, number, verdict, note in rows:
    lines.append(f"{sec} & {claim} & {number} & \\textbf{{{verdict}}} & {note}\\\\")
lines.append(r"\bottomrule\end{longtable}")
write_generated("claims_table.tex", "\n".join(lines) + "\n")
count = {v: sum(r[3] == v for r in rows) for v in ("yes", "no", "partly", "open", "note")}
write_generated("claims_numbers.tex", "".join(
    rf"\newcommand{{\Claims{k.capitalize()}}}{{{v}}}" + "\n" for k, v in count.items()))
for r in rows:
    print(r[3], "|", r[1], "|", r[2])
