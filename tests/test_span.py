"""The whole span: stations, span outputs of every model, the design envelope, Eq. 18 at every section,
the animation."""

from types import SimpleNamespace

import numpy as np
import pytest

from analytic.beam import static_state
from conftest import replaced
from compare.report.animation import write_animation
from compare.registry import ENGINE_NAMES, model_entry
from compare.validation.span_results import critical_limit, critical_section
from models.errors import ParameterError
from models.height_bound import HeightBound
from models.loading import load_parameters
from models.scenario import Drop
from models.span import SpanHistories, design_moments_Nm, span_stations_m

TEST_BOUND = HeightBound(1.0, "a test bound")
AT_REST = 2e-3  # the engines' static state against the closed form (their contact calibration and meshes)


def closed_form_span(params):
    front, rear = params.static_axle_loads_N()
    phi = params.bridge.distribution_coefficient
    loads = [(params.front_axle_x_m, phi * front), (params.rear_axle_x_m, phi * rear)]
    stations = span_stations_m(params)
    values = np.array([static_state(x, loads, params.bridge.span_m, params.bridge.bending_stiffness_Nm2)
                       for x in stations])
    return stations, values[:, 0], values[:, 1]


def test_stations_are_every_twentieth_and_both_axles(section41):
    stations = span_stations_m(section41)
    assert stations[0] == 0.0 and stations[-1] == section41.bridge.span_m
    assert {section41.rear_axle_x_m, section41.front_axle_x_m} <= set(stations.round(9))
    assert len(stations) == 21 + 1  # c = l / 2 is a twentieth already; c + a is not


@pytest.mark.parametrize("name", [*ENGINE_NAMES, "analytic[mechanics]", "analytic[paper]"])
def test_the_vehicle_at_rest_gives_the_closed_form_along_the_span(section41, name):
    """h = 0: deflection and moment at every station equal the two-point-load closed form, and the moment
    envelope over the run is that static moment (nothing moves)."""
    entry = model_entry(name)
    changes = {"span_outputs": True} | ({"duration_s": 0.2} if name in ENGINE_NAMES else {})
    response = entry.run(section41, Drop(0.0), entry.settings(**changes))
    stations, deflection, moment = closed_form_span(section41)
    assert response.span.stations_m == pytest.approx(stations)
    scale_w, scale_m = deflection.max(), moment.max()
    assert np.abs(response.span.deflection_m[0] - deflection).max() < AT_REST * scale_w
    tolerance = 0.03 if name == "analytic[paper]" else AT_REST  # a 10-mode sum of point-load moments: 1/n
    assert np.abs(response.span.moment_Nm[0] - moment).max() < tolerance * scale_m
    envelope = np.array(response.span.envelope()["max_moment_Nm"])
    assert np.abs(envelope - response.span.moment_Nm[0]).max() < 1e-3 * scale_m


def fake_response(stations, moments):
    return SimpleNamespace(span=SpanHistories(np.asarray(stations, float), np.zeros((1, len(stations))),
                                              np.asarray(moments, float)[None, :]))


def with_bridge(params, **values):
    return replaced(params, "bridge", **values)


def test_the_critical_section_is_where_the_ratio_is_largest_not_mid_span(section41):
    """A table of 500 kN m with a dip to 150 kN m at x = 17 m: with the vehicle at rest (closed form) the largest
    M / M_d is there, 223.5 / 150 = 1.49, against 481.2 / 500 = 0.96 at mid-span (hand-computed moments)."""
    params = with_bridge(section41, design_moment_envelope_x_m=(0.0, 16.0, 17.0, 18.0, 20.0),
                         design_moment_envelope_Nm=(500e3, 500e3, 150e3, 500e3, 500e3))
    stations, _, moment = closed_form_span(params)
    found = critical_section(fake_response(stations, moment), params, None)
    assert found["x_m"] == 17.0
    front, rear = params.static_axle_loads_N()
    at_17 = rear * 10.0 * 3.0 / 20.0 + front * 14.27 * 3.0 / 20.0  # both loads left of x: M = sum P a (l - x) / l
    assert found["ratio"] == pytest.approx(at_17 / 150e3)
    assert found["midspan_ratio"] == pytest.approx(moment[stations == 10.0][0] / 500e3)


def test_eq18_at_every_section_finds_the_hand_computed_height(section41):
    """A model whose moments grow as M(x; h) = M_rest(x) (1 + h / 0.1 m): with a constant envelope of 1.5 x the
    largest static moment, h_lim = 0.1 (1.5 - 1) = 0.05 m, at the section of the largest static moment."""
    stations, _, moment = closed_form_span(section41)
    params = with_bridge(section41, design_moment_envelope="constant")
    design = 1.5 * moment.max()
    found = critical_limit(lambda h: fake_response(stations, moment * (1 + h / 0.1)), params, design, TEST_BOUND)
    assert found["status"] == "reached"
    assert found["height_m"] == pytest.approx(0.05, abs=1e-3)
    assert found["critical_x_m"] == stations[np.argmax(moment)]
    assert critical_limit(lambda h: None, with_bridge(section41), design, TEST_BOUND) is None  # mid-span only


def test_the_parabolic_envelope_is_not_judged_at_the_supports(section41):
    params = with_bridge(section41, design_moment_envelope="parabolic")
    values = design_moments_Nm(params, [0.0, 5.0, 10.0, 20.0], 1e6)
    assert np.isnan(values[0]) and np.isnan(values[-1])
    assert values[1:3] == pytest.approx([0.75e6, 1e6])


@pytest.mark.parametrize("override, message", [
    (["bridge.design_moment_envelope=wavy"], "expected one of midspan, constant, parabolic, table"),
    (["bridge.design_moment_envelope_x_m=0,10", "bridge.design_moment_envelope_Nm=1e6"], "same length"),
    (["bridge.design_moment_envelope_x_m=10,5", "bridge.design_moment_envelope_Nm=1e6,1e6"], "increasing"),
    (["bridge.design_moment_envelope=table"], "needs design_moment_envelope_x_m"),
])
def test_a_bad_design_envelope_is_named(override, message):
    with pytest.raises(ParameterError, match=message):
        load_parameters("models/data/papers/tan2017_section41.toml", override)


def test_the_animation_has_a_frame_per_10_ms(tmp_path, section41):
    entry = model_entry("mujoco")
    response = entry.run(section41, Drop(0.2), entry.settings(quick=True, span_outputs=True, duration_s=0.2))
    path = tmp_path / "drop.gif"
    frames = write_animation(path, response, section41)
    from PIL import Image

    assert frames == 21 and Image.open(path).n_frames == 21  # 0, 0.01, ..., 0.2 s
    analytic = model_entry("analytic[mechanics]")
    with pytest.raises(ValueError, match="needs the vehicle's motion"):
        write_animation(path, analytic.run(section41, Drop(0.2), analytic.settings(span_outputs=True)), section41)
