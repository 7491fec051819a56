"""Options are validated as given: zero and other falsy values are never replaced by a default."""

import ast
import json
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import run_in_process

ROOT = Path(__file__).parent.parent
PACKAGES = ("analytic", "compare", "models", "multibody")


def args_or_defaults() -> list[str]:
    """Every `args.<name> or ...` in the product: a falsy option (0, '') silently becoming the default."""
    found = []
    for package in PACKAGES:
        for path in (ROOT / package).rglob("*.py"):
            for node in ast.walk(ast.parse(path.read_text(), str(path))):
                if isinstance(node, ast.BoolOp) and isinstance(node.op, ast.Or):
                    first = node.values[0]
                    if isinstance(first, ast.Attribute) and isinstance(first.value, ast.Name) \
                            and first.value.id == "args":
                        found.append(f"{path.relative_to(ROOT)}:{node.lineno} args.{first.attr} or ...")
    return found


def test_no_option_is_replaced_by_a_default_when_falsy():
    assert args_or_defaults() == []


@pytest.mark.parametrize("option, extra", [
    ("--sampling-rate", ["--study", "test-plan"]),
    ("--record-length", ["--study", "test-plan"]),
    ("--noise-density", ["--study", "test-plan"]),
    ("--max-height", []),
])
def test_zero_is_refused_with_the_option_named(option, extra):
    done = run(*extra, option, "0", "--out", "/nonexistent")
    assert done.returncode == 2 and option in done.stderr and "expected" in done.stderr, done.stderr


IN_PROCESS = {"compare.run": "compare.run", "compare.sweep": "compare.sweep.command", "multibody.mujoco": "multibody.mujoco.__main__",
              "multibody.exudyn": "multibody.exudyn.__main__"}


def run(*args, module="compare.run"):
    """The command's exit code and stderr, run in this process (its main, as the console script calls it)."""
    import importlib

    return run_in_process(importlib.import_module(IN_PROCESS[module]).main, *args)


def test_a_soft_tire_is_refused_with_its_static_compression():
    done = run("--set", "vehicle.rear_tire_stiffness_N_m=1e3", "--out", "/nonexistent")
    assert done.returncode == 2 and "vehicle.rear_tire_stiffness_N_m = 1000 N/m" in done.stderr
    assert "compresses it by 60.81 m; expected at most 0.15 m" in done.stderr


def test_a_design_table_and_a_design_moment_together_are_refused(tmp_path):
    table = tmp_path / "table.toml"
    table.write_text('[case]\nbased_on = "tan2017_section41"\n[bridge]\n'
                     'design_moment_envelope_x_m = { value = [0.0, 10.0, 20.0], source = "test" }\n'
                     'design_moment_envelope_Nm = { value = [1e6, 1.5e6, 1e6], source = "test" }\n')
    done = run("--params", str(table), "--design-moment", "1.2e6", "--out", "/nonexistent")
    assert done.returncode == 2 and "--design-moment 1200000.0: the parameter file gives a design-moment table" \
        in done.stderr, done.stderr


CROSSING = ["--study", "crossing", "--set", "test.obstacle_top_m=0.3", "--set", "test.obstacle_down_ramp_m=0"]


def test_a_ramp_too_short_for_the_step_at_the_speed_is_refused():
    """A 1 mm up-ramp at 10 km/h passes in 0.36 ms: the models would step over it (a vertical step)."""
    done = run(*CROSSING, "--set", "test.obstacle_up_ramp_m=0.001", "--set", "test.crossing_speeds_m_s=2.778",
               "--out", "/nonexistent")
    assert done.returncode == 2 and "test.obstacle_up_ramp_m = 0.001 m at 2.778 m/s" in done.stderr, done.stderr
    assert "passes in 0.36 ms: expected at least 4 ms" in done.stderr


def test_a_crossing_that_would_simulate_for_hours_is_refused():
    done = run(*CROSSING, "--set", "test.obstacle_up_ramp_m=0.6", "--set", "test.crossing_speeds_m_s=0.001",
               "--out", "/nonexistent")
    assert done.returncode == 2 and "expected at most 600 s" in done.stderr, done.stderr


