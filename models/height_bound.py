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

from scipy.optimize import brentq

from .errors import ParameterError

PITCH_LINEARITY = 0.01  # sin(theta) / theta >= 1 - 1 %
SMALL_PITCH_RAD = brentq(lambda theta: math.sin(theta) / theta - (1.0 - PITCH_LINEARITY), 1e-3, 1.0)  # 0.2452 rad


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
