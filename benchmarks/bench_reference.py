"""Side by side with a reference event-driven code: collisions per second, alternating, as a ratio.

Nothing is vendored: the user gives a reference code's C sources (e.g. Smallenburg's EDMD, its
``Single`` folder) by a path in the environment; without it this prints where our per-event
costs are (benchmarks/bench_event_costs.py) and exits 0.

    MICRORHEOLOGY_REFERENCE_EDMD=/path/to/sources   folder of the reference's *.c; built with $CC
                                                     (default cc) and $CFLAGS (default -O3 -march=native),
                                                     -lm; a .c that another #includes is not compiled
    MICRORHEOLOGY_REFERENCE_ARGS="..."               its command-line arguments (default none); it
                                                     runs in a fresh folder per run (its input files:
                                                     MICRORHEOLOGY_REFERENCE_FILES, paths separated by ':')
    MICRORHEOLOGY_REFERENCE_REGEX="..."              regular expression whose first group is the number
                                                     of collisions the reference reports (last match)

Ours: elastic hard disks at phi = 0.8, no driving, no intruder (``bench_simulation.one``), N given
by ``--n``. The two alternate ``--pairs`` times (the machine's speed drifts), and the ratio of our
collisions per second to the reference's is printed per pair and as the median, twice: over
wall-clock seconds, and over CPU seconds (less sensitive to other jobs taking the core on a shared
machine; their cache pollution stays in both), with the load. The reference's seconds are its
whole run's (start-up included: milliseconds); ours, the measurement stage's (growth and
equilibration excluded).

Recipe against Smallenburg's EDMD, ``Single`` (github.com/FSmallenburg/EDMD, read at 2d0c862):
it takes no arguments and no input file with an FCC start; its settings are the globals at the top
of mdSingle.c, so edit a scratch copy (never this repository): FCC start, packing 0.45, N = 4 k^3,
and for N = 32000 20 time units instead of its 100 (~9 M collisions a run)::

    cp -r EDMD/Single /tmp/edmd32000
    sed -i -e 's/^int initialconfig = 0; /int initialconfig = 1; /' \\
           -e 's/^double packfrac = 0.25; /double packfrac = 0.45; /' \\
           -e 's/^int N = 4000; /int N = 32000; /' -e 's/^double maxtime = 100; /double maxtime = 20; /' \\
           /tmp/edmd32000/mdSingle.c
    MICRORHEOLOGY_REFERENCE_EDMD=/tmp/edmd32000 CFLAGS="-Ofast -funroll-loops -march=native" \\
        MICRORHEOLOGY_REFERENCE_REGEX='Collisions: (\\d+)' \\
        python benchmarks/bench_reference.py --n 32768 --collisions 6e6

(N = 4000: the same without the N and maxtime edits, ``--n 4096``; CFLAGS are its Makefile's.)
It prints ``Simtime: ..., Collisions: ...`` every time unit and writes its snapshots into the
run's folder; its thermostat stays on (N/100 random velocity redraws every 0.01 time units: one
per particle and time unit beside ~14 collisions), and it works in 3D: count the neighbours each
of its predictions tests against ours before reading the ratio as a per-work speed.
Usage: python benchmarks/bench_reference.py [--n 4096] [--pairs 3] [--collisions 3e6]
"""
from __future__ import annotations

import argparse
import glob
import os
import re
import resource
import shlex
import shutil
import subprocess
import sys
import tempfile
import time

ENV_SOURCES = "MICRORHEOLOGY_REFERENCE_EDMD"
ENV_ARGS = "MICRORHEOLOGY_REFERENCE_ARGS"
ENV_FILES = "MICRORHEOLOGY_REFERENCE_FILES"
ENV_REGEX = "MICRORHEOLOGY_REFERENCE_REGEX"
ENV_CFLAGS = "CFLAGS"
#: the compiler flags unless $CFLAGS gives the reference's own (EDMD's Makefile: -Ofast -funroll-loops -march=native)
DEFAULT_CFLAGS = "-O3 -march=native"
#: default: a number after the word "collisions" on the same line (e.g. "Collisions: 1234567")
DEFAULT_REGEX = r"(?i)collisions\D{0,40}?(\d+(?:\.\d+)?(?:[eE][+-]?\d+)?)"


def compiled_sources(sources: str) -> list[str]:
    """The *.c in ``sources`` to compile: all but those another of them #includes (EDMD's mdSingle.c
    includes mt19937ar.c; compiling both defines its functions twice and the link fails)."""
    files = sorted(glob.glob(os.path.join(sources, "*.c")))
    if not files:
        raise SystemExit(f"{ENV_SOURCES}={sources}: no *.c files there (give the folder of the reference's C sources)")
    included = set()
    for f in files:
        with open(f, errors="replace") as fh:
            included.update(re.findall(r'^\s*#\s*include\s*"([^"]+\.c)"', fh.read(), flags=re.M))
    return [f for f in files if os.path.basename(f) not in included]


