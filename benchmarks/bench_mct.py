"""Schematic-MCT benchmark: host solve, probe solve, Fig. 1 sweep, JIT compile and cached start.

Prints a table. Goals (issue 3, 2-core machine): <= 5 ms per warm probe solve, <= 5 s for the
warm Fig. 1 sweep (2 closures x 4 sigma x 60 forces), no recompilation per parameter set.
Cold JIT is measured in a subprocess with a fresh NUMBA_CACHE_DIR, the cached start in a second
subprocess that reuses that cache.
"""
from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time

import numpy as np

SNIPPET = """
import time
t0 = time.perf_counter()
from microrheology.mct import solve_host, solve_probe
h = solve_host(-0.05)
solve_probe(-0.05, 200.0, 1.0, 'quadratic', 'real-prefactor-abs', host=h)
print(time.perf_counter() - t0)
"""


def best(f, repeat=5):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return min(times), float(np.median(times))


def subprocess_time(cache_dir):
    env = dict(os.environ, NUMBA_CACHE_DIR=cache_dir)
    t0 = time.perf_counter()
    out = subprocess.run([sys.executable, "-c", SNIPPET], env=env, capture_output=True, text=True,
                         check=True)
    return time.perf_counter() - t0, float(out.stdout.strip().splitlines()[-1])


def main():
    from microrheology.mct import friction_curve, solve_host, solve_probe, solver

    rows = []
    with tempfile.TemporaryDirectory() as cache:
        wall, inner = subprocess_time(cache)
        rows.append(("JIT compile, first call (fresh cache, subprocess)", inner, wall))
        wall, inner = subprocess_time(cache)
        rows.append(("cached start (same cache, subprocess)", inner, wall))

    solve_host(-0.05)  # warm this process
    for s in (-0.05, -0.001):
        b, m = best(lambda: solve_host(s))
        rows.append((f"host solve sigma={s:g} ({solve_host(s).n_blocks} blocks)", b, m))
    host = solve_host(-0.05)
    probe_times = []
    for cl, F in (("linear", 0.0), ("linear", 10.0), ("quadratic", 100.0), ("quadratic", 1e4)):
        b, m = best(lambda: solve_probe(-0.05, 200.0, F, cl, "real-prefactor-abs", host=host))
        probe_times.append(b)
        rows.append((f"probe solve {cl} F={F:g} (warm)", b, m))
    n_sig_before = len(solver.integrate.signatures)
    forces = np.logspace(-2, 4, 60)

    def sweep():
        for cl in ("linear", "quadratic"):
            for s in (-0.1, -0.05, -0.01, -0.001):
                friction_curve(s, 200.0, forces, cl, "real-prefactor-abs")

    b, m = best(sweep, repeat=2)
    rows.append(("Fig. 1 sweep: 2 closures x 4 sigma x 60 F (hosts included)", b, m))
    n_sig_after = len(solver.integrate.signatures)

    print(f"{'quantity':62s} {'best [s]':>10s} {'median/wall [s]':>16s}")
    for name, a, c in rows:
        print(f"{name:62s} {a:10.4f} {c:16.4f}")
    print(f"probe solve, worst of the four (warm): {1e3 * max(probe_times):.2f} ms (goal <= 5 ms)")
    print(f"Fig. 1 sweep: {rows[-1][1]:.2f} s (goal <= 5 s), "
          f"{rows[-1][1] / 480 * 1e3:.2f} ms per point")
    print(f"compiled signatures of the solver before/after the sweep: {n_sig_before}/{n_sig_after}"
          " (no recompilation per parameter set)")
    print(f"cores: {os.cpu_count()}, load average: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
