"""Report sets under signals and concurrency: a signalled run leaves the old set or the new one, never a mix;
a second run into the same folder waits; a signal inside an engine's solver is an interrupt; the slab study's
workers end with the command. (Split from test_report_io.py so that the two run on different test workers.)"""

import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from conftest import signal_after

RUN = [sys.executable, "-m", "compare.run"]
SIGNAL_EXIT_S = 2.0  # the bound: a signalled run ends, workers included, within 2 s


def manifest_is_whole(folder: Path) -> dict:
    """The set's manifest lists exactly its other files, with their SHA-256."""
    import hashlib

    manifest = json.loads((folder / "manifest.json").read_text())["files"]
    assert set(manifest) == {p.name for p in folder.iterdir()} - {"manifest.json"}
    for name, entry in manifest.items():
        assert hashlib.sha256((folder / name).read_bytes()).hexdigest() == entry["sha256"], name
    return manifest


FAST = ["--quick", "--model", "exudyn", "--heights", "0.15"]  # a height the source makes no claim at: no claim readings to run


def test_a_signalled_run_leaves_the_old_set_or_the_new_one(tmp_path):
    """The old set is written by the one writer every command uses (ReportSet: a whole set with its manifest;
    a full report for it cost 5 s of the suite); a run signalled while it starts or while its engine runs leaves
    it as it was, a run that finishes replaces it."""
    from compare.report.output import ReportSet

    with ReportSet(str(tmp_path), "bump_audit") as files:
        files.path("bump_audit.json").write_text('{"the old set": true}')
        files.commit()
    old = manifest_is_whole(tmp_path / "bump_audit")
    outcomes = set()
    for delay in (0.5, 2.0):  # while the command starts; while the engine runs
        process = subprocess.Popen([*RUN, *FAST, "--out", str(tmp_path)], stderr=subprocess.PIPE, text=True)
        time.sleep(delay)
        sent = time.perf_counter()
        process.send_signal(signal.SIGTERM)
        code = process.wait(timeout=30)
        took = time.perf_counter() - sent
        assert took < SIGNAL_EXIT_S or code == 0, (delay, code, took)
        current = manifest_is_whole(tmp_path / "bump_audit")
        outcomes.add("old" if current == old else "new")
        # 130: interrupted by the handler; -15: killed before Python had started main (nothing begun)
        assert code in (0, 130, -signal.SIGTERM), process.stderr.read()
        assert (current == old) == (code != 0)
        assert [p.name for p in tmp_path.iterdir()] == ["bump_audit"]  # no staging or stale folders
    assert "old" in outcomes  # at least one signal arrived mid-run


def test_a_signal_inside_the_write_probe_leaves_no_probe_folder(tmp_path, monkeypatch):
    """--out is checked by making and removing a probe folder; a signal between the two (seen once in a CI run: a
    '.bump_audit.probe.*' folder left beside the set) is raised after the removal."""
    import tempfile

    from compare import run as run_module
    from models import interrupts

    monkeypatch.setattr(run_module.tempfile, "mkdtemp", signal_after(tempfile.mkdtemp))
    end = interrupts.install()
    try:
        with pytest.raises(KeyboardInterrupt):
            run_module.check_output_folder(tmp_path)
    finally:
        end()
    assert list(tmp_path.iterdir()) == []


def test_a_signal_as_the_staging_folder_is_made_leaves_no_folder(tmp_path, monkeypatch):
    """The staging folder made and recorded in one step (a signal in between left a '.bump_audit.*.partial' folder
    until the next run's recovery); the set is not entered, and its lock is released."""
    import tempfile

    from compare.report import output
    from models import interrupts

    monkeypatch.setattr(output.tempfile, "mkdtemp", signal_after(tempfile.mkdtemp))
    end = interrupts.install()
    try:
        with pytest.raises(KeyboardInterrupt), output.ReportSet(str(tmp_path), "bump_audit"):
            pytest.fail("the set is not entered after the signal")
    finally:
        end()
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("swap", ["_exchange", "rename"])
def test_a_signal_as_the_new_set_is_put_in_place_is_after_the_commit(tmp_path, monkeypatch, swap):
    """The new set put in place (by the atomic exchange, or the two renames where the system has none) and the
    commit recorded in one step: a signal there is raised after it, so the run knows its new set is written
    (before, it reported 'nothing written' over the new set). No staging or old folder is left."""
    import os

    from compare.report import output
    from models import interrupts

    with output.ReportSet(str(tmp_path), "bump_audit") as files:
        files.path("who.txt").write_text("old")
        files.commit()
    if swap == "_exchange":
        monkeypatch.setattr(output, "_exchange", signal_after(output._exchange))
    else:
        monkeypatch.setattr(output, "_exchange", lambda first, second: False)
        monkeypatch.setattr(output.os, "rename", signal_after(os.rename))
    end = interrupts.install()
    report = output.ReportSet(str(tmp_path), "bump_audit")
    try:
        with pytest.raises(KeyboardInterrupt), report as files:
            files.path("who.txt").write_text("new")
            files.commit()
    finally:
        end()
    assert report.committed and (tmp_path / "bump_audit" / "who.txt").read_text() == "new"
    assert [p.name for p in tmp_path.iterdir()] == ["bump_audit"]


