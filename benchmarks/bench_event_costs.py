"""Where the simulator's time goes: cost of its kernels one by one.

Elastic hard disks at phi = 0.8 (N = 4096, no intruder, no driving), after a fast growth:
  * ``predict``      one particle's next-event prediction (its neighbour list + pair times)
  * ``list walk``    the same neighbour-list walk without the pair times (memory traffic alone)
  * ``rebuild``      one neighbour-list rebuild (leave old lists, 3 x 3 cell scan, join new ones)
  * ``heap_update``  one heap repair with an unchanged key
  * ``advance``      the event loop itself, per event and per collision
Numbers are wall-clock nanoseconds per call on one core (numba-compiled, warm). They show which
part a speed-up has to attack (their history: the report's simulation section).
The VM scatters by +-10 percent, occasionally 2x.
Usage: python benchmarks/bench_event_costs.py [N]
"""
from __future__ import annotations

import os
import sys
import time

os.environ.setdefault("NUMBA_NUM_THREADS", "1")

import numpy as np  # noqa: E402
from numba import njit  # noqa: E402

from microrheology.simulator import layout as S  # noqa: E402
from microrheology.simulator.events import advance, predict, synchronise  # noqa: E402
from microrheology.simulator.heap import heap_update  # noqa: E402
from microrheology.simulator.neighbours import rebuild  # noqa: E402
from microrheology.simulator import SimulationParameters  # noqa: E402
from microrheology.simulator.run import Run  # noqa: E402


@njit(cache=True)
def _predict_all(reps, P, I, NB, par, ipar):
    for _ in range(reps):
        for i in range(P.shape[0]):
            predict(i, P[i, S.PT], P, I, NB, par, ipar)


@njit(cache=True)
def _walk_all(reps, P, I, NB):
    acc = 0.0
    count = 0
    for _ in range(reps):
        for i in range(P.shape[0]):
            for k in range(I[i, S.NN]):
                acc += P[NB[i, k], S.X]
                count += 1
    return acc, count


@njit(cache=True)
def _rebuild_all(reps, P, I, NB, head, par, ipar):
    for _ in range(reps):
        for i in range(P.shape[0]):
            rebuild(i, P, I, NB, head, par, ipar)


@njit(cache=True)
def _heap_all(reps, P, H, HK):
    for _ in range(reps):
        for i in range(P.shape[0]):
            heap_update(i, P, H, HK)


def _per_call(fn, calls, *args):
    fn(1, *args)  # compile / load from cache
    t = time.perf_counter()
    out = fn(20, *args)
    return (time.perf_counter() - t) / (20 * calls) * 1e9, out


def main() -> int:
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 4096
    p = SimulationParameters(packing_fraction=0.8, restitution=1.0, bare_friction=0.0, particles=n,
                             intruder=False, duration=1.0, equilibration=1.0, seed=1, growth_rate=0.02)
    run = Run(p, None)
    while run.stage < 2:
        run.step()
    st = run.st
    P, I, NB, head, par, ipar, H, HK = (st[k] for k in ("P", "I", "NB", "head", "par", "ipar", "H", "HK"))
    P0, I0 = P.copy(), I.copy()
    t_pred, _ = _per_call(_predict_all, n, P, I, NB, par, ipar)
    t_walk, (_, count) = _per_call(_walk_all, n, P, I, NB)
    t_heap, _ = _per_call(_heap_all, n, P, H, HK)
    t_rebuild, _ = _per_call(_rebuild_all, n, P, I, NB, head, par, ipar)
    P[:], I[:] = P0, I0
    synchronise(par[S.TNOW], P, I, NB, head, par, ipar, H, HK)
    buf = np.zeros((20000, 8))
    advance(par[S.TNOW] + 0.2, 1 << 40, P, I, NB, head, par, ipar, st["rng"], buf, H, HK)  # warm
    ne0, nc0, ni0, nr0 = ipar[S.NEVENT], ipar[S.NCOLL], ipar[S.NINVAL], ipar[S.NREBUILD]
    t = time.perf_counter()
    advance(par[S.TNOW] + 2.0, 1 << 40, P, I, NB, head, par, ipar, st["rng"], buf, H, HK)
    dt = time.perf_counter() - t
    ne, nc, ni, nr = (ipar[S.NEVENT] - ne0, ipar[S.NCOLL] - nc0, ipar[S.NINVAL] - ni0,
                      ipar[S.NREBUILD] - nr0)
    print(f"N = {n}, phi = 0.8, elastic, skin {par[S.SKIN]}; {count / (20 * n):.2f} neighbours per prediction")
    print(f"predict      {t_pred:7.1f} ns per call")
    print(f"list walk    {t_walk:7.1f} ns per call (no pair times)")
    print(f"rebuild      {t_rebuild:7.1f} ns per call")
    print(f"heap_update  {t_heap:7.1f} ns per call")
    print(f"advance      {dt / ne * 1e9:7.1f} ns per event, {dt / nc * 1e9:7.1f} ns per collision "
          f"({ne} events, {nc} collisions, {ni / nc:.2f} invalid events and {nr / nc:.3f} rebuilds "
          "per collision)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
