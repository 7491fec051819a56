"""python -m multibody.exudyn --params FILE --height H [--set KEY=VALUE] --json"""

import sys

from models.cli import (add_engine_arguments, add_parameter_arguments, add_version_argument, argument_parser,
                        engine_setting_values, fail, interruptible, parameters_from_args, print_engine_summary)
from models.errors import EngineError

from .model import MAX_STEP_S, ExudynSettings, simulate_drop


@interruptible
def main(argv=None) -> None:
    parser = argument_parser("multibody.exudyn", description="Exudyn ANCF model of the bump test at one height.")
    add_version_argument(parser)
    add_parameter_arguments(parser)
    defaults = ExudynSettings()
    parser.add_argument("--elements", type=int, default=defaults.element_count, help="ANCF elements")
    add_engine_arguments(parser, defaults, f"default: the shortest wheel-hop period / 60, at most {MAX_STEP_S * 1e3:g} ms",
                         "default: every step")
    args = parser.parse_args(argv)
    params = parameters_from_args(args)
    try:
        settings = ExudynSettings(element_count=args.elements, **engine_setting_values(args))
        response = simulate_drop(params, args.height, settings)
    except (ValueError, EngineError) as error:
        fail(str(error))
    print_engine_summary(response, args.json)


if __name__ == "__main__":
    sys.exit(main())