def test_a_sweep_entry_with_two_distributions_is_refused(tmp_path):
    spec = tmp_path / "spec.toml"
    spec.write_text('[sweep]\nparameters = "tan2017_section41"\nmodels = ["analytic[paper]"]\nheights_m = [0.2]\n'
                    '[sampling]\ncases = 2\n[vary]\n"bridge.span_m" = { uniform = [15.0, 20.0], choice = [16.0] }\n')
    done = run("--spec", str(spec), "--out", str(tmp_path), module="compare.sweep")
    assert done.returncode == 2 and "gives uniform and choice: expected one distribution" in done.stderr, done.stderr


def test_a_dead_scheduler_is_a_clear_error_within_seconds():
    from compare.sweep.command import client_for
    from models.errors import ParameterError

    with pytest.raises(ParameterError, match=r"--scheduler 'tcp://127\.0\.0\.1:9': no dask scheduler answered within 0\.2 s"):
        client_for("tcp://127.0.0.1:9", 1, timeout_s=0.2)


@pytest.mark.parametrize("target", ["/nonexistent/folder/bump.xml", "/tmp"])
def test_an_export_that_cannot_be_written_is_a_named_error(target):
    done = run("--export", target, module="multibody.mujoco")
    assert done.returncode == 2 and f"--export '{target}': cannot write the file" in done.stderr, done.stderr


@pytest.mark.parametrize("module, option, message", [
    ("multibody.mujoco", "--links", "link_count = 1000: expected 6 to 400 links"),
    ("multibody.exudyn", "--elements", "element_count = 1000: expected 4 to 160 elements"),
])
def test_a_mesh_the_engine_cannot_take_is_refused_before_running(module, option, message):
    done = run(option, "1000", "--height", "0.2", module=module)
    assert done.returncode == 2 and message in done.stderr, done.stderr


def test_a_sweep_too_large_to_run_unasked_is_refused_with_its_size(tmp_path):
    spec = tmp_path / "big.toml"
    spec.write_text('[sweep]\nparameters = "tan2017_section41"\nmodels = ["analytic[paper]"]\nheights_m = [0.2]\n'
                    '[sampling]\nplan = "grid"\npoints = 1000\n[vary]\n"bridge.span_m" = { uniform = [15.0, 20.0] }\n'
                    '"bridge.damping_ratio" = { uniform = [0.01, 0.2] }\n')
    done = run("--spec", str(spec), "--out", str(tmp_path), module="compare.sweep")
    assert done.returncode == 2 and "1000000 case x model results" in done.stderr and "--yes" in done.stderr
    spec.write_text(spec.read_text().replace("heights_m = [0.2]", "heights_m = [0.2, 0.2]"))
    done = run("--spec", str(spec), "--out", str(tmp_path), module="compare.sweep")
    assert done.returncode == 2 and "each height once" in done.stderr, done.stderr


def test_an_interrupted_sweep_exits_130_and_keeps_its_cache(tmp_path):
    import signal
    import time

    spec = tmp_path / "spec.toml"
    spec.write_text('[sweep]\nparameters = "tan2017_section41"\nmodels = ["analytic[mechanics]"]\n'
                    'heights_m = [0.2, 0.25]\n[sampling]\ncases = 2000\n[vary]\n"bridge.span_m" = { uniform = [15.0, 30.0] }\n')
    process = subprocess.Popen([sys.executable, "-m", "compare.sweep", "--spec", str(spec), "--workers", "1",
                                "--out", str(tmp_path)], stderr=subprocess.PIPE, text=True)
    deadline = time.perf_counter() + 60
    while not any((tmp_path / "sweep_cache").glob("*.json")) and time.perf_counter() < deadline:
        time.sleep(0.2)  # at least one result cached: the cluster is running
    process.send_signal(signal.SIGINT)
    code = process.wait(timeout=30)
    assert code == 130, process.stderr.read()
    assert "interrupted: the results finished so far stay in the cache" in process.stderr.read()
    assert any((tmp_path / "sweep_cache").glob("*.json")) and not (tmp_path / "bump_audit_sweep").exists()


@pytest.mark.parametrize("module, args", [("compare.run", ["--quick"]), ("multibody.exudyn", ["--height", "0.2"]),
                                          ("analytic", ["--height", "0.2"]),
                                          ("compare.sweep", ["--spec", str(ROOT / "models" / "data" / "sweeps" / "girders.toml")])])
