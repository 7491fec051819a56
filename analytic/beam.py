"""Closed forms for the simply supported Euler-Bernoulli girder (x from the pin, y down).

Mode shapes phi_n(x) = sin(n pi x / l) (Eq. 3); the static state under point loads is
computed exactly, not from a truncated modal series (Eq. 17's y_j).
"""

import numpy as np


def mode_shapes(x_m, span_m: float, mode_count: int) -> np.ndarray:
    """phi_n(x) = sin(n pi x / l) for n = 1..mode_count; shape (..., mode_count)."""
    modes = np.arange(1, mode_count + 1)
    return np.sin(np.multiply.outer(np.asarray(x_m, float), modes) * np.pi / span_m)


def mode_curvature_factors(x_m, span_m: float, mode_count: int) -> np.ndarray:
    """-d^2 phi_n / dx^2 = (n pi / l)^2 sin(n pi x / l) [1/m^2].

    With y positive down, the sagging moment is M = -EI y'' = EI sum_n factor_n q_n.
    """
    wavenumbers = np.arange(1, mode_count + 1) * np.pi / span_m
    return mode_shapes(x_m, span_m, mode_count) * wavenumbers**2


def point_load_deflection_m(x_m, load_x_m: float, load_N: float, span_m: float, bending_stiffness_Nm2: float):
    """Deflection (down) of a simply supported beam under a downward point load.

    y(x) = P b x (l^2 - b^2 - x^2) / (6 l EI) for x <= xi, b = l - xi, and the
    mirror image for x > xi (Roark's, simply supported beam, intermediate load).
    """
    x = np.asarray(x_m, float)
    left = _left_side_deflection(x, load_x_m, span_m)
    right = _left_side_deflection(span_m - x, span_m - load_x_m, span_m)
    shape = np.where(x <= load_x_m, left, right)
    return load_N * shape / (6.0 * span_m * bending_stiffness_Nm2)


def _left_side_deflection(x, load_x_m, span_m):
    b = span_m - load_x_m
    return b * x * (span_m**2 - b**2 - x**2)


def point_load_moment_Nm(x_m, load_x_m: float, load_N: float, span_m: float):
    """Sagging moment of a simply supported beam under a point load (exact).

    M(x) = P (l - xi) x / l for x <= xi, P xi (l - x) / l for x > xi.
    """
    x = np.asarray(x_m, float)
    left = load_N * (span_m - load_x_m) * x / span_m
    right = load_N * load_x_m * (span_m - x) / span_m
    return np.where(x <= load_x_m, left, right)


def static_state(x_m, loads, span_m: float, bending_stiffness_Nm2: float):
    """(deflection [m], moment [N m]) at x under [(position, load), ...] point loads."""
    deflection = sum(point_load_deflection_m(x_m, xi, p, span_m, bending_stiffness_Nm2) for xi, p in loads)
    moment = sum(point_load_moment_Nm(x_m, xi, p, span_m) for xi, p in loads)
    return deflection, moment
