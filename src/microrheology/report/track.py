"""The report's text and tables of the track sweep: ``track.study`` reduces, this module formats.

``TrackStudy`` collects what the large-force section says about the intruder's own track: the
friction along x against along the golden slope per (F, N), the switch-on runs lap by lap, the
N -> infinity limits and local exponents of the stationary tilted runs, the track width and the
first approach from the maps and paths, and the host's viscosity and Brinkman length.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from microrheology import large_force
from microrheology.track import fields
from microrheology.track import study as track_study
from microrheology.campaign import reader as campaign_data
from microrheology.paths import FRICTION_TABLE, FULL_CACHE, RUNS_TABLE
from microrheology.report import latex
from microrheology.simulator.observables import Z_STATIONARY

#: the decisive state point (main host, reference restitution): the largest box at the force of the ln N fall
DECISIVE_FORCE, DECISIVE_SIZE = 5000.0, 64000
#: the tilted boxes at phi 0.8 whose local exponents the report draws; the text quotes the first
#: one's (N = 16000, the box with the most forces)
EXPONENT_SIZES = (16000, 64000)
#: the box in which the track sweep pulls the dilute hosts along x and tilted
DILUTE_SIZE = 16000
#: the smallest box of the N -> infinity limits, tilted and along x (N = 1000 runs in its own track)
LIMIT_MIN_PARTICLES = 4000
#: the boxes whose tilted runs are split at their first approach: those below N = 64000, whose runs
#: meet their own track (the N = 64000 and larger ones do not within their runs)
SPLIT_MAX_PARTICLES = 16000
#: the lap from which the control along x counts as "the long run" against the switch-on runs'
#: first lap (the text says "from the tenth lap on"): well after it first meets its track, on lap 2
LATE_LAP = 10


@dataclass
class TrackStudy:
    rows: list
    records: list[dict]
    pairs: list[dict] = field(default_factory=list)
    laps: list[dict] = field(default_factory=list)
    limits: list[dict] = field(default_factory=list)
    axial_limits: list[dict] = field(default_factory=list)
    exponents: dict = field(default_factory=dict)
    maps: dict = field(default_factory=dict)
    approaches: list[dict] = field(default_factory=list)
    #: the runs that met their own track: friction before and after the first approach (``track.study.approach_splits``)
    splits: list[dict] = field(default_factory=list)
    #: the N -> infinity limits of the tilted runs' parts before their first approach
    #: (``track.study.pre_approach_limits``)
    pre_approach: list[dict] = field(default_factory=list)
    viscosity: dict | None = None
    #: the 200-time-unit run along x at the decisive point (runs.csv row), the control, and its seed
    control: object = None
    control_seed: int | None = None
    #: (tilted, seed) -> (lap since the pull started, friction per lap) of the steady runs there
    lap_series: dict = field(default_factory=dict)
    #: the plan's cached dilute-host records (phi of ``dilute_phis``, every sweep: the runs beside the tilted ones)
    axial_dilute: list = field(default_factory=list)
    #: the restitutions the sweep pulls tilted in the main host, largest first (the table's groups)
    restitutions: tuple = ()

    def width(self) -> float:
        """The track width: the mean over the tilted runs with maps (nan without)."""
        return track_study.mean_track_width(self.maps)


def arrays(record: dict, cache: Path = FULL_CACHE) -> dict:
    with np.load(Path(cache) / f"{record['key']}.sim.npz") as d:
        return {k: d[k] for k in d.files}


def load(friction: Path = FRICTION_TABLE, cache: Path = FULL_CACHE) -> TrackStudy:
    """The friction rows and the track sweep's cached records, reduced (``track_study``)."""
    rows = campaign_data.read_table(friction) if Path(friction).exists() else []
    tasks = campaign_data.track_tasks()
    records = campaign_data.cached_records(tasks, cache)

    loaded: dict[str, dict] = {}  # the approaches, the splits and the pre-approach limits read the same runs

    def load_arrays(r):
        if r["key"] not in loaded:
            loaded[r["key"]] = arrays(r, cache)
        return loaded[r["key"]]

    study = TrackStudy(rows, records, restitutions=track_study.tilted_restitutions(tasks))
    # every cached dilute-host run of the plan (the dilute_host sweep and the extra seeds of other sweeps)
    study.axial_dilute = campaign_data.cached_records(
        track_study.tasks_at([t for ts in campaign_data.plan().values() for t in ts], dilute_phis()), cache)
    runs = Path(friction).with_name(RUNS_TABLE.name)
    control = track_study.control_task(tasks, DECISIVE_FORCE, DECISIVE_SIZE)
    if control is not None:
        study.control_seed = control.seed
        study.control = next((r for r in (campaign_data.read_table(runs) if runs.exists() else [])
                              if r.key == control.key()), None)
    study.pairs = track_study.direction_pairs(rows)
    study.laps = track_study.switch_on_laps(records, load_arrays)
    study.lap_series = track_study.lap_series(records, load_arrays, DECISIVE_FORCE, DECISIVE_SIZE)
    study.limits = track_study.tilted_limits(rows, min_particles=LIMIT_MIN_PARTICLES)
    # along x all boxes: they run in their own track
    study.axial_limits = large_force.limit_table(rows, campaign_data.REFERENCE_RESTITUTION,
                                                 min_particles=LIMIT_MIN_PARTICLES)
    study.exponents = track_study.tilted_exponent_table(rows, EXPONENT_SIZES)
    study.maps = track_study.maps_runs(records, load_arrays)
    study.viscosity = track_study.viscosity_run(records, load_arrays)
    width = study.width()
    if math.isfinite(width):
        study.approaches = track_study.approaches(records, load_arrays, width)
        study.splits = track_study.approach_splits(records, load_arrays, width, SPLIT_MAX_PARTICLES)
        tilted = campaign_data.in_use(campaign_data.cached_records(  # every sweep's tilted runs in the main host
            track_study.tilted_tasks_at([t for ts in campaign_data.plan().values() for t in ts]), cache))
        study.pre_approach = track_study.pre_approach_limits(tilted, load_arrays, width,
                                                             min_particles=LIMIT_MIN_PARTICLES)
    return study


