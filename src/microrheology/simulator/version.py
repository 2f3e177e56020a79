"""The simulator's results version and the fingerprint of the engine's code.

``SIMULATOR_VERSION`` is part of every campaign content key (``campaign.tasks``): bump it when a
change to the simulator changes what a state point produces (not for refactors or speed-ups that
keep the statistics, bit for bit), so that stale cached runs are redone. Whether a change keeps
the results is what the golden-trajectory test decides (``tests/simulator/test_golden.py``): any
change to the dynamics fails it until this version and the golden hash move together.

``engine_fingerprint()`` hashes the simulator's sources (and ``system.py``, the disks it
simulates); every run records it, so a record says exactly which code made it, and records made
by the current engine must re-simulate bit-identically (``campaign --verify``).
"""
from __future__ import annotations

import functools
import hashlib
from pathlib import Path

#: "1" first campaign; "2" resting-contact floor (``min_bounce``) for pushed intruder contacts
SIMULATOR_VERSION = "2"

_HERE = Path(__file__).resolve().parent


def engine_files() -> list[Path]:
    """The sources whose content is the engine: simulator/*.py and system.py."""
    return sorted(_HERE.glob("*.py")) + [_HERE.parent / "system.py"]


@functools.lru_cache(maxsize=1)
def engine_fingerprint() -> str:
    """SHA-256 (first 16 hex digits) of the engine's sources, names and bytes, comments included."""
    h = hashlib.sha256()
    for f in engine_files():
        h.update(f.relative_to(_HERE.parent).as_posix().encode())
        h.update(f.read_bytes())
    return h.hexdigest()[:16]
