"""The paper's analytic method end to end: stage I, stage II, stage III, Eq. 17.

    model = AnalyticModel(params, reading="paper", settings=MethodSettings())
    response = model.run(height_m=0.25)          # the shared Response type
    model.moment_history(0.25, x_m=5.0)          # Eq. 17 at any section

Outputs follow models/response.py: deflection down, sagging moment, tire forces in
compression, all totals (vehicle's static part exact + dynamic modal part).
"""

from dataclasses import asdict, dataclass

import numpy as np

from models.parameters import ParameterSet
from models.contact import contact_events
from models.response import Response

from .beam import static_state
from .limit import limit_height
from .peaks import refined_maximum
from .readings import DEFAULT_READING, Reading, reading as build_reading
from .solvers import ExactSolver, rk4_outputs
from .stages import StageOne, StageTwo, stage_one, stage_two
from .system import coupled_system, output_rows

SOLVERS = ("exact", "rk4")
OUTPUT_NAMES = ("deflection", "moment", "front_tire_force", "rear_tire_force",
                "front_tire_compression", "rear_tire_compression")


@dataclass(frozen=True)
class MethodSettings:
    """Numerical settings of the method (not physics)."""

    mode_count: int = 10
    duration_s: float = 2.0
    output_step_s: float = 5e-4
    solver: str = "exact"
    rk4_step_s: float = 1e-4

    def __post_init__(self):
        if not isinstance(self.mode_count, int) or self.mode_count < 1:
            raise ValueError(f"mode_count = {self.mode_count!r}: expected an integer >= 1")
        for name in ("duration_s", "output_step_s", "rk4_step_s"):
            value = getattr(self, name)
            if not np.isfinite(value) or value <= 0:
                raise ValueError(f"{name} = {value!r}: expected a finite number > 0")
        if self.output_step_s > self.duration_s:
            raise ValueError(f"output_step_s = {self.output_step_s} exceeds duration_s = {self.duration_s}")
        if self.solver not in SOLVERS:
            raise ValueError(f"solver = {self.solver!r}: expected one of {SOLVERS}")
        ratio = self.output_step_s / self.rk4_step_s
        if self.solver == "rk4" and abs(ratio - round(ratio)) > 1e-9 * ratio:
            raise ValueError(
                f"rk4_step_s = {self.rk4_step_s}: expected a divisor of output_step_s = {self.output_step_s}"
            )

    @property
    def times_s(self) -> np.ndarray:
        count = int(round(self.duration_s / self.output_step_s))
        return np.arange(count + 1) * self.output_step_s