def build(sources: str, workdir: str) -> str:
    """Compile the reference's sources (``compiled_sources``) into ``workdir``; the executable's path."""
    files = compiled_sources(sources)
    cc = os.environ.get("CC", "cc")
    if shutil.which(cc) is None:
        raise SystemExit(f"bench_reference: no C compiler {cc!r} on PATH (set CC)")
    exe = os.path.join(workdir, "reference")
    flags = shlex.split(os.environ.get(ENV_CFLAGS, DEFAULT_CFLAGS))
    res = subprocess.run([cc, *flags, "-o", exe, *files, "-lm"], capture_output=True, text=True)
    if res.returncode != 0:
        lines = res.stderr.strip().splitlines() or ["(no message)"]
        first = next((ln for ln in lines if "error" in ln), lines[-1])
        raise SystemExit(f"bench_reference: {cc} {' '.join(flags)} failed on {ENV_SOURCES}={sources}: {first[-300:]}")
    return exe


def _children_cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def run_reference(exe: str, args: list[str], files: list[str], regex: str) -> tuple[float, float]:
    """Collisions per second of one reference run: its reported collisions over its wall seconds and
    over its CPU seconds (user + system, start-up included in both)."""
    d = tempfile.mkdtemp(prefix="reference_run_")
    for f in files:
        shutil.copy(f, d)
    c, t = _children_cpu(), time.perf_counter()
    res = subprocess.run([exe, *args], cwd=d, capture_output=True, text=True)
    dt, cpu = time.perf_counter() - t, _children_cpu() - c
    shutil.rmtree(d, ignore_errors=True)
    if res.returncode != 0:
        raise SystemExit(f"bench_reference: the reference exited with {res.returncode}: {res.stderr.strip()[-300:]}")
    found = re.findall(regex, res.stdout + res.stderr)
    if not found:
        raise SystemExit(f"bench_reference: {ENV_REGEX}={regex!r} matches nothing in the reference's output "
                         "(set it to a pattern whose first group is its collision count)")
    last = float(found[-1] if isinstance(found[-1], str) else found[-1][0])
    return last / dt, last / max(cpu, 1e-9)


def run_ours(n: int, collisions: float) -> tuple[float, float]:
    """Our collisions per second of the measurement stage (``bench_simulation.one``): over its wall
    seconds (the run's own clock) and over the CPU seconds of its chunks (Run._step timed here with
    time.process_time, one thread; the chunk-end measurements included, growth and equilibration not)."""
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    from bench_simulation import one

    from microrheology.simulator import run as run_module
    inner, cpu = run_module.Run._step, [0.0]

    def timed_step(self):
        if self.stage != 2:
            return inner(self)
        c = time.process_time()
        inner(self)
        cpu[0] += time.process_time() - c

    run_module.Run._step = timed_step
    try:
        r = one(n, False, collisions, 1.0)
    finally:
        run_module.Run._step = inner
    return r["collisions_per_s"], r["collisions"] / max(cpu[0], 1e-9)


def _median(xs: list[float]) -> float:
    ys = sorted(xs)
    m = len(ys) // 2
    return ys[m] if len(ys) % 2 else 0.5 * (ys[m - 1] + ys[m])


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--n", type=int, default=4096, help="our particle number (default 4096)")
    ap.add_argument("--pairs", type=int, default=3, help="alternating (ours, reference) pairs (default 3)")
    ap.add_argument("--collisions", type=float, default=3e6, help="our collisions per run (about)")
    args = ap.parse_args(argv)
    if args.pairs < 1:
        ap.error(f"--pairs must be >= 1, got {args.pairs}")
    if args.n < 16:
        ap.error(f"--n must be >= 16, got {args.n}")
    sources = os.environ.get(ENV_SOURCES, "")
    if not sources:
        print(f"{ENV_SOURCES} not set: no reference code to compare with (see this file's docstring); "
              "our per-event costs: benchmarks/bench_event_costs.py")
        return 0
    if not os.path.isdir(sources):
        raise SystemExit(f"{ENV_SOURCES}={sources}: not a folder (give the folder of the reference's C sources)")
    files = [f for f in os.environ.get(ENV_FILES, "").split(":") if f]
    for f in files:
        if not os.path.isfile(f):
            raise SystemExit(f"{ENV_FILES}: {f} is not a file")
    regex = os.environ.get(ENV_REGEX, DEFAULT_REGEX)
    ref_args = shlex.split(os.environ.get(ENV_ARGS, ""))
    work = tempfile.mkdtemp(prefix="reference_build_")
    exe = build(sources, work)
    wall, cpu = [], []
    for k in range(args.pairs):
        ours, ours_cpu = run_ours(args.n, args.collisions)
        ref, ref_cpu = run_reference(exe, ref_args, files, regex)
        wall.append(ours / ref)
        cpu.append(ours_cpu / ref_cpu)
        print(f"pair {k + 1}: wall-clock ours {ours / 1e6:.3f} M collisions/s (N = {args.n}), reference "
              f"{ref / 1e6:.3f} M/s, ratio {ours / ref:.3g}; CPU time ours {ours_cpu / 1e6:.3f}, reference "
              f"{ref_cpu / 1e6:.3f} M/s, ratio {ours_cpu / ref_cpu:.3g}; load {os.getloadavg()[0]:.2f}", flush=True)
    print(f"ours / reference: median {_median(wall):.3g} ({min(wall):.3g}-{max(wall):.3g}, {args.pairs} pairs, "
          f"wall-clock); CPU time: median {_median(cpu):.3g} ({min(cpu):.3g}-{max(cpu):.3g})")
    shutil.rmtree(work, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
