#!/usr/bin/env python3
"""The adversarial recount of issue 31: one case per kind of bad input and fault, run on a fresh clone.

    .venv/bin/python tools/adversarial_recount.py [--branch BRANCH] [--repo PATH] [--only FAMILY] [--jobs N]

clones ``--repo`` (default: this repository) at ``--branch`` (default: its checked-out branch) into a
temporary folder, runs every case there through ``python -m microrheology`` (this interpreter,
with the clone's src/ first on PYTHONPATH, a HOME of its own and the numba cache of
$MICRORHEOLOGY_NUMBA_CACHE, else one in the temporary folder), and classifies each as

* clean: exit code one the case allows; no traceback (nor "Exception ignored"); an error is one
  line (argparse's own usage + error lines count as one) that names the thing (``says``); a case
  that must succeed says what it must (``says``); and no committed file of the clone changed
  (``git status``), other than the ones the case itself tampered with;
* or not, with the reason.

Families: bad flags and values, conflicting flags, corrupted checkpoints, corrupted records,
SHA256SUMS and calibrations, hostile HOME/XDG/cache folders, SIGINT/SIGTERM, a second writer,
tampering with git HEAD's authority, estimate sanity. Each case is small (30 disks, a few time
units); the campaign is run only as ``--status``, ``--tables-only``, ``--prune --dry-run`` and
``--verify --dry-run``/``--sample`` refusals, in the clone. Prints the table and the count; exit 0
if every case is clean, else 1. Not part of ``make test`` (minutes).
"""
from __future__ import annotations

import argparse
import concurrent.futures as cf
import dataclasses
import glob
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Callable

REPO = Path(__file__).resolve().parents[1]

#: a tiny run (30 disks, 2.5 time units): its flags; each case changes one thing
TINY = {"--packing-fraction": "0.3", "--restitution": "0.9", "--bare-friction": "1", "--driving-temperature": "1",
        "--force": "5", "--particles": "30", "--duration": "2", "--equilibration": "0.5", "--seed": "1"}
#: a run long enough to be interrupted in its measurement stage (~10-30 s)
LONG = {"--packing-fraction": "0.6", "--restitution": "0.8", "--bare-friction": "1", "--driving-temperature": "1.3",
        "--force": "2", "--particles": "600", "--duration": "60", "--equilibration": "2", "--seed": "5"}
MCT = ["mct-friction", "--sigma", "-0.3", "--v-a", "5", "--closure", "linear", "--forces", "1,2"]
#: seconds a case may take before it counts as a hang
CASE_TIMEOUT = 300


def sim(flags: dict | None = None, *extra: str, base: dict = TINY) -> list[str]:
    """``simulate`` with ``base``'s flags, ``flags`` replacing (None: dropping) some, then ``extra``."""
    merged = dict(base)
    for k, v in (flags or {}).items():
        if v is None:
            merged.pop(k, None)
        else:
            merged[k] = v
    return ["simulate", *[t for k, v in merged.items() for t in (k, v)], *extra]


@dataclasses.dataclass
class Case:
    family: str
    kind: str
    argv: list[str] | None = None
    #: exit codes that are correct handling
    codes: tuple[int, ...] = (2,)
    #: what the error line (or, for exit 0, the output) must contain: the thing named
    says: str | tuple[str, ...] | None = None
    env: dict = dataclasses.field(default_factory=dict)
    #: prepares files before the run: called with the case's Context
    prepare: Callable | None = None
    #: runs the case itself (signals, two writers): returns (code, stdout, stderr)
    runner: Callable | None = None
    #: clone paths the case tampers with itself (left out of the committed-file check); restored after
    tampers: tuple[str, ...] = ()
    #: lines allowed on stderr for an exit other than 0 (besides argparse's usage)
    lines: int = 1
    #: it changes the clone or needs the machine to itself: never run beside another case
    alone: bool = False
    #: undoes what ``prepare`` did outside the tampered paths (called with the Context)
    cleanup: Callable | None = None
    #: what the output of an exit 0 must contain (a case that only succeeds: ``says``)
    output: str | None = None
    #: it tests file permissions, which root does not obey: not run (and not counted) as root
    needs_non_root: bool = False

    def __post_init__(self):
        if self.codes == (0,) and self.output is None:
            self.output, self.says = self.says, None


