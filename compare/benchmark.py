"""python -m compare.benchmark: speed figures, measured in one run (not a test).

Targets: the paper reading <= 1 ms for a 2 s response with 10 modes; the corrected method
(`mechanics`, 20 modes, piecewise-exact) <= 5 ms per response; a limit-height search (the
first crossing, analytic/limit.py) <= 0.5 s per case for a reading's full scan, and for an
engine at most 2 x the runs of the previous bracket-by-doubling search (which assumed a
monotonic M(h)) on the shipped cases; a 2 s drop at today's accuracy <= 0.15 s in
Exudyn and <= 0.3 s in MuJoCo, each speed measure shown with its time and its peaks
against a finer reference; one crossing of the 20 m span at 10 km/h (about 10 s simulated)
<= 3 s per engine, beside its drop; the 3D deck: modal_deck <= 50 ms per 2 s drop, an engine's deck <= 10 s;
the whole default run of compare.run <= 30 s. Each figure is
the best of several repeats (wall time), ratios are measured in the same run. The sweep's
figures: python -m compare.sweep.benchmark.
"""

import argparse
import time

from models import builtin_parameter_file, load_parameters
from models.cli import add_version_argument, argument_parser, interruptible
from models.scenario import Drop

from compare.registry import method_model, model_entry


def best_time_s(function, repeats: int) -> float:
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        best = min(best, time.perf_counter() - start)
    return best


