"""python -m analytic --params FILE --height H [--reading NAME] [--set KEY=VALUE] --json"""

import sys

from models.cli import (add_parameter_arguments, add_version_argument, argument_parser, fail, interruptible,
                        parameters_from_args, print_summary)

from .method import SOLVERS, AnalyticModel, MethodSettings
from .readings import CHOICES, DEFAULT_READING, PRESETS


@interruptible
def main(argv=None) -> None:
    parser = argument_parser("analytic", description="The paper's analytic method for one bump height.")
    add_version_argument(parser)
    add_parameter_arguments(parser)
    parser.add_argument(
        "--reading", default=DEFAULT_READING,
        help=f"preset ({', '.join(PRESETS)}) optionally followed by ,choice=option; choices: "
        + "; ".join(f"{c.name} ({c.equation}): {'|'.join(c.options)}" for c in CHOICES),
    )
    parser.add_argument("--modes", type=int, default=MethodSettings.mode_count, help="mode count n")
    parser.add_argument("--solver", choices=SOLVERS, default=MethodSettings.solver, help="stage III solver")
    parser.add_argument("--duration", type=float, default=MethodSettings.duration_s, help="duration [s]")
    args = parser.parse_args(argv)
    params = parameters_from_args(args)
    try:
        settings = MethodSettings(mode_count=args.modes, solver=args.solver, duration_s=args.duration)
        model = AnalyticModel(params, args.reading, settings)
        response = model.run(args.height)
    except ValueError as error:
        fail(str(error))
    summary = response.summary()
    summary["reading"] = model.reading.name
    summary["tensile_tire_force"] = response.contact.tensile_force_detected
    summary["static_midspan_deflection_m"], summary["static_midspan_moment_Nm"] = model.static_midspan()
    print_summary(summary, args.json)


if __name__ == "__main__":
    sys.exit(main())
