"""The driving temperature T_dr that makes the host temperature T = 1 at F_ex = 0 (the paper's unit
of time), from the Enskog energy balance and then measured, cached.

Where a calibration is looked up (``lookup``): first the committed ones (data/calibration/,
read-only for a user's runs, each checked against data/SHA256SUMS before use, or, if a campaign
added it since the checksums were written, against its own ``content_sha256``); then the user's
own (``paths.user_calibration_dir``, each checked against its ``content_sha256``). A missing
calibration is measured and written into the user's folder, or into data/calibration/ when the
full campaign asks for it (``folder``): a user's run never adds a file to data/.

``calibrated_driving_temperature(p, host_summary)`` takes the function that runs a host-only
simulation (``run._host_summary``, a run in memory), so this module does not import the run (no import
cycle).
"""
from __future__ import annotations

import hashlib
import json
import sys
from pathlib import Path

import numpy as np

from microrheology.kinetic import contact_value_jenkins_mancini
from microrheology import paths
from microrheology.paths import calibration_dir
from microrheology.provenance import atomic_write_json, content_hash, provenance, to_json
from microrheology.system import HOST_MASSES, HOST_RADII

from .parameters import SimulationParameters


def enskog_driving_temperature(packing_fraction, restitution, bare_friction, small_fraction):
    """T_dr from the Enskog energy balance 2 g (T_dr - T) = (1 - eps^2) sqrt(pi) n sigma g0 sqrt(T/m) T at T = 1.

    Mixture averages: n the host number density, sigma and g0 the composition-averaged contact
    distance and Jenkins-Mancini contact value, m the mean mass, g = zeta0/m.
    """
    xs = small_fraction
    r = np.array(HOST_RADII)
    m = np.array(HOST_MASSES)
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
            gab = contact_value_jenkins_mancini(phi, sig[a], sig[b], mean_s, mean_s2)
            mab = 2 * m[a] * m[b] / (m[a] + m[b])
            loss += x[a] * x[b] * sab * gab / np.sqrt(mab)
    mbar = np.sum(x * m)
    g = bare_friction / mbar
    return 1.0 + (1 - restitution**2) * np.sqrt(np.pi) * n * loss / (2 * g)



CALIBRATION_PARTICLES = 1024


def calibration_key(p) -> dict:
    """What the calibration depends on: the host state, not N, not the intruder or its force."""
    return {"packing_fraction": float(p.packing_fraction), "restitution": float(p.restitution),
            "bare_friction": float(p.bare_friction), "small_fraction": float(p.small_fraction),
            "kick_interval": float(p.kick_interval), "tc": float(p.tc)}


def file_name(key: dict) -> str:
    """The file name of a host state point's calibration (``calibration_key``)."""
    return "phi{packing_fraction:g}_eps{restitution:g}_zeta{bare_friction:g}_xs{small_fraction:g}" \
           "_dt{kick_interval:g}_tc{tc:g}.json".format(**key)


def calibration_file(key: dict):
    """The committed calibration file of a host state point (``calibration_key``)."""
    return calibration_dir() / file_name(key)


def _listed_digest(path: Path) -> str | None:
    """The SHA-256 that data/SHA256SUMS lists for ``path`` (None: not listed, or not under data/)."""
    try:
        rel = path.resolve().relative_to(paths.DATA_DIR.resolve()).as_posix()
    except ValueError:
        return None
    sums = paths.DATA_DIR / "SHA256SUMS"
    if not sums.is_file():
        return None
    for line in sums.read_text().splitlines():
        digest, _, name = line.partition("  ")
        if name == rel:
            return digest
    return None


def check_file(path: Path, key: dict) -> float:
    """The driving temperature of the calibration file ``path``, checked as the campaign's records
    are: listed in data/SHA256SUMS with that digest, or carrying a matching ``content_sha256``;
    for ``key``; a finite T_dr > 0. Raises ValueError naming the file otherwise."""
    data = path.read_bytes()
    listed = _listed_digest(path)
    try:
        rec = json.loads(data)
    except ValueError:
        raise ValueError(f"calibration {path} is unreadable; delete it (it is measured again) or restore "
                         "it (git checkout)") from None
    if listed is not None:  # a committed calibration: git has the original
        ok, why = hashlib.sha256(data).hexdigest() == listed, "differs from data/SHA256SUMS"
        fix = "restore it (git checkout) or delete it"
    else:  # a user's own (outside git): measured again when deleted
        ok = rec.get("content_sha256") == content_hash(rec)
        why = "matches neither data/SHA256SUMS nor its content_sha256"
        fix = "delete it (it is measured again on the next run)"
    if not ok:
        raise ValueError(f"calibration {path} {why} (edited?); {fix}")
    td = rec.get("driving_temperature")
    if rec.get("key") != key or not isinstance(td, (int, float)) or not np.isfinite(td) or td <= 0:
        raise ValueError(f"calibration {path} is not a calibration of {key} (key or driving_temperature)")
    return float(td)


def lookup(key: dict) -> float | None:
    """T_dr of the host state point ``key`` from the committed or the user's calibrations
    (module docstring), None if neither has it."""
    for folder in (calibration_dir(), paths.user_calibration_dir()):
        path = Path(folder) / file_name(key)
        if path.is_file():
            return check_file(path, key)
    return None


def calibrated_driving_temperature(p, host_summary, refresh: bool = False, folder=None) -> float:
    """T_dr such that the host temperature is 1 at F_ex = 0, looked up (``lookup``) or measured and
    written into ``folder`` (default: the user's calibration folder; the full campaign passes
    data/calibration/).

    Start from the Enskog energy balance (``enskog_driving_temperature``); with a measured T,
    hard-disk scaling of the collisional loss (~ T^{3/2} at fixed structure) gives the update
    T_dr <- 1 + (T_dr - T)/T^{3/2}. Up to 4 short host-only runs (N = 1024, 20 time units) bring
    T within 3 percent; then 4 longer runs (50 time units, fresh packings) each give an update,
    and their mean is the calibration (its standard error is recorded as ``uncertainty``:
    run-to-run scatter of T from packing to packing, ~1 percent, exceeds the in-run error).
    """
    key = calibration_key(p)
    if not refresh and (known := lookup(key)) is not None:
        return known
    path = Path(folder if folder is not None else paths.user_calibration_dir()) / file_name(key)
    print(f"calibration: measuring the driving temperature of {key} (up to 8 host-only runs of "
          f"{CALIBRATION_PARTICLES} disks) into {path}", file=sys.stderr, flush=True)
    rec = json.loads(to_json(_measure(p, key, host_summary)))
    rec["content_sha256"] = content_hash(rec)
    atomic_write_json(path, rec)
    return float(rec["driving_temperature"])


def _measure(p, key: dict, host_summary) -> dict:
    """The calibration record of ``p``'s host, measured (``calibrated_driving_temperature``)."""
    td = float(enskog_driving_temperature(p.packing_fraction, p.restitution, p.bare_friction, p.small_fraction))
    history = []

    def measure(td, seed, duration):
        q = SimulationParameters(packing_fraction=p.packing_fraction, restitution=p.restitution,
                                 bare_friction=p.bare_friction, driving_temperature=td, pulling_force=0.0,
                                 particles=CALIBRATION_PARTICLES, small_fraction=p.small_fraction, intruder=False,
                                 duration=duration, equilibration=10.0, seed=seed,
                                 kick_interval=p.kick_interval, tc=p.tc)
        s = host_summary(q)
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
    return rec
