"""modal_deck's crossing: the half-car (or a moving force) at a constant speed over the deck of slabs.

The structure's coordinates are the deck's modes (analytic/deck_modes.py, unit generalised mass), damped as in
the drop (analytic/deck.py); the vehicle is the half-car of analytic/half_car.py with each axle's tire split onto
its two wheel lines (half the stiffness and damping each, each compression-only), rigid in roll or with the roll
free (models/deck.py); its coordinates from its unloaded state on a level, undeflected road, down positive:

    u = [q_1 .. q_N, y_t1, y_t2, y_b, theta, (phi)],
    tire j at (x_j(t), y_j): compression d_j = y_t + (y_j - y_c) phi - sum_n Phi_n(x_j, y_j) q_n + r(x_j),
    Phi_n(x, y) = sin(k_n pi x / l) S_n(y) on the span, 0 off it (the approach slabs),

stepped as the girder's crossing (analytic/crossing.py: Newmark's average acceleration, the tires' active set).
A MovingForce rides the vehicle's centre line. Outputs at every slab's mid-span by mode acceleration: the exact
static series under the tires' instantaneous forces at their positions (deck_modes.static_influence) plus the
modes' dynamic remainder.
"""

import numpy as np

from models.contact import contact_events
from models.deck import DECK_WHEELS, SlabHistories, axle_histories, roll_inertia_kg_m2, wheel_points, wheel_tires
from models.response import Response
from models.scenario import Crossing, MovingForce
from models.settings import check_output_step

from .crossing import CrossingTire, NewmarkCrossing
from .deck import DeckSettings, check_deck_inputs, modal_damping_ratios
from .deck_modes import STATIC_HARMONICS, deck_modes, load_vector, static_influence
from .half_car import FRONT_WHEEL, REAR_WHEEL, VEHICLE_DOFS, gravity_N, masses, suspension_matrices

MODEL = "modal_deck"
OUTPUT_BLOCK = 128  # samples per block of the static series' evaluation (128 x 4001 harmonics x 4 paths)


