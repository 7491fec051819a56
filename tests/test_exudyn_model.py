"""The Exudyn model against closed forms, its own refinement, and the phi definition."""

import json
import math

import numpy as np
import pytest
from conftest import assert_phi_is_a_beam_of_m_over_phi, replaced, run_in_process

from analytic.beam import static_state
from models.errors import EngineError
from multibody.exudyn import ExudynSettings, simulate_drop
from multibody.exudyn.checks import (
    beam_free_decay, beam_natural_frequencies_hz, beam_point_load_deflection_m, simulate_dropped_mass,
)
from multibody.exudyn.model import MAX_STEP_S, _solve_dynamic

pytestmark = pytest.mark.xdist_group(__name__)  # its module fixture made once: one test worker runs it

CLOSED_FORM = 5e-3  # the 0.5 % bound against closed forms


@pytest.fixture(scope="module")
def drop_025(section41):
    return simulate_drop(section41, 0.25)


def test_beam_frequencies_match_closed_form(section41):
    frequencies = beam_natural_frequencies_hz(section41, ExudynSettings(), 3)
    closed = [section41.bridge.natural_frequency_rad_s(n) / (2 * math.pi) for n in (1, 2, 3)]
    assert frequencies == pytest.approx(closed, rel=CLOSED_FORM)


def test_beam_static_point_load(section41):
    ei = section41.bridge.bending_stiffness_Nm2
    midspan = beam_point_load_deflection_m(section41, ExudynSettings(), 10.0, 1e5, 10.0)
    assert midspan == pytest.approx(1e5 * 20.0**3 / (48 * ei), rel=CLOSED_FORM)
    off_centre = beam_point_load_deflection_m(section41, ExudynSettings(), 14.27, 1e5, 10.0)
    assert off_centre == pytest.approx(static_state(10.0, [(14.27, 1e5)], 20.0, ei)[0], rel=CLOSED_FORM)


@pytest.mark.parametrize("phi", [1.0, 0.5])
def test_vehicle_at_rest_matches_lever_rule_and_two_point_loads(section41, phi):
    params = replaced(section41, "bridge", distribution_coefficient=phi)
    response = simulate_drop(params, 0.0, ExudynSettings(duration_s=0.2))
    front, rear = params.static_axle_loads_N()
    assert response.front_tire_force_N[0] == pytest.approx(front, rel=CLOSED_FORM)
    assert response.rear_tire_force_N[0] == pytest.approx(rear, rel=CLOSED_FORM)
    ei = params.bridge.bending_stiffness_Nm2
    deflection, moment = static_state(10.0, [(14.27, phi * front), (10.0, phi * rear)], 20.0, ei)
    assert response.midspan_deflection_m[0] == pytest.approx(deflection, rel=CLOSED_FORM)
    assert response.midspan_moment_Nm[0] == pytest.approx(moment, rel=CLOSED_FORM)
    # h = 0: no motion beyond solver noise (1e-6 of the static deflection)
    assert np.ptp(response.midspan_deflection_m) < 1e-6 * deflection
    for tire in response.contact.tires:
        assert tire.first_landing_s == 0.0 and tire.liftoffs_s == ()
        assert tire.peak_compression_m == pytest.approx(tire.static_compression_m, rel=CLOSED_FORM)


@pytest.mark.parametrize("beam_damping", ["mass_proportional", "stiffness_proportional"])
def test_beam_damping_matches_first_mode_ratio(section41, beam_damping):
    """Half-cycle decrement of the free decay after a mid-span load is removed: zeta_1 = 0.2.

    Mode 3 starts at 1/81 of mode 1 and is damped differently by the two laws, so the
    decrement carries a few per cent of contamination: bound 3 %.
    """
    settings = ExudynSettings(beam_damping=beam_damping, duration_s=0.3, step_s=2e-4, spectral_radius=1.0)
    times, deflection = beam_free_decay(section41, settings)
    trough = np.argmin(deflection)
    decrement = -math.log(-deflection[trough] / deflection[0])
    zeta = decrement / math.sqrt(math.pi**2 + decrement**2)
    assert times[trough] == pytest.approx(0.5 / 4.084, rel=0.05)
    assert zeta == pytest.approx(section41.bridge.damping_ratio, rel=3e-2)


def test_phi_is_a_beam_of_m_over_phi_and_ei_over_phi(section41):
    """phi = 0.5 equals phi = 1 on a beam of 2m and 2EI: same deflection, half the moment."""
    assert_phi_is_a_beam_of_m_over_phi(simulate_drop, section41, ExudynSettings(duration_s=0.6))


