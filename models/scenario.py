"""What is simulated, as a value every model takes (so that a study names a case without running it).

Drop: the paper's stationary test. Crossing: the vehicle driving over an obstacle at a
constant speed, in +x (the front axle leads: front = rear + a), each tire a point
follower of the deck plus the obstacle's profile, compression-only. Off the span the
road is rigid and level with the supports (approach slabs). A crossing may carry a
verification load instead of the vehicle (MovingForce, SprungMass).
"""

import math
from dataclasses import dataclass

import numpy as np

from .errors import ParameterError


@dataclass(frozen=True)
class Drop:
    """The paper's test: the rear axle drops off an obstacle of height h [m] at the rear axle's position,
    the vehicle at rest with its front axle on the deck (t = 0: the obstacle's removal, or the landing for
    the method's rigid stage I readings)."""

    height_m: float


def _check(name: str, value, low: float = 0.0, strict: bool = True) -> float:
    ok = isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value) and \
        (value > low if strict else value >= low)
    if not ok:
        raise ParameterError(f"{name} = {value!r}: expected a finite number {'>' if strict else '>='} {low:g}")
    return float(value)


@dataclass(frozen=True)
class Obstacle:
    """A block on the deck, driven over in +x (a trapezoid, triangular when top_m = 0).

    Its profile r(x) [m] above the deck: 0 before start_x_m, rising linearly to height_m over
    up_ramp_m, level for top_m, falling to 0 over down_ramp_m (0: a vertical drop edge, the
    paper's drop at edge_x_m). A vertical step *up* is refused: a point follower would take
    an unbounded impulse there, which no tire does.
    """

    height_m: float
    start_x_m: float
    up_ramp_m: float
    top_m: float = 0.0
    down_ramp_m: float = 0.0

    def __post_init__(self):
        _check("obstacle.height_m", self.height_m)
        if not (isinstance(self.start_x_m, (int, float)) and math.isfinite(self.start_x_m)):
            raise ParameterError(f"obstacle.start_x_m = {self.start_x_m!r}: expected a finite position [m]")
        _check("obstacle.up_ramp_m", self.up_ramp_m)
        _check("obstacle.top_m", self.top_m, strict=False)
        _check("obstacle.down_ramp_m", self.down_ramp_m, strict=False)

    @property
    def edge_x_m(self) -> float:
        """Where the top ends and the way down begins [m]."""
        return self.start_x_m + self.up_ramp_m + self.top_m

    @property
    def end_x_m(self) -> float:
        return self.edge_x_m + self.down_ramp_m

    def height_at(self, x_m):
        """r(x) [m]; right-continuous at a vertical drop edge (0 from edge_x_m on)."""
        x = np.asarray(x_m, float)
        up = np.clip((x - self.start_x_m) / self.up_ramp_m, 0.0, 1.0)
        if self.down_ramp_m > 0:
            down = np.clip((self.end_x_m - x) / self.down_ramp_m, 0.0, 1.0)
        else:
            down = (x < self.edge_x_m).astype(float)
        return self.height_m * np.minimum(up, down)

    def slope_at(self, x_m):
        """dr/dx [-] (0 at a vertical edge: its drop is in height_at)."""
        x = np.asarray(x_m, float)
        rising = (x >= self.start_x_m) & (x < self.start_x_m + self.up_ramp_m)
        falling = (x >= self.edge_x_m) & (x < self.end_x_m) if self.down_ramp_m > 0 else np.zeros_like(x, bool)
        return np.where(rising, self.height_m / self.up_ramp_m, 0.0) - \
            np.where(falling, self.height_m / max(self.down_ramp_m, 1e-300), 0.0)

    def height_slope(self, x_m: float) -> tuple[float, float]:
        """(r(x), r'(x)) at one x as plain floats: height_at and slope_at for a caller at every time step."""
        if x_m < self.start_x_m:
            return 0.0, 0.0
        if x_m < self.start_x_m + self.up_ramp_m:
            return self.height_m * (x_m - self.start_x_m) / self.up_ramp_m, self.height_m / self.up_ramp_m
        if x_m < self.edge_x_m:
            return self.height_m, 0.0
        if self.down_ramp_m > 0 and x_m < self.end_x_m:
            return self.height_m * (self.end_x_m - x_m) / self.down_ramp_m, -self.height_m / self.down_ramp_m
        return 0.0, 0.0