class DeckCrossing(NewmarkCrossing):
    """The assembled deck and vehicle of one parameter set (with its [deck]) and one crossing."""

    def __init__(self, params, crossing: Crossing, settings: DeckSettings):
        check_deck_inputs(params)
        crossing.check_start(params)
        check_output_step(settings.output_step_s, settings.crossing_step_s, "crossing_step_s")
        if crossing.load is not None and not isinstance(crossing.load, MovingForce):
            raise ValueError(f"{MODEL}: a crossing's load {type(crossing.load).__name__}: the deck carries the "
                             "vehicle or a MovingForce")
        self.params, self.crossing, self.settings, self.deck = params, crossing, settings, params.deck
        self.span = params.bridge.span_m
        self.modes = deck_modes(self.deck, self.span, settings.harmonic_count)
        self.n = self.modes.count
        omega = self.modes.omega_rad_s
        vehicle_masses, vehicle_stiffness, vehicle_damping, vehicle_gravity = self._vehicle(settings)
        size = self.n + len(vehicle_masses)
        self.mass = np.diag(np.concatenate([np.ones(self.n), vehicle_masses]))
        self.stiffness, self.damping = np.zeros((size, size)), np.zeros((size, size))
        self.stiffness[:self.n, :self.n] = np.diag(omega**2)
        self.damping[:self.n, :self.n] = np.diag(2.0 * modal_damping_ratios(self.modes, params, settings.beam_damping)
                                                 * omega)
        self.stiffness[self.n:, self.n:], self.damping[self.n:, self.n:] = vehicle_stiffness, vehicle_damping
        self.gravity = np.concatenate([np.zeros(self.n), vehicle_gravity])
        self.force_N = crossing.load.force_N if isinstance(crossing.load, MovingForce) else 0.0
        self.lines_y_m = self._lines()
        self.levers_m = [lever for _, _, lever in wheel_tires(params).values()] if self.tires else []
        self.line_shapes = np.array([self.modes.shapes @ load_vector(self.deck, y) for y in self.lines_y_m])
        midspan = self.span / 2.0
        deflection, moment = static_influence(self.deck, self.span, midspan, self.lines_y_m)  # (k, slab, path)
        self.static_rows = np.vstack([c.transpose(1, 0, 2).reshape(self.deck.slab_count, -1) for c in (deflection, moment)])
        self.slab_deflection, self.slab_moment = self.modes.slab_rows(self.deck, midspan)

    def _vehicle(self, settings):
        """(masses, stiffness, damping, gravity) of the vehicle's coordinates; self.tires (none for a force)."""
        if isinstance(self.crossing.load, MovingForce):
            self.tires, self.roll_dof = [], None
            return np.zeros(0), np.zeros((0, 0)), np.zeros((0, 0)), np.zeros(0)
        v, g = self.params.vehicle, self.params.test.gravity_m_s2
        roll = roll_inertia_kg_m2(MODEL, self.params, settings.vehicle_roll)
        self.roll_dof = None if roll is None else self.n + VEHICLE_DOFS
        offsets = self.crossing.axle_offsets_m(self.params)
        laws = wheel_tires(self.params)
        self.tires = []
        for wheel, (name, _, _) in wheel_points(self.params).items():
            k, c, _ = laws[wheel]
            dof = FRONT_WHEEL if name == "front" else REAR_WHEEL
            self.tires.append(CrossingTire(wheel, offsets[name], self.n + dof, k, c))
        count = VEHICLE_DOFS + (roll is not None)
        stiffness, damping = np.zeros((count, count)), np.zeros((count, count))
        stiffness[:VEHICLE_DOFS, :VEHICLE_DOFS], damping[:VEHICLE_DOFS, :VEHICLE_DOFS] = suspension_matrices(v)
        extra = [] if roll is None else [roll]
        return (np.concatenate([masses(v), extra]), stiffness, damping,
                np.concatenate([gravity_N(v, g), np.zeros(len(extra))]))

    def _lines(self) -> list[float]:
        """y of each path: the tires' wheel lines (DECK_WHEELS' order), or the centre line for a force."""
        if not self.tires:
            return [self.deck.vehicle_centre_y_m]
        return [y for _, _, y in wheel_points(self.params).values()]

    def coupling(self, times_s: np.ndarray) -> dict[str, np.ndarray]:
        """Per time and path: x [m], the modes' values there (shapes), g and h of d = g.u + r, d' = g.u' + h.u + v r'."""
        offsets = np.array([tire.offset_m for tire in self.tires] or [0.0])
        x = np.add.outer(self.crossing.rear_axle_x_m(times_s), offsets)                 # (time, path)
        on_span = ((x > 0.0) & (x < self.span))[..., None]
        wavenumber = self.modes.harmonic * np.pi / self.span
        along = np.sin(x[..., None] * wavenumber)
        shapes = np.where(on_span, along * self.line_shapes, 0.0)                        # (time, path, mode)
        slopes = np.where(on_span, np.cos(x[..., None] * wavenumber) * wavenumber * self.line_shapes, 0.0)
        g = np.zeros(x.shape + (len(self.gravity),))
        g[..., :self.n] = -shapes
        for j, tire in enumerate(self.tires):
            g[:, j, tire.dof] = 1.0
            if self.roll_dof is not None:
                g[:, j, self.roll_dof] = self.levers_m[j]
        h = np.zeros_like(g)
        h[..., :self.n] = -slopes * self.crossing.speed_m_s
        return {"x": x, "shapes": shapes, "g": g, "h": h, "r": self.crossing.profile_at(x),
                "r_rate": self.crossing.profile_slope_at(x) * self.crossing.speed_m_s}

    def tire_outputs(self, coupling, steps, states):
        """(the paths' forces [N], the tires' compressions [m]), (sample, path) and (sample, tire), at the steps of
        the states [(x, v), ...]."""
        if not self.tires:
            return np.full((len(steps), 1), self.force_N), np.zeros((len(steps), 0))
        linear, compressions = self.linear_forces(coupling, steps, np.array([x for x, _ in states]),
                                                  np.array([v for _, v in states]))
        return np.maximum(linear, 0.0), compressions

    def slab_outputs(self, coupling, steps, states, forces) -> tuple[np.ndarray, np.ndarray]:
        """(deflections [m], moments [N m]) of every slab's mid-span, (sample, slab), at the given steps by mode
        acceleration: the static series under the paths' forces (sample, path) at their positions, plus the
        modes' remainder beyond their static response. In blocks of samples (the series has 4001 harmonics)."""
        x = coupling["x"][steps]
        loads = np.where((x > 0.0) & (x < self.span), forces, 0.0)
        static = np.empty((len(steps), 2 * self.deck.slab_count))
        for block in range(0, len(steps), OUTPUT_BLOCK):
            part = slice(block, block + OUTPUT_BLOCK)
            weights = harmonic_sines(np.pi * x[part] / self.span, STATIC_HARMONICS) * loads[part, None, :]
            static[part] = weights.reshape(len(weights), -1) @ self.static_rows.T
        modal = np.einsum("sl,slm->sm", loads, coupling["shapes"][steps]) / self.modes.omega_rad_s**2
        dynamic = np.array([q[:self.n] for q, _ in states]) - modal
        deflection, moment = np.split(static, 2, axis=1)
        return deflection + dynamic @ self.slab_deflection.T, moment + dynamic @ self.slab_moment.T