def test_drop_lands_and_exceeds_static(section41, drop_025):
    r = drop_025
    front, rear = section41.static_axle_loads_N()
    assert r.rear_tire_force_N[1] == 0.0  # the obstacle is gone: the rear tire is unloaded
    assert 0.1 < r.contact.first_landing_s < 0.5
    assert r.contact.rear.peak_force_N > rear
    assert r.peak_midspan_deflection_m > r.midspan_deflection_m[0]
    assert np.all(r.rear_tire_force_N >= 0.0) and np.all(r.front_tire_force_N >= 0.0)  # compression only
    # before landing the rear tire's gap closes from h - W2 / k_a2 (free fall from rest)
    assert r.rear_tire_compression_m[0] == pytest.approx(section41.static_tire_compressions_m()[1] - 0.25, rel=1e-6)




def test_dropped_mass_closed_form(section41):
    """delta_max = delta_st (1 + sqrt(1 + 2 h / delta_st)), series stiffness of tire and beam.

    The beam weighs 0.5 % of the mass (density 2.5 kg/m^3): its inertia shifts the peak
    force by about the mass ratio and lets the beam overshoot its quasi-static
    deflection by about 1 %: bounds 1 % on force and 3 % on deflection.
    """
    light = replaced(section41, "bridge", density_kg_m3=2.5, damping_ratio=0.0)
    mass, tire, height = 10000.0, 4.6e6, 0.05
    ei = light.bridge.bending_stiffness_Nm2
    beam = 48 * ei / 20.0**3
    series = 1 / (1 / tire + 1 / beam)
    delta_static = mass * 9.81 / series
    peak_force = series * delta_static * (1 + math.sqrt(1 + 2 * height / delta_static))
    settings = ExudynSettings(duration_s=0.5, step_s=2e-4, spectral_radius=1.0)
    response = simulate_dropped_mass(light, mass, tire, height, settings)
    assert response.contact.rear.peak_force_N == pytest.approx(peak_force, rel=1e-2)
    assert response.peak_midspan_deflection_m == pytest.approx(peak_force / beam, rel=3e-2)
    fall_time = math.sqrt(2 * height / 9.81)
    assert response.contact.first_landing_s == pytest.approx(fall_time, abs=2 * settings.step_s)


@pytest.mark.parametrize("settings, message", [
    (dict(element_count=0), "element_count"),
    (dict(element_count=2), "expected 4 to 160 elements"),
    (dict(step_s=3.0), "larger than duration_s"),
    (dict(step_s=-1e-3), "step_s"),
    (dict(beam_damping="rayleigh"), "beam_damping"),
    (dict(output_step_s=1e-4, step_s=1e-3), "output_step_s"),
    (dict(front_tire="sticky"), "front_tire"),
    (dict(newton_convergence="energy"), r"newton_convergence = 'energy': expected one of"),
    (dict(static_relative_tolerance=0.0), "static_relative_tolerance"),
    (dict(element_integration="exact"), r"element_integration = 'exact': expected one of"),
])
def test_bad_settings_are_refused(settings, message):
    with pytest.raises(ValueError, match=message):
        ExudynSettings(**settings)


def test_the_decks_tires_are_python_force_elements():
    from multibody.exudyn.deck import ExudynDeckSettings

    with pytest.raises(ValueError, match=r"tire_function = 'symbolic': the deck's tires are Python force elements"):
        ExudynDeckSettings(tire_function="symbolic")


def test_the_decks_slabs_take_no_cable_integration():
    from multibody.exudyn.deck import ExudynDeckSettings

    with pytest.raises(ValueError, match=r"element_integration = 'full': the girder's ANCF cable's Gauss orders"):
        ExudynDeckSettings(element_integration="full")


def test_the_reduced_gauss_orders_give_the_full_orders_peaks():
    """Gauss orders 7 / 3 (axial / bending) against Exudyn's 9 / 5: exact for the small-strain element's integrands,
    so the peaks agree to the geometric terms and round-off (measured on seven girders, Section 4.1 with E I x 100 and
    x 0.05, h = 0.1 and 0.25 m, and VBI-2D's crossings: 1.4e-6 at most, on this girder)."""
    from models import load_parameters

    params = load_parameters("models/data/cases/short_light_girder.toml")
    reduced, full = (simulate_drop(params, 0.25, ExudynSettings(element_integration=orders)) for orders in ("reduced", "full"))
    for name in ("peak_midspan_moment_Nm", "peak_midspan_deflection_m"):
        assert getattr(reduced, name) == pytest.approx(getattr(full, name), rel=1e-5)
    assert max(reduced.rear_tire_force_N) == pytest.approx(max(full.rear_tire_force_N), rel=1e-5)


