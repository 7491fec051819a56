"""Crossings against published and independent references: VBI-2D's sprung-mass verification case, a long
low block over many links, a smooth slope change rolled over without a zero tire-force sample, and the
engines' finite pitch against the modal model's linear one."""


import numpy as np
import pytest

from compare.registry import CROSSING_MODELS, model_entry
from models.scenario import Crossing, Obstacle, SprungMass

pytestmark = pytest.mark.xdist_group(__name__)  # its module fixture made once: one test worker runs it

# VBI-2D's verification case (its published sprung-mass examples, a 1 ms Newmark step): a 25 m undamped girder,
# E = 3.5e10 Pa, I = 1.3901 m^4, 18358 kg/m; 5750 kg on 1595 kN/m at 25 m/s.
VBI_PEAK_SMOOTH_M = 4.1855e-4
VBI_PEAK_RAMP_M = 4.6721e-4    # the 1 cm ramp from l/3 to l/2, then level at 1 cm to the end of the span
VBI_TOLERANCE = 3e-3
VBI_SPEED_M_S = 25.0


def _run(name, params, scenario):
    entry = model_entry(name)
    return entry.run(params, scenario, entry.settings())


@pytest.fixture(scope="module")
def vbi_girder(section41):
    from conftest import vbi2d_girder

    return vbi2d_girder(section41)


def vbi_crossing(params, ramp: bool) -> Crossing:
    """The mass enters the span at t = 0 and leaves it at 1 s; the ramp's top runs on past the far support."""
    span = params.bridge.span_m
    obstacle = Obstacle(0.01, span / 3, span / 6, span / 2 + 5.0) if ramp else None
    return Crossing(VBI_SPEED_M_S, 0.0, span / VBI_SPEED_M_S, obstacle, SprungMass(5750.0, 1.595e6))


@pytest.mark.parametrize("ramp, published", [(False, VBI_PEAK_SMOOTH_M), (True, VBI_PEAK_RAMP_M)])
@pytest.mark.parametrize("name", CROSSING_MODELS)
def test_vbi2d_sprung_mass_case(vbi_girder, name, ramp, published):
    response = _run(name, vbi_girder, vbi_crossing(vbi_girder, ramp))
    assert response.peak_midspan_deflection_m == pytest.approx(published, rel=VBI_TOLERANCE)


# A long low block: 2 cm high, ramps and top 2.5 m each (over four links of the 34-link chain each), at 10 km/h
LONG_BLOCK = Obstacle(0.02, 4.0, 2.5, 2.5, 2.5)
LONG_BLOCK_SPEED_M_S = 10 / 3.6
AGREE_DEFLECTION, AGREE_MOMENT = 5e-3, 1e-2
TIRE_FORCE_OF_STATIC = 1e-2  # MuJoCo's tire forces against the modal model's, as a share of the static wheel load


@pytest.fixture(scope="module")
def long_block(section41):
    start = LONG_BLOCK.start_x_m - section41.vehicle.axle_spacing_m - 1.0
    crossing = Crossing(LONG_BLOCK_SPEED_M_S, start, (LONG_BLOCK.end_x_m + 1.0 - start) / LONG_BLOCK_SPEED_M_S,
                        LONG_BLOCK)
    return crossing, {name: _run(name, section41, crossing) for name in CROSSING_MODELS}


def test_a_long_low_block_over_many_links_is_the_same_road_in_every_model(section41, long_block):
    crossing, responses = long_block
    modal = responses["modal"]
    for name in ("exudyn", "mujoco"):
        response = responses[name]
        assert response.peak_midspan_deflection_m == pytest.approx(modal.peak_midspan_deflection_m, rel=AGREE_DEFLECTION)
        assert response.peak_midspan_moment_Nm == pytest.approx(modal.peak_midspan_moment_Nm, rel=AGREE_MOMENT)
    mujoco = responses["mujoco"]
    for tire, load, offset in zip(("front", "rear"), section41.static_axle_loads_N(),
                                  (section41.vehicle.axle_spacing_m, 0.0)):
        x = crossing.rear_axle_x_m(modal.time_s) + offset
        on_block = (x >= LONG_BLOCK.start_x_m) & (x <= LONG_BLOCK.end_x_m)
        ours = np.interp(modal.time_s, mujoco.time_s, getattr(mujoco, f"{tire}_tire_force_N"))
        theirs = getattr(modal, f"{tire}_tire_force_N")
        assert np.max(np.abs(ours - theirs)[on_block]) < TIRE_FORCE_OF_STATIC * load, tire


def test_no_tire_force_sample_is_zero_over_smooth_slope_changes(long_block):
    """Four slope changes and a dozen link joints under each wheel, no lift-off in the modal model: no model may
    show a sample with zero tire force (the earlier MuJoCo road, boxes fixed to links, lost contact at joints)."""
    _, responses = long_block
    assert not responses["modal"].contact.rear.liftoffs_s and not responses["modal"].contact.front.liftoffs_s
    for name, response in responses.items():
        for tire in ("front", "rear"):
            assert np.min(getattr(response, f"{tire}_tire_force_N")) > 0.0, (name, tire)


def test_the_linear_pitch_of_the_modal_model_is_sized(section41, height_m=0.1):
    """The modal crossing model's body pitch is linear (sin theta = theta), the engines' finite: the effect goes
    as theta^2 / 2 (5e-4 at the pitch h / a = 0.023 rad of h = 0.1 m). On the report's block (0.6 m ramp,
    0.3 m top, vertical edge) at 10 km/h the engines' peak deflections agree with the modal model's within
    0.2 % for h <= 0.1 m; the larger differences at h = 0.2 m (0.45-0.8 % at 10-20 km/h) come with six lift-offs
    per wheel, not with a theta^2 effect (0.11 % there). (conftest.report_block_crossing: until 1 s after the
    rear's edge.)"""
    from conftest import report_block_crossing

    params, crossing = report_block_crossing(section41, height_m, 10.0)
    modal = _run("modal", params, crossing).peak_midspan_deflection_m
    for name in ("exudyn", "mujoco"):
        assert _run(name, params, crossing).peak_midspan_deflection_m == pytest.approx(modal, rel=2e-3)


def test_the_scalar_profile_is_the_vectorized_one():
    """Obstacle.height_slope and Crossing.road_at (the engines' tire laws, every step) against height_at /
    slope_at and profile_at (the modal models'), on a block and on a smooth deck."""
    for obstacle in (LONG_BLOCK, Obstacle(0.2, 9.1, 0.6, 0.3)):
        xs = np.linspace(obstacle.start_x_m - 1.0, obstacle.end_x_m + 1.0, 997)
        scalar = np.array([obstacle.height_slope(float(x)) for x in xs])
        assert np.allclose(scalar[:, 0], obstacle.height_at(xs), rtol=0.0, atol=1e-15)  # round-off of the two forms
        assert np.array_equal(scalar[:, 1], obstacle.slope_at(xs))
    for obstacle in (LONG_BLOCK, None):
        crossing = Crossing(4.0, -2.0, 5.0, obstacle=obstacle)
        times = np.linspace(0.0, 5.0, 401)
        road = np.array([crossing.road_at(float(t), 3.2) for t in times])
        x = crossing.rear_axle_x_m(times) + 3.2
        assert np.allclose(road[:, 0], x, rtol=0.0, atol=1e-14)
        assert np.allclose(road[:, 1], crossing.profile_at(x), rtol=0.0, atol=1e-15)
        assert np.array_equal(road[:, 2], crossing.profile_slope_at(x))
