"""Corrupted state and hostile environments (issue 31): one reader of JSON records
(``provenance.read_record``) and one parser of SHA256SUMS, used by every reader of the campaign's
cache and of calibrations; one function that prepares a writable folder (``paths.writable_dir``),
used wherever the package writes a cache, calibration or audit folder, before the work; typed
tables read back cell by cell; tasks checked field by field. Each failure is one line naming the
file (or the field) and what is wrong."""
import json
import math
import os

import pytest

from microrheology import paths, provenance
from microrheology.campaign import checksums, plan as campaign_plan, status as campaign_status, tables, verify, workflow
from microrheology.campaign import executors, tasks as campaign
from microrheology.simulator import SimulationParameters, calibration

from test_workflow import _tiny

#: JSON files that are no record, each as bytes, with what the one-line error says
BAD_JSON = {
    "a list": (b"[1, 2]", "holds a list, not a JSON object"),
    "null": (b"null", "holds null, not a JSON object"),
    "a string": (b'"x"', "holds a string, not a JSON object"),
    "deeply nested": (b"[" * 100000 + b"]" * 100000, "nested too deeply"),
    "not JSON": (b"{\"key\": ", "is not valid JSON"),
    "binary": (b"\x89PNG\r\n\x1a\n\x00\xff", "is not UTF-8 text"),
}


@pytest.mark.parametrize("name", list(BAD_JSON))
def test_the_record_reader_refuses_what_is_no_record_in_one_line(tmp_path, name):
    data, says = BAD_JSON[name]
    path = tmp_path / "r.json"
    path.write_bytes(data)
    with pytest.raises(provenance.RecordError) as err:
        provenance.read_record(path, {"key": str})
    assert str(err.value).startswith(f"{path}: ") and says in str(err.value) and "\n" not in str(err.value)


def test_the_record_reader_checks_fields_and_their_types(tmp_path):
    path = tmp_path / "r.json"
    path.write_text(json.dumps({"key": "a", "n": True, "x": 1}))
    assert provenance.read_record(path, {"key": str, "x": float})["x"] == 1  # a float field takes integers
    with pytest.raises(provenance.RecordError, match="has no field 'seed'"):
        provenance.read_record(path, {"seed": int})
    with pytest.raises(provenance.RecordError, match="field 'n' is true or false, expected an integer"):
        provenance.read_record(path, {"n": int})  # JSON true is no number
    with pytest.raises(provenance.RecordError, match="is a directory"):
        provenance.read_record(tmp_path, {})


@pytest.mark.parametrize("name", list(BAD_JSON) + ["a dict without its fields", "parameters edited"])
def test_status_and_tables_only_name_a_cache_record_that_is_no_record(full, name):
    """A record whose JSON was a list, null or deeply nested: AttributeError / RecursionError
    tracebacks in ``campaign --status`` and ``--tables-only``."""
    cache, records = full
    path = cache / f"{records[0]['key']}.json"
    if name == "a dict without its fields":
        path.write_text(json.dumps({"key": records[0]["key"], "complete": True}))
    elif name == "parameters edited":  # content hash recomputed: only the key check sees it
        rec = json.loads(path.read_text())
        rec["parameters"]["pulling_force"] = 7.0
        rec["content_sha256"] = campaign.content_hash(rec)
        path.write_text(json.dumps(rec))
    else:
        path.write_bytes(BAD_JSON[name][0])
    assert campaign.load_valid(cache, records[0]["key"]) is None
    text = workflow.status(quick=False, workers=1)
    assert "damaged cache entries (1;" in text and f"{path}: " in text
    with pytest.raises(ValueError) as err:
        workflow.rebuild_tables(quick=False, say=lambda line: None)
    assert str(err.value).startswith(f"{path}: ") and "\n" not in str(err.value)


def test_a_runs_folder_that_is_a_file_is_named(full, tmp_path):
    cache, _ = full
    for f in cache.iterdir():
        f.unlink()
    cache.rmdir()
    cache.write_text("not a folder")
    assert f"the campaign cache {cache} is not a folder" in workflow.status(quick=False, workers=1)
    with pytest.raises(ValueError, match=f"campaign cache: cannot write into folder {cache} "
                                         r"\(a file is in its place or above it\)"):
        workflow.rebuild_tables(quick=False, say=lambda line: None)


