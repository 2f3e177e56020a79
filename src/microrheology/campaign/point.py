"""State points: the host of the paper's main sweep (Figs. 2 and 3: phi = 0.8, zeta0 = 1) and the
``StatePoint`` type, the six parameters that name one row of friction.csv.

Every sweep but ``density`` (other phi) and ``bare_friction`` (other zeta0) runs at the main host;
the sweeps (``plan``), the correlator table (``tables``), the correlator fits (``fit``) and the
claims read it from here. The number of disks of the main sweep is ``plan.FULL.particles``.
"""
from __future__ import annotations

from typing import Mapping, NamedTuple

PACKING_FRACTION = 0.8
BARE_FRICTION = 1.0
#: the pull slope of a pull along x, also of the runs recorded before the tilted pull existed
#: (their parameters have no pull_slope)
AXIAL_SLOPE = 0.0


class StatePoint(NamedTuple):
    """The six parameters that name a state point (one row of friction.csv), in the table's order.

    A tuple: it sorts and compares as the plain tuples of the same six values do.
    """

    packing_fraction: float
    restitution: float
    bare_friction: float
    pulling_force: float
    particles: int
    pull_slope: float = AXIAL_SLOPE

    @classmethod
    def of(cls, parameters: Mapping) -> "StatePoint":
        """The state point of a run's parameters (``SimulationParameters.to_dict()``)."""
        return cls(*(parameters[k] for k in cls._fields[:-1]), parameters.get("pull_slope", AXIAL_SLOPE))

    def is_axial(self) -> bool:
        """Pulled along x (the paper's geometry), not along a tilted direction."""
        return self.pull_slope == AXIAL_SLOPE
