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
import shlex
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

from analytic import PRESETS, reading as build_reading
from models.cli import (
    DEFAULT_PARAMETER_SET, INTERRUPTED, add_parameter_arguments, add_version_argument, argument_parser, fail,
    given, interruptible, parameters_from_args, positive_option,
)
from models.distribution import PHI_DEFINITIONS
from models.errors import ParameterError
from models.slab_file import load_slab_bridge

from .animation import FRAME_STEP_S, write_animation
from .crossing_pages import crossing_pages
from .crossing_study import CrossingInputs, run_crossing_study
from .registry import CROSSING_MODELS, ENGINE_NAMES, check_engine_inputs
from .output import ReportSet, write_csv, write_json
from .provenance import git_commit, software_versions, tool_version, utc_now
from .report import write_report
from .slab_report import SLAB_PAGES
from .validation_pages import VALIDATION_PAGES
from .slab_study import METHOD_READINGS, SlabInputs, run_slab_study, slab_flags
from .sensing import SENSORS, SensorModel
from .study import Progress, StudyInputs, run_study
from .test_plan import PlanInputs
from .test_plan_pages import PLAN_PAGES
from .test_plan_study import run_plan_study

UNIT_SUFFIXES = (("_kg_m3", "kg/m^3"), ("_kg_m2", "kg m^2"), ("_N_s_m", "N s/m"), ("_m_s2", "m/s^2"), ("_N_m", "N/m"),
                 ("_Nm", "N m"), ("_Pa", "Pa"), ("_kg", "kg"), ("_m4", "m^4"), ("_m2", "m^2"), ("_m", "m"))
REPORT_NAME = "bump_audit"
STUDIES = ("validation", "slab-bridge", "test-plan", "crossing")
DEFAULT_SLABS = Path(__file__).resolve().parent.parent / "models" / "tan2017_section5_slabs.toml"
PLAN_OPTIONS = {"sensor", "noise_density", "sampling_rate", "record_length", "margin"}
STUDY_OPTIONS = {"validation": {"heights", "readings", "max_height", "animate"}, "slab-bridge": {"slabs", "phi_definitions"},
                 "test-plan": PLAN_OPTIONS, "crossing": set()}


def parse_args(argv):
    parser = argument_parser("compare.run", description=__doc__.splitlines()[0],
                                     epilog="Readings: see python -m analytic --help.")
    add_version_argument(parser)
    add_parameter_arguments(parser, height=False, default=None)
    parser.add_argument("--study", choices=STUDIES, default=STUDIES[0],
                        help="validation (default): the method against the engines on one bridge; slab-bridge: limit "
                        "heights of a hinge-jointed slab bridge's load cases (from --slabs); test-plan: the bump-height "
                        "window and what the test identifies; crossing: the truck driving over the block at the "
                        "speeds of test.crossing_speeds_m_s against the stationary drop")
    parser.add_argument("--slabs", type=Path, default=None, metavar="FILE",
                        help="slab-bridge description for --study slab-bridge (default: the paper's Sec. 5 bridge)")
    parser.add_argument("--phi-definition", action="append", dest="phi_definitions", default=None,
                        choices=tuple(PHI_DEFINITIONS), help="a phi definition for --study slab-bridge, repeatable "
                        "(default: the slab file's slabs.phi_definition, else every one; models/distribution.py)")
    parser.add_argument("--heights", type=_heights, default=None, metavar="H1,H2",
                        help="bump heights [m] (default: the parameter file's test.bump_heights_m)")
    parser.add_argument("--engines", type=_engines, default=ENGINE_NAMES, metavar="E1,E2",
                        help=f"engines to run, of {', '.join(ENGINE_NAMES)} (default: all)")
    parser.add_argument("--reading", action="append", dest="readings", default=None, metavar="READING",
                        help=f"a reading of the method, repeatable (default: the presets {', '.join(PRESETS)}), in the "
                        "one reading syntax, e.g. --reading consistent,eq16_impact=vehicle_at_rest")
    parser.add_argument("--design-moment", type=float, default=None, metavar="M",
                        help="design moment M_s [N m] of Eq. 18, the girder's design live-load moment (overrides "
                        "bridge.design_moment_Nm); without one no limit height is computed")
    parser.add_argument("--max-height", type=float, default=None, metavar="H",
                        help="upper end of the limit-height search [m] (default and largest: the models' range, "
                        "a sin(0.245 rad), where the initial pitch leaves the linear half-car)")
    plan = parser.add_argument_group("--study test-plan")
    plan.add_argument("--sensor", choices=tuple(SENSORS), default=None,
                      help="accelerometer type for its typical noise density (default piezoelectric; compare/sensing.py)")
    plan.add_argument("--noise-density", type=float, default=None, metavar="D",
                      help="accelerometer noise density [(m/s^2)/sqrt(Hz)] (overrides --sensor)")
    plan.add_argument("--sampling-rate", type=float, default=None, metavar="FS", help="sampling rate [Hz] (default 200)")
    plan.add_argument("--record-length", type=float, default=None, metavar="T",
                      help="free-decay record after the landing [s] (default 10)")
    plan.add_argument("--margin", type=float, default=None, metavar="M",
                      help="the window's top is h_lim x M (default 1: no margin; choose your own)")
    parser.add_argument("--out", type=Path, default=Path("reports"),
                        help=f"output folder (default: reports/); the report goes to OUT/{REPORT_NAME}/")
    parser.add_argument("--quick", action="store_true", help="coarse engine settings for a fast look (marked on every page)")
    parser.add_argument("--animate", action="store_true", default=None,
                        help="also write a GIF of the drop at each height (the first engine; a frame per 10 ms)")
    return parser.parse_args(argv)


