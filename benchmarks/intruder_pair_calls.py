"""How often the event loop solves the intruder's quartic pair time, and what it costs per event.

Only pairs with the pulled intruder have a relative acceleration, so only they take
``collisions.quartic_time``; every other pair takes a quadratic. For each workload (the intruder
workloads of tools/ab_event_loop.py, N = 4096 by default) a packing is grown and equilibrated as
there; then the same ``events`` events are run twice from that state:

* in a child process with numba's JIT disabled (``NUMBA_DISABLE_JIT=1``: the same IEEE operations
  in Python), with ``events.quartic_time`` wrapped so that every call's inputs and result are recorded;
* compiled, timed (CPU time): the loop's ns per event; both must end in the same state, byte for
  byte (so the recorded calls are the compiled loop's).

The recorded inputs are then timed through the compiled ``quartic_time`` (ns per call, best of
``TRIES``). Printed per workload: quartic calls per event, the share of calls without a collision
(what any early rejection could skip at most), and the quartic's share of the time per event. Two
candidate rejections are counted on the recorded calls (``rejected_by_signs``, ``rejected_by_bound``):
how many calls they would skip; each must skip only calls that return inf (checked).

Usage: python benchmarks/intruder_pair_calls.py [--n 4096] [--events 3e5] [F20000x F20000t ...]
"""
from __future__ import annotations

import argparse
import math
import os
import subprocess
import sys
import tempfile
import time

os.environ.setdefault("NUMBA_NUM_THREADS", "1")

import numpy as np  # noqa: E402

from microrheology.simulator.collisions import quartic_horizon  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, os.pardir, "tools"))

#: timings of the compiled quartic over the recorded calls, the least kept
TRIES = 3
#: passes over the recorded calls per timing (a few hundred calls: repeat for a stable ns per call)
PASSES = 2000
#: relative error allowance of the bound test: > the Horner evaluation's 8 u (u = 2^-53) and the
#: test's own rounding, so that a pair it rejects has every evaluated f(t) > 0 on [0, T]
GAMMA = 1e-14
#: c0 below this is not rejected by the bound (its error bounds are relative: they need normal numbers)
MIN_C0 = 1e-300

_CHILD = """
import sys
import warnings
import numpy as np
import microrheology.simulator.events as ev
from microrheology.simulator import layout as S
from microrheology.simulator.collisions import quartic_time
calls = []
def recorded(*a):
    t = quartic_time(*a)
    calls.append(a + (t,))
    return t
ev.quartic_time = recorded
warnings.simplefilter("ignore", RuntimeWarning)  # the RNG's uint64 products wrap by design
ev.prefetch_row = lambda *a: None   # a numba intrinsic: no Python version (a hint only)
state, events, out = sys.argv[1], int(sys.argv[2]), sys.argv[3]
st = dict(np.load(state))
buf = np.zeros((200000, S.NSCOL))
ev.advance(np.inf, events, st["P"], st["I"], st["NB"], st["head"], st["par"], st["ipar"], st["rng"], buf,
           st["H"], st["HK"])
np.save(out, np.array(calls, dtype=float).reshape(-1, 9))
np.savez(out + ".state.npz", **st)
"""


def _coefficients(drx, dry, dvx, dvy, ax, ay, sigma):
    """quartic_time's coefficients c0..c4 of f(t) = |dr + dv t + a t^2 / 2|^2 - sigma^2."""
    return (drx * drx + dry * dry - sigma * sigma, 2.0 * (drx * dvx + dry * dvy),
            dvx * dvx + dvy * dvy + ax * drx + ay * dry, ax * dvx + ay * dvy, 0.25 * ax * ax + 0.25 * ay * ay)


def rejected_by_signs(drx, dry, dvx, dvy, ax, ay, sigma, tmax):
    """Apart (c0 > 0), receding (c1 >= 0) and not turning back (c2, c3 >= 0; c4 >= 0 always).
    Why quartic_time then returns inf: it returns a time only where it evaluated f <= 0 at a point t in
    [0, T] (or at t = 0 with c0 <= 0); at t >= 0 each Horner step of ``_poly`` rounds a sum of
    non-negative numbers (>= 0, rounding is monotone) and the last one, x + c0 with x >= 0, rounds
    to >= c0 > 0."""
    c0, c1, c2, c3, _ = _coefficients(drx, dry, dvx, dvy, ax, ay, sigma)
    return c0 > 0.0 and c1 >= 0.0 and c2 >= 0.0 and c3 >= 0.0


