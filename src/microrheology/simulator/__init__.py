"""The event-driven simulator of the paper's Eq. (1): 2D bidisperse inelastic hard disks with bare
friction and random driving, one intruder pulled by a constant force (numba kernels).

One file per concept: ``parameters`` (inputs), ``stored`` (the names they are stored under),
``layout`` (state columns), ``rng``, ``forcing`` (pull, bare friction, driving kicks), ``flights``
(motion between events), ``collisions`` (contact times, collision rule), ``cells`` and
``neighbours`` (who can collide), ``heap`` (event queue), ``events`` (prediction, event actions, the
loop), ``packing`` (initial configurations), ``observables``, ``setup`` (insertion, memory, the
start of the dynamics), ``run`` (the stage machine ``Run``, a run in memory), ``outputs`` (files,
checkpoints, progress), ``simulation`` (``simulate``), ``fingerprint`` (the golden runs run now),
``golden`` (their digests), ``results`` (summary and arrays), ``calibration`` (T_dr for T = 1),
``prefetch`` (memory hints), ``version``.
"""
from .parameters import SimulationParameters
from .run import SimulationStuckError
from .simulation import SimulationResult, simulate
from .version import SIMULATOR_VERSION

__all__ = ["SimulationParameters", "SimulationResult", "SimulationStuckError", "simulate", "SIMULATOR_VERSION"]
