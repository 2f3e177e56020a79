"""Provenance records and atomic output, shared by every long computation.

* ``atomic_write_bytes / atomic_write_text / atomic_write_json / atomic_save_npz``:
  write to a temporary file in the target folder, fsync, then ``os.replace``: a reader
  never sees a partial file, a killed run leaves at most a stray ``*.tmp``; a full disk
  leaves the old file as it was and raises ``OSError(ENOSPC)`` naming the folder and the size.
  ``atomic_write_group`` writes several files so that they appear together or not at all.
* ``provenance(parameters, **extra)``: a JSON-ready dict with the parameters, package
  version, git commit (and whether the tree was dirty), host, Python/numpy/numba versions,
  and a UTC timestamp. Callers add seed, runtime, event counts.
* ``progress(iterable=None, **kw)``: tqdm that is silent when stderr is not a TTY
  (CI logs, notebooks) unless ``MICRORHEOLOGY_PROGRESS=1``.
* ``read_record(path, fields)``: the one reader of the package's JSON records (cache records,
  calibrations): a dict with the expected fields and types, or a one-line ``RecordError``.
* ``read_checksums(path)``: the one parser of data/SHA256SUMS; ``read_csv_table(path, pick,
  what)``: the one reader of the package's CSV tables (typed cells, one-line errors).
* ``committed(data_dir)``: what was committed, the authority for the committed data: git HEAD's
  blobs under data/ (``git_head_blobs``, compared by ``git_blob_id``), or without git (the check
  is off, ``GIT_OFF``) data/SHA256SUMS.
"""
from __future__ import annotations

import dataclasses
import datetime as _dt
import errno
import hashlib as _hashlib
import io
import json
import os
import platform
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Any

import numpy as np

from microrheology import __version__, interrupts
from microrheology.paths import REPO_ROOT

_UMASK = os.umask(0)
os.umask(_UMASK)


def _tmp_path(path: Path) -> tuple[int, str]:
    path.parent.mkdir(parents=True, exist_ok=True)
    return tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")


def _space_error(exc: OSError, path: Path, size: int) -> OSError:
    """A disk-full (or quota) error as one line naming the folder and what was to be written."""
    if exc.errno not in (errno.ENOSPC, errno.EDQUOT):
        return exc
    free = shutil.disk_usage(path.parent).free if path.parent.exists() else 0
    return OSError(exc.errno, f"no space left in {path.parent} to write {path.name} ({_size(size)}; "
                              f"{_size(free)} free): free some space and rerun")


def _size(n: float) -> str:
    for unit in ("bytes", "kB", "MB", "GB"):
        if n < 1000 or unit == "GB":
            return f"{n:.0f} {unit}" if unit == "bytes" else f"{n:.3g} {unit}"
        n /= 1000
    return f"{n:.3g} TB"


def _write_temporary(path: Path, data: bytes) -> str:
    """``data`` in a fsynced temporary file beside ``path`` (its name returned); nothing is left
    behind if that fails."""
    fd, tmp = _tmp_path(path)
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.chmod(tmp, 0o666 & ~_UMASK)  # mkstemp makes 0600; give the usual permissions
    except BaseException as exc:
        if os.path.exists(tmp):
            os.unlink(tmp)
        if isinstance(exc, OSError):
            raise _space_error(exc, path, len(data)) from None
        raise
    return tmp


def atomic_write_bytes(path: str | os.PathLike, data: bytes) -> Path:
    path = Path(path)
    return atomic_write_group({path: data})[0]


def atomic_write_group(files: dict) -> list[Path]:
    """Write every ``path: bytes`` of ``files`` so that they appear together or not at all: all
    are first written to temporary files (the step that needs the space), then renamed in the
    given order (no space needed; put the file whose presence means "complete" last)."""
    tmps: list[tuple[str, Path]] = []
    with interrupts.deferred():  # a Ctrl-C between mkstemp and the bookkeeping would leave a .tmp
        try:
            for path, data in files.items():
                tmps.append((_write_temporary(Path(path), data), Path(path)))
            for tmp, path in tmps:
                os.replace(tmp, path)
        except BaseException:
            for tmp, _ in tmps:
                if os.path.exists(tmp):
                    os.unlink(tmp)
            raise
    return [Path(p) for p in files]


def check_space(folder: str | os.PathLike, need: int, name: str) -> None:
    """Refuse (ValueError naming ``name`` and the folder) to start what will write about ``need``
    bytes into ``folder`` when it has less free."""
    free = shutil.disk_usage(folder).free
    if need > free:
        raise ValueError(f"{name}: folder {folder} has {_size(free)} free, the run will write about "
                         f"{_size(need)} (checkpoints and outputs): free some space or choose another folder")


