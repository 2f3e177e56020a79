"""Random driving and bare friction: exact Ornstein-Uhlenbeck kicks, and the numba RNG.

Every particle i is kicked at its own times t = (k + u_i) dt (u_i uniform, fixed), with

    v <- v e^{-x} + c_i e_x + sqrt((T_dr/m)(1 - e^{-2x})) xi,     x = zeta0 dt / m,

the exact OU propagator of m dv = -zeta0 v dt + noise over dt for a free particle (straight
flights between kicks). The intruder's pulling force is integrated exactly by its parabolic
flights, so its kick carries no 'F/zeta0 (1 - e^{-x})' drift; instead the small correction
c = V [1 - x/2 - (1 + x/2) e^{-x}] ~ -V x^3/12 (V = F/zeta0) makes the time-averaged velocity
of a free pulled particle exactly V (without it the splitting gives V (1 + x^2/12)). Both the
kick-time velocity variance T_dr/m and the mean V are then exact for a free particle.

The RNG is xoshiro256** on a uint64[4] state that lives in the simulation state, so a
checkpoint restores it exactly; seeds are expanded with splitmix64.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

_MASK = (1 << 64) - 1


def seed_state(seed: int) -> np.ndarray:
    """xoshiro256** state from an integer seed (splitmix64 expansion)."""
    x = int(seed) & _MASK
    out = np.zeros(4, dtype=np.uint64)
    for k in range(4):
        x = (x + 0x9E3779B97F4A7C15) & _MASK
        z = x
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & _MASK
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & _MASK
        out[k] = z ^ (z >> 31)
    return out


@njit(cache=True)
def _rotl(x, k):
    return (x << np.uint64(k)) | (x >> np.uint64(64 - k))


@njit(cache=True)
def next_u64(s):
    result = _rotl(s[1] * np.uint64(5), 7) * np.uint64(9)
    t = s[1] << np.uint64(17)
    s[2] ^= s[0]
    s[3] ^= s[1]
    s[1] ^= s[2]
    s[0] ^= s[3]
    s[2] ^= t
    s[3] = _rotl(s[3], 45)
    return result


@njit(cache=True)
def uniform(s):
    """Uniform in [0, 1)."""
    return float(next_u64(s) >> np.uint64(11)) * (1.0 / 9007199254740992.0)


@njit(cache=True)
def normal_pair(s):
    """Two independent standard normals (Box-Muller)."""
    u1 = 1.0 - uniform(s)
    u2 = uniform(s)
    r = math.sqrt(-2.0 * math.log(u1))
    return r * math.cos(2.0 * math.pi * u2), r * math.sin(2.0 * math.pi * u2)


def kick_coefficients(mass, bare_friction, driving_temperature, kick_interval, accel):
    """(decay, noise, drift) per particle for the kick v <- v decay + drift e_x + noise xi."""
    mass = np.asarray(mass, dtype=float)
    if bare_friction == 0.0:
        return np.ones_like(mass), np.zeros_like(mass), np.zeros_like(mass)
    x = bare_friction * kick_interval / mass
    decay = np.exp(-x)
    noise = np.sqrt(driving_temperature / mass * -np.expm1(-2.0 * x))
    V = np.asarray(accel, dtype=float) * mass / bare_friction
    drift = V * (-np.expm1(-x) - 0.5 * x * (1.0 + decay))
    return decay, noise, drift


def enskog_driving_temperature(packing_fraction, restitution, bare_friction, small_fraction):
    """T_dr from the Enskog energy balance 2 g (T_dr - T) = (1 - eps^2) sqrt(pi) n sigma g0 sqrt(T/m) T at T = 1.

    Mixture averages: n the host number density, sigma and g0 the composition-averaged contact
    distance and Jenkins-Mancini contact value, m the mean mass, g = zeta0/m (physics.md Sec. 3).
    """
    xs = small_fraction
    r = np.array([1.0, 1.25])
    m = np.array([1.0, 25.0 / 16.0])
    x = np.array([xs, 1.0 - xs])
    phi = packing_fraction
    n = phi / (np.pi * np.sum(x * r**2))
    sig = 2 * r
    mean_s = np.sum(x * sig)
    mean_s2 = np.sum(x * sig**2)
    loss = 0.0
    for a in range(2):
        for b in range(2):
            sab = 0.5 * (sig[a] + sig[b])
            gab = 1 / (1 - phi) + 9 / 16 * phi / (1 - phi) ** 2 * (sig[a] * sig[b] / sab) * mean_s / mean_s2
            mab = 2 * m[a] * m[b] / (m[a] + m[b])
            loss += x[a] * x[b] * sab * gab / np.sqrt(mab)
    mbar = np.sum(x * m)
    g = bare_friction / mbar
    return 1.0 + (1 - restitution**2) * np.sqrt(np.pi) * n * loss / (2 * g)


# ---------------------------------------------------------------- calibration of T_dr
CALIBRATION_PARTICLES = 1024


def calibration_dir():
    import os
    from pathlib import Path

    from .provenance import _REPO_ROOT
    return Path(os.environ.get("MICRORHEOLOGY_CALIBRATION_DIR", Path(_REPO_ROOT) / "data" / "calibration"))


def calibration_key(p) -> dict:
    """What the calibration depends on: the host state, not N, not the intruder or its force."""
    return {"packing_fraction": float(p.packing_fraction), "restitution": float(p.restitution),
            "bare_friction": float(p.bare_friction), "small_fraction": float(p.small_fraction),
            "kick_interval": float(p.kick_interval), "tc": float(p.tc)}


def _calibration_file(key: dict):
    name = "phi{packing_fraction:g}_eps{restitution:g}_zeta{bare_friction:g}_xs{small_fraction:g}" \
           "_dt{kick_interval:g}_tc{tc:g}.json".format(**key)
    return calibration_dir() / name


def calibrated_driving_temperature(p, refresh: bool = False) -> float:
    """T_dr such that the host temperature is 1 at F_ex = 0, cached in data/calibration/.

    Start from the Enskog energy balance (``enskog_driving_temperature``); with a measured T,
    hard-disk scaling of the collisional loss (~ T^{3/2} at fixed structure) gives the update
    T_dr <- 1 + (T_dr - T)/T^{3/2}. Up to 4 short host-only runs (N = 1024, 20 time units) bring
    T within 3 percent; then 4 longer runs (50 time units, fresh packings) each give an update,
    and their mean is the calibration (its standard error is recorded as ``uncertainty``:
    run-to-run scatter of T from packing to packing, ~1 percent, exceeds the in-run error).
    """
    import json

    from .provenance import atomic_write_json, provenance
    from .simulation import SimulationParameters, simulate

    key = calibration_key(p)
    path = _calibration_file(key)
    if path.exists() and not refresh:
        rec = json.loads(path.read_text())
        if rec.get("key") == key:
            return float(rec["driving_temperature"])
    td = float(enskog_driving_temperature(p.packing_fraction, p.restitution, p.bare_friction, p.small_fraction))
    history = []

    def measure(td, seed, duration):
        q = SimulationParameters(packing_fraction=p.packing_fraction, restitution=p.restitution,
                                 bare_friction=p.bare_friction, driving_temperature=td, pulling_force=0.0,
                                 particles=CALIBRATION_PARTICLES, small_fraction=p.small_fraction, intruder=False,
                                 duration=duration, equilibration=10.0, seed=seed,
                                 kick_interval=p.kick_interval, tc=p.tc)
        s = simulate(q, show_progress=False).summary
        history.append({"driving_temperature": td, "temperature": s["temperature"], "duration": duration,
                        "seed": seed, "psi6": s["psi6"], "psi6_local": s["psi6_local"],
                        "tc_fraction": s["tc_fraction"], "collision_rate_per_particle":
                        s["collision_rate_per_particle"], "wall_seconds": s["wall_seconds"]})
        return s["temperature"]

    for it in range(4):
        T = measure(td, 1000 + it, 20.0)
        if abs(T - 1.0) < 0.03:
            break
        td = 1.0 + (td - T) / T**1.5
    estimates = []
    for it in range(4):
        T = measure(td, 2000 + it, 50.0)
        estimates.append(1.0 + (td - T) / T**1.5)
    est = np.array(estimates)
    final = float(est.mean())
    unc = float(est.std(ddof=1) / np.sqrt(est.size))
    temps = np.array([h["temperature"] for h in history[-4:]])
    rec = {"key": key, "driving_temperature": final, "uncertainty": unc,
           "enskog_estimate": history[0]["driving_temperature"], "final_runs_temperature_mean": float(temps.mean()),
           "final_runs_temperature_spread": float(temps.std(ddof=1)), "iterations": history,
           "psi6": float(np.mean([h["psi6"] for h in history[-4:]])),
           "psi6_local": float(np.mean([h["psi6_local"] for h in history[-4:]])),
           "tc_fraction": float(np.mean([h["tc_fraction"] for h in history[-4:]])),
           "provenance": provenance(key, calibration_particles=CALIBRATION_PARTICLES)}
    atomic_write_json(path, rec)
    return final
