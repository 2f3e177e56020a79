"""The per-event cost shares (report.event_costs) on a synthetic record whose answer is known by hand."""
import json
import math

import pytest

from microrheology.report.event_costs import PARTS, committed, latex_table, shares, text_table


def record(**over):
    # 1000 events: 300 collisions (600 predictions), 100 invalid, 50 rebuilds, 250 kicks -> 1000
    # predictions, of which 10 + 40 = 50 the intruder's; 20 samples. Loop 1 ms (1000 ns per event),
    # stage 1.25 ms (1250 ns per event).
    r = {"workload": "w", "N": 64, "events": 1000, "collisions": 300, "intruder_collisions": 10,
         "invalid": 100, "rebuilds": 50, "kicks": 250, "samples": 20, "intruder_kicks": 40,
         "loop_seconds": 1e-3, "stage_seconds": 1.25e-3,
         "kernels_ns": {"predict": 200.0, "predict_intruder": 1000.0, "walk": 50.0, "update": 10.0,
                        "collide": 100.0, "kick": 60.0, "rebuild": 400.0, "heap": 80.0, "sample": 50.0}}
    r.update(over)
    return r


def test_shares_by_hand():
    s = shares(record())
    assert s["ns_per_event"] == pytest.approx(1250.0)
    assert s["ns_per_event_loop"] == pytest.approx(1000.0)
    assert s["ns_per_collision"] == pytest.approx(1e-3 / 300 * 1e9)
    assert s["invalid_per_collision"] == pytest.approx(1 / 3)
    ns = {k: v * 1250.0 for k, v in s["parts"].items()}
    assert ns["walk"] == pytest.approx(1000 * 50 / 1000)                       # 50 ns per event
    assert ns["pair_times"] == pytest.approx((950 * 200 + 50 * 1000) / 1000 - 50)  # 190
    assert ns["flights"] == pytest.approx(10.0)
    assert ns["collide"] == pytest.approx(30.0)
    assert ns["kicks"] == pytest.approx(15.0)
    assert ns["rebuilds"] == pytest.approx(20.0)
    assert ns["heap"] == pytest.approx(80.0)
    assert ns["samples"] == pytest.approx(1.0)
    assert ns["rest"] == pytest.approx(1000 - (50 + 190 + 10 + 30 + 15 + 20 + 80 + 1))
    assert ns["measurements"] == pytest.approx(250.0)
    assert math.fsum(s["parts"].values()) == pytest.approx(1.0)
    assert s["invalid"] * 1250 == pytest.approx(100 * (10 + 200 + 80) / 1000)


def test_intruder_predictions_capped_by_all_predictions():
    # an intruder-only toy: more intruder collisions + kicks than predictions cannot make host predictions negative
    s = shares(record(intruder_collisions=2000))
    assert s["parts"]["pair_times"] * 1250 == pytest.approx(1000 * 1000 / 1000 - 50)


@pytest.mark.parametrize("over, word", [({"events": 0}, "events"), ({"loop_seconds": 2e-3}, "loop_seconds"),
                                        ({"kicks": None}, None)])
def test_bad_records(over, word):
    r = record(**over)
    if over.get("kicks", 0) is None:
        del r["kicks"]
        word = "kicks"
    with pytest.raises(ValueError, match=word):
        shares(r)
    r = record()
    r["kernels_ns"] = dict(r["kernels_ns"], heap=-1.0)
    with pytest.raises(ValueError, match="heap"):
        shares(r)


def test_tables_carry_every_part(tmp_path):
    recs = [record(), record(workload="v", N=128)]
    costs = {"machine": "toy CPU, 2 cores", "date": "2026-01-01 00:00 UTC", "commit": "abc1234",
             "load_average": 7.5, "load_average_end": 8.0, "records": recs}
    (tmp_path / "c.json").write_text(json.dumps(costs))
    assert committed(tmp_path / "c.json") == costs
    with pytest.raises(FileNotFoundError, match="bench_event_costs"):
        committed(tmp_path / "none.json")
    with pytest.raises(ValueError, match="commit"):
        latex_table({k: v for k, v in costs.items() if k != "commit"})
    tex = latex_table(costs)
    assert "toy CPU, 2 cores" in tex and "7.5--8" in tex and "abc1234" in tex
    assert tex.startswith(r"\begin{tabular}") and tex.rstrip().endswith(r"\end{tabular}")
    body = [ln for ln in tex.splitlines() if ln.startswith(("w &", "v &"))]
    assert len(body) == 2
    assert body[0].count("&") == 5 + len(PARTS)
    # the shares in a row: the ten parts add up to 100 (up to the rounding to integers)
    cells = [float(c.strip(" \\")) for c in body[0].split("&")[5:5 + len(PARTS)]]
    assert abs(sum(cells) - 100) <= len(PARTS) * 0.5
    assert "1250" in body[0]  # ns per event
    txt = text_table(recs).splitlines()
    assert len(txt) == 3 and txt[1].startswith("w") and txt[2].startswith("v")


def test_a_share_that_rounds_to_zero_prints_0_not_minus_0():
    from microrheology.report.event_costs import _percent

    assert [_percent(x) for x in (-0.001, -0.004, 0.0, 0.004, 0.25, -0.02)] == ["0", "0", "0", "0", "25", "-2"]
