"""Where the simulator's time goes, per event, on the campaign's workloads.

For each workload (``WORKLOADS``: the elastic box, hard disks at phi = 0.8 without driving or
intruder, the engine's own speed and the one to compare with other event-driven codes; the driven
inelastic host at phi = 0.8 with the pulled intruder at a small and a large force, along x and
tilted by the golden slope; the dilute host phi = 0.05 pulled tilted; eps = 0.9, zeta0 = 1, the
calibrated T_dr) and each N, a packing is grown and equilibrated,
then its measurement stage is run as a campaign run runs it (``Run.step``) and timed: the whole stage
and, inside it, the compiled event loop (``advance``). On a copy of the final state every kernel is
then timed alone, one call per particle in storage order (spatially sorted, so mostly from the
cache: the kernel's own work; the loop's cache misses stay in its "rest"), best of ``TRIES``:
  * ``predict``    a host's next-event prediction (its neighbour list + pair times); the
                   intruder's (quartic pair times) separately
  * ``walk``       the same neighbour-list walk without the pair times
  * ``update``     one particle's flight to a later time (lazy synchronisation)
  * ``collide``    the collision rule of a pair
  * ``kick``       one Ornstein-Uhlenbeck kick (with its two normal deviates)
  * ``rebuild``    one neighbour-list rebuild
  * ``heap``       one heap repair of the root particle, its key moved ahead by an exponential
                   time of the mean per-particle event interval (as after a processed event)
  * ``sample``     one global sample (intruder position, host energy)
``microrheology.report.event_costs.shares`` multiplies these by the counted calls per event and
gives each its share of the measured time per event (the rest: event dispatch, prefetch hints and
cache misses the single-kernel loops do not see); the measurements' share is the stage's time
outside the event loop. Times are the process's CPU time (``time.process_time``, one thread), not
wall-clock: on a machine shared with other jobs, wall-clock times of single kernels scatter by
factors of 2-4; CPU time still carries the other jobs' cache pollution, so absolute numbers
scatter (+-15 percent), the shares less. A small run of every workload first loads the compiled
kernels (their compilation would otherwise be timed).

Usage: python benchmarks/bench_event_costs.py [--n 4096 [65536]] [--events 3e5] [--json FILE]
``--json`` writes the measured numbers (with machine, date, commit) for the report
(benchmarks/event_costs.json, read by analysis/simulation_validation.py).
"""
from __future__ import annotations

import argparse
import datetime
import json
import os
import platform
import subprocess
import sys
import time

os.environ.setdefault("NUMBA_NUM_THREADS", "1")

import numpy as np  # noqa: E402
from numba import njit  # noqa: E402

from microrheology.report.event_costs import shares, text_table  # noqa: E402
from microrheology.simulator import SimulationParameters  # noqa: E402
from microrheology.simulator import layout as S  # noqa: E402
from microrheology.simulator import run as run_module  # noqa: E402
from microrheology.simulator.calibration import calibration_file, calibration_key  # noqa: E402
from microrheology.simulator.events import _collide, _kick, _sample, predict  # noqa: E402
from microrheology.simulator.flights import update  # noqa: E402
from microrheology.simulator.heap import heap_update  # noqa: E402
from microrheology.simulator.neighbours import rebuild  # noqa: E402
from microrheology.track import GOLDEN_SLOPE  # noqa: E402

#: (name, packing fraction, pulling force, pull slope): the elastic box (force None: eps = 1, no
#: driving, no intruder) and the campaign's kinds of runs (eps = 0.9, zeta0 = 1)
ELASTIC = "phi0.8 elastic"
WORKLOADS = ((ELASTIC, 0.8, None, 0.0),
             ("phi0.8 F250 x", 0.8, 250.0, 0.0),
             ("phi0.8 F250 tilted", 0.8, 250.0, GOLDEN_SLOPE),
             ("phi0.8 F20000 x", 0.8, 20000.0, 0.0),
             ("phi0.8 F20000 tilted", 0.8, 20000.0, GOLDEN_SLOPE),
             ("phi0.05 F1000 tilted", 0.05, 1000.0, GOLDEN_SLOPE))
