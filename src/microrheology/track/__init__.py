"""The intruder's own track in a periodic box, in one package, one concept per module:

- ``track.geometry``: the tilted pull (``GOLDEN_SLOPE``), its laps and when a path comes back onto
  itself (``lap_gaps``, ``laps_before_approach``, ``approach_distance``, ``first_approach``,
  ``lap_time``, ``lap_means``, ``path_from_blocks``);
- ``track.fields``: the host fields of a map (``map_fields``);
- ``track.viscosity``: the host's viscosity from the transverse current and the screened Stokes
  (Brinkman) flow of the pull;
- ``track.study``: the track sweep's analysis (friction rows and run records).

The report's part is ``report.track`` (its table and numbers) and ``report.claims.track`` (the
claims judged on the tilted runs). The names of the first three modules are re-exported here
(``track.GOLDEN_SLOPE``, ``track.map_fields``, ...), the way their callers read them.
"""
from __future__ import annotations

from microrheology.track.fields import map_fields
from microrheology.track.geometry import (GOLDEN_SLOPE, approach_distance, first_approach, lap_gaps, lap_means,
                                          lap_time, laps_before_approach, path_from_blocks)
from microrheology.track.viscosity import (brinkman_flow, brinkman_length, current_autocorrelation, decay_rates,
                                           kinematic_viscosity)

__all__ = ["GOLDEN_SLOPE", "lap_gaps", "laps_before_approach", "approach_distance", "lap_time", "path_from_blocks",
           "first_approach", "lap_means", "map_fields", "current_autocorrelation", "decay_rates",
           "kinematic_viscosity", "brinkman_length", "brinkman_flow"]
