"""Paired A/B timing of the event loop: this checkout's ``simulator.events.advance`` against other versions.

This VM's speed drifts by +-15 percent within minutes (once 2x), so two benchmark runs of whole
simulations cannot resolve a 10 percent change. Here every version advances *the same state* (one
grown packing, copied before each call) over the same span of simulated time, in alternating
order, several rounds; the versions must end in bit-identical states (a speed change must not
change the physics), and the ratio to this checkout is taken round by round, so the slow drift
cancels. Usage (each VERSION a copy of ``src/microrheology`` with a changed event loop, e.g. from
``git worktree add /tmp/try HEAD``; a version in the flat layout before the ``simulator/`` folder,
with ``events.py`` at the top, works too):

    .venv/bin/python tools/ab_event_loop.py [--rounds 8] [--collisions 1e6] \\
        --version /tmp/try/src/microrheology [--version ...] 65536:e 65536:d

``N:e`` is elastic NVE, ``N:d`` driven eps = 0.9 (zeta0 = 1, the calibrated T_dr), both phi = 0.8,
no intruder; ``N:F250x``, ``N:F250t``, ``N:F20000x``, ``N:F20000t`` the driven host at phi = 0.8 with
the pulled intruder (F = 250 or 20000, along x or tilted by the golden slope) and ``N:dilute`` the
dilute host phi = 0.05 pulled with F = 1000 tilted: the campaign's workloads
(benchmarks/bench_event_costs.py). Printed: median M events/s per version and the median (min-max)
ratio to this checkout, timed by the process's CPU time (``--clock wall`` for wall-clock time).
Each version is copied under a new package name (``abv0``, ``abv1``, ...) into a temporary folder,
so it is compiled afresh (numba cache keyed by its sources, see ``microrheology/__init__.py``).
"""
from __future__ import annotations

import argparse
import importlib
import os
import shutil
import sys
import tempfile
import time

os.environ.setdefault("NUMBA_NUM_THREADS", "1")

import numpy as np  # noqa: E402

import microrheology.simulator.events as this  # noqa: E402
from microrheology.simulator import SimulationParameters  # noqa: E402
from microrheology.simulator import layout as S  # noqa: E402
from microrheology.simulator.run import Run  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, "benchmarks"))
from bench_simulation import driving_temperature  # noqa: E402  (the benchmark's T_dr at eps = 0.9)
from bench_event_costs import driving_temperature as calibrated_temperature  # noqa: E402  (T_dr at phi)
from microrheology.track import GOLDEN_SLOPE  # noqa: E402

KEYS = ("P", "I", "NB", "head", "par", "ipar", "rng", "H", "HK")


#: the intruder workloads: case name -> (packing fraction, pulling force, pull slope)
WORKLOADS = {"F250x": (0.8, 250.0, 0.0), "F250t": (0.8, 250.0, GOLDEN_SLOPE), "F20000x": (0.8, 20000.0, 0.0),
             "F20000t": (0.8, 20000.0, GOLDEN_SLOPE), "dilute": (0.05, 1000.0, GOLDEN_SLOPE)}


def grown_state(n: int, driven: bool, td: float, workload: str | None = None) -> dict:
    if workload is not None:
        phi, force, slope = WORKLOADS[workload]
        p = SimulationParameters(packing_fraction=phi, restitution=0.9, bare_friction=1.0,
                                 driving_temperature=calibrated_temperature(phi), force=force,
                                 pull_slope=slope, particles=n, intruder=True, duration=1.0, equilibration=0.5,
                                 seed=1, growth_rate=0.02)
    else:
        p = SimulationParameters(packing_fraction=0.8, restitution=0.9 if driven else 1.0,
                                 bare_friction=1.0 if driven else 0.0, driving_temperature=td if driven else "auto",
                                 particles=n, intruder=False, duration=1.0, equilibration=0.5, seed=1,
                                 growth_rate=0.02)
    run = Run(p, None)
    while run.stage < 2:
        run.step()
    return {k: run.st[k].copy() for k in KEYS}


def _copier(layout_module):
    """How a version's own ``layout.allocate`` lays the state out: cache-aligned copies where it has
    ``layout.aligned`` (HK with its heap offset), plain copies otherwise."""
    al = getattr(layout_module, "aligned", None)
    if al is None:
        return lambda k, a: a.copy()
    return lambda k, a: al(a, layout_module.HEAP_OFFSET) if k == "HK" else al(a)


