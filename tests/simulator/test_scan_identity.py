"""The configuration scans of the measurements, read from cell-ordered copies, give bit for bit what the
linked-list walks gave: ``observables.local_psi6`` (hexatic order, maps) and ``events.worst_overlap``
(overlap check). The references below are the linked-list versions as they were, compiled here."""
import functools
import math

import numpy as np
import pytest
from numba import njit

from microrheology.simulator import SimulationParameters
from microrheology.simulator import layout as S
from microrheology.simulator.cells import stencil
from microrheology.simulator.events import positions_at, worst_overlap
from microrheology.simulator.observables import hexatic_order, local_psi6
from microrheology.simulator.run import Run


@njit
def reference_psi6(pos, radii, L, skip, cutoff):
    n = pos.shape[0]
    rmax = radii.max() if skip < 0 else 0.0
    for i in range(n):
        if i != skip and radii[i] > rmax:
            rmax = radii[i]
    rc = cutoff * 2.0 * rmax
    nc = max(1, int(L / rc))
    cs = L / nc
    head = -np.ones(nc * nc, dtype=np.int64)
    nxt = -np.ones(n, dtype=np.int64)
    cell = np.zeros(n, dtype=np.int64)
    for i in range(n):
        if i == skip:
            continue
        x = pos[i, 0] - L * math.floor(pos[i, 0] / L)
        y = pos[i, 1] - L * math.floor(pos[i, 1] / L)
        c = min(int(y / cs), nc - 1) * nc + min(int(x / cs), nc - 1)
        cell[i] = c
        nxt[i] = head[c]
        head[c] = i
    out_re = np.zeros(n)
    out_im = np.zeros(n)
    w = min(3, nc)
    k0 = -1 if nc >= 3 else 0
    for i in range(n):
        if i == skip:
            continue
        cx = cell[i] % nc
        cy = cell[i] // nc
        re = 0.0
        im = 0.0
        nn = 0
        for oy in range(w):
            for ox in range(w):
                j = head[((cy + k0 + oy) % nc) * nc + (cx + k0 + ox) % nc]
                while j >= 0:
                    if j != i:
                        dx = pos[j, 0] - pos[i, 0]
                        dy = pos[j, 1] - pos[i, 1]
                        dx -= L * np.rint(dx / L)
                        dy -= L * np.rint(dy / L)
                        if dx * dx + dy * dy < (cutoff * (radii[i] + radii[j])) ** 2:
                            th = math.atan2(dy, dx)
                            re += math.cos(6.0 * th)
                            im += math.sin(6.0 * th)
                            nn += 1
                    j = nxt[j]
        if nn > 0:
            re /= nn
            im /= nn
        out_re[i] = re
        out_im[i] = im
    return out_re, out_im


@njit
def reference_overlap(t, P, I, head, par, ipar):
    pos, _ = positions_at(t, P, I, par[S.L_], False)
    n = P.shape[0]
    nc = ipar[S.NCELL]
    L = par[S.L_]
    s = par[S.SREF] + par[S.GROW] * (t - par[S.TREF])
    worst = -math.inf
    intr = ipar[S.INTR]
    for i in range(n):
        cx, cy, w, k0 = stencil(I[i, S.CELL], nc, ipar[S.KINTR] if i == intr else ipar[S.KHOSTN])
        for oy in range(w):
            for ox in range(w):
                cc = ((cy + k0 + oy) % nc) * nc + (cx + k0 + ox) % nc
                j = head[cc]
                while j >= 0:
                    if j > i or (i == intr and j != i):
                        dx = pos[i, 0] - pos[j, 0]
                        dy = pos[i, 1] - pos[j, 1]
                        dx -= L * np.rint(dx / L)
                        dy -= L * np.rint(dy / L)
                        ov = (P[i, S.R] + P[j, S.R]) * s - math.sqrt(dx * dx + dy * dy)
                        if ov > worst:
                            worst = ov
                    j = I[j, S.NXT]
    return worst


def _same(a, b):
    return all(x.dtype == y.dtype and x.shape == y.shape and x.tobytes() == y.tobytes() for x, y in zip(a, b))


