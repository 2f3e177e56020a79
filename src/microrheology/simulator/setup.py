"""The set-up of a run: the box and its neighbour-list skin, random insertion at low density with
Maxwellian velocities (``initial_state``), the memory it needs, and the switch to the full dynamics
after the growth (``start_dynamics``: restitution, TC, driving, the pull).

Units: R_s = m_s = 1, time such that the host temperature is T = 1 at F_ex = 0.
"""
from __future__ import annotations

import math
import numpy as np

from microrheology.system import M_BIG, R_BIG, R_INTRUDER, R_SMALL, box_side, composition

from . import cost, layout as S
from .cells import cell_geometry
from .events import synchronise_state
from .forcing import intruder_acceleration, kick_coefficients
from .neighbours import max_neighbours
from .packing import INSERTION_PACKING, random_insertion
from .parameters import SimulationParameters
from .rng import normal_rows, seed_state, uniform

#: neighbourhood half side h (units R_s) of the neighbour lists, an engine setting, not a model
#: parameter (results change only through round-off): h = max(SKIN_DENSE, SKIN_FREE x free
#: spacing), the free spacing 1/sqrt(n) - 2 <R> between the host disks (n = number density), so
#: dense fluids get short lists and dilute gases, whose disks fly far, rare rebuilds.
SKIN_DENSE = S.SKIN_DENSE
SKIN_FREE = 0.5


def neighbour_skin(radii: np.ndarray, L: float) -> float:
    """Neighbourhood half side h for this composition and box (see SKIN_DENSE), at most
    0.45 (L/2 - largest contact distance), so that the minimum image of two neighbourhood
    centres is the image in which their disks can touch."""
    top = float(np.sum(np.sort(radii)[-2:])) if radii.size >= 2 else 2.0 * float(radii.max())
    return min(_free_skin(radii.size, float(np.mean(radii)), L), 0.45 * (0.5 * L - top))


def _free_skin(count: int, mean_radius: float, L: float) -> float:
    free = max(0.0, 1.0 / math.sqrt(count / L**2) - 2.0 * mean_radius)
    return max(SKIN_DENSE, SKIN_FREE * free)


def memory_estimate(p: SimulationParameters) -> int:
    """Bytes a run of ``p`` needs at its peak, computed from the particle counts alone (nothing of
    size N is allocated): the arrays of ``layout.allocate`` sized as ``initial_state`` sizes them
    (P and I rows of 128 bytes, neighbour lists of ``max_neighbours`` int32, heap). An upper bound:
    at phi = 0.8 it is 740 bytes per particle, and a run of N = 2e5 (with checkpoints) peaked at
    550 bytes per particle above the interpreter's own memory (the neighbour lists are never full)."""
    n = int(p.particles)
    nhost = n - (1 if p.intruder else 0)
    nsmall = int(round(p.small_fraction * nhost))
    counts = {R_SMALL: nsmall, R_BIG: nhost - nsmall, R_INTRUDER: 1 if p.intruder else 0}
    present = [r for r, c in counts.items() if c > 0]
    sum_r2 = sum(c * r * r for r, c in counts.items())
    L = math.sqrt(math.pi * sum_r2 / p.packing_fraction)
    skin = _free_skin(n, sum(c * r for r, c in counts.items()) / n, L)  # no cap: an upper bound
    s0 = math.sqrt(min(p.packing_fraction, INSERTION_PACKING) / p.packing_fraction)
    hmax = max([r for r in present if r != R_INTRUDER] or present)
    ncell, _ = cell_geometry(L, 2 * hmax + 2 * skin)
    maxnb = max(1, min(max_neighbours(max(present), max(present), min(present), skin, s0), n - 1))
    state = n * (S.NP * 8 + S.NI * 8 + 4 * maxnb + 2 * 8 + 8) + ncell * ncell * 8
    return int(state)


def check_memory(p: SimulationParameters) -> None:
    """Refuse a run that cannot fit into this machine's available memory (instead of an
    allocation traceback, perhaps after a calibration)."""
    import psutil

    need, have = memory_estimate(p), psutil.virtual_memory().available
    if need > have:
        fit = int(p.particles * have / need)
        raise ValueError(f"particles: {p.particles} disks need about {need / 2**30:.3g} GiB, more than the "
                         f"{have / 2**30:.3g} GiB available on this machine; use at most about {fit}")


