"""Stage III: the linear vehicle-girder system M u'' + C u' + K u = 0 (Eqs. 1-8).

u = [y_t1, y_t2, y_b, theta, q_1 .. q_n], measured from the static equilibrium,
all displacements positive downward, theta positive when the rear goes down
(see stages.py). Tire forces use the spring form of Eq. 2 (audit point 6):
P_i = k_ai (y_ti - y_i) + c_ai (dy_ti - dy_i), compression positive.

The distribution coefficient phi: the girder carries phi P_i while the vehicle rides
on the girder's deflection (Eq. 2, Eq. 8's A_n..D_n). Dividing the girder's modal
equations (Eq. 5) by phi gives the same motion as a beam of mass m/phi and stiffness
EI/phi carrying the full P_i, which makes M, C, K symmetric; the girder's moment is
EI y'' either way.
"""

from dataclasses import dataclass

import numpy as np

from .beam import mode_curvature_factors, mode_shapes
from .readings import Reading

VEHICLE_DOFS = 4
FRONT_WHEEL, REAR_WHEEL, BODY, PITCH = range(VEHICLE_DOFS)


@dataclass(frozen=True)
class Spring:
    """A linear spring-damper whose compression is b . u [m]."""

    stiffness_N_m: float
    damping_N_s_m: float
    compression: np.ndarray


@dataclass(frozen=True)
class CoupledSystem:
    """Matrices of Eq. 8 and the springs that make them."""

    mass: np.ndarray
    damping: np.ndarray
    stiffness: np.ndarray
    front_tire: Spring
    rear_tire: Spring
    mode_count: int

    @property
    def size(self) -> int:
        return self.mass.shape[0]

    def state_matrix(self) -> np.ndarray:
        """A of x' = A x, x = [u, u']."""
        n = self.size
        inverse_mass = np.diag(1.0 / np.diag(self.mass))
        return np.block([
            [np.zeros((n, n)), np.eye(n)],
            [-inverse_mass @ self.stiffness, -inverse_mass @ self.damping],
        ])


def coupled_system(params, mode_count: int, reading: Reading) -> CoupledSystem:
    """Assemble M, C, K for the vehicle on the girder with mode_count modes."""
    if mode_count < 1:
        raise ValueError(f"mode_count = {mode_count}: expected an integer >= 1")
    springs = _vehicle_springs(params, mode_count)
    size = VEHICLE_DOFS + mode_count
    stiffness = sum(s.stiffness_N_m * np.outer(s.compression, s.compression) for s in springs)
    damping = sum(s.damping_N_s_m * np.outer(s.compression, s.compression) for s in springs)
    modal_mass, modal_damping, modal_stiffness = _girder_modal_terms(params, mode_count, reading)
    v = params.vehicle
    mass = np.diag(np.concatenate([
        [v.front_wheel_mass_kg, v.rear_wheel_mass_kg, v.body_mass_kg, v.body_pitch_inertia_kg_m2],
        modal_mass,
    ]))
    girder = slice(VEHICLE_DOFS, size)
    stiffness[girder, girder] += np.diag(modal_stiffness)
    damping[girder, girder] += np.diag(modal_damping)
    return CoupledSystem(mass, damping, stiffness, springs[0], springs[1], mode_count)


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

    def tire(wheel, x_m):
        b = np.zeros(size)
        b[wheel] = 1.0
        b[VEHICLE_DOFS:] = -mode_shapes(x_m, span, mode_count)
        return b

    def suspension(wheel, pitch_arm_m):
        b = np.zeros(size)
        b[[BODY, PITCH, wheel]] = [1.0, pitch_arm_m, -1.0]
        return b

    return [
        Spring(v.front_tire_stiffness_N_m, v.front_tire_damping_N_s_m, tire(FRONT_WHEEL, params.front_axle_x_m)),
        Spring(v.rear_tire_stiffness_N_m, v.rear_tire_damping_N_s_m, tire(REAR_WHEEL, params.rear_axle_x_m)),
        Spring(v.front_suspension_stiffness_N_m, v.front_suspension_damping_N_s_m,
               suspension(FRONT_WHEEL, -v.front_axle_to_body_centre_m)),
        Spring(v.rear_suspension_stiffness_N_m, v.rear_suspension_damping_N_s_m,
               suspension(REAR_WHEEL, v.rear_axle_to_body_centre_m)),
    ]


def output_rows(params, system: CoupledSystem, x_m: float) -> dict[str, np.ndarray]:
    """Rows r with output = r . [u, u'] for the dynamic parts at section x.

    deflection [m] (down), moment [N m] (sagging, girder's EI), tire forces [N],
    tire compressions [m].
    """
    b = params.bridge
    n = system.mode_count
    zeros = np.zeros(system.size)
    girder = np.zeros(system.size)
    girder[VEHICLE_DOFS:] = mode_shapes(x_m, b.span_m, n)
    curvature = np.zeros(system.size)
    curvature[VEHICLE_DOFS:] = b.bending_stiffness_Nm2 * mode_curvature_factors(x_m, b.span_m, n)

    def spring_row(s: Spring):
        return np.concatenate([s.stiffness_N_m * s.compression, s.damping_N_s_m * s.compression])

    return {
        "deflection": np.concatenate([girder, zeros]),
        "moment": np.concatenate([curvature, zeros]),
        "front_tire_force": spring_row(system.front_tire),
        "rear_tire_force": spring_row(system.rear_tire),
        "front_tire_compression": np.concatenate([system.front_tire.compression, zeros]),
        "rear_tire_compression": np.concatenate([system.rear_tire.compression, zeros]),
    }
