"""modal_deck: the half-car dropped on a deck of slabs, harmonic-exact (analytic/deck_modes.py) and
piecewise-exact in time (analytic/phases.py), like the corrected method on its single girder.

The vehicle is the half-car of analytic/half_car.py, rigid in roll: each axle's wheel carries both of its
tires, one on each wheel line of the deck (models/deck.py: y_c -/+ track / 2), each with half the axle's
tire stiffness and damping and the share of its static load the deck's flexibility gives it (the reference
state: DeckModel._standing_wheel_loads_N), each compression-only on its own (landing and lifting off at its
own instants). The deck's modes at unit generalised mass are the coordinates q; the system is the
coupled one of analytic/system.py with the four tires (front pair, then the rear pair):

    u = [y_t1, y_t2, y_b, theta, (phi,) q_1 .. q_N],   a tire's compression changes by
    y_t + (y - y_c) phi - sum_n Phi_n(x, y) q_n,

phi the vehicle's roll (positive when its side at larger y goes down) with vehicle_roll = "free" (models/deck.py:
the whole vehicle one roll inertia, on its tires alone); none when rigid in roll (the paper's).

The drop is the corrected method's (stage 1 coupled_fall): the vehicle static with its rear tires on the
obstacle, which is removed at t = 0. Damping (beam_damping, as the engines' law): mass- or
stiffness-proportional on every slab's bending and twist, matched to bridge.damping_ratio at the deck's beam
frequency omega_r (Deck.beam_frequency_rad_s); either is classical, so each mode n keeps its own ratio.

Outputs at mid-span of every slab, by mode acceleration (analytic/outputs.py): the static response to the
instantaneous tire forces from the harmonic series (deck_modes.static_slab_response) plus the modes'
dynamic part; sagging moment [N m] and deflection [m, down] of each slab's axis, totals without self-weight.
"""

from dataclasses import dataclass

import numpy as np

from models.contact import contact_events
from models.deck import (
    DECK_WHEELS, VEHICLE_ROLL, SlabHistories, axle_histories, roll_inertia_kg_m2, wheel_points, wheel_tires,
)
from models.response import Response
from models.settings import BEAM_DAMPING, ModelSettings, check_choice, check_positive

from .deck_modes import deck_modes, point_flexibility, static_slab_response
from .half_car import FRONT_WHEEL, REAR_WHEEL, VEHICLE_DOFS, masses, suspension_matrices
from .outputs import AffineRows, monitor_rows, stack, tire_force
from .peaks import refined_maximum
from .phases import contact_status, integrate
from .solvers import ExactSolver
from .stages import obstacle_state
from .system import CoupledSystem, Spring


@dataclass(frozen=True)
class DeckSettings(ModelSettings):
    """harmonic_count: the harmonics sin(k pi x / l) whose every mode is a coordinate (the static part is
    exact for any count); output_step_s [s]; beam_damping: the slabs' damping law (models/settings.py);
    vehicle_roll: models/deck.py's VEHICLE_ROLL."""

    harmonic_count: int = 12
    output_step_s: float = 5e-4
    beam_damping: str = "mass_proportional"
    vehicle_roll: str = "rigid"
    crossing_step_s: float = 5e-4  # a crossing's Newmark step (analytic/deck_crossing.py; the drop is exact in time)

    def __post_init__(self):
        super().__post_init__()
        check_positive("harmonic_count", self.harmonic_count, integer=True)
        check_positive("output_step_s", self.output_step_s)
        check_positive("crossing_step_s", self.crossing_step_s)
        if self.output_step_s > self.duration_s:
            raise ValueError(f"output_step_s = {self.output_step_s} exceeds duration_s = {self.duration_s}")
        check_choice("beam_damping", self.beam_damping, BEAM_DAMPING)
        check_choice("vehicle_roll", self.vehicle_roll, VEHICLE_ROLL)
        if self.span_outputs or self.acceleration_stations_m:
            raise ValueError("modal_deck: span outputs and acceleration sensors are not modelled on the deck "
                             "(span_outputs = False, acceleration_stations_m = ())")

    @property
    def times_s(self) -> np.ndarray:
        return np.arange(int(round(self.duration_s / self.output_step_s)) + 1) * self.output_step_s


