"""benchmarks/bench_reference.py: without a reference it says so and exits 0; a bad path is a clear error;
with a (toy) reference's sources it builds them, alternates and prints the ratio."""
import importlib.util
import shutil

import pytest

from microrheology.paths import REPO_ROOT


def _module():
    spec = importlib.util.spec_from_file_location("bench_reference", REPO_ROOT / "benchmarks" / "bench_reference.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_not_given_prints_and_exits_zero(monkeypatch, capsys):
    mod = _module()
    monkeypatch.delenv(mod.ENV_SOURCES, raising=False)
    assert mod.main([]) == 0
    assert f"{mod.ENV_SOURCES} not set" in capsys.readouterr().out


def test_bad_inputs_are_one_line_errors(monkeypatch, tmp_path):
    mod = _module()
    monkeypatch.setenv(mod.ENV_SOURCES, str(tmp_path / "nowhere"))
    with pytest.raises(SystemExit, match="not a folder"):
        mod.main([])
    monkeypatch.setenv(mod.ENV_SOURCES, str(tmp_path))
    with pytest.raises(SystemExit, match=r"no \*\.c files"):
        mod.main([])
    with pytest.raises(SystemExit):
        mod.main(["--pairs", "0"])


@pytest.mark.skipif(shutil.which("cc") is None, reason="no C compiler")
def test_toy_reference_is_built_run_and_compared(monkeypatch, tmp_path, capsys):
    mod = _module()
    toy = '#include <stdio.h>\nint main(void) { printf("Collisions: 1000000\\n"); return 0; }\n'
    (tmp_path / "toy.c").write_text(toy)
    monkeypatch.setenv(mod.ENV_SOURCES, str(tmp_path))
    monkeypatch.setattr(mod, "run_ours", lambda n, collisions: 2.0e6)  # ours is timed elsewhere; here the plumbing
    assert mod.main(["--pairs", "2", "--n", "64"]) == 0
    out = capsys.readouterr().out
    assert out.count("pair ") == 2 and "ours / reference: median" in out
    # the toy reports 1e6 collisions in (much) less than a second: the ratio is ours / (1e6 / wall) < 2
    ratio = float(out.split("median ")[1].split()[0])
    assert 0.0 < ratio < 2.0
    monkeypatch.setenv(mod.ENV_REGEX, r"nothing (\d+)")
    with pytest.raises(SystemExit, match="matches nothing"):
        mod.main(["--pairs", "1"])
