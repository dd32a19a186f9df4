"""The astpe command on user errors, interruptions and kills: one line, an exit status, no litter.

Every user error gives exit 2 and exactly one line on stderr that names the path (or the case
file, key and value) and what is wrong; no Python traceback.
"""

import errno
import json
import os
import signal
import sqlite3
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pytest

from astpe_mdao import cli
from astpe_mdao.cli import main

ROOT = Path(__file__).resolve().parents[1]
INLET = ROOT / "cases" / "inlet_mach7.toml"
UMDOPT = ROOT / "cases" / "inlet_umdopt.toml"
SEM = ROOT / "cases" / "sem_baseline.toml"
COMBUSTOR = ROOT / "cases" / "combustor_jeta.toml"


def _one_line(err):
    """The single line of ``err`` (asserts there is exactly one and no traceback)."""
    assert "Traceback" not in err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    return lines[0]


def _user_error(capsys, argv):
    """Run ``astpe argv``; assert exit 2 with one 'error: ' line and return that line."""
    assert main([str(a) for a in argv]) == 2
    line = _one_line(capsys.readouterr().err)
    assert line.startswith("error: ")
    return line


# -- output folders ---------------------------------------------------------------------------


@pytest.mark.parametrize(("command", "case"), [("run", INLET), ("optimize", UMDOPT),
                                               ("sensitivities", SEM)])
def test_out_is_an_existing_file(tmp_path, capsys, command, case):
    target = tmp_path / "afile"
    target.write_text("mine\n")
    line = _user_error(capsys, [command, case, "--out", target])
    assert str(target) in line and "not a folder" in line
    assert target.read_text() == "mine\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["afile"]


@pytest.mark.parametrize("command", ["run", "optimize", "sensitivities"])
def test_out_under_an_existing_file(tmp_path, capsys, command):
    target = tmp_path / "afile"
    target.write_text("")
    case = {"run": INLET, "optimize": UMDOPT, "sensitivities": SEM}[command]
    line = _user_error(capsys, [command, case, "--out", target / "sub"])
    assert f"{target / 'sub'}: " in line and f"{target} is a file" in line
    assert target.is_file()


def test_out_read_only_file_system(tmp_path, capsys, monkeypatch):
    """EROFS (root writes through chmod 0o555, so the error is raised where the folder is made)."""

    def read_only(*args, dir=None, **kwargs):
        raise OSError(errno.EROFS, os.strerror(errno.EROFS), dir)

    monkeypatch.setattr(tempfile, "mkdtemp", read_only)
    out = tmp_path / "ro" / "run"
    line = _user_error(capsys, ["run", INLET, "--out", out])
    assert str(out) in line and "Read-only file system" in line
    assert not out.exists()


@pytest.mark.skipif(not Path("/sys/kernel").is_dir(), reason="needs Linux sysfs")
def test_out_where_nothing_can_be_created(capsys):
    """sysfs refuses mkdir, also to root: the real mkdtemp path fails."""
    line = _user_error(capsys, ["run", INLET, "--out", "/sys/astpe_no_such_dir"])
    assert "/sys/astpe_no_such_dir" in line and "cannot write" in line


def test_out_folder_of_other_files_is_refused(tmp_path, capsys):
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "notes.txt").write_text("keep me\n")
    line = _user_error(capsys, ["run", INLET, "--out", mine])
    assert str(mine) in line and "astpe did not write" in line
    assert (mine / "notes.txt").read_text() == "keep me\n"


def test_out_current_folder_or_case_folder_is_refused(tmp_path, capsys, monkeypatch):
    here = tmp_path / "here"
    here.mkdir()
    (here / "summary.json").write_text("{}\n")  # looks like a run folder
    case = here / "case.toml"
    case.write_text(INLET.read_text())
    monkeypatch.chdir(here)
    assert "current folder" in _user_error(capsys, ["run", case, "--out", "."])
    monkeypatch.chdir(tmp_path)
    line = _user_error(capsys, ["run", case, "--out", here])
    assert "holds the case file" in line and str(case) in line
    assert case.exists()