WRITER = """
import sys, time
from pathlib import Path
from compare.report.output import ReportSet
with ReportSet(sys.argv[1], "bump_audit") as files:
    files.path("who.txt").write_text(sys.argv[2])
    go = Path(sys.argv[3]) if len(sys.argv) > 3 else None
    while go is not None and not go.exists():  # the set held until the test says go
        time.sleep(0.01)
    files.commit()
"""


def test_a_second_run_into_the_same_folder_waits(tmp_path):
    """Every command writes through compare.output.ReportSet: two writers into one folder, the second
    started while the first holds the set (the first commits only once the second has said it waits), end with
    the second's whole set and no staging folder left."""
    out, go = tmp_path / "out", tmp_path / "go"
    first = subprocess.Popen([sys.executable, "-c", WRITER, str(out), "first", str(go)], stderr=subprocess.PIPE, text=True)
    deadline = time.perf_counter() + 30
    while not list(out.glob(".bump_audit.*.partial")) and time.perf_counter() < deadline:
        time.sleep(0.02)
    try:
        second = subprocess.Popen([sys.executable, "-c", WRITER, str(out), "second"], stderr=subprocess.PIPE, text=True)
        said = second.stderr.readline()  # its first line: the wait (the set is held until go)
    finally:
        go.touch()  # the first never holds the set past the test
    codes = first.wait(timeout=60), second.wait(timeout=60)
    assert codes == (0, 0)
    assert "waiting: another run is writing into" in said, said + second.stderr.read()
    manifest_is_whole(out / "bump_audit")
    assert (out / "bump_audit" / "who.txt").read_text() == "second"
    assert [p.name for p in out.iterdir()] == ["bump_audit"]


def children_of(pid: int) -> list[int]:
    found = []
    for task in Path(f"/proc/{pid}/task").iterdir():
        found += [int(c) for c in (task / "children").read_text().split()]
    return found


def test_sigterm_ends_the_slab_study_workers(tmp_path):
    process = subprocess.Popen([*RUN, "--study", "slab-bridge", "--quick", "--out", str(tmp_path)],
                               stderr=subprocess.PIPE, text=True)
    for line in process.stderr:
        if "engine limit-height searches" in line:
            break
    deadline = time.perf_counter() + 20
    while len(children_of(process.pid)) < 2 and time.perf_counter() < deadline:
        time.sleep(0.1)
    workers = children_of(process.pid)
    assert workers, "no worker processes started"
    time.sleep(1.0)
    process.send_signal(signal.SIGTERM)
    assert process.wait(timeout=SIGNAL_EXIT_S) == 130
    time.sleep(0.2)
    alive = [pid for pid in workers if Path(f"/proc/{pid}").exists()
             and "Z" not in Path(f"/proc/{pid}/stat").read_text().split()[2]]
    assert alive == []
    assert [p.name for p in tmp_path.iterdir()] == []  # nothing written


SOLVER_INTERRUPT = """
import os, signal, sys, threading, time
from models import builtin_parameter_file, interrupts, load_parameters
from compare.registry import model_entry
from models.scenario import Drop
interrupts.install()
entry = model_entry(sys.argv[1])
settings = entry.settings(duration_s=60.0)  # a solve far longer than the delay
params = load_parameters(builtin_parameter_file("tan2017_section41"))
threading.Timer(float(sys.argv[2]), os.kill, (os.getpid(), signal.SIGTERM)).start()
start = time.perf_counter()
try:
    entry.run(params, Drop(0.2), settings)
except KeyboardInterrupt:
    print(time.perf_counter() - start)
    sys.exit(130)
"""


@pytest.mark.parametrize("engine", ["exudyn", "mujoco"])
def test_a_signal_inside_the_engines_solver_is_an_interrupt_not_an_engine_failure(engine):
    """SIGTERM while the engine integrates a 60 s drop: a KeyboardInterrupt within SIGNAL_EXIT_S of the signal,
    never an EngineError (Exudyn used to report 'SolveSystem returned a result with an exception set'); the
    engine's own messages (Exudyn's "DYNAMIC SOLVER FAILED" banner) on stderr, stdout only what the script printed."""
    delay_s = 0.5  # the 60 s solve starts within 0.03 s of the timer (the model built and its static state)
    done = subprocess.run([sys.executable, "-c", SOLVER_INTERRUPT, engine, str(delay_s)], capture_output=True,
                          text=True, timeout=60)
    assert done.returncode == 130, done.stderr[-2000:]
    printed = done.stdout.split()
    assert len(printed) == 1 and float(printed[0]) < delay_s + SIGNAL_EXIT_S, done.stdout
