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

import json
import sys
from pathlib import Path

import numpy as np

from microrheology.kinetic import contact_value_jenkins_mancini
from microrheology import paths
from microrheology.paths import calibration_dir
from microrheology.provenance import (RecordError, atomic_write_json, check_writable, committed, content_hash,
                                      provenance, read_record, to_json)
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


#: the fields of a calibration record (``check_file``, through ``provenance.read_record``)
CALIBRATION_FIELDS = {"key": dict, "driving_temperature": float}


def _committed_match(path: Path, data: bytes) -> tuple[bool | None, str]:
    """(whether ``data`` is the committed content of ``path``, None if it is not committed; what it
    is compared with): git HEAD for a file under data/ in a git checkout, else data/SHA256SUMS."""
    try:
        rel = path.resolve().relative_to(paths.DATA_DIR.resolve()).as_posix()
    except ValueError:
        return None, ""
    state = committed(paths.DATA_DIR)
    return state.matches(rel, data), "what git holds at HEAD" if state.git else "data/SHA256SUMS"


def check_file(path: Path, key: dict) -> float:
    """The driving temperature of the calibration file ``path``, checked as the campaign's records
    are: a JSON object with ``CALIBRATION_FIELDS`` (``provenance.read_record``); if committed, the
    committed content (git HEAD; without git data/SHA256SUMS), else carrying a matching
    ``content_sha256`` (a user's own, or one a campaign added since the last commit); for ``key``;
    a finite T_dr > 0. Raises ValueError naming the file otherwise."""
    try:
        rec = read_record(path, CALIBRATION_FIELDS)
    except RecordError as exc:
        raise ValueError(f"calibration {exc}; delete it (it is measured again) or restore it (git checkout)") from None
    listed, against = _committed_match(path, path.read_bytes())
    if listed is not None:  # a committed calibration: git has the original
        ok, why = listed, f"differs from {against}"
        fix = "restore it (git checkout) or delete it"
    else:  # a user's own (outside git): measured again when deleted
        ok = rec.get("content_sha256") == content_hash(rec)
        why = f"matches neither {against or 'data/SHA256SUMS'} nor its content_sha256"
        fix = "delete it (it is measured again on the next run)"
    if not ok:
        raise ValueError(f"calibration {path} {why} (edited?); {fix}")
    td = rec["driving_temperature"]
    if rec["key"] != key or not np.isfinite(td) or td <= 0:
        raise ValueError(f"calibration {path} is not a calibration of {key} (key or driving_temperature)")
    return float(td)


def find(key: dict) -> tuple[float, Path] | None:
    """(T_dr, its file) of the host state point ``key`` from the committed or the user's
    calibrations (module docstring), None if neither has it."""
    for folder in (calibration_dir(), paths.user_calibration_dir()):
        path = Path(folder) / file_name(key)
        if path.exists():  # a directory in its place is a bad calibration, named (``check_file``)
            return check_file(path, key), path
    return None


def lookup(key: dict) -> float | None:
    """T_dr of the host state point ``key`` (``find``), None if no calibration has it."""
    found = find(key)
    return None if found is None else found[0]


def check_clock_at(p, td: float, path) -> None:
    """The clock bound (``limits.check_clock``) at the calibrated T_dr (the run's parameters say
    "auto", which the parameter check takes as T = 1): a calibration of T_dr = 1e300 ran into
    SimulationStuckError."""
    from dataclasses import replace

    from .limits import check_clock

    try:
        check_clock(replace(p, driving_temperature=float(td)))
    except ValueError as exc:
        raise ValueError(f"calibration {path}: its driving temperature {td:.3g} cannot be simulated ({exc}); "
                         "delete it (it is measured again) or restore it (git checkout)") from None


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
    if not refresh and (known := find(key)) is not None:
        check_clock_at(p, *known)
        return known[0]
    # where the result goes is checked before it is measured (up to a minute of host-only runs)
    if folder is None:
        folder = paths.writable_dir(paths.user_calibration_dir(), paths.USER_CALIBRATION_VARIABLE,
                                    "user calibration")
    else:
        folder = paths.writable_dir(folder, paths.CALIBRATION_VARIABLE, "calibration")
    path = check_writable(Path(folder) / file_name(key), "calibration file")
    print(f"calibration: measuring the driving temperature of {key} (up to 8 host-only runs of "
          f"{CALIBRATION_PARTICLES} disks) into {path}", file=sys.stderr, flush=True)
    rec = json.loads(to_json(_measure(p, key, host_summary)))
    rec["content_sha256"] = content_hash(rec)
    check_clock_at(p, rec["driving_temperature"], path)
    atomic_write_json(path, rec)
    return float(rec["driving_temperature"])


def _measure(p, key: dict, host_summary) -> dict:
    """The calibration record of ``p``'s host, measured (``calibrated_driving_temperature``)."""
    td = float(enskog_driving_temperature(p.packing_fraction, p.restitution, p.bare_friction, p.small_fraction))
    history = []

    def measure(td, seed, duration):
        q = SimulationParameters(packing_fraction=p.packing_fraction, restitution=p.restitution,
                                 bare_friction=p.bare_friction, driving_temperature=td, force=0.0,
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