def initial_state(p: SimulationParameters, report=None) -> dict[str, np.ndarray]:
    """Random insertion at low density, Maxwellian velocities at T = 1, growth set up (not run);
    ``report`` (a loud run's ``outputs.SetupProgress``) prints progress lines through the insertion."""
    radii, masses, intr = composition(p)
    n = radii.size
    L = box_side(p, radii)
    host = radii if intr < 0 else radii[1:]
    hmax = host.max() if host.size else radii.max()
    if L <= 2 * (2 * radii.max()):  # also a lone intruder (parameters.min_particles)
        raise ValueError(f"particles: {p.particles} disks give a box L = {L:.3g} smaller than twice the largest "
                         "contact distance; use more particles")
    phi0 = min(p.packing_fraction, INSERTION_PACKING)
    s0 = math.sqrt(phi0 / p.packing_fraction)
    skin = neighbour_skin(radii, L)
    ncell, cs = cell_geometry(L, 2 * hmax + 2 * skin)
    maxnb = max_neighbours(float(radii.max()), float(radii.max()), float(radii.min()), skin, s0)
    st = S.allocate(n, ncell, maxnb)
    P, par, ipar = st["P"], st["par"], st["ipar"]
    st["rng"][:] = seed_state(p.seed)
    pos, ok = random_insertion(radii * s0, L, st["rng"], 100000, report=report)
    if not ok:
        raise ValueError("packing_fraction: random insertion failed")
    P[:, S.X] = pos[:, 0]
    P[:, S.Y] = pos[:, 1]
    P[:, S.R] = radii
    P[:, S.M] = masses
    vel = normal_rows(st["rng"], n)  # Maxwellian from the numba RNG (deterministic, checkpointable)
    vel /= np.sqrt(masses)[:, None]
    P[:, S.VX] = vel[:, 0]
    P[:, S.VY] = vel[:, 1]
    rescale(P, intr, 1.0)
    par[S.L_] = L
    par[S.CS] = cs
    par[S.SKIN] = skin
    par[S.EPS] = 1.0
    par[S.KDT] = p.kick_interval
    par[S.SREF] = s0
    par[S.GROW] = p.growth_rate if s0 < 1.0 else 0.0
    par[S.NEXTS] = math.inf
    par[S.SDT] = p.sample_interval
    par[S.MAXOV] = -math.inf
    ipar[S.NCELL] = ncell
    ipar[S.INTR] = intr
    ipar[S.KINTR] = int(math.ceil((R_INTRUDER + hmax + 2 * skin) / cs)) if intr >= 0 else 1
    ipar[S.KHOSTN] = int(math.ceil((2 * hmax + 2 * skin) / cs))
    if report is not None:
        report.note(f"simulate: {n} disks placed in {cost.text(report.elapsed())}; building the neighbour lists "
                    "and the event queue")
    synchronise_state(st, 0.0)
    return st




def rescale(P, intr, T):
    """Remove the total momentum (N > 1) and rescale velocities to kinetic temperature T."""
    n = P.shape[0]
    m = P[:, S.M]
    if n > 1:
        vcm = (m[:, None] * P[:, S.VX:S.VY + 1]).sum(0) / m.sum()
        P[:, S.VX:S.VY + 1] -= vcm
    k = 0.5 * np.sum(m * (P[:, S.VX] ** 2 + P[:, S.VY] ** 2))
    if k > 0:
        P[:, S.VX:S.VY + 1] *= math.sqrt(T * n / k)


def _host_kinetic(P, intr):
    k = 0.5 * P[:, S.M] * (P[:, S.VX] ** 2 + P[:, S.VY] ** 2)
    if intr >= 0:
        k[intr] = 0.0
    return float(k.sum())


def start_dynamics(p: SimulationParameters, st: dict, driving_temperature: float) -> None:
    """After growth: shift time to 0, switch on restitution, TC, driving and the pulling force."""
    P, I, par, ipar = st["P"], st["I"], st["par"], st["ipar"]
    t = par[S.TNOW]
    synchronise_state(st, t)
    P[:, S.PT] = 0.0
    par[S.SREF], par[S.GROW], par[S.TREF] = 1.0, 0.0, 0.0
    intr = ipar[S.INTR]
    rescale(P, intr, 1.0)
    par[S.EPS] = p.restitution
    par[S.TC] = p.tc
    par[S.MINB] = p.min_bounce
    ax, ay = intruder_acceleration(P.shape[0], intr, p.force, p.pull_slope)
    P[:, S.AX] = ax
    P[:, S.AY] = ay
    P[:, S.LASTC] = -math.inf
    I[:, S.LASTI] = 0
    par[S.FRESH_DT] = fresh_time(p.bare_friction)
    if p.bare_friction > 0:
        dec, noi, drx = kick_coefficients(P[:, S.M], p.bare_friction, driving_temperature, p.kick_interval, ax)
        dry = kick_coefficients(P[:, S.M], p.bare_friction, driving_temperature, p.kick_interval, ay)[2]
        P[:, S.KDEC], P[:, S.KNOI] = dec, noi
        if intr >= 0:  # only the intruder's drift is non-zero
            par[S.KDRIX], par[S.KDRIY] = drx[intr], dry[intr]
        P[:, S.KNEXT] = np.array([uniform(st["rng"]) for _ in range(P.shape[0])]) * p.kick_interval
    else:
        P[:, S.KNEXT] = math.inf
    par[S.KHOST] = _host_kinetic(P, intr)
    par[S.KINT] = 0.0
    par[S.TKL] = 0.0
    synchronise_state(st, 0.0)




#: a collision partner is "fresh" if the intruder has not hit it within the last
#: FRESH_RELAXATIONS velocity relaxation times m_b / zeta0 of the heavier host disk: by then the
#: bare friction has taken all but e^-16 ~ 1e-7 of the kinetic energy it gave it (free flight)
FRESH_RELAXATIONS = 8.0


def fresh_time(bare_friction: float) -> float:
    """FRESH_DT: the time after which a disk the intruder hit counts as fresh again (inf without
    bare friction: then a disk is fresh only at its first hit)."""
    return FRESH_RELAXATIONS * M_BIG / bare_friction if bare_friction > 0 else math.inf
