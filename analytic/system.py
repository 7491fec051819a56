"""Stage III: the linear vehicle-girder system M u'' + C u' + K u = 0 (Eqs. 1-8).

u = [y_t1, y_t2, y_b, theta, q_1 .. q_n], measured from the static equilibrium,
all displacements positive downward, theta positive when the rear goes down
(see stages.py). Tire forces use the spring form of Eq. 2 (audit point 6):
P_i = W_i + k_ai b_i.u + c_ai b_i.u', compression positive, b_i.u the change of the
tire's compression from its static value delta_i = W_i / k_ai.

A tire out of contact (compression-only reading, or the fall of stage I) carries no
force: its spring leaves K and C, and its static load W_i, which the static
equilibrium balanced, acts as a constant generalised force W_i b_i (the wheel loses
its support, the deck the wheel's load). Each contact configuration is linear
time-invariant: x' = A x + f, x = [u, u'] (see `configuration`).

The distribution coefficient phi: the girder carries phi P_i while the vehicle rides
on the girder's deflection (Eq. 2, Eq. 8's A_n..D_n). Dividing the girder's modal
equations (Eq. 5) by phi gives the same motion as a beam of mass m/phi and stiffness
EI/phi carrying the full P_i, which makes M, C, K symmetric; the girder's moment is
EI y'' either way.
"""

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from .beam import mode_shapes
from .half_car import FRONT_WHEEL, REAR_WHEEL, VEHICLE_DOFS, masses, suspensions
from .readings import Reading


BOTH_IN_CONTACT = (True, True)
RIGID_TOLERANCE = 1e-9  # a mode with omega^2 below this fraction of the largest is rigid (round-off ~1e-16)


@dataclass(frozen=True)
class Spring:
    """A linear spring-damper whose compression changes by b . u [m] from its static value."""

    stiffness_N_m: float
    damping_N_s_m: float
    compression: np.ndarray
    static_load_N: float = 0.0  # W, carried in the static equilibrium (tires)

    @property
    def static_compression_m(self) -> float:
        return self.static_load_N / self.stiffness_N_m


@dataclass(frozen=True)
class Configuration:
    """One contact configuration (front, rear in contact): x' = A x + f.

    rigid_modes: displacement shapes N (columns) with K N = 0 and C N = 0, e.g. the
    vehicle pitching about its front axle while the rear wheel is in the air.
    """

    in_contact: tuple[bool, ...]
    state_matrix: np.ndarray
    forcing: np.ndarray
    rigid_modes: np.ndarray


@dataclass(frozen=True)
class CoupledSystem:
    """Matrices of Eq. 8 (every tire in contact) and the springs that make them.

    tires: the front and the rear tire (the deck's four wheels, front pair first: analytic/deck.py); the
    mass matrix is diagonal (the vehicle's masses, the girder's or the deck's modal masses).
    """

    mass: np.ndarray
    damping: np.ndarray
    stiffness: np.ndarray
    tires: tuple[Spring, ...]
    mode_count: int
    girder_modal_stiffness: np.ndarray  # k_n = omega_n^2 s_n / phi of the equivalent beam [N/m]

    @property
    def size(self) -> int:
        return self.mass.shape[0]

    @property
    def front_tire(self) -> Spring:
        return self.tires[0]

    @property
    def rear_tire(self) -> Spring:
        return self.tires[-1]

    def state_matrix(self) -> np.ndarray:
        """A of x' = A x, x = [u, u'], every tire in contact."""
        return self.configuration((True,) * len(self.tires)).state_matrix

    def configuration(self, in_contact: tuple[bool, ...]) -> Configuration:
        """A and f with the tires out of contact removed: K - k b b^T, C - c b b^T, f_u = W b."""
        stiffness, damping = self.stiffness.copy(), self.damping.copy()
        force = np.zeros(self.size)
        for tire, touching in zip(self.tires, in_contact):
            if not touching:
                b = tire.compression
                stiffness -= tire.stiffness_N_m * np.outer(b, b)
                damping -= tire.damping_N_s_m * np.outer(b, b)
                force += tire.static_load_N * b
        n = self.size
        inverse_mass = 1.0 / np.diag(self.mass)
        state_matrix = np.block([
            [np.zeros((n, n)), np.eye(n)],
            [-inverse_mass[:, None] * stiffness, -inverse_mass[:, None] * damping],
        ])
        return Configuration(tuple(in_contact), state_matrix, np.concatenate([np.zeros(n), inverse_mass * force]),
                             _rigid_modes(self.mass, stiffness, damping))

    def energy_J(self, state: np.ndarray, in_contact: tuple[bool, ...]) -> float:
        """Mechanical energy of the linear system, up to a constant, conserved without damping:

        E = 1/2 u'^T M u' + 1/2 u^T K_0 u + sum_(in contact) 1/2 k_i (delta_i + b_i.u)^2 - sum_i W_i b_i.u,
        K_0 = K without the tires. A tire touching the deck with zero compression adds nothing,
        so E is continuous at a landing.
        """
        n = self.size
        u, velocity = state[:n], state[n:]
        base = self.stiffness - sum(t.stiffness_N_m * np.outer(t.compression, t.compression) for t in self.tires)
        energy = 0.5 * velocity @ self.mass @ velocity + 0.5 * u @ base @ u
        for tire, touching in zip(self.tires, in_contact):
            stretch = tire.compression @ u
            energy -= tire.static_load_N * stretch
            if touching:
                energy += 0.5 * tire.stiffness_N_m * (tire.static_compression_m + stretch) ** 2
        return float(energy)

    def kinetic_energy_J(self, state: np.ndarray) -> tuple[float, float]:
        """(vehicle, girder) kinetic energy 1/2 u'^T M u' [J] (the girder's in the equivalent beam m/phi)."""
        n = self.size
        velocity = state[n:]
        per_dof = 0.5 * np.diag(self.mass) * velocity**2
        return float(per_dof[:VEHICLE_DOFS].sum()), float(per_dof[VEHICLE_DOFS:].sum())


