"""The limit bump height (Eq. 18): the first height that reaches the design moment; Eq. 19's estimate.

h_lim = inf { h >= 0 : M(h) >= M_s }, M(h) the peak mid-span moment (static + dynamic, Eq. 17)
of a drop from h. M(h) is not monotonic in h (which landing or lift-off meets which phase of
the girder's vibration changes with h; physics.md point 19), so no root is sought on the
assumption that it is: every model's M(h) is sampled from h = 0 to the search bound
(models/height_bound.py), every crossing of M_s is located to HEIGHT_TOLERANCE_M, and the
result lists every interval where M(h) >= M_s, the first crossing being the limit.

Two ways to place the samples, one search (`limit_height`):

* **Scan** (a fast model: a reading of the method, milliseconds per height). Base samples
  from h = 0: BASE_ROOT_POINTS + 1 heights uniform in s = sqrt(h) near h = 0 (where the drop
  momentum, going as sqrt(h), makes dM/dh steepest) until their spacing reaches BASE_STEP_M,
  then steps of BASE_STEP_M (2 cm), longer only where the slope of the last two samples
  would need more than SLOPE_SAFETY steps to cover the margin |M - M_s| (at most
  MAX_STEP_M). Then every pair of neighbouring samples on the same side of M_s is
  certified by the chord bound: with K = CURVATURE_SAFETY x the largest |d2M/ds2| of the
  three-point stencils that touch the pair, M between them stays within K ds^2 / 8 of the
  chord, so a pair whose bound reaches M_s is halved, down to pairs HEIGHT_TOLERANCE_M
  apart. The second differences include the sample-to-sample roughness of M(h) (the
  few-mm wiggles that a change of which wheel meets which phase of the girder's vibration
  makes), so a rise above M_s between two samples is missed only where M(h) bends more than
  CURVATURE_SAFETY times as sharply as it does on the neighbouring samples, on a scale
  finer than the step with no trace on them (2 cm near M_s; a longer step only where M(h)
  would have to rise SLOPE_SAFETY times as steeply as it does to reach M_s within it).
* **Guided** (a slow model, an engine: a guide, the fast model, says where to look). The
  engine runs at h = 0, at CHECK_FRACTIONS of the guide's first crossing (of the bound when
  the guide does not reach M_s, and at the bound itself), and at each guide crossing
  (1 -+ CROSSING_SPAN). Below the engine's own first crossing, every local maximum of the
  guide's scan that comes within the near-miss margin of M_s (MIN_NEAR_MISS of M_s, or
  NEAR_SAFETY x the largest engine-guide difference measured at the engine's samples, if
  larger) is run by the engine too: that is where a crossing of the engine could hide.
  Beyond its first crossing the engine locates the crossings the guide has (its intervals);
  it looks for no others there.

In both, a pair that straddles M_s holds a crossing, located by the Illinois (modified
regula falsi) method in s until the bracket is HEIGHT_TOLERANCE_M wide. The limit reported
is the bracket's lower end (the largest height known to stay below M_s; the true crossing
lies at most HEIGHT_TOLERANCE_M above), an interval's end its bracket's upper end.
"""

import math
from dataclasses import dataclass, field

import numpy as np

from models.height_bound import HeightBound

HEIGHT_TOLERANCE_M = 1e-3
BASE_STEP_M = 0.02         # the scan's base step: 2 cm of h wherever M(h) may come near M_s ...
MAX_STEP_M = 0.10          # ... up to 10 cm where the local slope keeps it far away
SLOPE_SAFETY = 2.0         # a step's linear extrapolation covers at most half the margin |M - M_s|
BASE_ROOT_POINTS = 16      # below the first 2 cm step: heights uniform in sqrt(h), where dM/dh is steepest
CURVATURE_SAFETY = 3.0     # K = 3 x the sharpest neighbouring curvature
CHECK_FRACTIONS = (0.25, 0.5, 0.75)
CROSSING_SPAN = 0.03       # an engine brackets the guide's crossing c by c (1 -+ 3 %) first
MIN_NEAR_MISS = 0.02       # a guide within 2 % of M_s is always checked by the engine
NEAR_SAFETY = 3.0          # ... and within 3 x the engine-guide difference measured so far
MAX_EVALUATIONS = 400      # a search needing more is an error (a curve too rough to certify)

