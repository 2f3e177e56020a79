"""What a run measures: one unit per observable, the run and ``results.reduce`` loop over them.

A *measurement* (``Measurement``) declares in one module everything of one observable:
  * ``keys``: its entries of ``Run.obs`` (numpy arrays, checkpointed with the run as ``obs_<key>``),
    set up by ``begin`` when the measurement stage starts;
  * ``samples``: what it does with each batch of the event loop's samples (every SDT: the intruder's
    position and velocity, the host's kinetic energy; ``layout.S_*``);
  * ``chunk_end``: what it does with the configuration at the end of each measurement chunk;
  * ``reduce``: its summary entries and arrays when the run is done;
  * ``columns``: its columns of friction.csv, each with how the runs of a state point combine.
An ``optional`` measurement is made only when the run names it in ``SimulationParameters.measure``
(the maps, the transverse current).

``backfill`` computes its summary entries for a run cached before the measurement had them, from
the run's stored arrays (``campaign.tables.complete``), so its friction.csv columns cover old runs too.

Where numba forces a shape, the unit keeps it: an observable accumulated per collision inside the
event loop (the collision partners) has its slots in ``layout`` (par entries) and its kernel in
``events`` (``_partner_sample``), and its unit here snapshots and reduces those slots.

Adding an observable: a module here with its ``Measurement`` and an entry in ``REGISTRY`` (the
order of the summary and of the friction.csv columns), plus its test.
"""
from __future__ import annotations

from .base import Column, Measurement, weighted_mean
from .ahead import Ahead
from .correlator import Correlator
from .laps import Laps
from .current import TransverseCurrent
from .maps import Maps
from .motion import Motion
from .order import Order
from .overlap import Overlap
from .partners import Partners
from .sampled_velocity import SampledVelocity

#: every measurement, in the order of the summary and of the friction.csv columns they declare
REGISTRY: tuple[Measurement, ...] = (Motion(), Correlator(), SampledVelocity(), Partners(), Ahead(), Order(),
                                     Overlap(), Laps(), Maps(), TransverseCurrent())


#: the names of the optional measurements (``SimulationParameters.measure``)
OPTIONAL = tuple(m.name for m in REGISTRY if m.optional)


def active(p) -> list[Measurement]:
    """The measurements a run of parameters ``p`` makes."""
    return [m for m in REGISTRY if m.enabled(p)]


def columns() -> list[Column]:
    """The friction.csv columns the measurements declare, in registry order."""
    return [c for m in REGISTRY for c in m.columns]


__all__ = ["Column", "Measurement", "OPTIONAL", "REGISTRY", "active", "columns", "weighted_mean"]
