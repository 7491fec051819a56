"""The limit bump height (Eq. 18) by bracketing root-finding, and Eq. 19's estimate.

Eq. 18: h_lim is the height at which the peak mid-span moment (static + dynamic,
Eq. 17) reaches the design moment M_s. Any model's peak-moment function can be
searched, so the engines use the same search as the method.
"""

import math
from dataclasses import dataclass

from scipy.optimize import brentq

HEIGHT_TOLERANCE_M = 1e-3
FIRST_TRIAL_HEIGHT_M = 0.05
MAX_HEIGHT_M = 5.0

# Eq. 19: h_p = 30 / phi_p * 0.215 * 90 % = 5.8 / phi_p (cm)
EQ19_COEFFICIENT_M = 0.058


@dataclass(frozen=True)
class LimitHeight:
    """h_lim [m], the peak moment reached there, the search's bracket, and its conditioning.

    moment_slope_Nm_per_m: dM/dh at the limit (the secant in sqrt(h), where the method's
    moment is linear, through the two evaluations nearest the limit); height_per_percent_m: how far one per cent of the design
    moment moves h_lim, 0.01 M_s / (dM/dh). A flat moment curve makes h_lim ill-conditioned.
    """

    height_m: float
    peak_moment_Nm: float
    design_moment_Nm: float
    bracket_m: tuple[float, float]
    evaluations: int
    moment_slope_Nm_per_m: float
    height_per_percent_m: float


def limit_height(peak_moment_Nm, design_moment_Nm: float, tolerance_m: float = HEIGHT_TOLERANCE_M,
                 max_height_m: float = MAX_HEIGHT_M) -> LimitHeight:
    """Solve peak_moment_Nm(h) = design_moment_Nm for h, to within tolerance_m.

    The bracket starts at h = 0 and doubles from FIRST_TRIAL_HEIGHT_M until the
    moment exceeds the design moment, the last trial at the highest admissible height
    (below max_height_m, the axle spacing for a drop, and MAX_HEIGHT_M); then Brent's
    method in s = sqrt(h), in which the method's peak moment is linear (the drop
    momentum goes as sqrt(h)), so few evaluations are needed; any model's function
    works. The tolerance in s is set so that |h - h_root| <= tolerance_m / 2.
    """
    if not math.isfinite(design_moment_Nm) or design_moment_Nm <= 0:
        raise ValueError(f"design_moment_Nm = {design_moment_Nm!r}: expected a finite moment > 0 N m")
    moments = {}  # h -> peak moment: Brent re-evaluates the bracket ends

    def moment(h):
        if h not in moments:
            moments[h] = peak_moment_Nm(h)
        return moments[h]

    def excess(h):
        return moment(h) - design_moment_Nm

    top = min(MAX_HEIGHT_M, max_height_m * (1.0 - 1e-9))
    low, high = 0.0, min(FIRST_TRIAL_HEIGHT_M, top)
    if excess(low) >= 0:
        raise ValueError(
            f"design_moment_Nm = {design_moment_Nm:.6g}: the static moment {moment(0.0):.6g} N m "
            "already reaches it at h = 0; no bump height is admissible"
        )
    while excess(high) < 0:
        if high >= top:
            raise ValueError(f"design_moment_Nm = {design_moment_Nm:.6g}: not reached for h up to {top:.4g} m")
        low, high = high, min(2.0 * high, top)
    bracket = (low, high)
    root_tolerance = tolerance_m / (4.0 * math.sqrt(high))
    height = brentq(lambda s: excess(s * s), math.sqrt(low), math.sqrt(high), xtol=root_tolerance) ** 2
    slope = _secant_slope(moments, height)
    return LimitHeight(height, moment(height), design_moment_Nm, bracket, len(moments), slope,
                       0.01 * design_moment_Nm / slope)


def _secant_slope(moments: dict, height: float) -> float:
    """dM/dh at `height`: (dM/ds) / (2 s), s = sqrt(h), dM/ds the secant through the two nearest evaluations."""
    a, b = sorted((h for h in moments if h != height), key=lambda h: abs(h - height))[:2]
    per_root = (moments[b] - moments[a]) / (math.sqrt(b) - math.sqrt(a))
    return per_root / (2.0 * math.sqrt(height))


def practical_limit_height_m(distribution_coefficient: float, coefficient_m: float = EQ19_COEFFICIENT_M) -> float:
    """Eq. 19: h_p = 5.8 / phi_p cm, i.e. coefficient_m / phi [m]."""
    if not 0 < distribution_coefficient <= 1:
        raise ValueError(f"distribution_coefficient = {distribution_coefficient!r}: expected a number in (0, 1]")
    return coefficient_m / distribution_coefficient
