"""Where a sweep's tasks run: a local process pool whose workers die with the campaign, or a Dask
cluster's executor (``Client.get_executor()``), its address and certificates checked and its
scheduler's handshake answered before any task is submitted (README, "Running a campaign on a
cluster")."""
from __future__ import annotations

import concurrent.futures as cf
import os
import sys
import threading
import time
from pathlib import Path


def executor_for(scheduler: str | None = None, max_workers: int | None = None) -> cf.Executor:
    """A local process pool (all cores by default), or a Dask cluster's executor at ``scheduler``.

    ``scheduler`` is a Dask scheduler address such as ``tls://10.0.0.5:8786``; see README
    ("Running a campaign on a cluster") for starting a scheduler and workers, also under SLURM.
    """
    if scheduler is not None:
        return DaskExecutor(scheduler)
    return cf.ProcessPoolExecutor(max_workers=max_workers or os.cpu_count() or 1,
                                  initializer=die_with_parent, initargs=(os.getpid(),))


def die_with_parent(parent_pid: int, poll_seconds: float = 1.0) -> None:
    """Pool initializer: the worker ends when the process that started the pool dies.

    Without it a ``kill -9`` of the campaign left its workers computing their tasks for hours.
    Linux: the kernel sends SIGKILL on the parent's death (prctl PR_SET_PDEATHSIG; note it fires
    when the *thread* that started the workers ends, the one that first submits, the main thread
    in the campaign). Everywhere: a daemon thread polls ``os.getppid()`` as a fallback (it can wait
    for a compiled kernel call to return, which holds the GIL).
    """
    if sys.platform.startswith("linux"):
        try:
            import ctypes
            import signal

            libc = ctypes.CDLL(None, use_errno=True)
            libc.prctl(1, int(signal.SIGKILL), 0, 0, 0)  # 1 = PR_SET_PDEATHSIG
        except (OSError, AttributeError):
            pass
    if os.getppid() != parent_pid:  # the parent died before the signal was armed
        os._exit(1)

    def watch():
        while os.getppid() == parent_pid:
            time.sleep(poll_seconds)
        os._exit(1)

    threading.Thread(target=watch, name="die-with-parent", daemon=True).start()


class DaskExecutor(cf.Executor):
    """``Client(address).get_executor()`` that also closes its client on ``shutdown``.

    Before the client is made, the address is checked against the Dask configuration (a tls://
    address needs the certificates, a configuration that requires encryption needs tls://), and
    the scheduler must answer Dask's handshake (an identity request) within CONNECT_TIMEOUT:
    something that accepts the connection and stays silent, or answers garbage (an HTTP server),
    is a one-line error, not a hang or a MemoryError (a garbage length read as a message size)."""

    #: seconds to wait for the connection (Dask's default 30 s ended in a 57-line traceback), and
    #: for the connection and the scheduler's answer to the handshake together
    CONNECT_TIMEOUT = 3.0
    HANDSHAKE_TIMEOUT = 10.0

    def __init__(self, address: str):
        from distributed import Client

        security = check_scheduler(address)
        probe_scheduler(address, security, self.CONNECT_TIMEOUT, self.HANDSHAKE_TIMEOUT)
        try:
            self._client = Client(address, timeout=self.CONNECT_TIMEOUT, security=security)
        except (OSError, TimeoutError) as exc:
            raise ValueError(f"scheduler: cannot connect to {address} within {self.CONNECT_TIMEOUT:g} s "
                             f"({type(exc).__name__}: {str(exc).splitlines()[0] if str(exc) else ''})") from None
        self._executor = self._client.get_executor(pure=False)

    def submit(self, fn, /, *args, **kwargs):
        return self._executor.submit(fn, *args, **kwargs)

    def shutdown(self, wait=True, *, cancel_futures=False):
        try:
            self._executor.shutdown(wait=wait)
        finally:
            self._client.close()


def check_scheduler(address: str):
    """The ``distributed.Security`` of the Dask configuration for ``address``, checked: a
    tls:// address needs a CA file and a client certificate (README: the cluster recipe), and a
    configuration that requires encryption refuses any other protocol."""
    from distributed import Security

    if not isinstance(address, str) or "://" not in address or not address.split("://", 1)[1].strip():
        raise ValueError(f"scheduler must be a Dask scheduler address such as tls://host:8786, got {address!r}")
    security = Security()
    protocol = address.split("://", 1)[0]
    if protocol == "tls" and not (security.tls_ca_file and security.tls_client_cert):
        raise ValueError(f"scheduler {address}: tls:// needs the certificates in the Dask configuration "
                         "(DASK_DISTRIBUTED__COMM__TLS__CA_FILE, ..._TLS__CLIENT__CERT, ..._TLS__CLIENT__KEY; "
                         "README, 'On a cluster')")
    if protocol == "tls":  # a missing file was a FileNotFoundError without its name, from inside ssl
        for name, variable in (("tls_ca_file", "CA_FILE"), ("tls_client_cert", "CLIENT__CERT"),
                               ("tls_client_key", "CLIENT__KEY")):
            file = getattr(security, name, None)
            if file and not Path(file).is_file():
                raise ValueError(f"scheduler {address}: the TLS file {file} (DASK_DISTRIBUTED__COMM__TLS__{variable}) "
                                 f"{'is not a file' if Path(file).exists() else 'does not exist'}")
    if security.require_encryption and protocol != "tls":
        raise ValueError(f"scheduler {address}: the Dask configuration requires encryption "
                         "(distributed.comm.require-encryption): use a tls:// address")
    return security


def probe_scheduler(address: str, security, connect_timeout: float, timeout: float) -> None:
    """Connect to ``address`` (within ``connect_timeout`` s) and ask for its identity, all within
    ``timeout`` seconds; anything but a Dask scheduler's answer is a ValueError naming the address."""
    import asyncio

    async def identity():
        from distributed.comm import connect

        comm = await connect(address, timeout=connect_timeout, **security.get_connection_args("client"))
        try:
            await comm.write({"op": "identity", "reply": True})
            return await comm.read()
        finally:
            comm.abort()

    try:
        reply = asyncio.run(asyncio.wait_for(identity(), timeout))
    except (asyncio.TimeoutError, TimeoutError):
        raise ValueError(f"scheduler: {address} did not answer the Dask handshake within {timeout:g} s "
                         "(is it a Dask scheduler, and the protocol right?)") from None
    except OSError as exc:
        text = str(exc).splitlines()[0] if str(exc) else ""
        raise ValueError(f"scheduler: cannot connect to {address} within {connect_timeout:g} s "
                         f"({type(exc).__name__}: {text[:200]})") from None
    except (Exception, MemoryError) as exc:  # noqa: BLE001 - whatever the other end sent, one line
        text = str(exc).splitlines()[0] if str(exc) else ""
        raise ValueError(f"scheduler: {address} did not answer as a Dask scheduler "
                         f"({type(exc).__name__}: {text[:200]})") from None
    if not isinstance(reply, dict) or reply.get("type") != "Scheduler":
        raise ValueError(f"scheduler: {address} answered, but not as a Dask scheduler ({str(reply)[:80]!r})")