def dilute_phis() -> tuple[float, ...]:
    """The dilute hosts the track section compares along x and tilted: the dilute_host sweep's."""
    return campaign_data.DILUTE_HOST.packing_fractions


def report_forces(study: TrackStudy, particles: int) -> list[float]:
    """The forces of the stationary tilted rows at N = ``particles`` of ``exponents``."""
    return sorted(r["force"] for r in track_study.exponent_rows(study.rows, particles))


def entry(limits: list[dict], force: float) -> dict | None:
    return next((t for t in limits if t["force"] == force), None)


def table(study: TrackStudy) -> str:
    """Per (F, N): the friction along x and tilted, their ratio and z, stationarity (* = not stationary)."""
    def cell(v, e, ok):
        return latex.measured(v, e) + ("" if ok else r"$^*$")

    lines = [rf"{eps:g} & {p['force']:g} & {p['particles']} &"
             rf" {cell(p['axial'], p['axial_error'], p['axial_stationary'])} & "
             rf"{cell(p['tilted'], p['tilted_error'], p['tilted_stationary'])} & {p['ratio']:.3f} & {p['z']:+.1f}\\"
             for eps in study.restitutions for p in track_study.direction_pairs(study.rows, restitution=eps)]
    return latex.booktabs("rrrllrr", r"$\varepsilon$ & $F_{ex}$ & $N$ & $\zeta$"
                                     r" along $x$ & $\zeta$ tilted & ratio & $z$", lines)


def inelastic(study: TrackStudy) -> str:
    """The least elastic tilted host (eps = 0.1), tilted: the friction at each force against N
    (stationary rows), beside the reference restitution's (text, ``track_study.inelastic_rows``)."""
    ref = campaign_data.REFERENCE_RESTITUTION

    def cell(r, other):
        return (f"{latex.measured(r['friction'], r['friction_error'])} ($N={r['particles']}$"
                + (f"; $\\varepsilon={ref:g}$: {latex.measured(other['friction'], other['friction_error'])})"
                   if other else ")"))
    parts = [f"$F_{{ex}}={f:g}$: " + ", ".join(cell(r, other) for r, other in pairs)
             for f, pairs in track_study.inelastic_rows(study.rows, study.restitutions, ref)]
    return "; ".join(parts) if parts else "no stationary tilted runs yet"


