"""State points: the host of the paper's main sweep (Figs. 2 and 3: phi = 0.8, zeta0 = 1) and the
``StatePoint`` type, the six parameters that name one row of friction.csv.

Every sweep but ``density`` (other phi) and ``bare_friction`` (other zeta0) runs at the main host;
the sweeps (``plan``), the tables (``tables``), the correlator fits (``fit``), the claims and the
track study read it from here. The number of disks of the main sweep is ``plan.FULL.particles``.
"""
from __future__ import annotations

from typing import Mapping, NamedTuple

from microrheology.simulator.stored import stored_value, to_stored

PACKING_FRACTION = 0.8
BARE_FRICTION = 1.0
#: the restitution of the sweeps that vary something else (density, zeta0, box size, the track
#: and the dilute hosts): the paper's Fig. 2 host
REFERENCE_RESTITUTION = 0.9
#: the pull slope of a pull along x, also of the runs recorded before the tilted pull existed
#: (their parameters have no pull_slope)
AXIAL_SLOPE = 0.0


def axial(pull_slope: float) -> bool:
    """Pulled along x (the paper's geometry), not along a tilted direction: the one test of it."""
    return pull_slope == AXIAL_SLOPE


def slope_of(parameters: Mapping) -> float:
    """The pull slope of a run's parameters (``AXIAL_SLOPE`` where they lack it: along x, and the
    records made before the tilted pull existed)."""
    return parameters.get("pull_slope", AXIAL_SLOPE)


class StatePoint(NamedTuple):
    """The six parameters that name a state point (one row of friction.csv), in the table's order
    and under the table's column names.

    A tuple: it sorts and compares as the plain tuples of the same six values do.
    """

    packing_fraction: float
    restitution: float
    bare_friction: float
    force: float
    particles: int
    pull_slope: float = AXIAL_SLOPE

    @classmethod
    def of(cls, parameters: Mapping) -> "StatePoint":
        """The state point of a run's parameters (``SimulationParameters.to_dict()``); a field with
        a default (the pull slope) takes it where the parameters lack it (older records)."""
        return cls(*(stored_value(parameters, k, cls._field_defaults[k]) if k in cls._field_defaults
                     else stored_value(parameters, k) for k in cls._fields))

    @classmethod
    def of_row(cls, row: Mapping) -> "StatePoint":
        """The state point of a table row (friction.csv, runs.csv: the column names are the fields)."""
        return cls(*(row.get(k, cls._field_defaults[k]) if k in cls._field_defaults else row[k]
                     for k in cls._fields))

    def is_axial(self) -> bool:
        """Pulled along x (``axial``), not along a tilted direction."""
        return axial(self.pull_slope)

    def parameters(self) -> dict:
        """The simulator parameters of this state point as they are stored (``of``'s inverse)."""
        return to_stored(self._asdict())

    def label(self) -> str:
        """One line for people: phi 0.8 eps 0.9 zeta0 1 F 5 N 1000 (and ' tilted' off the x axis)."""
        return (f"phi {self.packing_fraction:g} eps {self.restitution:g} zeta0 {self.bare_friction:g} "
                f"F {self.force:g} N {self.particles}{'' if self.is_axial() else ' tilted'}")

