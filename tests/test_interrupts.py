"""``interrupts``: every SIGINT (and SIGTERM where asked) counts, also one that Python drops
because it landed in a finalizer; the handlers and the unraisable hook are restored after."""
import json
import signal
import sys
import threading

import pytest

from microrheology import interrupts


class _Finalised:
    """Delivers ``sig`` while Python runs its finalizer: the interrupt cannot leave ``__del__``."""

    def __init__(self, sig=signal.SIGINT):
        self.sig = sig

    def __del__(self):
        signal.raise_signal(self.sig)


def _state():
    return signal.getsignal(signal.SIGINT), signal.getsignal(signal.SIGTERM), sys.unraisablehook


def test_a_dropped_interrupt_is_silent_and_raised_by_check():
    before, said = _state(), []
    hook = sys.unraisablehook
    sys.unraisablehook = said.append  # what Python would print ("Exception ignored ...")
    try:
        with pytest.raises(KeyboardInterrupt):
            with interrupts.counted():
                _Finalised()
                interrupts.check()
        assert said == []
        interrupts.check()  # raised once: nothing is left over
    finally:
        sys.unraisablehook = hook
    assert _state() == before


def test_without_the_block_python_drops_it():
    """The defect itself: outside ``counted`` the interrupt is only printed, and the code goes on."""
    said, hook = [], sys.unraisablehook
    sys.unraisablehook = said.append
    try:
        _Finalised()
        interrupts.check()  # nothing remembered: goes on
    finally:
        sys.unraisablehook = hook
    assert len(said) == 1 and isinstance(said[0].exc_value, KeyboardInterrupt)


def test_sigterm_counts_as_terminated_only_when_asked():
    before = _state()
    with pytest.raises(interrupts.Terminated):
        with interrupts.counted(sigterm=True):
            assert signal.getsignal(signal.SIGTERM) is not signal.SIG_DFL
            _Finalised(signal.SIGTERM)
            interrupts.check()
    with interrupts.counted():
        assert signal.getsignal(signal.SIGTERM) is before[1]
    assert _state() == before


def test_an_error_that_follows_a_dropped_interrupt_is_the_interrupt():
    with pytest.raises(KeyboardInterrupt) as err:
        with interrupts.counted():
            _Finalised()
            raise RuntimeError("no compiled object yet")
    assert isinstance(err.value.__context__, RuntimeError)
    with pytest.raises(RuntimeError):  # without an interrupt an error is itself
        with interrupts.counted():
            raise RuntimeError("a real error")


def test_a_nested_block_changes_nothing_and_the_outer_one_restores():
    before = _state()
    with pytest.raises(KeyboardInterrupt):
        with interrupts.counted():
            inner = _state()
            with interrupts.counted():
                assert _state() == inner
                _Finalised()
            interrupts.check()  # the inner block did not forget it
    assert _state() == before


def test_a_handler_of_the_program_or_an_ignored_signal_is_left_alone():
    mine = []
    previous = signal.signal(signal.SIGINT, lambda *a: mine.append(a))
    try:
        with interrupts.counted():
            assert signal.getsignal(signal.SIGINT) is not interrupts._handler
        signal.signal(signal.SIGINT, signal.SIG_IGN)
        with interrupts.counted():
            assert signal.getsignal(signal.SIGINT) is signal.SIG_IGN
    finally:
        signal.signal(signal.SIGINT, previous)


def test_outside_the_main_thread_nothing_changes():
    seen = []

    def body():
        with interrupts.counted(sigterm=True):
            seen.append(sys.unraisablehook)

    hook = sys.unraisablehook
    t = threading.Thread(target=body)
    t.start()
    t.join()
    assert seen == [hook]


def test_inside_deferred_an_interrupt_is_raised_when_the_block_ends():
    before, done = _state(), []
    with pytest.raises(KeyboardInterrupt):
        with interrupts.counted():
            with interrupts.deferred():
                with interrupts.deferred():
                    signal.raise_signal(signal.SIGINT)
                    done.append("inner")
                done.append("outer")  # an inner block's end does not raise it
    assert done == ["inner", "outer"] and _state() == before
    with interrupts.deferred():  # outside ``counted``: nothing remembered, nothing raised
        pass


@pytest.mark.parametrize("writer", ["json", "npz"])
def test_an_atomic_write_hit_by_ctrl_c_right_after_mkstemp_is_whole_and_leaves_no_temporary(tmp_path, monkeypatch,
                                                                                           writer):
    """A signal that landed between mkstemp and the bookkeeping of the write left its .tmp behind
    (seen as a flaky test_an_interrupted_run_is_one_line under load): the write now finishes, then
    the interrupt is raised."""
    import numpy as np

    from microrheology import provenance

    real = provenance.tempfile.mkstemp

    def mkstemp_then_ctrl_c(*args, **kwargs):
        made = real(*args, **kwargs)
        signal.raise_signal(signal.SIGINT)
        return made

    monkeypatch.setattr(provenance.tempfile, "mkstemp", mkstemp_then_ctrl_c)
    path = tmp_path / ("out.json" if writer == "json" else "out.npz")
    with pytest.raises(KeyboardInterrupt):
        with interrupts.counted():
            if writer == "json":
                provenance.atomic_write_json(path, {"a": 1})
            else:
                provenance.atomic_save_npz(path, a=np.arange(3))
    assert sorted(p.name for p in tmp_path.iterdir()) == [path.name]
    if writer == "json":
        assert json.loads(path.read_text()) == {"a": 1}
    else:
        with np.load(path) as z:
            assert z["a"].tolist() == [0, 1, 2]