@dataclass(frozen=True)
class MovingForce:
    """Verification load: a constant downward force [N] moving with the rear axle (no vehicle)."""

    force_N: float

    def __post_init__(self):
        _check("load.force_N", self.force_N)


@dataclass(frozen=True)
class SprungMass:
    """Verification load: one mass on one spring-damper whose foot follows the deck at the rear axle's
    position (a quarter car without unsprung mass; the spring is compression-only like a tire)."""

    mass_kg: float
    stiffness_N_m: float
    damping_N_s_m: float = 0.0

    def __post_init__(self):
        _check("load.mass_kg", self.mass_kg)
        _check("load.stiffness_N_m", self.stiffness_N_m)
        _check("load.damping_N_s_m", self.damping_N_s_m, strict=False)


@dataclass(frozen=True)
class Crossing:
    """The vehicle (or a verification load) at a constant speed [m/s] in +x over the obstacle (None: a
    smooth deck); the rear axle at rear_axle_start_m at t = 0 (negative: on the approach slab), the
    vehicle in static equilibrium there; duration_s simulated."""

    speed_m_s: float
    rear_axle_start_m: float
    duration_s: float
    obstacle: Obstacle | None = None
    load: MovingForce | SprungMass | None = None

    def __post_init__(self):
        _check("crossing.speed_m_s", self.speed_m_s)
        _check("crossing.duration_s", self.duration_s)
        if not (isinstance(self.rear_axle_start_m, (int, float)) and math.isfinite(self.rear_axle_start_m)):
            raise ParameterError(f"crossing.rear_axle_start_m = {self.rear_axle_start_m!r}: expected a finite "
                                 "position [m]")

    def rear_axle_x_m(self, time_s):
        return self.rear_axle_start_m + self.speed_m_s * np.asarray(time_s, float)

    def axle_offsets_m(self, params) -> dict[str, float]:
        """Each axle's position relative to the rear axle [m]."""
        if self.load is not None:
            return {"rear": 0.0}
        return {"rear": 0.0, "front": params.vehicle.axle_spacing_m}

    def profile_at(self, x_m):
        """The obstacle's height above the deck at x [m] (0 on a smooth deck)."""
        return np.zeros_like(np.asarray(x_m, float)) if self.obstacle is None else self.obstacle.height_at(x_m)

    def profile_slope_at(self, x_m):
        return np.zeros_like(np.asarray(x_m, float)) if self.obstacle is None else self.obstacle.slope_at(x_m)

    def axle_x_m(self, time_s: float, offset_m: float = 0.0) -> float:
        """x [m] of the axle `offset_m` ahead of the rear at t [s], a plain float: for a caller at every time step
        (rear_axle_x_m is the arrays' form)."""
        return self.rear_axle_start_m + self.speed_m_s * time_s + offset_m

    def road_at(self, time_s: float, offset_m: float) -> tuple[float, float, float]:
        """(x [m], r(x) [m], r'(x) [-]) under the axle `offset_m` ahead of the rear at t [s], as plain floats: for
        a caller at every time step (profile_at and profile_slope_at are the arrays' form)."""
        x = self.axle_x_m(time_s, offset_m)
        height, slope = (0.0, 0.0) if self.obstacle is None else self.obstacle.height_slope(x)
        return x, height, slope

    def check_start(self, params) -> None:
        """The start must be level: no axle on a ramp at t = 0 (the static start needs level road; an axle on
        the block's top is level, and is the paper's drop when the rear axle starts just before the edge)."""
        if self.obstacle is None:
            return
        o = self.obstacle
        for name, offset in self.axle_offsets_m(params).items():
            x = self.rear_axle_start_m + offset
            if o.start_x_m < x < o.start_x_m + o.up_ramp_m or o.edge_x_m <= x < o.end_x_m:
                raise ParameterError(f"crossing.rear_axle_start_m = {self.rear_axle_start_m}: the {name} axle "
                                     f"starts on a ramp of the obstacle (x = {x} m); expected every axle on level "
                                     f"road: before x = {o.start_x_m} m, on the top ({o.start_x_m + o.up_ramp_m} to "
                                     f"{o.edge_x_m} m) or past {o.end_x_m} m")
