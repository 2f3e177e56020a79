"""The event loop: one scheduled event per particle in a 4-ary heap, lazy particle states.

Event types (``layout.EV_*``), one per particle, the earliest of
  COLL   collision with PARTNER; valid iff COUNT[PARTNER] still equals PCOUNT (the partner's
         velocity has not changed since the prediction)
  NBR    exit from its neighbourhood square: rebuild of its neighbour list (``neighbours``);
         wraps the position into the box
  KICK   the particle's own Ornstein-Uhlenbeck kick (``forcing``), every KDT
Collision rule: normal restitution eps (1 inside the TC time); a pair that the pulling force
pushes together (normal rate an > 0) leaves with at least w_min = sqrt(2 an MINB), so that it
separates by MINB before the force brings it back (the resting-contact floor, counted in NFLOOR;
without it a pushed contact collapses to zero-time collisions at round-off).
Invariants
  * a particle's own event is re-predicted every time its trajectory changes (collision, kick)
    or its neighbour list changes (rebuild), so it is never stale itself; only the partner can
    be (checked lazily);
  * a prediction tests exactly the particle's neighbours NB[i, :NN[i]]; the lists are symmetric,
    so every pair that can collide is covered by the prediction of at least one of the two;
  * positions and velocities are stored at the particle's own time PT and moved along their
    flight (``flights``); only the intruder has (AX, AY) != 0 (parabolic flights, quartic
    collision times; AY != 0 only for a tilted pull);
  * predictions never look beyond the particle's current earliest event (its kick or exit):
    the trajectory is re-predicted there anyway;
  * the heap key of particle i is P[i, EVT] (copied into the contiguous heap arrays H, HK,
    ``heap``); the heap has exactly N entries.
Collisions are predicted in ``predict`` (pair times from ``collisions``) and carried out in
``_collide``, which also samples the intruder's partners just before impact (all of them, and
the "fresh" ones it has not hit within FRESH_DT, by the LASTI stamps). Global sampling (intruder
position, host kinetic energy) is interleaved at times NEXTS, NEXTS + SDT, ... into a
caller-provided buffer (columns ``layout.S_*``). ``advance`` returns to Python at t_stop or when the
event budget or the sample buffer is exhausted; Python then updates progress, writes
checkpoints, and post-processes the samples.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from .cells import build_cells, stencil
from .collisions import collision_impulse, quadratic_time, quadratic_time_fixed, quartic_time
from .flights import exit_time, flight_v, flight_x, update
from .heap import heap_build, heap_update
from .layout import (AX, AY, CELL, COUNT, CS, EKICK, ELOST, EPS, EVT, EVTYPE, EV_COLL, EV_KICK, EV_NBR, EV_NONE,
                     FRESH_DT, FSM, FSMV2, FSMVX, FSMVY, GROW, IMX, IMY, INTR, KDEC, KDRIX, KDRIY, KDT, KHOST,
                     KHOSTN, KINT, KINTR, KNEXT, KNOI, LASTC, LASTI, L_, M, MAXOV, MINB, NCELL, NCOLL,
                     NCOLL_INTR, NCX, NCY, NEVENT, NEXTS, NFLOOR, NFRESH, NINVAL, NKICK, NN, NREBUILD, NSAMP,
                     NTC, NXT, PARTNER, PCOUNT, PSM, PSMV2, PSMVX, PSMVY, PT, R, SDT, SKIN, SREF,
                     STAMPS_PER_TIME, S_KHOST, S_KINT, S_NCOLL, S_T, S_VX, S_VY, S_X, S_Y, TC, TKL, TNOW,
                     TREF, VIRIAL, VX, VY, X, Y)
from .neighbours import build_all, rebuild
from .prefetch import prefetch_row
from .rng import normal_pair

INF = math.inf


@njit(cache=True, inline="always")
def _pair_time(i, j, t, horizon, P, L, invL, sfac, grow, ayi, intr):
    """Time from t until i and j touch (inf if not before t + horizon); sfac = s(t), grow = ds/dt;
    ayi = P[i, AY]. Only the intruder ``intr`` can have AY != 0, so j's AY (outside the first
    cache line of its row) is read only for it."""
    dtj = t - P[j, PT]
    axj = P[j, AX]
    drx = P[i, X] - flight_x(P[j, X], P[j, VX], axj, dtj)
    if j == intr and P[j, AY] != 0.0:  # the intruder pulled along a tilted direction
        ayj = P[j, AY]
        dry = P[i, Y] - flight_x(P[j, Y], P[j, VY], ayj, dtj)
        dvy = P[i, VY] - flight_v(P[j, VY], ayj, dtj)
    else:                               # a straight flight in y (the same numbers as with AY = 0)
        ayj = 0.0
        dry = P[i, Y] - (P[j, Y] + P[j, VY] * dtj)
        dvy = P[i, VY] - P[j, VY]
    drx -= L * np.rint(drx * invL)
    dry -= L * np.rint(dry * invL)
    dvx = P[i, VX] - flight_v(P[j, VX], axj, dtj)
    s0 = P[i, R] + P[j, R]
    ax = P[i, AX] - axj
    ay = ayi - ayj
    if ax == 0.0 and ay == 0.0:
        return quadratic_time(drx, dry, dvx, dvy, s0 * sfac, s0 * grow, horizon)
    return quartic_time(drx, dry, dvx, dvy, ax, ay, s0 * sfac, horizon)


@njit(cache=True, inline="always")
def _host_pair_time(i, j, t, horizon, P, L, invL, sfac):
    """``_pair_time`` of two hosts at fixed size (GROW = 0), bit for bit: hosts fly straight (AX =
    AY = 0, so x + (v + 0.5 a dt) dt is x + v dt and v + a dt is v), and without growth the contact
    time is ``quadratic_time_fixed``."""
    dtj = t - P[j, PT]
    drx = P[i, X] - (P[j, X] + P[j, VX] * dtj)
    dry = P[i, Y] - (P[j, Y] + P[j, VY] * dtj)
    drx -= L * np.rint(drx * invL)
    dry -= L * np.rint(dry * invL)
    dvx = P[i, VX] - P[j, VX]
    dvy = P[i, VY] - P[j, VY]
    return quadratic_time_fixed(drx, dry, dvx, dvy, (P[i, R] + P[j, R]) * sfac, horizon)


@njit(cache=True, inline="always")
def predict(i, t, P, I, NB, par, ipar):
    """Schedule particle i's next event (i must be at time t)."""
    best = P[i, KNEXT]
    btype = EV_KICK if best < INF else EV_NONE
    bpart = -1
    h = par[SKIN]
    te = min(exit_time(P[i, X], P[i, VX], P[i, AX], P[i, NCX] - h, P[i, NCX] + h),
             exit_time(P[i, Y], P[i, VY], P[i, AY], P[i, NCY] - h, P[i, NCY] + h))
    if t + te < best:
        best = t + te
        btype = EV_NBR
    L = par[L_]
    invL = 1.0 / L
    grow = par[GROW]
    sfac = par[SREF] + grow * (t - par[TREF])
    ayi = P[i, AY]
    intr = ipar[INTR]
    host = grow == 0.0 and i != intr           # host-host pairs take the straight, fixed-size path
    for k in range(I[i, NN]):
        j = NB[i, k]
        if host and j != intr:
            dt = _host_pair_time(i, j, t, best - t, P, L, invL, sfac)
        else:
            dt = _pair_time(i, j, t, best - t, P, L, invL, sfac, grow, ayi, intr)
        if t + dt < best:
            best = t + dt
            btype = EV_COLL
            bpart = j
    P[i, EVT] = best
    I[i, EVTYPE] = btype
    I[i, PARTNER] = bpart
    if bpart >= 0:
        I[i, PCOUNT] = I[bpart, COUNT]