def check_writable(path: str | os.PathLike, name: str) -> Path:
    """``path`` checked before a long computation writes it (atomically, through a temporary file
    in its folder): a path, non-empty, not an existing directory nor any other non-regular file
    (a device such as /dev/null, a pipe, a socket: the atomic rename would replace it), its
    folder exists and takes a new file. Raises ValueError naming the option ``name``."""
    if not isinstance(path, (str, os.PathLike)):
        raise ValueError(f"{name} must be a path (str or os.PathLike), got {path!r}")
    text = os.fspath(path)
    if not isinstance(text, str) or not text.strip():
        raise ValueError(f"{name} must be a non-empty path, got {text!r}")
    p = Path(text)
    if p.is_dir():
        raise ValueError(f"{name} must be a file path, not an existing directory: {text}")
    if p.exists() and not p.is_file():
        raise ValueError(f"{name} must be a regular file path, not a device, pipe or socket: {text}")
    if not p.parent.is_dir():
        raise ValueError(f"{name}: folder {p.parent} does not exist")
    try:  # os.access says yes to root and on read-only file systems: try it
        fd, tmp = tempfile.mkstemp(dir=p.parent, prefix=f".{p.name}.", suffix=".probe")
        os.close(fd)
        os.unlink(tmp)
    except OSError as exc:
        raise ValueError(f"{name}: cannot write into folder {p.parent} ({exc.strerror or exc})") from None
    return p


def atomic_write_text(path: str | os.PathLike, text: str) -> Path:
    return atomic_write_bytes(path, text.encode("utf-8"))


def _json_default(obj: Any):
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, np.floating):
        return float(obj)
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, Path):
        return str(obj)
    raise TypeError(f"not JSON serialisable: {type(obj).__name__}")


def to_json(obj: Any) -> str:
    """JSON text with numpy scalars/arrays converted; NaN is written as null."""
    return json.dumps(_nan_to_none(obj), indent=2, sort_keys=True, default=_json_default)


