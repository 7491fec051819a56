"""One contract for every model in the registry: run(params, Drop(h), settings) -> Response.

Closed forms at h = 0 (the vehicle at rest on the deck: lever-rule axle loads and the
Euler-Bernoulli two-point-load state), result fields and their sign conventions, a drop
that adds to the static state, and bad input refused with the parameter named.
"""

import dataclasses
import re

import numpy as np
import pytest

from analytic.beam import static_state
from compare.registry import CROSSING_MODELS, ENGINE_NAMES, model_entry
from models.response import HISTORIES
from models.scenario import Drop

pytestmark = pytest.mark.xdist_group(__name__)  # its module fixture made once: one test worker runs it

MODELS = (*ENGINE_NAMES, "analytic[paper]", "analytic[consistent]", "analytic[mechanics]")
SHORT = {"exudyn": {"duration_s": 0.3}, "mujoco": {"duration_s": 0.3}}
AXLE_LOADS = 1e-3       # the lever rule is exact: 1e-3 covers the engines' contact calibration
STATIC_DEFLECTION = 5e-3  # 20 ANCF elements / 20 links / 10 modes: the static deflection within 0.5 %
AT_REST_MOTION = 1e-3   # h = 0: the deflection varies by less than 0.1 % of the static deflection
MODAL_MOMENT = 0.03     # a 10-mode sum of a point-load moment converges as 1/n: within 3 %
EXACT_MOMENT = 5e-3


def _run(name, params, height_m, **changes):
    entry = model_entry(name)
    settings = entry.settings(quick=True, **(SHORT.get(name, {}) | changes))
    return entry.run(params, Drop(height_m), settings)


@pytest.fixture(scope="module", params=MODELS)
def at_rest(request, section41):
    return request.param, _run(request.param, section41, 0.0)


def test_fields_units_and_sign_conventions(at_rest):
    name, response = at_rest
    assert response.model.startswith(name.split("[")[0])
    assert response.time_s[0] == 0.0 and np.all(np.diff(response.time_s) > 0)
    for history in HISTORIES:
        assert getattr(response, history).shape == response.time_s.shape
    assert response.peak_midspan_deflection_m >= response.midspan_deflection_m.max()
    assert response.peak_midspan_moment_Nm >= response.midspan_moment_Nm.max()
    assert response.midspan_deflection_m[0] > 0 and response.midspan_moment_Nm[0] > 0  # downward, sagging
    assert response.settings, "the settings a result was made with travel with it"


def closed_form_static(params) -> tuple[float, float]:
    """(deflection [m], moment [N m]) at mid-span under the lever-rule axle loads (Euler-Bernoulli)."""
    front, rear = params.static_axle_loads_N()
    b, v, c = params.bridge, params.vehicle, params.test.rear_axle_position_m
    loads = [(c + v.axle_spacing_m, b.distribution_coefficient * front), (c, b.distribution_coefficient * rear)]
    return static_state(b.span_m / 2, loads, b.span_m, b.bending_stiffness_Nm2)


def test_vehicle_at_rest_is_the_closed_form_static_state(at_rest, section41):
    name, response = at_rest
    front, rear = section41.static_axle_loads_N()
    assert response.front_tire_force_N[0] == pytest.approx(front, rel=AXLE_LOADS)
    assert response.rear_tire_force_N[0] == pytest.approx(rear, rel=AXLE_LOADS)
    deflection, moment = closed_form_static(section41)
    assert response.midspan_deflection_m[0] == pytest.approx(deflection, rel=STATIC_DEFLECTION)
    tolerance = MODAL_MOMENT if name in ("analytic[paper]", "analytic[consistent]") else EXACT_MOMENT
    assert response.midspan_moment_Nm[0] == pytest.approx(moment, rel=tolerance)
    assert np.ptp(response.midspan_deflection_m) < AT_REST_MOTION * deflection
    for tire in response.contact.tires:
        assert tire.liftoffs_s == ()


@pytest.mark.parametrize("name", MODELS)
def test_a_drop_adds_to_the_static_state_and_a_bad_height_is_named(name, section41):
    """h = 0.1 m: the landing adds a dynamic part far above the at-rest noise (0.1 %) in every model: more
    than 20 % of the static deflection (the smallest, the paper's plastic impact, adds about 60 %);
    h < 0 is refused before any computation."""
    dropped = _run(name, section41, 0.1, **({"duration_s": 0.6} if name in SHORT else {}))
    assert dropped.peak_midspan_deflection_m > 1.2 * closed_form_static(section41)[0]
    with pytest.raises(ValueError, match=r"h = -0\.1|height"):
        _run(name, section41, -0.1)


@pytest.fixture(scope="module")
def crossings(section41):
    """Every crossing model of the registry over a 5 cm block at 36 km/h (quick settings), the study's crossing
    but 0.2 s of its ring-down (the fields, not the free vibration, are on trial): {name: Response}."""
    from compare.crossing.study import RING_DOWN_S, crossing_case

    params = section41.with_values({"test.obstacle_up_ramp_m": 0.6, "test.obstacle_top_m": 0.3,
                                    "test.obstacle_down_ramp_m": 0.0})
    crossing = crossing_case(params, 0.05, 10.0)
    crossing = dataclasses.replace(crossing, duration_s=crossing.duration_s - RING_DOWN_S + 0.2)
    return {name: model_entry(name).run(params, crossing, model_entry(name).settings(quick=True))
            for name in CROSSING_MODELS}


@pytest.mark.parametrize("name", CROSSING_MODELS)
def test_a_crossing_gives_every_model_the_same_fields_units_and_flags(name, crossings):
    """The crossing's Response has the drop's fields, time base and signs in every model, and the same contact
    record (the flags of every study are made from it)."""
    response = crossings[name]
    assert response.settings["scenario"] == "crossing"
    assert response.time_s[0] == 0.0 and np.all(np.diff(response.time_s) > 0)
    for history in HISTORIES:
        assert getattr(response, history).shape == response.time_s.shape
    assert response.peak_midspan_deflection_m > 0 and response.peak_midspan_moment_Nm > 0  # downward, sagging
    assert set(response.contact.summary()) == set(crossings["exudyn"].contact.summary())
    assert [tire.tire for tire in response.contact.tires] == ["front", "rear"]


@pytest.mark.parametrize("name", MODELS)
@pytest.mark.parametrize("field, value, message", [
    ("duration_s", 0.0, "duration_s = 0.0: expected a finite number > 0"),
    ("acceleration_stations_m", (float("nan"),), "acceleration_stations_m = (nan,): expected a sequence"),
    ("span_outputs", 1, "span_outputs = 1: expected True or False"),
])
def test_the_shared_settings_are_checked_once_with_one_message(name, field, value, message):
    """duration, acceleration stations and span outputs: declared and checked in models/settings.py for every
    drop model, the same message from each."""
    with pytest.raises(ValueError, match=re.escape(message)):
        model_entry(name).settings(**{field: value})
