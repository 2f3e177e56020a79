"""Active microrheology of driven granular particles.

Three parts, little glue:

* ``kinetic``      -- kinetic theory of the low-density, large-force limit (paper Sec. III);
* ``mct``          -- schematic mode-coupling solver (F12 host + complex probe correlator);
* the simulator    -- event-driven 2D inelastic hard disks with a pulled intruder.

Units follow the paper: R_s = m_s = 1, T = 1 at F_ex = 0, bare friction zeta0 = 1 unless stated.
"""

__version__ = "0.1.0"


def _source_keyed_numba_cache() -> None:
    """Point numba's on-disk cache at a directory named by a hash of this package's sources.

    numba's ``cache=True`` checks only the source file of the cached function itself: a compiled
    ``events.advance`` would keep using an old ``neighbours.rebuild`` after an edit of
    ``neighbours.py``. Keying the whole cache on all sources makes any edit a clean recompile.
    Location: $MICRORHEOLOGY_NUMBA_CACHE, else $NUMBA_CACHE_DIR (if set), else
    $XDG_CACHE_HOME (~/.cache)/microrheology/numba, one sub-folder per source hash (old ones can be
    deleted at any time), prepared by ``paths.writable_dir``; one that cannot be written is said
    in one line, and numba keeps its default.
    """
    import hashlib
    import os
    from pathlib import Path

    import numba

    here = Path(__file__).resolve().parent
    h = hashlib.sha256()
    for f in sorted(here.rglob("*.py")):
        h.update(str(f.relative_to(here)).encode())
        h.update(f.read_bytes())
    base = os.environ.get("MICRORHEOLOGY_NUMBA_CACHE") or os.environ.get("NUMBA_CACHE_DIR") or os.path.join(
        os.environ.get("XDG_CACHE_HOME") or os.path.expanduser("~/.cache"), "microrheology", "numba")
    path = os.path.join(base, h.hexdigest()[:16])
    from microrheology.paths import writable_dir

    try:
        writable_dir(path, "MICRORHEOLOGY_NUMBA_CACHE", "numba cache")
    except ValueError as exc:  # not writable: keep numba's default (__pycache__ next to the sources), say so
        import sys

        print(f"{exc} (the kernels are compiled without this cache)", file=sys.stderr)
        return
    # read by every cache=True decorator of the package when its module is imported (after this);
    # set in numba's config, not in the environment, so other numba code is not affected
    numba.config.CACHE_DIR = path


_source_keyed_numba_cache()
