"""Local pool workers die with the campaign process; one progress line per finished run."""
import os
import signal
import subprocess
import sys
import textwrap
import time

import psutil
import pytest

from microrheology.campaign import executors, sweep, tasks as campaign

POOL = textwrap.dedent("""
    import os, sys, time
    from microrheology.campaign.executors import executor_for

    def work(seconds):
        time.sleep(seconds)
        return os.getpid()

    pool = executor_for(max_workers=2)
    futures = [pool.submit(work, 120) for _ in range(4)]
    time.sleep(1.0)
    print(" ".join(str(p) for p in pool._processes), flush=True)
    futures[0].result()
""")


def _alive(pid):
    try:
        return psutil.Process(pid).status() != psutil.STATUS_ZOMBIE
    except psutil.NoSuchProcess:
        return False


def test_pool_workers_die_when_the_campaign_is_killed():
    """kill -9 of the campaign used to leave its workers running their tasks to the end."""
    parent = subprocess.Popen([sys.executable, "-c", POOL], stdout=subprocess.PIPE, text=True)
    try:
        workers = [int(p) for p in parent.stdout.readline().split()]
        assert len(workers) == 2 and all(_alive(p) for p in workers)
        os.kill(parent.pid, signal.SIGKILL)
        parent.wait(10)
        deadline = time.monotonic() + 5.0
        while any(_alive(p) for p in workers) and time.monotonic() < deadline:
            time.sleep(0.1)
        left = [p for p in workers if _alive(p)]
    finally:
        parent.kill()
    for p in left:  # clean up before failing
        os.kill(p, signal.SIGKILL)
    assert left == [], f"workers {left} outlived the campaign by 5 s"


def test_run_line_names_the_state_point_progress_and_eta():
    task = campaign.Task("simulate", dict(packing_fraction=0.8, restitution=0.9, bare_friction=1.0,
                                          pulling_force=50.0, particles=1000), 3)
    line = sweep.run_line("friction", task, {"wall_seconds": 812.4}, 2, 10, 1000.0)
    assert line == "friction: phi 0.8 eps 0.9 zeta0 1 F 50 N 1000 seed 3: 812 s, 2/10 runs done, ETA 1.1 h"
    assert "FAILED" in sweep.run_line("friction", task, {"failed": True}, 10, 10, 5.0)


def test_an_empty_or_unreachable_scheduler_is_an_error_within_seconds():
    with pytest.raises(ValueError, match="scheduler"):
        executors.executor_for("")
    t0 = time.perf_counter()
    with pytest.raises(ValueError, match=r"cannot connect to tcp://127\.0\.0\.1:1"):
        executors.executor_for("tcp://127.0.0.1:1")
    assert time.perf_counter() - t0 < 5


def test_sweep_prints_one_line_per_finished_run(tmp_path, monkeypatch, capsys):
    """The campaign used to print one line per sweep, at its end (silent for hours in a log)."""
    import concurrent.futures as cf

    monkeypatch.setitem(campaign.RUNNERS, "fake", (f"{__name__}:fake_runner", f"{__name__}:FAKE_VERSION"))
    tasks = [campaign.Task("fake", {"pulling_force": float(f), "particles": 30}, 1) for f in (1, 2, 3)]
    with cf.ThreadPoolExecutor(1) as pool:
        sweep.run_sweep(tasks, tmp_path, executor=pool, description="friction", log_runs=True)
    lines = [s for s in capsys.readouterr().out.splitlines() if s.startswith("friction: ")]
    assert len(lines) == 3 and lines[-1].endswith("3/3 runs done, ETA 0 s")
    assert "F 1 N 30 seed 1" in lines[0]


FAKE_VERSION = "1"


def fake_runner(parameters, seed, out_stem):
    return {"files": []}