#: events per particle and time unit, to size the timed span: 50 kicks (dt = 0.02) plus collisions
#: (the elastic box: collisions and their invalid events only)
EVENT_RATE = {0.8: 50.0 + 16.0, 0.05: 50.0 + 1.0, ELASTIC: 21.0}
#: kernel calls per particle in the single-kernel loops (enough for a stable ns per call)
REPS = 4
#: timings of each kernel loop, the least kept (another job's time slice only ever adds)
TRIES = 3
clock = time.process_time


@njit(cache=True)
def _predict_loop(order, reps, P, I, NB, par, ipar):
    for _ in range(reps):
        for i in order:
            predict(i, P[i, S.PT], P, I, NB, par, ipar)


@njit(cache=True)
def _walk_loop(order, reps, P, I, NB):
    acc = 0.0
    count = 0
    for _ in range(reps):
        for i in order:
            for k in range(I[i, S.NN]):
                acc += P[NB[i, k], S.X]
                count += 1
    return acc, count


@njit(cache=True)
def _update_loop(order, reps, P):
    for r in range(reps):
        for i in order:
            update(i, P[i, S.PT] + 1e-6, P)


@njit(cache=True)
def _collide_loop(order, reps, P, I, NB, par, ipar):
    for _ in range(reps):
        for i in order:
            if I[i, S.NN] > 0:
                j = NB[i, 0]
                _collide(i, j, max(P[i, S.PT], P[j, S.PT]), P, I, par, ipar)


@njit(cache=True)
def _kick_loop(order, reps, P, I, par, ipar, rng):
    for _ in range(reps):
        for i in order:
            _kick(i, P[i, S.PT], P, I, par, ipar, rng)


@njit(cache=True)
def _rebuild_loop(order, reps, P, I, NB, head, par, ipar):
    for _ in range(reps):
        for i in order:
            rebuild(i, P, I, NB, head, par, ipar)


@njit(cache=True)
def _heap_loop(steps, P, H, HK):
    for k in range(steps.shape[0]):
        i = H[0, 0]
        P[i, S.EVT] = HK[0] + steps[k]
        heap_update(i, P, H, HK)


@njit(cache=True)
def _sample_loop(calls, P, I, par, ipar, buf):
    for k in range(calls):
        _sample(par[S.TNOW], P, I, par, ipar, buf, k % buf.shape[0])


KEYS = ("P", "I", "NB", "head", "par", "ipar", "rng", "H", "HK")


def _copy(st):
    """Copies laid out as ``layout.allocate`` lays them out (cache-aligned where it aligns)."""
    al = getattr(S, "aligned", None)
    if al is None:
        return {k: st[k].copy() for k in KEYS}
    return {k: al(st[k], S.HEAP_OFFSET if k == "HK" else 0) for k in KEYS}


def _ns(fn, calls, *args):
    """CPU ns per call of ``fn(*args)`` making ``calls`` kernel calls (compiled/warmed before)."""
    t = clock()
    out = fn(*args)
    return (clock() - t) / calls * 1e9, out