def test_a_sha256sums_that_is_a_directory_is_refused_before_any_table_is_written(full, tmp_path):
    """With git the checksums are not read for the check, but a directory in their place was
    found only after the three tables had been rewritten."""
    import subprocess

    subprocess.run(["git", "init", "-q"], cwd=tmp_path, check=True)
    subprocess.run(["git", "-c", "user.name=t", "-c", "user.email=t@t", "commit", "-q", "--allow-empty", "-m", "x"],
                   cwd=tmp_path, check=True)
    (tmp_path / "SHA256SUMS").unlink()
    (tmp_path / "SHA256SUMS").mkdir()
    table = tmp_path / "campaign" / "friction.csv"
    table.write_text("sentinel")
    with pytest.raises(ValueError, match="data/SHA256SUMS must be a file path, not an existing directory"):
        workflow.rebuild_tables(quick=False, accept_changed=True, say=lambda line: None)
    assert table.read_text() == "sentinel"


@pytest.mark.parametrize("content, says", [
    (None, "is not a file"),                                     # a directory
    ("0123  campaign/runs/a.json\n", "line 1: .* is not '<64 hex digits>  <path>'"),
    ("a" * 64 + "\n", "line 1"),                                  # "not enough values to unpack"
    ("a" * 64 + "  x\nb" * 1 + " y\n", "line 2"),
])
def test_a_damaged_sha256sums_is_named_with_its_line(full, tmp_path, content, says):
    sums = tmp_path / "SHA256SUMS"
    sums.unlink()
    if content is None:
        sums.mkdir()
    else:
        sums.write_text(content)
    for call in (lambda: checksums.changed_inputs(tmp_path), lambda: workflow.status(quick=False, workers=1),
                 lambda: workflow.rebuild_tables(quick=False, say=lambda line: None)):
        with pytest.raises(ValueError, match=f"{sums}.*{says}"):
            call()


# ---------------------------------------------------------------- tables read back
def _table(tmp_path, body: str):
    path = tmp_path / "runs.csv"
    path.write_text(",".join(tables.RUN_COLUMNS) + "\n" + body)
    return path


def _row(**change):
    cells = {c: "1" for c in tables.RUN_COLUMNS}
    cells.update(key="abc", stationary="True", superseded="False")
    cells.update(change)
    return ",".join(cells[c] for c in tables.RUN_COLUMNS) + "\n"


@pytest.mark.parametrize("body, says", [
    (_row(friction="fast"), r"line 2, column friction: 'fast' is not a number"),
    (_row(seed="1.5"), r"line 2, column seed: '1.5' is not an integer"),
    (_row(stationary="yes"), r"line 2, column stationary: 'yes' is not True, False or empty"),
    (_row() + "abc,1,2\n", f"line 3: 3 cells, the header has {len(tables.RUN_COLUMNS)}"),
    (_row().rstrip("\n") + ",extra\n", f"line 2: {len(tables.RUN_COLUMNS) + 1} cells"),
])
def test_read_table_names_the_line_and_column_of_a_bad_cell(tmp_path, body, says):
    """A bad cell, a short or a long row: KeyError / misnamed errors."""
    path = _table(tmp_path, body)
    assert len(tables.read_table(_table(tmp_path, _row()))) == 1
    path = _table(tmp_path, body)
    with pytest.raises(ValueError, match=f"^{path} {says}"):
        tables.read_table(path)


def test_read_table_refuses_a_binary_file_and_a_directory(tmp_path):
    path = tmp_path / "x.csv"
    path.write_bytes(b"\x89PNG\r\n\x1a\n\x00\xff\xfe")
    with pytest.raises(ValueError, match=f"^{path}: not a CSV text table"):
        tables.read_table(path)
    with pytest.raises(ValueError, match=f"^{tmp_path}: is a directory"):
        tables.read_table(tmp_path)