REACHED, NOT_REACHED, EXCEEDED_AT_REST = "reached", "not reached", "exceeded at rest"


@dataclass(frozen=True)
class LimitHeight:
    """The result of Eq. 18 for one model: the first crossing, every crossing and interval, or why there is none.

    status: "reached" (height_m is h_lim, the first crossing); "not reached" (M stays below M_s up to
    searched_up_to_m, the bound); "exceeded at rest" (the vehicle standing still already exceeds M_s).
    crossings_m: every height where M(h) - M_s changes sign, in order; exceeded_m: every interval
    [start, end] where M(h) >= M_s (end None: up to the bound). largest_ratio_below: the largest
    M / M_s of the model's own evaluations below h_lim (below the bound when not reached), from
    evaluations_below of them. moment_slope_Nm_per_m: dM/dh at the limit (the secant in sqrt(h) through
    the nearest evaluations at least 1 % of h_lim away); height_per_percent_m: 0.01 M_s / (dM/dh).
    samples: every (h, M) evaluated, in order of h (kept out of summary()).
    """

    status: str
    design_moment_Nm: float
    searched_up_to_m: float
    bound_reason: str
    evaluations: int
    height_m: float | None = None
    peak_moment_Nm: float | None = None
    crossings_m: tuple = ()
    exceeded_m: tuple = ()
    largest_ratio_below: float | None = None
    evaluations_below: int = 0
    guided_by: str | None = None
    moment_slope_Nm_per_m: float | None = None
    height_per_percent_m: float | None = None
    samples: tuple = field(default=(), repr=False, compare=False)

    @property
    def reached(self) -> bool:
        return self.status == REACHED

    @property
    def non_monotonic(self) -> bool:
        """M(h) falls back below M_s inside the bound: more than one crossing (or a dip after one at rest)."""
        return any(end is not None for _, end in self.exceeded_m)

    def text(self) -> str:
        if self.status == REACHED:
            return f"{100 * self.height_m:.1f} cm"
        if self.status == NOT_REACHED:
            return f"not reached up to h = {self.searched_up_to_m:.3g} m"
        return "exceeded at rest (no bump height is admissible)"

    def intervals_text(self) -> str:
        """'M_s is exceeded for 10.3-16.2 cm and above 22.5 cm' (or 'M_s is not exceeded up to h = X m')."""
        if not self.exceeded_m:
            return f"M_s is not exceeded up to h = {self.searched_up_to_m:.3g} m"
        parts = [f"above {100 * start:.1f} cm" if end is None else f"for {100 * start:.1f}-{100 * end:.1f} cm"
                 for start, end in self.exceeded_m]
        text = "M_s is exceeded " + (", ".join(parts[:-1]) + " and " + parts[-1] if len(parts) > 1 else parts[0])
        if self.exceeded_m[-1][1] is None:
            text += f" (to the bound {100 * self.searched_up_to_m:.1f} cm)"
        return text

    def summary(self) -> dict:
        return {"status": self.status, "height_m": self.height_m, "text": self.text(),
                "design_moment_Nm": self.design_moment_Nm, "searched_up_to_m": self.searched_up_to_m,
                "bound_reason": self.bound_reason, "crossings_m": list(self.crossings_m),
                "exceeded_intervals_m": [list(i) for i in self.exceeded_m], "intervals_text": self.intervals_text(),
                "non_monotonic": self.non_monotonic, "largest_ratio_below": self.largest_ratio_below,
                "evaluations_below": self.evaluations_below, "guided_by": self.guided_by,
                "moment_slope_Nm_per_m": self.moment_slope_Nm_per_m, "height_per_percent_m": self.height_per_percent_m,
                "evaluations": self.evaluations}


