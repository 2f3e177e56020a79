"""What a run will cost, before it starts: CPU seconds from the campaign's measured rates, and the
disk space of its checkpoints and outputs.

The rates are those of the committed campaign (data/campaign/runs.csv, read by the package's
one table reader: wall seconds per particle and simulated time unit of every cached
run, the growth of the packing included). A run is priced at the lowest rate of the ``NEAREST``
runs most like it (packing fraction, restitution, bare friction, force, N), times sqrt(F /
F_measured) above the largest measured force (the intruder's collisions and those of the
resting-contact floor grow like sqrt(F)) and sqrt(T_dr) above T_dr = 1 (collision rates grow like
the thermal speed).

Why the lowest, not the median: a run's wall seconds are its CPU seconds stretched by whatever
shared the machine (the campaign runs two workers on two cores beside other jobs) and by the
engine that made it (older engines were slower); both only ever make a run slower. Measured
against the CPU seconds of six runs of today's engine (default N 1000 unless said; at a load of
8 on 2 cores): the README's ``simulate`` example (phi 0.8, eps 0.9, F 250, 200 time units) took
11.1 s (two runs: 10.6, 11.6); eps 0.7 F 2 (100 t.u.) 6.6 s; phi 0.2 F 1000 N 4000 (50 t.u.)
9.5 s; F 20 N 4000 (50 t.u.) 19.2 s; phi 0.05 F 1000 (200 t.u.) 4.8 s; eps 0.1 F 50 (50 t.u.)
11.7 s. The median of the five most similar runs, with the growth counted twice (in the rate's
wall seconds and again in the time priced), gave 3.98, 0.80, 1.47, 1.96, 1.42 and 2.44 times
those (geometric mean 1.8x); the lowest of the ten most similar, the growth counted once, gives
1.25, 0.72, 0.81, 0.63, 0.78 and 1.46 (0.90x).
"""
from __future__ import annotations

import functools
import math

from microrheology import paths
from microrheology.provenance import read_csv_table

from .limits import growth_time

#: seconds per particle and time unit without any measured run to go by (phi = 0.8, eps = 0.9,
#: F = 250: the README example's CPU seconds, 11.1 s, over N (growth + equilibration + duration))
DEFAULT_RATE = 3.5e-5
#: how many of the most similar committed runs a run is priced from (their lowest rate)
NEAREST = 10


#: the columns of runs.csv (``campaign.tables.RUN_COLUMNS``) a rate is made of, with their types
RATE_COLUMNS = {"packing_fraction": float, "restitution": float, "bare_friction": float, "force": float,
                "particles": int, "equilibration": float, "simulated_time": float, "wall_seconds": float}


@functools.lru_cache(maxsize=1)
def measured_rates() -> tuple[tuple[float, ...], ...]:
    """(phi, eps, zeta0, F, N, seconds per particle-time unit) of every committed campaign run;
    the time units are the growth of its packing (at the default growth rate, the campaign's),
    the equilibration and the measurement, as ``seconds`` counts them. runs.csv is read by the
    package's one table reader (``provenance.read_csv_table``, which ``campaign.tables.read_table``
    uses too; the simulator cannot import the campaign, which imports it): a table that cannot be
    read is a ValueError naming it and what is wrong."""
    from .parameters import SimulationParameters

    if not paths.RUNS_TABLE.is_file():
        return ()
    _, rows = read_csv_table(paths.RUNS_TABLE, lambda header: RATE_COLUMNS if set(RATE_COLUMNS) <= set(header)
                             else None, "the campaign's runs.csv (a column a rate needs is missing)")
    out = []
    for r in rows:
        try:
            growth = growth_time(SimulationParameters(packing_fraction=r["packing_fraction"], particles=r["particles"]))
        except ValueError:  # a packing fraction the simulator refuses now: no rate of a run it can make
            continue
        units = r["particles"] * (growth + r["equilibration"] + r["simulated_time"])
        if units > 0 and math.isfinite(r["wall_seconds"]):
            out.append((r["packing_fraction"], r["restitution"], r["bare_friction"], abs(r["force"]),
                        float(r["particles"]), r["wall_seconds"] / units))
    return tuple(out)


def _distance(p, row) -> float:
    phi, eps, z0, force, n, _ = row
    return (4 * abs(math.log(p.packing_fraction / phi)) + 4 * abs(p.restitution - eps)
            + abs(math.log((p.bare_friction + 0.1) / (z0 + 0.1)))
            + abs(math.log((abs(p.pulling_force) + 1) / (force + 1)))
            + 0.5 * abs(math.log(p.particles / n)))


def rate(p) -> tuple[float, str]:
    """(seconds per particle and time unit, what it is based on) for the run ``p``.

    Runs at the target's own bare friction go first where the campaign has any: a lower bare
    friction lets the pulled intruder heat the host (T = 7.8 at zeta0 = 0.25, F = 5000, N = 16000,
    against 5.7 at zeta0 = 0.5) and costs several times more per time unit (61 against 7.9 s per
    time unit there), which the distance alone, weighing all five parameters, priced at the cheapest
    neighbour of another bare friction."""
    measured = measured_rates()
    same = [row for row in measured if math.isclose(row[2], p.bare_friction)]
    rows = sorted(same or measured, key=lambda row: _distance(p, row))[:NEAREST]
    if not rows:
        return DEFAULT_RATE, "no measured runs (data/campaign/runs.csv): a typical rate"
    value = min(r[5] for r in rows)  # the least stretched by load and older engines (module docstring)
    top = max(r[3] for r in rows)
    force = abs(p.pulling_force) if p.intruder else 0.0
    if force > top > 0:
        value *= math.sqrt(force / top)
    td = p.driving_temperature if not isinstance(p.driving_temperature, str) else 1.0
    if p.bare_friction > 0 and td > 1.0:
        value *= math.sqrt(td)
    where = "at its bare friction" if same else "(none at its bare friction: may be low)"
    return value, f"the lowest of the campaign's measured rates at the {len(rows)} most similar runs {where}"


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
