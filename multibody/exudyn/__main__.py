"""python -m multibody.exudyn --params FILE --height H [--set KEY=VALUE] --json"""

import sys

from models.cli import (add_parameter_arguments, add_version_argument, argument_parser, fail, interruptible,
                        parameters_from_args, print_engine_summary)

from models.errors import EngineError
from models.settings import BEAM_DAMPING, TIRE_LAWS

from .model import ExudynSettings, simulate_drop


@interruptible
def main(argv=None) -> None:
    parser = argument_parser("multibody.exudyn", description="Exudyn ANCF model of the bump test at one height.")
    add_version_argument(parser)
    add_parameter_arguments(parser)
    defaults = ExudynSettings()
    parser.add_argument("--elements", type=int, default=defaults.element_count, help="ANCF elements")
    parser.add_argument("--step", type=float, default=None,
                        help="time step [s] (default: the shortest wheel-hop period / 60, at most 1 ms)")
    parser.add_argument("--duration", type=float, default=defaults.duration_s, help="duration [s]")
    parser.add_argument("--output-step", type=float, default=None, help="output interval [s] (default: every step)")
    parser.add_argument("--beam-damping", choices=BEAM_DAMPING, default=defaults.beam_damping)
    parser.add_argument("--front-tire", choices=TIRE_LAWS, default=defaults.front_tire,
                        help="front tire law (two_sided: a linear spring-damper that can pull, to show what the unilateral law changes)")
    args = parser.parse_args(argv)
    params = parameters_from_args(args)
    try:
        settings = ExudynSettings(element_count=args.elements, step_s=args.step, duration_s=args.duration,
                                  output_step_s=args.output_step, beam_damping=args.beam_damping,
                                  front_tire=args.front_tire)
        response = simulate_drop(params, args.height, settings)
    except (ValueError, EngineError) as error:
        fail(str(error))
    print_engine_summary(response, args.json)


if __name__ == "__main__":
    sys.exit(main())
