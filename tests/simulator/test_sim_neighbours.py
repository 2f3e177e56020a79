"""Neighbour lists of the event loop against brute force over all pairs.

The lists only decide which pairs a prediction tests, so the property that matters is
completeness: at any moment, every pair's free-flight collision time is not earlier than the
earlier of the two particles' scheduled events (otherwise the pair would overlap unseen). It is
checked here over all N (N - 1) / 2 pairs, mid-run, in dense driven runs with a pulled intruder
(parabolic flights), during the growth of the packing, and in a dilute gas (large skin).
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from microrheology.simulator import layout as S
from microrheology.simulator.events import _pair_time, advance
from microrheology.simulator.flights import exit_time, update
from microrheology.simulator.neighbours import are_neighbours, max_neighbours
from microrheology.simulator import SimulationParameters
from microrheology.simulator.layout import NSCOL
from microrheology.simulator.run import SAMPLE_CAPACITY, Run
from microrheology.system import composition


def _check_lists(st):
    """Symmetric, duplicate-free, and exactly the pairs the neighbourhood criterion admits."""
    P, I, NB, par = st["P"], st["I"], st["NB"], st["par"]
    n = P.shape[0]
    L = par[S.L_]
    gap = 2.0 * par[S.SKIN] + 1e-9
    lists = [set(NB[i, :I[i, S.NN]].tolist()) for i in range(n)]
    for i in range(n):
        assert len(lists[i]) == I[i, S.NN], "duplicate neighbour"
        assert i not in lists[i]
        for j in range(n):
            if j != i:
                assert (j in lists[i]) == (i in lists[j]), f"asymmetric pair ({i}, {j})"
                assert (j in lists[i]) == are_neighbours(i, j, P, L, 1.0 / L, gap), f"pair ({i}, {j})"
    return max(len(x) for x in lists)


def _check_complete(st, t):
    """No pair can touch before the earlier of its two scheduled events."""
    P = st["P"].copy()
    par = st["par"]
    n = P.shape[0]
    for i in range(n):
        update(i, t, P)
    L = par[S.L_]
    sfac = par[S.SREF] + par[S.GROW] * (t - par[S.TREF])
    worst = math.inf
    pairs = 0
    for i in range(n):
        for j in range(i + 1, n):
            dt = _pair_time(i, j, t, math.inf, P, L, 1.0 / L, sfac, par[S.GROW], P[i, S.AY], int(st["ipar"][S.INTR]))
            if dt < math.inf:
                pairs += 1
                worst = min(worst, t + dt - min(P[i, S.EVT], P[j, S.EVT]))
    assert pairs > 0  # the check saw approaching pairs at all
    assert worst >= -1e-12 * max(1.0, t), f"a pair collides {-worst} before either of its events"


def _advance_to(run, t_stop):
    st = run.st
    buf = np.zeros((SAMPLE_CAPACITY, NSCOL))
    code = advance(t_stop, 1 << 40, st["P"], st["I"], st["NB"], st["head"], st["par"], st["ipar"],
                   st["rng"], buf, st["H"], st["HK"])
    assert code == 0


@pytest.mark.parametrize("phi, eps, force, n", [(0.8, 0.7, 50.0, 150), (0.8, 0.1, 5000.0, 120),
                                                (0.05, 0.9, 250.0, 60)])
def test_lists_are_complete_mid_run(phi, eps, force, n):
    p = SimulationParameters(packing_fraction=phi, restitution=eps, force=force, particles=n,
                             driving_temperature=2.0, duration=1.0, equilibration=0.5, seed=3,
                             growth_rate=0.05, growth_chunk=1.0)
    run = Run(p, 2.0)
    st = run.st
    if run.n_growth:  # during the growth, contact distances change with time
        t_mid = 0.5 * run.t_growth / run.n_growth
        _advance_to(run, t_mid)
        _check_lists(st)
        _check_complete(st, t_mid)
    while run.stage < 2:
        run.step()
    t = float(st["par"][S.TNOW])
    rebuilds0 = int(st["ipar"][S.NREBUILD])
    for k in range(4):
        t += 0.137
        _advance_to(run, t)
        nmax = _check_lists(st)
        _check_complete(st, t)
    assert st["ipar"][S.NREBUILD] > rebuilds0  # lists were rebuilt during the checked stretch
    radii, _, _ = composition(p)
    assert nmax <= st["NB"].shape[1]
    assert st["NB"].shape[1] == min(n - 1, max_neighbours(radii.max(), radii.max(), radii.min(),
                                                          st["par"][S.SKIN], float(run.st["par"][S.SREF])
                                                          if run.n_growth == 0 else
                                                          math.sqrt(min(phi, 0.35) / phi)))


def test_skin_grows_in_a_dilute_gas_and_respects_the_box():
    dense = Run(SimulationParameters(packing_fraction=0.8, particles=200, duration=1.0), 1.0).st["par"][S.SKIN]
    dilute = Run(SimulationParameters(packing_fraction=0.05, particles=200, duration=1.0), 1.0).st["par"][S.SKIN]
    assert dense == pytest.approx(0.3)
    assert dilute > 4 * dense
    tiny = Run(SimulationParameters(packing_fraction=0.05, particles=3, duration=1.0), 1.0).st["par"]
    assert 2 * tiny[S.SKIN] < 0.5 * tiny[S.L_] - (2.0 + 1.25)


def test_list_overflow_is_an_error_not_a_miss():
    from microrheology.simulator.events import synchronise
    p = SimulationParameters(packing_fraction=0.8, particles=100, duration=1.0)
    st = Run(p, 1.0).st
    st["NB"] = np.zeros((st["P"].shape[0], 2), dtype=np.int32)  # far too short for phi = 0.8
    with pytest.raises(RuntimeError, match="neighbour list overflow"):
        synchronise(float(st["par"][S.TNOW]), st["P"], st["I"], st["NB"], st["head"], st["par"], st["ipar"],
                    st["H"], st["HK"])


def test_list_overflow_inside_the_event_loop_is_an_error():
    """Lists exactly as long as the longest one at the start: a later rebuild overflows them, inside
    ``advance`` (compiled without reference counting), and must raise, not write past the row."""
    from microrheology.simulator.events import synchronise
    p = SimulationParameters(packing_fraction=0.8, particles=100, duration=1.0, equilibration=0.5, seed=2)
    run = Run(p, 2.0)
    while run.stage < 2:
        run.step()
    st = run.st
    t = float(st["par"][S.TNOW])
    width = int(st["I"][:, S.NN].max())
    st["NB"] = np.zeros((st["P"].shape[0], width), dtype=np.int32)
    synchronise(t, st["P"], st["I"], st["NB"], st["head"], st["par"], st["ipar"], st["H"], st["HK"])
    with pytest.raises(RuntimeError, match="neighbour list overflow"):
        _advance_to(run, t + 50.0)


def test_exit_time_against_stepping_for_both_signs_of_the_force():
    """Neighbourhood exit of a parabolic flight x + v t + a t^2/2 from [lo, hi], any signs of v and a
    (a < 0: negative pulling force; a decelerated particle can turn and leave through the far side)."""
    rng = np.random.default_rng(5)
    checked = 0
    for _ in range(250):
        lo, hi = 0.0, 0.6
        x = rng.uniform(lo, hi)
        v = rng.normal() * rng.choice([1e-3, 0.1, 1.0, 10.0])
        a = rng.choice([0.0, 1.0, -1.0]) * rng.choice([0.5, 12.5, 1250.0])
        t = exit_time(x, v, a, lo, hi)
        ts = np.linspace(0.0, 50.0, 500_001)
        xs = x + v * ts + 0.5 * a * ts**2
        out = np.nonzero((xs > hi) | (xs < lo))[0]
        if out.size == 0:
            assert t > 49.9 or math.isinf(t)
            continue
        tb = ts[out[0]]
        assert abs(t - tb) <= 2 * (ts[1] - ts[0]) + 1e-12, (x, v, a, t, tb)
        checked += 1
    assert checked > 180
    # the case the cell-crossing code got wrong: slow, decelerated, turns and leaves through lo
    t = exit_time(0.3, 1e-3, -10.0, 0.0, 0.6)
    assert t == pytest.approx((1e-3 + math.sqrt(1e-6 + 2 * 10.0 * 0.3)) / 10.0, rel=1e-12)


def test_prefetch_hint_compiles_for_every_state_array_and_changes_nothing():
    """memory.prefetch_row is an LLVM intrinsic call; it must compile for the dtypes of P, I, NB
    (float64, int64, int32) and any integer index type, and leave the arrays untouched."""
    from numba import njit

    from microrheology.simulator.prefetch import prefetch_row

    @njit
    def touch(A, rows):
        for k in range(rows.shape[0]):
            prefetch_row(A, rows[k])
        return A.sum()

    for dtype in (np.float64, np.int64, np.int32):
        A = np.arange(40, dtype=dtype).reshape(8, 5)
        before = A.copy()
        assert touch(A, np.array([0, 7, 3], dtype=np.int32)) == before.sum()
        assert touch(A, np.array([5], dtype=np.int64)) == before.sum()
        assert np.array_equal(A, before)