def test_n2_out_errors_and_default_beside_the_run_folder(tmp_path, capsys, monkeypatch):
    folder = tmp_path / "afolder"
    folder.mkdir()
    assert "a folder" in _user_error(capsys, ["n2", INLET, "--out", folder])
    afile = tmp_path / "afile"
    afile.write_text("")
    line = _user_error(capsys, ["n2", INLET, "--out", afile / "n2.html"])
    assert f"{afile} is a file" in line
    # The default never writes into (and so never overwrites) an earlier run's DIR/n2.html.
    monkeypatch.chdir(tmp_path)
    run_n2 = tmp_path / "out" / "inlet_mach7" / "n2.html"
    run_n2.parent.mkdir(parents=True)
    run_n2.write_text("the run's own N2\n")
    assert main(["n2", str(INLET)]) == 0
    assert "out/inlet_mach7_n2.html" in capsys.readouterr().out
    assert (tmp_path / "out" / "inlet_mach7_n2.html").stat().st_size > 10000
    assert run_n2.read_text() == "the run's own N2\n"


# -- case files, databases, mechanisms --------------------------------------------------------


@pytest.mark.parametrize("command", ["run", "check", "n2", "optimize", "sensitivities"])
def test_missing_or_folder_case_file(tmp_path, capsys, command):
    missing = tmp_path / "nope.toml"
    line = _user_error(capsys, [command, missing])
    assert str(missing) in line and "No such file" in line
    line = _user_error(capsys, [command, tmp_path])
    assert str(tmp_path) in line and "Is a directory" in line


def test_case_for_another_command(capsys):
    line = _user_error(capsys, ["optimize", INLET])
    assert str(INLET) in line and "astpe run" in line
    line = _user_error(capsys, ["sensitivities", INLET])
    assert str(INLET) in line and "study 'sem'" in line


def test_report_on_what_is_not_a_recorder_database(tmp_path, capsys):
    missing = tmp_path / "nope.sql"
    assert "no such file" in _user_error(capsys, ["report", missing])
    assert "a folder" in _user_error(capsys, ["report", tmp_path])
    empty = tmp_path / "empty.sql"
    empty.write_text("")
    assert "empty file" in _user_error(capsys, ["report", empty])
    text = tmp_path / "text.sql"
    text.write_text("not a database\n")
    line = _user_error(capsys, ["report", text])
    assert str(text) in line and "not an SQLite database" in line
    foreign = tmp_path / "foreign.sql"
    with sqlite3.connect(foreign) as con:
        con.execute("CREATE TABLE t (x)")
    con.close()
    line = _user_error(capsys, ["report", foreign])
    assert str(foreign) in line and "not an OpenMDAO recorder file" in line
    assert sorted(p.name for p in tmp_path.iterdir()) == ["empty.sql", "foreign.sql", "text.sql"]


def test_report_plots_folder_is_a_file(tmp_path, capsys):
    afile = tmp_path / "afile"
    afile.write_text("")
    line = _user_error(capsys, ["report", tmp_path / "cases.sql", "--plots", afile])
    assert str(afile) in line and "not a folder" in line


def _mechanism_case(tmp_path, mechanism):
    text = COMBUSTOR.read_text()
    lines = [ln for ln in text.splitlines() if ln.startswith("mechanism = ")]
    assert len(lines) == 1
    return _write(tmp_path, text.replace(lines[0], f'mechanism = "{mechanism}"'))


def _write(tmp_path, text, name="case.toml"):
    p = tmp_path / name
    p.write_text(text)
    return p


def test_missing_mechanism_is_one_clean_line(tmp_path, capsys):
    case = _mechanism_case(tmp_path, "nonexistent.yaml")
    line = _user_error(capsys, ["check", case])
    assert f'{case}: vehicle.combustor.mechanism = "nonexistent.yaml": ' in line
    assert "Input file nonexistent.yaml not found" in line
    assert "*" not in line and "thrown by" not in line


