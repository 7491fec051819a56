"""python -m compare.run: the main job.

Runs the paper's validation case with the analytic method (each reading) and the
engine models implemented so far (Exudyn; MuJoCo is not implemented yet), and prints
the peak mid-span deflection and moment with the method's error against the engine.
The PDF report is not implemented yet.
"""

import argparse
import sys
import time

from analytic import PRESETS, AnalyticModel
from models.cli import add_parameter_arguments, fail, parameters_from_args
from multibody.common import EngineError

from .errors import PAPER_ERRORS, compare_peaks


def engine_runs(params, heights) -> dict:
    """{height: Response or the EngineError text} for the Exudyn model."""
    from multibody.exudyn import simulate_drop

    results = {}
    for height in heights:
        start = time.perf_counter()
        try:
            results[height] = simulate_drop(params, height)
        except EngineError as error:
            results[height] = str(error)
        print(f"  exudyn h = {height} m: {time.perf_counter() - start:.1f} s", file=sys.stderr)
    return results


def print_table(params, readings, engines) -> None:
    print(f"{'reading':<12} {'h [m]':>6} {'method [mm]':>12} {'exudyn [mm]':>12} {'method err':>11} "
          f"{'exudyn excess':>14} {'paper':>7} {'method [kN m]':>14} {'exudyn [kN m]':>14}")
    for name in readings:
        try:
            model = AnalyticModel(params, name)
        except ValueError as error:
            fail(str(error))
        for height in params.test.bump_heights_m:
            method = model.run(height)
            engine = engines[height]
            if isinstance(engine, str):
                print(f"{name:<12} {height:>6.3f} {1e3 * method.peak_midspan_deflection_m:>12.3f}  exudyn FAILED: {engine}")
                continue
            deflection, moment = compare_peaks(method, engine)
            paper = PAPER_ERRORS.get(round(height, 3))
            print(f"{name:<12} {height:>6.3f} {1e3 * deflection.method:>12.3f} {1e3 * deflection.engine:>12.3f} "
                  f"{deflection.method_error:>11.1%} {deflection.engine_excess:>14.1%} "
                  f"{(f'{paper:.2%}' if paper else '-'):>7} {1e-3 * moment.method:>14.1f} {1e-3 * moment.engine:>14.1f}")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m compare.run", description=__doc__.splitlines()[0])
    add_parameter_arguments(parser, height=False)
    parser.add_argument("--readings", default=",".join(PRESETS), help="comma-separated readings (see python -m analytic --help)")
    args = parser.parse_args(argv)
    params = parameters_from_args(args)
    print(f"case: {params.name}")
    print("engines: exudyn (MuJoCo model not implemented yet); no PDF report yet\n")
    engines = engine_runs(params, params.test.bump_heights_m)
    print_table(params, args.readings.split(","), engines)
    print("\nmethod err = (method - engine) / engine; exudyn excess = (engine - method) / method "
          "(the paper's 'FEM larger by'); paper = the paper's ANSYS figure")
    return 1 if any(isinstance(r, str) for r in engines.values()) else 0


if __name__ == "__main__":
    sys.exit(main())