def analytic_rows(params, repeats: int) -> list[tuple[str, float, str]]:
    settings = dict(mode_count=10, duration_s=2.0)
    exact = method_model(params, "paper", **settings)
    rk4 = method_model(params, "paper", **settings, solver="rk4", rk4_step_s=1e-4)
    design = exact.peak_midspan_moment_Nm(0.25)
    run_s = best_time_s(lambda: exact.run(0.25), repeats)
    build_s = best_time_s(lambda: method_model(params, "paper", **settings).run(0.25), repeats)
    rk4_s = best_time_s(lambda: rk4.run(0.25), max(1, repeats // 10))
    limit_s = best_time_s(lambda: exact.limit_height(design), max(1, repeats // 10))
    samples = len(exact.settings.times_s)
    return [
        (f"paper reading, 2 s response, 10 modes, {samples} samples", run_s, "target <= 1 ms (exact solver)"),
        ("model build + first response (assembly, eigendecomposition)", build_s, ""),
        ("RK4 at 0.1 ms step, same response", rk4_s, f"RK4 / exact = {rk4_s / run_s:.0f}x"),
        ("one limit-height search (Eq. 18: the first crossing, scanned to the bound)", limit_s,
         "target <= 0.5 s per case (the full scan)"),
    ]


def mechanics_times_s(params, repeats: int) -> dict[str, float]:
    """The corrected method (reading `mechanics`, 20 modes): one 2 s response, one limit search."""
    model = method_model(params, "mechanics", mode_count=20, duration_s=2.0)
    design = model.peak_midspan_moment_Nm(0.25)
    return {"response": best_time_s(lambda: model.run(0.25), repeats),
            "limit": best_time_s(lambda: model.limit_height(design), max(1, repeats // 5))}


def engine_rows(params, repeats: int) -> list[tuple[str, float, str]]:
    """The corrected method, then each engine's 2 s drop at h = 0.25 m under each speed measure."""
    mechanics = mechanics_times_s(params, 5 * repeats)
    rows = [("mechanics reading (the corrected method), 2 s response, 20 modes", mechanics["response"],
             "target <= 5 ms"),
            ("mechanics reading, one limit-height search (the full first-crossing scan)", mechanics["limit"],
             "target <= 0.5 s")]
    return rows + exudyn_rows(params, repeats) + mujoco_rows(params, repeats)


def _peak_note(response, reference) -> str:
    deflection = response.peak_midspan_deflection_m / reference.peak_midspan_deflection_m - 1
    moment = response.peak_midspan_moment_Nm / reference.peak_midspan_moment_Nm - 1
    return f"peaks vs reference {deflection:+.3%} / {moment:+.3%}"


def exudyn_rows(params, repeats: int) -> list[tuple[str, float, str]]:
    """Exudyn: the sparse linear solver against the dense one (same numbers), 20/40/80 elements, the tire law as
    a symbolic function against a Python one (and a two-sided front tire: one law fewer), exudynFast (a fresh
    process)."""
    entry = model_entry("exudyn")

    def drop(settings):
        return entry.run(params, Drop(0.25), settings)

    reference = drop(entry.settings(element_count=80))
    rows = []
    for label, changes in (("default (40 elements, Gauss orders 7 / 3, sparse LU, symbolic tire law)", {}),
                           ("tire law as a Python user function", {"tire_function": "python"}),
                           ("dense LU", {"linear_solver": "dense"}),
                           ("the ANCF cable's full Gauss orders (9 / 5)", {"element_integration": "full"}),
                           ("20 elements", {"element_count": 20}),
                           ("front tire two-sided (one user function fewer)", {"front_tire": "two_sided"})):
        settings = entry.settings(**changes)
        seconds = best_time_s(lambda: drop(settings), repeats)
        note = _peak_note(drop(settings), reference) + " (80 elements)"
        rows.append((f"Exudyn drop, 2 s: {label}", seconds, ("target <= 0.15 s; " if not rows else "") + note))
    rows.append(("Exudyn drop, default, with sys.exudynFast (no range checks)", _exudyn_fast_s(repeats),
                 "a fresh process; not the default: an index error would crash instead of raising"))
    return rows


def _exudyn_fast_s(repeats: int) -> float:
    import subprocess
    import sys

    code = ("import sys; sys.exudynFast = True\n"
            "from compare.benchmark import best_time_s\n"
            "from models import builtin_parameter_file, load_parameters\n"
            "from multibody.exudyn import simulate_drop\n"
            "p = load_parameters(builtin_parameter_file('tan2017_section41'))\n"
            f"print(best_time_s(lambda: simulate_drop(p, 0.25), {repeats}))")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    return float(done.stdout.split()[-1])


def mujoco_rows(params, repeats: int) -> list[tuple[str, float, str]]:
    """MuJoCo: the default (34 links, curvature armature, PGS, the largest stable step <= 0.25 ms) against the
    30-link chain without armature, each speed measure alone, 20 links at its own stable step (the chain's error falls as
    N^-2) and the two-sided front tire; the reference is 60 links at 25 us without armature (Newton)."""
    entry = model_entry("mujoco")

    def drop(settings):
        return entry.run(params, Drop(0.25), settings)

    reference = drop(entry.settings(link_count=60, max_step_s=2.5e-5, curvature_armature_ratio=0.0, solver="Newton"))
    rows = []
    for label, changes in (("default (34 links, curvature armature 0.5, PGS)", {}),
                           ("30 links, no armature, Newton", dict(link_count=30, curvature_armature_ratio=0.0,
                                                                  solver="Newton", max_step_s=1e-4)),
                           ("default with the Newton solver", {"solver": "Newton"}),
                           ("default without armature (its own stable step)", {"curvature_armature_ratio": 0.0}),
                           ("20 links, no armature, max step 0.5 ms", dict(link_count=20, max_step_s=5e-4,
                                                                          curvature_armature_ratio=0.0)),
                           ("front tire two-sided", {"front_tire": "two_sided"})):
        settings = entry.settings(**changes)
        seconds = best_time_s(lambda: drop(settings), repeats)
        response = drop(settings)
        note = f"step {response.settings['step_used_s'] * 1e3:g} ms; " + _peak_note(response, reference) + " (60 links)"
        rows.append((f"MuJoCo drop, 2 s: {label}", seconds, ("target <= 0.3 s; " if not rows else "") + note))
    return rows


LIMIT_CASES = (("tan2017_section41", 1155932.0), ("models/data/cases/nonmonotonic_deck.toml", None))


def limit_rows() -> list[tuple[str, float, str]]:
    """Each shipped case's limit search: the corrected method's scan (time, runs) and every engine's guided
    search (runs) against the previous bracket-by-doubling search's runs on the same engine."""
    from compare.registry import ENGINE_NAMES, method_guide, model_entry
    from models.height_bound import height_bound

    rows = []
    for name, design in LIMIT_CASES:
        params = load_parameters(builtin_parameter_file(name) if "/" not in name else name)
        design = design or params.bridge.design_moment_Nm
        bound = height_bound(params)
        start = time.perf_counter()
        guide = method_guide(params, design, bound)
        scan_s = time.perf_counter() - start
        label = name.split("/")[-1].removesuffix(".toml")
        rows.append((f"limit scan, corrected method, {label}", scan_s,
                     f"{guide.scan.evaluations} runs, {guide.scan.text()}; target <= 0.5 s"))
        for engine in ENGINE_NAMES:
            entry = model_entry(engine)
            settings = entry.settings()
            moment = lambda h: entry.simulate(params, h, settings).peak_midspan_moment_Nm
            start = time.perf_counter()
            found = entry.limit_height(params, design, settings, bound, guide)
            seconds = time.perf_counter() - start
            previous = _doubling_search_runs(moment, design, bound.height_m)
            rows.append((f"  {engine} limit search, {label}", seconds,
                         f"{found.evaluations} runs ({found.text()}) against {previous} for the previous search: "
                         f"{found.evaluations / previous:.2f} x; target <= 2 x"))
    return rows


def _doubling_search_runs(moment, design_Nm: float, top_m: float) -> int:
    """The runs of the previous search: h = 0, then 5, 10, 20 ... cm until M >= M_s, then Brent in sqrt(h) to
    1 mm (the search the first-crossing scan replaced; kept here only to count its runs)."""
    from scipy.optimize import brentq

    seen = {}

    def excess(h):
        if h not in seen:
            seen[h] = moment(h) - design_Nm
        return seen[h]

    low, high = 0.0, min(0.05, top_m)
    excess(low)
    while excess(high) < 0 and high < top_m:
        low, high = high, min(2.0 * high, top_m)
    if excess(high) >= 0:
        brentq(lambda s: excess(s * s), low ** 0.5, high ** 0.5, xtol=1e-3 / (4.0 * high ** 0.5))
    return len(seen)


def crossing_rows(params) -> list[tuple[str, float, str]]:
    """One crossing of the span at 10 km/h over a smooth deck (about 10 s simulated, the truck from the
    approach slab to past the far support) per crossing model, beside the same model's 2 s drop."""
    from compare.registry import CROSSING_MODELS, model_entry
    from models.scenario import Crossing, Drop

    speed = 10 / 3.6
    start = -params.vehicle.axle_spacing_m - 1.0
    crossing = Crossing(speed, start, (params.bridge.span_m + 1.0 - start) / speed)
    rows = []
    for name in CROSSING_MODELS:
        entry = model_entry(name)
        settings = entry.settings()
        seconds = best_time_s(lambda: entry.run(params, crossing, settings), 1)
        note = f"{crossing.duration_s:.1f} s simulated; target <= 3 s"
        if entry.simulate is not None:
            drop_s = best_time_s(lambda: entry.run(params, Drop(0.25), settings), 1)
            note += f"; its 2 s drop {drop_s:.2f} s"
        rows.append((f"{name} crossing of the span at 10 km/h", seconds, note))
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


def deck_rows(repeats: int, engines: bool) -> list[tuple[str, float, str]]:
    """The 3D deck (Section 5, case 3, h = 0.2 m): modal_deck per 2 s drop (the model built once per case: its
    phases' eigendecompositions are kept, as in a limit search), its first drop; the engine deck's 2 s drop
    (--deck-engines: about 8 s) and its coarse (CI) version."""
    from analytic.deck import DeckModel
    from compare.registry import model_runner
    from models.files import SHIPPED_DIR
    from models.slab_file import load_slab_bridge

    bridge = load_slab_bridge(SHIPPED_DIR / "tan2017_section5_slabs.toml")
    girder = load_parameters(SHIPPED_DIR / bridge.parameter_file)
    params = girder.with_deck(bridge.deck(girder, bridge.cases[2]), "the benchmark")
    model = DeckModel(params)
    first_s = best_time_s(lambda: DeckModel(params).run(0.2), max(1, repeats // 10))
    model.run(0.2)
    run_s = best_time_s(lambda: model.run(0.25), repeats)
    rows = [(f"modal_deck, 2 s drop, {model.modes.count} modes (built: kept phases)", run_s, "target <= 50 ms"),
            ("modal_deck, model build + first drop", first_s, "")]
    coarse = model_runner("exudyn_deck", element_count=20, duration_s=0.45)
    rows.append(("exudyn_deck, coarse (tests): 20 elements, 0.45 s", best_time_s(lambda: coarse(params, 0.2), 1),
                 ""))
    mujoco = model_runner("mujoco_deck")
    rows.append(("mujoco_deck, default: 20 links per slab at 0.2 ms, 2 s drop", best_time_s(lambda: mujoco(params, 0.2), 1),
                 "target <= 10 s"))
    if engines:
        full = model_runner("exudyn_deck")
        rows.append(("exudyn_deck, default: 40 elements per slab, 2 s drop", best_time_s(lambda: full(params, 0.2), 1),
                     "target <= 10 s"))
    return rows


@interruptible
def main(argv=None) -> None:
    parser = argument_parser("compare.benchmark", description=__doc__.splitlines()[0])
    add_version_argument(parser)
    parser.add_argument("--repeats", type=_positive_count, default=50, help="repeats per figure (best of), >= 1")
    parser.add_argument("--skip-default-run", action="store_true", help="leave out the whole-run row (about 20 s)")
    parser.add_argument("--deck-engines", action="store_true", help="add exudyn_deck's default 2 s drop (about 8 s)")
    args = parser.parse_args(argv)
    params = load_parameters(builtin_parameter_file("tan2017_section41"))
    from models.runtime import thread_setting

    print(f"thread pools: {thread_setting()}")
    print(f"{'what':<62} {'time':>10}  note")
    rows = (analytic_rows(params, args.repeats) + engine_rows(params, max(1, args.repeats // 25)) + limit_rows()
            + crossing_rows(params) + deck_rows(max(1, args.repeats // 5), args.deck_engines))
    if not args.skip_default_run:
        rows += default_run_rows()
    for what, seconds, note in rows:
        shown = f"{seconds:>7.2f} s " if seconds >= 1.0 else f"{seconds * 1e3:>7.3f} ms"
        print(f"{what:<62} {shown}  {note}")


if __name__ == "__main__":
    main()