def _heights(text):
    try:
        values = tuple(float(part) for part in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"--heights {text!r}: expected comma-separated numbers in m") from None
    if len(set(values)) != len(values):
        raise argparse.ArgumentTypeError(f"--heights {text!r}: a height is given twice")
    return values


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


def unit_of(key: str) -> str:
    return next((unit for suffix, unit in UNIT_SUFFIXES if key.endswith(suffix)), "-")


def parameter_rows(params) -> list[dict]:
    return [{"key": key, "value": value, "unit": unit_of(key), "source": params.sources.get(key, "")}
            for key, value in params.values().items() if value is not None]


@dataclass
class Job:
    """A checked run: everything is validated before it is made."""

    study: str
    params: object
    inputs: object
    out: Path
    name: str
    files: tuple
    animate: bool = False


def check_output_folder(out: Path) -> None:
    """--out must be a folder (or not exist yet) under folders only, and writable."""
    if out.exists() and not out.is_dir():
        raise ParameterError(f"--out {out}: is a file; expected a folder")
    existing = out
    while not existing.exists():
        existing = existing.parent
    if not existing.is_dir():
        raise ParameterError(f"--out {out}: {existing} is a file; expected a folder path")
    try:  # a probe folder, removed at once: permissions alone do not tell (root, read-only mounts, /proc)
        os.rmdir(tempfile.mkdtemp(prefix=".bump_audit.probe.", dir=existing))
    except OSError as error:
        raise ParameterError(f"--out {out}: {existing} is not writable ({error.strerror})") from None


def prepare(args) -> Job:
    """Every input checked, in order, before any computation; a ParameterError names the first bad one."""
    used = {name for name in ("heights", "readings", "max_height", "slabs", "phi_definitions", "animate", *PLAN_OPTIONS)
            if getattr(args, name) is not None}
    ignored = sorted(used - STUDY_OPTIONS[args.study])
    if ignored:
        raise ParameterError(f"--{ignored[0].replace('_', '-')} does not apply to --study {args.study}")
    check_output_folder(args.out)
    if args.design_moment is not None and not (0 < args.design_moment < float("inf")):
        raise ParameterError(f"--design-moment {args.design_moment}: expected a finite moment > 0 N m")
    if args.study == "slab-bridge":
        return _prepare_slab_bridge(args)
    if args.study == "test-plan":
        return _prepare_test_plan(args)
    if args.study == "crossing":
        return _prepare_crossing(args)
    args.params = given(args.params, DEFAULT_PARAMETER_SET)
    params = parameters_from_args(args, exit_on_error=False)
    readings = tuple(given(args.readings, PRESETS))
    for spec in readings:
        build_reading(spec)
    design, source = _design_moment(args, params)
    inputs = StudyInputs(params, given(args.heights, params.test.bump_heights_m), args.engines, readings, args.quick,
                         design, source, args.max_height).check()
    return Job("validation", params, inputs, args.out, REPORT_NAME, params.files, bool(args.animate))


