"""Where the event loop's time goes: the measured kernel costs times their calls per event, as shares.

A record (``benchmarks/bench_event_costs.py``, committed in benchmarks/event_costs.json) holds, for
one workload and N, the counted events of a timed measurement stage (events, collisions, invalid
events, rebuilds, kicks, samples; the intruder's collisions and kicks), its wall seconds inside the
compiled event loop (``loop_seconds``) and in all (``stage_seconds``), and the ns per call of each
kernel timed alone (``kernels_ns``). Calls per event: every valid collision re-predicts both
partners, every invalid event, rebuild and kick one particle, and each prediction comes with one
flight update and one heap repair; the intruder's predictions (quartic pair times) are about its
collisions plus its kicks. ``shares`` turns this into the fraction of the stage's time per event
spent in each part; ``rest`` is the loop's time not accounted for by the kernels (dispatch,
prefetch hints, cache misses the single-kernel loops do not see; negative where those loops,
run back to back, cost more than inside the loop), ``measurements`` the stage's time outside the loop.
"""
from __future__ import annotations

import json
from pathlib import Path
from typing import Iterable, Mapping

from microrheology.paths import REPO_ROOT

#: the parts of an event's time, in table order: (key, short column header)
PARTS = (("walk", "list walk"), ("pair_times", "pair times"), ("flights", "flights"),
         ("collide", "collision rule"), ("kicks", "kicks"), ("rebuilds", "rebuilds"), ("heap", "heap"),
         ("samples", "samples"), ("rest", "rest of loop"), ("measurements", "measurements"))
COUNTS = ("events", "collisions", "intruder_collisions", "invalid", "rebuilds", "kicks", "samples",
          "intruder_kicks")
KERNELS = ("predict", "predict_intruder", "walk", "update", "collide", "kick", "rebuild", "heap", "sample")


def shares(record: Mapping) -> dict:
    """{"ns_per_event": stage ns per event, "ns_per_event_loop", "ns_per_collision" (loop),
    "invalid_per_collision", "parts": {part: share of the stage time}, "invalid": share of the
    stage time in invalid events (their update, prediction and heap repair; inside the parts)}."""
    for k in COUNTS + ("loop_seconds", "stage_seconds"):
        if k not in record:
            raise ValueError(f"event-cost record: {k!r} missing")
    kn = record["kernels_ns"]
    for k in KERNELS:
        if k not in kn or not kn[k] >= 0.0:
            raise ValueError(f"event-cost record: kernels_ns[{k!r}] missing or negative ({kn.get(k)!r})")
    ev = record["events"]
    if not ev > 0 or not record["collisions"] > 0:
        raise ValueError(f"event-cost record: events and collisions must be > 0, got {ev}, {record['collisions']}")
    if not 0.0 < record["loop_seconds"] <= record["stage_seconds"]:
        raise ValueError("event-cost record: need 0 < loop_seconds <= stage_seconds, got "
                         f"{record['loop_seconds']}, {record['stage_seconds']}")
    coll = record["collisions"]
    predictions = 2 * coll + record["invalid"] + record["rebuilds"] + record["kicks"]
    intruder = min(predictions, record["intruder_collisions"] + record["intruder_kicks"])
    ns_loop = record["loop_seconds"] / ev * 1e9
    ns_all = record["stage_seconds"] / ev * 1e9
    walk = predictions * kn["walk"]
    ns = {"walk": walk,
          "pair_times": (predictions - intruder) * kn["predict"] + intruder * kn["predict_intruder"] - walk,
          "flights": predictions * kn["update"],
          "collide": coll * kn["collide"],
          "kicks": record["kicks"] * kn["kick"],
          "rebuilds": record["rebuilds"] * kn["rebuild"],
          "heap": predictions * kn["heap"],
          "samples": record["samples"] * kn["sample"]}
    ns = {k: v / ev for k, v in ns.items()}
    ns["rest"] = ns_loop - sum(ns.values())
    ns["measurements"] = ns_all - ns_loop
    invalid = record["invalid"] * (kn["update"] + kn["predict"] + kn["heap"]) / ev
    return {"ns_per_event": ns_all, "ns_per_event_loop": ns_loop,
            "ns_per_collision": record["loop_seconds"] / coll * 1e9,
            "invalid_per_collision": record["invalid"] / coll,
            "parts": {k: ns[k] / ns_all for k, _ in PARTS}, "invalid": invalid / ns_all}


def text_table(records: Iterable[Mapping]) -> str:
    """A plain-text table of ``shares`` (percent), one line per record."""
    head = f"{'workload':<22}{'N':>7}{'ns/ev':>7}{'ns/coll':>8}{'inv/coll':>9}" + "".join(
        f"{h[:10]:>11}" for _, h in PARTS) + f"{'invalid':>9}"
    lines = [head]
    for r in records:
        s = shares(r)
        lines.append(f"{r['workload']:<22}{r['N']:>7}{s['ns_per_event']:>7.0f}{s['ns_per_collision']:>8.0f}"
                     f"{s['invalid_per_collision']:>9.2f}" + "".join(f"{100 * s['parts'][k]:>10.1f}%" for k, _ in PARTS)
                     + f"{100 * s['invalid']:>8.1f}%")
    return "\n".join(lines)


def committed(path=None) -> dict:
    """The committed measurement (benchmarks/event_costs.json: machine, date, commit, load averages, records)."""
    f = Path(path) if path is not None else REPO_ROOT / "benchmarks" / "event_costs.json"
    if not f.is_file():
        raise FileNotFoundError(f"{f}: no event-cost measurement"
                                " (write it with benchmarks/bench_event_costs.py --json)")
    return json.loads(f.read_text())


def _percent(share: float) -> str:
    """A share in whole percent; a share that rounds to zero (a small negative remainder of the
    loop, -0.1 %) prints 0, not -0."""
    text = f"{100 * share:.0f}"
    return "0" if text == "-0" else text


def latex_table(costs: Mapping) -> str:
    """A booktabs tabular of ``shares`` of ``costs["records"]``: workload, N, ns per event and per
    collision, invalid events per collision, then each part's share of the time per event in
    percent; under it, where and when they were measured (machine, load average, date, commit)."""
    for k in ("records", "machine", "date", "commit", "load_average", "load_average_end"):
        if k not in costs:
            raise ValueError(f"event costs: {k!r} missing")
    records = costs["records"]
    cols = "llrrr" + "r" * (len(PARTS) + 1)
    header = ("workload & $N$ & ns/event & ns/coll. & inv./coll. & "
              + " & ".join(h for _, h in PARTS) + r" & (invalid)\\")
    rows = []
    for r in records:
        s = shares(r)
        rows.append(f"{r['workload']} & {r['N']} & {s['ns_per_event']:.0f} & {s['ns_per_collision']:.0f} & "
                    f"{s['invalid_per_collision']:.2f} & "
                    + " & ".join(_percent(s['parts'][k]) for k, _ in PARTS)
                    + f" & {_percent(s['invalid'])}" + r" \\")
    note = (rf"\multicolumn{{{len(cols)}}}{{l}}{{CPU time on {costs['machine']}, load average "
            rf"{costs['load_average']:g}--{costs['load_average_end']:g}; {costs['date']}, commit {costs['commit']}}}\\")
    return "\n".join([rf"\begin{{tabular}}{{{cols}}}\toprule", header + r" \midrule", *rows,
                      r"\midrule", note, r"\bottomrule\end{tabular}"]) + "\n"