# ---------------------------------------------------------------- tasks
@pytest.mark.parametrize("parameters, seed, says", [
    ({"pulling_force": math.nan}, 1, "parameter 'pulling_force' must be a finite JSON value"),
    ({"pulling_force": math.inf}, 1, "parameter 'pulling_force' must be a finite JSON value"),
    ({"duration": {1, 2}}, 1, "parameter 'duration' must be a finite JSON value"),
    ({"duration": [1.0, math.nan]}, 1, "parameter 'duration'"),
    ({1: 2.0}, 1, "parameter names must be strings"),
    ({"duration": 1.0}, "7", "seed must be an integer in \\[0, 2\\*\\*64\\), got '7'"),
    ({"duration": 1.0}, True, "seed must be an integer"),
    ({"duration": 1.0}, -1, "seed must be an integer"),
    ({"duration": 1.0}, 2**64, "seed must be an integer"),
    ("duration=1", 1, "parameters must be a dict"),
])
def test_a_task_names_its_bad_field(parameters, seed, says):
    """A Task with NaN, a string seed or an unserialisable value: errors that did not name the field."""
    with pytest.raises(ValueError, match=f"^Task {says}"):
        campaign.Task("simulate", parameters, seed)


def test_a_good_task_keeps_its_key():
    """The check adds nothing to the key: a planned task's key is what it was (the cache holds it)."""
    t = _tiny()
    assert t.key("7") == campaign.Task("simulate", dict(t.parameters), 1).key("7")
    import numpy as np
    assert campaign.Task("simulate", t.parameters, np.int64(1)).key("7") == t.key("7")


def test_a_missing_tls_file_is_named():
    """FileNotFoundError without the file's name."""
    import dask

    with dask.config.set({"distributed.comm.tls.ca-file": "/nonexistent/ca.pem",
                          "distributed.comm.tls.client.cert": "/nonexistent/dask.pem"}):
        with pytest.raises(ValueError, match="the TLS file /nonexistent/ca.pem .*CA_FILE.* does not exist"):
            executors.executor_for("tls://127.0.0.1:8786")


def test_quick_status_on_an_empty_cache_prices_every_point(tmp_path, monkeypatch):
    """``campaign --quick --status`` on an empty cache printed "nan" CPU hours."""
    text = campaign_status.status_report(campaign_plan.plan(quick=True), [], 2)
    assert "nan" not in text
    total = next(line for line in text.splitlines() if line.startswith("all"))
    assert float(total.split()[4]) > 0 and "simulator/cost.py's estimate" in text


# ---------------------------------------------------------------- calibrations
TINY_HOST = dict(packing_fraction=0.3, restitution=0.9, bare_friction=1.0, driving_temperature="auto",
                 force=5.0, particles=30, duration=20.0, equilibration=0.5)


def _no_measuring(*a, **k):
    pytest.fail("measured although the result could not be kept")


@pytest.mark.parametrize("name", list(BAD_JSON) + ["a directory", "no driving_temperature"])
def test_a_user_calibration_that_is_no_record_is_named(tmp_path, monkeypatch, name):
    """A user calibration file that is a list, a string or a directory: tracebacks."""
    monkeypatch.setenv("MICRORHEOLOGY_USER_CALIBRATION_DIR", str(tmp_path))
    p = SimulationParameters(**TINY_HOST, seed=1)
    key = calibration.calibration_key(p)
    path = tmp_path / calibration.file_name(key)
    if name == "a directory":
        path.mkdir()
    elif name == "no driving_temperature":
        path.write_text(json.dumps({"key": key}))
    else:
        path.write_bytes(BAD_JSON[name][0])
    with pytest.raises(ValueError) as err:
        calibration.calibrated_driving_temperature(p, _no_measuring)
    text = str(err.value)
    assert text.startswith(f"calibration {path}") and "\n" not in text


def test_a_user_calibration_of_a_huge_driving_temperature_is_refused(tmp_path, monkeypatch):
    """T_dr = 1e300 with a valid content hash: SimulationStuckError (the clock bound was checked at T = 1)."""
    monkeypatch.setenv("MICRORHEOLOGY_USER_CALIBRATION_DIR", str(tmp_path))
    p = SimulationParameters(**TINY_HOST, seed=1)
    key = calibration.calibration_key(p)
    path = tmp_path / calibration.file_name(key)
    for td, ok in ((1.2, True), (1e300, False)):
        rec = {"key": key, "driving_temperature": td}
        rec["content_sha256"] = provenance.content_hash(rec)
        path.write_text(json.dumps(rec))
        if ok:
            assert calibration.calibrated_driving_temperature(p, _no_measuring) == 1.2
        else:
            with pytest.raises(ValueError, match=f"calibration {path}: its driving temperature 1e.300 cannot be "
                                                 "simulated .*driving_temperature: the run's clock"):
                calibration.calibrated_driving_temperature(p, _no_measuring)