# ---------------------------------------------------------------- event actions
@njit(cache=True, inline="always")
def _host_energy_change(t, dk, par):
    par[KINT] += par[KHOST] * (t - par[TKL])
    par[TKL] = t
    par[KHOST] += dk


@njit(cache=True, inline="always")
def _partner_sample(k, t, P, I, par, ipar):
    """Add the intruder's collision partner k, just before the collision at time t, to the partner
    sums (mass, momentum, twice the kinetic energy): the host the intruder actually meets; and to
    the fresh-partner sums if the intruder has not hit k within the last FRESH_DT (a host the
    intruder itself has not set moving). Then stamp k (rounded up: never fresh early)."""
    m = P[k, M]
    vx = P[k, VX]
    vy = P[k, VY]
    par[PSM] += m
    par[PSMVX] += m * vx
    par[PSMVY] += m * vy
    par[PSMV2] += m * (vx * vx + vy * vy)
    stamp = I[k, LASTI]
    if stamp == 0 or t - (stamp - 1) / STAMPS_PER_TIME >= par[FRESH_DT]:
        ipar[NFRESH] += 1
        par[FSM] += m
        par[FSMVX] += m * vx
        par[FSMVY] += m * vy
        par[FSMV2] += m * (vx * vx + vy * vy)
    I[k, LASTI] = 1 + np.int64(math.ceil(t * STAMPS_PER_TIME))


