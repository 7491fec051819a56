"""The truth model: both tires compression-only in both engines, every contact event, engine guards.

The two engines share the tire law (a linear spring-damper that can only push) and
the beam damping law; each is tested on its own here: the front wheel's lift-off
against the two-sided law it replaces, and both damping laws in both engines.
"""

import math

import numpy as np
import pytest
from conftest import EVENT_TIME_S, assert_same_events, engine_drop, replaced

from models.contact import contact_events
from models.response import Response
from models.errors import EngineError
from multibody.common import engine_response
from multibody.exudyn import ExudynSettings
from multibody.exudyn import simulate_drop as exudyn_drop
from multibody.exudyn.model import MAX_STEP_S, STEPS_PER_CONTACT_PERIOD, contact_period_s
from multibody.mujoco import MujocoSettings
from multibody.mujoco import simulate_drop as mujoco_drop
from multibody.mujoco.bump import CONTACT_IMPEDANCE

pytestmark = pytest.mark.xdist_group(__name__)  # its module fixture made once: one test worker runs it

CROSS_ENGINE_PEAK = 5e-3     # 0.5 % on the peak mid-span deflection
CONVERGED = 2e-3             # 0.2 %: halved step and doubled elements / links
LIFTOFF_HEIGHT_M = 0.25      # the shipped case in which the front wheel leaves the deck
LOW_HEIGHT_M = 0.05          # a drop in which both tires stay in compression (front force >= 11 kN)
ROUND_OFF = 1e-9             # relative: the same law evaluated two ways (measured 1.4e-10; 9e-12 at the cable's full
                             # Gauss orders: test_no_liftoff_case_gives_the_two_sided_results)
CASES = [("mass_proportional", None), ("stiffness_proportional", None), ("mass_proportional", 0.0)]


def case_params(section41, zeta):
    return section41 if zeta is None else replaced(section41, "bridge", damping_ratio=zeta)


@pytest.fixture(scope="module")
def liftoff_drops(section41):
    """{(law, zeta): (Exudyn, MuJoCo)} at h = 0.25 m; zeta None: the parameter file's 0.2."""
    return {(law, zeta): tuple(engine_drop(engine, case_params(section41, zeta), LIFTOFF_HEIGHT_M, beam_damping=law)
                               for engine in ("exudyn", "mujoco"))
            for law, zeta in CASES}


@pytest.mark.parametrize("law, zeta", CASES)
def test_front_wheel_lifts_off_and_both_engines_agree(liftoff_drops, law, zeta):
    ancf, chain = liftoff_drops[law, zeta]
    for response in (ancf, chain):
        assert "front" in response.contact.wheels_leaving_deck
        assert np.all(response.front_tire_force_N >= 0) and np.all(response.rear_tire_force_N >= 0)
        assert response.contact.front.airborne_s > 0.1  # the nose stays up for more than 0.1 s
    for tire in ("front", "rear"):
        assert_same_events(ancf, chain, tire)
    assert ancf.contact.first_landing_s == pytest.approx(chain.contact.first_landing_s, abs=EVENT_TIME_S)
    assert chain.peak_midspan_deflection_m == pytest.approx(ancf.peak_midspan_deflection_m, rel=CROSS_ENGINE_PEAK)


REFINEMENT_DURATION_S = 1.0  # holds the peak (at 0.87 s) and the front wheel's first flight


# the halved step in the suite, the doubled mesh (a full-resolution run) with pytest -m long
@pytest.mark.parametrize("refine", [dict(step_s=5e-4), pytest.param(dict(element_count=80), marks=pytest.mark.long)])
def test_lift_off_case_is_converged_in_exudyn(section41, refine):
    """Halved step, doubled elements: the peak moves less than 0.2 %, the front lift-off less than 2 ms."""
    default = exudyn_drop(section41, LIFTOFF_HEIGHT_M, ExudynSettings(duration_s=REFINEMENT_DURATION_S))
    finer = exudyn_drop(section41, LIFTOFF_HEIGHT_M, ExudynSettings(duration_s=REFINEMENT_DURATION_S, **refine))
    assert_converged(default, finer)


@pytest.mark.parametrize("refine", [dict(step_s=5e-5), pytest.param(dict(link_count=60), marks=pytest.mark.long)])
def test_lift_off_case_is_converged_in_mujoco(section41, refine):
    """Halved step, doubled links (at its own stable step, a quarter of the default's)."""
    default = mujoco_drop(section41, LIFTOFF_HEIGHT_M, MujocoSettings(duration_s=REFINEMENT_DURATION_S))
    finer = mujoco_drop(section41, LIFTOFF_HEIGHT_M, MujocoSettings(duration_s=REFINEMENT_DURATION_S, **refine))
    assert finer.settings["step_used_s"] <= 0.5 * default.settings["step_used_s"]
    assert_converged(default, finer)


def assert_converged(default, finer):
    peak_time = default.time_s[np.argmax(default.midspan_deflection_m)]
    assert peak_time < 0.9 * REFINEMENT_DURATION_S  # the window holds the peak, not its edge
    assert default.peak_midspan_deflection_m == pytest.approx(finer.peak_midspan_deflection_m, rel=CONVERGED)
    assert default.contact.front.liftoffs_s == pytest.approx(finer.contact.front.liftoffs_s, abs=EVENT_TIME_S)