# ---------------------------------------------------------------- writable folders
def _hostile(kind: str, tmp_path, monkeypatch) -> tuple[str, str]:
    """Set up one hostile environment for the user calibration folder; (folder named, variable named)."""
    for var in ("MICRORHEOLOGY_USER_CALIBRATION_DIR", "XDG_CACHE_HOME"):
        monkeypatch.delenv(var, raising=False)
    if kind == "XDG_CACHE_HOME a file":
        (tmp_path / "cachefile").write_text("x")
        monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cachefile"))
        return str(tmp_path / "cachefile" / "microrheology" / "calibration"), "MICRORHEOLOGY_USER_CALIBRATION_DIR"
    if kind == "~/.cache a file":
        (tmp_path / ".cache").write_text("x")
        monkeypatch.setenv("HOME", str(tmp_path))
        return str(tmp_path / ".cache" / "microrheology"), "XDG_CACHE_HOME"
    if kind == "the calibration folder a file":
        (tmp_path / "user").write_text("x")
        monkeypatch.setenv("MICRORHEOLOGY_USER_CALIBRATION_DIR", str(tmp_path / "user"))
        return str(tmp_path / "user"), "MICRORHEOLOGY_USER_CALIBRATION_DIR"
    # HOME read-only: a folder of sysfs, which even root cannot write into
    home = "/sys/kernel"
    try:
        paths.writable_dir(f"{home}/.cache", None, "probe")
        pytest.skip(f"{home} is writable here")
    except ValueError:
        pass
    monkeypatch.setenv("HOME", home)
    return f"{home}/.cache", "XDG_CACHE_HOME"


@pytest.mark.parametrize("kind", ["XDG_CACHE_HOME a file", "~/.cache a file", "the calibration folder a file",
                                  "HOME read-only"])
def test_a_calibration_that_cannot_be_kept_is_refused_before_it_is_measured(tmp_path, monkeypatch, kind):
    """HOME read-only, ~/.cache or $XDG_CACHE_HOME a file: the calibration was measured (up to a
    minute), then a NotADirectoryError / FileExistsError / OSError traceback."""
    folder, variable = _hostile(kind, tmp_path, monkeypatch)
    p = SimulationParameters(**dict(TINY_HOST, packing_fraction=0.31), seed=1)
    with pytest.raises(ValueError) as err:
        calibration.calibrated_driving_temperature(p, _no_measuring)
    text = str(err.value)
    assert text.startswith("user calibration: cannot write into folder ") and folder in text
    assert variable in text and "\n" not in text


@pytest.mark.parametrize("variable, what", [("MICRORHEOLOGY_AUDIT_DIR", "audit"),
                                            ("MICRORHEOLOGY_USER_CALIBRATION_DIR", "user calibration"),
                                            ("MICRORHEOLOGY_CALIBRATION_DIR", "calibration")])
def test_the_folder_function_names_the_folder_and_its_variable(tmp_path, variable, what):
    (tmp_path / "f").write_text("x")
    for folder, reason in ((tmp_path / "f", "a file is in its place"),
                           (tmp_path / "f" / "sub", "a file is in its place")):
        with pytest.raises(ValueError, match=f"^{what}: cannot write into folder {folder} \\({reason}.*set {variable}"):
            paths.writable_dir(folder, variable, what)
    assert paths.writable_dir(tmp_path / "new" / "deep", variable, what).is_dir()


