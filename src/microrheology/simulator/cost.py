"""What a run will cost, before it starts: CPU seconds from the campaign's measured rates, and the
disk space of its checkpoints and outputs.

The rates are those of the committed campaign (data/campaign/runs.csv: wall seconds per particle
and time unit of every cached run); a run is priced at the median rate of the runs most like it
(packing fraction, restitution, bare friction, force, N), times sqrt(F / F_measured) above the
largest measured force (the intruder's collisions and those of the resting-contact floor grow
like sqrt(F)) and sqrt(T_dr) above T_dr = 1 (collision rates grow like the thermal speed).
"""
from __future__ import annotations

import csv
import functools
import math

from microrheology import paths

from .limits import growth_time

#: seconds per particle and time unit without any measured run to go by (phi = 0.8, eps = 0.9, F = 250)
DEFAULT_RATE = 1.2e-4
NEAREST = 5


@functools.lru_cache(maxsize=1)
def measured_rates() -> tuple[tuple[float, ...], ...]:
    """(phi, eps, zeta0, F, N, seconds per particle-time unit) of every committed campaign run."""
    table = paths.DATA_DIR / "campaign" / "runs.csv"
    if not table.is_file():
        return ()
    out = []
    with open(table) as fh:
        for r in csv.DictReader(fh):
            try:
                n, t = float(r["particles"]), float(r["equilibration"]) + float(r["simulated_time"])
                out.append((float(r["packing_fraction"]), float(r["restitution"]), float(r["bare_friction"]),
                            abs(float(r["force"])), n, float(r["wall_seconds"]) / (n * t)))
            except (KeyError, ValueError, ZeroDivisionError):
                continue
    return tuple(out)


def _distance(p, row) -> float:
    phi, eps, z0, force, n, _ = row
    return (4 * abs(math.log(p.packing_fraction / phi)) + 4 * abs(p.restitution - eps)
            + abs(math.log((p.bare_friction + 0.1) / (z0 + 0.1)))
            + abs(math.log((abs(p.pulling_force) + 1) / (force + 1)))
            + 0.5 * abs(math.log(p.particles / n)))


def rate(p) -> tuple[float, str]:
    """(seconds per particle and time unit, what it is based on) for the run ``p``."""
    rows = sorted(measured_rates(), key=lambda row: _distance(p, row))[:NEAREST]
    if not rows:
        return DEFAULT_RATE, "no measured runs (data/campaign/runs.csv): a typical rate"
    rates = sorted(r[5] for r in rows)
    value = rates[len(rates) // 2]
    top = max(r[3] for r in rows)
    force = abs(p.pulling_force) if p.intruder else 0.0
    if force > top > 0:
        value *= math.sqrt(force / top)
    td = p.driving_temperature if not isinstance(p.driving_temperature, str) else 1.0
    if p.bare_friction > 0 and td > 1.0:
        value *= math.sqrt(td)
    return value, f"the campaign's measured rate at the {len(rows)} most similar runs"


def seconds(p) -> tuple[float, str]:
    """(estimated CPU seconds of the run ``p``: growth, equilibration and measurement; basis)."""
    r, basis = rate(p)
    return r * p.particles * (growth_time(p) + p.equilibration + p.duration), basis


def disk_bytes(p, memory: int) -> int:
    """Bytes a run with ``--out`` needs on disk at its peak: the checkpoint (its state arrays, at
    most ``memory``, and the lag histogram) twice (the new one is written before the old one
    goes), plus the outputs (the lag histogram again, and the correlator)."""
    lag = p.max_lag if p.max_lag else min(p.duration / 5, 1000.0)
    histogram = 16 * int(lag / p.sample_interval)
    return 2 * (memory + histogram) + histogram + (1 << 20)


def text(seconds_: float) -> str:
    """A duration for people: 45 s, 12 min, 3.4 h, 2.1 days."""
    if seconds_ < 90:
        return f"{seconds_:.0f} s"
    if seconds_ < 5400:
        return f"{seconds_ / 60:.0f} min"
    if seconds_ < 2 * 86400:
        return f"{seconds_ / 3600:.1f} h"
    return f"{seconds_ / 86400:.1f} days"
