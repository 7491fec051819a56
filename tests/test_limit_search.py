"""The limit height is the first crossing of M_s: synthetic curves with known crossings, the guided engine
search, a case whose M(h) crosses M_s three times below 0.3 m, and a design moment never reached."""

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from analytic import AnalyticModel
from analytic.limit import HEIGHT_TOLERANCE_M, Guide, limit_height
from models import load_parameters
from models.errors import ParameterError
from models.height_bound import HeightBound, height_bound
from models.scenario import Drop

pytestmark = pytest.mark.xdist_group(__name__)  # its module fixture made once: one test worker runs it

CASES = Path(__file__).parent.parent / "models" / "data" / "cases"
BOUND = HeightBound(1.0, "a test bound")
DESIGN = 1.0


def gaussian(h, centre, width):
    return math.exp(-((h - centre) / width) ** 2)


def crossing_of_gaussian(base, amplitude, centre, width, level=DESIGN):
    """The two h where base + amplitude exp(-((h - c) / w)^2) = level."""
    half = width * math.sqrt(math.log(amplitude / (level - base)))
    return centre - half, centre + half


def assert_crossings(found, expected):
    """Each crossing within the tolerance, on the safe side: an up-crossing at or below the true one (the last
    height known below M_s), a down-crossing at or above it (the first height known below again)."""
    assert len(found.crossings_m) == len(expected)
    for index, (got, true) in enumerate(zip(found.crossings_m, expected)):
        upward = index % 2 == 0 if found.status != "exceeded at rest" else index % 2 == 1
        assert abs(got - true) <= HEIGHT_TOLERANCE_M
        assert (got <= true + 1e-12) if upward else (got >= true - 1e-12)


def test_a_rise_above_ms_and_back_below():
    """0.6 + 0.5 exp(-((h - 0.15) / 0.04)^2): above M_s = 1 on one interval only, then never again."""
    curve = lambda h: 0.6 + 0.5 * gaussian(h, 0.15, 0.04)
    found = limit_height(curve, DESIGN, BOUND)
    up, down = crossing_of_gaussian(0.6, 0.5, 0.15, 0.04)
    assert found.status == "reached" and found.non_monotonic
    assert_crossings(found, [up, down])
    assert found.exceeded_m == ((found.crossings_m[0], found.crossings_m[1]),)
    start, end = found.crossings_m
    assert found.intervals_text() == f"M_s is exceeded for {100 * start:.1f}-{100 * end:.1f} cm"


def test_two_narrow_peaks_and_a_later_rise():
    """Two peaks above M_s at 12 and 30 cm, each 1.9 cm wide (narrower than the 2 cm base grid), then a ramp
    through M_s at 60 cm: five crossings."""
    def curve(h):
        return 0.5 + 0.55 * gaussian(h, 0.12, 0.03) + 0.55 * gaussian(h, 0.30, 0.03) + max(0.0, h - 0.4) * 2.5

    found = limit_height(curve, DESIGN, BOUND)
    first = crossing_of_gaussian(0.5, 0.55, 0.12, 0.03)
    second = crossing_of_gaussian(0.5, 0.55, 0.30, 0.03)
    assert_crossings(found, [*first, *second, 0.6])
    assert found.exceeded_m[-1][1] is None and found.height_m == found.crossings_m[0]
    up, down = found.crossings_m[:2]
    assert found.intervals_text().startswith(f"M_s is exceeded for {100 * up:.1f}-{100 * down:.1f} cm, for ")
    assert found.intervals_text().endswith("and above 60.0 cm (to the bound 100.0 cm)")


def test_a_plateau_exactly_at_ms_counts_as_reached():
    """M = M_s on [0.2, 0.3] and below elsewhere: the first height that reaches M_s is 0.2 m."""
    curve = lambda h: DESIGN - max(0.0, 0.2 - h) - max(0.0, h - 0.3)
    found = limit_height(curve, DESIGN, BOUND)
    assert found.status == "reached"
    assert_crossings(found, [0.2, 0.3])
    assert found.largest_ratio_below < 1.0


def test_ms_exceeded_at_rest_and_a_dip_below():
    """M(0) >= M_s: exceeded at rest, and the dip below M_s between 0.3 and 0.5 m is still reported."""
    curve = lambda h: 1.2 - 0.4 * gaussian(h, 0.4, 0.1)
    found = limit_height(curve, DESIGN, BOUND)
    down, up = _dip_crossings(1.2, 0.4, 0.4, 0.1)
    assert found.status == "exceeded at rest" and found.height_m is None
    assert_crossings(found, [down, up])
    assert found.exceeded_m[0][0] == 0.0 and found.exceeded_m[-1][1] is None


