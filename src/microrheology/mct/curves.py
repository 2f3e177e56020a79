"""Friction curves zeta(F)/zeta0 of the schematic model over many forces, one host solution reused
(the host does not depend on F); ``converged_friction_curve`` refines each point by block doubling.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from microrheology.mct.correlators import BLOCK_SIZE, DivergenceError, HostSolution, solve_host, solve_probe
from microrheology.mct.equations import ProbeEquation, check_real, check_sigma

#: the keywords ``friction_curve`` passes on (to ``solve_host``: block_size, t_max; the rest to ``solve_probe``)
CURVE_KEYWORDS = ("block_size", "t_max", "h0", "bound")


def friction_curve(sigma: float, v_A: float, forces, closure: str, formulation: str = "printed",
                   *, host: HostSolution | None = None, return_status: bool = False, **kwargs):
    """zeta/zeta0 at each force, reusing one host solution (the host does not depend on F).

    A divergent point raises DivergenceError, unless return_status=True: then the result is
    (friction, t_diverged) with friction = nan and t_diverged = the divergence time at those
    points (t_diverged = nan where the solution is fine).
    """
    forces = check_curve(sigma, v_A, forces, closure, formulation)
    unknown = sorted(set(kwargs) - set(CURVE_KEYWORDS))
    if unknown:
        raise TypeError(f"friction_curve got unexpected keyword arguments {unknown}; it takes {list(CURVE_KEYWORDS)}")
    if host is None:
        host = solve_host(sigma, **{k: kwargs.pop(k) for k in ("block_size", "t_max") if k in kwargs})
    zeta = np.empty(forces.size)
    t_div = np.full(forces.size, np.nan)
    for n, F in enumerate(forces):
        try:
            zeta[n] = solve_probe(sigma, v_A, F, closure, formulation, host=host, **kwargs).friction
        except DivergenceError as exc:
            if not return_status:
                raise
            zeta[n] = np.nan
            t_div[n] = exc.time
    return (zeta, t_div) if return_status else zeta


def check_curve(sigma, v_A, forces, closure, formulation) -> np.ndarray:
    """Every argument of a curve checked before the host is solved (``friction_curve(-0.05, 1, [1],
    'abc')`` named the closure only after 0.85 s of host solve): sigma, and the probe equation at
    each force (closure, formulation, force and v_A ranges). Returns the forces as an array."""
    forces = check_forces(forces)
    check_sigma(sigma)
    for F in forces:
        ProbeEquation.build(float(F), v_A, closure, formulation)
    return forces


def check_forces(forces) -> np.ndarray:
    """``forces`` as a non-empty 1-d float array of finite numbers (not strings)."""
    values = np.atleast_1d(np.asarray(forces, dtype=object))
    if any(isinstance(f, (str, bytes, bool, np.bool_)) for f in values.ravel()):
        raise ValueError(f"forces must be numbers, got {forces!r}")
    try:
        values = np.atleast_1d(np.asarray(forces, dtype=float))
    except (TypeError, ValueError):
        raise ValueError(f"forces must be a non-empty 1-d array of finite numbers, got {forces!r}") from None
    if values.ndim != 1 or values.size == 0 or not np.all(np.isfinite(values)):
        raise ValueError("forces must be a non-empty 1-d array of finite numbers")
    return values


@dataclass
class FrictionCurve:
    """Friction at each force, refined by block doubling (see ``converged_friction_curve``)."""

    forces: np.ndarray
    friction: np.ndarray  # nan where diverged
    velocity: np.ndarray  # nan where diverged
    diverged_at: np.ndarray  # divergence time (nan where fine)
    block_size: np.ndarray  # block size of the accepted value
    change: np.ndarray  # relative change of the last doubling (the error estimate)


def converged_friction_curve(sigma: float, v_A: float, forces, closure: str,
                             formulation: str = "printed", *, rtol: float = 1e-4,
                             block_size: int = BLOCK_SIZE, max_block_size: int = 8192,
                             hosts: dict | None = None) -> FrictionCurve:
    """friction_curve with each point refined by block doubling until it changes by < rtol.

    A point is accepted at block size N when the result at 2N differs by less than rtol
    (relative); the value at 2N is returned, and the last change is the error estimate. Where
    max_block_size is reached the last change is reported as it is (it may exceed rtol).
    A point counts as diverged only if it diverges at the finest block size tried.
    hosts: optional cache {block_size: HostSolution} shared between calls.
    """
    rtol = check_real("rtol", rtol, lo=0.0, hi=1.0, lo_open=True)
    forces = check_curve(sigma, v_A, forces, closure, formulation)
    hosts = {} if hosts is None else hosts

    def host(N):
        if N not in hosts:
            hosts[N] = solve_host(sigma, block_size=N)
        return hosts[N]

    def one(F, N):
        try:
            return solve_probe(sigma, v_A, F, closure, formulation, host=host(N)).friction, math.nan
        except DivergenceError as exc:
            return math.nan, exc.time

    n = forces.size
    res = FrictionCurve(forces, np.full(n, np.nan), np.full(n, np.nan), np.full(n, np.nan),
                        np.zeros(n, dtype=int), np.full(n, np.nan))
    for k, F in enumerate(forces):
        N = block_size
        z, td = one(F, N)
        while True:
            z2, td2 = one(F, 2 * N)
            change = abs(z2 / z - 1.0) if np.isfinite(z) and np.isfinite(z2) else math.inf
            N *= 2
            z, td = z2, td2
            if change < rtol or 2 * N > max_block_size:
                break
        res.friction[k] = z
        res.velocity[k] = F / z if np.isfinite(z) else math.nan
        res.diverged_at[k] = td
        res.block_size[k] = N
        res.change[k] = change if np.isfinite(z) else math.nan
    return res
