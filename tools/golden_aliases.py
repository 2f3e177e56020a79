"""Map the engine fingerprints recorded by earlier engines onto golden fingerprints (golden.json aliases).

Before ``simulator/golden.py`` the fingerprint was the SHA-256 (16 hex digits) of the engine's source
text (simulator/*.py and system.py, names and bytes). For every such fingerprint found in the
campaign's records, this finds a commit whose sources hash to it, checks that commit out in a
temporary worktree, runs today's golden runs there with that commit's code, and, if every digest
equals today's, writes the fingerprint into golden.json's "aliases" (commit and digests), so that
``campaign --verify`` still holds those records to bit-identity.

    .venv/bin/python tools/golden_aliases.py            # report and write the aliases
    .venv/bin/python tools/golden_aliases.py --dry-run  # report only
"""
from __future__ import annotations

import argparse
import hashlib
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))

from microrheology.simulator import golden  # noqa: E402
from microrheology.simulator.stored import to_stored  # noqa: E402

#: what runs in the old worktree: today's golden.py loaded by path (it imports only numpy), the old
#: engine's Run driven as ``run.run_to_end`` drives it, on today's golden runs under their stored
#: names (argv[2], ``simulator.stored.to_stored``: the fields' names of the engines before the rename)
RUNNER = r'''
import importlib.util, io, json, sys
import numpy as np
spec = importlib.util.spec_from_file_location("golden_today", sys.argv[1])
golden = importlib.util.module_from_spec(spec); spec.loader.exec_module(golden)
from microrheology.simulator.parameters import SimulationParameters
from microrheology.simulator import run as R

def run_to_end(p, resume_after):
    p.validate()
    td = R.resolve_driving_temperature(p)
    run = R.Run(p, td)
    while run.stage < 3:
        if resume_after is not None and run.chunks_done() == resume_after:
            buf = io.BytesIO(); np.savez(buf, **run.state_arrays()); buf.seek(0)
            run = R.Run(p, td)
            with np.load(buf) as d:  # an NpzFile, as simulate() hands it to Run.load in every version
                run.load(d)
            resume_after = None
        run.step()
    return run.results()

out = {}
for name, (kw, resume) in json.loads(sys.argv[2]).items():
    try:
        out[name] = golden.digest(*run_to_end(SimulationParameters(**kw), resume))
    except Exception as exc:  # an engine that cannot run it (a parameter it did not have)
        out[name] = f"error: {type(exc).__name__}: {exc}"
print(json.dumps(out))
'''


def git(*args: str) -> str:
    return subprocess.run(["git", *args], cwd=ROOT, check=True, capture_output=True, text=True).stdout


def source_fingerprint(commit: str) -> str | None:
    """The pre-golden engine fingerprint of the sources at ``commit`` (None without simulator/)."""
    names = [n for n in git("ls-tree", "--name-only", commit, "src/microrheology/simulator/").split()
             if n.endswith(".py")]
    if not names:
        return None
    h = hashlib.sha256()
    for n in sorted(names) + ["src/microrheology/system.py"]:
        h.update(n[len("src/microrheology/"):].encode())
        h.update(subprocess.run(["git", "show", f"{commit}:{n}"], cwd=ROOT, check=True,
                                capture_output=True).stdout)
    return h.hexdigest()[:16]


def recorded_fingerprints() -> set[str]:
    found = set()
    for f in (ROOT / "data" / "campaign" / "runs").glob("*.json"):
        if f.name.endswith(".sim.json"):
            continue
        r = json.loads(f.read_text())
        for fp in (r.get("engine_fingerprint"), (r.get("replaces") or {}).get("engine_fingerprint")):
            if fp:
                found.add(fp)
    return found


def digests_at(commit: str) -> dict[str, str]:
    with tempfile.TemporaryDirectory(prefix="golden_alias_") as tmp:
        wt = Path(tmp) / "wt"
        git("worktree", "add", "--detach", str(wt), commit)
        try:
            env = dict(os.environ, PYTHONPATH=str(wt / "src"), MICRORHEOLOGY_NUMBA_CACHE=str(Path(tmp) / "numba"))
            runs = {name: [to_stored(kw), resume] for name, (kw, resume) in golden.GOLDEN_RUNS.items()}
            res = subprocess.run([sys.executable, "-c", RUNNER, str(Path(golden.__file__)), json.dumps(runs)],
                                 cwd=wt, env=env, capture_output=True, text=True)
            if res.returncode != 0:
                raise RuntimeError(f"golden runs at {commit[:10]} failed:\n{res.stderr[-2000:]}")
            return json.loads(res.stdout.strip().splitlines()[-1])
        finally:
            git("worktree", "remove", "--force", str(wt))


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--dry-run", action="store_true", help="report, do not write golden.json")
    args = ap.parse_args()
    data = golden.committed()
    today = {k: v["sha256"] for k, v in data["runs"].items()}
    wanted = recorded_fingerprints() - set(data.get("aliases", {})) - {golden.fingerprint_of(today)}
    commits = git("log", "--format=%H", "--", "src/microrheology/simulator", "src/microrheology/system.py").split()
    where: dict[str, str] = {}
    for c in commits:  # newest first: the latest commit with those sources
        fp = source_fingerprint(c)
        if fp in wanted and fp not in where:
            where[fp] = c
        if set(where) == wanted:
            break
    aliases = dict(data.get("aliases", {}))
    for fp in sorted(wanted):
        if fp not in where:
            print(f"{fp}: no commit of this repository has these sources (a dirty tree): not aliased")
            continue
        d = digests_at(where[fp])
        same = {k for k in today if d.get(k) == today[k]}
        verdict = "equal: aliased" if same == set(today) else f"differs in {sorted(set(today) - same)}: not aliased"
        print(f"{fp} (commit {where[fp][:10]}): golden runs {verdict}", flush=True)
        if same == set(today):
            aliases[fp] = {"commit": where[fp], "runs": {k: d[k] for k in sorted(today)}}
    if not args.dry_run:
        data["aliases"] = dict(sorted(aliases.items()))
        golden.GOLDEN_FILE.write_text(json.dumps(data, indent=2) + "\n")
        print(f"wrote {golden.GOLDEN_FILE} ({len(aliases)} aliases)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
