"""The paper's analytic method end to end: stage I, stage II, stage III, Eq. 17.

    model = AnalyticModel(params, reading="paper", settings=MethodSettings())
    response = model.run(height_m=0.25)          # the shared Response type
    model.moment_history(0.25, x_m=5.0)          # Eq. 17 at any section

Outputs follow models/response.py: deflection down, sagging moment, tire forces in
compression, all totals. Time origin: the rear tire's landing for the rigid stage I
readings (stages I-II give the state there); the obstacle's removal for
stage1 = coupled_fall (the fall is integrated, as in the engines).
"""

from dataclasses import asdict, dataclass

import numpy as np

from models.contact import ContactEvents, TireEvents, negative_intervals
from models.height_bound import height_bound
from models.sensors import check_stations, sensor_columns
from models.settings import ModelSettings, check_choice, check_positive
from models.span import SpanHistories, span_stations_m
from models.parameters import ParameterSet
from models.response import Response

from .limit import limit_height
from .outputs import OUTPUT_NAMES, AffineRows, acceleration_rows, monitor_rows, section_rows, stack
from .peaks import refined_maximum
from .phases import TIRES, contact_status, integrate
from .readings import DEFAULT_READING, Reading, reading as build_reading
from .solvers import ExactSolver, RK4Solution, rk4_stability_check, rk4_states
from .stages import obstacle_state, rigid_vehicle_velocity, stage_one, stage_two
from .system import BOTH_IN_CONTACT, coupled_system

SOLVERS = ("exact", "rk4")
HISTORY_NAMES = ("midspan_deflection_m", "midspan_moment_Nm", "front_tire_force_N", "rear_tire_force_N",
                 "front_tire_compression_m", "rear_tire_compression_m")