def kernel_costs(st, event_interval: float, seed: int = 0) -> dict:
    """CPU ns per call of each kernel on copies of the state ``st`` (all particles, storage order)."""
    rng = np.random.default_rng(seed)
    n = st["P"].shape[0]
    intr = int(st["ipar"][S.INTR])
    hosts = np.array([i for i in range(n) if i != intr], dtype=np.int64)
    out = {}

    def timed(name, fn, calls, make_args, warm_args=None):
        fn(*(warm_args or make_args()))               # compile / load from the cache, warm
        best = None
        for _ in range(TRIES):
            ns, res = _ns(fn, calls, *make_args())
            best = ns if best is None else min(best, ns)
        out[name] = best
        return res

    def on(copy_keys):
        a = _copy(st)
        return [a[k] for k in copy_keys]

    small = hosts[:64]
    timed("predict", _predict_loop, REPS * hosts.size,
          lambda: [hosts, REPS, *on(("P", "I", "NB", "par", "ipar"))], [small, 1, *on(("P", "I", "NB", "par", "ipar"))])
    if intr >= 0:
        one = np.full(max(1, 2000), intr, dtype=np.int64)
        timed("predict_intruder", _predict_loop, one.size,
              lambda: [one, 1, *on(("P", "I", "NB", "par", "ipar"))],
              [one[:4], 1, *on(("P", "I", "NB", "par", "ipar"))])
    else:
        out["predict_intruder"] = out["predict"]
    a = _copy(st)
    _, count = timed("walk", _walk_loop, REPS * hosts.size, lambda: [hosts, REPS, a["P"], a["I"], a["NB"]],
                     [small, 1, a["P"], a["I"], a["NB"]])
    out["neighbours"] = count / (REPS * hosts.size)
    timed("update", _update_loop, REPS * hosts.size, lambda: [hosts, REPS, *on(("P",))], [small, 1, *on(("P",))])
    timed("collide", _collide_loop, REPS * hosts.size,
          lambda: [hosts, REPS, *on(("P", "I", "NB", "par", "ipar"))], [small, 1, *on(("P", "I", "NB", "par", "ipar"))])
    timed("kick", _kick_loop, REPS * hosts.size,
          lambda: [hosts, REPS, *on(("P", "I", "par", "ipar", "rng"))],
          [small, 1, *on(("P", "I", "par", "ipar", "rng"))])
    timed("rebuild", _rebuild_loop, REPS * hosts.size,
          lambda: [hosts, REPS, *on(("P", "I", "NB", "head", "par", "ipar"))],
          [small, 1, *on(("P", "I", "NB", "head", "par", "ipar"))])
    steps = rng.exponential(n * event_interval, REPS * n)
    timed("heap", _heap_loop, steps.size, lambda: [steps, *on(("P", "H", "HK"))], [steps[:64], *on(("P", "H", "HK"))])
    buf = np.zeros((1024, S.NSCOL))
    timed("sample", _sample_loop, 100000, lambda: [100000, *on(("P", "I", "par", "ipar")), buf],
          [10, *on(("P", "I", "par", "ipar")), buf])
    return out


def driving_temperature(phi: float) -> float:
    f = calibration_file(calibration_key(SimulationParameters(packing_fraction=phi, restitution=0.9)))
    if not f.exists():
        raise SystemExit(f"bench_event_costs: no calibration of T_dr at phi = {phi} ({f})")
    return float(json.loads(f.read_text())["driving_temperature"])