def test_two_sided_front_tire_pulls_and_changes_the_answer(section41, liftoff_drops):
    """The first release's two-sided front tire goes tensile where the real wheel lifts off."""
    ancf, chain = liftoff_drops["mass_proportional", None]
    for simulate, settings, unilateral in ((exudyn_drop, ExudynSettings(front_tire="two_sided"), ancf),
                                           (mujoco_drop, MujocoSettings(front_tire="two_sided"), chain)):
        two_sided = simulate(section41, LIFTOFF_HEIGHT_M, settings)
        assert two_sided.front_tire_force_N.min() < -0.1 * two_sided.contact.front.static_load_N
        assert two_sided.contact.front.tensile_intervals_s and not two_sided.contact.front.liftoffs_s
        change = unilateral.peak_midspan_deflection_m / two_sided.peak_midspan_deflection_m - 1
        assert change > 10 * CROSS_ENGINE_PEAK, change  # far beyond what the engines disagree by


def test_no_liftoff_case_gives_the_two_sided_results(section41):
    """Both tires stay in compression at h = 0.05 m: Exudyn's result equals the two-sided front
    tire's to round-off (the same law, evaluated in a user function). With Newton's step goal at 1e-4 of its first
    residual one iteration a step carries the difference of the two evaluations into the next: measured 1.4e-10 at
    the ANCF cable's default Gauss orders (7 / 3), 9e-12 at the full ones (9 / 5), and 1.4e-10 / 9.5e-12 at a goal
    of 1e-3 (one iteration a step in both runs); the bound 1e-9 lies far below any modelling difference. MuJoCo's
    contact differs from its tendon by the impedance d (2 d bound)."""
    same = exudyn_drop(section41, LOW_HEIGHT_M, ExudynSettings(duration_s=1.0))
    old = exudyn_drop(section41, LOW_HEIGHT_M, ExudynSettings(duration_s=1.0, front_tire="two_sided"))
    assert same.front_tire_force_N.min() > 0 and same.contact.wheels_leaving_deck == []
    np.testing.assert_allclose(same.midspan_deflection_m, old.midspan_deflection_m, rtol=ROUND_OFF)
    np.testing.assert_allclose(same.front_tire_force_N, old.front_tire_force_N, rtol=ROUND_OFF)
    chain = mujoco_drop(section41, LOW_HEIGHT_M, MujocoSettings(duration_s=1.0))
    chain_old = mujoco_drop(section41, LOW_HEIGHT_M, MujocoSettings(duration_s=1.0, front_tire="two_sided"))
    bound = 2 * CONTACT_IMPEDANCE * chain_old.peak_midspan_deflection_m
    assert np.max(np.abs(chain.midspan_deflection_m - chain_old.midspan_deflection_m)) < bound


def test_linear_tire_range_flags_follow_their_limits(section41, liftoff_drops):
    """A peak force (compression) ratio above the stated limit is flagged; at a higher limit it is not."""
    response = liftoff_drops["mass_proportional", None][0]
    rear = response.contact.rear
    for key, ratio in (("tire_linear_force_ratio_max", rear.peak_force_ratio),
                       ("tire_linear_compression_ratio_max", rear.peak_compression_ratio)):
        word = "force" if "force" in key else "compression"
        for limit, flagged in ((0.99 * ratio, True), (1.01 * ratio, False)):
            params = replaced(section41, "vehicle", **{key: limit})
            contact = contact_events(params, response.time_s,
                                     {"front": response.front_tire_force_N, "rear": response.rear_tire_force_N},
                                     {"front": response.front_tire_compression_m, "rear": response.rear_tire_compression_m})
            found = [flag for flag in contact.outside_linear_range() if flag.startswith(f"rear tire: peak {word}")]
            assert bool(found) is flagged, (key, limit, found)


def test_exudyn_step_resolves_a_stiff_tire_or_refuses(section41):
    """k_a2 = 1e10 N/m: the wheel-hop period is 2 ms; the automatic step is period / 60, 1 ms is refused."""
    stiff = replaced(section41, "vehicle", rear_tire_stiffness_N_m=1e10)
    period = 2 * math.pi * math.sqrt(1000.0 / (1e10 + 4.23e6))
    assert contact_period_s(stiff) == pytest.approx(period, rel=1e-12)
    assert ExudynSettings().step_for(stiff) == pytest.approx(period / STEPS_PER_CONTACT_PERIOD, rel=1e-3)
    assert ExudynSettings().step_for(section41) == MAX_STEP_S  # the paper's tires: the wheel hop (67 ms) needs less
    with pytest.raises(ValueError, match=r"step_s = 0\.001 s does not resolve the tire contact"):
        exudyn_drop(stiff, 0.1, ExudynSettings(step_s=1e-3))


def test_non_finite_results_are_failures_never_numbers(section41, liftoff_drops):
    response = liftoff_drops["mass_proportional", None][0]
    histories = response.histories()
    histories["midspan_moment_Nm"] = histories["midspan_moment_Nm"].copy()
    histories["midspan_moment_Nm"][7] = np.nan
    with pytest.raises(EngineError, match=f"exudyn: non-finite midspan_moment_Nm.*t = {histories['time_s'][7]:g} s"):
        engine_response("exudyn", section41, 0.25, histories, {})
    fields = {name: getattr(response, name) for name in Response.__dataclass_fields__}
    with pytest.raises(ValueError, match="peak_midspan_moment_Nm is not finite"):
        Response(**(fields | {"peak_midspan_moment_Nm": float("inf")}))
