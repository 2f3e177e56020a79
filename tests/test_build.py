"""The notebook runner's change detection (content hashes, not mtimes)."""
import importlib.util

import pytest

from microrheology.paths import REPO_ROOT

ROOT = REPO_ROOT


def _load_runner():
    spec = importlib.util.spec_from_file_location("run_notebooks", ROOT / "tools" / "run_notebooks.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.fixture()
def runner(tmp_path, monkeypatch):
    mod = _load_runner()
    (tmp_path / "src" / "microrheology").mkdir(parents=True)
    (tmp_path / "src" / "microrheology" / "a.py").write_text("x = 1\n")
    (tmp_path / "data").mkdir()
    (tmp_path / "data" / "in.csv").write_text("1,2\n")
    (tmp_path / "analysis").mkdir()
    monkeypatch.setattr(mod, "ROOT", tmp_path)
    return mod, tmp_path


def test_header_lists_are_parsed():
    mod = _load_runner()
    text = "# depends: data/a.csv data/*.json\n# outputs: paper/figures/x.pdf\nprint(1)\n"
    assert mod.header_list(text, "depends") == ["data/a.csv", "data/*.json"]
    assert mod.header_list(text, "outputs") == ["paper/figures/x.pdf"]


def test_every_generated_file_the_tex_uses_is_a_declared_notebook_output():
    """A file under paper/generated/ or paper/figures/ that the TeX reads but no notebook lists in its
    ``# outputs:`` header is not rebuilt when missing (make paper would fail on a fresh clone)."""
    import re

    mod = _load_runner()
    declared = {p for nb in (ROOT / "analysis").glob("*.py") for p in mod.header_list(nb.read_text(), "outputs")}
    used = set()
    for tex in [*(ROOT / "paper").glob("*.tex"), *(ROOT / "paper" / "sections").glob("*.tex")]:
        text = re.sub(r"(?<!\\)%.*", "", tex.read_text())  # drop comments
        used |= {f"paper/{m}" for m in re.findall(r"\\input\{(generated/[^}]+)\}", text)}
        used |= {f"paper/{m}.pdf" if not m.endswith(".pdf") else f"paper/{m}"
                 for m in re.findall(r"\\includegraphics(?:\[[^]]*\])?\{(figures/[^}]+)\}", text)}
    assert used, "found no generated inputs: the pattern is broken"
    assert sorted(used - declared) == []


def test_key_changes_with_notebook_source_and_inputs_only(runner):
    mod, root = runner
    nb = root / "analysis" / "fig.py"
    nb.write_text("# depends: data/*.csv\nprint(1)\n")
    k0 = mod.content_key(nb)
    assert mod.content_key(nb) == k0  # deterministic
    (root / "data" / "other.txt").write_text("not an input")
    assert mod.content_key(nb) == k0  # files it does not depend on do not matter
    (root / "data" / "in.csv").write_text("1,3\n")
    k1 = mod.content_key(nb)
    assert k1 != k0  # an input changed
    (root / "src" / "microrheology" / "a.py").write_text("x = 2\n")
    k2 = mod.content_key(nb)
    assert k2 != k1  # the package source changed
    nb.write_text("# depends: data/*.csv\nprint(2)\n")
    assert mod.content_key(nb) != k2  # the notebook changed
    # touching a file without changing it does not change the key (no mtimes)
    k3 = mod.content_key(nb)
    (root / "data" / "in.csv").write_text("1,3\n")
    assert mod.content_key(nb) == k3


@pytest.mark.slow
def test_ab_event_loop_tool_times_a_copy_of_this_checkout():
    """tools/ab_event_loop.py against an identical copy: bit-identical states, ratio printed."""
    import subprocess
    import sys

    out = subprocess.run([sys.executable, str(ROOT / "tools" / "ab_event_loop.py"), "--rounds", "2",
                          "--collisions", "2e4", "--version", str(ROOT / "src" / "microrheology"), "300:d"],
                         capture_output=True, text=True, check=True).stdout
    assert "N = 300 driven" in out and "ratio" in out


def test_memory_benchmark_prints_latencies_and_the_state_size():
    """benchmarks/bench_memory.py --quick: a latency per working set, and the simulator's state
    size per particle, which must be what the state arrays hold (P and I rows are 128 bytes each)."""
    import re
    import subprocess
    import sys

    out = subprocess.run([sys.executable, str(ROOT / "benchmarks" / "bench_memory.py"), "--quick"],
                         capture_output=True, text=True, check=True).stdout
    lat = [float(m.group(1)) for m in re.finditer(r"^\s*[\d.]+\s+([\d.]+)\s+\d+", out, re.M)]
    assert len(lat) == 3 and all(0 < x < 1e4 for x in lat)
    per = float(re.search(r"state at phi = 0.8: (\d+) bytes per particle", out).group(1))
    assert 256 + 24 < per < 2000
    assert "N = 65536" in out


@pytest.fixture()
def fake_repo(runner, monkeypatch):
    """The runner on a tiny fake repository: one notebook folder, no campaign tables."""
    mod, root = runner
    monkeypatch.setattr(mod, "ANALYSIS", root / "analysis")
    monkeypatch.setattr(mod, "BUILD", root / "build" / "notebooks")
    monkeypatch.setattr(mod, "STAMPS", root / "build" / "stamps")
    monkeypatch.delenv("PLACEHOLDERS", raising=False)
    monkeypatch.delenv("MICRORHEOLOGY_PLACEHOLDER_LOG", raising=False)
    monkeypatch.setattr("sys.argv", ["run_notebooks.py"])
    return mod, root


def test_missing_tables_are_rebuilt_from_cached_runs_before_the_notebooks_run(fake_repo, monkeypatch):
    """make paper drew "make data" placeholders while `campaign --tables-only` (2 s) was the fix."""
    import sys

    mod, root = fake_repo
    write = ("import pathlib; [pathlib.Path(f).write_text('x') for f in "
             "('data/campaign/friction.csv', 'data/campaign/correlators.csv')]")
    monkeypatch.setattr(mod, "TABLES_COMMAND", [sys.executable, "-c", write])
    assert mod.main() == 0 and not (root / "data" / "campaign" / "friction.csv").exists()  # no runs: nothing
    (root / "data" / "campaign" / "runs").mkdir(parents=True)
    (root / "data" / "campaign" / "runs" / "abc.json").write_text("{}")
    assert mod.main() == 0
    assert (root / "data" / "campaign" / "friction.csv").exists()


def test_a_placeholder_figure_fails_the_build_with_its_fix_unless_a_draft(fake_repo, monkeypatch, capsys):
    """make paper with a table missing exited 0, the PDF showing placeholders."""
    mod, root = fake_repo
    (root / "analysis" / "figx.py").write_text(
        "# %%\n"
        "from pathlib import Path\n"
        "import microrheology.plotting as plotting\n"
        f"plotting.FIGURE_DIR = Path({str(root / 'figures')!r})\n"
        "plotting.placeholder_figure('figx', 'Fig. X', 'no campaign data: make data')\n")
    assert mod.main() == 1
    err = capsys.readouterr().err
    assert "1 placeholder figure(s)" in err and "figx (Fig. X) by figx.py" in err and "fix: make data" in err
    assert (root / "figures" / "figx.pdf").exists()
    assert mod.main() == 1  # still failing when the notebook is up to date and skipped
    capsys.readouterr()
    monkeypatch.setenv("PLACEHOLDERS", "ok")
    assert mod.main() == 0
    assert "accepted, a draft build" in capsys.readouterr().out


def test_notebooks_run_without_kernel_warnings(fake_repo, capfd):
    """make paper printed eight `[IPKernelApp] WARNING | Kernel is running over TCP without
    encryption` lines (ipykernel >= 7.3): the runner now talks to its kernel over IPC sockets."""
    mod, root = fake_repo
    (root / "analysis" / "quiet.py").write_text("# %%\nprint('ran', 6 * 7)\n")
    assert mod.main() == 0
    out = capfd.readouterr()
    assert "IPKernelApp" not in out.err + out.out, out.err
    assert "ran 42" in (root / "build" / "notebooks" / "quiet.ipynb").read_text()
