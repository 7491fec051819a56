"""python -m multibody.mujoco --params FILE --height H [--set KEY=VALUE] --json | --export FILE.xml"""

import sys
from pathlib import Path

from models.cli import (add_engine_arguments, add_parameter_arguments, add_version_argument, argument_parser,
                        engine_setting_values, fail, given, interruptible, parameters_from_args, print_engine_summary)
from models.errors import EngineError

from .mjcf import SOLVERS
from .model import simulate_drop
from .settings import MujocoSettings
from .viewer import viewer_mjcf


@interruptible
def main(argv=None) -> None:
    parser = argument_parser("multibody.mujoco", description="MuJoCo chain-of-links model of the bump test at one height.")
    add_version_argument(parser)
    add_parameter_arguments(parser, height=False)
    parser.add_argument("--height", type=float, default=None, metavar="H", help="bump height h [m] (required to simulate)")
    parser.add_argument("--json", action="store_true", help="print the JSON summary")
    parser.add_argument("--export", metavar="FILE.xml", help="write the viewer-ready MJCF model (at --height, default 0) "
                        "and stop: reset to the keyframe static_on_obstacle, set the control 'obstacle' to 0")
    defaults = MujocoSettings()
    parser.add_argument("--links", type=int, default=defaults.link_count, help="links in the beam chain")
    parser.add_argument("--armature-ratio", type=float, default=defaults.curvature_armature_ratio, metavar="BETA",
                        help="armature on the hinge angles' second differences, BETA x a link's rotational inertia "
                             "(0: none; caps the chain's highest modes so that a larger step is stable)")
    parser.add_argument("--solver", choices=SOLVERS, default=defaults.solver, help="MuJoCo's constraint solver")
    add_engine_arguments(parser, defaults, f"default: the largest stable step up to {defaults.max_step_s * 1e3:g} ms",
                         f"default {defaults.output_step_s * 1e3:g} ms")
    args = parser.parse_args(argv)
    params = parameters_from_args(args)
    try:
        settings = MujocoSettings(link_count=args.links, curvature_armature_ratio=args.armature_ratio,
                                  solver=args.solver, **engine_setting_values(args))
        if args.export:
            export(Path(args.export), viewer_mjcf(params, given(args.height, 0.0), settings))
            return
        if args.height is None:
            fail("--height is required unless --export is given")
        response = simulate_drop(params, args.height, settings)
    except (ValueError, EngineError) as error:
        fail(str(error))
    print_engine_summary(response, args.json)


def export(path: Path, document: str) -> None:
    """Write the viewer's MJCF, or fail naming --export, the path and why (no traceback)."""
    try:
        path.write_text(document)
    except OSError as error:
        fail(f"--export {str(path)!r}: cannot write the file ({error.strerror or error}); expected a writable file "
             "path in an existing folder")
    print(f"wrote {path}")


if __name__ == "__main__":
    sys.exit(main())
