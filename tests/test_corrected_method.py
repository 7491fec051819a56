"""The method corrected: the paper's three stages as correct mechanics, exact, fast, with an energy audit."""

import dataclasses
import json
import math

import numpy as np
import pytest
import scipy.linalg
from conftest import assert_same_events, engine_drop, replaced

from analytic import AnalyticModel, MethodSettings, reading
from analytic.solvers import ExactSolver
from compare.report.output import write_json
from models import load_parameters
from models.cli import print_summary

CASES_DIR = "models/data/cases"
DEFLECTION = 5e-3      # the bounds against both engines: 0.5 % peak deflection,
MOMENT = 1e-2          # 1 % peak moment,
MODES = 20             # with 20 modes (the mode-acceleration moment is converged there, see below)


def cases(section41):
    """(name, params, h): the Section 4.1 case at both heights and damping 0 / the paper's, and three more."""
    undamped = replaced(section41, "bridge", damping_ratio=0.0)
    result = [(f"4.1 zeta {p.bridge.damping_ratio}", p, h) for p in (section41, undamped) for h in (0.20, 0.25)]
    for name in ("heavy_long_girder", "short_light_girder", "high_drop"):
        params = load_parameters(f"{CASES_DIR}/{name}.toml")
        result.append((name, params, params.test.bump_heights_m[0]))
    return result


CASE_NAMES = ["4.1 zeta 0.2 h 0.20", "4.1 zeta 0.2 h 0.25", "4.1 zeta 0 h 0.20", "4.1 zeta 0 h 0.25",
              "heavy_long_girder", "short_light_girder", "high_drop"]


@pytest.mark.parametrize("index", range(len(CASE_NAMES)), ids=CASE_NAMES)
def test_mechanics_matches_both_engines(section41, index):
    """Peak mid-span deflection within 0.5 %, peak moment within 1 %, every contact event within 2 ms.

    Both the method and the engines start at the obstacle's removal (coupled fall), so times compare directly.
    """
    _, params, height = cases(section41)[index]
    method = AnalyticModel(params, "mechanics", MethodSettings(mode_count=MODES)).run(height)
    for engine in ("exudyn", "mujoco"):
        response = engine_drop(engine, params, height)
        assert method.peak_midspan_deflection_m == pytest.approx(response.peak_midspan_deflection_m, rel=DEFLECTION)
        assert method.peak_midspan_moment_Nm == pytest.approx(response.peak_midspan_moment_Nm, rel=MOMENT)
        for tire in ("front", "rear"):
            assert_same_events(method, response, tire)


def test_the_paper_reading_is_unchanged_by_the_new_solver(section41):
    """The attached, rigid-stage-I reading still equals the plain modal superposition of one LTI system."""
    model = AnalyticModel(section41, "paper")
    response = model.run(0.25)
    state, _, _ = model.initial_conditions(0.25)
    a = model.system.state_matrix()
    at_half_second = scipy.linalg.expm(a * 0.5) @ state
    q = at_half_second[4:model.system.size]
    modal = np.sin(np.arange(1, 11) * math.pi / 2) @ q + model.static_midspan()[0]
    assert response.midspan_deflection_m[1000] == pytest.approx(modal, rel=1e-9)  # t = 0.5 s


def test_rigid_mode_split_equals_the_matrix_exponential(section41):
    """With the rear tire in the air the vehicle pitches freely about its front axle (a defective zero
    eigenvalue); the split-off rigid part must give the state the matrix exponential gives."""
    model = AnalyticModel(section41, "mechanics")
    configuration = model.system.configuration((True, False))
    assert configuration.rigid_modes.shape[1] == 1
    solver = ExactSolver(configuration)
    assert solver.uses_eigenvectors
    state = np.linspace(-1e-2, 1e-2, 2 * model.system.size)
    augmented = np.zeros((len(state) + 1,) * 2)
    augmented[:-1, :-1], augmented[:-1, -1] = configuration.state_matrix, configuration.forcing
    for time in (0.01, 0.3):
        expected = (scipy.linalg.expm(augmented * time) @ np.append(state, 1.0))[:-1]
        assert solver.solution(state).state(time) == pytest.approx(expected, rel=1e-8, abs=1e-11)
    both_airborne = model.system.configuration((False, False))
    assert both_airborne.rigid_modes.shape[1] == 2  # heave and pitch of the free vehicle