@dataclass(frozen=True)
class Guide:
    """A fast model that tells a slow one where to look: its peak-moment function and its own scan."""

    name: str
    peak_moment_Nm: object
    scan: LimitHeight


def limit_height(peak_moment_Nm, design_moment_Nm: float, bound: HeightBound, guide: Guide | None = None,
                 tolerance_m: float = HEIGHT_TOLERANCE_M) -> LimitHeight:
    """The first crossing of M_s by peak_moment_Nm(h) on [0, bound], every crossing and interval (module doc).

    Without a guide the curve is scanned and certified by its curvature; with one, sampled where the guide
    says and certified by the guide's margin. A non-finite moment is an error naming the height.
    """
    if not math.isfinite(design_moment_Nm) or design_moment_Nm <= 0:
        raise ValueError(f"design_moment_Nm = {design_moment_Nm!r}: expected a finite moment > 0 N m")
    search = _Search(peak_moment_Nm, design_moment_Nm, bound.height_m, tolerance_m)
    if guide is None:
        search.march()
        refine = search.curvature_probes
    else:
        guided = _Guided(search, guide)
        search.evaluate(guided.first_probes())
        refine = guided.probes
    while True:
        new = refine()
        if not new:
            new = search.locate_crossings()
        if not new:
            return search.result(bound.reason, guide.name if guide else None)
        search.evaluate(new)


