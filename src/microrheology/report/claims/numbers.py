"""The campaign's numbers for the report that are not claims: its size and cost, the small-force
error budget, the cost of ``make data`` by sweep, the batch-means error check, the fits table and
the host-drift table and numbers (written by analysis/claims.py beside the claims table)."""
from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from microrheology import fit
from microrheology.campaign import reader as campaign_data
from microrheology.paths import DATA_DIR
from microrheology.report import latex
from microrheology.report.claims.data import EPS_NAMES, RESTITUTIONS, Campaign, runs_at
from microrheology.report.claims.host import drift_residuals, drift_share, small_box
from microrheology.simulator import SimulationParameters, cost
from microrheology.simulator.stored import stored_value

OWN_ERROR_RUNS = 10  # a point's own error sizes its runs from this many runs on (budget)


ERRCHECK_MIN_RUNS = 8  # state points with this many runs enter the error-bar check


CAMPAIGN_NUMBERS = latex.MacroFile(
    ("CampRuns", "CampHostOnlyRuns", "CampCpuHours", "CampSimTime", "CampCollisions", "CampErrLarge", "CampHottest",
     "CampMissing",
     "CampCollRatioLow", "CampCollRatioHigh", "CampCollForceLow", "CampCollForceHigh", "CampCollRatioZero",
     "CampTcLow", "CampTcHigh", "CampFloorFraction", "CampOverFive"),
    {"CampMissing": r"all (no campaign data: run \texttt{make data})"}, "% no campaign data\n")


SMALL_FORCE_NUMBERS = latex.MacroFile(
    ("CampExtraRuns", "CampFiveMoreHours") + tuple(f"CampNoiseRatio{n}" for n in EPS_NAMES.values()))


COST_NUMBERS = latex.MacroFile(("CampCoreWallHours", "CampAllWallHours"))


DRIFT_NUMBERS = latex.MacroFile(
    ("DriftShareNineFive", "DriftShareNineFifty", "DriftShareNineLarge", "DriftShareOneFive",
     "DriftShareSevenFive", "DriftHostRatioNineFive", "DriftSmallBoxRatioNine", "DriftPooledSigma",
     "DriftResidualLow", "DriftResidualHigh"))


PLACEHOLDERS = {"campaign_numbers.tex": CAMPAIGN_NUMBERS.placeholder(),
                "small_force_numbers.tex": SMALL_FORCE_NUMBERS.placeholder(),
                "campaign_cost_numbers.tex": COST_NUMBERS.placeholder(),
                "drift_numbers.tex": DRIFT_NUMBERS.placeholder(),
                **{name: latex.NO_DATA for name in ("fits_table.tex", "small_force_budget.tex", "campaign_cost.tex",
                                                    "error_check.tex", "drift_table.tex")}}


def calibration_collision_rate(restitution: float, data_dir: Path = DATA_DIR) -> float:
    """Collision rate per particle at F = 0 from the driving calibration at phi = 0.8."""
    name = f"phi0.8_eps{restitution:g}_zeta1_xs0.5_dt0.02_tc1e-05.json"
    c = json.loads((data_dir / "calibration" / name).read_text())
    return float(np.mean([it["collision_rate_per_particle"] for it in c["iterations"]]))


