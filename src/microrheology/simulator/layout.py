"""Memory layout of the simulator state: every quantity lives in a few numpy arrays.

The numba kernels address columns by the integer constants below, so a checkpoint is the
set of arrays plus the RNG state (see ``setup.py``, ``run.py``). Units: R_s = m_s = 1, and T = 1 at
F_ex = 0 defines the unit of time.

``P`` (float64, N x NP): one row per particle
    X, Y      position at the particle's own time PT (lazy update), wrapped into [0, L) at every
              neighbour-list rebuild (so at most SKIN outside it)
    VX, VY    velocity at PT
    PT        time of the last update of this particle
    AX        constant acceleration along x (F_ex e_F,x / m_0 for the intruder, else 0)
    R, M      radius at full size and mass
    LASTC     time of the last collision (TC model)
    KNEXT     time of the next kick (inf without driving)
    EVT       time of the scheduled event (the heap key)
    KDEC, KNOI         kick coefficients: v <- v KDEC + KNOI xi (+ par[KDRIX, KDRIY] for the intruder)
    AY        constant acceleration along y (F_ex e_F,y / m_0 for the intruder pulled along a tilted
              direction e_F, else 0; outside the first cache line: pair tests read it only for
              the intruder, ``events._pair_time``)
    NCX, NCY  centre of the particle's neighbourhood (a square of half side SKIN that it stays in
              until its next neighbour-list rebuild)
``I`` (int64, N x NI): one row per particle
    COUNT     number of velocity changes (collisions and kicks): validity counter
    CELL, NXT, PRV     cell of the neighbourhood centre and doubly linked cell list
    EVTYPE, PARTNER, PCOUNT   scheduled event: type, partner, partner's COUNT at prediction time
    NN        number of neighbours, listed in NB[i, :NN]
    IMX, IMY  periodic image counters (unwrapped position = X + IMX L)
    LASTI     when the particle last collided with the intruder: 1 + ceil(t * STAMPS_PER_TIME),
              0 = not since the dynamics started (``events._partner_sample``)
``par`` (float64) scalar parameters and running accumulators (among them, over the intruder's
collision partners just before each collision: PSM sum of m, PSMVX and PSMVY of m v, PSMV2 of
m |v|^2; FSM, FSMVX, FSMVY, FSMV2 the same over the "fresh" partners only, those the intruder has
not hit within the last FRESH_DT time units, counted in ipar[NFRESH]; KDRIX, KDRIY the drift
correction of the intruder's kick, ``forcing.kick_coefficients``), ``ipar`` (int64) integers
and counters, ``NB`` (int32, N x MAXNB) the symmetric neighbour lists (``neighbours.py``),
``rng`` (uint64[4]) xoshiro256** state; ``H`` (int64, 2 x N) and ``HK`` (float64, N) the
4-ary heap of event times (``heap.py``): HK[k] key in slot k, H[0, k] its particle, H[1, i] the
slot of i.

Sample buffer (float64, SAMPLE_CAPACITY x NSCOL), filled by ``events.advance`` every SDT:
    S_T time, S_X S_Y the intruder's unwrapped position, S_KHOST host kinetic energy, S_KINT its
    time integral, S_NCOLL collisions so far, S_VX S_VY the intruder's velocity.
Block rows (``Run.obs["blocks"]``, one per block of ``block_time``): B_VX B_VY the intruder's
mean velocity, B_TEMP the host kinetic energy averaged over the block, B_RATE collisions per
time unit, B_KHOST the host kinetic energy at the block end, B_NCOLL collisions since the start.
"""
from __future__ import annotations

import numpy as np

# --- P columns
X, Y, VX, VY, PT, AX, R, M, LASTC, KNEXT, EVT, KDEC, KNOI, AY, NCX, NCY = range(16)
NP = 16  # 128-byte rows, the hot columns X..R (pair tests) in one cache line
# --- I columns
COUNT, CELL, NXT, PRV, EVTYPE, PARTNER, PCOUNT, NN, IMX, IMY, LASTI = range(11)
NI = 16  # padded to 128-byte rows