@dataclasses.dataclass
class Context:
    clone: Path
    tmp: Path
    env: dict
    #: the clone's .git/HEAD as cloned
    head: str = ""

    def run(self, argv: list[str], env: dict | None = None, timeout: float = CASE_TIMEOUT, cwd: Path | None = None):
        e = dict(self.env, **(env or {}))
        e = {k: v for k, v in e.items() if v is not None}
        r = subprocess.run([sys.executable, "-m", "microrheology", *argv], cwd=cwd or self.tmp, env=e,
                           capture_output=True, text=True, timeout=timeout)
        return r.returncode, r.stdout, r.stderr

    def popen(self, argv: list[str], env: dict | None = None):
        e = dict(self.env, **(env or {}))
        return subprocess.Popen([sys.executable, "-m", "microrheology", *argv], cwd=self.tmp, env=e,
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


# ---------------------------------------------------------------- checkpoints
def _checkpoint_arrays(ctx: Context, flags: dict | None = None) -> dict:
    """A real checkpoint of TINY (``flags`` changed), taken in its measurement stage by the clone's
    own code in a process of its own, as arrays."""
    import numpy as np

    out = ctx.tmp / "ck-src"
    code = (
        "import sys; sys.path.insert(0, sys.argv[1])\n"
        "from microrheology.simulator import SimulationParameters\n"
        "from microrheology.simulator.run import Run\n"
        "from microrheology.simulator.outputs import checkpoint_key, write_checkpoint\n"
        "from pathlib import Path\n"
        "p = SimulationParameters(**eval(sys.argv[2]))\n"
        "run = Run(p, p.driving_temperature)\n"
        "for _ in range(3):\n    run.step()\n"
        "write_checkpoint(Path(sys.argv[3]), checkpoint_key(p, p.driving_temperature), run)\n")
    params = dict(packing_fraction=0.3, restitution=0.9, bare_friction=1.0, driving_temperature=1.0,
                  force=5.0, particles=30, duration=2.0, equilibration=0.5, seed=1, **(flags or {}))
    subprocess.run([sys.executable, "-c", code, str(ctx.clone / "src"), repr(params), str(out)], check=True,
                   env=ctx.env, cwd=ctx.tmp, capture_output=True, timeout=CASE_TIMEOUT)
    with np.load(out) as d:
        return {k: np.array(d[k]) for k in d.files}


def corrupt_checkpoint(change: Callable[[dict], None]) -> Callable:
    def prepare(ctx: Context) -> None:
        import numpy as np

        arrays = _checkpoint_arrays(ctx)
        change(arrays)
        np.savez(ctx.tmp / "run.checkpoint.npz", **arrays)
    return prepare


def raw_checkpoint(data: bytes | None) -> Callable:
    def prepare(ctx: Context) -> None:
        ck = ctx.tmp / "run.checkpoint.npz"
        if data is None:
            ck.mkdir()
        else:
            ck.write_bytes(data)
    return prepare


def truncated_checkpoint(ctx: Context) -> None:
    import numpy as np

    np.savez(ctx.tmp / "full.npz", **_checkpoint_arrays(ctx))
    data = (ctx.tmp / "full.npz").read_bytes()
    (ctx.tmp / "run.checkpoint.npz").write_bytes(data[: len(data) // 2])


def checkpoint_cases() -> list[Case]:
    import numpy as np

    def setitem(name, value):
        return lambda a: a.__setitem__(name, value)

    def nan_position(a):
        a["st_P"][0, 0] = np.nan

    changes = {
        "wrong dtype": (lambda a: a.update(st_P=a["st_P"].astype(np.float32)), "st_P"),
        "wrong shape": (lambda a: a.update(st_P=a["st_P"][:-1]), "st_P"),
        "NaN position": (nan_position, "not finite"),
        "missing state array": (lambda a: a.pop("st_rng"), "st_rng"),
        "missing key": (lambda a: a.pop("key"), "unreadable"),
        "stage out of range": (setitem("run_stage", np.array(7)), "stage 7"),
        "stage a string": (setitem("run_stage", np.array("x")), "run_stage"),
        "chunk negative": (setitem("run_chunk", np.array(-3)), "chunk -3"),
        "other radii": (lambda a: a["st_P"].__setitem__((slice(None), 6), 1.0), "radii"),
        "measured array wrong shape": (lambda a: a.update(obs_vsums=a["obs_vsums"][:3]), "obs_vsums"),
        "measured array wrong dtype": (lambda a: a.update(obs_cre=a["obs_cre"].astype(np.float32)), "obs_cre"),
        "measured array text": (setitem("obs_nsamples", np.array("x")), "obs_nsamples"),
        "measured array missing": (lambda a: a.pop("obs_hist"), "obs_hist"),
        "measured array extra": (setitem("obs_map_box", np.zeros((4, 4, 3))), "obs_map_box"),
        "measured rows wrong width": (setitem("obs_psi6", np.zeros((2, 3))), "obs_psi6"),
        "object array": (setitem("st_par", np.array([{}], dtype=object)), ("unreadable", "st_par")),
    }
    cases = [Case("corrupted checkpoint", kind, sim({}, "--out", "run"), (2,), says, prepare=corrupt_checkpoint(f))
             for kind, (f, says) in changes.items()]
    cases += [
        Case("corrupted checkpoint", "truncated file", sim({}, "--out", "run"), (2,), "unreadable",
             prepare=truncated_checkpoint),
        Case("corrupted checkpoint", "empty file", sim({}, "--out", "run"), (2,), "unreadable",
             prepare=raw_checkpoint(b"")),
        Case("corrupted checkpoint", "text, not a zip", sim({}, "--out", "run"), (2,), "unreadable",
             prepare=raw_checkpoint(b"not a checkpoint\n")),
        Case("corrupted checkpoint", "a directory in its place", sim({}, "--out", "run"), (2,), "checkpoint",
             prepare=raw_checkpoint(None)),
        Case("corrupted checkpoint", "of other parameters (started afresh)", sim({"--seed": "2"}, "--out", "run"),
             (0,), "starting afresh", prepare=corrupt_checkpoint(lambda a: None)),
        Case("corrupted checkpoint", "--restart discards a bad one", sim({}, "--out", "run", "--restart"), (0,),
             "friction", prepare=raw_checkpoint(b"garbage")),
    ]
    return cases


# ---------------------------------------------------------------- bad flags and values
BAD_VALUES = ("nan", "inf", "-1", "1e308", "abc", "")
SIM_VALUE_FLAGS = ("--packing-fraction", "--restitution", "--bare-friction", "--driving-temperature",
                   "--force", "--particles", "--small-fraction", "--duration", "--equilibration", "--seed",
                   "--kick-interval", "--pull-slope")


def value_cases() -> list[Case]:
    cases = []
    for flag in SIM_VALUE_FLAGS:
        name = flag[2:].replace("-", "_")
        for value in BAD_VALUES:
            # a value the run can honour (a pull along -x, a slope of -1) is run: exit 0
            cases.append(Case("bad value", f"simulate {flag} {value!r}", sim({flag: value}), (0, 2),
                              (name, flag, flag[2:], "driving_temperature" if flag == "--bare-friction" else name)))
    for value in BAD_VALUES:  # 1e308 s between checkpoints is a valid (never) period
        cases.append(Case("bad value", f"simulate --checkpoint-seconds {value!r}",
                          sim({}, "--out", "run", "--checkpoint-seconds", value), (0, 2) if value == "1e308" else (2,),
                          ("checkpoint_seconds", "--checkpoint-seconds")))
    cases += [Case("bad value", f"simulate --measure {v!r}", sim({}, "--measure", v), (2,), "--measure")
              for v in ("bogus", "")]
    cases += [
        Case("bad value", "simulate --out ''", sim({}, "--out", ""), (2,), "out"),
        Case("bad value", "simulate --out over-long name", sim({}, "--out", "a" * 300), (2,), "out"),
        Case("bad value", "simulate --out in a missing folder", sim({}, "--out", "nowhere/run"), (2,), "out"),
        Case("bad value", "simulate --out a directory", sim({}, "--out", "."), (2,), "out"),
        Case("bad value", "simulate --out /dev/null", sim({}, "--out", "/dev/null"), (2,), "out"),
        Case("bad value", "simulate --out in /proc", sim({}, "--out", "/proc/run"), (2,), "out"),
        Case("bad value", "simulate --particles 1e12 (as an int)", sim({"--particles": "1000000000000"}), (2,),
             "particles"),
        Case("bad value", "simulate --restitution 0", sim({"--restitution": "0"}), (2,), "restitution"),
        Case("bad value", "simulate --restitution 1e-300", sim({"--restitution": "1e-300"}), (2,), "restitution"),
        Case("bad value", "simulate --bare-friction 1e-300 with 'auto'",
             sim({"--bare-friction": "1e-300", "--driving-temperature": "auto"}), (2,), "bare_friction"),
        Case("bad value", "simulate --seed 2**64", sim({"--seed": str(2**64)}), (2,), "seed"),
        Case("bad value", "simulate --driving-temperature 'warm'", sim({"--driving-temperature": "warm"}), (2,),
             "driving"),
    ]
    for flag in ("--sigma", "--v-a"):
        for value in BAD_VALUES:
            argv = list(MCT)
            argv[argv.index(flag) + 1] = value
            cases.append(Case("bad value", f"mct-friction {flag} {value!r}", argv, (0, 2),
                              (flag, flag[2:].replace("-", "_"), "sigma", "v_A")))
    for value in ("", "1:2", "0:1:5", "1:2:0", "2:1:5", "a,b", "nan", "1e300", "-1", "1:1e8:1000000", ",,"):
        argv = list(MCT)
        argv[argv.index("--forces") + 1] = value
        cases.append(Case("bad value", f"mct-friction --forces {value!r}", argv, (0, 2), ("--forces", "force")))
    cases += [
        Case("bad value", "mct-friction --closure bogus", [*MCT[:5], "--closure", "bogus", *MCT[7:]], (2,),
             "--closure"),
        Case("bad value", "mct-friction --formulation bogus", [*MCT, "--formulation", "bogus"], (2,), "--formulation"),
        Case("bad value", "mct-friction --csv ''", [*MCT, "--csv", ""], (2,), "--csv"),
        Case("bad value", "mct-friction --csv a directory", [*MCT, "--csv", "."], (2,), "--csv"),
        Case("bad value", "mct-friction --csv in a missing folder", [*MCT, "--csv", "no/where.csv"], (2,), "--csv"),
        Case("bad value", "mct-friction --plot x.bogus", [*MCT, "--plot", "x.bogus"], (2,), "--plot"),
        Case("bad value", "mct-friction --plot ''", [*MCT, "--plot", ""], (2,), "--plot"),
        Case("bad value", "campaign --workers 0", ["campaign", "--status", "--workers", "0"], (0, 2), "workers"),
        Case("bad value", "campaign --workers -1", ["campaign", "--status", "--workers", "-1"], (0, 2), "workers"),
        Case("bad value", "campaign --sample 0", ["campaign", "--verify", "--dry-run", "--sample", "0"], (2,),
             "sample"),
        Case("bad value", "campaign --max-seconds nan", ["campaign", "--verify", "--dry-run", "--max-seconds", "nan"],
             (2,), "max-seconds"),
        Case("bad value", "campaign --sweep bogus", ["campaign", "--status", "--sweep", "bogus"], (2,), "--sweep"),
        Case("bad value", "campaign --scheduler bogus", ["campaign", "--scheduler", "bogus:1"], (1, 2),
             ("scheduler", "bogus")),
        Case("bad value", "unknown subcommand", ["bogus"], (2,), "bogus"),
        Case("bad value", "no subcommand", [], (2,), None, lines=100),
    ]
    return cases


def conflict_cases() -> list[Case]:
    return [
        Case("conflicting flags", "--no-intruder --force 5", sim({}, "--no-intruder"), (2,), "force"),
        Case("conflicting flags", "--no-intruder --pull-slope 0.5",
             sim({"--force": "0"}, "--no-intruder", "--pull-slope", "0.5"), (2,), "pull_slope"),
        Case("conflicting flags", "--bare-friction 0 --driving-temperature 2",
             sim({"--bare-friction": "0", "--driving-temperature": "2"}), (2,), "driving_temperature"),
        Case("conflicting flags", "--duration twice", sim({}, "--duration", "5"), (2,), "--duration"),
        Case("conflicting flags", "--seed twice (=)", sim({}, "--seed=2"), (2,), "--seed"),
        Case("conflicting flags", "--json twice", sim({}, "--json", "--json"), (2,), "--json"),
        Case("conflicting flags", "mct --sigma twice", [*MCT, "--sigma", "0"], (2,), "--sigma"),
        Case("conflicting flags", "campaign --status twice", ["campaign", "--status", "--status"], (2,), "--status"),
        Case("conflicting flags", "--overwrite without --out", sim({}, "--overwrite"), (2,), "--overwrite"),
        Case("conflicting flags", "the old --pulling-force", sim({"--force": None}, "--pulling-force", "5"), (2,),
             "--force"),
        Case("conflicting flags", "the old --force (overwrite) alone", sim({}, "--out", "old", "--force"), (2,),
             "--overwrite"),
        Case("conflicting flags", "--restart without --out", sim({}, "--restart"), (2,), "--restart"),
        Case("conflicting flags", "--checkpoint-seconds without --out", sim({}, "--checkpoint-seconds", "5"), (2,),
             "--checkpoint-seconds"),
        Case("conflicting flags", "an abbreviated flag --dur", sim({"--duration": None}, "--dur", "2"), (2,), "--dur"),
        Case("conflicting flags", "an unknown flag", sim({}, "--bogus", "1"), (2,), "--bogus"),
        Case("conflicting flags", "a missing required flag", sim({"--particles": None}), (0, 2), "particles"),
        Case("conflicting flags", "mct --csv and --plot one file", [*MCT, "--csv", "x.pdf", "--plot", "x.pdf"], (2,),
             "--csv"),
        Case("conflicting flags", "campaign --dry-run alone", ["campaign", "--dry-run"], (2,), "--dry-run"),
        Case("conflicting flags", "campaign --sample without --verify", ["campaign", "--sample", "1"], (2,),
             "--sample"),
        Case("conflicting flags", "campaign --replace without --verify", ["campaign", "--replace"], (2,), "--replace"),
        Case("conflicting flags", "campaign --status --tables-only", ["campaign", "--status", "--tables-only"], (2,),
             ("--status", "--tables-only")),
        Case("conflicting flags", "campaign --prune --verify", ["campaign", "--prune", "--verify"], (2,),
             ("--prune", "--verify")),
        Case("conflicting flags", "campaign --dirty without --verify", ["campaign", "--dirty"], (2,), "--dirty"),
    ]


# ---------------------------------------------------------------- records, SHA256SUMS, calibrations (clone)
def _first_record(ctx: Context) -> str:
    return sorted(p.name for p in (ctx.clone / "data/campaign/runs").glob("*.json")
                  if not p.name.endswith(".sim.json"))[0]


def write_record(text: str | bytes) -> Callable:
    def prepare(ctx: Context) -> None:
        path = ctx.clone / "data/campaign/runs" / _first_record(ctx)
        path.write_bytes(text if isinstance(text, bytes) else text.encode())
    return prepare


def record_cases() -> list[Case]:
    runs = "data/campaign/runs"
    record_texts = {"a list": "[1, 2]", "null": "null", "nested too deeply": "[" * 100000 + "]" * 100000,
                    "truncated JSON": '{"key": "abc", ', "binary garbage": b"\x00\xff\xfe" * 100, "empty": "",
                    "an object without its fields": "{}"}
    cases = []
    for command in ("--status", "--tables-only"):
        for kind, text in record_texts.items():
            cases.append(Case("corrupted record", f"cache record {kind} ({command})", ["campaign", command],
                              (0, 1, 2), ("runs/", ".json", "record", "damaged"), prepare=write_record(text),
                              tampers=(runs,), lines=200 if command == "--status" else 1, alone=True))

    def runs_a_file(ctx):
        d = ctx.clone / runs
        d.rename(ctx.tmp / "runs-away")
        d.write_text("not a folder\n")

    def restore_runs(ctx):
        d = ctx.clone / runs
        if d.is_file():
            d.unlink()
        if (ctx.tmp / "runs-away").exists():
            (ctx.tmp / "runs-away").rename(d)

    def sums(text):
        return lambda ctx: (ctx.clone / "data/SHA256SUMS").write_text(text)

    def sums_dir(ctx):
        (ctx.clone / "data/SHA256SUMS").unlink()
        (ctx.clone / "data/SHA256SUMS").mkdir()

    def sums_bad_hash(ctx):
        f = ctx.clone / "data/SHA256SUMS"
        lines = f.read_text().splitlines()
        lines[0] = "0" * 64 + lines[0][64:]
        f.write_text("\n".join(lines) + "\n")

    def calibration(text):
        def prepare(ctx):
            f = sorted((ctx.clone / "data/calibration").glob("*.json"))[0]
            if text is None:
                f.unlink()
                f.mkdir()
            else:
                f.write_text(text)
        return prepare

    for command in ("--status", "--tables-only"):
        cases.append(Case("corrupted record", f"runs folder a file ({command})", ["campaign", command], (0, 1, 2),
                          ("runs", "folder"), prepare=runs_a_file, tampers=(runs,), alone=True, lines=3,
                          cleanup=restore_runs))
    cases += [
        Case("corrupted SHA256SUMS", "a directory (--tables-only)", ["campaign", "--tables-only"], (1, 2),
             "SHA256SUMS", prepare=sums_dir, tampers=("data/SHA256SUMS",), alone=True),
        Case("corrupted SHA256SUMS", "a malformed line (--tables-only)", ["campaign", "--tables-only"], (0, 1, 2),
             "SHA256SUMS", prepare=sums("this is not a checksum line\n"), alone=True),
        Case("corrupted SHA256SUMS", "a wrong hash (--tables-only)", ["campaign", "--tables-only"], (0, 1, 2),
             ("SHA256SUMS", "changed", "differs"), prepare=sums_bad_hash, alone=True),
        Case("corrupted SHA256SUMS", "binary (--status)", ["campaign", "--status"], (0, 1, 2), None,
             prepare=lambda ctx: (ctx.clone / "data/SHA256SUMS").write_bytes(b"\x00\xff" * 50),
             tampers=("data/SHA256SUMS",), alone=True, lines=200),
        Case("corrupted calibration", "committed calibration a list (--tables-only)", ["campaign", "--tables-only"],
             (1, 2), "calibration", prepare=calibration("[1]"), tampers=("data/calibration",), alone=True),
        Case("corrupted calibration", "committed calibration truncated (--tables-only)",
             ["campaign", "--tables-only"], (1, 2), "calibration", prepare=calibration('{"key": '),
             tampers=("data/calibration",), alone=True),
        Case("corrupted calibration", "committed calibration a directory (--tables-only)",
             ["campaign", "--tables-only"], (1, 2), "calibration", prepare=calibration(None),
             tampers=("data/calibration",), alone=True),
    ]
    user_cal = "phi0.3_eps0.9_zeta1_xs0.5_dt0.02_tc1e-05.json"
    auto = sim({"--driving-temperature": "auto"})

    def user_calibration(text):
        def prepare(ctx):
            d = Path(ctx.env["HOME"]) / ".cache/microrheology/calibration"
            d.mkdir(parents=True, exist_ok=True)
            if text is None:
                (d / user_cal).mkdir()
            else:
                (d / user_cal).write_text(text)
        return prepare

    cases += [Case("corrupted calibration", f"user calibration {kind}", auto, (2,), ("calibration", user_cal),
                   prepare=user_calibration(text))
              for kind, text in {"a list": "[1]", "a string": '"warm"', "null": "null", "truncated": '{"a": ',
                                 "a directory": None, "an object with a forged hash":
                                 json.dumps({"driving_temperature": 1e300, "content_sha256": "0" * 64})}.items()]
    return cases


# ---------------------------------------------------------------- hostile environments
def hostile_cases() -> list[Case]:
    auto = sim({"--driving-temperature": "auto"})

    def home_read_only(ctx):
        home = ctx.tmp / "ro-home"
        home.mkdir()
        home.chmod(0o500)
        ctx.env["HOME"] = str(home)

    def a_file(variable, sub=""):
        def prepare(ctx):
            f = ctx.tmp / "a-file"
            f.write_text("x")
            ctx.env[variable] = str(f / sub) if sub else str(f)
        return prepare

    def cache_a_file(ctx):
        (Path(ctx.env["HOME"]) / ".cache").write_text("x")

    def read_only_out_folder(ctx):
        d = ctx.tmp / "ro"
        d.mkdir()
        d.chmod(0o500)

    return [
        Case("hostile environment", "HOME read-only, a calibration to measure", auto, (2,),
             ("calibration", "MICRORHEOLOGY_USER_CALIBRATION_DIR"), prepare=home_read_only, needs_non_root=True),
        Case("hostile environment", "~/.cache a file, a calibration to measure", auto, (2,),
             ("calibration", "XDG_CACHE_HOME", "MICRORHEOLOGY_USER_CALIBRATION_DIR"), prepare=cache_a_file),
        Case("hostile environment", "XDG_CACHE_HOME a file, a calibration to measure", auto, (2,),
             ("calibration",), prepare=a_file("XDG_CACHE_HOME")),
        Case("hostile environment", "MICRORHEOLOGY_USER_CALIBRATION_DIR a file", auto, (2,),
             "MICRORHEOLOGY_USER_CALIBRATION_DIR", prepare=a_file("MICRORHEOLOGY_USER_CALIBRATION_DIR")),
        Case("hostile environment", "MICRORHEOLOGY_USER_CALIBRATION_DIR below a file", auto, (2,),
             "MICRORHEOLOGY_USER_CALIBRATION_DIR", prepare=a_file("MICRORHEOLOGY_USER_CALIBRATION_DIR", "sub")),
        Case("hostile environment", "MICRORHEOLOGY_AUDIT_DIR a file, --verify --sample 1",
             ["campaign", "--verify", "--sample", "1"], (2,), "MICRORHEOLOGY_AUDIT_DIR",
             prepare=a_file("MICRORHEOLOGY_AUDIT_DIR"), alone=True),
        Case("hostile environment", "MICRORHEOLOGY_NUMBA_CACHE a file (an input error after it)",
             sim({"--particles": "abc"}), (2,), "particles", prepare=a_file("MICRORHEOLOGY_NUMBA_CACHE"), lines=2),
        Case("hostile environment", "NUMBA_CACHE_DIR a file (an input error after it)", sim({"--particles": "abc"}),
             (2,), "particles", env={"MICRORHEOLOGY_NUMBA_CACHE": None}, prepare=a_file("NUMBA_CACHE_DIR"), lines=2),
        Case("hostile environment", "MICRORHEOLOGY_CHECKPOINT_SECONDS text", sim({}, "--out", "run"), (2,),
             "checkpoint_seconds", env={"MICRORHEOLOGY_CHECKPOINT_SECONDS": "abc"}),
        Case("hostile environment", "MICRORHEOLOGY_CHECKPOINT_SECONDS -1", sim({}, "--out", "run"), (2,),
             "checkpoint_seconds", env={"MICRORHEOLOGY_CHECKPOINT_SECONDS": "-1"}),
        Case("hostile environment", "MICRORHEOLOGY_CHECKPOINT_SECONDS nan", sim({}, "--out", "run"), (2,),
             "checkpoint_seconds", env={"MICRORHEOLOGY_CHECKPOINT_SECONDS": "nan"}),
        Case("hostile environment", "MICRORHEOLOGY_PROGRESS garbage", sim({}), (0,), "friction",
             env={"MICRORHEOLOGY_PROGRESS": "garbage"}),
        Case("hostile environment", "HOME unset", sim({}), (0,), "friction", env={"HOME": None}),
        Case("hostile environment", "HOME nonexistent", sim({}), (0,), "friction", env={"HOME": "/nonexistent/home"}),
        Case("hostile environment", "TMPDIR nonexistent", sim({}, "--out", "run"), (0, 2), ("friction", "out"),
             env={"TMPDIR": "/nonexistent/tmp"}),
        Case("hostile environment", "--out in a read-only folder", sim({}, "--out", "ro/run"), (2,), "out",
             prepare=read_only_out_folder, needs_non_root=True),
        Case("hostile environment", "MICRORHEOLOGY_CALIBRATION_DIR a file (--status)", ["campaign", "--status"],
             (0, 1, 2), None, prepare=a_file("MICRORHEOLOGY_CALIBRATION_DIR"), lines=200),
        Case("hostile environment", "cwd deleted", sim({}), (0, 1, 2), None, runner=_run_in_deleted_cwd),
    ]


def _run_in_deleted_cwd(ctx: Context):
    d = ctx.tmp / "gone"
    d.mkdir()
    p = subprocess.Popen(["/bin/sh", "-c", f'cd "{d}" && rmdir "{d}" && exec "{sys.executable}" -m microrheology '
                         + " ".join(f"'{t}'" for t in sim({}))], env=ctx.env, stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    out, err = p.communicate(timeout=CASE_TIMEOUT)
    return p.returncode, out, err


# ---------------------------------------------------------------- signals and a second writer
def _signal_when(ctx: Context, argv, sig, ready: Callable[[], bool], env=None, times: int = 1):
    proc = ctx.popen(argv, env)
    t0 = time.time()
    while not ready() and proc.poll() is None and time.time() - t0 < CASE_TIMEOUT:
        time.sleep(0.02)
    if proc.poll() is not None:
        out, err = proc.communicate()
        return -999, out, err + "\n[it ended before the signal]"
    for _ in range(times):
        proc.send_signal(sig)
        time.sleep(0.05)
    try:
        out, err = proc.communicate(timeout=CASE_TIMEOUT)
    except subprocess.TimeoutExpired:
        proc.kill()
        out, err = proc.communicate()
        err += "\n[it went on after the signal]"
    return proc.returncode, out, err


def _stage(ck: Path) -> int:
    import numpy as np
    try:
        with np.load(ck) as d:
            return int(d["run_stage"])
    except Exception:  # not there yet, or being written
        return -1


def in_measurement(sig, times=1):
    def runner(ctx):
        ck = ctx.tmp / "cut.checkpoint.npz"
        return _signal_when(ctx, sim({}, "--out", "cut", base=LONG), sig, lambda: _stage(ck) >= 2,
                            {"MICRORHEOLOGY_CHECKPOINT_SECONDS": "0"}, times)
    return runner


def while_compiling(sig):
    def runner(ctx):
        cache = ctx.tmp / "fresh-numba"
        return _signal_when(ctx, sim({}, "--out", "cut", base=LONG), sig,
                            lambda: len(glob.glob(str(cache / "*" / "*" / "*.nbi"))) >= 6,
                            {"MICRORHEOLOGY_NUMBA_CACHE": str(cache)})
    return runner


def mct_signal(sig):
    def runner(ctx):
        proc = ctx.popen(["mct-friction", "--sigma", "-0.01", "--v-a", "200", "--closure", "quadratic", "--forces",
                          "1e-2:1e4:100000"])
        first = proc.stderr.readline()  # the cost line: under way
        time.sleep(1)
        proc.send_signal(sig)
        out, err = proc.communicate(timeout=CASE_TIMEOUT)
        return proc.returncode, out, first + err
    return runner


def second_writer(ctx: Context):
    ck = ctx.tmp / "w.checkpoint.npz"
    first = ctx.popen(sim({}, "--out", "w", base=LONG), {"MICRORHEOLOGY_CHECKPOINT_SECONDS": "0"})
    t0 = time.time()
    while _stage(ck) < 0 and first.poll() is None and time.time() - t0 < CASE_TIMEOUT:
        time.sleep(0.05)
    code, out, err = ctx.run(sim({"--seed": "9"}, "--out", "w", base=LONG))
    first.send_signal(signal.SIGINT)
    first.communicate(timeout=CASE_TIMEOUT)
    return code, out, err


def stale_lock(ctx: Context):
    (ctx.tmp / ".run.lock").write_text("")  # left by a killed run: no process holds it
    return ctx.run(sim({}, "--out", "run"))


def leftover_temporaries(ctx: Context):
    tmp = ctx.tmp / ".run.checkpoint.npz.abcd1234.tmp"
    tmp.write_bytes(b"partial")
    code, out, err = ctx.run(sim({}, "--out", "run"))
    if tmp.exists():
        err += "\n[the temporary file of a killed run is still there]"
        code = -998
    return code, out, err


def signal_cases() -> list[Case]:
    return [
        Case("interrupt", "SIGINT while numba compiles", None, (130,), "interrupted", runner=while_compiling(
            signal.SIGINT), alone=True),
        Case("interrupt", "SIGTERM while numba compiles", None, (143,), "interrupted", runner=while_compiling(
            signal.SIGTERM), alone=True),
        Case("interrupt", "SIGINT in the measurement stage", None, (130,), "checkpoint", runner=in_measurement(
            signal.SIGINT), alone=True),
        Case("interrupt", "SIGTERM in the measurement stage", None, (143,), "checkpoint", runner=in_measurement(
            signal.SIGTERM), alone=True),
        Case("interrupt", "SIGINT twice in the measurement stage", None, (130,), "checkpoint",
             runner=in_measurement(signal.SIGINT, times=2), alone=True),
        Case("interrupt", "SIGINT in mct-friction", None, (130,), "interrupted", runner=mct_signal(signal.SIGINT),
             alone=True, lines=2),
        Case("interrupt", "SIGTERM in mct-friction", None, (143,), "interrupted", runner=mct_signal(signal.SIGTERM),
             alone=True, lines=2),
        Case("second writer", "two simulate with one --out", None, (2,), "another simulate", runner=second_writer,
             alone=True),
        Case("second writer", "a stale lock file", None, (0,), "friction", runner=stale_lock),
        Case("second writer", "a killed run's temporary file", None, (0,), "friction", runner=leftover_temporaries),
    ]


# ---------------------------------------------------------------- git HEAD's authority (clone)
def git_cases() -> list[Case]:
    def forge_new(update_sums: bool):
        def prepare(ctx):
            runs = ctx.clone / "data/campaign/runs"
            name = _first_record(ctx)
            rec = json.loads((runs / name).read_text())
            rec["summary"] = dict(rec.get("summary") or {}, friction=123.0)
            forged = runs / ("f" * 20 + ".json")
            forged.write_text(json.dumps(rec))
            if update_sums:
                import hashlib
                with open(ctx.clone / "data/SHA256SUMS", "a") as f:
                    f.write(f"{hashlib.sha256(forged.read_bytes()).hexdigest()}  campaign/runs/{forged.name}\n")
        return prepare

    def forge_changed(update_sums: bool):
        def prepare(ctx):
            import hashlib
            runs = ctx.clone / "data/campaign/runs"
            name = _first_record(ctx)
            rec = json.loads((runs / name).read_text())
            rec.setdefault("summary", {})["friction"] = 123.0
            (runs / name).write_text(json.dumps(rec))
            sums = ctx.clone / "data/SHA256SUMS"
            lines = sums.read_text().splitlines()
            if update_sums:
                digest = hashlib.sha256((runs / name).read_bytes()).hexdigest()
                lines = [f"{digest}  campaign/runs/{name}" if ln.endswith(f"campaign/runs/{name}") else ln
                         for ln in lines]
            else:
                lines = [ln for ln in lines if not ln.endswith(f"campaign/runs/{name}")]
            sums.write_text("\n".join(lines) + "\n")
        return prepare

    def delete_sums(ctx):
        (ctx.clone / "data/SHA256SUMS").unlink()

    def forge_calibration(ctx):
        f = sorted((ctx.clone / "data/calibration").glob("*.json"))[0]
        rec = json.loads(f.read_text())
        rec["driving_temperature"] = 2.5
        f.write_text(json.dumps(rec))
        sums = ctx.clone / "data/SHA256SUMS"
        sums.write_text("\n".join(ln for ln in sums.read_text().splitlines() if not ln.endswith(f.name)) + "\n")

    def no_git(ctx):
        (ctx.clone / ".git").rename(ctx.tmp / "git-away")

    def restore_git(ctx):
        if (ctx.tmp / "git-away").exists():
            (ctx.tmp / "git-away").rename(ctx.clone / ".git")

    def head_garbage(ctx):
        (ctx.clone / ".git/HEAD").write_text("garbage\n")

    def restore_head(ctx):
        (ctx.clone / ".git/HEAD").write_text(ctx.head)

    t = ("data/SHA256SUMS", "data/campaign/runs", "data/calibration")
    tables = ["campaign", "--tables-only"]
    cases = [
        # at a key no state point plans: not taken into the tables (they stay HEAD's), refused or ignored
        Case("git authority", "forged record at an unplanned key, its line added", tables, (0, 1, 2),
             ("new since git HEAD", "git"), prepare=forge_new(True), tampers=t[:2], alone=True),
        Case("git authority", "forged record at an unplanned key, no line", tables, (0, 1, 2),
             ("new since git HEAD", "git"), prepare=forge_new(False), tampers=t[:2], alone=True),
        Case("git authority", "forged record, its line updated", tables, (1, 2), ("git HEAD", "changed"),
             prepare=forge_changed(True), tampers=t, alone=True),
        Case("git authority", "forged record, its line deleted", tables, (1, 2), ("git HEAD", "changed"),
             prepare=forge_changed(False), tampers=t, alone=True),
        Case("git authority", "SHA256SUMS deleted", tables, (0, 1, 2), ("SHA256SUMS", "git"), prepare=delete_sums,
             tampers=t, alone=True),
        Case("git authority", "forged calibration, its line deleted", tables, (1, 2), ("git HEAD", "calibration"),
             prepare=forge_calibration, tampers=t, alone=True),
        Case("git authority", "no git (a tarball): the check is off, said", tables, (0,), "git check is off",
             prepare=no_git, alone=True, cleanup=restore_git),
        Case("git authority", "git HEAD garbage", ["campaign", "--status"], (0, 1, 2), None, prepare=head_garbage,
             alone=True, lines=200, cleanup=restore_head),
    ]
    return cases


# ---------------------------------------------------------------- estimate sanity
def estimate_case(ctx: Context):
    """The cost estimate of a small run against its measured CPU time (clean: within 0.25x-4x)."""
    code = (
        "import sys, time, json; sys.path.insert(0, sys.argv[1])\n"
        "from microrheology.simulator import SimulationParameters, simulate, cost\n"
        "p = SimulationParameters(packing_fraction=0.6, restitution=0.8, bare_friction=1.0, driving_temperature=1.3,"
        " force=2.0, particles=600, duration=20.0, equilibration=2.0, seed=5)\n"
        "simulate(p, show_progress=False)  # compiled\n"
        "t = time.process_time(); simulate(p, show_progress=False); t = time.process_time() - t\n"
        "print(json.dumps([cost.seconds(p)[0], t]))\n")
    r = subprocess.run([sys.executable, "-c", code, str(ctx.clone / "src")], env=ctx.env, cwd=ctx.tmp,
                       capture_output=True, text=True, timeout=CASE_TIMEOUT)
    if r.returncode:
        return r.returncode, r.stdout, r.stderr
    est, took = json.loads(r.stdout.strip().splitlines()[-1])
    ratio = est / max(took, 1e-9)
    ok = 0.25 <= ratio <= 4.0
    return (0 if ok else 1), f"estimate {est:.3g} s, took {took:.3g} s CPU: ratio {ratio:.2f}", ""


def status_no_nan(argv):
    def runner(ctx):
        code, out, err = ctx.run(argv)
        if "nan" in out.lower().split() or " nan" in out:
            return 1, out, err + "\n[nan in the status]"
        return code, out + "\nno nan", err
    return runner


def estimate_cases() -> list[Case]:
    return [
        Case("estimate sanity", "cost estimate of a 600-disk run within 0.25x-4x", None, (0,), "ratio",
             runner=estimate_case, alone=True),
        Case("estimate sanity", "campaign --quick --status: no nan", None, (0,), "no nan",
             runner=status_no_nan(["campaign", "--quick", "--status"]), alone=True),
        Case("estimate sanity", "campaign --status: no nan", None, (0,), "no nan",
             runner=status_no_nan(["campaign", "--status"]), alone=True),
        Case("estimate sanity", "campaign --prune --dry-run", ["campaign", "--prune", "--dry-run"], (0,), None,
             alone=True, lines=200),
        Case("estimate sanity", "campaign --tables-only on a clean clone", ["campaign", "--tables-only"], (0,), None,
             alone=True, lines=200),
        Case("estimate sanity", "campaign --verify --dry-run --sample 2", ["campaign", "--verify", "--dry-run",
                                                                           "--sample", "2"], (0,), None, alone=True,
             lines=200),
    ]


FAMILIES = {"values": value_cases, "conflicts": conflict_cases, "checkpoints": checkpoint_cases,
            "records": record_cases, "hostile": hostile_cases, "signals": signal_cases, "git": git_cases,
            "estimates": estimate_cases}


# ---------------------------------------------------------------- classification
def _tracked_changes(clone: Path) -> list[str]:
    r = subprocess.run(["git", "-C", str(clone), "status", "--porcelain", "--untracked-files=no"],
                       capture_output=True, text=True)
    return [ln[3:] for ln in r.stdout.splitlines()] if r.returncode == 0 else []


def _restore(clone: Path, paths: tuple[str, ...]) -> None:
    """``paths`` of the clone as at HEAD: what is not tracked removed first (a directory put where a
    file was), then the tracked files checked out."""
    for path in paths:
        subprocess.run(["git", "-C", str(clone), "clean", "-fdq", "--", path], capture_output=True)
        subprocess.run(["git", "-C", str(clone), "checkout", "-q", "HEAD", "--", path], capture_output=True)


def classify(case: Case, code: int, out: str, err: str, changed: list[str]) -> str | None:
    """None if clean, else why not."""
    text = out + err
    if "Traceback" in text or "Exception ignored" in text:
        return "traceback: " + next((ln for ln in reversed(err.strip().splitlines()) if ln.strip()), "")[:150]
    if code < 0:  # ended by signal N: the shell's status 128 + N, what a command's own exit 130/143 mimics
        code = 128 - code
    if code not in case.codes:
        return f"exit {code}, not {case.codes}: " + (err.strip().splitlines() or [""])[-1][:150]
    says = (case.says,) if isinstance(case.says, str) else case.says
    lines = [ln for ln in err.strip().splitlines() if ln.strip()]
    if code != 0:
        usage = next((i for i, ln in enumerate(lines) if ln.startswith("usage:")), None)
        if usage is not None:  # argparse: usage lines, then one error line (what came before stays)
            lines = lines[:usage] + lines[-1:]
        if len(lines) > case.lines:
            return f"{len(lines)} lines on stderr: " + " | ".join(lines[:3])[:200]
        if says and not any(s in (lines[-1] if lines else "") for s in says):
            return f"does not name {says}: " + (lines[-1] if lines else "(nothing said)")[:150]
    elif case.output and case.output not in text:
        return f"exit 0 without {case.output!r}: " + text.strip()[-150:]
    tampered = [c for c in changed if not any(c.startswith(t) for t in case.tampers)]
    if tampered:
        return "changed committed files: " + ", ".join(tampered[:3])
    return None


def run_case(case: Case, clone: Path, base_env: dict, root: Path, head: str) -> tuple[Case, str | None, float]:
    tmp = Path(tempfile.mkdtemp(dir=root, prefix="case."))
    home = tmp / "home"
    home.mkdir()
    env = dict(base_env, HOME=str(home))
    env.update({k: v for k, v in case.env.items()})
    ctx = Context(clone, tmp, {k: v for k, v in env.items() if v is not None}, head)
    t0 = time.time()
    try:
        if case.prepare:
            case.prepare(ctx)
        if case.runner:
            code, out, err = case.runner(ctx)
        else:
            code, out, err = ctx.run(case.argv)
        if case.cleanup:  # before the committed files are compared (it may put .git back)
            case.cleanup(ctx)
        verdict = classify(case, code, out, err, _tracked_changes(clone))
    except subprocess.TimeoutExpired:
        verdict = f"hang: no end within {CASE_TIMEOUT} s"
    except Exception as exc:  # a case that cannot be set up is not clean either
        verdict = f"case failed to run: {type(exc).__name__}: {exc}"[:200]
    finally:
        if case.cleanup:
            case.cleanup(ctx)  # again if the case failed before it (each cleanup may run twice)
        if case.tampers or _tracked_changes(clone):  # the next case starts from HEAD
            _restore(clone, ("data",))
        for p in tmp.rglob("*"):
            if p.is_dir():
                p.chmod(0o700)
        tmp.chmod(0o700)
        shutil.rmtree(tmp, ignore_errors=True)
    return case, verdict, time.time() - t0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repo", default=str(REPO))
    ap.add_argument("--branch", default=None)
    ap.add_argument("--only", action="append", choices=sorted(FAMILIES), help="run only these families")
    ap.add_argument("--jobs", type=int, default=2, help="cases run side by side (those not marked alone)")
    ap.add_argument("--keep", action="store_true", help="keep the temporary clone")
    ap.add_argument("--match", action="append", help="run only the kinds whose name contains this text")
    ap.add_argument("--no-warm", action="store_true", help="do not compile the kernels first (cases that need "
                    "them then compile them themselves)")
    args = ap.parse_args(argv)
    branch = args.branch or subprocess.run(["git", "-C", args.repo, "rev-parse", "--abbrev-ref", "HEAD"],
                                           capture_output=True, text=True, check=True).stdout.strip()
    root = Path(tempfile.mkdtemp(prefix="recount."))
    clone = root / "clone"
    t0 = time.time()
    subprocess.run(["git", "clone", "-q", "--branch", branch, args.repo, str(clone)], check=True)
    head = (clone / ".git/HEAD").read_text()
    commit = subprocess.run(["git", "-C", str(clone), "rev-parse", "--short", "HEAD"], capture_output=True,
                            text=True).stdout.strip()
    env = {k: v for k, v in os.environ.items() if not k.startswith(("MICRORHEOLOGY_", "XDG_"))}
    env.update(PYTHONPATH=str(clone / "src"), MICRORHEOLOGY_PROGRESS="0",
               MICRORHEOLOGY_NUMBA_CACHE=os.environ.get("MICRORHEOLOGY_NUMBA_CACHE", str(root / "numba")))
    cases = [c for name, make in FAMILIES.items() if not args.only or name in args.only for c in make()]
    if args.match:
        cases = [c for c in cases if any(m in c.kind for m in args.match)]
    if os.geteuid() == 0:
        skipped = [c for c in cases if c.needs_non_root]
        cases = [c for c in cases if not c.needs_non_root]
        print("as root, not run (permissions do not apply): " + "; ".join(c.kind for c in skipped))
    print(f"recount: {len(cases)} kinds on a fresh clone of {branch} ({commit}) in {clone}", flush=True)
    # warm the numba cache once, so that the cases time what they test, not the compilation
    if not args.no_warm:
        subprocess.run([sys.executable, "-m", "microrheology", *sim({})], cwd=root, env=env, capture_output=True,
                       timeout=3600)
    results = []
    together = [c for c in cases if not c.alone]
    with cf.ThreadPoolExecutor(max(1, args.jobs)) as pool:
        for case, verdict, took in pool.map(lambda c: run_case(c, clone, env, root, head), together):
            results.append((case, verdict, took))
            print(f"  {'clean' if verdict is None else 'NOT  '}  {case.family:22s} {case.kind}", flush=True)
    for case in (c for c in cases if c.alone):
        case, verdict, took = run_case(case, clone, env, root, head)
        results.append((case, verdict, took))
        print(f"  {'clean' if verdict is None else 'NOT  '}  {case.family:22s} {case.kind}", flush=True)
    print("\n| family | kind | verdict |\n|---|---|---|")
    for case, verdict, took in results:
        print(f"| {case.family} | {case.kind} | {'clean' if verdict is None else 'NOT clean: ' + verdict} |")
    clean = sum(v is None for _, v, _ in results)
    print(f"\nclean: {clean} of {len(results)} kinds ({100 * clean / len(results):.1f} %), "
          f"{time.time() - t0:.0f} s; not clean: {len(results) - clean}")
    if not args.keep:
        shutil.rmtree(root, ignore_errors=True)
    return 0 if clean == len(results) else 1


if __name__ == "__main__":
    sys.exit(main())
