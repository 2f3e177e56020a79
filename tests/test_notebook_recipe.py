"""The README's recipe for editing a notebook leaves the committed .py byte-identical."""
import json
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from microrheology.paths import REPO_ROOT

NOTEBOOK = "analysis/fig4_kinetic_theory.py"


def test_readme_pairing_command_does_not_rewrite_the_py(tmp_path):
    """The old recipe (``--set-formats`` on the .ipynb) rewrote the .py before any edit."""
    jupytext = Path(sys.executable).parent / "jupytext"
    if not jupytext.exists():
        pytest.skip("jupytext not installed")
    lines = [s for s in (REPO_ROOT / "README.md").read_text().splitlines()
             if s.startswith(".venv/bin/jupytext --to ipynb")]
    assert len(lines) == 1, "the README's pairing command is gone"
    argv = shlex.split(lines[0])
    assert argv[-1] == NOTEBOOK
    copy = tmp_path / Path(NOTEBOOK).name
    shutil.copyfile(REPO_ROOT / NOTEBOOK, copy)
    before = copy.read_bytes()
    subprocess.run([str(jupytext), *argv[1:-1], str(copy)], check=True, capture_output=True)
    assert copy.read_bytes() == before
    nb = json.loads(copy.with_suffix(".ipynb").read_text())
    assert nb["metadata"]["jupytext"]["formats"] == "ipynb,py:percent"  # paired: saving updates the .py


@pytest.mark.parametrize("notebook", sorted(p.name for p in (REPO_ROOT / "analysis").glob("*.py")))
def test_a_first_jupyter_save_leaves_the_py_unchanged(tmp_path, notebook):
    """Saving the paired notebook (jupytext writes the .py from the .ipynb) used to add jupytext's
    header above our ``# depends:`` lines and push them into a cell: the header now comes first,
    as jupytext writes it, and the depends/outputs lines sit in their own cell."""
    jupytext = Path(sys.executable).parent / "jupytext"
    if not jupytext.exists():
        pytest.skip("jupytext not installed")
    copy = tmp_path / notebook
    shutil.copyfile(REPO_ROOT / "analysis" / notebook, copy)
    before = copy.read_bytes()
    subprocess.run([str(jupytext), "--to", "ipynb", "--update-metadata",
                    '{"jupytext":{"formats":"ipynb,py:percent"}}', str(copy)], check=True, capture_output=True)
    saved = tmp_path / "saved" / notebook
    saved.parent.mkdir()
    subprocess.run([str(jupytext), "--to", "py:percent", str(copy.with_suffix(".ipynb")), "-o", str(saved)],
                   check=True, capture_output=True)
    assert saved.read_bytes() == before
