"""The range of bump heights the models describe: the upper end of every limit-height search.

The rear axle stands on the obstacle h above the front axle's level, so the vehicle starts
pitched by theta = asin(h / a) (a: the axle spacing). The method's half-car is linear in
the pitch (sin(theta) = theta, cos(theta) = 1), and the engines start from the same
geometry; above the pitch where sin(theta) departs from theta by PITCH_LINEARITY, the
method is outside its own assumption and nothing guides or checks the engines. That
height, a sin(theta_max), is the default bound of every search; a user may lower it
(`--max-height`), never raise it. A design moment that no height up to the bound reaches
is the result "not reached up to h = X m" and no model is run beyond X.
"""

import math
from dataclasses import dataclass

from .errors import ParameterError

PITCH_LINEARITY = 0.01  # sin(theta) / theta >= 1 - 1 %


def pitch_where_sine_departs(linearity: float) -> float:
    """theta [rad] with sin(theta) / theta = 1 - linearity (0 < linearity < 1 - sin(1)), by Newton's method from
    the series' root sqrt(6 linearity); sin(theta) / theta falls monotonically on (0, pi)."""
    theta = math.sqrt(6.0 * linearity)
    for _ in range(50):
        value = math.sin(theta) / theta - (1.0 - linearity)
        step = value / ((theta * math.cos(theta) - math.sin(theta)) / theta**2)
        theta -= step
        if abs(step) <= 1e-15 * theta:
            return theta
    raise ArithmeticError(f"no pitch found where sin(theta) / theta = 1 - {linearity}")


SMALL_PITCH_RAD = pitch_where_sine_departs(PITCH_LINEARITY)  # 0.2452 rad


@dataclass(frozen=True)
class HeightBound:
    """The upper end of a limit-height search [m] and why it is there (a sentence for the report)."""

    height_m: float
    reason: str

    def summary(self) -> dict:
        return {"height_m": self.height_m, "reason": self.reason}


def pitch_bound_m(params) -> float:
    """a sin(theta_max) [m]: the largest h whose initial pitch keeps sin(theta) within 1 % of theta."""
    return params.vehicle.axle_spacing_m * math.sin(SMALL_PITCH_RAD)


def height_bound(params, max_height_m: float | None = None) -> HeightBound:
    """The models' bound, or the user's lower one (a ParameterError for one above it, zero or not finite)."""
    pitch = pitch_bound_m(params)
    reason = (f"the models' range: above it the vehicle's initial pitch asin(h / a) (a = "
              f"{params.vehicle.axle_spacing_m:g} m) exceeds {SMALL_PITCH_RAD:.3f} rad, where sin(theta) departs "
              f"from theta by {100 * PITCH_LINEARITY:g} % and the linear half-car no longer holds")
    if max_height_m is None:
        return HeightBound(pitch, reason)
    if isinstance(max_height_m, bool) or not isinstance(max_height_m, (int, float)) \
            or not math.isfinite(max_height_m) or not 0 < max_height_m <= pitch:
        raise ParameterError(f"--max-height {max_height_m!r} m: expected a height in (0, {pitch:.4g}] m (at most "
                             f"the models' range a sin({SMALL_PITCH_RAD:.3f} rad), the initial pitch where "
                             f"sin(theta) departs from theta by {100 * PITCH_LINEARITY:g} %)")
    return HeightBound(float(max_height_m), f"the given --max-height (the models' range ends at {pitch:.4g} m)")