# --- event types
EV_NONE, EV_COLL, EV_NBR, EV_KICK = 0, 1, 2, 3

# --- par entries (float64)
(L_, CS, EPS, TC, KDT, SREF, TREF, GROW, TNOW, NEXTS, SDT,
 VIRIAL, ELOST, EKICK, KHOST, KINT, TKL, MAXOV, MINB, SKIN,
 PSM, PSMVX, PSMVY, PSMV2, FRESH_DT, FSM, FSMVX, FSMVY, FSMV2, KDRIX, KDRIY) = range(31)
NPAR = 31
# --- ipar entries (int64)
(NCELL, INTR, KINTR, NSAMP, NCOLL, NKICK, NREBUILD, NINVAL, NTC, NEVENT,
 NCOLL_INTR, KHOSTN, NFLOOR, NFRESH) = range(14)
NIPAR = 14
#: resolution of the LASTI time stamps (1/1024 of a time unit)
STAMPS_PER_TIME = 1024.0

# --- sample buffer columns
S_T, S_X, S_Y, S_KHOST, S_KINT, S_NCOLL, S_VX, S_VY = range(8)
NSCOL = 8
# --- block columns
B_VX, B_VY, B_TEMP, B_RATE, B_KHOST, B_NCOLL = range(6)
NBCOL = 6


#: neighbourhood half side SKIN (units R_s) of a dense fluid, also the default of a state built by
#: hand; ``run.neighbour_skin`` widens it for dilute gases
SKIN_DENSE = 0.3


#: cache-line size (bytes): P and I start on a line, so that each 128-byte row is two whole lines
#: and a pair test reads the hot columns X..R of a neighbour from one line (numpy's large arrays
#: start 16 bytes into a page: every row then straddled three lines and X..R two)
LINE = 64
#: HK starts this many bytes before a line, so that the four children 4k+1..4k+4 of every heap slot
#: (32 bytes) share one line: HK[1] starts a line
HEAP_OFFSET = LINE - 8


def aligned(a: np.ndarray, offset: int = 0) -> np.ndarray:
    """A C-contiguous copy of ``a`` whose data start ``offset`` bytes after a multiple of LINE bytes
    (a view into a slightly larger buffer; the same values and shape, only the address differs)."""
    a = np.asarray(a)
    buf = np.empty(a.nbytes + 2 * LINE, dtype=np.uint8)
    start = (offset - buf.ctypes.data) % LINE
    out = buf[start:start + a.nbytes].view(a.dtype).reshape(a.shape)
    out[...] = a
    return out


def allocate(n: int, ncell: int, max_neighbours: int | None = None) -> dict[str, np.ndarray]:
    """Zeroed state arrays for ``n`` particles, ``ncell`` x ``ncell`` cells and neighbour lists of
    ``max_neighbours`` entries (default: n - 1, always enough); P, I and the heap cache-aligned."""
    maxnb = max(1, n - 1) if max_neighbours is None else max(1, min(int(max_neighbours), n - 1))
    P = aligned(np.zeros((n, NP)))
    I = aligned(np.zeros((n, NI), dtype=np.int64))
    P[:, KNEXT] = np.inf
    P[:, EVT] = np.inf
    P[:, LASTC] = -np.inf
    P[:, KDEC] = 1.0
    par = np.zeros(NPAR)
    par[SKIN] = SKIN_DENSE
    return {
        "P": P,
        "I": I,
        "head": -np.ones(ncell * ncell, dtype=np.int64),
        "NB": np.zeros((n, maxnb), dtype=np.int32),
        "par": par,
        "ipar": np.zeros(NIPAR, dtype=np.int64),
        "rng": np.zeros(4, dtype=np.uint64),
        "H": aligned(np.zeros((2, n), dtype=np.int64)),
        "HK": aligned(np.full(n, np.inf), HEAP_OFFSET),
    }