def campaign_numbers(c: Campaign, data_dir: Path = DATA_DIR) -> dict:
    """Size, cost and precision of the campaign (``CAMPAIGN_NUMBERS``)."""
    recs, main = c.records, c.main
    missing = [e for e in RESTITUTIONS if e not in c.fits]

    def summaries(eps, force):
        return [r["summary"] for r in runs_at(recs, eps, force)]

    def coll_rate(eps, force):
        v = [s["collision_rate_per_particle"] for s in summaries(eps, force)]
        return float(np.mean(v)) if v else math.nan

    def tc_frac(eps, force):
        v = [r["summary"]["tc_fraction"] for r in recs if r["parameters"]["restitution"] == eps
             and stored_value(r["parameters"], "force") == force
             and r["parameters"]["packing_fraction"] == campaign_data.PACKING_FRACTION]
        return float(np.mean(v)) if v else math.nan

    big_err = max((r["friction_error"] / r["friction"] for rs in main.values() for r in rs
                   if r["force"] >= 50 and r["friction"] > 0), default=math.nan)
    hot = max((r["temperature"] for rs in main.values() for r in rs), default=math.nan)
    over = []  # state points at F >= 1 whose friction error is still above 5 percent
    for eps, rs in main.items():
        pts = [f"{r['force']:g} ({100 * r['friction_error'] / r['friction']:.0f}\\%)" for r in rs
               if r["force"] >= 1 and r["friction"] > 0 and r["friction_error"] / r["friction"] > 0.05]
        if pts:
            over.append(f"$\\varepsilon={eps:g}$: $F_{{ex}}=$ " + ", ".join(pts))
    # resting-contact floor: largest fraction of collisions it raised in any eps = 0.1 run
    floor_frac = max((r["summary"].get("floor_collisions", 0) / r["summary"]["collisions"] for r in recs
                      if r["parameters"]["restitution"] == 0.1 and r["summary"]["collisions"]), default=math.nan)
    both = [f for f in campaign_data.FORCES if np.isfinite(coll_rate(0.1, f) / coll_rate(0.9, f))]
    f_lo, f_hi = (min(both), max(both)) if both else (math.nan, math.nan)
    ratio_lo = coll_rate(0.1, f_lo) / coll_rate(0.9, f_lo) if both else math.nan
    ratio_hi = coll_rate(0.1, f_hi) / coll_rate(0.9, f_hi) if both else math.nan
    zero = calibration_collision_rate(0.1, data_dir) / calibration_collision_rate(0.9, data_dir)
    return {
        "CampRuns": len(recs), "CampHostOnlyRuns": sum(not r["parameters"].get("intruder", True) for r in recs),
        "CampCpuHours": f"{sum(r['wall_seconds'] for r in recs) / 3600:.2f}",
        "CampSimTime": f"{sum(r['summary']['simulated_time'] for r in recs):.3g}",
        "CampCollisions": f"{sum(r['summary']['collisions'] for r in recs):.3g}",
        "CampErrLarge": f"{100 * big_err:.1f}", "CampHottest": f"{hot:.3g}",
        "CampMissing": ", ".join(str(e) for e in missing) if missing else "none",
        "CampCollRatioLow": f"{ratio_lo:.2g}", "CampCollRatioHigh": f"{ratio_hi:.2g}",
        "CampCollForceLow": f"{f_lo:g}", "CampCollForceHigh": f"{f_hi:g}", "CampCollRatioZero": f"{zero:.2g}",
        "CampTcLow": f"{tc_frac(0.1, f_lo):.2g}", "CampTcHigh": f"{tc_frac(0.1, f_hi):.2g}",
        "CampFloorFraction": f"{floor_frac:.2g}", "CampOverFive": "; ".join(over) if over else "none",
    }


def small_force_budget(c: Campaign) -> tuple[list[str], float]:
    """What 5 percent friction errors at 1 <= F <= 50 would cost (error ~ T^-1/2): table rows and
    the CPU hours still needed.

    A point's own error sizes its runs once it rests on OWN_ERROR_RUNS runs or more (the scatter
    of n run means fixes the error to 1/sqrt(2(n-1)), 24 % at n = 10); below that linear response
    does: the velocity noise sigma_v^2 T with <v> = F/zeta gives T_5(F) = T_5(F_ref)(F_ref/F)^2,
    from the nearest larger force F_ref whose own error is trusted (where the friction has not
    thinned; sigma_v^2 T falls with F, so the nearest force is the better reference)."""
    rows, more_total = [], 0.0
    model = cost.Model(cost.observations(c.records))
    for eps in RESTITUTIONS:
        points = sorted((r for r in c.main.get(eps, []) if r["friction"] > 0), key=lambda r: r["force"])
        runs = {r["force"]: runs_at(c.records, eps, r["force"]) for r in points}
        trusted = {r["force"]: r for r in points if len(runs[r["force"]]) >= OWN_ERROR_RUNS}
        for r in points:
            if not (1 <= r["force"] <= 50):
                continue
            e = r["friction_error"] / r["friction"]
            need = r["simulated_time"] * (e / 0.05) ** 2
            ref_force = None if r["force"] in trusted else min((f for f in trusted if f > r["force"]), default=None)
            linear = None
            if ref_force is not None:
                ref = trusted[ref_force]
                need_ref = ref["simulated_time"] * (ref["friction_error"] / ref["friction"] / 0.05) ** 2
                linear = need_ref * (ref_force / r["force"]) ** 2
            more = max(0.0, (linear or need) - r["simulated_time"]) * _seconds_per_time(model, runs[r["force"]]) / 3600
            more_total += more
            rows.append(f"{eps:g} & {r['force']:g} & {len(runs[r['force']])} & {r['friction']:.3g}"
                        f" & {100 * e:.1f} & {latex.sci_math(r['simulated_time'])} & {latex.sci_math(need)}"
                        f" & {(latex.sci_math(linear) + f' ({ref_force:g})') if linear else '--'} & {more:.2g}\\\\")
    return rows, more_total


