"""The analytic method against closed forms and hand-derived numbers."""

import dataclasses
import math

import numpy as np
import pytest

from analytic import AnalyticModel, MethodSettings, reading
from analytic.beam import point_load_deflection_m, point_load_moment_Nm, static_state
from analytic.stages import modal_velocity_per_momentum, stage_one, stage_two
from analytic.system import VEHICLE_DOFS, coupled_system

ROUND_OFF = 1e-9  # relative agreement of two exact evaluations


def with_values(params, section, **values):
    return dataclasses.replace(params, **{section: dataclasses.replace(getattr(params, section), **values)})


def test_first_frequency_of_the_assumed_section(section41):
    """(pi / 20)^2 sqrt(3.25e10 * 0.0832 / 2500) / (2 pi) = 4.084 Hz (physics.md: 4.08 Hz)."""
    assert section41.bridge.natural_frequency_rad_s(1) / (2 * math.pi) == pytest.approx(4.0841, abs=1e-4)


@pytest.mark.parametrize("phi", [1.0, 0.4])
def test_coupled_system_recovers_beam_frequencies_without_vehicle(section41, phi):
    """A vehicle of negligible mass and stiffness leaves (n pi / l)^2 sqrt(EI / m), n = 1..8."""
    tiny = {name: 1e-9 for name in ("front_wheel_mass_kg", "rear_wheel_mass_kg", "body_mass_kg",
                                    "body_pitch_inertia_kg_m2", "front_tire_stiffness_N_m",
                                    "rear_tire_stiffness_N_m", "front_suspension_stiffness_N_m",
                                    "rear_suspension_stiffness_N_m")}
    params = with_values(section41, "vehicle", **tiny)
    params = with_values(params, "bridge", damping_ratio=0.0, distribution_coefficient=phi)
    system = coupled_system(params, 8, reading("paper"))
    girder = slice(VEHICLE_DOFS, None)
    omega = np.sqrt(np.linalg.eigvals(np.linalg.solve(system.mass[girder, girder], system.stiffness[girder, girder])).real)
    eigen = np.sort(np.abs(np.linalg.eigvals(system.state_matrix()).imag))[::2]
    closed = [(n * math.pi / 20.0) ** 2 * math.sqrt(3.25e10 * 0.0832 / 2500.0) for n in range(1, 9)]
    assert np.sort(omega) == pytest.approx(closed, rel=ROUND_OFF)
    beam_like = eigen[eigen > 10.0]  # the vehicle's own modes sit at 1 rad/s
    assert beam_like == pytest.approx(closed, rel=1e-6)


def test_point_load_deflection_closed_forms():
    span, ei, load = 20.0, 3.25e10 * 0.0832, 1e5
    assert point_load_deflection_m(10.0, 10.0, load, span, ei) == pytest.approx(load * span**3 / (48 * ei), rel=ROUND_OFF)
    b = 6.0  # load at 14 m; maximum deflection P b (l^2 - b^2)^1.5 / (9 sqrt(3) l EI) at x = sqrt((l^2 - b^2) / 3)
    x_max = math.sqrt((span**2 - b**2) / 3.0)
    expected = load * b * (span**2 - b**2) ** 1.5 / (9 * math.sqrt(3) * span * ei)
    assert point_load_deflection_m(x_max, span - b, load, span, ei) == pytest.approx(expected, rel=ROUND_OFF)
    assert point_load_moment_Nm(14.0, 14.0, load, span) == pytest.approx(load * 14.0 * 6.0 / 20.0, rel=ROUND_OFF)


@pytest.mark.parametrize("phi", [1.0, 0.5])
def test_static_closed_form_equals_modal_static_solution(section41, phi):
    """K u = vehicle weights, summed over 41 modes, equals the exact static state (truncation ~ 41^-4)."""
    params = with_values(section41, "bridge", distribution_coefficient=phi)
    system = coupled_system(params, 41, reading("paper"))
    g, v = 9.81, params.vehicle
    weights = np.zeros(system.size)
    weights[:3] = [v.front_wheel_mass_kg * g, v.rear_wheel_mass_kg * g, v.body_mass_kg * g]
    u = np.linalg.solve(system.stiffness, weights)
    modal = u[VEHICLE_DOFS:] @ np.sin(np.arange(1, 42) * math.pi / 2)
    model = AnalyticModel(params)
    assert modal == pytest.approx(model.static_midspan()[0], rel=1e-5)
    front, rear = params.static_axle_loads_N()
    exact = static_state(10.0, [(14.27, phi * front), (10.0, phi * rear)], 20.0, 3.25e10 * 0.0832)[0]
    assert model.static_midspan()[0] == pytest.approx(exact, rel=ROUND_OFF)


def test_zero_height_gives_the_static_state_only(section41):
    model = AnalyticModel(section41)
    response = model.run(0.0)
    deflection, moment = model.static_midspan()
    assert np.ptp(response.midspan_deflection_m) == 0.0
    assert response.midspan_deflection_m[0] == deflection
    assert response.peak_midspan_moment_Nm == moment
    assert response.rear_tire_force_N == pytest.approx(section41.static_axle_loads_N()[1], rel=ROUND_OFF)