def _rigid_modes(mass, stiffness, damping) -> np.ndarray:
    """Columns N with K N = 0 (omega^2 below RIGID_TOLERANCE of the largest) and C N = 0.

    If a zero-stiffness mode were damped (C N != 0) it would not be a free rigid motion:
    none is returned and the solver falls back to the matrix exponential.
    """
    squares, shapes = scipy.linalg.eigh(stiffness, mass)
    rigid = shapes[:, np.abs(squares) < RIGID_TOLERANCE * np.max(np.abs(squares))]
    if rigid.shape[1] and np.linalg.norm(damping @ rigid) > RIGID_TOLERANCE * np.linalg.norm(damping) * np.linalg.norm(rigid):
        return np.zeros((mass.shape[0], 0))
    return rigid


def coupled_system(params, mode_count: int, reading: Reading) -> CoupledSystem:
    """Assemble M, C, K for the vehicle on the girder with mode_count modes."""
    if mode_count < 1:
        raise ValueError(f"mode_count = {mode_count}: expected an integer >= 1")
    springs = _vehicle_springs(params, mode_count)
    size = VEHICLE_DOFS + mode_count
    stiffness = sum(s.stiffness_N_m * np.outer(s.compression, s.compression) for s in springs)
    damping = sum(s.damping_N_s_m * np.outer(s.compression, s.compression) for s in springs)
    modal_mass, modal_damping, modal_stiffness = _girder_modal_terms(params, mode_count, reading)
    mass = np.diag(np.concatenate([masses(params.vehicle), modal_mass]))
    girder = slice(VEHICLE_DOFS, size)
    stiffness[girder, girder] += np.diag(modal_stiffness)
    damping[girder, girder] += np.diag(modal_damping)
    return CoupledSystem(mass, damping, stiffness, (springs[0], springs[1]), mode_count, modal_stiffness)


def _girder_modal_terms(params, mode_count: int, reading: Reading):
    """(mass, damping, stiffness) of Eq. 5 per mode, divided by phi.

    s_n = m l / 2; stiffness omega_n^2 s_n; damping 2 beta s_n with beta = zeta omega_1
    (mass_proportional, Eq. 4 as printed) or 2 zeta omega_n s_n (uniform_modal).
    """
    b = params.bridge
    phi = b.distribution_coefficient
    omegas = np.array([b.natural_frequency_rad_s(n) for n in range(1, mode_count + 1)])
    modal_mass = np.full(mode_count, b.mass_per_length_kg_m * b.span_m / 2.0)
    if reading.eq5_damping == "mass_proportional":
        decay_rates = np.full(mode_count, b.damping_ratio * omegas[0])
    else:
        decay_rates = b.damping_ratio * omegas
    return modal_mass / phi, 2.0 * decay_rates * modal_mass / phi, omegas**2 * modal_mass / phi


def _vehicle_springs(params, mode_count: int) -> list[Spring]:
    """[front tire, rear tire, front suspension, rear suspension] (Eqs. 6-7)."""
    v = params.vehicle
    span = params.bridge.span_m
    size = VEHICLE_DOFS + mode_count
    front_load, rear_load = params.static_axle_loads_N()

    def tire(wheel, x_m):
        b = np.zeros(size)
        b[wheel] = 1.0
        b[VEHICLE_DOFS:] = -mode_shapes(x_m, span, mode_count)
        return b

    def suspension(row):
        b = np.zeros(size)
        b[:VEHICLE_DOFS] = row
        return b

    return [
        Spring(v.front_tire_stiffness_N_m, v.front_tire_damping_N_s_m, tire(FRONT_WHEEL, params.front_axle_x_m), front_load),
        Spring(v.rear_tire_stiffness_N_m, v.rear_tire_damping_N_s_m, tire(REAR_WHEEL, params.rear_axle_x_m), rear_load),
        *(Spring(k, c, suspension(row)) for row, k, c in suspensions(v)),
    ]
