"""What is simulated, as a value every model takes (so that a study names a case without running it)."""

from dataclasses import dataclass


@dataclass(frozen=True)
class Drop:
    """The paper's test: the rear axle drops off an obstacle of height h [m] at the rear axle's position,
    the vehicle at rest with its front axle on the deck (t = 0: the obstacle's removal, or the landing for
    the method's rigid stage I readings)."""

    height_m: float