def _dip_crossings(base, depth, centre, width, level=DESIGN):
    half = width * math.sqrt(math.log(depth / (base - level)))
    return centre - half, centre + half


def test_never_reached_is_a_result_at_the_bound():
    found = limit_height(lambda h: 0.5 + 0.3 * h, DESIGN, BOUND)
    assert found.status == "not reached" and found.crossings_m == () and found.exceeded_m == ()
    assert found.largest_ratio_below == pytest.approx(0.8)
    assert found.intervals_text() == "M_s is not exceeded up to h = 1 m"


def test_a_non_finite_moment_is_an_error_naming_the_height():
    with pytest.raises(ValueError, match=r"the peak moment at h = 0\.4\d* m is nan"):
        limit_height(lambda h: float("nan") if h >= 0.4 else 0.5, DESIGN, BOUND)


def test_guided_search_finds_a_crossing_where_the_guide_only_nears_ms():
    """The guide peaks at 0.985 M_s at 0.12 m and crosses at 0.3 m; the slow model is 2 % higher near 0.12 m
    and so crosses there first: its limit is that first crossing, not the guide's."""
    guide_curve = lambda h: 0.5 + 0.485 * gaussian(h, 0.12, 0.03) + max(0.0, h - 0.2) * 5.0
    slow = lambda h: guide_curve(h) * (1.0 + 0.02 * gaussian(h, 0.12, 0.1))
    guide = Guide("fast", guide_curve, limit_height(guide_curve, DESIGN, BOUND))
    assert guide.scan.height_m == pytest.approx(0.3, abs=HEIGHT_TOLERANCE_M)
    found = limit_height(slow, DESIGN, BOUND, guide)
    dense = np.arange(0.0, 0.3, 1e-4)
    first = dense[np.argmax([slow(h) >= DESIGN for h in dense])]
    assert abs(found.height_m - first) <= HEIGHT_TOLERANCE_M and found.height_m <= first
    assert found.non_monotonic and found.guided_by == "fast"
    assert found.evaluations < 40  # an engine's budget: a few tens of runs, not a scan


def test_the_bound_is_the_models_range_and_refuses_more(section41):
    bound = height_bound(section41)
    assert bound.height_m == pytest.approx(4.27 * math.sin(0.2452), rel=1e-3) and "pitch" in bound.reason
    assert height_bound(section41, 0.5).height_m == 0.5
    for bad in (0.0, -0.1, 2.0, float("nan")):
        with pytest.raises(ParameterError, match=r"--max-height .*expected a height in \(0, 1.0"):
            height_bound(section41, bad)


NON_MONOTONIC = CASES / "nonmonotonic_deck.toml"
SCAN_STEP_M = 0.005  # the brute-force scans: every 5 mm (the engines: up to their limit)


@pytest.fixture(scope="module")
def deck():
    return load_parameters(NON_MONOTONIC)


def brute_force_first_crossing(moment, design, step_m, top_m):
    """The first grid height whose moment reaches the design moment (None if none up to top_m)."""
    for h in np.arange(0.0, top_m + 1e-12, step_m):
        if moment(h) >= design:
            return float(h)
    return None


@pytest.mark.parametrize("reading", ["paper", "mechanics"])
def test_method_limits_on_the_non_monotonic_case_are_first_crossings(deck, reading):
    model = AnalyticModel(deck, reading)
    design = deck.bridge.design_moment_Nm
    found = model.limit_height(design)
    dense = brute_force_first_crossing(model.peak_midspan_moment_Nm, design, SCAN_STEP_M, 0.6)
    assert found.height_m < dense <= found.height_m + SCAN_STEP_M + HEIGHT_TOLERANCE_M
    if reading == "mechanics":
        assert len([c for c in found.crossings_m if c < 0.3]) >= 3 and found.non_monotonic


@pytest.mark.parametrize("engine", ["exudyn", pytest.param("mujoco", marks=pytest.mark.long)])
def test_engine_limits_on_the_non_monotonic_case_are_first_crossings(deck, engine):
    """The guided search against a brute-force scan of the engine's own M(h): every 2 cm below its limit stays
    below M_s, and the limit + 1 mm reaches it. The search is one for every model (analytic/limit.py through the
    registry): the suite runs it on Exudyn (1.2-1.9 s), pytest -m long on MuJoCo too (2.8-4.7 s: 35 drops)."""
    from compare.registry import model_entry

    entry = model_entry(engine)
    coarse = {"mujoco": {"link_count": 12}}.get(engine, {})  # the search, not the chain, is under test
    settings = entry.settings(quick=True, duration_s=1.0, **coarse)  # short records: the scan below uses the same
    design = deck.bridge.design_moment_Nm
    found = entry.limit_height(deck, design, settings)
    run = lambda h: entry.run(deck, Drop(h), settings).peak_midspan_moment_Nm
    below = [run(h) for h in np.arange(0.0, found.height_m, 0.02)]
    assert max(below) < design and run(found.height_m) < design <= run(found.height_m + HEIGHT_TOLERANCE_M)
    assert found.non_monotonic and len(found.crossings_m) >= 3
    assert found.largest_ratio_below < 1.0 and found.evaluations_below >= 4