def test_garbage_mechanism_names_the_yaml_error(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text("phases:\n  - name: gas\n   bad: [\n")
    case = _mechanism_case(tmp_path, bad)
    line = _user_error(capsys, ["check", case])
    assert "vehicle.combustor.mechanism" in line
    assert f"Error on line 3 of {bad}: end of sequence not found" in line
    assert "*" not in line and "|" not in line


def test_mechanism_error_reason_and_error():
    import cantera as ct

    from astpe_mdao.chemistry.mechanism import (
        MechanismError,
        load_mechanism,
        mechanism_error_reason,
    )

    with pytest.raises(ct.CanteraError) as info:
        ct.Solution("astpe_no_such_mechanism.yaml")
    raw = str(info.value)
    assert raw.count("\n") > 4 and "*****" in raw  # the banner this function strips
    reason = mechanism_error_reason(info.value)
    assert "\n" not in reason and "*" not in reason
    assert reason.startswith("Input file astpe_no_such_mechanism.yaml not found in directories")
    with pytest.raises(MechanismError) as err:
        load_mechanism("astpe_no_such_mechanism.yaml")
    assert isinstance(err.value, ValueError)
    assert str(err.value) == f"cannot load mechanism astpe_no_such_mechanism.yaml: {reason}"
    assert mechanism_error_reason(err.value) == reason
    with pytest.raises(MechanismError, match="a folder, not a mechanism file"):
        load_mechanism(ROOT / "cases")


# -- unexpected errors ------------------------------------------------------------------------


def test_unexpected_error_is_one_line_with_the_debug_hint(capsys, monkeypatch):
    def boom(path):
        raise RuntimeError("something broke\nsecond line")

    monkeypatch.setattr(cli, "_load", boom)
    assert main(["check", str(INLET)]) == 1
    line = _one_line(capsys.readouterr().err)
    assert line == ("error: RuntimeError: something broke (run with --debug for the traceback)")
    with pytest.raises(RuntimeError, match="something broke"):
        main(["check", str(INLET), "--debug"])


def test_os_error_on_a_path_is_a_user_error(capsys, monkeypatch):
    def denied(path):
        raise PermissionError(errno.EACCES, os.strerror(errno.EACCES), "/some/where/case.toml")

    monkeypatch.setattr(cli, "_load", denied)
    line = _user_error(capsys, ["check", INLET])
    assert line == "error: /some/where/case.toml: Permission denied"


# -- interruptions, kills and the scratch folder ----------------------------------------------


def test_interrupt_in_process_leaves_nothing(tmp_path, capsys, monkeypatch):
    import astpe_mdao.problem

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(astpe_mdao.problem, "build_problem", interrupted)
    assert main(["run", str(INLET), "--out", str(tmp_path / "run")]) == 130
    assert _one_line(capsys.readouterr().err) == "interrupted"
    assert list(tmp_path.iterdir()) == []


def _start(tmp_path, *argv):
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    return subprocess.Popen([sys.executable, "-m", "astpe_mdao.cli", *map(str, argv)],
                            cwd=tmp_path, env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)


def _scratch(folder):
    return [p for p in folder.iterdir() if ".astpe-" in p.name]


def _wait_for(proc, condition, timeout=300.0):
    """Poll until ``condition()`` (True) or the process ends (fails the test)."""
    t_end = time.monotonic() + timeout
    while not condition():
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() < t_end, "timed out"
        time.sleep(0.2)


@pytest.mark.slow
@pytest.mark.parametrize(("sig", "code", "word"), [(signal.SIGINT, 130, "interrupted"),
                                                    (signal.SIGTERM, 143, "terminated")])
def test_signal_during_run_exits_cleanly(tmp_path, sig, code, word):
    """Ctrl-C (or kill) while the SEM baseline computes: one line, no DIR, no scratch folder."""
    proc = _start(tmp_path, "run", SEM, "--out", tmp_path / "run")
    try:
        _wait_for(proc, lambda: _scratch(tmp_path))
        time.sleep(3.0)  # into the model set-up and analysis
        assert proc.poll() is None
        proc.send_signal(sig)
        _, err = proc.communicate(timeout=120)
    finally:
        proc.kill()
    assert proc.returncode == code
    assert _one_line(err) == word
    assert list(tmp_path.iterdir()) == []


@pytest.mark.slow
def test_interrupted_optimize_keeps_its_run_file(tmp_path):
    out = tmp_path / "run"
    proc = _start(tmp_path, "optimize", UMDOPT, "--out", out)
    try:
        _wait_for(proc, lambda: (out / "cases.sql").exists())
        time.sleep(2.0)
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=120)
    finally:
        proc.kill()
    assert proc.returncode == 130
    line = _one_line(err)
    assert line.startswith("interrupted: ") and "--resume" in line and str(out) in line
    assert (out / "cases.sql").exists()


