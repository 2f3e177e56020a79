"""Execute the analysis notebooks that are out of date; skip the rest.

Every ``analysis/*.py`` is a jupytext percent-format notebook. Its header may declare

    # depends: data/campaign/friction.csv data/campaign/*.json
    # outputs: paper/figures/fig4_kinetic_theory.pdf paper/generated/kinetic_numbers.tex

A notebook is re-executed when the SHA-256 over (its own text, every file of the package
source ``src/microrheology/**/*.py``, every file matched by its ``depends`` globs) differs from
the one recorded at its last successful run, or when one of its ``outputs`` is missing.
Content hashes, not mtimes: git checkouts do not preserve mtimes.

Executed notebooks are kept as ``build/notebooks/NAME.ipynb`` (git-ignored).

Missing campaign tables are rebuilt first from the cached runs (``campaign --tables-only``, seconds)
when there are any. A notebook that draws a placeholder figure (``plotting.placeholder_figure``
records it in ``build/placeholders/NAME.txt``) fails the build at the end, with a summary naming
each placeholder and the command that fixes it; ``PLACEHOLDERS=ok`` accepts them (a draft).
Usage: python tools/run_notebooks.py [--force] [NAME ...]
"""
from __future__ import annotations

import argparse
import hashlib
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
ANALYSIS = ROOT / "analysis"
BUILD = ROOT / "build" / "notebooks"
STAMPS = ROOT / "build" / "stamps"
TABLES = ("data/campaign/friction.csv", "data/campaign/correlators.csv")
CACHED_RUNS = "data/campaign/runs"
TABLES_COMMAND = [sys.executable, "-m", "microrheology", "campaign", "--tables-only"]


def missing_tables() -> list[str]:
    return [t for t in TABLES if not (ROOT / t).exists()]


def cached_runs() -> bool:
    return any((ROOT / CACHED_RUNS).glob("*.json"))


def ensure_tables() -> None:
    """Rebuild missing campaign tables from the cached runs (2 s), instead of drawing placeholders
    whose text says "make data" (hours)."""
    missing = missing_tables()
    if missing and cached_runs():
        print(f"notebooks: {', '.join(missing)} missing; rebuilding from {CACHED_RUNS}: "
              f"{' '.join(['python', *TABLES_COMMAND[1:]])}", flush=True)
        subprocess.run(TABLES_COMMAND, cwd=ROOT, check=True)


def placeholder_file(nb: Path) -> Path:
    return ROOT / "build" / "placeholders" / f"{nb.stem}.txt"


def placeholder_summary(notebooks: list[Path]) -> list[str]:
    """One line per placeholder figure the notebooks drew (at their last run), with its fix."""
    fix = ("python -m microrheology campaign --tables-only" if missing_tables() and cached_runs()
           else "make data (the campaign; QUICK=1 for a reduced one), then make paper")
    lines = []
    for nb in notebooks:
        f = placeholder_file(nb)
        for row in (f.read_text().splitlines() if f.exists() else []):
            name, label, issue = (row.split("\t") + ["", "", ""])[:3]
            lines.append(f"  {name} ({label}) by {nb.name}: {issue}; fix: {fix}")
    return lines


def header_list(text: str, key: str) -> list[str]:
    items: list[str] = []
    for line in text.splitlines():
        stripped = line.strip()
        if stripped.startswith(f"# {key}:"):
            items += stripped.split(":", 1)[1].split()
    return items


def content_key(nb: Path) -> str:
    text = nb.read_text()
    h = hashlib.sha256()
    files = sorted((ROOT / "src" / "microrheology").rglob("*.py"))
    for pattern in header_list(text, "depends"):
        matched = sorted(ROOT.glob(pattern))
        if not matched:
            h.update(f"missing:{pattern}".encode())
        files += [p for p in matched if p.is_file()]
    h.update(nb.name.encode() + b"\0" + text.encode())
    for f in files:
        h.update(str(f.relative_to(ROOT)).encode() + b"\0" + f.read_bytes() + b"\0")
    return h.hexdigest()