def test_a_stiff_girders_static_state_converges_at_80_elements(section41):
    """VBI-2D's girder (E A / load large: the static residual's round-off floor 2e-7..3.3e-7 of the first residual at
    80 elements) stands the truck at rest: the static goal lies above that floor (STATIC_RELATIVE_TOLERANCE; at 1e-7
    this state had never converged), and the state is the two point loads' closed form."""
    from conftest import vbi2d_girder

    params = vbi2d_girder(section41)
    response = simulate_drop(params, 0.0, ExudynSettings(element_count=80, duration_s=0.01))
    front, rear = params.static_axle_loads_N()
    loads = [(params.front_axle_x_m, front), (params.rear_axle_x_m, rear)]
    deflection, _ = static_state(12.5, loads, 25.0, params.bridge.bending_stiffness_Nm2)
    assert response.midspan_deflection_m[0] == pytest.approx(deflection, rel=CLOSED_FORM)


def test_output_step_below_the_automatic_step_is_refused(section41):
    with pytest.raises(ValueError, match=f"output_step_s = 0.0001 s: expected at least the time step {MAX_STEP_S:g} s"):
        ExudynSettings(output_step_s=1e-4).step_for(section41)


def test_output_step_sets_the_sampling(section41):
    response = simulate_drop(section41, 0.1, ExudynSettings(duration_s=0.1, output_step_s=1e-2))
    assert np.diff(response.time_s) == pytest.approx(np.full(len(response.time_s) - 1, 1e-2), abs=1e-9)


def test_bad_height_and_axle_on_support(section41):
    with pytest.raises(ValueError, match=r"bump height h = -0\.1 m"):
        simulate_drop(section41, -0.1)
    with pytest.raises(ValueError, match=r"bump height h = 4\.5 m.*axle_spacing_m = 4\.27"):
        simulate_drop(section41, 4.5)
    on_support = replaced(section41, "test", rear_axle_position_m=0.0)
    with pytest.raises(ValueError, match="strictly inside"):
        simulate_drop(on_support, 0.1)


class StalledSystem:
    """Stands in for an Exudyn system whose solver gives up at t = 0.37 s."""

    class systemData:
        @staticmethod
        def GetTime():
            return 0.37

    def SetPreStepUserFunction(self, function):
        self.pre_step = function

    def SolveDynamic(self, simulation):
        return False


def test_solver_failure_names_engine_and_time():
    with pytest.raises(EngineError, match=r"exudyn: .*t = 0\.37 s"):
        _solve_dynamic(StalledSystem(), None, ExudynSettings())


class InterruptedSystem(StalledSystem):
    """Exudyn's error when a signal handler raised KeyboardInterrupt inside a Python user function."""

    def SolveDynamic(self, simulation):
        raise RuntimeError("Error in Python USER FUNCTION 'springForceUserFunction':\nKeyboardInterrupt: signal 15")


def test_an_interrupt_inside_a_user_function_stays_an_interrupt():
    """Not an engine failure: the run must stop (and leave the old report set), not carry on."""
    with pytest.raises(KeyboardInterrupt):
        _solve_dynamic(InterruptedSystem(), None, ExudynSettings())


def test_cli_json_summary():
    from multibody.exudyn.__main__ import main  # python -m multibody.exudyn (its own process: test_cli_inputs.py)

    done = run_in_process(main, "--height", "0.2", "--duration", "0.8", "--json")
    assert done.returncode == 0, done.stderr
    summary = json.loads(done.stdout)
    assert summary["model"] == "exudyn"
    assert summary["peak_midspan_deflection_m"] > 0 and summary["peak_midspan_moment_Nm"] > 0
    assert summary["first_landing_s"] > 0 and summary["rear"]["first_landing_s"] == summary["first_landing_s"]
    assert summary["front"]["first_landing_s"] == 0.0


MOMENT_AGAINST_METHOD = 5e-3  # the bound on Exudyn's peak moment against the corrected method (exact in time)


@pytest.mark.parametrize("case, zeta", [("tan2017_section41", 0.0), ("models/data/cases/nonmonotonic_deck.toml", 0.0),
                                        ("models/data/cases/heavy_long_girder.toml", 0.02), ("models/data/cases/high_drop.toml", 0.0)])
def test_the_default_step_holds_the_peak_moment_of_the_lightly_damped_high_modes(case, zeta):
    """At damping 0 and 0.02 (mass-proportional: the high modes nearly undamped) the peak moment carries their
    free vibration; at the default step (at most MAX_STEP_S) Exudyn's is within 0.5 % of the corrected method's
    with 80 modes (the README's table of the twelve drops; the former 1 ms step gave -0.5 .. -1 % here)."""
    from compare.registry import model_entry
    from models import builtin_parameter_file, load_parameters
    from models.scenario import Drop

    params = load_parameters(case if case.endswith(".toml") else builtin_parameter_file(case))
    params = replaced(params, "bridge", damping_ratio=zeta)
    height = params.test.bump_heights_m[-1]
    method = model_entry("analytic[mechanics]")
    reference = method.run(params, Drop(height), method.settings(mode_count=80, output_step_s=1e-4))
    response = simulate_drop(params, height, ExudynSettings())
    assert response.peak_midspan_moment_Nm == pytest.approx(reference.peak_midspan_moment_Nm, rel=MOMENT_AGAINST_METHOD)