def approach_table(study: TrackStudy) -> str:
    """Per tilted steady run at phi = 0.8: the path length before it first comes within the track
    width of its own earlier path, measured (or more than it travelled) and for the straight path."""
    lines = [rf"{a['restitution']:g} & {a['bare_friction']:g} & {a['force']:g} & {a['particles']} & {a['seed']} & "
             rf"{a['box_side']:.0f} & {a['straight']:.0f} & "
             + (rf"$>${a['travelled']:.0f}" if math.isinf(a["measured"]) else f"{a['measured']:.0f}") + r"\\"
             for a in sorted(study.approaches, key=lambda a: (a["restitution"], a["bare_friction"], a["force"],
                                                              a["particles"], a["seed"]))]
    return latex.booktabs("rrrrrrrr", r"$\varepsilon$ & $\zeta_0$ & $F_{ex}$ & $N$"
                                      r" & seed & $L$ & straight path & measured",
                          lines)


def split_table(study: TrackStudy) -> str:
    """Per tilted run that met its own track (``TrackStudy.splits``): the path before the first
    approach, the friction before and after it, and the change with its z-score."""
    lines = [rf"{s['restitution']:g} & {s['bare_friction']:g} & {s['force']:g} & {s['particles']} & {s['seed']} & "
             rf"{s['approach']:.0f} & {latex.measured(s['before']['friction'], s['before']['error'])} & "
             rf"{latex.measured(s['after']['friction'], s['after']['error'])} & "
             rf"{100 * s['difference'] / s['before']['friction']:+.1f}\% & {s['z']:+.1f}\\" for s in study.splits]
    if not lines:
        return "no tilted run met its own track\n"
    return latex.booktabs("rrrrrrrrrr", r"$\varepsilon$ & $\zeta_0$ & $F_{ex}$ & $N$ & seed & approach"
                                        r" & $\zeta$ before & $\zeta$ after & change & $z$", lines)


def pre_approach_text(study: TrackStudy) -> str:
    """The N -> infinity limits at F = 5000 and 20000 from the parts before the first approach,
    with their statistical and systematic errors and the boxes (text)."""
    parts = []
    for force in (5000.0, 20000.0):
        t = entry(study.pre_approach, force)
        e = t["estimate"] if t else None
        if e is None:
            continue
        parts.append(rf"$F_{{ex}}={force:g}$: $\zeta_\infty=${e.value:.2f}$\pm${e.stat:.2f} (stat) $\pm${e.sys:.2f}"
                     rf" (sys, {e.central} form; $N=" + "$, $".join(str(n) for n in e.sizes) + "$)")
    return "; ".join(parts) if parts else "not available (fewer than two boxes)"


def split_summary(study: TrackStudy) -> str:
    """The split runs in one phrase: how many, the range of the relative change after the first
    approach and the largest |z| (text)."""
    c = track_study.split_changes(study.splits)
    if c is None:
        return "no tilted run met its own track with 10 blocks or more on either side"
    return (f"{c['runs']} runs, changes from {c['change_min']:+.1f}\\% to {c['change_max']:+.1f}\\%,"
            f" the largest $|z|$ {c['z_max']:.1f}: " + (f"none beyond ${Z_STATIONARY:g}\\sigma$" if not c["beyond"]
                                                       else f"{c['beyond']} beyond ${Z_STATIONARY:g}\\sigma$"))


def _limit_numbers(study: TrackStudy) -> dict[str, str]:
    out = {}
    for f, tag in ((1000.0, "One"), (5000.0, "Five"), (20000.0, "Twenty")):
        t = entry(study.limits, f)
        sizes = "$N=" + "$, $".join(str(int(n)) for n in t["sizes"]) + "$" if t else ""
        lim = t["justified"] if t else None
        out[f"TRLimit{tag}"] = (rf"$\zeta_\infty=${latex.measured(lim.intercept, lim.intercept_error)} ({sizes})"
                                if lim else f"no justified limit ({sizes})" if t else "no stationary tilted runs yet")
    between = track_study.limit_exponent(study.limits, 5000.0)
    out["TRLimitExponent"] = (rf"{between[2]:.3f}$\pm${between[3]:.3f} (between the limits at $F_{{ex}}={between[0]:g}$"
                              rf" and {between[1]:g})" if between
                              else "not available (fewer than two justified limits)")
    exps = study.exponents.get(EXPONENT_SIZES[0])
    forces = report_forces(study, EXPONENT_SIZES[0])
    out["TRExponentTop"] = (rf"{exps[1][-1]:.3f}$\pm${exps[2][-1]:.3f} (between"
                            rf" $F_{{ex}}={forces[-2]:g}$ and {forces[-1]:g})"
                            if exps is not None else "not available")
    out["TRExponents"] = ("; ".join(rf"{f:.0f}: {k:.3f}$\pm${e:.3f}" for f, k, e in zip(*exps))
                          if exps is not None else "not available")
    return out


