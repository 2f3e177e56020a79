"""Benchmark of the machine's memory latency against the simulator's state size.

Why: the event loop's events/s fall ~2x from N = 1000 to 65536 at phi = 0.8 although its work per
event is O(log N). Each event touches the rows of a random particle, its partner and their
neighbours, and sifts two heap paths: random accesses into the state. Whether they hit the core's
own cache depends on the state's size only. This script measures the latency of a random access
(a dependent pointer chase, one pointer per 64-byte line, over a random cycle) for working sets
from 0.5 to 64 MiB, once in memory advised MADV_NOHUGEPAGE (4 KiB pages) and once in 2 MiB-aligned
memory advised MADV_HUGEPAGE (transparent huge pages: whether TLB misses matter), and prints next
to it the simulator's state size per particle (measured on a grown phi = 0.8 state) and what that
is at each benchmark N.

Usage: python benchmarks/bench_memory.py [--quick]
"""
from __future__ import annotations

import mmap
import os
import sys
import time

os.environ.setdefault("NUMBA_NUM_THREADS", "1")

import numpy as np  # noqa: E402
from numba import njit  # noqa: E402

HUGE_PAGE = 2 << 20
LINE = 64


@njit(cache=True)
def _chase(nxt, steps):
    k = 0
    for _ in range(steps):
        k = nxt[k]
    return k


def _buffer(nbytes: int, huge: bool):
    """(int64 array of nbytes, the mapping keeping it alive): private anonymous memory, 2 MiB
    aligned, advised MADV_HUGEPAGE or MADV_NOHUGEPAGE; the kernel may refuse huge pages (the
    huge pages held are reported)."""
    m = mmap.mmap(-1, nbytes + HUGE_PAGE, flags=mmap.MAP_PRIVATE | mmap.MAP_ANONYMOUS)
    raw = np.frombuffer(m, np.uint8)
    off = (-raw.ctypes.data) % HUGE_PAGE
    advice = getattr(mmap, "MADV_HUGEPAGE" if huge else "MADV_NOHUGEPAGE", None)
    if advice is not None:
        m.madvise(advice, off, nbytes)
    return raw[off:off + nbytes].view(np.int64), m


def _anon_huge_kib() -> int:
    try:
        txt = open("/proc/self/smaps_rollup").read()
    except OSError:
        return -1
    return int(txt.split("AnonHugePages:")[1].split()[0])


def latency_ns(nbytes: int, huge: bool, steps: int, rng) -> tuple[float, int]:
    """Mean ns per dependent random access over a working set of nbytes, and the huge pages
    (KiB) the process held while it ran."""
    a, keep = _buffer(nbytes, huge)
    a[:] = 0  # touch every page
    lines = nbytes // LINE
    order = rng.permutation(lines)
    stride = LINE // 8
    a[order[:-1] * stride] = order[1:] * stride
    a[order[-1] * stride] = order[0] * stride
    _chase(a, min(steps, lines))  # warm: caches and TLB as in steady state
    t = time.perf_counter()
    _chase(a, steps)
    ns = (time.perf_counter() - t) / steps * 1e9
    hp = _anon_huge_kib()
    del a, keep
    return ns, hp


def state_bytes_per_particle() -> float:
    from microrheology.simulator import SimulationParameters
    from microrheology.simulator.setup import initial_state
    n = 1000
    st = initial_state(SimulationParameters(packing_fraction=0.8, particles=n, intruder=False, seed=1))
    return sum(v.nbytes for v in st.values()) / n


def main() -> int:
    quick = "--quick" in sys.argv
    sizes_mib = (0.5, 4, 32) if quick else (0.5, 1, 2, 4, 8, 16, 32, 64)
    steps = 1_000_000 if quick else 4_000_000
    rng = np.random.default_rng(1)
    print(f"{'MiB':>6} {'ns/access 4K':>13} {'(THP KiB)':>10} {'ns/access 2M':>13} {'(THP KiB)':>10}")
    for mib in sizes_mib:
        nbytes = int(mib * (1 << 20)) // LINE * LINE
        small, held_small = latency_ns(nbytes, False, steps, rng)
        huge, held_huge = latency_ns(nbytes, True, steps, rng)
        print(f"{mib:>6} {small:>13.1f} {held_small:>10} {huge:>13.1f} {held_huge:>10}")
    b = state_bytes_per_particle()
    print(f"simulator state at phi = 0.8: {b:.0f} bytes per particle")
    for n in (1000, 4096, 16384, 65536):
        print(f"  N = {n:>5}: {b * n / 2**20:6.1f} MiB")
    return 0


if __name__ == "__main__":
    sys.exit(main())