#: the clocks ``--clock`` can time with: the process's CPU time (default: on a loaded machine the
#: time slices of other jobs do not count, their cache pollution still does) or wall-clock time
CLOCKS = {"cpu": time.process_time, "wall": time.perf_counter}


def timed(events_module, base: dict, span: float, buf: np.ndarray, clock=time.process_time) -> tuple[float, bytes]:
    a = {k: events_module.copy_array(k, base[k]) for k in KEYS}
    ne0 = a["ipar"][S.NEVENT]
    t = clock()
    events_module.advance(a["par"][S.TNOW] + span, 1 << 40, a["P"], a["I"], a["NB"], a["head"], a["par"],
                          a["ipar"], a["rng"], buf, a["H"], a["HK"])
    dt = clock() - t
    return (a["ipar"][S.NEVENT] - ne0) / dt / 1e6, b"".join(a[k].tobytes() for k in KEYS)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--version", action="append", required=True, help="path of a microrheology package copy")
    ap.add_argument("--rounds", type=int, default=8)
    ap.add_argument("--collisions", type=float, default=1e6, help="collisions per timed call (about)")
    ap.add_argument("--clock", choices=sorted(CLOCKS), default="cpu",
                    help="time the calls by the process's CPU time (default) or wall-clock time")
    ap.add_argument("cases", nargs="+", help="N:e (elastic) or N:d (driven)")
    args = ap.parse_args()
    if args.rounds < 1:
        ap.error(f"--rounds must be >= 1, got {args.rounds}")
    tmp = tempfile.mkdtemp(prefix="ab_event_loop_")
    sys.path.insert(0, tmp)
    this.copy_array = _copier(S)
    versions = [("this", this)]
    for k, path in enumerate(args.version):
        sub = next((s for s in ("simulator.events", "events")
                    if os.path.isfile(os.path.join(path, *s.split(".")) + ".py")), None)
        if sub is None:
            ap.error(f"--version {path}: no simulator/events.py or events.py there "
                     "(give the package folder src/microrheology)")
        shutil.copytree(path, os.path.join(tmp, f"abv{k}"), ignore=shutil.ignore_patterns("__pycache__"))
        mod = importlib.import_module(f"abv{k}.{sub}")
        layout = sub.rsplit(".", 1)[0] + ".layout" if "." in sub else "layout"
        mod.copy_array = _copier(importlib.import_module(f"abv{k}.{layout}"))
        versions.append((path, mod))
    td = driving_temperature()
    buf = np.zeros((200000, 8))
    for case in args.cases:
        n, mode = case.split(":")
        if mode not in ("e", "d", *WORKLOADS):
            ap.error(f"case {case!r}: the mode after N: must be e, d or one of {sorted(WORKLOADS)}")
        n, driven = int(n), mode != "e"
        workload = mode if mode in WORKLOADS else None
        base = grown_state(n, driven, td, workload)
        # ~16 collisions per disk and time unit at phi = 0.8 (about 1 at phi = 0.05, with 50 kicks)
        span = args.collisions / (16.0 * n) * (0.5 if driven else 1.0) * (16.0 if mode == "dilute" else 1.0)
        for _, mod in versions:  # compile and warm up
            timed(mod, base, 0.05 * span, buf)
        rates = {name: [] for name, _ in versions}
        for r in range(args.rounds):
            ref = None
            for name, mod in versions if r % 2 == 0 else versions[::-1]:
                rate, final = timed(mod, base, span, buf, CLOCKS[args.clock])
                rates[name].append(rate)
                if ref is None:
                    ref = final
                elif final != ref:                    # every state array, byte for byte
                    raise SystemExit(f"{name}: final state differs from the other versions (not bit-identical)")
        a = np.array(rates["this"])
        print(f"N = {n} {workload or ('driven' if driven else 'elastic')}: this checkout "
              f"{np.median(a):.3f} M events/s ({args.clock} time, {args.rounds} rounds)")
        for name, _ in versions[1:]:
            ratio = np.array(rates[name]) / a
            print(f"  {name}: {np.median(rates[name]):.3f} M events/s, ratio {np.median(ratio):.3f} "
                  f"({ratio.min():.2f}-{ratio.max():.2f})", flush=True)
    shutil.rmtree(tmp, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