@pytest.mark.slow
def test_next_run_sweeps_the_scratch_folder_of_a_killed_run(tmp_path, capsys):
    proc = _start(tmp_path, "run", SEM, "--out", tmp_path / "killed")
    try:
        _wait_for(proc, lambda: _scratch(tmp_path))
        time.sleep(1.0)
    finally:
        proc.kill()  # SIGKILL: no clean-up runs
        proc.communicate()
    (left,) = _scratch(tmp_path)
    assert left.name.startswith(f".killed.astpe-{proc.pid}-")
    assert main(["run", str(INLET), "--out", str(tmp_path / "next")]) == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["next"]


def _ended_pid():
    """The pid of a process that has ended (and been reaped)."""
    p = subprocess.Popen([sys.executable, "-c", "pass"])
    p.wait()
    return p.pid


def _make_scratch(folder, name, owner=None):
    d = folder / name
    d.mkdir()
    (d / "summary.json").write_text("{}\n")
    if owner is not None:
        (d / cli._SCRATCH_OWNER).write_text(json.dumps(owner))
    return d


@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="needs Linux /proc")
def test_sweep_removes_only_stale_scratch_of_astpe(tmp_path):
    import socket

    host = socket.gethostname()
    dead = _ended_pid()
    live = os.getppid()  # the process that started pytest: alive throughout
    live_start = cli._proc_stat(live)[1]
    keep = [
        _make_scratch(tmp_path, f".a.astpe-{live}-x1", {"host": host, "start": live_start}),
        _make_scratch(tmp_path, f".a.astpe-{os.getpid()}-x2"),  # this very process
        _make_scratch(tmp_path, f".a.astpe-{dead}-x3", {"host": "another-host", "start": 1}),
        _make_scratch(tmp_path, f".a.{dead}-x4"),  # not astpe's pattern
        _make_scratch(tmp_path, f"a.astpe-{dead}-x5"),  # not hidden: not astpe's pattern
    ]
    (tmp_path / f".a.astpe-{dead}-x6").write_text("a file, not a scratch folder")
    gone = [
        _make_scratch(tmp_path, f".a.astpe-{dead}-x7", {"host": host, "start": 1}),
        _make_scratch(tmp_path, f".a.astpe-{dead}-x8"),  # killed before its owner file
        _make_scratch(tmp_path, f".a.astpe-{dead}-x9-old"),  # a DIR being replaced
        # The pid is alive but started at another time: a re-used pid, the run has ended.
        _make_scratch(tmp_path, f".a.astpe-{live}-y1", {"host": host, "start": live_start + 1}),
    ]
    cli._sweep_stale_scratch(tmp_path)
    assert all(d.is_dir() for d in keep)
    assert (tmp_path / f".a.astpe-{dead}-x6").is_file()
    assert not any(d.exists() for d in gone)


def test_scratch_folder_carries_its_owner(tmp_path):
    out = tmp_path / "run"
    tmp = cli._scratch_dir(out)
    try:
        assert cli._SCRATCH_NAME.match(tmp.name) and tmp.parent == tmp_path
        owner = json.loads((tmp / cli._SCRATCH_OWNER).read_text())
        assert owner["pid"] == os.getpid()
        cli._sweep_stale_scratch(tmp_path)  # its owner runs: kept
        assert tmp.is_dir()
        (tmp / "summary.json").write_text("{}\n")
        cli._replace_dir(tmp, out)
    finally:
        import shutil

        shutil.rmtree(tmp, ignore_errors=True)
    assert sorted(p.name for p in out.iterdir()) == ["summary.json"]  # owner file not moved
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run"]
