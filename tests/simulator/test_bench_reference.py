"""benchmarks/bench_reference.py: without a reference it says so and exits 0; a bad path is a clear error;
with a (toy) reference's sources it builds them, alternates and prints the ratio."""
import importlib.util
import shutil

import pytest

from microrheology.paths import REPO_ROOT


@pytest.fixture(autouse=True)
def _default_flags(monkeypatch):
    monkeypatch.delenv("CFLAGS", raising=False)       # the user's flags are not the tests' toys'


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
    # ours is timed elsewhere; here the plumbing
    monkeypatch.setattr(mod, "run_ours", lambda n, collisions: (2.0e6, 2.0e6))
    assert mod.main(["--pairs", "2", "--n", "64"]) == 0
    out = capsys.readouterr().out
    assert out.count("pair ") == 2 and "ours / reference: median" in out and "CPU time: median" in out
    # the toy reports 1e6 collisions in (much) less than a second: the ratio is ours / (1e6 / wall) < 2
    ratio = float(out.split("median ")[1].split()[0])
    assert 0.0 < ratio < 2.0
    monkeypatch.setenv(mod.ENV_REGEX, r"nothing (\d+)")
    with pytest.raises(SystemExit, match="matches nothing"):
        mod.main(["--pairs", "1"])


@pytest.mark.skipif(shutil.which("cc") is None, reason="no C compiler")
def test_a_c_file_another_includes_is_not_compiled_twice(monkeypatch, tmp_path, capsys):
    """EDMD's mdSingle.c #includes mt19937ar.c: compiling every *.c defines its functions twice."""
    mod = _module()
    (tmp_path / "rng.c").write_text("int seven(void) { return 7; }\n")
    (tmp_path / "main.c").write_text('#include <stdio.h>\n#include "rng.c"\n'
                                     'int main(void) { printf("Collisions: %d\\n", 1000000 + seven()); return 0; }\n')
    assert [p.rsplit("/", 1)[-1] for p in mod.compiled_sources(str(tmp_path))] == ["main.c"]
    monkeypatch.setenv(mod.ENV_SOURCES, str(tmp_path))
    monkeypatch.setenv(mod.ENV_REGEX, r"Collisions: (\d+)")
    monkeypatch.setattr(mod, "run_ours", lambda n, collisions: (2.0e6, 2.0e6))
    assert mod.main(["--pairs", "1", "--n", "64"]) == 0
    assert "ours / reference: median" in capsys.readouterr().out


@pytest.mark.skipif(shutil.which("cc") is None, reason="no C compiler")
def test_a_failing_build_is_a_one_line_error(monkeypatch, tmp_path):
    mod = _module()
    (tmp_path / "broken.c").write_text("int main(void) { return }\n")
    monkeypatch.setenv(mod.ENV_SOURCES, str(tmp_path))
    with pytest.raises(SystemExit, match="failed on") as err:
        mod.main(["--pairs", "1"])
    assert "\n" not in str(err.value) and "error" in str(err.value)


@pytest.mark.skipif(shutil.which("cc") is None, reason="no C compiler")
def test_cflags_reach_the_compiler(monkeypatch, tmp_path):
    """$CFLAGS replaces the default flags (EDMD's Makefile builds with -Ofast -funroll-loops)."""
    mod = _module()
    (tmp_path / "flag.c").write_text('#ifndef TOY_FLAG\n#error TOY_FLAG not set\n#endif\n'
                                      'int main(void) { return 0; }\n')
    monkeypatch.setenv(mod.ENV_CFLAGS, "-O1 -DTOY_FLAG")
    assert mod.build(str(tmp_path), str(tmp_path)).endswith("reference")
    monkeypatch.setenv(mod.ENV_CFLAGS, "-O1")
    with pytest.raises(SystemExit, match="TOY_FLAG not set"):
        mod.build(str(tmp_path), str(tmp_path))


def test_ours_is_timed_on_the_measurement_stage_and_unpatched_after():
    """run_ours: both rates of a small elastic run are positive and finite (the CPU clock saw the
    measurement chunks: a missed stage would give collisions / 0), and Run._step is restored."""
    mod = _module()
    from microrheology.simulator import run as run_module
    inner = run_module.Run._step
    wall, cpu = mod.run_ours(64, 2e3)
    assert run_module.Run._step is inner
    assert 0.0 < wall < 1e8 and 0.0 < cpu < 1e8