@njit(cache=True, inline="always")
def _collide(i, j, t, P, I, par, ipar):
    L = par[L_]
    update(i, t, P)
    update(j, t, P)
    drx = P[i, X] - P[j, X]
    dry = P[i, Y] - P[j, Y]
    drx -= L * np.rint(drx / L)
    dry -= L * np.rint(dry / L)
    d = math.sqrt(drx * drx + dry * dry)
    sig = (P[i, R] + P[j, R]) * (par[SREF] + par[GROW] * (t - par[TREF]))
    if sig - d > par[MAXOV]:
        par[MAXOV] = sig - d
    nx = drx / d
    ny = dry / d
    un = (P[i, VX] - P[j, VX]) * nx + (P[i, VY] - P[j, VY]) * ny
    eps = par[EPS]
    if t - P[i, LASTC] < par[TC] or t - P[j, LASTC] < par[TC]:
        if eps < 1.0:
            ipar[NTC] += 1
        eps = 1.0
    mi = P[i, M]
    mj = P[j, M]
    # resting-contact floor: the pulling force drives the pair together at the normal rate an > 0
    an = -((P[i, AX] - P[j, AX]) * nx + (P[i, AY] - P[j, AY]) * ny)
    w_min = math.sqrt(2.0 * an * par[MINB]) if an > 0.0 else 0.0
    du, lost, floored = collision_impulse(nx, ny, un, (P[i, R] + P[j, R]) * par[GROW], eps, mi, mj, w_min)
    if floored:
        ipar[NFLOOR] += 1
    mu = mi * mj / (mi + mj)
    intr = ipar[INTR]
    if i == intr:
        _partner_sample(j, t, P, I, par, ipar)
    elif j == intr:
        _partner_sample(i, t, P, I, par, ipar)
    k0 = 0.0
    if i != intr:
        k0 += 0.5 * mi * (P[i, VX] ** 2 + P[i, VY] ** 2)
    if j != intr:
        k0 += 0.5 * mj * (P[j, VX] ** 2 + P[j, VY] ** 2)
    P[i, VX] += mu / mi * du * nx
    P[i, VY] += mu / mi * du * ny
    P[j, VX] -= mu / mj * du * nx
    P[j, VY] -= mu / mj * du * ny
    k1 = 0.0
    if i != intr:
        k1 += 0.5 * mi * (P[i, VX] ** 2 + P[i, VY] ** 2)
    if j != intr:
        k1 += 0.5 * mj * (P[j, VX] ** 2 + P[j, VY] ** 2)
    _host_energy_change(t, k1 - k0, par)
    par[VIRIAL] += d * mu * du
    par[ELOST] += lost
    P[i, LASTC] = t
    P[j, LASTC] = t
    I[i, COUNT] += 1
    I[j, COUNT] += 1
    ipar[NCOLL] += 1
    if i == intr or j == intr:
        ipar[NCOLL_INTR] += 1


@njit(cache=True, inline="always")
def _exit(i, t, P, I, NB, head, par, ipar):
    update(i, t, P)
    rebuild(i, P, I, NB, head, par, ipar)
    ipar[NREBUILD] += 1


