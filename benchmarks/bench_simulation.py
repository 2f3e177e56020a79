"""Benchmark of the event-driven simulator: collisions/s and events/s on one core.

phi = 0.8, N = 1000, 4096, 16384, 65536; elastic NVE (eps = 1, no friction, no driving) and
driven eps = 0.9 (zeta0 = 1, T_dr from the cached calibration or the Enskog estimate, kicks
every 0.02 counted as events). Timed: the measurement stage only (after a fast growth of the
packing and a short equilibration); compilation is excluded (numba cache, warm-up run first).
The whole run is timed, observables included: 10 chunks, each ending with the overlap scan and
psi6 (~1 us per particle and chunk; a campaign run of 200-4000 time units has 100 chunks of 2-40
time units, a benchmark chunk is 0.3-18 time units). ``bench_event_costs.py`` times the bare event
loop. Goals: >= 1.5 M collisions/s elastic at N = 4096; events/s within 30 percent over N; driven
>= 0.5 M collisions/s. Usage: python benchmarks/bench_simulation.py [--quick]
"""
from __future__ import annotations

import os
import sys

os.environ.setdefault("NUMBA_NUM_THREADS", "1")

from microrheology.simulator import SimulationParameters, simulate  # noqa: E402


def driving_temperature() -> float:
    import json

    from microrheology.simulator.calibration import calibration_file, calibration_key, enskog_driving_temperature
    p = SimulationParameters(packing_fraction=0.8, restitution=0.9)
    f = calibration_file(calibration_key(p))
    if f.exists():
        return float(json.loads(f.read_text())["driving_temperature"])
    return float(enskog_driving_temperature(0.8, 0.9, 1.0, 0.5))


def one(n: int, driven: bool, collisions_target: float, td: float) -> dict:
    rate = 16.0  # pair collisions per particle per unit time at phi = 0.8, T = 1
    duration = max(0.5, collisions_target / (rate * n))
    p = SimulationParameters(packing_fraction=0.8, restitution=0.9 if driven else 1.0,
                             bare_friction=1.0 if driven else 0.0, driving_temperature=td if driven else "auto",
                             particles=n, intruder=False, duration=duration, equilibration=1.0, seed=1,
                             growth_rate=0.02, block_time=max(0.05, duration / 10))
    s = simulate(p, show_progress=False).summary
    return {"N": n, "mode": "driven eps=0.9" if driven else "elastic NVE", "collisions": s["collisions"],
            "events": s["events"], "kicks": s["kicks"], "seconds": s["measurement_wall_seconds"],
            "collisions_per_s": s["collisions_per_second"], "events_per_s": s["events_per_second"],
            "max_overlap": s["max_overlap"]}


def main() -> int:
    quick = "--quick" in sys.argv
    sizes = (1000, 4096) if quick else (1000, 4096, 16384, 65536)
    target = 5e5 if quick else 3e6
    td = driving_temperature()
    one(200, True, 1e4, td)  # warm-up: load the compiled kernels
    rows = [one(n, driven, target, td) for driven in (False, True) for n in sizes]
    head = f"{'N':>6} {'mode':<16} {'collisions':>11} {'events':>11} {'kicks':>10} {'s':>7} {'Mcoll/s':>8} {'Mevents/s':>9}"
    print(head)
    for r in rows:
        print(f"{r['N']:>6} {r['mode']:<16} {r['collisions']:>11} {r['events']:>11} {r['kicks']:>10} "
              f"{r['seconds']:>7.2f} {r['collisions_per_s'] / 1e6:>8.3f} {r['events_per_s'] / 1e6:>9.3f}")
    for mode in ("elastic NVE", "driven eps=0.9"):
        ev = [r["events_per_s"] for r in rows if r["mode"] == mode]
        print(f"{mode}: events/s spread over N (max/min - 1) = {max(ev) / min(ev) - 1:.1%}")
    el = [r for r in rows if r["mode"] == "elastic NVE" and r["N"] == 4096]
    if el:
        print(f"goal >= 1.5 M collisions/s elastic N = 4096: {el[0]['collisions_per_s'] / 1e6:.3f} M/s")
    print(f"driving temperature used: {td:.4f}; worst overlap: {max(r['max_overlap'] for r in rows):.2e}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
