"""Fixed-seed runs from two source trees, compared byte for byte: does a change keep what the engine computes?

Each tree (a checkout's root, holding src/microrheology) runs the same short fixed-seed runs
(``RUNS``: elastic, driven, the pulled intruder at a small and a large force along x and tilted,
the dilute host) in its own Python process (PYTHONPATH=TREE/src, its own numba cache) through
``simulate(out=...)``; then every array of the two OUT.npz files must have the same dtype, shape
and bytes, and the two OUT.json summaries must be equal but for the wall-clock entries. Usage:

    git archive main src | tar -x -C /tmp/main_tree     # the reference tree
    .venv/bin/python tools/compare_trees.py /tmp/main_tree .

Prints one line per run; exit status 1 if any run differs.
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

#: (name, SimulationParameters keywords under their stored names, which every tree reads:
#: ``SimulationParameters.from_dict``, a tree from before it as keywords): short runs covering every
#: event type and flight kind
RUNS = (("elastic", dict(packing_fraction=0.8, restitution=1.0, bare_friction=0.0, intruder=False, particles=400,
                         duration=3.0, equilibration=1.0, seed=11)),
        ("driven", dict(packing_fraction=0.8, restitution=0.9, driving_temperature=1.5, intruder=False,
                        particles=400, duration=3.0, equilibration=1.0, seed=12)),
        ("F250 x", dict(packing_fraction=0.8, restitution=0.9, driving_temperature=1.5, pulling_force=250.0,
                        particles=400, duration=3.0, equilibration=1.0, seed=13)),
        ("F20000 tilted", dict(packing_fraction=0.8, restitution=0.9, driving_temperature=1.5,
                               pulling_force=20000.0, pull_slope=0.618, particles=400, duration=2.0,
                               equilibration=0.5, seed=14)),
        ("F5000 tilted eps0.1", dict(packing_fraction=0.8, restitution=0.1, driving_temperature=1.5,
                                     pulling_force=5000.0, pull_slope=0.3, particles=300, duration=1.0,
                                     equilibration=0.5, seed=15)),
        ("dilute F1000 tilted", dict(packing_fraction=0.05, restitution=0.9, driving_temperature=1.0,
                                     pulling_force=1000.0, pull_slope=0.618, particles=400, duration=5.0,
                                     equilibration=1.0, seed=16)))

#: summary entries that describe the machine or the checkout, not the run (left out of the comparison):
#: keys containing one of TIMING_WORDS, and the keys CHECKOUT_KEYS (the git state, the creation time)
TIMING_WORDS = ("wall", "seconds", "per_second")
CHECKOUT_KEYS = ("git", "created_utc")

_CHILD = """
import json, sys
from microrheology.simulator import SimulationParameters, simulate
make = getattr(SimulationParameters, "from_dict", None) or (lambda stored, **kw: SimulationParameters(**stored, **kw))
for name, kw, out in json.loads(sys.argv[1]):
    simulate(make(kw, growth_rate=0.02), out=out, show_progress=False)
"""


def run_tree(tree: str, outdir: str) -> None:
    src = os.path.join(os.path.abspath(tree), "src")
    if not os.path.isdir(os.path.join(src, "microrheology")):
        raise SystemExit(f"compare_trees: {tree}: no src/microrheology there (give a checkout's root)")
    jobs = [(name, kw, os.path.join(outdir, name.replace(" ", "_"))) for name, kw in RUNS]
    env = dict(os.environ, PYTHONPATH=src, NUMBA_NUM_THREADS="1")
    subprocess.run([sys.executable, "-c", _CHILD, json.dumps(jobs)], env=env, check=True, cwd=outdir)


def _summary(path: str) -> dict:
    with open(path) as fh:
        d = json.load(fh)

    def strip(x):
        if isinstance(x, dict):
            return {k: strip(v) for k, v in x.items()
                    if k not in CHECKOUT_KEYS and not any(w in k for w in TIMING_WORDS)}
        return x
    return strip(d)


def differences(a: str, b: str) -> list[str]:
    """What differs between the outputs OUT (a) and OUT (b): array names, or 'summary: KEY'."""
    out = []
    with np.load(a + ".npz", allow_pickle=False) as za, np.load(b + ".npz", allow_pickle=False) as zb:
        for k in sorted(set(za.files) | set(zb.files)):
            if k not in za.files or k not in zb.files:
                out.append(f"array {k}: only in one")
                continue
            x, y = za[k], zb[k]
            if x.dtype != y.dtype or x.shape != y.shape or x.tobytes() != y.tobytes():
                out.append(f"array {k}")
    sa, sb = _summary(a + ".json"), _summary(b + ".json")
    out += [f"summary: {k}" for k in sorted(set(sa) | set(sb)) if sa.get(k) != sb.get(k)]
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("reference", help="root of the reference tree (e.g. main's)")
    ap.add_argument("changed", help="root of the changed tree")
    args = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix="compare_trees_")
    dirs = []
    for k, tree in enumerate((args.reference, args.changed)):
        d = os.path.join(tmp, f"tree{k}")
        os.makedirs(d)
        run_tree(tree, d)
        dirs.append(d)
    bad = 0
    for name, _ in RUNS:
        f = name.replace(" ", "_")
        diff = differences(os.path.join(dirs[0], f), os.path.join(dirs[1], f))
        bad += bool(diff)
        print(f"{name:<22} {'byte-identical' if not diff else 'DIFFERS: ' + ', '.join(diff[:8])}")
    print(f"{len(RUNS) - bad} of {len(RUNS)} runs byte-identical (outputs in {tmp})")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
