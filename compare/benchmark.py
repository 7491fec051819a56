"""python -m compare.benchmark: speed figures, measured in one run (not a test).

Targets: the paper reading <= 1 ms for a 2 s response with 10 modes, one limit height
search <= 10 ms; the corrected method (`mechanics`, 20 modes, piecewise-exact) <= 5 ms
per response and <= 50 ms per limit search; one converged 2 s drop <= 0.3 s per engine
(not met yet); the unilateral front tire costs each engine at most 20 %; the whole
default run of compare.run <= 30 s. Each figure is the best of several repeats (wall
time), ratios are measured in the same run.
"""

import argparse
import time

from analytic import AnalyticModel, MethodSettings
from models import builtin_parameter_file, load_parameters
from models.cli import add_version_argument


def best_time_s(function, repeats: int) -> float:
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        best = min(best, time.perf_counter() - start)
    return best


def analytic_rows(params, repeats: int) -> list[tuple[str, float, str]]:
    settings = MethodSettings(mode_count=10, duration_s=2.0)
    exact = AnalyticModel(params, settings=settings)
    rk4 = AnalyticModel(params, settings=MethodSettings(mode_count=10, duration_s=2.0, solver="rk4", rk4_step_s=1e-4))
    design = exact.peak_midspan_moment_Nm(0.25)
    run_s = best_time_s(lambda: exact.run(0.25), repeats)
    build_s = best_time_s(lambda: AnalyticModel(params, settings=settings).run(0.25), repeats)
    rk4_s = best_time_s(lambda: rk4.run(0.25), max(1, repeats // 10))
    limit_s = best_time_s(lambda: exact.limit_height(design), repeats)
    samples = len(settings.times_s)
    return [
        (f"paper reading, 2 s response, 10 modes, {samples} samples", run_s, "target <= 1 ms (exact solver)"),
        ("model build + first response (assembly, eigendecomposition)", build_s, ""),
        ("RK4 at 0.1 ms step, same response", rk4_s, f"RK4 / exact = {rk4_s / run_s:.0f}x"),
        ("one limit-height search (Eq. 18, to 1 mm)", limit_s, "target <= 10 ms"),
    ]


def mechanics_times_s(params, repeats: int) -> dict[str, float]:
    """The corrected method (reading `mechanics`, 20 modes): one 2 s response, one limit search."""
    model = AnalyticModel(params, "mechanics", MethodSettings(mode_count=20, duration_s=2.0))
    design = model.peak_midspan_moment_Nm(0.25)
    return {"response": best_time_s(lambda: model.run(0.25), repeats),
            "limit": best_time_s(lambda: model.limit_height(design), max(1, repeats // 5))}


def engine_rows(params, repeats: int) -> list[tuple[str, float, str]]:
    """Each engine's 2 s drop at h = 0.25 m, compression-only front tire against the two-sided one."""
    from multibody.exudyn import ExudynSettings
    from multibody.exudyn import simulate_drop as exudyn_drop
    from multibody.mujoco import MujocoSettings
    from multibody.mujoco import simulate_drop as mujoco_drop

    mechanics = mechanics_times_s(params, 5 * repeats)
    rows = [("mechanics reading (the corrected method), 2 s response, 20 modes", mechanics["response"],
             "target <= 5 ms"),
            ("mechanics reading, one limit-height search", mechanics["limit"], "target <= 50 ms")]
    target = "target <= 0.3 s (converged to 0.2 %: tests/test_tire_contact.py)"
    for name, simulate, settings_type in (("Exudyn", exudyn_drop, ExudynSettings), ("MuJoCo", mujoco_drop, MujocoSettings)):
        times = {law: best_time_s(lambda: simulate(params, 0.25, settings_type(front_tire=law)), repeats)
                 for law in ("compression_only", "two_sided")}
        step = simulate(params, 0.25, settings_type()).settings["step_used_s"]
        rows.append((f"{name} drop, 2 s, {step * 1e3:g} ms step, both tires compression-only",
                     times["compression_only"],
                     f"{target}; / mechanics = {times['compression_only'] / mechanics['response']:.0f}x"))
        rows.append((f"{name} drop, same, front tire two-sided (first release)", times["two_sided"],
                     f"unilateral / two-sided = {times['compression_only'] / times['two_sided']:.2f} (target <= 1.20)"))
    return rows


def default_run_rows() -> list[tuple[str, float, str]]:
    """The whole `python -m compare.run`, with its breakdown per model (from the run's JSON)."""
    import json
    import tempfile
    from pathlib import Path

    from compare.run import REPORT_NAME
    from compare.run import main as run_main

    with tempfile.TemporaryDirectory() as folder:
        start = time.perf_counter()
        run_main(["--out", folder])
        total = time.perf_counter() - start
        timings = json.loads((Path(folder) / REPORT_NAME / f"{REPORT_NAME}.json").read_text())["timings_s"]
    rows = [("whole default run (python -m compare.run)", total, "target <= 30 s")]
    rows += [(f"  of which {name}", seconds, "") for name, seconds in timings.items()]
    return rows


def _positive_count(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"--repeats {text!r}: expected a whole number >= 1") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"--repeats {value}: expected a whole number >= 1")
    return value


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(prog="python -m compare.benchmark", description=__doc__.splitlines()[0])
    add_version_argument(parser)
    parser.add_argument("--repeats", type=_positive_count, default=50, help="repeats per figure (best of), >= 1")
    parser.add_argument("--skip-default-run", action="store_true", help="leave out the whole-run row (about 20 s)")
    args = parser.parse_args(argv)
    params = load_parameters(builtin_parameter_file("tan2017_section41"))
    print(f"{'what':<62} {'time':>10}  note")
    rows = analytic_rows(params, args.repeats) + engine_rows(params, max(1, args.repeats // 25))
    if not args.skip_default_run:
        rows += default_run_rows()
    for what, seconds, note in rows:
        shown = f"{seconds:>7.2f} s " if seconds >= 1.0 else f"{seconds * 1e3:>7.3f} ms"
        print(f"{what:<62} {shown}  {note}")


if __name__ == "__main__":
    main()