@njit(cache=True, inline="always")
def _kick(i, t, P, I, par, ipar, rng):
    update(i, t, P)
    xi, eta = normal_pair(rng)
    m = P[i, M]
    k0 = 0.5 * m * (P[i, VX] ** 2 + P[i, VY] ** 2)
    intr = i == ipar[INTR]
    drx = par[KDRIX] if intr else 0.0  # the pulled intruder's drift correction (``forcing``)
    dry = par[KDRIY] if intr else 0.0
    P[i, VX] = P[i, VX] * P[i, KDEC] + drx + P[i, KNOI] * xi
    P[i, VY] = P[i, VY] * P[i, KDEC] + dry + P[i, KNOI] * eta
    k1 = 0.5 * m * (P[i, VX] ** 2 + P[i, VY] ** 2)
    if not intr:
        _host_energy_change(t, k1 - k0, par)
    par[EKICK] += k1 - k0
    P[i, KNEXT] += par[KDT]
    I[i, COUNT] += 1
    ipar[NKICK] += 1


@njit(cache=True, inline="always")
def _sample(ts, P, I, par, ipar, buf, ns):
    buf[ns, S_T] = ts
    buf[ns, S_KHOST] = par[KHOST]
    buf[ns, S_KINT] = par[KINT] + par[KHOST] * (ts - par[TKL])
    buf[ns, S_NCOLL] = ipar[NCOLL]
    k = ipar[INTR]
    if k >= 0:
        dt = ts - P[k, PT]
        L = par[L_]
        buf[ns, S_X] = flight_x(P[k, X], P[k, VX], P[k, AX], dt) + L * I[k, IMX]
        buf[ns, S_Y] = flight_x(P[k, Y], P[k, VY], P[k, AY], dt) + L * I[k, IMY]
        buf[ns, S_VX] = flight_v(P[k, VX], P[k, AX], dt)
        buf[ns, S_VY] = flight_v(P[k, VY], P[k, AY], dt)


# ---------------------------------------------------------------- the loop
#: software prefetch in the event loop (``prefetch``): while an event is processed, the rows of the
#: probable next event's particle (earliest child of the heap's root) and of the neighbours about
#: to be re-predicted are requested ahead of use. Results are bit-identical either way; at
#: N = 65536 (state ~30 MB, beyond the 2 MiB L2) it gave +30 % events/s elastic and +50-70 % driven,
#: nothing measurable at N <= 4096 (benchmarks/bench_simulation.py). False: measure without.
PREFETCH = True


@njit(cache=True, inline="always")
def _prefetch_next(P, I, NB, HK, H):
    """Start loading the rows of the probable next event's particle (the earliest child of the
    heap's root) while this event is processed."""
    n = HK.shape[0]
    if n < 5:
        return
    c = 1
    for d in range(2, 5):
        if HK[d] < HK[c]:
            c = d
    nx = H[0, c]
    prefetch_row(P, nx)
    prefetch_row(I, nx)
    prefetch_row(NB, nx)


