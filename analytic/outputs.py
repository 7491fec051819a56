"""Outputs of the coupled system at a section x as affine functions of the state: y = R x + y0.

x = [u, u'] (system.py). Every output is a total (static + dynamic), in the shared
convention: deflection [m] down, sagging moment [N m] of the girder, tire forces [N]
(compression, 0 out of contact), tire compressions [m] (delta_i + b_i.u).

Deflection and moment, reading eq17_moment:
- "modal_sum" (Eq. 17): exact static response to the vehicle at rest + sum_n phi_n q_n
  (moment: EI sum_n phi_n'' q_n). Converges like 1/n (moment) near a load.
- "mode_acceleration": exact static response to the instantaneous tire forces P_i(t)
  + sum_n phi_n (q_n - sum_i dP_i phi_n(x_i) / k_n), dP_i = P_i - W_i, k_n the modal
  stiffness. The static part is exact for every mode count; the correction falls like
  1/n^4 (deflection) and 1/n^2 (moment) faster than the plain modal sum.
The girder carries phi P_i: its static deflection is that of EI under phi P_i, its
moment phi times the point-load moment; the modal terms are the equivalent beam's.
"""

from dataclasses import dataclass

import numpy as np

from .beam import mode_curvature_factors, mode_shapes, point_load_deflection_m, point_load_moment_Nm
from .system import VEHICLE_DOFS, CoupledSystem

OUTPUT_NAMES = ("deflection", "moment", "front_tire_force", "rear_tire_force",
                "front_tire_compression", "rear_tire_compression")
MONITOR_NAMES = ("front_tire_compression", "rear_tire_compression", "front_tire_linear_force",
                 "rear_tire_linear_force")
MOMENT_METHODS = ("modal_sum", "mode_acceleration")


@dataclass(frozen=True)
class AffineRows:
    """y = rows @ x + offsets for the named outputs."""

    names: tuple[str, ...]
    rows: np.ndarray
    offsets: np.ndarray

    def select(self, names) -> "AffineRows":
        index = [self.names.index(name) for name in names]
        return AffineRows(tuple(names), self.rows[index], self.offsets[index])


def stack(first: AffineRows, second: AffineRows) -> AffineRows:
    """The rows of first, then those of second."""
    return AffineRows(first.names + second.names, np.vstack([first.rows, second.rows]),
                      np.concatenate([first.offsets, second.offsets]))


def section_rows(params, system: CoupledSystem, x_m: float, in_contact: tuple[bool, bool],
                 method: str = "modal_sum") -> AffineRows:
    """The OUTPUT_NAMES at section x in one contact configuration."""
    if method not in MOMENT_METHODS:
        raise ValueError(f"moment method {method!r}: expected one of {MOMENT_METHODS}")
    b = params.bridge
    phi = b.distribution_coefficient
    n, count = system.size, system.mode_count
    shapes = _girder_row(n, mode_shapes(x_m, b.span_m, count))
    curvatures = _girder_row(n, b.bending_stiffness_Nm2 * mode_curvature_factors(x_m, b.span_m, count))
    forces = [tire_force(tire, touching, n) for tire, touching in zip(system.tires, in_contact)]
    positions = (params.front_axle_x_m, params.rear_axle_x_m)
    influence = {
        "deflection": [float(point_load_deflection_m(x_m, xi, phi, b.span_m, b.bending_stiffness_Nm2)) for xi in positions],
        "moment": [phi * float(point_load_moment_Nm(x_m, xi, 1.0, b.span_m)) for xi in positions],
    }
    girder = {"deflection": shapes, "moment": curvatures}
    rows, offsets = {}, {}
    for name in ("deflection", "moment"):
        if method == "modal_sum":
            rows[name] = np.concatenate([girder[name], np.zeros(n)])
            offsets[name] = sum(g * tire.static_load_N for g, tire in zip(influence[name], system.tires))
        else:
            rows[name], offsets[name] = _mode_acceleration(system, girder[name], influence[name], forces, positions, b)
    for tire_name, tire, (row, offset) in zip(("front", "rear"), system.tires, forces):
        rows[f"{tire_name}_tire_force"], offsets[f"{tire_name}_tire_force"] = row, offset
        rows[f"{tire_name}_tire_compression"] = np.concatenate([tire.compression, np.zeros(n)])
        offsets[f"{tire_name}_tire_compression"] = tire.static_compression_m
    return AffineRows(OUTPUT_NAMES, np.vstack([rows[k] for k in OUTPUT_NAMES]), np.array([offsets[k] for k in OUTPUT_NAMES]))


def acceleration_rows(params, system: CoupledSystem, x_m: float, configuration) -> AffineRows:
    """The girder's vertical acceleration at x [m/s^2], down positive: sum_n phi_n(x) q_n'', q'' from
    x' = A x + f of the configuration (the modes above the n-th are not in it: a sensor's band)."""
    n = system.size
    shape = _girder_row(n, mode_shapes(x_m, params.bridge.span_m, system.mode_count))
    rows = shape @ configuration.state_matrix[n:]
    return AffineRows(("acceleration",), rows[None, :], np.array([shape @ configuration.forcing[n:]]))


def monitor_rows(system: CoupledSystem, tire_names=None) -> AffineRows:
    """Tire compressions and linear forces W + k b.u + c b.u' (the same in every configuration): every tire's
    compression, then every tire's linear force, named MONITOR_NAMES for the girder's two tires or
    "<name>_compression", "<name>_linear_force" by tire_names (the deck's wheels).

    A tire is in contact while both are positive (the compression-only law).
    """
    n = system.size
    rows = [np.concatenate([t.compression, np.zeros(n)]) for t in system.tires]
    rows += [np.concatenate([t.stiffness_N_m * t.compression, t.damping_N_s_m * t.compression]) for t in system.tires]
    offsets = [t.static_compression_m for t in system.tires] + [t.static_load_N for t in system.tires]
    names = MONITOR_NAMES if tire_names is None else \
        tuple(f"{w}_compression" for w in tire_names) + tuple(f"{w}_linear_force" for w in tire_names)
    return AffineRows(names, np.vstack(rows), np.array(offsets))


def _girder_row(size: int, values: np.ndarray) -> np.ndarray:
    row = np.zeros(size)
    row[VEHICLE_DOFS:] = values
    return row


def tire_force(tire, touching: bool, size: int) -> tuple[np.ndarray, float]:
    """(row, offset) of a tire's force: W + k b.u + c b.u' in contact, 0 out of it."""
    if not touching:
        return np.zeros(2 * size), 0.0
    return np.concatenate([tire.stiffness_N_m * tire.compression, tire.damping_N_s_m * tire.compression]), tire.static_load_N


def _mode_acceleration(system, girder_row, influence, forces, positions, bridge):
    """Row and offset of: sum_i g(x, x_i) P_i + girder_row . (q - sum_i dP_i phi(x_i) / k)."""
    n = system.size
    row = np.concatenate([girder_row, np.zeros(n)])
    offset = 0.0
    for g, (force_row, force_offset), tire, x_i in zip(influence, forces, system.tires, positions):
        static_modes = mode_shapes(x_i, bridge.span_m, system.mode_count) / system.girder_modal_stiffness
        truncated = girder_row[VEHICLE_DOFS:] @ static_modes  # the modal sum's static response per unit force
        row = row + (g - truncated) * force_row
        offset += g * force_offset - truncated * (force_offset - tire.static_load_N)  # dP_i = P_i - W_i
    return row, offset