def test_a_signal_while_a_command_starts_exits_130_without_a_traceback(tmp_path, module, args):
    """Every package's __init__ guards a command's start (models.interrupts.guard_start)."""
    import signal
    import time

    for delay_s in (0.05, 0.15, 0.3):
        process = subprocess.Popen([sys.executable, "-m", module, *args, "--out", str(tmp_path)]
                                   if module.startswith("compare") else [sys.executable, "-m", module, *args],
                                   stderr=subprocess.PIPE, stdout=subprocess.DEVNULL, text=True)
        time.sleep(delay_s)
        process.send_signal(signal.SIGTERM)
        code = process.wait(timeout=30)
        error = process.stderr.read()
        # 130 and one line; or -15 when the signal came before Python ran any of the suite (nothing begun)
        assert "Traceback" not in error and (code == -signal.SIGTERM or (
            code == 130 and "interrupted" in error)), (delay_s, code, error)


def test_a_slab_file_given_as_params_says_where_it_belongs():
    done = run("--params", str(ROOT / "models" / "data" / "papers" / "tan2017_section5_slabs.toml"), "--out", "/nonexistent")
    assert done.returncode == 2 and "a slab-bridge file" in done.stderr and "--slabs" in done.stderr, done.stderr


def test_an_engine_failure_names_what_drives_it():
    """MuJoCo's static state at h = 3 m (far above the models' range): the message names h and the range."""
    done = run("--height", "3", module="multibody.mujoco")
    assert done.returncode == 2 and "obstacle of h = 3 m (h is above the models' range 1.04 m" in done.stderr


def test_a_negative_number_in_exponent_form_is_a_value_to_validate():
    done = run("--design-moment", "-1e6", "--out", "/nonexistent")
    assert done.returncode == 2 and "--design-moment -1000000.0: expected a finite moment > 0 N m" in done.stderr


def test_console_scripts_give_their_own_name():
    script = Path(sys.executable).parent / "bump-limit"
    done = subprocess.run([str(script), "--version"], capture_output=True, text=True)
    assert done.returncode == 0 and done.stdout.startswith("bump-limit (bump-audit "), done.stdout


@pytest.mark.parametrize("positions_m, code, said, own_process", [
    ((9.0, 10.0), 0, "4 computed, 0 from the cache, 0 failed", True),
    ((17.0, 18.0), 1, "every one of the 4 case x model results failed", False)])
def test_the_sweep_command_runs_its_cases_on_its_workers(tmp_path, positions_m, code, said, own_process):
    """The command itself, its cases (a reading and an engine, quick: the command, not the engine, on trial) on a
    dask worker process: every case computed (exit 0; the command as its own process), or, with the front axle off
    the span in every case (rear axle at 17 m of 20 m), exit 1 saying so, each failure the axle's (its main in this
    process)."""
    spec = tmp_path / "spec.toml"
    spec.write_text('[sweep]\nparameters = "tan2017_section41"\nmodels = ["analytic[paper]"]\nengines = ["exudyn"]\n'
                    'engine_cases = 2\nheights_m = [0.2]\nquick = true\n'
                    '[sampling]\nplan = "grid"\n[vary]\n"test.rear_axle_position_m" = { choice = '
                    f"[{positions_m[0]}, {positions_m[1]}] }}\n")
    args = ["--spec", str(spec), "--workers", "1", "--out", str(tmp_path)]
    done = (subprocess.run([sys.executable, "-m", "compare.sweep", *args], capture_output=True, text=True, timeout=120)
            if own_process else run(*args, module="compare.sweep"))
    assert done.returncode == code and said in done.stderr, done.stderr[-2000:]
    failures = json.loads((tmp_path / "bump_audit_sweep" / "sweep.json").read_text())["failures"]
    assert all("axle" in failure["error"] for failure in failures) and len(failures) == 4 * code, failures


def test_the_error_a_library_makes_of_an_interrupt_is_the_interrupt(capsys):
    """A signal that cuts a library call which turns the KeyboardInterrupt into an error of its own (Exudyn: a
    SIGTERM while the model is built, "RuntimeError: Error in AddObject(...)", had given a traceback and exit 1)
    ends the command as interrupted: 130 and its one line. The same error with no signal is an error, and the
    next command in the process starts unsignalled."""
    import os
    import signal
    import time

    from models import interrupts
    from models.cli import interruptible

    assert not interrupts.is_command()  # in the test process: 130 returned, not os._exit

    @interruptible
    def cut(argv=None):
        try:
            os.kill(os.getpid(), signal.SIGTERM)  # the handler raises KeyboardInterrupt in the next bytecodes
            time.sleep(5)
        except KeyboardInterrupt:
            raise RuntimeError("Error in AddObject(...)") from None  # as Exudyn reports it
        return 0

    @interruptible
    def broken(argv=None):
        raise RuntimeError("Error in AddObject(...)")

    assert cut() == 130 and capsys.readouterr().err.strip() == "interrupted: nothing written"
    with pytest.raises(RuntimeError, match="AddObject"):
        broken()


