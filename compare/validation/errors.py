"""The one place where a method-vs-engine error is computed (report and tests call it).

A source may say the FEM peak is larger than the method's "by x %" without naming the
base of the percentage (as the paper does), so both are given:
- method_error: (method - engine) / engine, the method's error against the reference
  (negative: the method underestimates);
- engine_excess: (engine - method) / method, how much larger the engine's value is
  than the method's (the paper's wording).
"""

from dataclasses import dataclass

@dataclass(frozen=True)
class PeakComparison:
    quantity: str
    height_m: float
    method: float
    engine: float

    @property
    def method_error(self) -> float:
        return (self.method - self.engine) / self.engine

    @property
    def engine_excess(self) -> float:
        return (self.engine - self.method) / self.method


def compare_peaks(method_response, engine_response) -> list[PeakComparison]:
    """Peak mid-span deflection and moment of the method against one engine, same height."""
    if method_response.height_m != engine_response.height_m:
        raise ValueError(f"heights differ: {method_response.height_m} m and {engine_response.height_m} m")
    h = method_response.height_m
    return [
        PeakComparison("peak_midspan_deflection_m", h, method_response.peak_midspan_deflection_m,
                       engine_response.peak_midspan_deflection_m),
        PeakComparison("peak_midspan_moment_Nm", h, method_response.peak_midspan_moment_Nm,
                       engine_response.peak_midspan_moment_Nm),
    ]


CLAIM_TOLERANCE = 0.02  # a claimed error is "reproduced" if ours is within 2 percentage points


def claim_verdict(measured_excess: float, claimed_excess: float, tolerance: float = CLAIM_TOLERANCE) -> str:
    """'reproduced' if the engine's excess over the method is within tolerance of the claimed one."""
    return "reproduced" if abs(measured_excess - claimed_excess) <= tolerance else "not reproduced"
