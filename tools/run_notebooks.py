"""Execute the analysis notebooks that are out of date; skip the rest.

Every ``analysis/*.py`` is a jupytext percent-format notebook. Its header may declare

    # depends: data/campaign/friction.csv data/campaign/*.json
    # outputs: paper/figures/fig4_kinetic_theory.pdf paper/generated/kinetic_numbers.tex

A notebook is re-executed when the SHA-256 over (its own text, every file of the package
source ``src/microrheology/**/*.py``, every file matched by its ``depends`` globs) differs from
the one recorded at its last successful run, or when one of its ``outputs`` is missing.
Content hashes, not mtimes: git checkouts do not preserve mtimes.

Executed notebooks are kept as ``build/notebooks/NAME.ipynb`` (git-ignored).
Usage: python tools/run_notebooks.py [--force] [NAME ...]
"""
from __future__ import annotations

import argparse
import hashlib
import os
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
ANALYSIS = ROOT / "analysis"
BUILD = ROOT / "build" / "notebooks"
STAMPS = ROOT / "build" / "stamps"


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
    from nbconvert.preprocessors import ExecutePreprocessor

    notebook = jupytext.read(nb)
    ep = ExecutePreprocessor(timeout=3600, kernel_name="python3")
    try:
        ep.preprocess(notebook, {"metadata": {"path": str(ANALYSIS)}})
    finally:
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
    return 0


if __name__ == "__main__":
    sys.exit(main())