def modal_damping_ratios(modes, params, beam_damping: str) -> np.ndarray:
    """zeta_n of each deck mode: zeta omega_r / omega_n (mass-proportional: c = 2 zeta omega_r on every slab's m
    and I_p) or zeta omega_n / omega_r (stiffness-proportional: 2 zeta / omega_r on EI and GJ), omega_r the
    deck's beam frequency (models/deck.py: its first mode for identical slabs)."""
    omega, zeta = modes.omega_rad_s, params.bridge.damping_ratio
    reference = params.deck.beam_frequency_rad_s(params.bridge.span_m)
    if beam_damping == "mass_proportional":
        return zeta * reference / omega
    return zeta * omega / reference


def check_deck_inputs(params) -> None:
    """A deck model needs the parameter set's [deck] (ValueError naming what is missing)."""
    if params.deck is None:
        raise ValueError(f"{params.name}: no [deck] in the parameter set: the 3D deck models need one "
                         "(models/README.md, or the slab-bridge study's slab file)")


class DeckModel:
    """The drop on the deck for one parameter set (with its [deck]) and settings; run() per height."""

    def __init__(self, params, settings: DeckSettings = DeckSettings()):
        check_deck_inputs(params)
        self.params, self.deck, self.settings = params, params.deck, settings
        self.midspan_m = params.bridge.span_m / 2.0
        self.roll_inertia_kg_m2 = roll_inertia_kg_m2("modal_deck", params, settings.vehicle_roll)
        self.vehicle_dofs = VEHICLE_DOFS + (self.roll_inertia_kg_m2 is not None)  # the deck's modes after them
        self.modes = deck_modes(self.deck, params.bridge.span_m, settings.harmonic_count)
        points = wheel_points(params).values()  # in the order of DECK_WHEELS
        self.axles, self.wheel_points = [axle for axle, _, _ in points], [(x, y) for _, x, y in points]
        self.system = self._system()
        self.monitors = monitor_rows(self.system, DECK_WHEELS)
        self._slab_terms, self._flexibility = self._slab_output_terms()
        self._rows, self._solvers = {}, {}

    def _system(self) -> CoupledSystem:
        v, count, first = self.params.vehicle, self.modes.count, self.vehicle_dofs
        size = first + count
        loads = self._standing_wheel_loads_N()
        tires = []
        for (x, y), name, (k, c, lever), load in zip(self.wheel_points, self.axles, wheel_tires(self.params).values(),
                                                     loads):
            b = np.zeros(size)
            b[FRONT_WHEEL if name == "front" else REAR_WHEEL] = 1.0
            if self.roll_inertia_kg_m2 is not None:
                b[VEHICLE_DOFS] = lever
            b[first:] = -self.modes.point_values(self.deck, x, y)
            tires.append(Spring(k, c, b, load))
        stiffness, damping = np.zeros((size, size)), np.zeros((size, size))
        vehicle = slice(0, VEHICLE_DOFS)
        stiffness[vehicle, vehicle], damping[vehicle, vehicle] = suspension_matrices(v)
        for tire in tires:
            stiffness += tire.stiffness_N_m * np.outer(tire.compression, tire.compression)
            damping += tire.damping_N_s_m * np.outer(tire.compression, tire.compression)
        omega = self.modes.omega_rad_s
        deck = slice(first, size)
        stiffness[deck, deck] += np.diag(omega**2)
        damping[deck, deck] += np.diag(2.0 * self.modal_damping_ratios() * omega)
        roll = [] if self.roll_inertia_kg_m2 is None else [self.roll_inertia_kg_m2]
        mass = np.diag(np.concatenate([masses(v), roll, np.ones(count)]))
        return CoupledSystem(mass, damping, stiffness, tuple(tires), count, omega**2)

    def modal_damping_ratios(self) -> np.ndarray:
        return modal_damping_ratios(self.modes, self.params, self.settings.beam_damping)

    def _standing_wheel_loads_N(self) -> np.ndarray:
        """The standing vehicle's load on each wheel [N] (DECK_WHEELS' order), its reference state: each axle's
        static load P_a (the half-car's statics) shared by its two tires as the deck's flexibility makes it, the
        tires of one axle of equal rest geometry on the level deck. With G the exact point flexibility at the
        wheels (deck_modes.point_flexibility) and k' = k / 2 each tire's stiffness, per axle (tires j, j'):

            F_j + F_j' = P_a,   F_j / k'_j + (G F)_j - s_j phi = F_j' / k'_j' + (G F)_j' - s_j' phi,

        the wheel's height common to both (rigid in roll: phi = 0), or with the roll free one phi for the vehicle
        and sum_j s_j F_j = 0 (gravity acts on its centre line), s_j = y_j - y_c. Sharing P_a half and half
        instead (the earlier reference) left the rigid axle's tires at equal compressions over unequal deck
        deflections: on Section 5's case 1 the front pair's forces 0.7 % apart in both engines, none here."""
        axle_loads = dict(zip(("front", "rear"), self.params.static_axle_loads_N()))
        stiffness, _, levers = np.array(list(wheel_tires(self.params).values())).T
        flexibility = point_flexibility(self.deck, self.params.bridge.span_m, self.wheel_points)
        compliance = flexibility + np.diag(1.0 / stiffness)  # the wheel's height less the tire's rest length, per F
        free = self.roll_inertia_kg_m2 is not None
        size = 4 + free
        matrix, right = np.zeros((size, size)), np.zeros(size)
        for row, (first, second) in enumerate(((0, 1), (2, 3))):
            matrix[row, [first, second]] = 1.0
            right[row] = axle_loads[self.axles[first]]
            matrix[2 + row, :4] = compliance[first] - compliance[second]
            if free:
                matrix[2 + row, 4] = -(levers[first] - levers[second])
        if free:
            matrix[4, :4] = levers
        return np.linalg.solve(matrix, right)[:4]

    def _slab_output_terms(self):
        """([(modal rows, static series) of the slabs' deflection, then moment], the modal flexibility at the
        wheels): modal rows (slabs, modes) per unit q; static series (slabs, wheels) per unit wheel force;
        flexibility Phi_n(wheel) / omega_n^2 (modes, wheels)."""
        deflection, moment = self.modes.slab_rows(self.deck, self.midspan_m)
        static_deflection, static_moment = static_slab_response(self.deck, self.params.bridge.span_m,
                                                                self.midspan_m, self.wheel_points)
        flexibility = np.array([self.modes.point_values(self.deck, x, y) for x, y in self.wheel_points]).T \
            / self.modes.omega_rad_s[:, None] ** 2
        return [(deflection, static_deflection), (moment, static_moment)], flexibility

    def rows_for(self, in_contact) -> AffineRows:
        """The monitors, then the outputs (`_outputs`) in a contact configuration, kept per configuration."""
        if in_contact not in self._rows:
            self._rows[in_contact] = stack(self.monitors, self._outputs(in_contact))
        return self._rows[in_contact]

    def _outputs(self, in_contact) -> AffineRows:
        """Slab deflections, slab moments (mode acceleration: static series x the tire forces + the modes'
        part beyond their static response), wheel forces, wheel compressions."""
        n = self.system.size
        forces = [tire_force(tire, touching, n) for tire, touching in zip(self.system.tires, in_contact)]
        force_rows = np.array([r for r, _ in forces])
        force_offsets = np.array([o for _, o in forces])
        static_loads = np.array([t.static_load_N for t in self.system.tires])
        blocks, offsets = [], []
        for modal, static in self._slab_terms:
            truncated = modal @ self._flexibility                       # (slabs, wheels)
            rows = np.zeros((modal.shape[0], 2 * n))
            rows[:, self.vehicle_dofs:n] = modal
            rows += (static - truncated) @ force_rows
            blocks.append(rows)
            offsets.append(static @ force_offsets - truncated @ (force_offsets - static_loads))
        compressions = np.array([np.concatenate([t.compression, np.zeros(n)]) for t in self.system.tires])
        blocks += [force_rows, compressions]
        offsets += [force_offsets, np.array([t.static_compression_m for t in self.system.tires])]
        slabs = range(1, self.deck.slab_count + 1)
        names = tuple(f"slab{i}_deflection" for i in slabs) + tuple(f"slab{i}_moment" for i in slabs) + \
            tuple(f"{w}_force" for w in DECK_WHEELS) + tuple(f"{w}_compression" for w in DECK_WHEELS)
        return AffineRows(names, np.vstack(blocks), np.concatenate(offsets))

    def solver_for(self, in_contact) -> ExactSolver:
        if in_contact not in self._solvers:
            self._solvers[in_contact] = ExactSolver(self.system.configuration(in_contact))
        return self._solvers[in_contact]

    def static_wheel_loads_N(self) -> np.ndarray:
        """The standing vehicle's point loads [N] on the deck, per wheel (_standing_wheel_loads_N)."""
        return np.array([t.static_load_N for t in self.system.tires])

    def static_slab_moments_Nm(self) -> np.ndarray:
        """Each slab's mid-span moment [N m] under the vehicle standing on the deck (exact series)."""
        return self._slab_terms[1][1] @ self.static_wheel_loads_N()

    def solve(self, height_m: float):
        """The piecewise-exact solution of the drop from h (every wheel compression-only)."""
        height_m = self.params.check_bump_height(height_m)
        state = obstacle_state(self.system, height_m, self.system.tires[2:])
        values = self.monitors.rows @ state + self.monitors.offsets
        in_contact = tuple(bool(c) for c in contact_status(values[:, None], len(DECK_WHEELS))[:, 0])
        return integrate(self.solver_for, self.rows_for, state, in_contact, self.settings.times_s,
                         switching=DECK_WHEELS, max_changes=10**9, tires=DECK_WHEELS)

    def run(self, height_m: float) -> Response:
        """The shared Response for the governing slab (the largest peak mid-span moment), with every slab's
        histories and peaks in `slabs`; tire forces per axle (its two wheels' sum), compressions their mean."""
        solution = self.solve(height_m)
        times = self.settings.times_s
        values = solution.samples
        n = self.deck.slab_count
        deflections, moments = values[:n], values[n:2 * n]
        wheel_forces, wheel_compressions = values[2 * n:2 * n + 4], values[2 * n + 4:2 * n + 8]
        slabs = SlabHistories.of(deflections.T, moments.T, wheel_forces,
                                 [self._peak(solution, i, deflections[i]) for i in range(n)],
                                 [self._peak(solution, n + i, moments[i]) for i in range(n)])
        governing = slabs.governing
        forces, compressions = axle_histories(wheel_forces, wheel_compressions)
        return Response(
            model="modal_deck", height_m=float(height_m), time_s=times,
            midspan_deflection_m=deflections[governing], midspan_moment_Nm=moments[governing],
            front_tire_force_N=forces["front"], rear_tire_force_N=forces["rear"],
            front_tire_compression_m=compressions["front"], rear_tire_compression_m=compressions["rear"],
            contact=contact_events(self.params, times, forces, compressions),
            peak_midspan_deflection_m=slabs.peak_deflections_m[governing],
            peak_midspan_moment_Nm=slabs.peak_moments_Nm[governing],
            settings={"model": "modal_deck", "harmonic_count": self.settings.harmonic_count,
                      "mode_count": self.modes.count, "output_step_s": self.settings.output_step_s,
                      "duration_s": self.settings.duration_s, "beam_damping": self.settings.beam_damping,
                      "joint": self.deck.joint, "wheel_lines_y_m": list(self.deck.wheel_lines_y_m),
                      "vehicle_roll": self.settings.vehicle_roll, "roll_inertia_kg_m2": self.roll_inertia_kg_m2,
                      "contact_changes": [{"time_s": c.time_s, "tire": c.tire, "kind": c.kind}
                                          for c in solution.changes]},
            slabs=slabs,
        )

    def _peak(self, solution, row: int, samples) -> float:
        """The largest value of output row `row` (after the monitors), refined between samples (exact there)."""
        monitors = 2 * len(DECK_WHEELS)

        def signal(t):
            return solution.outputs(self.rows_for, t)[monitors + row]
        return refined_maximum(signal, self.settings.times_s, samples)[1]

    def peak_midspan_moment_Nm(self, height_m: float) -> float:
        """The governing slab's peak mid-span moment [N m] for h: the quantity of Eq. 18 on the deck."""
        return self.run(height_m).peak_midspan_moment_Nm


def simulate_drop(params, height_m: float, settings: DeckSettings = DeckSettings()) -> Response:
    return DeckModel(params, settings).run(height_m)
