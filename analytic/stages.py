"""Stages I and II of the method: the drop (Eqs. 9-11) and the impact (Eqs. 12-16).

Sign convention: every displacement and velocity is positive downward; pitch theta
is positive when the rear goes down (body point over the front axle moves
y_b - r_1 theta, over the rear axle y_b + r_2 theta, as in Eqs. 6-7).
DOF order of the initial velocity vector: [y_t1, y_t2, y_b, theta, q_1 .. q_n].
"""

import math
from dataclasses import dataclass

import numpy as np

from .beam import mode_shapes
from .readings import Reading


@dataclass(frozen=True)
class StageOne:
    """The rigid rotation of the vehicle about the front wheel, just before contact."""

    pitch_inertia_kg_m2: float   # I_f about the front wheel (Eq. 9, as read)
    energy_J: float              # potential energy released = kinetic energy (Eq. 9)
    angular_velocity_rad_s: float
    momentum_kg_m_s: float       # p0, downward (Eq. 11, as read)


@dataclass(frozen=True)
class StageTwo:
    """Momentum passed to the girder and the initial velocities of stage III."""

    girder_momentum_kg_m_s: float  # p1 (Eq. 16)
    initial_velocity: np.ndarray   # [y_t1, y_t2, y_b, theta, q_1..q_n] at t = 0 [m/s, rad/s]


def stage_one(params, height_m: float, reading: Reading) -> StageOne:
    """Eqs. 9-11: 1/2 I_f omega^2 = (r_1/a) m_b g h + m_t2 g h; p0 = lever * omega."""
    v = params.vehicle
    g = params.test.gravity_m_s2
    a = v.axle_spacing_m
    inertia = v.body_pitch_inertia_kg_m2 + v.rear_wheel_mass_kg * a**2
    if reading.eq9_pitch_inertia == "parallel_axis":
        inertia += v.body_mass_kg * v.front_axle_to_body_centre_m**2
    energy = (v.front_axle_to_body_centre_m / a * v.body_mass_kg + v.rear_wheel_mass_kg) * g * height_m
    omega = math.sqrt(2.0 * energy / inertia)
    body_lever = v.rear_axle_to_body_centre_m if reading.eq10_body_lever == "as_printed" else v.front_axle_to_body_centre_m
    momentum = (v.body_mass_kg * body_lever + v.rear_wheel_mass_kg * a) * omega
    return StageOne(inertia, energy, omega, momentum)


def modal_velocity_per_momentum(params, mode_count: int, distribution: str = "uniform") -> np.ndarray:
    """Eq. 15 per unit p1: dq_n/dt(0) = int_0^l phi_n dx / (s_n l) [1/kg].

    With s_n = m l / 2 and int sin(n pi x / l) dx = l (1 - cos n pi) / (n pi):
    dq_n/dt(0) / p1 = 2 (1 - (-1)^n) / (n pi m l); zero for even n.
    With distribution "point_at_rear_axle": dq_n/dt(0) / p1 = phi_n(c) / s_n.
    """
    b = params.bridge
    if distribution == "point_at_rear_axle":
        return mode_shapes(params.rear_axle_x_m, b.span_m, mode_count) * 2.0 / (b.mass_per_length_kg_m * b.span_m)
    modes = np.arange(1, mode_count + 1)
    return 2.0 * (1.0 - (-1.0) ** modes) / (modes * math.pi * b.mass_per_length_kg_m * b.span_m)


def rigid_vehicle_velocity(params, stage1: StageOne) -> np.ndarray:
    """[y_t1, y_t2, y_b, theta]' of the rigid rotation about the front wheel at omega (down, rear-down)."""
    v = params.vehicle
    return stage1.angular_velocity_rad_s * np.array([0.0, v.axle_spacing_m, v.front_axle_to_body_centre_m, 1.0])


def obstacle_state(system, height_m: float, on_obstacle=None) -> np.ndarray:
    """x = [u, 0] of the static state with the rear tire (the tires `on_obstacle`, default the rear one)
    standing on the obstacle of height h.

    The obstacle adds h to each such tire's compression: K u + h sum_i k_i b_i = 0, so
    u = -h K^-1 sum_i k_i b_i (the rear raised, the deck loaded at x = c as by the tire).
    """
    tires = (system.rear_tire,) if on_obstacle is None else on_obstacle
    load = sum(tire.stiffness_N_m * tire.compression for tire in tires)
    u = -height_m * np.linalg.solve(system.stiffness, load)
    return np.concatenate([u, np.zeros(system.size)])


def stage_two(params, stage1: StageOne, mode_count: int, reading: Reading) -> StageTwo:
    """Eq. 16, p1 = phi [p0 - (vehicle momentum after impact)], solved for p1.

    eq16_impact = continuous: no impulse, p1 = 0; the vehicle keeps its stage I velocities.

    The printed "+" of Eq. 16 is read as momentum conservation in this file's sign
    convention (the paper's Eqs. 6-7 mix directions). Vehicle velocities after impact
    are linear in p1 (reading eq16_impact), so p1 = phi p0 / (1 + phi mu), where mu is
    the vehicle momentum per unit p1.
    """
    if reading.eq16_impact == "continuous":
        return StageTwo(0.0, np.concatenate([rigid_vehicle_velocity(params, stage1), np.zeros(mode_count)]))
    per_p1 = _initial_velocity_per_momentum(params, mode_count, reading)
    v = params.vehicle
    mu = v.front_wheel_mass_kg * per_p1[0] + v.rear_wheel_mass_kg * per_p1[1] + v.body_mass_kg * per_p1[2]
    if reading.eq16_pitch_momentum == "included":
        mu += v.body_pitch_inertia_kg_m2 * per_p1[3]  # as printed: kg m^2 rad/s added to kg m/s
    phi = params.bridge.distribution_coefficient
    p1 = phi * stage1.momentum_kg_m_s / (1.0 + phi * mu)
    return StageTwo(p1, p1 * per_p1)


def _initial_velocity_per_momentum(params, mode_count: int, reading: Reading) -> np.ndarray:
    """Initial velocities of all DOFs per unit p1, under the eq16_impact reading."""
    modal = modal_velocity_per_momentum(params, mode_count, reading.eq13_distribution)
    vehicle = np.zeros(4)
    if reading.eq16_impact == "plastic":
        front_deck, rear_deck = _deck_velocity_per_momentum(params, modal, reading)
        pitch_rate = (rear_deck - front_deck) / params.vehicle.axle_spacing_m
        body = front_deck + params.vehicle.front_axle_to_body_centre_m * pitch_rate
        vehicle = np.array([front_deck, rear_deck, body, pitch_rate])
    return np.concatenate([vehicle, modal])


def _deck_velocity_per_momentum(params, modal: np.ndarray, reading: Reading) -> tuple[float, float]:
    """Deck velocity per unit p1 under the (front, rear) wheel at t = 0 [1/kg]."""
    if reading.eq16_deck_velocity == "eq13_uniform":
        uniform = 1.0 / (params.bridge.mass_per_length_kg_m * params.bridge.span_m)
        return uniform, uniform
    span, count = params.bridge.span_m, len(modal)
    front = float(mode_shapes(params.front_axle_x_m, span, count) @ modal)
    rear = float(mode_shapes(params.rear_axle_x_m, span, count) @ modal)
    return front, rear
