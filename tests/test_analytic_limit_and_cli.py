"""Eq. 18 on the method's own curves, Eq. 19, settings errors, and the analytic command line."""

import json
import math

import numpy as np
import pytest

from analytic import AnalyticModel, MethodSettings, practical_limit_height_m, reading
from analytic.limit import limit_height
from models.height_bound import SMALL_PITCH_RAD, HeightBound


def test_limit_height_matches_square_root_law(section41):
    """Peak moment = M_static + sqrt(h) D, so h_lim = ((M_d - M_static) / D)^2; found to 1 mm."""
    model = AnalyticModel(section41)
    static = model.static_midspan()[1]
    dynamic_per_root_metre = model.peak_midspan_moment_Nm(1.0) - static
    design = 1.3e6
    found = model.limit_height(design)
    closed = ((design - static) / dynamic_per_root_metre) ** 2
    assert closed - 1e-3 <= found.height_m <= closed  # the largest height known below M_s, within 1 mm
    assert found.peak_moment_Nm < design and found.peak_moment_Nm == pytest.approx(design, rel=5e-3)
    assert found.crossings_m == (found.height_m,) and not found.non_monotonic


def test_limit_height_of_the_moment_at_quarter_metre_is_quarter_metre(section41):
    model = AnalyticModel(section41)
    assert model.limit_height(model.peak_midspan_moment_Nm(0.25)).height_m == pytest.approx(0.25, abs=1e-3)


def test_unreachable_design_moments_are_results_not_errors(section41):
    """Exceeded at rest and not reached up to the search bound are statuses with their numbers."""
    model = AnalyticModel(section41)
    static = model.static_midspan()[1]
    at_rest = model.limit_height(0.9 * static)
    assert at_rest.status == "exceeded at rest" and at_rest.height_m is None
    assert at_rest.peak_moment_Nm == pytest.approx(static, rel=1e-12)
    never = limit_height(lambda h: 1.0, 2.0, HeightBound(0.3, "a test bound"))
    assert never.status == "not reached" and never.searched_up_to_m == pytest.approx(0.3)
    assert never.text() == "not reached up to h = 0.3 m" and never.bound_reason == "a test bound"
    bounded = model.limit_height(1e9)  # far above any moment: searched up to the models' range, a sin(0.245 rad)
    assert bounded.status == "not reached"
    assert bounded.searched_up_to_m == pytest.approx(4.27 * math.sin(SMALL_PITCH_RAD), rel=1e-12)
    with pytest.raises(ValueError, match="design_moment_Nm"):
        model.limit_height(-1.0)


def test_eq19_practical_height():
    """h_p = 5.8 / phi cm: phi = 0.215 gives 26.98 cm."""
    assert practical_limit_height_m(0.215, 0.058) == pytest.approx(0.058 / 0.215, rel=1e-12)
    with pytest.raises(ValueError, match=r"\(0, 1\]"):
        practical_limit_height_m(0.0, 0.058)


@pytest.mark.parametrize("settings, message", [
    (dict(mode_count=0), "mode_count"),
    (dict(duration_s=-1.0), "duration_s"),
    (dict(output_step_s=3.0), "exceeds duration_s"),
    (dict(solver="euler"), "solver"),
    (dict(solver="rk4", rk4_step_s=3e-4), "divisor of output_step_s"),
])
def test_bad_settings_are_refused(settings, message):
    with pytest.raises(ValueError, match=message):
        MethodSettings(**settings)


def test_bad_height_and_reading_are_refused(section41):
    with pytest.raises(ValueError, match=r"bump height h = -0\.1 m"):
        AnalyticModel(section41).run(-0.1)
    with pytest.raises(ValueError, match="unknown choice"):
        reading("paper,eq99=x")
    with pytest.raises(ValueError, match="expected one of"):
        reading("paper,eq16_impact=bouncy")


def run_cli(*args):
    """python -m analytic's main in this process (the command's own process: tests/test_cli_inputs.py)."""
    from analytic.__main__ import main
    from conftest import run_in_process

    return run_in_process(main, *args)


def test_cli_json_summary():
    done = run_cli("--params", "tan2017_section41", "--height", "0.25", "--reading", "consistent",
                   "--set", "bridge.damping_ratio=0.02", "--json")
    assert done.returncode == 0, done.stderr
    summary = json.loads(done.stdout)
    assert summary["reading"] == "consistent"
    assert summary["peak_midspan_deflection_m"] > summary["static_midspan_deflection_m"] > 0
    assert summary["peak_midspan_moment_Nm"] > summary["static_midspan_moment_Nm"] > 0
    assert summary["contact"]["tensile_tire_force"] is False  # a low drop: both tires stay in compression
    assert summary["contact"]["rear"]["peak_force_N"] > summary["contact"]["rear"]["static_load_N"]
    assert math.isclose(summary["height_m"], 0.25)


def test_cli_bad_input_exits_with_message():
    done = run_cli("--height", "0.2", "--set", "bridge.distribution_coefficient=2")
    assert done.returncode == 2
    assert "bridge.distribution_coefficient = 2.0" in done.stderr and "(0, 1]" in done.stderr


def test_moment_at_any_section(section41):
    """Eq. 17 at x: mid-span equals run()'s history; at h = 0 the exact static moment."""
    model = AnalyticModel(section41)
    times, moment = model.moment_history(0.25, 10.0)
    assert moment == pytest.approx(model.run(0.25).midspan_moment_Nm, rel=1e-12)
    front, rear = section41.static_axle_loads_N()
    _, at_rest = model.moment_history(0.0, 5.0)
    assert at_rest == pytest.approx(np.full_like(times, (front * 5.73 + rear * 10.0) * 5.0 / 20.0), rel=1e-12)
    with pytest.raises(ValueError, match="on the span"):
        model.moment_history(0.25, 21.0)


def test_tensile_tire_force_is_flagged_with_its_times(section41):
    """The linear model keeps both tires attached; where a force would pull, it says when, per tire."""
    model = AnalyticModel(section41)
    assert not model.run(0.25).contact.tensile_force_detected
    response = model.run(3.0)
    assert response.contact.tensile_force_detected
    for tire, forces in (("front", response.front_tire_force_N), ("rear", response.rear_tire_force_N)):
        for start, end in getattr(response.contact, tire).tensile_intervals_s:
            inside = (response.time_s >= start) & (response.time_s <= end)
            assert np.all(forces[inside] < 0)
    assert np.any(response.rear_tire_force_N < 0) and response.contact.rear.tensile_intervals_s
    assert response.contact.wheels_leaving_deck == []  # attached tires never lift off


def test_height_at_or_above_axle_spacing_is_a_named_input_error(section41):
    """h >= a would stand the vehicle on its tail (sin(theta) = h / a): refused before any computation."""
    with pytest.raises(ValueError, match=r"bump height h = 4\.27 m.*vehicle\.axle_spacing_m = 4\.27 m"):
        AnalyticModel(section41).run(4.27)
    done = run_cli("--height", "5", "--json")
    assert done.returncode == 2 and "vehicle.axle_spacing_m" in done.stderr and done.stdout == ""
