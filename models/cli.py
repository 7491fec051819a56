"""Command-line pieces shared by every model's CLI: --params, --set, --height, --json."""

import argparse
import json
import re
import sys
from pathlib import Path

import numpy as np

from . import interrupts
from .errors import ParameterError
from .interrupts import INTERRUPTED
from .loading import builtin_parameter_file, load_parameters

DEFAULT_PARAMETER_SET = "tan2017_section41"


NEGATIVE_NUMBER = re.compile(r"^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$")


def argument_parser(module: str, description: str, **options) -> argparse.ArgumentParser:
    """The parser of one command, and the command's runtime set-up (models/runtime.py: one thread per BLAS
    pool): named as the user called it (a console script's own name, else `python -m module`, in usage and
    --version), and values such as -1e6 read as numbers to be validated, not as unknown options (argparse's
    own test for a negative number misses exponents)."""
    from .runtime import pin_threads

    pin_threads()
    called = Path(sys.argv[0]).name
    prog = called if called in interrupts.COMMANDS else f"python -m {module}"
    parser = argparse.ArgumentParser(prog=prog, description=description, **options)
    parser._negative_number_matcher = NEGATIVE_NUMBER
    return parser


def interruptible(main=None, *, message: str = "interrupted: nothing written"):
    """A command's main with SIGINT and SIGTERM as interrupts (models/interrupts.py): the message on one
    line and the exit code 130, never a traceback; an engine error after a signal is the signal.

        @interruptible
        def main(argv=None) -> int: ...

        @interruptible(message="interrupted: the cache keeps what finished")
        def main(argv=None) -> int: ...
    """
    import functools

    def decorate(function):
        @functools.wraps(function)
        def wrapped(*args, **kwargs):
            end = interrupts.install()
            try:
                if interrupts.is_command():
                    interrupts.raise_if_requested()  # a signal in the imports that a library's bare except swallowed
                return function(*args, **kwargs)
            except KeyboardInterrupt:
                return _interrupted(message)
            except Exception:
                if not interrupts.requested():
                    raise
                # the error a library made of the interrupt that cut it (Exudyn: "Error in AddObject(...)" for a
                # signal while the model is built): the signal, not an error of the command
                return _interrupted(message)
            finally:
                end()

        return wrapped

    return decorate(main) if main is not None else decorate


def _interrupted(message: str) -> int:
    """The end of an interrupted command: its message; as a command, exit 130 at once (signals ignored from here)."""
    command = interrupts.is_command()
    if command:
        interrupts.ignore()
    print(message, file=sys.stderr)
    if command:
        _exit_now(INTERRUPTED)
    return INTERRUPTED


def _exit_now(code: int) -> None:
    """End the command at once, after its own clean-up has run: no interpreter shutdown in which a library's
    exit hook (dask's cluster closing at exit) could wait on, or be cut by, a second signal."""
    import os

    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(code)


def add_version_argument(parser: argparse.ArgumentParser) -> None:
    from importlib import metadata

    try:
        version = metadata.version("bump-audit")
    except metadata.PackageNotFoundError:
        version = "unknown (not installed)"
    parser.add_argument("--version", action="version", version=f"%(prog)s (bump-audit {version})")


def add_parameter_arguments(parser: argparse.ArgumentParser, height: bool = True,
                            default: str | None = DEFAULT_PARAMETER_SET) -> None:
    shown = default or "the study's own"
    parser.add_argument(
        "--params", default=default, metavar="FILE",
        help=f"parameter file (TOML, see models/README.md) or a shipped set's name (default {shown})",
    )
    parser.add_argument(
        "--set", action="append", default=[], metavar="KEY=VALUE", dest="overrides",
        help="override one parameter, e.g. --set bridge.damping_ratio=0.02 (repeatable)",
    )
    if height:
        parser.add_argument("--height", type=float, required=True, metavar="H", help="bump height h [m]")
        parser.add_argument("--json", action="store_true", help="print the JSON summary")


def add_engine_arguments(parser: argparse.ArgumentParser, defaults, step_help: str, output_step_help: str) -> None:
    """The options every engine's command shares (models/settings.py EngineSettings): --step, --duration,
    --output-step, --beam-damping, --front-tire; engine_setting_values(args) reads them back."""
    from .settings import BEAM_DAMPING, TIRE_LAWS

    parser.add_argument("--step", type=float, default=None, help=f"time step [s] ({step_help})")
    parser.add_argument("--duration", type=float, default=defaults.duration_s, help="duration [s]")
    parser.add_argument("--output-step", type=float, default=defaults.output_step_s,
                        help=f"output interval [s] ({output_step_help})")
    parser.add_argument("--beam-damping", choices=BEAM_DAMPING, default=defaults.beam_damping)
    parser.add_argument("--front-tire", choices=TIRE_LAWS, default=defaults.front_tire,
                        help="front tire law (two_sided: a linear spring-damper that can pull, to show what the "
                        "unilateral law changes)")


def engine_setting_values(args) -> dict:
    """The shared engine settings of add_engine_arguments' options, as settings fields."""
    return {"step_s": args.step, "duration_s": args.duration, "output_step_s": args.output_step,
            "beam_damping": args.beam_damping, "front_tire": args.front_tire}


def resolve_parameter_path(spec: str) -> Path:
    """A path (a .toml file, or anything that exists, so that a directory is named as such), or a shipped set."""
    path = Path(spec)
    return path if path.suffix == ".toml" or path.exists() or "/" in spec else builtin_parameter_file(spec)


def parameters_from_args(args, exit_on_error: bool = True):
    """Load --params with --set overrides; on error exit with status 2 and the message (or raise)."""
    try:
        return load_parameters(resolve_parameter_path(args.params), args.overrides)
    except ParameterError as error:
        if not exit_on_error:
            raise
        fail(str(error))


def fail(message: str):
    print(f"error: {message}", file=sys.stderr)
    raise SystemExit(2)


def print_summary(summary: dict, as_json: bool) -> None:
    if as_json:
        print(json.dumps(summary, indent=2, default=json_default, allow_nan=False))
        return
    for key, value in summary.items():
        print(f"{key}: {value}")


def print_engine_summary(response, as_json: bool) -> None:
    """An engine's JSON summary: the shared keys and the contact events at top level."""
    summary = response.summary()
    summary.update(response.contact.summary())
    flags = list(response.contact.outside_linear_range())
    if response.contact.first_landing_s is None:
        flags.insert(0, f"no landing: the rear wheel never lands within the {response.time_s[-1]:.3g} s simulated, "
                        "so the peaks are not the drop's (a longer --duration, or a lower --height)")
    summary["flags"] = flags
    print_summary(summary, as_json)


def json_default(value):
    """numpy scalars and arrays as plain JSON numbers and lists."""
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    raise TypeError(f"cannot write {type(value).__name__} as JSON")


def given(value, default):
    """An option's value, or `default` when it was not given (None). Zero, an empty text and every other falsy
    value stay as given, to be validated: `value or default` would replace them silently."""
    return default if value is None else value


def positive_option(option: str, value: float) -> float:
    """value, or a ParameterError naming the option: a finite number > 0 was expected."""
    if isinstance(value, bool) or not np.isfinite(value) or value <= 0:
        raise ParameterError(f"{option} {value!r}: expected a finite number > 0")
    return value
