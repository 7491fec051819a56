"""--study test-plan: the bump-height window and what the test identifies."""

from models.cli import DEFAULT_PARAMETER_SET, given, parameters_from_args, positive_option
from models.errors import ParameterError

from compare.jobs import REPORT_NAME, Job, design_moment, meta, write_pdf_and_json
from compare.registry import check_model_inputs
from compare.report.parameters import parameter_rows
from compare.test_plan.pages import PLAN_PAGES
from compare.test_plan.planning import PlanInputs
from compare.test_plan.sensing import SENSORS, SensorModel
from compare.test_plan.study import run_plan_study

NAME = "test-plan"
OPTIONS = {"sensor", "noise_density", "sampling_rate", "record_length", "margin"}


def add_arguments(parser) -> None:
    plan = parser.add_argument_group("--study test-plan")
    plan.add_argument("--sensor", choices=tuple(SENSORS), default=None,
                      help="accelerometer type for its typical noise density (default piezoelectric; "
                      "compare/test_plan/sensing.py)")
    plan.add_argument("--noise-density", type=float, default=None, metavar="D",
                      help="accelerometer noise density [(m/s^2)/sqrt(Hz)] (overrides --sensor)")
    plan.add_argument("--sampling-rate", type=float, default=None, metavar="FS", help="sampling rate [Hz] (default 200)")
    plan.add_argument("--record-length", type=float, default=None, metavar="T",
                      help="free-decay record after the landing [s] (default 10)")
    plan.add_argument("--margin", type=float, default=None, metavar="M",
                      help="the window's top is h_lim x M (default 1: no margin; choose your own)")


def prepare(args) -> Job:
    args.params = given(args.params, DEFAULT_PARAMETER_SET)
    params = parameters_from_args(args, exit_on_error=False)
    design, source = design_moment(args, params)
    density = given(args.noise_density, SENSORS[given(args.sensor, "piezoelectric")])
    sensor = SensorModel(positive_option("--noise-density", density),
                         positive_option("--sampling-rate", given(args.sampling_rate, SensorModel.sampling_rate_Hz)),
                         positive_option("--record-length", given(args.record_length, SensorModel.record_length_s)))
    margin = given(args.margin, 1.0)
    if not 0 < margin <= 1:
        raise ParameterError(f"--margin {margin}: expected a number in (0, 1]")
    check_model_inputs(args.engines[0], params, args.quick)
    inputs = PlanInputs(params, sensor, engine=args.engines[0], design_moment_Nm=design, design_moment_source=source,
                        margin=margin, quick=args.quick)
    return Job(NAME, params, inputs, args.out, f"{REPORT_NAME}_test_plan", params.files)


def run(job: Job, files, argv, progress) -> int:
    plan = run_plan_study(job.inputs, progress)
    data = {"meta": meta(job, argv, progress, job.inputs.quick, (job.inputs.engine,)) | {"readings": ["mechanics"],
                                                                                         "heights_m": []},
            **{key: plan[key] for key in ("identified_frequency_Hz", "identified_damping_ratio", "coupled_frequencies_Hz",
                                          "bare_bridge_frequencies_Hz", "bump_height_window_m")},
            "parameters": parameter_rows(job.params), "test_plan": plan, "failures": [],
            "flags": plan["plan"]["engine_confirmation"]["flags"], "verdict": plan["verdict"]}
    write_pdf_and_json(job, files, data, {}, PLAN_PAGES, progress)
    return 0