def execute(nb: Path) -> None:
    import jupytext
    import nbformat
    from jupyter_client.manager import KernelManager
    from nbconvert.preprocessors import ExecutePreprocessor

    notebook = jupytext.read(nb)
    ep = ExecutePreprocessor(timeout=3600, kernel_name="python3")
    # IPC (unix sockets) rather than loopback TCP: the kernel is local, and ipykernel >= 7.3 warns
    # on every start over unencrypted TCP. The socket path must be absolute (the relative default
    # resolves against two different working directories) and short (socket paths are capped).
    with tempfile.TemporaryDirectory(prefix="nbk-") as sockets:
        km = KernelManager(kernel_name="python3", transport="ipc", ip=os.path.join(sockets, "k"))
        try:
            ep.preprocess(notebook, {"metadata": {"path": str(ANALYSIS)}}, km=km)
        finally:
            if km.has_kernel:  # a kernel manager passed in is the caller's to shut down
                km.shutdown_kernel()
            BUILD.mkdir(parents=True, exist_ok=True)
            nbformat.write(notebook, BUILD / f"{nb.stem}.ipynb")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("names", nargs="*", help="notebook stems to consider (default: all)")
    parser.add_argument("--force", action="store_true", help="re-execute even if up to date")
    args = parser.parse_args()
    os.environ.setdefault("MPLBACKEND", "Agg")
    # the kernel "python3" must be this interpreter (the venv's), whatever kernelspecs the machine has
    os.environ["PATH"] = os.path.dirname(sys.executable) + os.pathsep + os.environ.get("PATH", "")
    notebooks = sorted(ANALYSIS.glob("*.py"))
    if args.names:
        notebooks = [nb for nb in notebooks if nb.stem in args.names]
    STAMPS.mkdir(parents=True, exist_ok=True)
    ensure_tables()
    ran = 0
    for nb in notebooks:
        text = nb.read_text()
        key = content_key(nb)
        stamp = STAMPS / f"{nb.stem}.sha256"
        outputs = [ROOT / p for p in header_list(text, "outputs")]
        missing = [p for p in outputs if not p.exists()]
        if not args.force and not missing and stamp.exists() and stamp.read_text().strip() == key:
            continue
        reason = "forced" if args.force else (f"missing {missing[0].relative_to(ROOT)}" if missing else "changed")
        print(f"notebook {nb.name}: executing ({reason}) ...", flush=True)
        t0 = time.perf_counter()
        record = placeholder_file(nb)  # what this run draws, read by placeholder_summary
        record.unlink(missing_ok=True)
        os.environ["MICRORHEOLOGY_PLACEHOLDER_LOG"] = str(record)  # inherited by the kernel
        try:
            execute(nb)
        except Exception as exc:  # noqa: BLE001 - report which notebook failed, then fail
            print(f"notebook {nb.name}: FAILED: {type(exc).__name__}: {str(exc)[-2000:]}", file=sys.stderr)
            return 1
        still_missing = [p for p in outputs if not p.exists()]
        if still_missing:
            print(f"notebook {nb.name}: did not write {still_missing}", file=sys.stderr)
            return 1
        stamp.write_text(key + "\n")
        ran += 1
        print(f"notebook {nb.name}: done in {time.perf_counter() - t0:.1f} s", flush=True)
    if ran == 0:
        print("notebooks: all up to date")
    placeholders = placeholder_summary(notebooks)
    if placeholders:
        draft = os.environ.get("PLACEHOLDERS") == "ok"
        print(f"notebooks: {len(placeholders)} placeholder figure(s)" +
              (" (PLACEHOLDERS=ok: accepted, a draft build):" if draft else
               " in the paper; fix them, or build a draft with PLACEHOLDERS=ok:"),
              file=sys.stdout if draft else sys.stderr)
        print("\n".join(placeholders), file=sys.stdout if draft else sys.stderr)
        if not draft:
            return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
