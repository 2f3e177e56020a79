"""The ``simulate`` subcommand: JSON summary, output files with provenance, bad input, resume after kill."""
import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

ARGS = ["--packing-fraction", "0.5", "--restitution", "0.9", "--bare-friction", "1", "--driving-temperature", "1.2",
        "--force", "3", "--particles", "150", "--duration", "5", "--equilibration", "1", "--seed", "3"]

REQUIRED = ("particles", "simulated_time", "collisions", "kicks", "wall_seconds", "collisions_per_second",
            "temperature", "compressibility_factor", "collision_rate_per_particle", "intruder_velocity",
            "intruder_velocity_error", "friction", "friction_error", "tc_collisions", "max_overlap", "psi6")


def cli(*args, **kw):
    env = dict(os.environ, MICRORHEOLOGY_PROGRESS="0")
    return subprocess.run([sys.executable, "-m", "microrheology", "simulate", *args], capture_output=True, text=True,
                          env=env, timeout=300, **kw)


def test_json_summary_and_files(tmp_path):
    out = tmp_path / "run"
    r = cli(*ARGS, "--out", str(out), "--json")
    assert r.returncode == 0, r.stderr
    rec = json.loads(r.stdout.strip().splitlines()[-1])
    for k in REQUIRED:
        assert k in rec, k
    assert rec["particles"] == 150 and rec["simulated_time"] == 5.0
    assert rec["friction"] == pytest.approx(3.0 / rec["intruder_velocity"])
    meta = json.loads((tmp_path / "run.json").read_text())
    prov = meta["provenance"]
    assert prov["parameters"]["pulling_force"] == 3.0 and prov["seed"] == 3
    assert "commit" in prov["git"] and "wall_seconds" in prov and "max_overlap" in prov
    with np.load(tmp_path / "run.npz") as d:
        assert d["phi_s"].shape == (d["lag_times"].size, d["q_vectors"].shape[0])
    assert not (tmp_path / "run.checkpoint.npz").exists()


def test_no_intruder_gives_null_friction():
    host = ARGS[:ARGS.index("--force")] + ARGS[ARGS.index("--particles"):-6]  # no pull: no intruder
    r = cli(*host, "--no-intruder", "--duration", "2", "--equilibration", "0", "--json")
    assert r.returncode == 0, r.stderr
    rec = json.loads(r.stdout.strip().splitlines()[-1])
    assert rec["friction"] is None and rec["friction_error"] is None and rec["intruder_velocity"] is None


@pytest.mark.parametrize("flag,value,name", [
    ("--packing-fraction", "0", "packing"), ("--packing-fraction", "0.95", "packing"),
    ("--packing-fraction", "nan", "packing"), ("--restitution", "1.5", "restitution"),
    ("--restitution", "-0.2", "restitution"), ("--bare-friction", "-1", "bare"), ("--particles", "-3", "particles"),
    ("--driving-temperature", "nan", "driving"), ("--driving-temperature", "abc", "driving-temperature must be 'auto'"),
    ("--force", "nan", "force"),
])
def test_bad_input_one_line_exit_2(flag, value, name):
    args = list(ARGS)
    if flag in args:
        args[args.index(flag) + 1] = value
    else:
        args += [flag, value]
    r = cli(*args)
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and name in lines[0].replace("_", "-"), r.stderr


def test_resume_after_kill_is_bit_identical(tmp_path):
    """SIGKILL a run after it wrote a checkpoint; rerunning finishes it with identical output."""
    args = ["--packing-fraction", "0.6", "--restitution", "0.8", "--bare-friction", "1", "--driving-temperature", "1.3",
            "--force", "2", "--particles", "600", "--duration", "60", "--equilibration", "2", "--seed", "5"]
    ref = cli(*args, "--out", str(tmp_path / "ref"), "--json")
    assert ref.returncode == 0, ref.stderr
    env = dict(os.environ, MICRORHEOLOGY_PROGRESS="0", MICRORHEOLOGY_CHECKPOINT_SECONDS="0")
    out = tmp_path / "cut"
    proc = subprocess.Popen([sys.executable, "-m", "microrheology", "simulate", *args, "--out", str(out)], env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    ck = tmp_path / "cut.checkpoint.npz"
    t0 = time.time()
    while not ck.exists() and proc.poll() is None and time.time() - t0 < 120:
        time.sleep(0.05)
    time.sleep(0.3)
    killed = proc.poll() is None
    if killed:
        proc.send_signal(signal.SIGKILL)
    proc.wait()
    assert killed and ck.exists(), "the run finished before it could be killed: make it longer"
    assert not (tmp_path / "cut.npz").exists()
    res = cli(*args, "--out", str(out), "--json")
    assert res.returncode == 0, res.stderr
    with np.load(tmp_path / "ref.npz") as a, np.load(tmp_path / "cut.npz") as b:
        assert sorted(a.files) == sorted(b.files)
        for k in a.files:
            assert np.array_equal(a[k], b[k], equal_nan=True), k
    ra = json.loads((tmp_path / "ref.json").read_text())
    rb = json.loads((tmp_path / "cut.json").read_text())
    for k in ("collisions", "kicks", "temperature", "compressibility_factor", "intruder_velocity", "friction",
              "tc_collisions", "max_overlap", "psi6", "events_total"):
        assert ra[k] == rb[k], k