class _Search:
    """The samples of one model's M(h), and what they say about M_s."""

    def __init__(self, moment, design_Nm: float, top_m: float, tolerance_m: float):
        self.moment, self.design, self.top, self.tolerance = moment, design_Nm, top_m, tolerance_m
        self.values = {}

    def evaluate(self, heights) -> None:
        for h in heights:
            h = min(max(float(h), 0.0), self.top)
            if h in self.values:
                continue
            if len(self.values) >= MAX_EVALUATIONS:
                raise ValueError(f"limit search: more than {MAX_EVALUATIONS} evaluations without certifying M(h) "
                                 f"against M_s = {self.design:.6g} N m (a curve too rough to search)")
            value = float(self.moment(h))
            if not math.isfinite(value):
                raise ValueError(f"limit search: the peak moment at h = {h:.6g} m is {value} (not finite)")
            self.values[h] = value

    def march(self) -> None:
        """The scan's base samples: BASE_ROOT_POINTS + 1 uniform in sqrt(h) up to where their spacing reaches
        BASE_STEP_M, then steps of BASE_STEP_M, longer (up to MAX_STEP_M) where the slope of the last two samples
        would cover less than 1 / SLOPE_SAFETY of the margin to M_s."""
        root = np.linspace(0.0, math.sqrt(self.top), BASE_ROOT_POINTS + 1) ** 2
        spacing = np.diff(root, prepend=0.0)
        self.evaluate(root[(spacing <= BASE_STEP_M) & (root < self.top)])
        while True:
            heights, moments = self.sorted()
            if heights[-1] >= self.top:
                return
            step = BASE_STEP_M
            if len(heights) >= 2:
                slope = abs(moments[-1] - moments[-2]) / (heights[-1] - heights[-2])
                margin = abs(moments[-1] - self.design)
                step = min(MAX_STEP_M, max(BASE_STEP_M, margin / (SLOPE_SAFETY * slope) if slope > 0 else MAX_STEP_M))
            self.evaluate([min(heights[-1] + step, self.top)])

    def sorted(self) -> tuple[np.ndarray, np.ndarray]:
        heights = np.array(sorted(self.values))
        return heights, np.array([self.values[h] for h in heights])

    def curvature_probes(self) -> list[float]:
        """Midpoints (in s) of the same-side pairs whose chord bound K ds^2 / 8 reaches M_s."""
        heights, moments = self.sorted()
        s, excess = np.sqrt(heights), moments - self.design
        curvature = _second_differences(s, moments)
        probes = []
        for i in range(len(s) - 1):
            if heights[i + 1] - heights[i] <= self.tolerance or (excess[i] < 0) != (excess[i + 1] < 0):
                continue
            around = curvature[max(i - 1, 0):i + 1]
            reach = CURVATURE_SAFETY * (np.max(around) if around.size else 0.0) * (s[i + 1] - s[i]) ** 2 / 8
            if min(abs(excess[i]), abs(excess[i + 1])) <= reach:
                probes.append((0.5 * (s[i] + s[i + 1])) ** 2)
        return probes

    def locate_crossings(self) -> list[float]:
        """Run the Illinois method on every straddling pair wider than the tolerance; the heights it evaluated."""
        heights, moments = self.sorted()
        before = set(self.values)
        for i in range(len(heights) - 1):
            below = (moments[i] < self.design, moments[i + 1] < self.design)
            if below[0] != below[1] and heights[i + 1] - heights[i] > self.tolerance:
                self._illinois(heights[i], heights[i + 1])
        return [h for h in self.values if h not in before]

    def _illinois(self, low_m: float, high_m: float) -> None:
        """Shrink the straddling pair (low_m, high_m) to the tolerance by the Illinois method in s = sqrt(h)."""
        a, b = math.sqrt(low_m), math.sqrt(high_m)
        fa, fb = self.values[low_m] - self.design, self.values[high_m] - self.design
        side = 0
        while b * b - a * a > self.tolerance:
            c = b - fb * (b - a) / (fb - fa) if fb != fa else 0.5 * (a + b)
            c = min(max(c, a + 0.01 * (b - a)), b - 0.01 * (b - a))
            if (c * c - a * a) < 0.5 * self.tolerance or (b * b - c * c) < 0.5 * self.tolerance:
                c = 0.5 * (a + b)  # close to an end: bisect, so that the bracket surely shrinks
            self.evaluate([c * c])
            fc = self.values[c * c] - self.design
            if (fc < 0) == (fa < 0):
                a, fa = c, fc
                fb = 0.5 * fb if side == -1 else fb
                side = -1
            else:
                b, fb = c, fc
                fa = 0.5 * fa if side == 1 else fa
                side = 1

    def result(self, bound_reason: str, guided_by: str | None) -> LimitHeight:
        heights, moments = self.sorted()
        above = moments >= self.design
        crossings, intervals, start = [], [], 0.0 if above[0] else None
        for i in range(len(heights) - 1):
            if above[i] == above[i + 1]:
                continue
            if above[i + 1]:
                start = float(heights[i])                 # the last height known below M_s
                crossings.append(start)
            else:
                crossings.append(float(heights[i + 1]))   # the first height known below again
                intervals.append((start, float(heights[i + 1])))
                start = None
        if start is not None:
            intervals.append((start, None))
        common = dict(design_moment_Nm=self.design, searched_up_to_m=self.top, bound_reason=bound_reason,
                      evaluations=len(heights), crossings_m=tuple(crossings), exceeded_m=tuple(intervals),
                      guided_by=guided_by, samples=tuple(zip(heights.tolist(), moments.tolist())))
        if above[0]:
            return LimitHeight(EXCEEDED_AT_REST, peak_moment_Nm=float(moments[0]), **common)
        if not crossings:
            return LimitHeight(NOT_REACHED, peak_moment_Nm=float(moments[-1]), largest_ratio_below=float(
                np.max(moments) / self.design), evaluations_below=len(heights), **common)
        limit = crossings[0]
        below = heights <= limit
        slope = _secant_slope(self.values, limit)
        return LimitHeight(REACHED, height_m=limit, peak_moment_Nm=self.values[limit],
                           largest_ratio_below=float(np.max(moments[below]) / self.design),
                           evaluations_below=int(np.sum(below)), moment_slope_Nm_per_m=slope,
                           height_per_percent_m=0.01 * self.design / slope if slope > 0 else None, **common)


