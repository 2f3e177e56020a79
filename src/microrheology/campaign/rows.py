"""The campaign tables' columns and their typed rows, read back: ``read_table`` gives a
``FrictionRow``, ``RunRow`` or ``CorrelatorRow`` per line (chosen by the header), ``select`` picks
rows by their columns. The state point's columns are ``point.StatePoint``'s fields.
"""
from __future__ import annotations

import dataclasses
import math
from typing import Sequence

from microrheology.campaign.point import AXIAL_SLOPE, StatePoint
from microrheology.provenance import read_csv_table
from microrheology.simulator import measurements

#: friction.csv: the state point, the friction combined over its runs and the host's drift (name ->
#: cell type); then the columns the measurements declare (``simulator.measurements``: stationarity,
#: partners, ...). Every column is a float unless listed in _TYPES.
_TYPES = {"particles": int, "seeds": str, "key": str, "seed": int, "stationary": bool, "superseded": bool,
          "seed_dof": int}
BASE_COLUMNS = ["packing_fraction", "restitution", "bare_friction", "force", "friction", "friction_error",
                "intruder_velocity", "intruder_velocity_error", "temperature", "driving_temperature",
                "particles", "simulated_time", "seeds", "tc_fraction", "max_overlap",
                "host_velocity", "friction_host_frame", "friction_host_frame_error", "pull_slope"]
#: the state point's combined stationarity test (``point_stationarity``) and the chi^2 of its runs'
#: velocities with its degrees of freedom (``seed_agreement``; two runs must agree); ``stationary``
#: then means every run passes and so does the point
POINT_STATIONARITY_COLUMNS = ["stationarity_combined_z", "stationarity_mean_z", "seed_chi2", "seed_dof"]
FRICTION_COLUMNS = BASE_COLUMNS + [c.name for c in measurements.columns()] + POINT_STATIONARITY_COLUMNS
#: one row per cached run (runs.csv): its state point, seed, friction and stationarity
RUN_COLUMNS = ["key", "packing_fraction", "restitution", "bare_friction", "force", "particles", "pull_slope",
               "seed", "equilibration", "simulated_time", "friction", "friction_error", "friction_first_half",
               "friction_second_half", "stationarity_z", "stationary", "velocity_trend_over_run",
               "velocity_trend_z", "intruder_velocity_perpendicular", "intruder_velocity_perpendicular_error",
               "intruder_velocity_error", "temperature",
               "box_side", "wall_seconds", "superseded"]
CORRELATOR_COLUMNS = ["packing_fraction", "restitution", "force", "particles", "qx", "qy", "time",
                      "re_phi_s", "im_phi_s", "seeds"]


class _Row:
    """Read access by name as well (``row["force"]``, ``row.get``), for code written against dict rows."""

    __slots__ = ()

    def __getitem__(self, name: str):
        try:
            return getattr(self, name)
        except AttributeError:
            raise KeyError(name) from None

    def get(self, name: str, default=None):
        return getattr(self, name, default)

    def keys(self) -> list[str]:
        return [f.name for f in dataclasses.fields(self)]


def _row_type(name: str, columns: Sequence[str], types: dict[str, type], doc: str) -> type:
    fields = [(c, types.get(c, _TYPES.get(c, float))) for c in columns]
    return dataclasses.make_dataclass(name, fields, bases=(_Row,), frozen=True, slots=True, namespace={"__doc__": doc})


#: one row of friction.csv, typed (floats, particles int, seeds str, stationary bool or None)
FrictionRow = _row_type("FrictionRow", FRICTION_COLUMNS, {c.name: c.type for c in measurements.columns()},
                        "One state point of friction.csv (``FRICTION_COLUMNS``), read by ``read_table``.")
#: one row of runs.csv
RunRow = _row_type("RunRow", RUN_COLUMNS, {}, "One run of runs.csv (``RUN_COLUMNS``), read by ``read_table``.")
#: one row of correlators.csv (seeds: the number of runs averaged)
CorrelatorRow = _row_type("CorrelatorRow", CORRELATOR_COLUMNS, {"seeds": int},
                          "One lag of one wave vector of correlators.csv, read by ``read_table``.")
ROW_TYPES = (FrictionRow, RunRow, CorrelatorRow)


def read_table(path) -> list:
    """The typed rows (``FrictionRow``, ``RunRow`` or ``CorrelatorRow``, chosen by the header) of a
    campaign table, read by ``provenance.read_csv_table``: a file that is no text, a CSV with
    another header, a row with too few or too many cells, a cell that is not of its column's type
    is a ValueError in one line naming the file, the line and the column."""
    kinds = {tuple(f.name for f in dataclasses.fields(t)): t for t in ROW_TYPES}

    def pick(header):
        kind = kinds.get(tuple(header))
        return None if kind is None else {f.name: f.type for f in dataclasses.fields(kind)}

    header, rows = read_csv_table(path, pick, "a campaign table (its header matches none of friction.csv, "
                                              "runs.csv, correlators.csv)")
    kind = kinds[tuple(header)]
    return [kind(**row) for row in rows]


def select(rows: Sequence, pull_slope: float | None = AXIAL_SLOPE, **match) -> list:
    """The rows whose columns equal ``match`` (floats compared with isclose), sorted by force; only
    the pull along x (``point.AXIAL_SLOPE``) unless ``pull_slope`` is given (None: any direction).
    A state-point column a row lacks (an older row's pull slope) reads as ``StatePoint``'s default."""
    if pull_slope is not None:
        match["pull_slope"] = pull_slope

    def same(v, want):
        return math.isclose(v, want) if isinstance(v, float) else v == want

    defaults = StatePoint._field_defaults
    return sorted((r for r in rows if all(same(r.get(k, defaults.get(k)), v) for k, v in match.items())),
                  key=lambda r: r["force"])