def _nan_to_none(obj: Any):
    if isinstance(obj, float) and not np.isfinite(obj):
        return None
    if isinstance(obj, dict):
        return {k: _nan_to_none(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_nan_to_none(v) for v in obj]
    return obj


def content_hash(record: dict) -> str:
    """SHA-256 of a record's content (canonical JSON of everything but the hash itself and the
    ``cached`` flag): a record edited by hand no longer matches its ``content_sha256``."""
    import hashlib

    body = {k: v for k, v in record.items() if k not in ("content_sha256", "cached")}
    return hashlib.sha256(json.dumps(body, sort_keys=True, separators=(",", ":")).encode()).hexdigest()


class RecordError(ValueError):
    """A JSON record that cannot be used; ``problem`` is what is wrong, without the file's name."""

    def __init__(self, path, problem: str):
        super().__init__(f"{path}: {problem}")
        self.path, self.problem = path, problem


def _type_names(kind) -> str:
    kinds = kind if isinstance(kind, tuple) else (kind,)
    names = {dict: "an object", list: "a list", str: "a string", bool: "true or false", int: "an integer",
             float: "a number", type(None): "null"}
    return " or ".join(names.get(k, k.__name__) for k in kinds)


def _is(value, kind) -> bool:
    kinds = kind if isinstance(kind, tuple) else (kind,)
    if isinstance(value, bool) and bool not in kinds:  # JSON true is no number
        return False
    return isinstance(value, kinds)


def read_record(path: str | os.PathLike, fields: dict[str, type | tuple]) -> dict:
    """The JSON object in ``path`` with every field of ``fields`` present and of its type (a type
    or a tuple of types; ``float`` fields take integers too): the one reader of the package's
    JSON records. Anything else (unreadable, a directory, not UTF-8, not JSON, nested beyond the
    parser's recursion limit, a list or null instead of an object, a missing or mistyped field) is
    a ``RecordError`` whose one line names the file and what is wrong."""
    path = Path(path)
    try:
        text = path.read_bytes().decode("utf-8")
    except IsADirectoryError:
        raise RecordError(path, "is a directory, not a JSON record") from None
    except OSError as exc:
        raise RecordError(path, f"cannot be read ({exc.strerror or type(exc).__name__})") from None
    except UnicodeDecodeError:
        raise RecordError(path, "is not UTF-8 text (not a JSON record)") from None
    try:
        record = json.loads(text)
    except RecursionError:
        raise RecordError(path, "is nested too deeply to be a record") from None
    except ValueError as exc:
        raise RecordError(path, f"is not valid JSON ({str(exc).split(':')[0]})") from None
    if not isinstance(record, dict):
        raise RecordError(path, f"holds {_type_names(type(record))}, not a JSON object (a record)")
    for name, kind in fields.items():
        if float in (kind if isinstance(kind, tuple) else (kind,)):
            kind = (kind if isinstance(kind, tuple) else (kind,)) + (int,)
        if name not in record:
            raise RecordError(path, f"has no field {name!r}")
        if not _is(record[name], kind):
            raise RecordError(path, f"field {name!r} is {_type_names(type(record[name]))}, "
                                    f"expected {_type_names(kind)}")
    return record


def read_checksums(path: str | os.PathLike) -> dict[str, str]:
    """``relative path -> SHA-256`` of a SHA256SUMS file (lines ``<64 hex digits>  <path>``, the
    format of ``sha256sum``); {} if it does not exist. A directory, an unreadable file or a
    malformed line is a ValueError naming the file (and the line)."""
    path = Path(path)
    if not path.exists():
        return {}
    if not path.is_file():
        raise ValueError(f"{path} is not a file (a directory?): restore it with git checkout")
    try:
        lines = path.read_bytes().decode("utf-8").splitlines()
    except (OSError, UnicodeDecodeError) as exc:
        raise ValueError(f"{path} cannot be read as text ({type(exc).__name__}): "
                         "restore it with git checkout") from None
    out = {}
    for number, line in enumerate(lines, 1):
        if not line:
            continue
        digest, sep, name = line.partition("  ")
        if not sep or len(digest) != 64 or any(c not in "0123456789abcdef" for c in digest) or not name:
            raise ValueError(f"{path} line {number}: {line[:80]!r} is not '<64 hex digits>  <path>': "
                             "restore it with git checkout")
        out[name] = digest
    return out


def git_blob_id(data: bytes) -> str:
    """The object id git gives a file with these bytes (SHA-1 of ``blob <size>\\0`` + data)."""
    import hashlib

    return hashlib.sha1(b"blob %d\0" % len(data) + data).hexdigest()


def git_head_blobs(folder: str | os.PathLike) -> dict[str, str] | None:
    """``path relative to folder -> blob id`` of every file git holds at HEAD under ``folder``:
    what was committed, the authority for the committed data. None when ``folder`` is not in a
    git work tree with a HEAD commit (a tarball) or git cannot be run: the check is then off."""
    folder = Path(folder)
    if not folder.is_dir():
        return None
    try:  # run in the folder, ls-tree lists the files under it, named relative to it
        done = subprocess.run(["git", "ls-tree", "-r", "-z", "HEAD"], cwd=folder, capture_output=True, timeout=60)
    except (OSError, subprocess.SubprocessError):
        return None
    if done.returncode != 0:
        return None
    out = {}
    for entry in done.stdout.decode("utf-8", "surrogateescape").split("\0"):
        meta, tab, name = entry.partition("\t")
        if tab and meta.split()[1] == "blob":
            out[name] = meta.split()[2]
    return out


_CELL_WORDS = {float: "a number (or empty)", int: "an integer", bool: "True, False or empty", str: "text"}


def _cell(text: str, kind: type):
    """The value of one CSV cell of a column of type ``kind``; a ValueError if it is none."""
    if kind is float:
        return float(text) if text != "" else float("nan")
    if kind is bool:
        return {"True": True, "False": False, "": None}[text]
    return kind(text)


def read_csv_table(path: str | os.PathLike, pick, what: str) -> tuple[list[str], list[dict]]:
    """(header, rows) of the CSV table ``path``: the one reader of the package's tables. ``pick``
    gives the column types (name -> float, int, bool or str) for a header, or None if the header
    is not ``what`` is; each row a dict of those columns, typed (float: empty is nan; bool: True,
    False, empty is None). A file that is no text or a directory, another header, a row with too
    few or too many cells, a cell not of its column's type: a ValueError in one line naming the
    file (and the line and column)."""
    import csv

    try:
        with open(path, newline="", encoding="utf-8") as fh:
            lines = list(csv.reader(fh))
    except IsADirectoryError:
        raise ValueError(f"{path}: is a directory, not {what.split(' (')[0]}") from None
    except (UnicodeDecodeError, csv.Error) as exc:
        raise ValueError(f"{path}: not a CSV text table ({type(exc).__name__}: {str(exc)[:80]})") from None
    header = lines[0] if lines else []
    types = pick(header)
    if types is None:
        raise ValueError(f"{path}: not {what}")
    rows = []
    for number, cells in enumerate(lines[1:], 2):
        if len(cells) != len(header):
            raise ValueError(f"{path} line {number}: {len(cells)} cells, the header has {len(header)}")
        row = {}
        for name, text in zip(header, cells):
            if name not in types:
                continue
            try:
                row[name] = _cell(text, types[name])
            except (KeyError, ValueError):
                raise ValueError(f"{path} line {number}, column {name}: {text[:40]!r} is not "
                                 f"{_CELL_WORDS[types[name]]}") from None
        rows.append(row)
    return header, rows


@dataclasses.dataclass(frozen=True)
class Committed:
    """What the committed data are: with git, what HEAD holds under data/ (``blobs``: path ->
    blob id; the authority, which no edit of the work tree changes); without git (a tarball:
    ``blobs`` is None, "the git check is off"), the lines of data/SHA256SUMS (``sums``), which
    anyone who edits a file can rewrite too."""

    data_dir: Path
    blobs: dict | None
    sums: dict

    @property
    def git(self) -> bool:
        return self.blobs is not None

    def listed(self) -> set[str]:
        """The paths (relative to data/) of the committed files."""
        return set(self.blobs if self.git else self.sums)

    def matches(self, rel: str, data: bytes) -> bool | None:
        """Whether ``data`` is the committed content of ``rel`` (None: ``rel`` is not committed)."""
        if rel not in self.listed():
            return None
        if self.git:
            return git_blob_id(data) == self.blobs[rel]
        return _hashlib.sha256(data).hexdigest() == self.sums[rel]

    def committed_sha256(self, rel: str) -> str | None:
        """The SHA-256 of the committed content of ``rel`` (git: of HEAD's blob)."""
        if not self.git:
            return self.sums.get(rel)
        if rel not in self.blobs:
            return None
        done = subprocess.run(["git", "cat-file", "blob", self.blobs[rel]], cwd=self.data_dir,
                              capture_output=True, timeout=60)
        return _hashlib.sha256(done.stdout).hexdigest() if done.returncode == 0 else None

    def source(self) -> str:
        """What the committed data are compared with, for messages."""
        return "git HEAD" if self.git else str(self.data_dir / "SHA256SUMS")


#: what status and --tables-only say when data/ is not in a git work tree (``committed``)
GIT_OFF = ("the git check is off: {data} is not in a git work tree with a HEAD commit (a tarball?), so the "
           "tables' inputs are checked against {data}/SHA256SUMS only, which whoever edits them can rewrite")


def committed(data_dir: Path) -> Committed:
    """The committed state of ``data_dir`` (``Committed``): git HEAD, or SHA256SUMS without git."""
    data_dir = Path(data_dir)
    blobs = git_head_blobs(data_dir)
    return Committed(data_dir, blobs, read_checksums(data_dir / "SHA256SUMS") if blobs is None else {})


def atomic_write_json(path: str | os.PathLike, obj: Any) -> Path:
    return atomic_write_text(path, to_json(obj) + "\n")


def atomic_save_npz(path: str | os.PathLike, **arrays: np.ndarray) -> Path:
    with interrupts.deferred():  # interrupted, np.savez leaves a half-built ZipFile for its finalizer
        buf = io.BytesIO()
        np.savez_compressed(buf, **arrays)
        return atomic_write_bytes(path, buf.getvalue())


def git_commit() -> dict[str, Any]:
    """The commit of the source tree and whether it had uncommitted changes (None outside git)."""
    try:
        commit = subprocess.run(
            ["git", "rev-parse", "HEAD"], cwd=REPO_ROOT, capture_output=True, text=True, timeout=10
        )
        if commit.returncode != 0:
            return {"commit": None, "dirty": None}
        status = subprocess.run(
            ["git", "status", "--porcelain", "--untracked-files=no", "--", "src"],
            cwd=REPO_ROOT, capture_output=True, text=True, timeout=10,
        )
        return {"commit": commit.stdout.strip(), "dirty": bool(status.stdout.strip())}
    except (OSError, subprocess.SubprocessError):
        return {"commit": None, "dirty": None}


def provenance(parameters: dict[str, Any], **extra: Any) -> dict[str, Any]:
    import numba

    record = {
        "parameters": dict(parameters),
        "package": "microrheology",
        "package_version": __version__,
        "git": git_commit(),
        "created_utc": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
        "host": platform.node(),
        "python": sys.version.split()[0],
        "numpy": np.__version__,
        "numba": numba.__version__,
    }
    record.update(extra)
    return record


def progress(iterable=None, **kwargs):
    """A tqdm progress bar, off when stderr is not a terminal (override: MICRORHEOLOGY_PROGRESS=1/0)."""
    from tqdm.auto import tqdm

    env = os.environ.get("MICRORHEOLOGY_PROGRESS")
    if env is not None:
        disable = env in ("0", "false", "no", "")
    else:
        disable = not sys.stderr.isatty()
    kwargs.setdefault("disable", disable)
    kwargs.setdefault("dynamic_ncols", True)
    return tqdm(iterable, **kwargs)