def test_report_page_one_names_the_intervals(deck):
    """The validation study on the non-monotonic case (the method only): page 1's lines (the JSON's verdict)
    name every interval and the flag."""
    from compare.validation.study import Progress, StudyInputs, run_study

    inputs = StudyInputs(deck, (0.1, 0.2), (), ("paper", "mechanics"), quick=True,
                         design_moment_Nm=deck.bridge.design_moment_Nm, design_moment_source="the case file")
    results, _, _ = run_study(inputs, Progress(open("/dev/null", "w")))
    lines = "\n".join(results["verdict"]["lines"])
    mechanics = results["limit"]["limits"]["analytic[mechanics]"]
    assert mechanics["non_monotonic"] and "NON-MONOTONIC MOMENT: " + mechanics["intervals_text"] in lines
    assert "non-monotonic moment" in [flag["kind"] for flag in results["flags"]]


SHORT = CASES / "short_light_girder.toml"


def test_a_design_moment_never_reached_runs_no_engine_beyond_the_bound():
    """A design moment far above the short light girder's moments: 'not reached up to ... (bound)', every engine
    run at or below the bound; the command line exits 0 with the same words."""
    import dataclasses

    from compare.registry import model_entry

    params = load_parameters(SHORT)
    bound = height_bound(params)
    entry = model_entry("mujoco")
    heights = []

    def recorded(params, height_m, settings):
        heights.append(height_m)
        return entry.simulate(params, height_m, settings)

    found = dataclasses.replace(entry, simulate=recorded).limit_height(params, 1e9, entry.settings(quick=True))
    assert found.status == "not reached" and found.searched_up_to_m == pytest.approx(bound.height_m)
    assert max(heights) <= bound.height_m and len(heights) == found.evaluations <= 6
    done = subprocess.run([sys.executable, "-m", "compare.limit", "--params", str(SHORT), "--design-moment", "1e9",
                           "--model", "analytic[mechanics]", "--json"], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    method = json.loads(done.stdout)["limits"]["analytic[mechanics]"]
    assert method["text"] == f"not reached up to h = {bound.height_m:.3g} m" and "pitch" in method["bound_reason"]


def test_a_tornado_end_on_another_branch_is_flagged():
    """The base crosses at 16 cm (interval 16-22 cm, again from 27 cm): a varied case crossing at 17 cm stays on
    the branch; one whose first interval vanished (first crossing 28 cm) or that gained an interval at 10 cm
    jumped."""
    from compare.test_plan.tornado import moved_branch

    def result(*intervals):
        return limit_height(lambda h: DESIGN + 0.5 if any(a <= h < b for a, b in intervals) else DESIGN - 0.5,
                            DESIGN, HeightBound(0.5, "test"))

    base = result((0.16, 0.22), (0.27, 1.0))
    assert not moved_branch(base, result((0.17, 0.22), (0.27, 1.0)))
    assert moved_branch(base, result((0.28, 1.0)))
    assert moved_branch(base, result((0.10, 0.12), (0.16, 0.22), (0.27, 1.0)))


def test_compare_limit_names_models_in_the_one_syntax(capsys):
    """--model takes the registry's names; a bare reading (the syntax before) still works for one release, with a
    deprecation note naming the new spelling; a crossing-only model and an unknown name are refused by name."""
    from compare.limit import main

    code = main(["--params", str(SHORT), "--design-moment", "1e9", "--model", "mechanics", "--json"])
    captured = capsys.readouterr()
    assert code == 0 and "write --model analytic[mechanics]" in captured.err
    assert list(json.loads(captured.out)["limits"]) == ["analytic[mechanics]"]
    for name, message in (("modal", "runs crossings only"), ("ansys", "expected a model name")):
        with pytest.raises(SystemExit) as stop:
            main(["--params", str(SHORT), "--design-moment", "1e9", "--model", name])
        assert stop.value.code == 2 and message in capsys.readouterr().err
