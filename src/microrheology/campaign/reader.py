"""The campaign as its readers see it: the one module of ``microrheology.campaign`` that the report
(``microrheology.report``), the track analysis (``microrheology.track``) and the notebooks
(``analysis/``) import (``tests/test_architecture.py`` holds them to it, and to its ``__all__``),
so that the campaign's internals can move without touching them. It lives in the campaign, beside
what it names: moving an internal and updating this list is one change in one package.

It names what they read and computes nothing of its own beyond ``cached_records``:

- the tables read back: ``read_table`` (typed rows of friction.csv, runs.csv, correlators.csv),
  ``select`` (rows at a state point, along x unless told), ``steady_state`` (a run record's verdict);
- the state point: ``StatePoint``, the main sweep's host (``PACKING_FRACTION``, ``BARE_FRICTION``),
  ``REFERENCE_RESTITUTION``, ``AXIAL_SLOPE``, ``axial`` and ``slope_of`` (a run's pull slope);
- how friction.csv combines the runs of a state point: ``combine_velocity``, and ``runs_disagree``
  (a point that failed its test because its two runs disagree);
- the plan's settings and sweeps the claims judge: the main sweep's ``RESTITUTIONS``, ``FORCES``,
  ``CORRELATOR_FORCES`` and ``FULL``; ``LARGE_FORCE``, ``DILUTE_HOST``, ``BARE_FRICTION_LARGE``, the
  small box (``SMALL_BOX_FORCE``, ``SMALL_BOX_PARTICLES``), ``CORE_SWEEPS``; ``plan`` and
  ``track_tasks`` (the tasks), ``main_sweep`` / ``main_sweep_records`` (its rows, its records);
- the cached runs: ``cached_records`` (the valid records of a list of tasks), ``in_use`` (without the
  runs that reruns superseded: those friction.csv combines);
- how far the plan is: ``plan_status``; the provenance: ``read_verification``, ``dirty_flag``.

A reader imports this module (``from microrheology.campaign import reader as campaign_data``) and
reads a setting as its attribute (``campaign_data.LARGE_FORCE``), not by name at its import, so
that a test can replace the setting here.
"""
from __future__ import annotations


from microrheology.campaign.plan import (BARE_FRICTION_LARGE, CORE_SWEEPS, CORRELATOR_FORCES, DILUTE_HOST, FORCES,
                                         FULL, LARGE_FORCE, RESTITUTIONS, SMALL_BOX_FORCE, SMALL_BOX_PARTICLES,
                                         main_sweep, main_sweep_records, plan, track_tasks)
from microrheology.campaign.point import (AXIAL_SLOPE, BARE_FRICTION, PACKING_FRACTION, REFERENCE_RESTITUTION,
                                          StatePoint, axial, slope_of)
from microrheology.campaign.rows import read_table, select
from microrheology.campaign.status import in_use, plan_status
from microrheology.campaign.tables import combine_velocity, runs_disagree, steady_state
from microrheology.campaign.tasks import cached_records
from microrheology.campaign.verify import dirty_flag, read_verification

__all__ = ["read_table", "select", "steady_state",
           "StatePoint", "PACKING_FRACTION", "BARE_FRICTION", "REFERENCE_RESTITUTION", "AXIAL_SLOPE", "axial",
           "slope_of", "combine_velocity", "runs_disagree",
           "RESTITUTIONS", "FORCES", "CORRELATOR_FORCES", "FULL", "LARGE_FORCE", "DILUTE_HOST",
           "BARE_FRICTION_LARGE", "SMALL_BOX_FORCE", "SMALL_BOX_PARTICLES", "CORE_SWEEPS",
           "plan", "track_tasks", "main_sweep", "main_sweep_records",
           "cached_records", "in_use", "plan_status", "read_verification", "dirty_flag"]