def rejected_by_bound(drx, dry, dvx, dvy, ax, ay, sigma, tmax):
    """Apart, and c0 exceeds what the negative terms and the rounding can take off on [0, T]:
    c0 > (1 + 1e-9) sum_k (max(0, -c_k) + GAMMA |c_k|) T^k. Why quartic_time then returns inf: the
    points it evaluates lie in [0, T] (the same T, the same operations); Horner's rounding error is
    at most 8u/(1 - 8u) sum |c_k| t^k < GAMMA sum |c_k| t^k (u = 2^-53), so each evaluated f(t) is
    >= c0 (1 - GAMMA) - sum_k (max(0, -c_k) + GAMMA |c_k|) T^k > 0; the 1e-9 covers this sum's own
    rounding. c0 > MIN_C0 keeps the bound clear of underflow; inf or nan never pass."""
    c = _coefficients(drx, dry, dvx, dvy, ax, ay, sigma)
    T = min(tmax, quartic_horizon(drx, dry, dvx, dvy, ax, ay, sigma))
    drop, tk = 0.0, 1.0
    for k in range(1, 5):
        tk *= T                      # T^k by products: inf past the float range (no OverflowError)
        drop += (max(0.0, -c[k]) + GAMMA * abs(c[k])) * tk
    return c[0] > MIN_C0 and c[0] > drop * (1.0 + 1e-9)


def measure(workload: str, n: int, events: int) -> dict:
    import ab_event_loop as ab
    from numba import njit

    from microrheology.simulator import events as ev
    from microrheology.simulator import layout as S
    from microrheology.simulator.collisions import quartic_time

    base = ab.grown_state(n, True, 0.0, workload)
    with tempfile.TemporaryDirectory() as tmp:
        state, out = os.path.join(tmp, "state.npz"), os.path.join(tmp, "calls.npy")
        np.savez(state, **base)
        subprocess.run([sys.executable, "-c", _CHILD, state, str(events), out], check=True,
                       env=dict(os.environ, NUMBA_DISABLE_JIT="1"))
        calls = np.load(out)
        replayed = dict(np.load(out + ".state.npz"))
    st = {k: v.copy() for k, v in base.items()}
    buf = np.zeros((200000, S.NSCOL))
    args = lambda a: (a["P"], a["I"], a["NB"], a["head"], a["par"], a["ipar"], a["rng"], buf, a["H"], a["HK"])  # noqa: E731
    ev.advance(np.inf, 1000, *args({k: v.copy() for k, v in base.items()}))   # compiled, warm
    t = time.process_time()
    ev.advance(np.inf, events, *args(st))
    ns_event = (time.process_time() - t) / events * 1e9
    if any(replayed[k].tobytes() != st[k].tobytes() for k in ab.KEYS):
        raise SystemExit(f"{workload}: the Python replay ended in another state than the compiled loop")

    @njit
    def loop(a, passes):
        s = 0.0
        for _ in range(passes):
            for k in range(a.shape[0]):
                r = quartic_time(a[k, 0], a[k, 1], a[k, 2], a[k, 3], a[k, 4], a[k, 5], a[k, 6], a[k, 7])
                s += r if r < math.inf else 0.0
        return s

    x = np.ascontiguousarray(calls[:, :8])
    loop(x, 1)
    ns_call = math.inf
    for _ in range(TRIES):
        t = time.process_time()
        loop(x, PASSES)
        ns_call = min(ns_call, (time.process_time() - t) / (PASSES * max(len(x), 1)) * 1e9)
    miss = np.isinf(calls[:, 8])
    signs = np.array([rejected_by_signs(*c[:8]) for c in calls], dtype=bool)
    bound = np.array([rejected_by_bound(*c[:8]) for c in calls], dtype=bool)
    if (signs & ~miss).any() or (bound & ~miss).any():
        raise SystemExit(f"{workload}: a candidate rejection skipped a call that collides")
    return {"workload": workload, "N": n, "events": events, "calls": len(calls), "misses": int(miss.sum()),
            "signs": int(signs.sum()), "bound": int(bound.sum()), "ns_call": ns_call, "ns_event": ns_event}


def main() -> int:
    import ab_event_loop as ab
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--n", type=int, default=4096)
    ap.add_argument("--events", type=float, default=3e5)
    ap.add_argument("workloads", nargs="*", default=["F20000x", "F20000t"])
    args = ap.parse_args()
    for w in args.workloads:
        if w not in ab.WORKLOADS:
            ap.error(f"workload {w!r}: not one of {sorted(ab.WORKLOADS)}")
    if args.events < 1e3:
        ap.error(f"--events must be >= 1e3, got {args.events:g}")
    print(f"load average {os.getloadavg()[0]:.1f}; CPU time")
    for w in args.workloads:
        r = measure(w, args.n, int(args.events))
        per_event = r["calls"] / r["events"]
        print(f"{w} N = {r['N']}: {r['calls']} quartic calls in {r['events']} events ({per_event:.2e} per event), "
              f"{r['misses']} without a collision; {r['ns_call']:.0f} ns per call, {r['ns_event']:.0f} ns per event: "
              f"quartic share {100 * per_event * r['ns_call'] / r['ns_event']:.3f} %; candidate rejections skip "
              f"{r['signs']} (signs) and {r['bound']} (bound) calls", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