def test_a_signal_a_library_swallowed_ends_the_run_at_its_next_step():
    """A library that catches the KeyboardInterrupt of a signal and carries on (the signal recorded by the
    handler): the run's next progress line raises it, so the command ends as interrupted instead of running on."""
    import io
    import os
    import signal
    import time

    from compare.report.progress import Progress
    from models import interrupts

    restore = interrupts.install()
    try:
        progress = Progress(io.StringIO())
        progress("a step before the signal")
        try:
            os.kill(os.getpid(), signal.SIGTERM)
            time.sleep(5)
        except KeyboardInterrupt:
            pass  # what the library did with it
        with pytest.raises(KeyboardInterrupt):
            progress("the next step")
    finally:
        restore()
    Progress(io.StringIO())("a later command's step")  # the record ends with its command


@pytest.mark.parametrize("module, args", [("multibody.exudyn", ["--duration", "60"]), ("compare.limit", [])])
def test_every_command_ends_on_a_signal_with_130(module, args):
    import signal
    import time

    process = subprocess.Popen([sys.executable, "-m", module, "--height", "0.2", *args] if module != "compare.limit"
                               else [sys.executable, "-m", module, "--design-moment", "1.2e6"],
                               stderr=subprocess.PIPE, stdout=subprocess.DEVNULL, text=True)
    time.sleep(1.5)  # past the imports (0.5-0.6 s, --help): inside the solve or the limit search
    process.send_signal(signal.SIGINT)
    assert process.wait(timeout=30) == 130 and "interrupted" in process.stderr.read()


@pytest.mark.parametrize("signum", ["SIGTERM", "SIGINT"])
def test_a_signal_after_a_command_has_answered_leaves_its_exit_code(signum, tmp_path):
    """A signal in the interpreter's shutdown, after the command has printed its answer (its outputs final), leaves
    the command's own exit code: the handlers had been restored to the defaults there, and a signal 20 ms after
    the answer ended the process by it (returncode -15 for SIGTERM, exit 143 in a shell; -2 for SIGINT)."""
    import signal
    import time

    errors = tmp_path / "stderr.txt"
    with errors.open("w") as stderr:
        process = subprocess.Popen([sys.executable, "-m", "analytic", "--height", "0.2", "--json"],
                                   stdout=subprocess.PIPE, stderr=stderr, text=True)
        first = process.stdout.readline()  # the answer arrives whole, when the command flushes it at its end
        time.sleep(0.02)  # within the interpreter's shutdown (about 0.1 s for this command here)
        process.send_signal(getattr(signal, signum))
        rest = process.stdout.read()
        process.wait(timeout=30)
    assert process.returncode == 0, errors.read_text()
    assert "Traceback" not in errors.read_text() and json.loads(first + rest)["peak_midspan_moment_Nm"] > 0


def test_a_command_run_inside_another_leaves_the_outer_one_interruptible(monkeypatch):
    """The benchmark runs compare.run's main inside its own: the inner command's end puts back the outer's handler;
    only the outermost command's end ignores the signals (for the interpreter's shutdown)."""
    import signal

    from models import cli, interrupts

    monkeypatch.setattr(interrupts, "is_command", lambda: True)  # as `python -m compare.benchmark`
    monkeypatch.setitem(interrupts._state, "running", False)     # restored after the test: no command ran here
    seen = {}

    @cli.interruptible
    def inner():
        return 0

    @cli.interruptible
    def outer():
        inner()
        seen["after the inner command"] = signal.getsignal(signal.SIGTERM)
        return 0

    before = {number: signal.getsignal(number) for number in (signal.SIGINT, signal.SIGTERM)}
    try:
        assert outer() == 0
        assert seen["after the inner command"] is interrupts._handler
        assert [signal.getsignal(number) for number in before] == [signal.SIG_IGN, signal.SIG_IGN]
    finally:
        for number, handler in before.items():
            signal.signal(number, handler)


def test_a_report_height_above_the_models_range_is_refused():
    done = run("--heights", "1.5", "--out", "/nonexistent")
    assert done.returncode == 2 and "bump height h = 1.5 m: expected at most 1.037 m (the models' range" in done.stderr
