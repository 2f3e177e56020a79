"""The cluster recipe of the README, run as printed on localhost (TLS scheduler and worker), and
the one-line errors for a scheduler address that is not one."""
import os
import shutil
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from microrheology import paths
from microrheology.campaign import executors, plan as campaign_plan, sweep, tasks as campaign
from microrheology.cli import main
from microrheology.paths import REPO_ROOT

distributed = pytest.importorskip("distributed")


def _server(answer: bytes | None):
    """A localhost listener that accepts and stays silent (``answer`` None) or answers garbage."""
    srv = socket.socket()
    srv.bind(("127.0.0.1", 0))
    srv.listen()
    held = []

    def serve():
        while True:
            try:
                conn, _ = srv.accept()
            except OSError:
                return
            held.append(conn)
            if answer is not None:
                conn.recv(100)
                conn.sendall(answer)

    threading.Thread(target=serve, daemon=True).start()
    return srv, f"tcp://127.0.0.1:{srv.getsockname()[1]}"


@pytest.mark.parametrize("answer, message", [
    (None, "did not answer the Dask handshake within"),   # a silent listener: 85 s
    (b"HTTP/1.1 400 Bad Request\r\nContent-Length: 0\r\n\r\n" * 50, "did not answer as a Dask scheduler"),
])  # an HTTP server: 698 s, or MemoryError "3.07 EiB"
def test_an_address_that_does_not_speak_dask_is_a_one_line_error_in_seconds(answer, message, monkeypatch):
    monkeypatch.setattr(executors.DaskExecutor, "HANDSHAKE_TIMEOUT", 2.0)
    srv, address = _server(answer)
    try:
        t0 = time.perf_counter()
        with pytest.raises(ValueError, match=message) as e:
            executors.executor_for(address)
        assert time.perf_counter() - t0 < 2.0 + 3.0
        assert "\n" not in str(e.value) and address in str(e.value)
    finally:
        srv.close()


def test_tls_without_certificates_and_tcp_under_required_encryption_are_one_line_errors():
    """A TypeError and a RuntimeError traceback before."""
    import dask

    with dask.config.set({"distributed.comm.tls.ca-file": None, "distributed.comm.tls.client.cert": None}):
        with pytest.raises(ValueError, match="tls:// needs the certificates in the Dask configuration"):
            executors.executor_for("tls://127.0.0.1:8786")
    with dask.config.set({"distributed.comm.require-encryption": True}):
        with pytest.raises(ValueError, match="requires encryption .*use a tls:// address"):
            executors.executor_for("tcp://127.0.0.1:8786")


def _certificates(folder: Path) -> dict:
    """The README's CA and certificate (2048-bit keys: faster), made with openssl."""
    if shutil.which("openssl") is None:
        pytest.skip("openssl not installed")
    steps = ["openssl req -x509 -newkey rsa:2048 -nodes -days 2 -subj /CN=dask-ca -keyout ca.key -out ca.pem",
             "openssl req -newkey rsa:2048 -nodes -subj /CN=dask -keyout dask.key -out dask.csr",
             "openssl x509 -req -in dask.csr -CA ca.pem -CAkey ca.key -CAcreateserial -days 2 -out dask.pem"]
    for step in steps:
        subprocess.run(step.split(), cwd=folder, check=True, capture_output=True)
    return {"ca.pem": folder / "ca.pem", "dask.pem": folder / "dask.pem", "dask.key": folder / "dask.key"}


def _readme_command(kind: str, tls: list[str], port: int) -> list[str]:
    """The README's ``dask scheduler`` / ``dask worker`` line, on localhost, one worker process."""
    text = (REPO_ROOT / "README.md").read_text()
    line = next(s for s in text.splitlines() if s.startswith(f".venv/bin/dask {kind} "))
    line = line.rstrip(" &").replace("PRIVATE", "127.0.0.1").replace("NODE", "127.0.0.1")
    line = line.replace("HEAD", "127.0.0.1").replace("8786", str(port)).replace("--nworkers 8", "--nworkers 1")
    words = line.split()
    assert words[-1] == "$TLS" and "--interface" not in words
    return [str(Path(sys.executable).parent / "dask"), *words[1:-1], *tls]


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _listening(pid: int) -> set[str]:
    import psutil

    procs = [psutil.Process(pid), *psutil.Process(pid).children(recursive=True)]
    return {c.laddr.ip for p in procs for c in p.net_connections("tcp") if c.status == psutil.CONN_LISTEN}


@pytest.mark.slow
def test_the_readme_cluster_recipe_runs_tiny_tasks_over_tls_bound_to_localhost(tmp_path, monkeypatch):
    """The README's scheduler command failed with the pinned distributed ("Can not specify both
    interface and host"), its worker served HTTP on 0.0.0.0. Tiny tasks through the task API, then
    ``campaign --quick`` (one sweep, its cache in tmp_path) through the command line."""
    import dask

    certs = _certificates(tmp_path)
    tls = ["--tls-ca-file", str(certs["ca.pem"]), "--tls-cert", str(certs["dask.pem"]),
           "--tls-key", str(certs["dask.key"])]
    port = _free_port()
    env = dict(os.environ, PYTHONPATH=str(REPO_ROOT / "src"))
    procs = [subprocess.Popen(_readme_command("scheduler", tls, port), env=env, stdout=subprocess.DEVNULL,
                              stderr=subprocess.DEVNULL)]
    try:
        time.sleep(3)
        procs.append(subprocess.Popen(_readme_command("worker", tls, port), env=env, stdout=subprocess.DEVNULL,
                                      stderr=subprocess.DEVNULL))
        client_tls = {"distributed.comm.require-encryption": True, "distributed.comm.tls.ca-file": str(certs["ca.pem"]),
                      "distributed.comm.tls.client.cert": str(certs["dask.pem"]),
                      "distributed.comm.tls.client.key": str(certs["dask.key"])}
        tasks = [campaign.Task("simulate", dict(packing_fraction=0.3, restitution=0.9, bare_friction=1.0,
                                                driving_temperature=1.0, pulling_force=f, particles=30,
                                                duration=2.0, equilibration=0.5), 1) for f in (3.0, 30.0)]
        with dask.config.set(client_tls):
            executor = executors.executor_for(f"tls://127.0.0.1:{port}")
            try:
                records = sweep.run_sweep(tasks, tmp_path / "runs", executor=executor)
            finally:
                executor.shutdown()
        assert [r["cached"] for r in records] == [False, False]
        monkeypatch.setattr(paths, "QUICK_CACHE", tmp_path / "quick" / "runs")
        with dask.config.set(client_tls):
            assert main(["campaign", "--quick", "--sweep", "density", "--scheduler", f"tls://127.0.0.1:{port}"]) == 0
        made = list((tmp_path / "quick" / "runs").glob("*.sim.npz"))
        assert len(made) == len(campaign_plan.plan(quick=True)["density"])
        assert (tmp_path / "quick" / "friction.csv").is_file()
        local = campaign.run_task(tasks[0], tmp_path / "local")
        assert local["summary"]["intruder_velocity"] == records[0]["summary"]["intruder_velocity"]
        assert all(_listening(p.pid) <= {"127.0.0.1"} for p in procs)  # nothing on a public interface
    finally:
        for p in reversed(procs):
            p.terminate()
        for p in procs:
            try:
                p.wait(20)
            except subprocess.TimeoutExpired:
                p.kill()
