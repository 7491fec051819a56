"""The half-car of Eqs. 6-7, once for every analytic model (the drop's coupled system, the modal crossing).

Coordinates u = [y_t1, y_t2, y_b, theta]: the front and rear wheel, the body's mass centre (down positive) and
its pitch (positive when the rear goes down). A suspension's compression changes by u_b + arm theta - u_wheel,
arm = -r_1 at the front axle and +r_2 at the rear (r_i: axle to the body's mass centre).
"""

import numpy as np

VEHICLE_DOFS = 4
FRONT_WHEEL, REAR_WHEEL, BODY, PITCH = range(VEHICLE_DOFS)


def masses(vehicle) -> np.ndarray:
    """[m_t1, m_t2, m_b [kg], J [kg m^2]] on the diagonal of the vehicle's mass matrix."""
    v = vehicle
    return np.array([v.front_wheel_mass_kg, v.rear_wheel_mass_kg, v.body_mass_kg, v.body_pitch_inertia_kg_m2])


def suspensions(vehicle) -> list[tuple[np.ndarray, float, float]]:
    """[(b, k [N/m], c [N s/m])] of the front and the rear suspension: compression change b . u."""
    v = vehicle
    rows = []
    for wheel, arm, k, c in ((FRONT_WHEEL, -v.front_axle_to_body_centre_m, v.front_suspension_stiffness_N_m,
                              v.front_suspension_damping_N_s_m),
                             (REAR_WHEEL, v.rear_axle_to_body_centre_m, v.rear_suspension_stiffness_N_m,
                              v.rear_suspension_damping_N_s_m)):
        b = np.zeros(VEHICLE_DOFS)
        b[[BODY, PITCH, wheel]] = [1.0, arm, -1.0]
        rows.append((b, k, c))
    return rows


def suspension_matrices(vehicle) -> tuple[np.ndarray, np.ndarray]:
    """(K, C) of the two suspensions over the vehicle's coordinates: sum of k b b^T and c b b^T."""
    stiffness, damping = np.zeros((VEHICLE_DOFS, VEHICLE_DOFS)), np.zeros((VEHICLE_DOFS, VEHICLE_DOFS))
    for b, k, c in suspensions(vehicle):
        stiffness += k * np.outer(b, b)
        damping += c * np.outer(b, b)
    return stiffness, damping


def gravity_N(vehicle, gravity_m_s2: float) -> np.ndarray:
    """The weights [N] on the three translations (none on the pitch: the mass centre is the body's)."""
    return gravity_m_s2 * np.append(masses(vehicle)[:PITCH], 0.0)
