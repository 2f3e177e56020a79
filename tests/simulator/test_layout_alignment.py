"""layout.aligned and allocate: the state's rows start on cache lines (a speed matter; values unchanged)."""
import numpy as np
import pytest

from microrheology.simulator import layout as S


@pytest.mark.parametrize("offset", [0, 8, S.HEAP_OFFSET])
@pytest.mark.parametrize("shape, dtype", [((7, S.NP), np.float64), ((5, S.NI), np.int64), ((2, 9), np.int64),
                                          ((13,), np.float64)])
def test_aligned_copy_keeps_values_and_moves_the_start(shape, dtype, offset):
    a = np.arange(int(np.prod(shape)), dtype=dtype).reshape(shape)
    for _ in range(5):  # several buffers: the start is set, not lucky
        b = S.aligned(a, offset)
        assert b.ctypes.data % S.LINE == offset
        assert b.dtype == a.dtype and b.shape == a.shape and b.flags["C_CONTIGUOUS"] and b.flags["WRITEABLE"]
        assert b.tobytes() == a.tobytes()
        b[...] = 0  # a copy, not a view of a
        assert a.ravel()[1] == 1


def test_allocate_aligns_rows_and_heap_children():
    st = S.allocate(300, 4, 20)
    assert st["P"].ctypes.data % S.LINE == 0 and st["I"].ctypes.data % S.LINE == 0
    assert st["H"].ctypes.data % S.LINE == 0
    assert (st["HK"].ctypes.data + 8) % S.LINE == 0  # HK[1]: the root's children share one line
    assert np.all(st["HK"] == np.inf) and np.all(st["P"][:, S.EVT] == np.inf) and np.all(st["P"][:, S.KDEC] == 1.0)