# _nrt=False: the loop allocates nothing, so it needs no reference counting of the arrays it gets;
# with it, numba wrapped every (inlined) helper call in atomic incref/decref pairs of its array
# arguments, which took a third of the run time (perf: NRT_incref/NRT_decref, N = 4096)
@njit(cache=True, _nrt=False)
def advance(t_stop, max_events, P, I, NB, head, par, ipar, rng, buf, H, HK):
    """Process events until t_stop (returns 0), the event budget (1) or a full sample buffer (2).

    Samples are taken at NEXTS, NEXTS + SDT, ... <= t_stop into ``buf``; ipar[NSAMP] counts them.
    """
    ns = 0
    cap = buf.shape[0]
    ne = 0
    while True:
        i = H[0, 0]
        t = P[i, EVT]
        while par[NEXTS] <= t and par[NEXTS] <= t_stop:   # samples before this event
            if ns >= cap:
                ipar[NSAMP] = ns
                return 2
            _sample(par[NEXTS], P, I, par, ipar, buf, ns)
            ns += 1
            par[NEXTS] += par[SDT]
        if t > t_stop:
            par[TNOW] = t_stop
            ipar[NSAMP] = ns
            return 0
        if ne >= max_events:
            par[TNOW] = t
            ipar[NSAMP] = ns
            return 1
        ne += 1
        ipar[NEVENT] += 1
        typ = I[i, EVTYPE]
        if PREFETCH:                                 # memory hints only (prefetch.py)
            _prefetch_next(P, I, NB, HK, H)
            for k in range(I[i, NN]):
                prefetch_row(P, NB[i, k])
        if typ == EV_COLL:
            j = I[i, PARTNER]
            if PREFETCH:
                for k in range(I[j, NN]):
                    prefetch_row(P, NB[j, k])
            if I[j, COUNT] != I[i, PCOUNT]:          # partner changed: re-predict i
                ipar[NINVAL] += 1
                update(i, t, P)
                predict(i, t, P, I, NB, par, ipar)
                heap_update(i, P, H, HK)
                continue
            _collide(i, j, t, P, I, par, ipar)
            predict(i, t, P, I, NB, par, ipar)
            heap_update(i, P, H, HK)
            predict(j, t, P, I, NB, par, ipar)
            heap_update(j, P, H, HK)
        elif typ == EV_NBR:
            _exit(i, t, P, I, NB, head, par, ipar)
            predict(i, t, P, I, NB, par, ipar)
            heap_update(i, P, H, HK)
        elif typ == EV_KICK:
            _kick(i, t, P, I, par, ipar, rng)
            predict(i, t, P, I, NB, par, ipar)
            heap_update(i, P, H, HK)
        else:                                        # no event at all (t = inf)
            par[TNOW] = t_stop
            ipar[NSAMP] = ns
            return 0


# ---------------------------------------------------------------- whole-system operations
@njit(cache=True)
def synchronise(t, P, I, NB, head, par, ipar, H, HK):
    """Bring every particle to time t, re-bin, rebuild all neighbour lists, re-predict everything
    and rebuild the heap."""
    n = P.shape[0]
    for i in range(n):
        update(i, t, P)
    build_cells(P, I, head, par[L_], par[CS], ipar[NCELL])
    build_all(P, I, NB, head, par, ipar)
    for i in range(n):
        predict(i, t, P, I, NB, par, ipar)
    heap_build(P, H, HK)
    par[TNOW] = t


@njit(cache=True)
def positions_at(t, P, I, L, unwrapped):
    """Positions and velocities of all particles at time t (state unchanged)."""
    n = P.shape[0]
    pos = np.empty((n, 2))
    vel = np.empty((n, 2))
    for i in range(n):
        dt = t - P[i, PT]
        pos[i, 0] = flight_x(P[i, X], P[i, VX], P[i, AX], dt)
        pos[i, 1] = flight_x(P[i, Y], P[i, VY], P[i, AY], dt)
        vel[i, 0] = flight_v(P[i, VX], P[i, AX], dt)
        vel[i, 1] = flight_v(P[i, VY], P[i, AY], dt)
        if unwrapped:
            pos[i, 0] += L * I[i, IMX]
            pos[i, 1] += L * I[i, IMY]
    return pos, vel


@njit(cache=True, inline="always")
def _overlap(i, j, pos, P, L, s):
    """(contact distance - distance) of the pair i, j (the same bits for j, i)."""
    dx = pos[i, 0] - pos[j, 0]
    dy = pos[i, 1] - pos[j, 1]
    dx -= L * np.rint(dx / L)
    dy -= L * np.rint(dy / L)
    return (P[i, R] + P[j, R]) * s - math.sqrt(dx * dx + dy * dy)


#: the cells a host disk's overlap scan pairs it with besides its own: half of the 8 around it, so
#: that each two neighbouring cells meet once (the other half meets it from their side)
_FORWARD_X = (1, -1, 0, 1)
_FORWARD_Y = (0, 1, 1, 1)


@njit(cache=True, inline="always")
def _stencil_overlap(i, worst, pos, P, I, head, nc, k, intr, L, s):
    """``worst`` raised to the largest overlap of particle i with each later particle (the intruder:
    with every other) in the cells within k cells of its own."""
    cx, cy, w, k0 = stencil(I[i, CELL], nc, k)
    for oy in range(w):
        for ox in range(w):
            j = head[((cy + k0 + oy) % nc) * nc + (cx + k0 + ox) % nc]
            while j >= 0:
                if j > i or (i == intr and j != i):
                    ov = _overlap(i, j, pos, P, L, s)
                    if ov > worst:
                        worst = ov
                j = I[j, NXT]
    return worst