def _configurations():
    """(pos, radii, L, skip): dense and dilute random disks, boxes narrower than 3 cells (the whole box
    once), positions outside [0, L), exactly equal coordinates and signed zeros, a lone disk."""
    rng = np.random.default_rng(5)
    out = []
    for n, L in ((2000, 60.0), (400, 120.0), (12, 5.0), (5, 3.0), (50, 11.0)):
        pos = rng.uniform(-0.1 * L, 1.1 * L, (n, 2))
        radii = np.where(rng.random(n) < 0.5, 1.0, 1.4)
        for skip in (-1, 0, n // 2):
            out.append((pos, radii, L, skip))
    pos = rng.uniform(0, 40.0, (300, 2))
    pos[:100, 0] = np.round(pos[:100, 0])         # pairs on one vertical or horizontal line
    pos[100:200, 1] = np.round(pos[100:200, 1])
    pos[200:210] = -0.0
    pos[210:220, 0] = 0.0
    out.append((pos, np.ones(300), 40.0, 3))
    out.append((np.array([[1.0, 2.0]]), np.ones(1), 10.0, -1))
    return out


@pytest.mark.parametrize("k", range(len(_configurations())))
def test_local_psi6_is_the_linked_list_walk_bit_for_bit(k):
    pos, radii, L, skip = _configurations()[k]
    for cutoff in (1.4, 0.5, 3.0):
        new, ref = local_psi6(pos, radii, L, skip, cutoff), reference_psi6(pos, radii, L, skip, cutoff)
        assert _same(new, ref)
    assert np.count_nonzero(new[0]) > 0 or pos.shape[0] < 3   # the test sees neighbours at all


@functools.lru_cache(maxsize=1)
def _states():
    """Run states after the growth and a little dynamics: dense with the pulled intruder (along x and
    tilted), dilute, a box narrower than the intruder's stencil, a growing packing (s < 1)."""
    cases = (dict(packing_fraction=0.8, force=250.0, particles=600),
             dict(packing_fraction=0.8, force=20000.0, pull_slope=0.618, particles=300),
             dict(packing_fraction=0.05, force=1000.0, pull_slope=0.618, particles=200),
             dict(packing_fraction=0.5, force=5.0, particles=12),
             dict(packing_fraction=0.8, intruder=False, particles=200))
    out = []
    for kw in cases:
        p = SimulationParameters(restitution=0.9, bare_friction=1.0, driving_temperature=1.0, duration=1.0,
                                 equilibration=0.2, seed=3, growth_rate=0.05, **kw)
        run = Run(p, None)
        run.step()                                       # a growth chunk: s < 1
        out.append({k: v.copy() for k, v in run.st.items()})
        while run.stage < 2:
            run.step()
        out.append(run.st)
    return tuple(out)


def test_worst_overlap_is_the_linked_list_walk_bit_for_bit():
    seen = 0
    for st in _states():
        args = (st["P"], st["I"], st["head"], st["par"], st["ipar"])
        t0 = float(st["par"][S.TNOW])
        for t in (t0, t0 + 1e-3, t0 + 0.05):
            new, ref = worst_overlap(t, *args), reference_overlap(t, *args)
            assert np.float64(new).tobytes() == np.float64(ref).tobytes()
            seen += math.isfinite(ref)
        # random radii move the largest overlap to other pairs (other cells, the intruder's)
        rng = np.random.default_rng(7)
        for _ in range(20):
            P = st["P"].copy()
            P[:, S.R] = rng.uniform(0.5, 2.5, P.shape[0])
            args = (P, st["I"], st["head"], st["par"], st["ipar"])
            assert np.float64(worst_overlap(t0, *args)).tobytes() == np.float64(reference_overlap(t0, *args)).tobytes()
    assert seen > 0


def test_hexatic_order_on_a_grown_state_is_unchanged():
    for st in _states():
        P, ipar = st["P"], st["ipar"]
        pos, _ = positions_at(st["par"][S.TNOW], P, st["I"], st["par"][S.L_], False)
        re, im = reference_psi6(pos, P[:, S.R], st["par"][S.L_], ipar[S.INTR], 1.4)
        g, loc = hexatic_order(pos, P[:, S.R], st["par"][S.L_], ipar[S.INTR], 1.4)
        keep = np.arange(P.shape[0]) != ipar[S.INTR]
        # hexatic_order's own sums of the reference's psi6_j, in its order
        sre = sim = sab = 0.0
        for i in np.nonzero(keep)[0]:
            sre += re[i]
            sim += im[i]
            sab += math.sqrt(re[i] * re[i] + im[i] * im[i])
        cnt = int(keep.sum())
        assert (g, loc) == (math.sqrt(sre * sre + sim * sim) / cnt, sab / cnt)