def measure(name: str, phi: float, force: float, slope: float, n: int, events: float) -> dict:
    """The counted calls and timed kernels of one workload at N = n (about ``events`` events timed)."""
    duration = events / (n * EVENT_RATE[name if force is None else phi])
    if force is None:
        host = dict(restitution=1.0, bare_friction=0.0, intruder=False)
    else:
        host = dict(restitution=0.9, bare_friction=1.0, driving_temperature=driving_temperature(phi),
                    pulling_force=force, pull_slope=slope, intruder=True)
    p = SimulationParameters(packing_fraction=phi, **host, particles=n, duration=duration,
                             equilibration=1.0 if n <= 8192 else 0.3, seed=1, growth_rate=0.02,
                             block_time=duration / 4, max_lag=duration / 5)
    run = run_module.Run(p, None)
    while run.stage < 2:
        run.step()
    loop = [0.0]
    inner = run_module.advance_state

    def timed_advance(st, t_stop, max_events, buf):
        t = clock()
        code = inner(st, t_stop, max_events, buf)
        loop[0] += clock() - t
        return code

    ipar0 = run.st["ipar"].copy()
    t0 = float(run.st["par"][S.TNOW])
    run_module.advance_state = timed_advance
    try:
        tw = clock()
        while run.stage < 3:
            run.step()
        stage = clock() - tw
    finally:
        run_module.advance_state = inner
    ip = run.st["ipar"] - ipar0
    span = float(run.st["par"][S.TNOW]) - t0
    ev = int(ip[S.NEVENT])
    rec = {"workload": name, "N": n, "packing_fraction": phi, "force": 0.0 if force is None else force,
           "pull_slope": slope,
           "events": ev, "collisions": int(ip[S.NCOLL]), "intruder_collisions": int(ip[S.NCOLL_INTR]),
           "invalid": int(ip[S.NINVAL]), "rebuilds": int(ip[S.NREBUILD]), "kicks": int(ip[S.NKICK]),
           "samples": int(round(span / p.sample_interval)),
           "intruder_kicks": int(round(span / p.kick_interval)) if p.intruder and p.bare_friction > 0 else 0,
           "loop_seconds": loop[0], "stage_seconds": stage}
    rec["kernels_ns"] = kernel_costs(run.st, span / max(ev, 1))
    return rec


def _machine() -> dict:
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout.strip()
    dirty = subprocess.run(["git", "status", "--porcelain", "src"], capture_output=True, text=True).stdout.strip()
    cpu = next((ln.split(":", 1)[1].strip() for ln in open("/proc/cpuinfo") if ln.startswith("model name")), "?") \
        if os.path.exists("/proc/cpuinfo") else platform.processor()
    return {"machine": f"{cpu}, {os.cpu_count()} cores", "date": datetime.datetime.now(datetime.timezone.utc)
            .strftime("%Y-%m-%d %H:%M UTC"), "commit": commit + ("+" if dirty else ""),
            "load_average": round(os.getloadavg()[0], 1)}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--n", type=int, nargs="+", default=[4096], help="particle numbers (default 4096)")
    ap.add_argument("--events", type=float, default=3e5, help="events timed per workload (about)")
    ap.add_argument("--workload", action="append", help="only these workloads (names as in WORKLOADS)")
    ap.add_argument("--json", help="write the measured numbers to this file")
    args = ap.parse_args()
    names = [w[0] for w in WORKLOADS]
    for w in args.workload or ():
        if w not in names:
            ap.error(f"--workload {w!r}: not one of {names}")
    if args.events < 1e4:
        ap.error(f"--events must be >= 1e4, got {args.events:g}")
    for name, phi, force, slope in WORKLOADS:       # load every compiled kernel (not timed)
        if not args.workload or name in args.workload:
            measure(name, phi, force, slope, 256, 2e4)
    info = _machine()
    records = []
    for n in args.n:
        for name, phi, force, slope in WORKLOADS:
            if args.workload and name not in args.workload:
                continue
            records.append(measure(name, phi, force, slope, n, args.events))
            print(f"measured {name} N = {n}", file=sys.stderr, flush=True)
    info["load_average_end"] = round(os.getloadavg()[0], 1)
    print(f"{info['machine']}; {info['date']}; commit {info['commit']}; load average "
          f"{info['load_average']}-{info['load_average_end']} (shares matter more than ns on a loaded machine)")
    print(text_table(records))
    for r in records:
        s = shares(r)
        print(f"  {r['workload']} N = {r['N']}: {r['kernels_ns']['neighbours']:.2f} neighbours per prediction, "
              f"predict {r['kernels_ns']['predict']:.0f} ns (walk {r['kernels_ns']['walk']:.0f}), intruder "
              f"{r['kernels_ns']['predict_intruder']:.0f} ns, {s['ns_per_collision']:.0f} ns per collision")
    if args.json:
        with open(args.json, "w") as fh:
            json.dump({**info, "records": records}, fh, indent=1)
            fh.write("\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