def _decisive_numbers(study: TrackStudy) -> dict[str, str]:
    d = track_study.pair_at(study.pairs, DECISIVE_FORCE, DECISIVE_SIZE)
    c = study.control
    far = track_study.approach_summary(study.approaches, DECISIVE_FORCE, DECISIVE_SIZE)
    return {
        "TRDecisiveAxial": latex.measured(c.friction, c.friction_error) if c else "not cached",
        "TRControlHalves": (f"{c.friction_first_half:.1f} and {c.friction_second_half:.1f}"
                            f" ($z={c.stationarity_z:.1f}$, "
                            f"trend $z={c.velocity_trend_z:.1f}$)") if c else "not cached",
        "TRDecisiveTilted": latex.measured(d["tilted"], d["tilted_error"]) if d else "not cached",
        "TRRatio": f"{100 * (d['ratio'] - 1):.0f}\\%" if d else "not cached",
        "TRWidth": f"$w={latex.sig(study.width(), 3)}$" if math.isfinite(study.width()) else "not measured yet",
        "TRApproachStraight": latex.sig(far["straight"], 3) if far["straight"] is not None else "not available",
        "TRApproachTravelled": (latex.sig(far["travelled"], 3) if far["travelled"] is not None
                                else "not available"),
        "TRApproachNever": str(far["never"]),
        "TRApproachRuns": str(far["runs"])}


def _viscosity_text(v: dict | None) -> str:
    if not v:
        return "nothing yet (the host-only run is not cached)"

    def fit(tag):
        return (rf"$\nu=${latex.measured(v['nu' + tag], v['nu_error' + tag])} (intercept "
                rf"{latex.measured(v['intercept' + tag], v['intercept_error' + tag])}, $\chi^2={v['chi2' + tag]:.1f}$"
                rf" for {v['dof' + tag]} degrees of freedom)")
    return (f"{fit('_small_k')} from the {track_study.SMALL_K_MODES} smallest wave numbers and "
            rf"{fit('')} from all six (expected intercept $\zeta_0/\langle m\rangle={v['bare_rate']:.2f}$):"
            " the decay rate is concave in $k^2$, the viscosity falls with $k$; the Brinkman length is"
            rf" $l_B=\sqrt{{\nu\langle m\rangle/\zeta_0}}={latex.sig(v['brinkman_length_small_k'], 2)}$"
            rf" (small $k$) to ${latex.sig(v['brinkman_length'], 2)}$ (all)")


def _flow_text(study: TrackStudy) -> str:
    tilted = track_study.first_maps_run(study.maps, True)
    if not (study.viscosity and tilted):
        return "not compared yet (a tilted maps run and the viscosity are needed)"
    cmp = track_study.flow_comparison(tilted, study.viscosity)

    def at(a):
        pts = [d for d in cmp if d["along"] == a]
        return (", ".join(f"{d['measured']:.1f}" for d in pts), ", ".join(f"{d['brinkman']:.1f}" for d in pts),
                ", ".join(f"{d['across']:g}" for d in pts))
    (m0, b0, cs), (m1, b1, _) = at(0.0), at(20.0)
    return (f"at {cs} beside the intruder it is {m0} (the screened Stokes flow of the pull: {b0}); "
            f"20 ahead of it, at the same distances across, {m1} (Stokes: {b1})")


