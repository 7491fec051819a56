"""--study crossing: the truck driving over the block at the speeds of test.crossing_speeds_m_s."""

from models.cli import DEFAULT_PARAMETER_SET, given, parameters_from_args
from models.errors import ParameterError

from compare.crossing.pages import crossing_pages
from compare.crossing.study import CrossingInputs, run_crossing_study
from compare.jobs import REPORT_NAME, Job, design_moment, meta, write_pdf_and_json
from compare.registry import CROSSING_MODELS, DECK_MODELS, ENGINE_NAMES
from compare.report.output import write_csv
from compare.report.parameters import parameter_rows

NAME = "crossing"
OPTIONS = {"deck_models"}  # --deck-model: added by the slab-bridge study, shared


def add_arguments(parser) -> None:
    """No options of its own: the block's shape and the speeds are parameters (test.obstacle_*, test.crossing_*);
    --deck-model is the slab-bridge study's."""


def deck_crossing_models(params, asked) -> tuple[str, ...]:
    """The 3D deck models that cross beside the girder models: none without a [deck]; else modal_deck and those
    --deck-model asks for (a ParameterError for a deck model without a deck)."""
    asked = tuple(given(asked, ()))
    if params.deck is None:
        if asked:
            raise ParameterError(f"--deck-model {asked[0]}: {params.name} has no [deck] (models/README.md)")
        return ()
    return tuple(name for name in DECK_MODELS if name == DECK_MODELS[0] or name in asked)


def prepare(args) -> Job:
    args.params = given(args.params, DEFAULT_PARAMETER_SET)
    params = parameters_from_args(args, exit_on_error=False)
    design, source = design_moment(args, params)
    models = tuple(name for name in CROSSING_MODELS if name not in ENGINE_NAMES or name in args.engines)
    models += deck_crossing_models(params, args.deck_models)
    inputs = CrossingInputs(params, models, args.quick, design, source).check()
    return Job(NAME, params, inputs, args.out, f"{REPORT_NAME}_crossing", params.files)


def run(job: Job, files, argv, progress) -> int:
    results, histories = run_crossing_study(job.inputs, progress)
    origin = "every crossing's history starts when the truck starts (its rear axle at the start position)"
    data = {"meta": meta(job, argv, progress, job.inputs.quick, job.inputs.models, origin) | {"readings": ["mechanics"],
                                                                                    "heights_m": list(job.params.test.bump_heights_m)},
            "parameters": parameter_rows(job.params), "crossing": results, "failures": results["failures"],
            "flags": results["flags"], "verdict": results["verdict"]}
    data["crossing"]["histories_csv"] = write_histories(files, histories)
    write_pdf_and_json(job, files, data, histories, crossing_pages(data), progress)
    return 1 if results["failures"] else 0


def write_histories(files, histories: dict) -> list[str]:
    names = []
    for (height, speed, model), response in histories.items():
        name = f"{REPORT_NAME}_crossing_h{height}_v{speed:g}_{model}.csv"
        write_csv(files.path(name), response.histories())
        names.append(name)
    return names