def _prepare_slab_bridge(args) -> Job:
    bridge = load_slab_bridge(given(args.slabs, DEFAULT_SLABS))
    args.params = given(args.params, bridge.parameter_file)
    params = parameters_from_args(args, exit_on_error=False)
    design, source = _design_moment(args, params)
    definitions = tuple(given(args.phi_definitions, [bridge.phi_definition] if bridge.phi_definition else PHI_DEFINITIONS))
    inputs = SlabInputs(params, bridge, args.engines, args.quick, design, source, definitions).check()
    return Job("slab-bridge", params, inputs, args.out, f"{REPORT_NAME}_slab_bridge", params.files + bridge.files)


def _prepare_test_plan(args) -> Job:
    args.params = given(args.params, DEFAULT_PARAMETER_SET)
    params = parameters_from_args(args, exit_on_error=False)
    design, source = _design_moment(args, params)
    density = given(args.noise_density, SENSORS[given(args.sensor, "piezoelectric")])
    sensor = SensorModel(positive_option("--noise-density", density),
                         positive_option("--sampling-rate", given(args.sampling_rate, SensorModel.sampling_rate_Hz)),
                         positive_option("--record-length", given(args.record_length, SensorModel.record_length_s)))
    margin = given(args.margin, 1.0)
    if not 0 < margin <= 1:
        raise ParameterError(f"--margin {margin}: expected a number in (0, 1]")
    check_engine_inputs(args.engines[0], params, args.quick)
    inputs = PlanInputs(params, sensor, engine=args.engines[0], design_moment_Nm=design, design_moment_source=source,
                        margin=margin, quick=args.quick)
    return Job("test-plan", params, inputs, args.out, f"{REPORT_NAME}_test_plan", params.files)


def _prepare_crossing(args) -> Job:
    args.params = given(args.params, DEFAULT_PARAMETER_SET)
    params = parameters_from_args(args, exit_on_error=False)
    design, source = _design_moment(args, params)
    models = tuple(name for name in CROSSING_MODELS if name not in ENGINE_NAMES or name in args.engines)
    inputs = CrossingInputs(params, models, args.quick, design, source).check()
    return Job("crossing", params, inputs, args.out, f"{REPORT_NAME}_crossing", params.files)


def run_crossing_job(job: Job, files: ReportSet, argv, progress) -> int:
    results, histories = run_crossing_study(job.inputs, progress)
    data = {"meta": meta(job, argv, progress, job.inputs.quick, job.inputs.models) | {"readings": ["mechanics"],
                                                                                    "heights_m": list(job.params.test.bump_heights_m)},
            "parameters": parameter_rows(job.params), "crossing": results, "failures": results["failures"],
            "flags": results["flags"], "verdict": results["verdict"]}
    data["crossing"]["histories_csv"] = write_crossing_histories(files, histories)
    progress("writing the report")
    write_report(files.path(f"{job.name}.pdf"), data, histories, pages=crossing_pages(data))
    data["meta"]["run_time_s"] = progress.elapsed_s
    write_json(files.path(f"{job.name}.json"), data)
    return 1 if results["failures"] else 0


def write_crossing_histories(files: ReportSet, histories: dict) -> list[str]:
    names = []
    for (height, speed, model), response in histories.items():
        name = f"{REPORT_NAME}_crossing_h{height}_v{speed:g}_{model}.csv"
        write_csv(files.path(name), response.histories())
        names.append(name)
    return names


def run_test_plan_job(job: Job, files: ReportSet, argv, progress) -> int:
    plan = run_plan_study(job.inputs, progress)
    data = {"meta": meta(job, argv, progress, job.inputs.quick, (job.inputs.engine,)) | {"readings": ["mechanics"],
                                                                                         "heights_m": []},
            **{key: plan[key] for key in ("identified_frequency_Hz", "identified_damping_ratio", "coupled_frequencies_Hz",
                                          "bare_bridge_frequencies_Hz", "bump_height_window_m")},
            "parameters": parameter_rows(job.params), "test_plan": plan, "failures": [],
            "flags": plan["plan"]["engine_confirmation"]["flags"], "verdict": plan["verdict"]}
    progress("writing the report")
    write_report(files.path(f"{job.name}.pdf"), data, {}, pages=PLAN_PAGES)
    data["meta"]["run_time_s"] = progress.elapsed_s
    write_json(files.path(f"{job.name}.json"), data)
    return 0