def numbers(study: TrackStudy) -> dict[str, str]:
    """The macros of the large-force section's track paragraphs (``latex.MacroFile`` names in order)."""
    runs = campaign_data.read_table(RUNS_TABLE) if RUNS_TABLE.exists() else []
    fails = track_study.stationarity_failures(runs)
    cost = track_study.records_footprint(study.records, FULL_CACHE)
    out = {**lane_numbers(study), **_limit_numbers(study), **_decisive_numbers(study),
           "TRViscosity": _viscosity_text(study.viscosity), "TRFlow": _flow_text(study),
           "TRFailing": f"{fails['failing']} of the {fails['tested']} runs",
           "TRFailingWhy": failing_text(runs), "TRPerpendicular": perpendicular_text(study.rows),
           "TRRuns": str(cost["runs"]), "TRCpuHours": f"{cost['wall_seconds'] / 3600:.2f}",
           "TRMegabytes": f"{cost['bytes'] / 1e6:.1f}"}
    return {k: out[k] for k in NUMBER_NAMES}


def failing(runs_table: Path = RUNS_TABLE) -> list:
    """The runs (runs.csv rows) whose stationarity test fails."""
    return [r for r in (campaign_data.read_table(runs_table) if Path(runs_table).exists() else [])
            if r.stationary is False]


def failing_text(runs: list) -> str:
    """How many of the stationarity failures of the ``runs`` (runs.csv rows) chance explains, and
    how many are dilute-host runs (phi < 0.8) whose friction falls from the first half to the second
    (the lane building up): ``track_study.stationarity_failures`` (text)."""
    f = track_study.stationarity_failures(runs)
    return (f"{f['failing']} of the {f['tested']} runs fail, about {f['chance']:.0f} expected by chance at"
            f" ${Z_STATIONARY:g}\\sigma$; {f['dilute']} of them are dilute-host runs"
            f" ($\\varphi<{campaign_data.PACKING_FRACTION:g}$), {f['falling']}"
            " of those with the friction of the first half above that of the second")


def perpendicular_text(rows) -> str:
    """The tilted state points' mean velocity perpendicular to the pull against its error: how many,
    the rms and largest z, and the largest as a fraction of the velocity along the pull."""
    p = track_study.perpendicular_velocity(rows)
    if p is None:
        return "no tilted state points yet"
    top = p["top"]
    return (f"over the {p['points']} tilted state points its $z$ (mean over its error) has an rms of"
            f" {p['rms']:.2f} and is at most {p['z']:+.1f} ($\\varphi={top['packing_fraction']:g}$,"
            f" $F_{{ex}}={top['force']:g}$, $N={top['particles']}$: "
            f"{100 * p['top_fraction']:.1f}\\% of the velocity along the pull; at most"
            f" {100 * p['max_fraction']:.1f}\\% at any point)")


def failing_table(runs_table: Path = RUNS_TABLE) -> str:
    """Every run that fails its stationarity test: state point, seed, halves and z."""
    lines = [rf"{r.packing_fraction:g} & {r.restitution:g} & {r.bare_friction:g} & {r.force:g} & {r.particles} & "
             rf"{'tilted' if r.pull_slope else '$x$'} & {r.equilibration:g} & {r.seed} & "
             rf"{r.friction_first_half:.4g} & {r.friction_second_half:.4g} & {r.stationarity_z:+.1f}\\"
             for r in failing(runs_table)]
    return latex.booktabs("rrrrrlrrrrr", r"$\varphi$ & $\varepsilon$ & $\zeta_0$ &"
                                         r" $F_{ex}$ & $N$ & pull & eq. & seed & "
                          r"$\zeta$ 1st half & 2nd half & $z$", lines)