def test_contact_changes_are_located_to_a_microsecond(section41):
    """At each change the governing monitor (compression at a landing, linear force at a lift-off) is zero
    to within its rate times 1e-6 s."""
    model = AnalyticModel(section41, "mechanics")
    solution = model.solve(0.25)
    assert len(solution.changes) >= 6
    monitors = model.monitors
    for change, phase in zip(solution.changes, solution.phases[1:]):
        tire = ("front", "rear").index(change.tire)
        times = change.time_s + np.array([-1e-6, 0.0, 1e-6])
        values = phase.solution.outputs(monitors, times)
        row = tire if change.kind == "landing" else 2 + tire
        rate = abs(values[row, 2] - values[row, 0]) / 2e-6
        assert abs(values[row, 1]) <= rate * 1e-6, change


def test_energy_is_conserved_across_the_landing_without_damping(section41):
    """No damping anywhere, no switching after landing (coupled fall, attached tires): the energy of the
    linear system is constant through the fall and the landing to 1e-9 of the drop energy."""
    zero = {name: 0.0 for name in ("front_tire_damping_N_s_m", "rear_tire_damping_N_s_m",
                                    "front_suspension_damping_N_s_m", "rear_suspension_damping_N_s_m")}
    params = replaced(replaced(section41, "bridge", damping_ratio=0.0), "vehicle", **zero)
    model = AnalyticModel(params, "consistent,eq16_impact=continuous,stage1=coupled_fall")
    solution = model.solve(0.25)
    assert [c.kind for c in solution.changes] == ["landing"]
    landing = solution.changes[0].time_s
    energies = []
    for phase, times in ((solution.phases[0], np.linspace(0.0, landing, 7)),
                         (solution.phases[1], np.linspace(landing, 2.0, 7))):
        energies += [model.system.energy_J(phase.solution.state(t), phase.in_contact) for t in times]
    drop = model.energy_audit(0.25)["drop_energy_J"]
    assert np.ptp(energies) < 1e-9 * drop


def test_continuous_impact_neither_loses_nor_creates_energy(section41):
    """The audit: the plastic impact (Eq. 16) loses most of the drop energy; `continuous` keeps all of it;
    the paper's stage I (inertia without m_b r_1^2) creates kinetic energy that was never released."""
    paper = AnalyticModel(section41, "paper").energy_audit(0.25)
    continuous = AnalyticModel(section41, "consistent,eq16_impact=continuous").energy_audit(0.25)
    consistent = AnalyticModel(section41, "consistent").energy_audit(0.25)
    assert continuous["stage_two_change_J"] == pytest.approx(0.0, abs=1e-9 * continuous["drop_energy_J"])
    assert consistent["stage_one_change_of_drop"] == pytest.approx(0.0, abs=1e-12)  # Eqs. 9-10 corrected
    assert consistent["stage_two_change_of_drop"] < -0.5   # the plastic impact throws away over half
    assert paper["stage_one_change_of_drop"] > 0.2          # 1/2 I omega^2 with the true inertia exceeds the drop


def test_mode_acceleration_moment_converges_where_the_modal_sum_does_not(section41):
    """mechanics: the peak moment moves by less than 0.1 % from n = 20 to 40; the paper's uniform initial
    velocity (Eq. 13) makes its moment keep growing (more than 1 % over the same modes)."""
    def peak(spec, n):
        return AnalyticModel(section41, spec, MethodSettings(mode_count=n)).run(0.25).peak_midspan_moment_Nm

    assert peak("mechanics", 40) == pytest.approx(peak("mechanics", 20), rel=1e-3)
    assert abs(peak("paper", 40) / peak("paper", 20) - 1) > 1e-2


