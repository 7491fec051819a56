"""The MuJoCo model's numerical settings (the shared fields: models/settings.py)."""

import math
from dataclasses import dataclass

from models.sensors import check_stations
from models.settings import EngineSettings, check_choice, check_output_step, check_positive

from ..common import check_axles_inside_span
from .mjcf import SOLVERS

ENGINE = "mujoco"
FIRST_STEP_S = 2.5e-4         # the automatic step starts at max_step_s (default this), or just below
CURVATURE_ARMATURE_RATIO = 0.5  # beta of mjcf.curvature_armature_mjcf: 34 links at 0.25 ms on Sec. 4.1 (from 0.3)
MAX_LINKS = 400  # the chain is nested bodies: 450 links load, 600 exceed the XML parser's nesting depth


@dataclass(frozen=True)
class MujocoSettings(EngineSettings):
    """Numerical settings of the MuJoCo model (see the convergence test for the defaults; the shared fields:
    models/settings.py; the span outputs are linear between the hinges).

    step_s None: the largest output_step_s / (n 2^k) <= max_step_s whose one-step
    transition is stable (spectral radius <= 1 + STABILITY_TOLERANCE); a given step that
    is not stable is refused with an EngineError.
    """

    link_count: int = 34
    max_step_s: float = FIRST_STEP_S
    output_step_s: float = 1e-3
    curvature_armature_ratio: float = CURVATURE_ARMATURE_RATIO  # mass scaling (mjcf.curvature_armature_mjcf); 0: none
    solver: str = "PGS"         # MuJoCo's constraint solver: "PGS" or "Newton" (the same forces, tests)

    def __post_init__(self):
        super().__post_init__()
        check_positive("link_count", self.link_count, integer=True)
        if not 6 <= self.link_count <= MAX_LINKS:
            raise ValueError(f"link_count = {self.link_count}: expected 6 to {MAX_LINKS} links (fewer cannot bend like "
                             "the beam; a chain of nested bodies deeper than about 500 exceeds the MJCF parser's depth)")
        for name in ("output_step_s", "max_step_s"):
            check_positive(name, getattr(self, name))
        if self.output_step_s > self.duration_s:
            raise ValueError(f"output_step_s = {self.output_step_s} s: expected at most duration_s = {self.duration_s} s")
        if self.step_s is not None:
            check_output_step(self.output_step_s, self.step_s)
        if not (math.isfinite(self.curvature_armature_ratio) and self.curvature_armature_ratio >= 0):
            raise ValueError(f"curvature_armature_ratio = {self.curvature_armature_ratio}: "
                             "expected a finite number >= 0")
        check_choice("solver", self.solver, SOLVERS)

    def check_inputs(self, params) -> None:
        """A ValueError for what this model refuses in a parameter set (before any computation)."""
        check_axles_inside_span(params, ENGINE)
        check_stations(params, self.acceleration_stations_m)

    @property
    def first_step_s(self) -> float:
        """The given step, or the first automatic candidate (divides the output step)."""
        return self.step_s or self.output_step_s / math.ceil(self.output_step_s / self.max_step_s - 1e-9)

    @property
    def output_count(self) -> int:
        return int(round(self.duration_s / self.output_step_s))