class _Guided:
    """Where a slow model runs, from a fast model's scan, and when the slow model's samples are certified."""

    def __init__(self, search: _Search, guide: Guide):
        self.search, self.guide = search, guide
        self.guide_values = {h: m for h, m in guide.scan.samples}
        self.guide_peaks = _local_maxima(guide.scan.samples)

    def first_probes(self) -> list[float]:
        scan, top = self.guide.scan, self.search.top
        reference = scan.height_m if scan.reached else top
        probes = [0.0, *(f * reference for f in CHECK_FRACTIONS)]
        probes += [c * (1 + sign * CROSSING_SPAN) for c in scan.crossings_m for sign in (-1, 1)]
        return probes + ([] if scan.reached else [top])

    def _guide_at(self, h: float) -> float:
        if h not in self.guide_values:
            self.guide_values[h] = float(self.guide.peak_moment_Nm(h))
        return self.guide_values[h]

    def near_miss(self) -> float:
        """The margin (a fraction of M_s) within which the guide's curve must be checked by this model."""
        differences = [abs(m / self._guide_at(h) - 1.0) for h, m in self.search.values.items()]
        return max(MIN_NEAR_MISS, NEAR_SAFETY * max(differences))

    def probes(self) -> list[float]:
        """The guide's local maxima that come within the near-miss margin of M_s between two samples of this
        model below its first crossing (where a crossing of this model could hide)."""
        near, design, tolerance = self.near_miss(), self.search.design, self.search.tolerance
        heights, moments = self.search.sorted()
        below = np.flatnonzero(moments >= design)
        last = below[0] if below.size else len(heights) - 1
        probes = []
        for i in range(last):
            low, high = heights[i], heights[i + 1]
            if high - low <= tolerance:
                continue
            peaks = self.guide_peaks[(self.guide_peaks > low + tolerance) & (self.guide_peaks < high - tolerance)]
            if peaks.size:
                values = np.array([self.guide_values[h] for h in peaks])
                if np.max(values) >= (1.0 - near) * design:
                    probes.append(float(peaks[int(np.argmax(values))]))
        return probes


def _local_maxima(samples) -> np.ndarray:
    """The heights of the samples (h, M), in order of h, that are at least as high as their neighbours."""
    heights, values = (np.array(column) for column in zip(*samples))
    higher_than_left = np.concatenate([[True], values[1:] >= values[:-1]])
    higher_than_right = np.concatenate([values[:-1] >= values[1:], [True]])
    return heights[higher_than_left & higher_than_right]


def _second_differences(s: np.ndarray, values: np.ndarray) -> np.ndarray:
    """|d2M/ds2| of every three-point stencil (i - 1, i, i + 1), on a non-uniform grid."""
    if len(s) < 3:
        return np.zeros(0)
    slopes = np.diff(values) / np.diff(s)
    return np.abs(2.0 * np.diff(slopes) / (s[2:] - s[:-2]))


SLOPE_SPAN = 0.01  # the secant spans at least 1 % of h_lim (noise-free, yet local)


def _secant_slope(moments: dict, height: float) -> float:
    """dM/dh at `height`: (dM/ds) / (2 s), s = sqrt(h), dM/ds the secant through the nearest evaluation at least
    SLOPE_SPAN h_lim below h_lim and the nearest one above it (h_lim is the last height below M_s, so the one above
    is the bracket's other end); else the two nearest evaluations."""
    below = [h for h in moments if h <= height * (1 - SLOPE_SPAN)]
    above = [h for h in moments if h > height]
    if below and above:
        a, b = max(below), min(above)
    else:
        pool = sorted(moments, key=lambda h: abs(h - height))
        a = pool[0]
        b = next(h for h in pool[1:] if math.sqrt(h) != math.sqrt(a))
    per_root = (moments[b] - moments[a]) / (math.sqrt(b) - math.sqrt(a))
    return per_root / (2.0 * math.sqrt(height))


def practical_limit_height_m(distribution_coefficient: float, coefficient_m: float) -> float:
    """Eq. 19: h_p = coefficient / phi_p [m] (the paper's coefficient is 5.8 cm: its slab file's [reference])."""
    if not 0 < distribution_coefficient <= 1:
        raise ValueError(f"distribution_coefficient = {distribution_coefficient!r}: expected a number in (0, 1]")
    return coefficient_m / distribution_coefficient