def test_the_accurate_setting_holds_the_peak_moment_where_the_default_step_does_not():
    """The undamped 25 m user girder: its peak moment (at 0.34 s) carries modes 5-9, whose phases the default step
    does not hold (-1.4 % against the corrected method, README); the report's accurate setting (the default
    step / ACCURATE_STEP_DIVISOR at spectral radius 1) is within 0.5 % of it. Half a second covers the peak."""
    from compare.registry import model_entry
    from models import load_parameters
    from models.scenario import Drop

    params = replaced(load_parameters("models/data/cases/user_girder_25m.toml"), "bridge", damping_ratio=0.0)
    height = params.test.bump_heights_m[-1]
    method = model_entry("analytic[mechanics]")
    reference = method.run(params, Drop(height), method.settings(mode_count=80, output_step_s=1e-4, duration_s=0.5))
    default = simulate_drop(params, height, ExudynSettings(duration_s=0.5))
    accurate = model_entry("exudyn").accurate(default.settings["step_used_s"])
    response = simulate_drop(params, height, ExudynSettings(duration_s=0.5, **accurate))
    assert response.peak_midspan_moment_Nm == pytest.approx(reference.peak_midspan_moment_Nm, rel=MOMENT_AGAINST_METHOD)
    assert abs(default.peak_midspan_moment_Nm / reference.peak_midspan_moment_Nm - 1) > MOMENT_AGAINST_METHOD


def test_the_python_and_the_symbolic_tire_law_are_one_law(section41):
    """released_tire_force is the one definition of the compression-only law: pressed and compressive, pressed
    but pulling (the damper never pulls), lifted off; the Python and the symbolic user function give the same
    drop (peak deflection and moment within 1e-9, the same landings)."""
    from multibody.common import released_tire_force

    assert released_tire_force(0.01, 0.5, 1e6, 1e3) == pytest.approx(1e6 * 0.01 + 1e3 * 0.5)
    assert released_tire_force(0.01, -20.0, 1e6, 1e3) == 0.0 and released_tire_force(-0.01, 0.0, 1e6, 1e3) == 0.0
    runs = {law: simulate_drop(section41, 0.2, ExudynSettings(duration_s=0.6, tire_function=law))
            for law in ("python", "symbolic")}
    for quantity in ("peak_midspan_deflection_m", "peak_midspan_moment_Nm"):
        assert getattr(runs["python"], quantity) == pytest.approx(getattr(runs["symbolic"], quantity), rel=1e-9)
    assert runs["python"].contact.rear.landings_s == pytest.approx(runs["symbolic"].contact.rear.landings_s, abs=1e-9)


NEWTON_ERROR = 1e-4  # on the peaks: below the default step's own error on the moment (5e-4 .. 7.7e-3, README)


def test_newtons_default_goal_holds_the_peaks_of_a_converged_newton(section41):
    """Newton stops at a residual NEWTON_RELATIVE_TOLERANCE (1e-4) of the step's first: the lift-off drop's peaks
    (moment, deflection, both tire forces, through the front wheel's flight) within NEWTON_ERROR of a Newton
    converged on its increment to 1e-10 m (measured 7e-6 .. 4.1e-5 on this drop; 1 s covers its peaks). The model
    is nearly linear, so even one iteration a step holds this (a goal of 1e-3 .. 1e-1 gives one: 1.7e-5 .. 7.5e-5);
    1e-4 takes a second where the first leaves more (the contact's switches), halving the tire forces' error."""
    from multibody.exudyn.model import NEWTON_RELATIVE_TOLERANCE

    default = simulate_drop(section41, 0.25, ExudynSettings(duration_s=1.0))
    converged = simulate_drop(section41, 0.25, ExudynSettings(duration_s=1.0, newton_convergence="increment",
                                                              newton_relative_tolerance=1e-10))
    assert default.settings["newton_relative_tolerance"] == NEWTON_RELATIVE_TOLERANCE
    assert default.contact.front.liftoffs_s  # the front wheel's flight is in the window
    for quantity in ("peak_midspan_moment_Nm", "peak_midspan_deflection_m"):
        assert getattr(default, quantity) == pytest.approx(getattr(converged, quantity), rel=NEWTON_ERROR)
    for tire in ("front_tire_force_N", "rear_tire_force_N"):
        assert getattr(default, tire).max() == pytest.approx(getattr(converged, tire).max(), rel=NEWTON_ERROR)
