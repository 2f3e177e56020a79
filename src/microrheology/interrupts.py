"""Interrupts that always count: Ctrl-C (SIGINT), and SIGTERM where a command asks for it.

Python raises KeyboardInterrupt wherever the main thread happens to be when the signal arrives.
Inside a finalizer (``__del__``; numba's compiler frees llvmlite objects in them all the time)
the exception cannot propagate: Python prints "Exception ignored ... KeyboardInterrupt" and drops
it, and the run goes on. ``counted`` installs, for its block, a handler that remembers the
interrupt before raising it as Python would, and silences the dropped copy; ``check`` raises a
remembered one. The long-running code calls ``check`` between its steps and after each compiled
call, so an interrupt that was dropped takes effect there (at the latest when the compiled call
it landed in returns), with the same one-line message as one that was not; an error raised
while one is remembered (``raised_for``) is reported as that interrupt. Inside ``deferred`` (the
atomic writes of ``provenance``) an interrupt is only remembered, and raised when the block ends:
a write is whole or absent, and a signal leaves no temporary file and no half-built zip behind.
"""
from __future__ import annotations

import contextlib
import signal
import sys
import threading
from typing import Iterator


class Terminated(KeyboardInterrupt):
    """SIGTERM (a batch scheduler's time limit, ``kill``), raised in the main thread so that the
    clean-ups of an interrupted write run (temporary files removed) as for Ctrl-C."""


#: the interrupt received inside ``counted`` and not yet raised by ``check`` (its class), or empty
_pending: list[type[KeyboardInterrupt]] = []
#: how many ``deferred`` blocks the main thread is in (an interrupt is then remembered, not raised)
_deferring: list[int] = [0]


def _handler(signum, frame) -> None:
    kind = Terminated if signum == signal.SIGTERM else KeyboardInterrupt
    _pending[:] = [kind]
    if not _deferring[0]:
        raise kind()


@contextlib.contextmanager
def deferred() -> Iterator[None]:
    """Within the block an interrupt that ``counted`` catches is remembered, not raised; it is raised
    when the outermost block ends (an error of the block itself goes first: ``counted`` reports it
    as the interrupt). Outside ``counted`` and outside the main thread nothing changes."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    _deferring[0] += 1
    try:
        yield
    finally:
        _deferring[0] -= 1
    if not _deferring[0]:
        check()


def _silence_dropped(previous):
    """An unraisable hook that says nothing of an interrupt dropped in a finalizer while one is
    remembered (``check`` raises it), and passes everything else on to ``previous``."""
    def hook(unraisable) -> None:
        if _pending and isinstance(unraisable.exc_value, KeyboardInterrupt):
            return
        previous(unraisable)
    return hook


def interrupt_in(exc: BaseException) -> KeyboardInterrupt | None:
    """The KeyboardInterrupt that ``exc`` is or was caused by, if any (numba turns a Ctrl-C that
    lands while it loads a cached kernel into a SystemError)."""
    seen = set()
    while exc is not None and id(exc) not in seen:
        if isinstance(exc, KeyboardInterrupt):
            return exc
        seen.add(id(exc))
        exc = exc.__cause__ or exc.__context__
    return None


def raised_for(exc: BaseException) -> KeyboardInterrupt | None:
    """The interrupt to raise for ``exc``: the one it is or was caused by (``interrupt_in``), or
    the one remembered while it was raised (numba's compiler, interrupted inside a finalizer, can
    fail at its next use: "RuntimeError: no compiled object yet"); None if there is none."""
    cause = interrupt_in(exc)
    if cause is not None or not _pending:
        return cause
    interrupt = _pending.pop()()
    interrupt.__context__ = exc
    return interrupt


def check() -> None:
    """Raise the interrupt that arrived inside ``counted`` and was not raised yet (or was dropped)."""
    if _pending:
        raise _pending.pop()()


@contextlib.contextmanager
def counted(sigterm: bool = False) -> Iterator[None]:
    """Within the block, make every SIGINT (and with ``sigterm`` every SIGTERM) count (module
    docstring); the previous handlers and unraisable hook are restored at its end (a library call
    leaves nothing behind). Only Python's own handlers are replaced (SIGINT's default_int_handler,
    SIGTERM's SIG_DFL): a signal the program ignores or handles itself stays so. Nested blocks and
    threads other than the main one (where signals cannot be handled) change nothing."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    wanted = {signal.SIGINT: signal.default_int_handler}
    if sigterm:
        wanted[signal.SIGTERM] = signal.SIG_DFL
    replaced = {sig: signal.getsignal(sig) for sig, default in wanted.items() if signal.getsignal(sig) is default}
    if not replaced:
        yield
        return
    hook = sys.unraisablehook
    _pending.clear()
    sys.unraisablehook = _silence_dropped(hook)
    try:
        for sig in replaced:
            signal.signal(sig, _handler)
        yield
    except Exception as exc:  # an error that follows a remembered interrupt is the interrupt's
        interrupt = raised_for(exc)
        if interrupt is None:
            raise
        raise interrupt from None
    finally:
        for sig, previous in replaced.items():
            signal.signal(sig, previous)
        sys.unraisablehook = hook
        _pending.clear()
