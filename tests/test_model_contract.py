"""One contract for every model in the registry: run(params, Drop(h), settings) -> Response.

Closed forms at h = 0 (the vehicle at rest on the deck: lever-rule axle loads and the
Euler-Bernoulli two-point-load state), result fields and their sign conventions, a drop
that adds to the static state, and bad input refused with the parameter named.
"""

import numpy as np
import pytest

from analytic.beam import static_state
from compare.registry import ENGINE_NAMES, model_entry
from models.response import HISTORIES
from models.scenario import Drop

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