def test_an_audit_whose_folder_is_a_file_is_refused_before_re_simulating(full, tmp_path, monkeypatch):
    """``campaign --verify --sample`` re-simulated, then failed writing its verdict (the audit folder a file)."""
    (tmp_path / "auditfile").write_text("x")
    monkeypatch.setenv("MICRORHEOLOGY_AUDIT_DIR", str(tmp_path / "auditfile"))
    monkeypatch.setattr(verify, "verify_record", lambda *a, **k: pytest.fail("re-simulated"))
    with pytest.raises(ValueError, match=f"^audit: cannot write into folder {tmp_path / 'auditfile'} .*"
                                         "set MICRORHEOLOGY_AUDIT_DIR"):
        workflow.verify(quick=False, sample=1, say=lambda line: None)
    monkeypatch.setenv("MICRORHEOLOGY_AUDIT_DIR", str(tmp_path / "audit"))
    (tmp_path / "audit" / "verification.csv").mkdir(parents=True)  # the log itself a directory
    with pytest.raises(ValueError, match="audit log must be a file path"):
        workflow.verify(quick=False, sample=1, say=lambda line: None)


def test_every_folder_the_package_writes_goes_through_the_folder_function():
    """The family: a mkdir of a cache, calibration or audit folder anywhere else would bypass it
    (the numba cache of the package's __init__ goes through it too)."""
    import pathlib
    import re

    src = pathlib.Path(paths.__file__).parent
    writers = [f"{p.relative_to(src)}" for p in src.rglob("*.py")
               for line in p.read_text().splitlines() if re.search(r"\.mkdir\(|makedirs\(", line)]
    # provenance: the atomic writes' own folder (every caller above has prepared it); paths: the
    # function itself; plotting: the placeholder log of the notebook runner (build/)
    assert sorted(set(writers)) == ["paths.py", "plotting.py", "provenance.py"]


def test_an_unwritable_numba_cache_is_said_in_one_line_and_the_import_goes_on(tmp_path):
    """~/.cache a file: the numba cache was silently dropped (every run compiled again)."""
    import subprocess
    import sys

    (tmp_path / "cachefile").write_text("x")
    env = dict(os.environ, MICRORHEOLOGY_NUMBA_CACHE=str(tmp_path / "cachefile"))
    done = subprocess.run([sys.executable, "-c", "import microrheology"], env=env, capture_output=True, text=True,
                          timeout=120)
    assert done.returncode == 0
    assert done.stderr.strip().splitlines() == [
        f"numba cache: cannot write into folder {done.stderr.split('folder ')[1].split(' (')[0]} (a file is in its "
        "place or above it); set MICRORHEOLOGY_NUMBA_CACHE to a writable folder (the kernels are compiled "
        "without this cache)"]
    assert str(tmp_path / "cachefile") in done.stderr


def test_prune_deletes_what_killed_runs_left_and_keeps_what_a_run_holds(tmp_path, monkeypatch, capsys):
    """SIGTERM during a checkpoint write left ``.KEY.sim.checkpoint.npz.XXXX.tmp`` in the cache, and
    ``--prune`` neither deleted nor reported it."""
    import fcntl

    planned, busy = _tiny(force=5.0), _tiny(force=6.0)
    monkeypatch.setattr(campaign_plan, "plan", lambda quick=False: {"friction": [planned, busy]})
    cache = tmp_path / "quick" / "runs"
    monkeypatch.setattr(paths, "QUICK_CACHE", cache)
    cache.mkdir(parents=True)
    k = planned.key()
    checkpoint = cache / f"{k}.sim.checkpoint.npz"            # resumable: kept
    tmp = cache / f".{k}.sim.checkpoint.npz.abc123.tmp"       # a write cut short: deleted
    dead = cache / f".{k}.claim"                              # a claim of a killed run: deleted
    held = cache / f".{busy.key()}.claim"                     # a claim some process holds: kept
    for f in (checkpoint, tmp, dead, held):
        f.write_bytes(b"x")
    fd = os.open(held, os.O_RDWR)
    fcntl.flock(fd, fcntl.LOCK_EX)
    try:
        assert workflow.prune(quick=True, dry_run=True) == [dead, tmp]
        assert tmp.exists() and f"would delete {tmp} (left by a killed run)" in capsys.readouterr().out
        assert workflow.prune(quick=True) == [dead, tmp]
        assert not tmp.exists() and not dead.exists() and checkpoint.exists() and held.exists()
    finally:
        os.close(fd)
