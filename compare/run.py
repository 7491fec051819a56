"""python -m compare.run: the audit of a published limit-bump-height method on the user's bridge.

Runs the case of --params (default: the paper's Section 4.1 case) with the analytic
method (every reading) and both engines, and writes into --out/bump_audit/ a PDF
report, a JSON file with every number the PDF shows, CSV time histories and a
manifest, as one set. Exit code 0 when every model ran, 1 when an engine failed (the
report is still written and shows the failure), 2 on bad input (nothing computed or
written), 130 when interrupted (the previous set is left as it was).
"""

import argparse
import os
import sys
import tempfile
from pathlib import Path

from models import interrupts
from models.cli import (
    INTERRUPTED, add_parameter_arguments, add_version_argument, argument_parser, fail, given, interruptible,
)
from models.errors import ParameterError

from compare.crossing import job as crossing_job
from compare.deck import job as deck_job
from compare.jobs import REPORT_NAME, Job
from compare.registry import DECK_MODELS, ENGINE_NAMES, checked_model_name, method_name, reading_of
from compare.report.output import ReportSet
from compare.report.progress import Progress
from compare.slab_bridge import job as slab_bridge_job
from compare.test_plan import job as test_plan_job
from compare.validation import job as validation_job

STUDIES = {study.NAME: study for study in (validation_job, slab_bridge_job, test_plan_job, crossing_job, deck_job)}
DEFAULT_SLABS = slab_bridge_job.DEFAULT_SLABS


def parse_args(argv):
    parser = argument_parser("compare.run", description=__doc__.splitlines()[0],
                             epilog="Readings: see python -m analytic --help.")
    add_version_argument(parser)
    add_parameter_arguments(parser, height=False, default=None)
    parser.add_argument("--study", choices=tuple(STUDIES), default=validation_job.NAME,
                        help="validation (default): the method against the engines on one bridge; slab-bridge: limit "
                        "heights of a hinge-jointed slab bridge's load cases (from --slabs); test-plan: the bump-height "
                        "window and what the test identifies; crossing: the truck driving over the block at the "
                        "speeds of test.crossing_speeds_m_s against the stationary drop")
    parser.add_argument("--model", action="append", dest="models", default=None, metavar="MODEL",
                        help=f"a model to run, repeatable, in the registry's names: an engine ({', '.join(ENGINE_NAMES)}) "
                        "or a reading of the method, analytic[<reading>] (e.g. analytic[consistent,eq16_impact="
                        "vehicle_at_rest]); a kind not named keeps its default (both engines; the presets' readings)")
    parser.add_argument("--engines", type=_engines, default=None, metavar="E1,E2",
                        help="deprecated alias of --model for engines (engines to run, comma-separated)")
    parser.add_argument("--design-moment", type=float, default=None, metavar="M",
                        help="design moment M_s [N m] of Eq. 18, the girder's design live-load moment (overrides "
                        "bridge.design_moment_Nm); without one no limit height is computed")
    for study in STUDIES.values():
        study.add_arguments(parser)
    parser.add_argument("--out", type=Path, default=Path("reports"),
                        help=f"output folder (default: reports/); the report goes to OUT/{REPORT_NAME}/")
    parser.add_argument("--quick", action="store_true", help="coarse engine settings for a fast look (marked on every page)")
    return parser.parse_args(argv)


def _engines(text):
    names = tuple(part.strip() for part in text.split(","))
    if not text.strip() or any(not name for name in names):
        raise argparse.ArgumentTypeError(f"--engines {text!r}: expected engine names separated by commas, "
                                         f"of {', '.join(ENGINE_NAMES)}")
    unknown = [n for n in names if n not in ENGINE_NAMES]
    if unknown:
        raise argparse.ArgumentTypeError(f"unknown engine {unknown[0]!r}; expected some of {', '.join(ENGINE_NAMES)}")
    if len(set(names)) != len(names):
        raise argparse.ArgumentTypeError(f"--engines {text!r}: an engine is given twice")
    return names


