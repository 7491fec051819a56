"""--study validation (the default): the method (every reading) and the engines on one bridge."""

import argparse

from models.cli import DEFAULT_PARAMETER_SET, given, parameters_from_args

from compare.registry import PRESETS, check_reading
from compare.jobs import REPORT_NAME, Job, design_moment, meta, write_pdf_and_json
from compare.report.animation import FRAME_STEP_S, write_animation
from compare.report.output import write_csv
from compare.report.parameters import parameter_rows
from compare.validation.pages import VALIDATION_PAGES
from compare.validation.study import StudyInputs, run_study

NAME = "validation"
OPTIONS = {"heights", "readings", "max_height", "animate"}


def add_arguments(parser) -> None:
    parser.add_argument("--heights", type=_heights, default=None, metavar="H1,H2",
                        help="bump heights [m] (default: the parameter file's test.bump_heights_m)")
    parser.add_argument("--reading", action="append", dest="readings", default=None, metavar="READING",
                        help=f"deprecated alias of --model analytic[READING] (default: the presets {', '.join(PRESETS)})")
    parser.add_argument("--max-height", type=float, default=None, metavar="H",
                        help="upper end of the limit-height search [m] (default and largest: the models' range, "
                        "a sin(0.245 rad), where the initial pitch leaves the linear half-car)")
    parser.add_argument("--animate", action="store_true", default=None,
                        help="also write a GIF of the drop at each height (the first engine; a frame per 10 ms)")


def _heights(text):
    try:
        values = tuple(float(part) for part in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"--heights {text!r}: expected comma-separated numbers in m") from None
    if len(set(values)) != len(values):
        raise argparse.ArgumentTypeError(f"--heights {text!r}: a height is given twice")
    return values


def prepare(args) -> Job:
    args.params = given(args.params, DEFAULT_PARAMETER_SET)
    params = parameters_from_args(args, exit_on_error=False)
    readings = tuple(given(args.readings, PRESETS))
    for spec in readings:
        check_reading(spec)
    design, source = design_moment(args, params)
    inputs = StudyInputs(params, given(args.heights, params.test.bump_heights_m), args.engines, readings, args.quick,
                         design, source, args.max_height).check()
    return Job(NAME, params, inputs, args.out, REPORT_NAME, params.files, bool(args.animate))


def run(job: Job, files, argv, progress) -> int:
    results, histories, responses = run_study(job.inputs, progress)
    inputs = job.inputs
    results["meta"] = meta(job, argv, progress, inputs.quick, inputs.engines) | {
        "heights_m": list(inputs.heights_m), "readings": list(inputs.readings)}
    results["parameters"] = parameter_rows(job.params)
    results["histories_csv"] = write_histories(files, histories)
    if job.animate:
        results["animations"] = write_animations(files, responses, job.params, inputs.engines, progress)
    write_pdf_and_json(job, files, results, histories, VALIDATION_PAGES, progress)
    return 1 if results["failures"] else 0


def write_animations(files, responses: dict, params, engines, progress) -> list[dict]:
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


def write_histories(files, histories: dict) -> list[str]:
    names = []
    for (height, model), columns in histories.items():
        name = f"{REPORT_NAME}_h{height}_{model.replace('[', '_').replace(']', '').replace(',', '_').replace('=', '-')}.csv"
        write_csv(files.path(name), columns)
        names.append(name)
    return names