@dataclass(frozen=True)
class MethodSettings(ModelSettings):
    """Numerical settings of the method (not physics; the shared fields: models/settings.py)."""

    mode_count: int = 10
    output_step_s: float = 5e-4
    solver: str = "exact"
    rk4_step_s: float = 1e-4

    def __post_init__(self):
        super().__post_init__()
        check_positive("mode_count", self.mode_count, integer=True)
        for name in ("output_step_s", "rk4_step_s"):
            check_positive(name, getattr(self, name))
        if self.output_step_s > self.duration_s:
            raise ValueError(f"output_step_s = {self.output_step_s} exceeds duration_s = {self.duration_s}")
        check_choice("solver", self.solver, SOLVERS)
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
        self.monitors = monitor_rows(self.system)
        self.midspan_m = params.bridge.span_m / 2.0
        self._solvers, self._rows = {}, {}
        self.switching, self.max_changes = self._switching()
        check_stations(params, settings.acceleration_stations_m)
        if settings.solver == "rk4":
            if self.switching:
                raise ValueError(f"solver = 'rk4' integrates the paper's attached stage III only; reading "
                                 f"{self.reading.name!r} switches tire contact: use the exact solver")
            rk4_stability_check(self.system.state_matrix(), settings.rk4_step_s)

    def _switching(self) -> tuple[tuple[str, ...], int]:
        """The tires whose contact may change, and how many changes to follow."""
        if self.reading.stage3_contact == "compression_only":
            return TIRES, 10**9
        if self.reading.stage1 == "coupled_fall":
            return ("rear",), 1  # the landing that ends the fall; attached afterwards
        return (), 0

    def solver_for(self, in_contact) -> ExactSolver:
        if in_contact not in self._solvers:
            self._solvers[in_contact] = ExactSolver(self.system.configuration(in_contact))
        return self._solvers[in_contact]

    def rows_for(self, x_m: float, in_contact, names=OUTPUT_NAMES, monitored: bool = False) -> AffineRows:
        """The outputs `names` at section x in a configuration (after the four monitors if monitored).

        Kept per key: the solvers keep their projections per rows object.
        """
        key = (x_m, in_contact, tuple(names), monitored)
        if key not in self._rows:
            if tuple(names) == ("acceleration",):
                rows = acceleration_rows(self.params, self.system, x_m, self.system.configuration(in_contact))
            else:
                rows = section_rows(self.params, self.system, x_m, in_contact, self.reading.eq17_moment).select(names)
            self._rows[key] = stack(self.monitors, rows) if monitored else rows
        return self._rows[key]

    def static_midspan(self) -> tuple[float, float]:
        """(deflection [m], moment [N m]) at mid-span under the vehicle at rest, exact."""
        rows = section_rows(self.params, self.system, self.midspan_m, BOTH_IN_CONTACT, "modal_sum")
        return float(rows.offsets[0]), float(rows.offsets[1])

    def initial_conditions(self, height_m: float) -> tuple[np.ndarray, tuple[bool, bool], dict]:
        """(x0, contact at t = 0, stage summary): after stages I-II, or on the obstacle (coupled fall)."""
        height_m = self.params.check_bump_height(height_m)
        if self.reading.stage1 == "coupled_fall":
            state = obstacle_state(self.system, height_m)
            values = self.monitors.rows @ state + self.monitors.offsets
            return state, tuple(bool(c) for c in contact_status(values[:, None])[:, 0]), {}
        first = stage_one(self.params, height_m, self.reading)
        second = stage_two(self.params, first, self.settings.mode_count, self.reading)
        state = np.concatenate([np.zeros(self.system.size), second.initial_velocity])
        summary = {"stage_one": asdict(first), "girder_momentum_kg_m_s": second.girder_momentum_kg_m_s,
                   "landing_vehicle_velocity": rigid_vehicle_velocity(self.params, first).tolist()}
        return state, BOTH_IN_CONTACT, summary

    def solve(self, height_m: float, x_m: float | None = None, names=("moment",)):
        """The run's solution (the settings' solver): its contact changes, its outputs at any rows, and the outputs
        `names` at x sampled on the grid (`samples`). The exact solver's is piecewise (phases between contact
        changes); RK4's integrates the system with both tires in contact (the attached readings)."""
        x_m = self.midspan_m if x_m is None else x_m
        state, in_contact, _ = self.initial_conditions(height_m)
        times = self.settings.times_s
        if self.settings.solver == "rk4":
            states = rk4_states(self.system.state_matrix(), state, self.settings.rk4_step_s, times)  # both in contact
            return RK4Solution(BOTH_IN_CONTACT, states, times, lambda c: self.rows_for(x_m, c, names))
        return integrate(self.solver_for, lambda c: self.rows_for(x_m, c, names, monitored=True), state,
                         in_contact, times, self.switching, self.max_changes)

    def outputs_at(self, solution, x_m: float, names, times_s) -> np.ndarray:
        return solution.outputs(lambda c: self.rows_for(x_m, c, names), times_s)

    def _samples(self, height_m: float, x_m: float, names):
        """(solution, samples (len(names), T)) on the output grid."""
        solution = self.solve(height_m, x_m, names)
        return solution, solution.samples

    def run(self, height_m: float) -> Response:
        """The shared Response at mid-span for bump height h [m]."""
        times = self.settings.times_s
        solution, values = self._samples(height_m, self.midspan_m, OUTPUT_NAMES)
        histories = dict(zip(HISTORY_NAMES, values))
        peaks = [self._peak(solution, name, histories[f"midspan_{name}_{unit}"])
                 for name, unit in (("deflection", "m"), ("moment", "Nm"))]
        _, in_contact, stages = self.initial_conditions(height_m)
        accelerations = {x: self._station_samples(solution, height_m, x) for x in self.settings.acceleration_stations_m}
        return Response(
            model=f"analytic[{self.reading.name}]",
            height_m=float(height_m),
            time_s=times,
            **histories,
            contact=self._contact(solution, in_contact, times, histories),
            peak_midspan_deflection_m=peaks[0],
            peak_midspan_moment_Nm=peaks[1],
            settings=self._settings_summary(solution, stages),
            sensors=sensor_columns(self.params, histories["midspan_moment_Nm"], accelerations),
            span=self._span(solution, height_m) if self.settings.span_outputs else None,
        )

    def _span(self, solution, height_m: float) -> SpanHistories:
        """Deflection and moment at every span station, from the same solution."""
        stations = span_stations_m(self.params)
        values = [self.outputs_at(solution, x, ("deflection", "moment"), self.settings.times_s) for x in stations]
        return SpanHistories(stations, np.column_stack([v[0] for v in values]), np.column_stack([v[1] for v in values]))

    def _station_samples(self, solution, height_m: float, x_m: float) -> np.ndarray:
        """The acceleration at x on the grid, from the same solution."""
        return self.outputs_at(solution, x_m, ("acceleration",), self.settings.times_s)[0]

    def peak_midspan_moment_Nm(self, height_m: float) -> float:
        """Peak total sagging moment at mid-span for height h: the quantity of Eq. 18."""
        solution, values = self._samples(height_m, self.midspan_m, ("moment",))
        return self._peak(solution, "moment", values[0])

    def limit_height(self, design_moment_Nm: float, bound=None):
        """Eq. 18 for this model: the first height whose peak mid-span moment reaches the design moment, and
        every interval where it is exceeded, scanned up to `bound` (a HeightBound; default the models' range,
        models/height_bound.py)."""
        return limit_height(self.peak_midspan_moment_Nm, design_moment_Nm,
                            height_bound(self.params) if bound is None else bound)

    def _peak(self, solution, name: str, samples) -> float:
        """Largest value of a mid-span output; refined between samples where the solution is exact there."""
        if not solution.exact_between_samples:
            return float(np.max(samples))
        return refined_maximum(lambda t: self.outputs_at(solution, self.midspan_m, (name,), t)[0],
                               self.settings.times_s, samples)[1]

    def _contact(self, solution, in_contact, times, histories) -> ContactEvents:
        """Landings and lift-offs at the exact change times; tensile intervals of attached tires."""
        changes = solution.changes
        after_landing = ("front", "rear") if not self.switching or self.max_changes == 1 else ()
        compressions = self.params.static_tire_compressions_m()
        tires = []
        for index, (tire, load) in enumerate(zip(TIRES, self.params.static_axle_loads_N())):
            force = histories[f"{tire}_tire_force_N"]
            tires.append(TireEvents(
                tire=tire, starts_in_contact=in_contact[index],
                landings_s=tuple(c.time_s for c in changes if c.tire == tire and c.kind == "landing"),
                liftoffs_s=tuple(c.time_s for c in changes if c.tire == tire and c.kind == "lift-off"),
                end_s=float(times[-1]), peak_force_N=float(np.max(force)), static_load_N=load,
                peak_compression_m=float(np.max(histories[f"{tire}_tire_compression_m"])),
                static_compression_m=compressions[index],
                tensile_intervals_s=tuple(negative_intervals(times, force)) if tire in after_landing else (),
            ))
        v = self.params.vehicle
        return ContactEvents(tires[0], tires[1], v.tire_linear_force_ratio_max, v.tire_linear_compression_ratio_max)

    def _settings_summary(self, solution, stages: dict) -> dict:
        changes = [asdict(c) for c in solution.changes]
        return {"reading": self.reading.name, "choices": self.reading.choices(), **asdict(self.settings),
                **stages, "contact_changes": changes,
                "eigenvector_solver": all(s.uses_eigenvectors for s in self._solvers.values())}

    def moment_history(self, height_m: float, x_m: float) -> tuple[np.ndarray, np.ndarray]:
        """(times, total sagging moment [N m]) at section x (Eq. 17 or mode acceleration)."""
        return self._history_at(height_m, x_m, "moment")

    def deflection_history(self, height_m: float, x_m: float) -> tuple[np.ndarray, np.ndarray]:
        """(times, total deflection [m], down) at section x."""
        return self._history_at(height_m, x_m, "deflection")

    def _history_at(self, height_m: float, x_m: float, name: str):
        span = self.params.bridge.span_m
        if not 0 <= x_m <= span:
            raise ValueError(f"x_m = {x_m!r}: expected a section on the span [0, {span}] m")
        return self.settings.times_s, self._samples(height_m, x_m, (name,))[1][0]

    def energy_audit(self, height_m: float) -> dict:
        """Drop energy, kinetic energy at landing and after stage II, and what stage II lost or created [J].

        Drop energy: the potential energy the obstacle gave the vehicle, g h (m_t2 + m_b r_1 / a)
        (Eq. 9's right-hand side). Rigid stage I: the landing velocities of Eq. 9 with the true
        inertias; coupled fall: the state at the first rear landing.
        """
        v, g = self.params.vehicle, self.params.test.gravity_m_s2
        drop = g * height_m * (v.rear_wheel_mass_kg + v.body_mass_kg * v.front_axle_to_body_centre_m / v.axle_spacing_m)
        state, _, stages = self.initial_conditions(height_m)
        if self.reading.stage1 == "coupled_fall":
            solution = self.solve(height_m)
            landings = [i for i, c in enumerate(solution.changes) if c.tire == "rear" and c.kind == "landing"]
            landing_state = solution.phases[landings[0] + 1].solution.state(solution.changes[landings[0]].time_s) \
                if landings else state
            at_landing = after = self.system.kinetic_energy_J(landing_state)
        else:
            vehicle = np.concatenate([stages["landing_vehicle_velocity"], np.zeros(self.system.mode_count)])
            at_landing = self.system.kinetic_energy_J(np.concatenate([np.zeros(self.system.size), vehicle]))
            after = self.system.kinetic_energy_J(state)
        change = sum(after) - sum(at_landing)
        return {
            "drop_energy_J": drop,
            "landing_kinetic_energy_J": {"vehicle": at_landing[0], "girder": at_landing[1]},
            "after_stage_two_kinetic_energy_J": {"vehicle": after[0], "girder": after[1], "total": sum(after)},
            "stage_one_change_J": sum(at_landing) - drop,
            "stage_one_change_of_drop": (sum(at_landing) - drop) / drop if drop else 0.0,
            "stage_two_change_J": change,
            "stage_two_change_of_drop": change / drop if drop else 0.0,
        }
