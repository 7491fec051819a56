"""An interrupt (SIGINT, SIGTERM) as one process-wide state, remembered before it is raised.

A signal becomes a KeyboardInterrupt in the main thread; but a solver that calls back into
Python (Exudyn's user functions) may catch it and report its own error instead ("returned a
result with an exception set"). The handler therefore records the request first, and every
place that turns an engine's exception into an EngineError calls `raise_if_requested()`: an interrupt
is never disguised as an engine failure.
"""

import contextlib
import os
import signal
import sys

_state = {"requested": None, "deferring": 0, "running": False}
COMMANDS = ("bump-audit", "bump-limit", "bump-analytic", "bump-exudyn", "bump-mujoco", "bump-sweep")
INTERRUPTED = 130
PACKAGES = ("models", "analytic", "multibody", "compare")  # a command is `python -m` one of these (is_command)


def _handler(signum, _frame):
    _state["requested"] = f"signal {signum}"
    if not _state["deferring"]:
        raise KeyboardInterrupt(_state["requested"])


@contextlib.contextmanager
def deferred():
    """A section that a signal does not cut (a dask cluster starting or closing: a KeyboardInterrupt inside
    its start-up can be swallowed by the library and leave the start waiting for ever). The signal is
    recorded and raised as a KeyboardInterrupt when the section ends."""
    _state["deferring"] += 1
    try:
        yield
    finally:
        _state["deferring"] -= 1
    if not _state["deferring"]:
        raise_if_requested()


def is_command() -> bool:
    """True while one of the suite's commands runs (`python -m ...` or a console script), not a library use."""
    import multiprocessing
    import threading

    if threading.current_thread() is not threading.main_thread() or multiprocessing.parent_process() is not None:
        return False  # a worker (a dask worker's process or thread) inherits the command's __main__, not its role
    program = os.path.basename(sys.argv[0]) if sys.argv else ""
    spec = getattr(sys.modules.get("__main__"), "__spec__", None)
    running = getattr(spec, "name", "") or ""
    return program == "-m" or program in COMMANDS or running.split(".")[0] in PACKAGES



def install():
    """Handle SIGINT and SIGTERM with the recording handler; returns the function that ends the command: the previous
    handlers back, except at the end of the outermost command of a process (`python -m ...`, a console script),
    whose outcome is then decided: from there the signals are ignored (put back to the defaults, a signal in the
    interpreter's shutdown, 0.4-0.7 s after a report run, ended the process with 143 over a complete new set). A
    command run inside another (the benchmark runs compare.run's main) gives the outer one its handler back."""
    previous = {number: signal.signal(number, _handler) for number in (signal.SIGINT, signal.SIGTERM)}
    outer = _state["running"]
    _state["running"] = True  # the command has begun: a package imported from here on leaves the handler alone

    def end():
        if not outer and is_command():
            ignore()
            return
        _state["running"] = outer
        if not outer:
            _state["requested"] = None  # the command is over: the next one (in this process) starts unsignalled
        for number, handler in previous.items():
            signal.signal(number, handler)

    return end


def ignore() -> None:
    """SIGINT and SIGTERM ignored: a command whose outcome is decided (answered, or ending as interrupted)."""
    for number in (signal.SIGINT, signal.SIGTERM):
        signal.signal(number, signal.SIG_IGN)


def requested() -> bool:
    """True once a signal has arrived in the running command (recorded by the handler, even where the
    KeyboardInterrupt it raised was caught or turned into a library's own error)."""
    return _state["requested"] is not None


def raise_if_requested(error: BaseException | None = None) -> None:
    """A KeyboardInterrupt if a signal arrived (e.g. inside an engine's solver, whose error is `error`)."""
    if _state["requested"] is not None or (error is not None and "KeyboardInterrupt" in str(error)):
        raise KeyboardInterrupt(_state["requested"] or str(error).splitlines()[0]) from error


def guard_start() -> None:
    """While one of the suite's commands is starting (`python -m ...` is locating its module, or a console
    script runs), a signal ends it like any later one: one line, exit 130, never a KeyboardInterrupt traceback
    or the ImportError of an extension interrupted in its own start-up. Called first by each package's
    __init__; does nothing when the suite is imported as a library, or once the command has begun (install).

    Until then nothing is begun, so a signal ends the process in the handler itself (_exit_at_start): raised as
    an exception it could land in a destructor, which Python prints as "Exception ignored ... Traceback" and
    carries on (a suspected cause, not a seen one: the start-up signal test failed once under load, its message
    lost; with no exception at start there is no such path)."""
    if not is_command() or _state["running"]:
        return
    sys.excepthook = _uncaught_at_start
    for number in (signal.SIGINT, signal.SIGTERM):
        signal.signal(number, _exit_at_start)


def _exit_at_start(signum, _frame):
    _state["requested"] = f"signal {signum}"
    print("interrupted: nothing written", file=sys.stderr)
    os._exit(INTERRUPTED)


def _uncaught_at_start(kind, error, trace):
    if issubclass(kind, KeyboardInterrupt) or (issubclass(kind, ImportError) and _state["requested"]):
        print("interrupted: nothing written", file=sys.stderr)
        os._exit(INTERRUPTED)
    sys.__excepthook__(kind, error, trace)