def test_continuous_reading_keeps_the_landing_velocities(section41):
    rd = reading("consistent,eq16_impact=continuous")
    model = AnalyticModel(section41, rd)
    state, _, stages = model.initial_conditions(0.25)
    n = model.system.size
    omega = stages["stage_one"]["angular_velocity_rad_s"]
    assert state[n:n + 4] == pytest.approx(omega * np.array([0.0, 4.27, 2.22, 1.0]), rel=1e-12)
    assert np.all(state[n + 4:] == 0.0) and stages["girder_momentum_kg_m_s"] == 0.0


def test_readings_refuse_combinations_that_are_not_mechanics():
    with pytest.raises(ValueError, match="stage1 = coupled_fall needs eq16_impact = continuous"):
        reading("consistent,stage1=coupled_fall")
    with pytest.raises(ValueError, match="eq13_distribution = point_at_rear_axle needs eq16_impact = vehicle_at_rest"):
        reading("paper,eq13_distribution=point_at_rear_axle")
    assert reading("paper,eq16_impact=continuous,stage1=coupled_fall").stage1 == "coupled_fall"


def test_limit_height_conditioning_follows_the_square_root_law(section41):
    """Attached readings: M(h) = M_0 + D sqrt(h), so dM/dh = D / (2 sqrt(h)) at h_lim; the secant in sqrt(h)
    is exact for such a curve (1e-6: the peak refinement between samples)."""
    model = AnalyticModel(section41)
    static = model.static_midspan()[1]
    root_coefficient = model.peak_midspan_moment_Nm(1.0) - static
    found = model.limit_height(1.3e6)
    assert found.moment_slope_Nm_per_m == pytest.approx(root_coefficient / (2 * math.sqrt(found.height_m)), rel=1e-6)
    assert found.height_per_percent_m == pytest.approx(0.01 * 1.3e6 / found.moment_slope_Nm_per_m, rel=1e-12)


def test_rk4_refuses_a_step_unstable_for_the_highest_mode(section41):
    """RK4 is stable up to |omega dt| = 2.83: omega_33 dt = 2.79 passes, omega_34 dt = 2.97 grows without
    bound (NaN after a second, exit 0 in the first release)."""
    with pytest.raises(ValueError, match=r"rk4_step_s = 0\.0001 s is unstable"):
        AnalyticModel(section41, settings=MethodSettings(mode_count=34, solver="rk4", rk4_step_s=1e-4))
    stable = AnalyticModel(section41, settings=MethodSettings(mode_count=33, solver="rk4", rk4_step_s=1e-4))
    assert np.isfinite(stable.run(0.25).peak_midspan_deflection_m)
    with pytest.raises(ValueError, match="rk4"):
        AnalyticModel(section41, "mechanics", MethodSettings(solver="rk4"))


def test_non_finite_numbers_are_never_written_as_json(tmp_path, capsys):
    with pytest.raises(ValueError):
        write_json(tmp_path / "out.json", {"peak": float("nan")})
    assert not (tmp_path / "out.json").exists()
    with pytest.raises(ValueError):
        print_summary({"peak": float("inf")}, as_json=True)
    print_summary({"peak": 1.5}, as_json=True)
    assert json.loads(capsys.readouterr().out) == {"peak": 1.5}


def test_mechanics_reading_is_the_paper_framework_with_every_correction():
    rd = reading("mechanics")
    changed = {f.name for f in dataclasses.fields(rd) if f.name != "name"
               and getattr(rd, f.name) != getattr(reading("paper"), f.name)}
    assert changed == {"eq9_pitch_inertia", "eq10_body_lever", "eq16_pitch_momentum", "eq16_impact", "stage1",
                       "stage3_contact", "eq17_moment"}
