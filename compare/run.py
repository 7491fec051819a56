"""python -m compare.run: the main job.

Until the engine models and the report land, this runs the analytic method alone for
the paper's validation case (every reading, each bump height) and prints its peaks.
It compares nothing: there is no engine result yet to compare with.
"""

import argparse
import sys

from analytic import PRESETS, AnalyticModel
from models.cli import add_parameter_arguments, fail, parameters_from_args


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m compare.run", description=__doc__.splitlines()[0])
    add_parameter_arguments(parser, height=False)
    parser.add_argument("--readings", default=",".join(PRESETS), help="comma-separated reading presets")
    args = parser.parse_args(argv)
    params = parameters_from_args(args)
    print(f"case: {params.name}")
    print("engines: none yet (Exudyn and MuJoCo models are not implemented); analytic method only\n")
    print(f"{'reading':<12} {'h [m]':>6} {'peak deflection [mm]':>21} {'peak moment [kN m]':>19} {'tensile tire force':>19}")
    for name in args.readings.split(","):
        try:
            model = AnalyticModel(params, name)
        except ValueError as error:
            fail(str(error))
        for height in params.test.bump_heights_m:
            r = model.run(height)
            print(f"{name:<12} {height:>6.3f} {1e3 * r.peak_midspan_deflection_m:>21.3f} "
                  f"{1e-3 * r.peak_midspan_moment_Nm:>19.1f} {str(r.contact.tensile_force_detected):>19}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
