"""The engine fingerprint: the golden runs (``golden.GOLDEN_RUNS``) run now, their digests, and the
hash of those digests (``golden.fingerprint_of``), computed once per source tree."""
from __future__ import annotations

import functools
import json
from pathlib import Path

from microrheology.provenance import atomic_write_json

from . import golden
from .parameters import SimulationParameters
from .run import run_to_end


def golden_digests() -> dict[str, str]:
    """The digest of every golden run (``golden.GOLDEN_RUNS``), run now."""
    return {name: golden.digest(*run_to_end(SimulationParameters(**kw), resume))
            for name, (kw, resume) in golden.GOLDEN_RUNS.items()}


@functools.lru_cache(maxsize=1)
def engine_fingerprint() -> str:
    """The fingerprint of this engine: the hash of its golden digests (``golden``), computed once
    per source tree (a few seconds) and kept in the source-keyed numba cache folder."""
    import numba

    cache = Path(numba.config.CACHE_DIR) / "engine_fingerprint.json" if numba.config.CACHE_DIR else None
    if cache is not None and cache.is_file():
        try:
            return str(json.loads(cache.read_text())["fingerprint"])
        except (OSError, ValueError, KeyError):
            pass
    digests = golden_digests()
    fp = golden.fingerprint_of(digests)
    if cache is not None:
        try:
            atomic_write_json(cache, {"fingerprint": fp, "digests": digests})
        except OSError:
            pass
    return fp