def _seconds_per_time(model, runs: list[dict]) -> float:
    """Wall seconds per measured time unit of a run like the point's first (its growth and
    equilibration included), by the one cost model (``simulator.cost``) on the campaign's records."""
    run = SimulationParameters.from_dict(runs[0]["parameters"])
    return model.seconds(run)[0] / run.duration


def small_force_budget_table(rows: list[str]) -> str:
    return latex.booktabs("lllllllll", r"$\varepsilon$ & $F_{ex}$ & runs & $\zeta$ & error (\%) & time simulated"
                          r" & time for 5\% & lin.\ resp.\ ($F_{\rm ref}$) & CPU h more", rows)


def small_force_numbers(c: Campaign, more_hours: float) -> dict:
    """Extra small-force runs, CPU hours to 5 percent, and the velocity noise sigma_v^2 T at F = 2
    over F = 5 per eps (``SMALL_FORCE_NUMBERS``)."""
    def noise(eps, force):  # (error of <v>)^2 x simulated time
        r = [x for x in c.main.get(eps, []) if x["force"] == force]
        return r[0]["intruder_velocity_error"] ** 2 * r[0]["simulated_time"] if r else math.nan

    extra = sum(1 for r in c.records
                if r["seed"] > 100 and r["parameters"]["packing_fraction"] == campaign_data.PACKING_FRACTION)
    return {"CampExtraRuns": extra, "CampFiveMoreHours": f"{more_hours:.2g}",
            **{f"CampNoiseRatio{name}": f"{noise(eps, 2.0) / noise(eps, 5.0):.2f}" for eps, name in EPS_NAMES.items()}}


def campaign_cost(records, plan=None, workers: int = 2) -> tuple[str, dict]:
    """CPU hours of ``make data`` by sweep, cached and still to run (``campaign_data.plan_status``), as a
    table, and the wall hours on ``workers`` cores of the core sweeps and of all (``COST_NUMBERS``)."""
    plan = campaign_data.plan() if plan is None else plan
    status = campaign_data.plan_status(plan, records)
    rows, core, all_cpu, all_left = [], 0.0, 0.0, 0.0
    for name, tasks in plan.items():
        rows_ = [r for r in status if r["sweep"] == name]
        cpu = 3600 * sum(r["cpu_hours"] for r in rows_)
        left = 3600 * sum(r["cpu_hours_left"] for r in rows_)
        all_cpu += cpu
        all_left += left
        if name in campaign_data.CORE_SWEEPS:
            core += cpu + left
        rows.append(f"{latex.tt(name)} & {len(tasks)} & {sum(r['cached'] for r in rows_)} & {cpu / 3600:.2f}"
                    f" & {left / 3600:.3g}\\\\")
    rows.append(rf"\midrule all & {sum(r['planned'] for r in status)} & {sum(r['cached'] for r in status)} & "
                rf"{all_cpu / 3600:.2f} & {all_left / 3600:.3g}\\")
    table = latex.booktabs("lrrrr", r"sweep & runs planned & cached & CPU h (cached) & CPU h to finish", rows)
    return table, {"CampCoreWallHours": f"{core / 3600 / workers:.2g}",
                   "CampAllWallHours": f"{(all_cpu + all_left) / 3600 / workers:.3g}"}


def error_check(records) -> str:
    """Each run's batch-means error of <v> against the scatter of <v> between the runs of one state
    point (same length), for points with ERRCHECK_MIN_RUNS runs or more; then pooled over the main
    sweep's points with two runs at F >= 50, one degree of freedom each."""
    def groups(recs):  # steady runs along x, by state point and run length
        out = {}
        for r in recs:
            q = r["parameters"]
            if campaign_data.steady_state(r) and campaign_data.StatePoint.of(q).is_axial():
                out.setdefault((q["packing_fraction"], q["restitution"], q["bare_friction"], stored_value(q, "force"),
                                q["particles"], q["duration"]), []).append(r["summary"])
        return out

    rows = []
    for (_, eps, _, f, n, dur), ss in sorted(groups(records).items()):
        if len(ss) < ERRCHECK_MIN_RUNS:
            continue
        v = np.array([x["intruder_velocity"] for x in ss])
        be = np.array([x["intruder_velocity_error"] for x in ss])
        ratio = float(np.std(v, ddof=1) / np.sqrt(np.mean(be ** 2)))
        spread = 1.0 / math.sqrt(2.0 * (len(v) - 1))  # relative standard error of a sample std
        rows.append(f"{eps:g} & {f:g} & {n} & {len(v)} & {dur:g} & {ratio:.2f} $\\pm$ {ratio * spread:.2f}\\\\")
    pooled = [(np.var([x["intruder_velocity"] for x in ss], ddof=1),
               np.mean([x["intruder_velocity_error"] ** 2 for x in ss]), dur)
              for (_, _, _, f, _, dur), ss in groups(campaign_data.main_sweep_records(records)).items()
              if len(ss) == 2 and f >= 50]
    if pooled:
        ratio = float(np.sqrt(np.mean([a / b for a, b, _ in pooled])))
        durs = sorted({d for _, _, d in pooled})
        rows.append(rf"\midrule all & $\ge50$ & 1000 & 2 each, {len(pooled)} points & "
                    rf"{durs[0]:g}--{durs[-1]:g} & "
                    rf"{ratio:.2f} $\pm$ {ratio / math.sqrt(2.0 * len(pooled)):.2f} (pooled)\\")
    return latex.booktabs("llllll", r"$\varepsilon$ & $F_{ex}$ & $N$ & runs & time units per run"
                          r" & scatter / batch-means error", rows)