def _resolve_models(args) -> None:
    """--model into the studies' engines and readings (the deprecated --engines and --reading still taken, with a
    note); a ParameterError for a name that is no model, a model named twice, or a model given both ways."""
    if args.engines is not None:
        print(f"note: --engines is deprecated; write {' '.join(f'--model {e}' for e in args.engines)}", file=sys.stderr)
    names = [checked_model_name(name) for name in given(args.models, ())]
    if len(set(names)) != len(names):
        raise ParameterError(f"--model: {names} names a model twice")
    readings = [reading_of(name) for name in names if reading_of(name) is not None]
    engines = tuple(name for name in names if name in ENGINE_NAMES)
    decks = [name for name in names if name in DECK_MODELS]
    if decks:
        raise ParameterError(f"--model {decks[0]}: a 3D deck model runs in --study deck (the parameter file's [deck]) "
                             "or --study slab-bridge (--deck-model)")
    other = [name for name in names if reading_of(name) is None and name not in ENGINE_NAMES]
    if other:
        raise ParameterError(f"--model {other[0]}: runs crossings only (--study crossing runs it with the engines)")
    if readings and args.readings is not None or engines and args.engines is not None:
        raise ParameterError("--model with --reading or --engines: give the models one way (--model)")
    if readings:
        if "readings" not in STUDIES[args.study].OPTIONS:
            raise ParameterError(f"--model {method_name(readings[0])}: --study {args.study} chooses its own readings")
        args.readings = readings
    elif args.readings is not None:
        print(f"note: --reading is deprecated; write {' '.join(f'--model {method_name(r)}' for r in args.readings)}",
              file=sys.stderr)
    args.engines = engines or args.engines or ENGINE_NAMES


def check_output_folder(out: Path) -> None:
    """--out must be a folder (or not exist yet) under folders only, and writable."""
    if out.exists() and not out.is_dir():
        raise ParameterError(f"--out {out}: is a file; expected a folder")
    existing = out
    while not existing.exists():
        existing = existing.parent
    if not existing.is_dir():
        raise ParameterError(f"--out {out}: {existing} is a file; expected a folder path")
    try:  # a probe folder, removed at once: permissions alone do not tell (root, read-only mounts, /proc); a signal
        with interrupts.deferred():  # between its making and its removal is raised after the removal (none left)
            os.rmdir(tempfile.mkdtemp(prefix=".bump_audit.probe.", dir=existing))
    except OSError as error:
        raise ParameterError(f"--out {out}: {existing} is not writable ({error.strerror})") from None


def prepare(args) -> Job:
    """Every input checked, in order, before any computation; a ParameterError names the first bad one."""
    study = STUDIES[args.study]
    others = set().union(*(s.OPTIONS for s in STUDIES.values())) - study.OPTIONS
    ignored = sorted(name for name in others if getattr(args, name) is not None)
    if ignored:
        raise ParameterError(f"--{ignored[0].replace('_', '-')} does not apply to --study {args.study}")
    _resolve_models(args)
    check_output_folder(args.out)
    if args.design_moment is not None and not (0 < args.design_moment < float("inf")):
        raise ParameterError(f"--design-moment {args.design_moment}: expected a finite moment > 0 N m")
    return study.prepare(args)


@interruptible
def main(argv=None) -> int:
    return _checked_run(list(sys.argv[1:] if argv is None else argv))


def _checked_run(argv) -> int:
    args = parse_args(argv)
    try:
        job = prepare(args)
    except ValueError as error:  # ParameterError and the models' own checks
        fail(str(error))
    progress = Progress()
    report = ReportSet(job.out, job.name, announce=progress)
    code = None
    try:
        with report as files:
            code = STUDIES[job.study].run(job, files, argv, progress)
            files.commit()
            progress(f"wrote {job.out / job.name}/ (PDF, JSON, CSV, manifest)")
    except KeyboardInterrupt:  # a signal after the commit leaves the new set and the run's own exit code
        if not report.committed:
            print(f"interrupted: nothing written; {job.out / job.name} is as it was", file=sys.stderr)
            return INTERRUPTED
    except OSError as error:  # the folder went read-only, the disk filled: the set is not swapped in
        if report.committed:
            raise
        print(f"error: --out {str(job.out)!r}: the report set could not be written ({error.strerror or error}: "
              f"{error.filename or job.out}); {job.out / job.name} is as it was", file=sys.stderr)
        return 1
    print_verdict(job.out / job.name / f"{job.name}.json")
    return code


def print_verdict(json_path: Path) -> None:
    """The study's answer on stdout, from its JSON as written (so the two cannot differ): the headline, the lines
    under it and the flags (page 1's words); a study without a headline prints its verdict lines."""
    import json

    print("\n".join(terminal_lines(json.loads(json_path.read_text())["verdict"])))


def terminal_lines(verdict: dict) -> list[str]:
    if "headline" not in verdict:
        return verdict["lines"]
    return [verdict["headline"], *verdict.get("answer", []), *verdict.get("flags", [])]


if __name__ == "__main__":
    sys.exit(main())