@njit(cache=True)
def worst_overlap(t, P, I, head, par, ipar):
    """max over pairs of (contact distance - distance) at time t, via the cell lists (state unchanged).

    The pairs: every host disk with each other in its own and the 8 cells around it, the intruder
    with every particle within KINTR cells. Each host pair is taken once, from the cell that has
    the other one in its forward half (``_FORWARD_X``, ``_FORWARD_Y``; in its own cell from the
    lower index): half the cells a 3 x 3 scan from both sides walks, and the same maximum, bit for
    bit (a pair's value does not depend on its order). Boxes of fewer than 3 cells, or host
    stencils other than one cell, take every particle's full stencil."""
    pos, _ = positions_at(t, P, I, par[L_], False)
    n = P.shape[0]
    nc = ipar[NCELL]
    L = par[L_]
    s = par[SREF] + par[GROW] * (t - par[TREF])
    worst = -INF
    intr = ipar[INTR]
    if nc < 3 or ipar[KHOSTN] != 1 or (intr >= 0 and ipar[KINTR] < 1):
        for i in range(n):
            worst = _stencil_overlap(i, worst, pos, P, I, head, nc, ipar[KINTR] if i == intr else ipar[KHOSTN],
                                     intr, L, s)
        return worst
    for i in range(n):
        if i == intr:
            continue
        c = I[i, CELL]
        cx = c % nc
        cy = c // nc
        for q in range(5):
            cc = c if q == 0 else ((cy + _FORWARD_Y[q - 1]) % nc) * nc + (cx + _FORWARD_X[q - 1]) % nc
            j = head[cc]
            while j >= 0:
                if (q > 0 or j > i) and j != intr:
                    ov = _overlap(i, j, pos, P, L, s)
                    if ov > worst:
                        worst = ov
                j = I[j, NXT]
    if intr >= 0:  # its stencil holds every pair it forms in a host's (KINTR >= 1)
        worst = _stencil_overlap(intr, worst, pos, P, I, head, nc, ipar[KINTR], intr, L, s)
    return worst


def spatial_order(P, I, ipar) -> np.ndarray:
    """Permutation that stores particles cell by cell (intruder first): neighbours become neighbours in memory."""
    intr = int(ipar[INTR])
    key = I[:, CELL].astype(np.int64).copy()
    if intr >= 0:
        key[intr] = -1
    return np.argsort(key, kind="stable")


def reorder(t, P, I, NB, head, par, ipar, H, HK) -> None:
    """Renumber the particles in spatial order (all at time t), then re-predict everything.

    Particle identity is not observable (the intruder stays at index 0; counters, kick phases and
    TC times move with their particle), so this changes results only through round-off of the
    re-prediction, deterministically.
    """
    for i in range(P.shape[0]):
        update(i, t, P)
    perm = spatial_order(P, I, ipar)
    P[:] = P[perm]
    I[:] = I[perm]
    synchronise(t, P, I, NB, head, par, ipar, H, HK)


# ---------------------------------------------------------------- on a state dict (``layout.allocate``)
def advance_state(st: dict, t_stop: float, max_events: int, buf) -> int:
    """``advance`` on the arrays of the state ``st``."""
    return advance(t_stop, max_events, st["P"], st["I"], st["NB"], st["head"], st["par"], st["ipar"],
                   st["rng"], buf, st["H"], st["HK"])


def synchronise_state(st: dict, t: float) -> None:
    """``synchronise`` on the arrays of the state ``st``."""
    synchronise(t, st["P"], st["I"], st["NB"], st["head"], st["par"], st["ipar"], st["H"], st["HK"])


def reorder_state(st: dict) -> None:
    """``reorder`` at the state's current time."""
    reorder(st["par"][TNOW], st["P"], st["I"], st["NB"], st["head"], st["par"], st["ipar"], st["H"], st["HK"])
