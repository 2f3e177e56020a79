"""Side by side with a reference event-driven code: collisions per second, alternating, as a ratio.

Nothing is vendored: the user gives a reference code's C sources (e.g. Smallenburg's EDMD, its
``Single`` folder) by a path in the environment; without it this prints where our per-event
costs are (benchmarks/bench_event_costs.py) and exits 0.

    MICRORHEOLOGY_REFERENCE_EDMD=/path/to/sources   folder of the reference's *.c (built with $CC,
                                                     default cc, -O3 -march=native, -lm)
    MICRORHEOLOGY_REFERENCE_ARGS="..."               its command-line arguments (default none); it
                                                     runs in a fresh folder per run (its input files:
                                                     MICRORHEOLOGY_REFERENCE_FILES, paths separated by ':')
    MICRORHEOLOGY_REFERENCE_REGEX="..."              regular expression whose first group is the number
                                                     of collisions the reference reports (last match)

Ours: elastic hard disks at phi = 0.8, no driving, no intruder (``bench_simulation.one``), N given
by ``--n``. The two alternate ``--pairs`` times (the machine's speed drifts), and the ratio of our
collisions per second to the reference's is printed per pair and as the median. The reference's
collisions per second are its reported collisions over its wall time (start-up included).
Usage: python benchmarks/bench_reference.py [--n 4096] [--pairs 3]
"""
from __future__ import annotations

import argparse
import glob
import os
import re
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
#: default: a number after the word "collisions" on the same line (e.g. "Collisions: 1234567")
DEFAULT_REGEX = r"(?i)collisions\D{0,40}?(\d+(?:\.\d+)?(?:[eE][+-]?\d+)?)"


def build(sources: str, workdir: str) -> str:
    """Compile the reference's *.c in ``sources`` into ``workdir``; the executable's path."""
    files = sorted(glob.glob(os.path.join(sources, "*.c")))
    if not files:
        raise SystemExit(f"{ENV_SOURCES}={sources}: no *.c files there (give the folder of the reference's C sources)")
    cc = os.environ.get("CC", "cc")
    if shutil.which(cc) is None:
        raise SystemExit(f"bench_reference: no C compiler {cc!r} on PATH (set CC)")
    exe = os.path.join(workdir, "reference")
    subprocess.run([cc, "-O3", "-march=native", "-o", exe, *files, "-lm"], check=True)
    return exe


def run_reference(exe: str, args: list[str], files: list[str], regex: str) -> float:
    """Collisions per second of one reference run (reported collisions / wall seconds)."""
    d = tempfile.mkdtemp(prefix="reference_run_")
    for f in files:
        shutil.copy(f, d)
    t = time.perf_counter()
    res = subprocess.run([exe, *args], cwd=d, capture_output=True, text=True)
    dt = time.perf_counter() - t
    shutil.rmtree(d, ignore_errors=True)
    if res.returncode != 0:
        raise SystemExit(f"bench_reference: the reference exited with {res.returncode}: {res.stderr.strip()[-300:]}")
    found = re.findall(regex, res.stdout + res.stderr)
    if not found:
        raise SystemExit(f"bench_reference: {ENV_REGEX}={regex!r} matches nothing in the reference's output "
                         "(set it to a pattern whose first group is its collision count)")
    last = found[-1] if isinstance(found[-1], str) else found[-1][0]
    return float(last) / dt


def run_ours(n: int, collisions: float) -> float:
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    from bench_simulation import one
    return one(n, False, collisions, 1.0)["collisions_per_s"]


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
    ratios = []
    for k in range(args.pairs):
        ours = run_ours(args.n, args.collisions)
        ref = run_reference(exe, ref_args, files, regex)
        ratios.append(ours / ref)
        print(f"pair {k + 1}: ours {ours / 1e6:.3f} M collisions/s (N = {args.n}), reference {ref / 1e6:.3f} M/s, "
              f"ratio {ours / ref:.3g}", flush=True)
    ratios.sort()
    print(f"ours / reference: median {ratios[len(ratios) // 2]:.3g} ({ratios[0]:.3g}-{ratios[-1]:.3g}, "
          f"{args.pairs} pairs)")
    shutil.rmtree(work, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
