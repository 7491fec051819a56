"""The settings every model shares, declared and checked once.

ModelSettings: every drop model (the method and both engines); EngineSettings: both engines (their
step, beam damping law and front tire law, with one meaning in both: multibody/common.py). A model's own
settings class adds its own fields and checks (super().__post_init__() first).
"""

import math
from dataclasses import dataclass

BEAM_DAMPING = ("mass_proportional", "stiffness_proportional")
TIRE_LAWS = ("compression_only", "two_sided")


def check_positive(name: str, value, integer: bool = False) -> None:
    """Raise ValueError naming the setting unless value is a finite number > 0 (an int if asked)."""
    if integer and (not isinstance(value, int) or isinstance(value, bool)):
        raise ValueError(f"{name} = {value!r}: expected a whole number > 0")
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) or value <= 0:
        raise ValueError(f"{name} = {value!r}: expected a finite number > 0")


def check_choice(name: str, value, choices) -> None:
    if value not in choices:
        raise ValueError(f"{name} = {value!r}: expected one of {choices}")


def check_output_step(output_step_s: float, step_s: float, step_name: str = "step_s") -> None:
    """Raise ValueError unless the output step [s] is a whole multiple (at least one) of the time step [s]."""
    ratio = output_step_s / step_s
    if ratio < 1 - 1e-9 or abs(ratio - round(ratio)) > 1e-6 * ratio:
        raise ValueError(f"output_step_s = {output_step_s} s: expected a multiple of {step_name} = {step_s} s")


@dataclass(frozen=True)
class ModelSettings:
    """duration_s: the simulated time after the release [s]; acceleration_stations_m: x [m] of the vertical
    acceleration sensors; span_outputs: deflection and moment at every span station (models/span.py)."""

    duration_s: float = 2.0
    acceleration_stations_m: tuple[float, ...] = ()
    span_outputs: bool = False

    def __post_init__(self):
        check_positive("duration_s", self.duration_s)
        stations = self.acceleration_stations_m
        if not isinstance(stations, (tuple, list)) or not all(
                isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x) for x in stations):
            raise ValueError(f"acceleration_stations_m = {stations!r}: expected a sequence of finite positions [m]")
        if not isinstance(self.span_outputs, bool):
            raise ValueError(f"span_outputs = {self.span_outputs!r}: expected True or False")


@dataclass(frozen=True)
class EngineSettings(ModelSettings):
    """step_s: the time step [s] (None: the engine's automatic one); beam_damping (BEAM_DAMPING) and front_tire
    (TIRE_LAWS), with one meaning in both engines (multibody/common.py)."""

    step_s: float | None = None
    beam_damping: str = "mass_proportional"
    front_tire: str = "compression_only"

    def __post_init__(self):
        super().__post_init__()
        if self.step_s is not None:
            check_positive("step_s", self.step_s)
            if self.step_s > self.duration_s:
                raise ValueError(f"step_s = {self.step_s} s is larger than duration_s = {self.duration_s} s")
        check_choice("beam_damping", self.beam_damping, BEAM_DAMPING)
        check_choice("front_tire", self.front_tire, TIRE_LAWS)
