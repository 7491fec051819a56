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


REACHED, NOT_REACHED, EXCEEDED_AT_REST = "reached", "not reached", "exceeded at rest"


@dataclass(frozen=True)
class LimitHeight:
    """The result of Eq. 18 for one model: a limit height, or why there is none.

    status: "reached" (height_m is h_lim); "not reached" (the moment stays below M_s up to
    searched_up_to_m); "exceeded at rest" (the vehicle standing still already exceeds M_s:
    no bump height is admissible). moment_slope_Nm_per_m: dM/dh at the limit (the secant
    in sqrt(h), where the method's moment is linear, through the two evaluations nearest
    the limit); height_per_percent_m: how far one per cent of the design moment moves
    h_lim, 0.01 M_s / (dM/dh). A flat moment curve makes h_lim ill-conditioned.
    """

    status: str
    design_moment_Nm: float
    searched_up_to_m: float
    evaluations: int
    height_m: float | None = None
    peak_moment_Nm: float | None = None
    bracket_m: tuple[float, float] | None = None
    moment_slope_Nm_per_m: float | None = None
    height_per_percent_m: float | None = None

    @property
    def reached(self) -> bool:
        return self.status == REACHED

    def text(self) -> str:
        if self.status == REACHED:
            return f"{100 * self.height_m:.1f} cm"
        if self.status == NOT_REACHED:
            return f"not reached up to h = {self.searched_up_to_m:.3g} m"
        return "exceeded at rest (no bump height is admissible)"

    def summary(self) -> dict:
        return {"status": self.status, "height_m": self.height_m, "text": self.text(),
                "design_moment_Nm": self.design_moment_Nm, "searched_up_to_m": self.searched_up_to_m,
                "moment_slope_Nm_per_m": self.moment_slope_Nm_per_m, "height_per_percent_m": self.height_per_percent_m,
                "evaluations": self.evaluations}


def limit_height(peak_moment_Nm, design_moment_Nm: float, tolerance_m: float = HEIGHT_TOLERANCE_M,
                 max_height_m: float = MAX_HEIGHT_M, guess_m: float | None = None) -> LimitHeight:
    """Solve peak_moment_Nm(h) = design_moment_Nm for h, to within tolerance_m.

    The bracket starts at h = 0 and doubles from FIRST_TRIAL_HEIGHT_M until the
    moment exceeds the design moment, the last trial at the highest admissible height
    (just below max_height_m, the axle spacing for a drop, and at most MAX_HEIGHT_M);
    then Brent's method in s = sqrt(h), in which the method's peak moment is linear
    (the drop momentum goes as sqrt(h)), so few evaluations are needed; any model's
    function works. The tolerance in s is set so that |h - h_root| <= tolerance_m / 2.
    A moment that is not reached, or exceeded already at rest, is a result (status).
    guess_m (e.g. another model's limit): the bracket is first tried at guess_m (1 +- GUESS_SPAN),
    which saves evaluations of a slow model; the root found is this model's own either way.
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
        return LimitHeight(EXCEEDED_AT_REST, design_moment_Nm, 0.0, len(moments), peak_moment_Nm=moment(0.0))
    if guess_m is not None and math.isfinite(guess_m) and 0 < guess_m < top:
        low, high = _bracket_near(excess, guess_m, top)
    while excess(high) < 0:
        if high >= top:
            return LimitHeight(NOT_REACHED, design_moment_Nm, top, len(moments), peak_moment_Nm=moment(top))
        low, high = high, min(2.0 * high, top)
    bracket = (low, high)
    root_tolerance = tolerance_m / (4.0 * math.sqrt(high))
    height = brentq(lambda s: excess(s * s), math.sqrt(low), math.sqrt(high), xtol=root_tolerance) ** 2
    slope = _secant_slope(moments, height)
    return LimitHeight(REACHED, design_moment_Nm, top, len(moments), height, moment(height), bracket, slope,
                       0.01 * design_moment_Nm / slope)


GUESS_SPAN = 0.05  # a guessed limit is bracketed by (1 -+ 5 %) of it first


def _bracket_near(excess, guess_m: float, top_m: float) -> tuple[float, float]:
    """(low, high) with excess(low) < 0 (low may be 0) and, unless high is still below the root, excess(high) >= 0."""
    high = min((1 + GUESS_SPAN) * guess_m, top_m)
    if excess(high) < 0:
        return high, min(2.0 * high, top_m)
    low = (1 - GUESS_SPAN) * guess_m
    return (low, high) if excess(low) < 0 else (0.0, low)


SLOPE_SPAN = 0.01  # the secant's points lie at least 1 % of h_lim from it (noise-free, yet local)


def _secant_slope(moments: dict, height: float) -> float:
    """dM/dh at `height`: (dM/ds) / (2 s), s = sqrt(h), dM/ds the secant through the nearest evaluation
    below and above h_lim at least SLOPE_SPAN h_lim away from it (else the two nearest such, or the two nearest)."""
    far = [h for h in moments if abs(h - height) >= SLOPE_SPAN * height]
    below, above = [h for h in far if h < height], [h for h in far if h > height]
    if below and above:
        a, b = max(below), min(above)
    else:
        pool = sorted(far if len(far) >= 2 else moments, key=lambda h: abs(h - height))
        a = pool[0]
        b = next(h for h in pool[1:] if math.sqrt(h) != math.sqrt(a))
    per_root = (moments[b] - moments[a]) / (math.sqrt(b) - math.sqrt(a))
    return per_root / (2.0 * math.sqrt(height))


def practical_limit_height_m(distribution_coefficient: float, coefficient_m: float) -> float:
    """Eq. 19: h_p = coefficient / phi_p [m] (the paper's coefficient is 5.8 cm: its slab file's [reference])."""
    if not 0 < distribution_coefficient <= 1:
        raise ValueError(f"distribution_coefficient = {distribution_coefficient!r}: expected a number in (0, 1]")
    return coefficient_m / distribution_coefficient