class AnalyticModel:
    """The method for one parameter set, reading and settings; run() per height."""

    def __init__(self, params: ParameterSet, reading: "str | Reading" = DEFAULT_READING,
                 settings: MethodSettings = MethodSettings()):
        self.params = params
        self.reading = build_reading(reading)
        self.settings = settings
        self.system = coupled_system(params, settings.mode_count, self.reading)
        self.state_matrix = self.system.state_matrix()
        self.exact = ExactSolver(self.state_matrix)
        self.midspan_rows = self._rows(params.bridge.span_m / 2.0)
        self.static_loads = self._static_girder_loads()

    def _rows(self, x_m: float) -> np.ndarray:
        rows = output_rows(self.params, self.system, x_m)
        return np.vstack([rows[name] for name in OUTPUT_NAMES])

    def _static_girder_loads(self):
        """[(x, phi W), ...]: the girder's share of the static axle loads."""
        front, rear = self.params.static_axle_loads_N()
        phi = self.params.bridge.distribution_coefficient
        return [(self.params.front_axle_x_m, phi * front), (self.params.rear_axle_x_m, phi * rear)]

    def static_midspan(self) -> tuple[float, float]:
        """(deflection [m], moment [N m]) at mid-span under the vehicle at rest, exact."""
        b = self.params.bridge
        deflection, moment = static_state(b.span_m / 2.0, self.static_loads, b.span_m, b.bending_stiffness_Nm2)
        return float(deflection), float(moment)

    def initial_conditions(self, height_m: float) -> tuple[StageOne, StageTwo, np.ndarray]:
        """Stages I and II; x0 = [u = 0, u' = stage II velocities]."""
        height_m = self.params.check_bump_height(height_m)
        first = stage_one(self.params, height_m, self.reading)
        second = stage_two(self.params, first, self.settings.mode_count, self.reading)
        state = np.concatenate([np.zeros(self.system.size), second.initial_velocity])
        return first, second, state

    def dynamic_outputs(self, height_m: float, rows: np.ndarray, times_s: np.ndarray) -> np.ndarray:
        """Dynamic parts r . x(t) by the configured solver."""
        return self._dynamic(self.initial_conditions(height_m)[2], rows, times_s)

    def _dynamic(self, state: np.ndarray, rows: np.ndarray, times_s: np.ndarray) -> np.ndarray:
        if self.settings.solver == "rk4":
            return rk4_outputs(self.state_matrix, state, rows, self.settings.rk4_step_s, times_s)
        return self.exact.solution(state).outputs(rows, times_s)

    def run(self, height_m: float):
        """The shared Response at mid-span for bump height h [m]."""
        times = self.settings.times_s
        first, second, state = self.initial_conditions(height_m)
        dynamic = self._dynamic(state, self.midspan_rows, times)
        static_deflection, static_moment = self.static_midspan()
        statics = [static_deflection, static_moment, *self.params.static_axle_loads_N(),
                   *self.params.static_tire_compressions_m()]
        totals = dynamic + np.array(statics)[:, None]
        peak_deflection = self._peak(state, 0, static_deflection, times, totals[0])
        peak_moment = self._peak(state, 1, static_moment, times, totals[1])
        return Response(
            model=f"analytic[{self.reading.name}]",
            height_m=float(height_m),
            time_s=times,
            midspan_deflection_m=totals[0],
            midspan_moment_Nm=totals[1],
            front_tire_force_N=totals[2],
            rear_tire_force_N=totals[3],
            front_tire_compression_m=totals[4],
            rear_tire_compression_m=totals[5],
            contact=contact_events(self.params, times, {"front": totals[2], "rear": totals[3]},
                                   {"front": totals[4], "rear": totals[5]}, attached=("front", "rear")),
            peak_midspan_deflection_m=peak_deflection,
            peak_midspan_moment_Nm=peak_moment,
            settings=self._settings_summary(first, second),
        )

    def peak_midspan_moment_Nm(self, height_m: float) -> float:
        """Peak total sagging moment at mid-span for height h: the quantity of Eq. 18."""
        times = self.settings.times_s
        _, _, state = self.initial_conditions(height_m)
        static_moment = self.static_midspan()[1]
        samples = static_moment + self._dynamic(state, self.midspan_rows[1], times)[0]
        return self._peak(state, 1, static_moment, times, samples)

    def limit_height(self, design_moment_Nm: float):
        """Eq. 18 for this model: the h whose peak mid-span moment is the design moment."""
        return limit_height(self.peak_midspan_moment_Nm, design_moment_Nm)

    def _peak(self, state, row: int, static: float, times, samples) -> float:
        """Largest value of an output; refined between samples by the exact solver."""
        if self.settings.solver == "rk4":
            return float(np.max(samples))
        solution = self.exact.solution(state)
        rows = self.midspan_rows[row]
        return refined_maximum(lambda t: static + solution.outputs(rows, t)[0], times, samples)[1]

    def _settings_summary(self, first: StageOne, second: StageTwo) -> dict:
        return {
            "reading": self.reading.name,
            "choices": self.reading.choices(),
            **asdict(self.settings),
            "stage_one": asdict(first),
            "girder_momentum_kg_m_s": second.girder_momentum_kg_m_s,
            "eigenvector_solver": self.exact.uses_eigenvectors,
        }

    def moment_history(self, height_m: float, x_m: float) -> tuple[np.ndarray, np.ndarray]:
        """(times, total sagging moment [N m]) at section x (Eq. 17), static part exact."""
        return self._history_at(height_m, x_m, row=1)

    def deflection_history(self, height_m: float, x_m: float) -> tuple[np.ndarray, np.ndarray]:
        """(times, total deflection [m], down) at section x."""
        return self._history_at(height_m, x_m, row=0)

    def _history_at(self, height_m: float, x_m: float, row: int):
        b = self.params.bridge
        if not 0 <= x_m <= b.span_m:
            raise ValueError(f"x_m = {x_m!r}: expected a section on the span [0, {b.span_m}] m")
        times = self.settings.times_s
        dynamic = self.dynamic_outputs(height_m, self._rows(x_m)[row], times)[0]
        static = static_state(x_m, self.static_loads, b.span_m, b.bending_stiffness_Nm2)[row]
        return times, float(static) + dynamic