def fits_table(c: Campaign) -> str:
    """Correlator fits (three variants) and the friction fit per eps, against the paper's values."""
    frows = []
    for eps in c.fits:
        ff = c.friction_fits().get(eps)
        if ff is None:
            continue
        cells = []
        for name in ("two-parameter", "time-scale", "perpendicular"):
            f = c.fits[eps][name]
            cells.append(f"{f.v_A:.3g}, {f.sigma:.3g}" + (f", $s$={f.time_scale:.2g}" if name == "time-scale" else ""))
        frows.append(f"{eps} & " + " & ".join(cells) + f" & {ff.v_A:.3g}, {ff.sigma:.3g}"
                                                       f" ($\\chi^2$/dof {ff.chi2_per_dof:.2g})"
                     + f" & {fit.PAPER_PARAMETERS[eps][0]:g}, {fit.PAPER_PARAMETERS[eps][1]:g}\\\\")
    return latex.booktabs("llllll", r"$\varepsilon$ & $\phi_s$, $q\parallel F$ & $\phi_s$, $q\parallel F$, time scale"
                          r" & $\phi_s$, $q\perp F$ & friction & paper", frows)


def drift_table(drift: list[dict]) -> str:
    if not drift:
        return "no finite-size data\n"
    pm = latex.value_error
    rows = [f"{d['eps']:g} & {d['F']:g} & {pm(d['ref']['friction'], d['ref']['friction_error'])} & "
            f"{100 * d['share']:.0f} & {pm(d['zh'], d['dzh'])} & {d['n_other']} & "
            f"{pm(d['other']['friction'], d['other']['friction_error'])} & {pm(d['pred'], d['dpred'])} & "
            f"{pm(d['zh2'], d['dzh2'])}\\\\" for d in drift]
    return latex.booktabs("lllllllll", r"$\varepsilon$ & $F_{ex}$ & $\zeta$, $N=1000$ & $u/v$ (\%) & $\zeta_{\rm host}$"
                          r" & $N$ & $\zeta$ at $N$ & predicted & $\zeta_{\rm host}$ at $N$", rows)


def drift_numbers(main: dict, drift: list[dict]) -> dict:
    """The drift share u/v along the N = 1000 curves, and the small-box numbers (``DRIFT_NUMBERS``)."""
    shares = {eps: {r["force"]: drift_share(r) for r in main.get(eps, []) if r["friction"] > 0}
              for eps in RESTITUTIONS}

    def share_at(eps, force):
        return f"{100 * shares[eps][force]:.0f}" if force in shares.get(eps, {}) else "--"

    nine = next((d for d in small_box(drift) if d["eps"] == 0.9), None)
    values = {"DriftShareNineFive": share_at(0.9, 5.0), "DriftShareNineFifty": share_at(0.9, 50.0),
              "DriftShareNineLarge": share_at(0.9, 5000.0), "DriftShareOneFive": share_at(0.1, 5.0),
              "DriftShareSevenFive": share_at(0.7, 5.0),
              "DriftHostRatioNineFive": f"{nine['zh'] / nine['ref']['friction']:.2g}" if nine else "--",
              "DriftSmallBoxRatioNine": f"{nine['other']['friction'] / nine['ref']['friction']:.2g}" if nine else "--",
              "DriftPooledSigma": "--", "DriftResidualLow": "--", "DriftResidualHigh": "--"}
    if small := small_box(drift):
        pooled, resid = drift_residuals(small)
        values.update(DriftPooledSigma=f"{pooled:.1f}", DriftResidualLow=f"{100 * min(resid):.0f}",
                      DriftResidualHigh=f"{100 * max(resid):.0f}")
    return values