def lane_numbers(study: TrackStudy) -> dict[str, str]:
    """The numbers of the maps paragraph and of the lap-by-lap comparison (text, in order of LANE_NAMES)."""
    out = {k: "not measured yet" for k in LANE_NAMES}
    laps = track_study.lap_times(study.rows, DECISIVE_FORCE)
    if laps:
        out["TRLapTimes"] = ", ".join(f"{t:.1f}" for _, t in laps) + " time units for $N=" + ", ".join(
            str(n) for n, _ in laps) + "$"
    axial, tilted = track_study.first_maps_run(study.maps, False), track_study.first_maps_run(study.maps, True)
    if tilted is not None:
        centre, far = track_study.lane_density(*map_field(tilted, "window", "density"))
        out["TRLane"] = f"number density {centre:.2f} against {far:.2f}"
        s = tilted["record"]["summary"]
        thermal = track_study.thermal_speed(s["temperature"])
        out["TRSpeed"] = (f"$V\\approx{s['intruder_velocity']:.0f}$, {s['intruder_velocity'] / thermal:.0f} times the"
                          f" host's thermal speed $\\sqrt{{T/\\langle m\\rangle}}={thermal:.2f}$")
    if axial is not None:
        st = track_study.stripe(*(map_field(axial, "box", name)[0]
                                  for name in ("density", "temperature", "velocity_1")))
        out["TRStripe"] = (f"number density {st['density']:.2f} against {st['median_density']:.2f}, temperature up to"
                           f" {st['temperature']:.0f} against {st['median_temperature']:.2f}, flowing along $x$ at up"
                           f" to {st['velocity']:.1f} (elsewhere {st['median_velocity']:.2f})")
    out["TRDilute"] = dilute_rates(study)
    out["TRSplit"] = split_summary(study)
    out["TRPreApproach"] = pre_approach_text(study)
    out["TRInelastic"] = inelastic(study)
    drop = track_study.lap_drop(study.laps, study.lap_series.get((False, study.control_seed)), DECISIVE_SIZE,
                                from_lap=LATE_LAP)
    if drop is not None:
        out["TRLapDrop"] = (f"from {drop['first']:.1f} on the first lap (switch-on runs) to {drop['late']:.1f}"
                            f" from the tenth lap on ({100 * drop['drop']:.0f}\\% lower)")
    return out


def dilute_rates(study: TrackStudy) -> str:
    """phi = 0.05, 0.2 at N = 16000: the intruder's collision rate over an undisturbed host's (nu/nu_B,
    mean over the state point's runs, ``dilute_host.rate_ratios``) and the state point's friction
    (friction.csv; *: not stationary), pulled along x against tilted (text)."""
    from microrheology import dilute_host

    ratios = dilute_host.rate_ratios(track_study.distinct_records(study.records + study.axial_dilute),
                                     packing_fractions=dilute_phis())

    def zeta(r):
        return (latex.measured(r["friction"], r["friction_error"]) + ("" if r["stationary"] is True else "$^*$")
                if r is not None else "--")
    parts = [f"$\\varphi={d['point'].packing_fraction:g}$,"
             f" $F_{{ex}}={d['point'].force:g}$: {d['axial'].mean:.2f} along $x$"
             f" ({d['axial'].runs} run{'s' * (d['axial'].runs != 1)})"
             f" against {d['tilted'].mean:.2f} tilted"
             f" ({d['tilted'].runs})"
             f" ($\\zeta$ {zeta(d['axial_row'])} against {zeta(d['tilted_row'])})"
             for d in track_study.dilute_pairs(ratios, study.rows, DILUTE_SIZE)]
    if not parts:
        return "not cached yet"
    return "; ".join(parts) + ("; $^*$: not stationary" if "$^*$" in "".join(parts) else "")


LANE_NAMES = ("TRLapTimes", "TRLane", "TRSpeed", "TRStripe", "TRLapDrop", "TRDilute", "TRInelastic", "TRSplit",
              "TRPreApproach")

NUMBER_NAMES = LANE_NAMES + ("TRLimitOne", "TRLimitFive", "TRLimitTwenty",
                "TRDecisiveAxial", "TRControlHalves", "TRDecisiveTilted", "TRExponents", "TRWidth",
                "TRApproachStraight", "TRApproachTravelled", "TRApproachNever", "TRApproachRuns", "TRViscosity",
                "TRFlow", "TRFailing", "TRFailingWhy", "TRPerpendicular", "TRExponentTop", "TRLimitExponent", "TRRatio",
                "TRRuns", "TRCpuHours", "TRMegabytes")


def map_field(m: dict, frame: str, name: str) -> tuple[np.ndarray, list[float]]:
    """(field, extent) of one maps run: ``frame`` "window" (intruder frame, along x across) or "box"."""
    s, a = m["record"]["summary"], m["arrays"]
    if frame == "window":
        a0, a1, c0, c1, b = s["map_window_geometry"]
        return fields.map_fields(a["map_window"], s["map_samples"], b * b)[name], [a0, a1, c0, c1]
    L = s["box_side"]
    b = s["map_box_bin"]
    return fields.map_fields(a["map_box"], s["map_samples"], b * b)[name], [0.0, L, 0.0, L]