def test_stage_one_hand_numbers(section41):
    """Eqs. 9-11 with the Sec. 4.1 vehicle at h = 0.2 m, g = 9.81 m/s^2."""
    energy = (2.22 / 4.27 * 10000 + 1000) * 9.81 * 0.2  # J
    as_printed = stage_one(section41, 0.2, reading("paper"))
    assert as_printed.pitch_inertia_kg_m2 == pytest.approx(147000 + 1000 * 4.27**2, rel=ROUND_OFF)
    assert as_printed.energy_J == pytest.approx(energy, rel=ROUND_OFF)
    omega = math.sqrt(2 * energy / 165232.9)
    assert as_printed.angular_velocity_rad_s == pytest.approx(omega, rel=1e-6)
    assert as_printed.momentum_kg_m_s == pytest.approx((10000 * 2.05 + 1000 * 4.27) * omega, rel=1e-6)
    consistent = stage_one(section41, 0.2, reading("consistent"))
    omega = math.sqrt(2 * energy / (165232.9 + 10000 * 2.22**2))
    assert consistent.momentum_kg_m_s == pytest.approx((10000 * 2.22 + 1000 * 4.27) * omega, rel=1e-6)


def test_stage_two_plastic_impact_conserves_momentum(section41):
    """Consistent reading, phi = 1: p1 + (vehicle mass) p1 / (m l) = p0, so p1 = p0 / 1.25."""
    rd = reading("consistent")
    first = stage_one(section41, 0.25, rd)
    second = stage_two(section41, first, 10, rd)
    assert second.girder_momentum_kg_m_s == pytest.approx(first.momentum_kg_m_s / (1 + 12500 / 50000), rel=ROUND_OFF)
    vehicle_momentum = second.initial_velocity[:3] @ [1500, 1000, 10000]
    assert second.girder_momentum_kg_m_s + vehicle_momentum == pytest.approx(first.momentum_kg_m_s, rel=ROUND_OFF)


def test_stage_two_vehicle_at_rest_gives_phi_p0(section41):
    params = with_values(section41, "bridge", distribution_coefficient=0.3)
    rd = reading("paper,eq16_impact=vehicle_at_rest")
    first = stage_one(params, 0.2, rd)
    second = stage_two(params, first, 10, rd)
    assert second.girder_momentum_kg_m_s == pytest.approx(0.3 * first.momentum_kg_m_s, rel=ROUND_OFF)
    assert np.all(second.initial_velocity[:VEHICLE_DOFS] == 0.0)


def test_modal_initial_velocity_sums_to_the_uniform_field(section41):
    """Eq. 15 summed over many modes gives Eq. 13's p1 / (m l) inside the span (series error ~ 1/n)."""
    modal = modal_velocity_per_momentum(section41, 4001)
    for x in (5.0, 10.0, 14.27):
        assert np.sin(np.arange(1, 4002) * math.pi * x / 20.0) @ modal == pytest.approx(1 / 50000, rel=1e-3)


def test_rk4_agrees_with_exact_solver(section41):
    """At a 0.1 ms step (omega_10 dt = 0.26) RK4's history stays within 1e-5 of the peak of the exact one."""
    exact = AnalyticModel(section41).run(0.25)
    rk4 = AnalyticModel(section41, settings=MethodSettings(solver="rk4", rk4_step_s=1e-4)).run(0.25)
    assert np.max(np.abs(rk4.midspan_deflection_m - exact.midspan_deflection_m)) < 1e-5 * exact.peak_midspan_deflection_m
    assert rk4.peak_midspan_deflection_m == pytest.approx(exact.peak_midspan_deflection_m, rel=1e-4)


def test_rk4_converges_at_fourth_order(section41):
    """Error at t = 0.5 s against the exact solver; fitted log-log slope 4 +- 0.3."""
    settings = MethodSettings(mode_count=5, output_step_s=1e-1, duration_s=0.5)
    exact = AnalyticModel(section41, settings=settings).deflection_history(0.25, 10.0)[1][-1]
    steps = np.array([8e-4, 4e-4, 2e-4, 1e-4])
    errors = []
    for step in steps:
        rk4 = AnalyticModel(section41, settings=dataclasses.replace(settings, solver="rk4", rk4_step_s=step))
        errors.append(abs(rk4.deflection_history(0.25, 10.0)[1][-1] - exact))
    slope = np.polyfit(np.log(steps), np.log(errors), 1)[0]
    assert slope == pytest.approx(4.0, abs=0.3), f"errors {errors}"


def test_dynamic_response_scales_with_square_root_of_height(section41):
    """x0 is proportional to p0, which goes as sqrt(h), and stage III is linear."""
    model = AnalyticModel(section41)
    static = model.static_midspan()[0]
    low, high = model.run(0.1), model.run(0.4)
    assert (high.peak_midspan_deflection_m - static) == pytest.approx(2 * (low.peak_midspan_deflection_m - static), rel=1e-6)


def test_modal_convergence_deflection_fast_moment_slow(section41):
    """Peak deflection settles for n > 7 (the paper's Figs. 6-7); peak moment keeps moving."""
    peaks = {}
    for n in (9, 15, 41):
        response = AnalyticModel(section41, settings=MethodSettings(mode_count=n, output_step_s=1e-4)).run(0.25)
        peaks[n] = (response.peak_midspan_deflection_m, response.peak_midspan_moment_Nm)
    deflection_change = abs(peaks[15][0] / peaks[9][0] - 1)
    moment_change = abs(peaks[15][1] / peaks[9][1] - 1)
    print(f"n = 9 -> 15: deflection {deflection_change:.2%}, moment {moment_change:.2%}")
    assert deflection_change < 2e-3
    assert abs(peaks[41][0] / peaks[15][0] - 1) < 2e-3
    assert moment_change > 5 * deflection_change
    assert abs(peaks[41][1] / peaks[15][1] - 1) > 5 * abs(peaks[41][0] / peaks[15][0] - 1)
