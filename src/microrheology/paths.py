"""Where things live in the repository: one place for every folder the package reads or writes.

The package is installed in editable mode from ``src/``, so the repository root is two levels above
this file. Environment overrides (tests use them): ``MICRORHEOLOGY_CALIBRATION_DIR`` (the committed
calibrations), ``MICRORHEOLOGY_USER_CALIBRATION_DIR`` (a user's own), ``MICRORHEOLOGY_AUDIT_DIR``.
``writable_dir`` prepares every folder the package writes a cache, calibration or audit into.
"""
from __future__ import annotations

import os
import tempfile
from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parents[2]
DATA_DIR = REPO_ROOT / "data"
#: the campaign's cached runs (committed) and the QUICK campaign's (git-ignored)
FULL_CACHE = DATA_DIR / "campaign" / "runs"
QUICK_CACHE = DATA_DIR / "quick" / "runs"
#: the campaign's tables, beside its cache (``campaign.tables``), by name
TABLE_NAMES = {"friction": "friction.csv", "runs": "runs.csv", "correlators": "correlators.csv",
               "verification": "verification.csv"}
FRICTION_TABLE = FULL_CACHE.parent / TABLE_NAMES["friction"]
RUNS_TABLE = FULL_CACHE.parent / TABLE_NAMES["runs"]
CORRELATOR_TABLE = FULL_CACHE.parent / TABLE_NAMES["correlators"]
VERIFICATION_TABLE = FULL_CACHE.parent / TABLE_NAMES["verification"]
FIGURE_DIR = REPO_ROOT / "paper" / "figures"
GENERATED_DIR = REPO_ROOT / "paper" / "generated"


#: the variables that move each folder the package writes (``writable_dir``'s message)
USER_CALIBRATION_VARIABLE = "MICRORHEOLOGY_USER_CALIBRATION_DIR (or XDG_CACHE_HOME)"
CALIBRATION_VARIABLE = "MICRORHEOLOGY_CALIBRATION_DIR"
AUDIT_VARIABLE = "MICRORHEOLOGY_AUDIT_DIR"


def writable_dir(folder: str | os.PathLike, variable: str | None, what: str) -> Path:
    """``folder``, created (with its parents) if needed, checked to be a folder that takes a new
    file (a file is made in it and removed: ``os.access`` says yes to root and on read-only file
    systems). Anything else (a file in its place or above it, a read-only HOME or file system, no
    permission) is a ValueError in one line naming ``what``, the folder, the reason and the
    ``variable`` that moves it (None: a folder of the repository, which has no such variable)."""
    folder = Path(folder)
    fix = f"set {variable} to a writable folder" if variable else "make it a writable folder"
    try:
        folder.mkdir(parents=True, exist_ok=True)
        if not folder.is_dir():
            raise NotADirectoryError(20, "a file is in its place")
        fd, probe = tempfile.mkstemp(dir=folder, prefix=".probe.", suffix=".tmp")
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        reason = "a file is in its place or above it" if isinstance(exc, (FileExistsError, NotADirectoryError)) \
            else (exc.strerror or type(exc).__name__)
        raise ValueError(f"{what}: cannot write into folder {folder} ({reason}); {fix}") from None
    return folder


def calibration_dir() -> Path:
    """The driving-temperature calibrations (``simulator.calibration``), committed under data/."""
    return Path(os.environ.get("MICRORHEOLOGY_CALIBRATION_DIR", DATA_DIR / "calibration"))


def user_calibration_dir() -> Path:
    """Calibrations of host state points that the committed ones do not cover, made by a user's
    own runs: outside the repository (``$XDG_CACHE_HOME`` or ~/.cache, microrheology/calibration),
    so that a user's run never adds a file to data/ (which ``make test`` checks against SHA256SUMS)."""
    if "MICRORHEOLOGY_USER_CALIBRATION_DIR" in os.environ:
        return Path(os.environ["MICRORHEOLOGY_USER_CALIBRATION_DIR"])
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "microrheology" / "calibration"


def audit_dir() -> Path:
    """Where an audit (``campaign --verify`` without ``--replace``) keeps its verdicts: build/audit/
    (git-ignored; only a replacement rewrites the committed data/campaign/verification.csv)."""
    return Path(os.environ.get("MICRORHEOLOGY_AUDIT_DIR", REPO_ROOT / "build" / "audit"))


def placeholder_log() -> Path:
    """Where ``plotting.placeholder_figure`` records each placeholder it draws (one line each), so
    that ``tools/run_notebooks.py`` can fail a build that has them; the runner sets
    ``MICRORHEOLOGY_PLACEHOLDER_LOG`` to one file per notebook."""
    return Path(os.environ.get("MICRORHEOLOGY_PLACEHOLDER_LOG", REPO_ROOT / "build" / "placeholders.txt"))