def _design_moment(args, params) -> tuple[float | None, str]:
    """M_s from --design-moment or the file; a ParameterError when --design-moment meets a design-moment table
    (the table governs every section, a single number would silently override or be overridden)."""
    if args.design_moment is not None:
        if params.bridge.design_moment_envelope == "table" or params.bridge.design_moment_envelope_Nm is not None:
            raise ParameterError(f"--design-moment {args.design_moment}: the parameter file gives a design-moment "
                                 "table (bridge.design_moment_envelope_x_m / _Nm), which governs; expected one of "
                                 "the two: drop --design-moment, or --set bridge.design_moment_envelope=midspan "
                                 "without the table")
        return args.design_moment, "--design-moment"
    in_file = params.bridge.design_moment_Nm
    return in_file, (params.sources.get("bridge.design_moment_Nm", "") if in_file is not None else "")


def meta(job: Job, argv, progress, quick: bool, engines) -> dict:
    return {"case": job.params.name, "citation": job.params.citation, "quick": quick, "engines": list(engines),
            "study": job.study, "command": " ".join(["python -m compare.run", shlex.join(argv)]).strip(),
            "tool_version": tool_version(),
            "input_files": [{"path": p, "sha256": h} for p, h in job.files],
            "versions": software_versions(), "git_commit": git_commit(), "date": utc_now(),
            "run_time_s": progress.elapsed_s,
            "time_origin": "every history starts at the model's release of the obstacle; plots and the CSV column "
                           "time_from_first_rear_landing_s put t = 0 at each model's first rear-tire landing"}


def run_validation(job: Job, files: ReportSet, argv, progress) -> int:
    results, histories, responses = run_study(job.inputs, progress)
    inputs = job.inputs
    results["meta"] = meta(job, argv, progress, inputs.quick, inputs.engines) | {
        "heights_m": list(inputs.heights_m), "readings": list(inputs.readings)}
    results["parameters"] = parameter_rows(job.params)
    results["histories_csv"] = write_histories(files, histories)
    if job.animate:
        results["animations"] = write_animations(files, responses, job.params, inputs.engines, progress)
    progress("writing the report")
    write_report(files.path(f"{job.name}.pdf"), results, histories, VALIDATION_PAGES)
    results["meta"]["run_time_s"] = progress.elapsed_s
    write_json(files.path(f"{job.name}.json"), results)
    return 1 if results["failures"] else 0


def run_slab_bridge(job: Job, files: ReportSet, argv, progress) -> int:
    slab = run_slab_study(job.inputs, progress)
    data = {"meta": meta(job, argv, progress, job.inputs.quick, job.inputs.engines) | {
                "readings": list(METHOD_READINGS), "heights_m": []},
            "limit_heights_m": slab["limit_heights_m"], "phi": slab["phi"],
            "parameters": parameter_rows(job.params), "slab_bridge": slab, "failures": slab["failures"],
            "flags": slab_flags(slab["results_by_definition"]), "verdict": {"lines": slab["verdict"]}}
    progress("writing the report")
    write_report(files.path(f"{job.name}.pdf"), data, {}, pages=SLAB_PAGES)
    data["meta"]["run_time_s"] = progress.elapsed_s
    write_json(files.path(f"{job.name}.json"), data)
    return 1 if slab["failures"] else 0


def write_animations(files: ReportSet, responses: dict, params, engines, progress) -> list[dict]:
    """A GIF of the drop at each height, by the first engine that ran (one frame per 10 ms)."""
    model = next((name for name in engines if responses.get(name)), None)
    if model is None:
        progress("--animate: no engine result to animate")
        return []
    written = []
    for height, response in responses[model].items():
        name = f"{REPORT_NAME}_animation_h{height}_{model}.gif"
        progress(f"--animate: {name}")
        frames = write_animation(files.path(name), response, params)
        written.append({"file": name, "model": model, "height_m": height, "frames": frames,
                        "frame_step_s": FRAME_STEP_S})
    return written


def write_histories(files: ReportSet, histories: dict) -> list[str]:
    names = []
    for (height, model), columns in histories.items():
        name = f"{REPORT_NAME}_h{height}_{model.replace('[', '_').replace(']', '').replace(',', '_').replace('=', '-')}.csv"
        write_csv(files.path(name), columns)
        names.append(name)
    return names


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
            runner = {"validation": run_validation, "slab-bridge": run_slab_bridge, "test-plan": run_test_plan_job,
                      "crossing": run_crossing_job}[job.study]
            code = runner(job, files, argv, progress)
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
    """The study's answer on stdout: its JSON's verdict lines, as written (so the two cannot differ)."""
    import json

    print("\n".join(json.loads(json_path.read_text())["verdict"]["lines"]))


if __name__ == "__main__":
    sys.exit(main())