def harmonic_sines(theta: np.ndarray, count: int) -> np.ndarray:
    """sin(k theta) for k = 1..count, shape (sample, k, path) from theta (sample, path): the imaginary parts of the
    powers of e^(i theta), a cumulative product (a third of sin's time; round-off about count x 1e-16)."""
    unit = np.exp(1j * theta)[:, None, :]
    return np.cumprod(np.broadcast_to(unit, (theta.shape[0], count, theta.shape[1])), axis=1).imag


def simulate_deck_crossing(params, crossing: Crossing, settings: DeckSettings = DeckSettings()) -> Response:
    """The crossing on the deck; the shared Response for the governing slab, every slab's in `slabs`."""
    system = DeckCrossing(params, crossing, settings)
    coupling, states, per_output = system.integrate(crossing.duration_s, settings.crossing_step_s,
                                                    settings.output_step_s)
    steps = np.arange(len(states)) * per_output
    forces_N, tire_compressions = system.tire_outputs(coupling, steps, states)
    deflections, moments = system.slab_outputs(coupling, steps, states, forces_N)
    times = steps * settings.crossing_step_s
    if system.tires:
        wheel_forces, wheel_compressions = forces_N.T, tire_compressions.T
    else:  # a moving force: no tire (an open gap, as the girder's crossing)
        wheel_forces, wheel_compressions = np.zeros((len(DECK_WHEELS), len(times))), -np.ones((len(DECK_WHEELS), len(times)))
    slabs = SlabHistories.of(deflections, moments, wheel_forces)
    forces, compressions = axle_histories(wheel_forces, wheel_compressions)
    governing = slabs.governing
    return Response(
        model=MODEL, height_m=crossing.obstacle.height_m if crossing.obstacle else 0.0, time_s=times,
        midspan_deflection_m=deflections[:, governing], midspan_moment_Nm=moments[:, governing],
        front_tire_force_N=forces["front"], rear_tire_force_N=forces["rear"],
        front_tire_compression_m=compressions["front"], rear_tire_compression_m=compressions["rear"],
        contact=contact_events(params, times, forces, compressions),
        peak_midspan_deflection_m=slabs.peak_deflections_m[governing],
        peak_midspan_moment_Nm=slabs.peak_moments_Nm[governing],
        settings={"model": MODEL, "scenario": "crossing", "harmonic_count": settings.harmonic_count,
                  "mode_count": system.n, "step_s": settings.crossing_step_s, "output_step_s": settings.output_step_s,
                  "beam_damping": settings.beam_damping, "vehicle_roll": settings.vehicle_roll,
                  "joint": params.deck.joint, "speed_m_s": crossing.speed_m_s},
        slabs=slabs,
    )
