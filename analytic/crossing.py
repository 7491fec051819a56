"""A crossing in modal coordinates: the girder's modes and the vehicle (or a verification load)
moving at a constant speed, compression-only tires following deck + obstacle profile.

An independent model for the crossing scenario (models/scenario.py), written from the
equations, not from either engine. All displacements down positive (y down, as the
method); the vehicle's from its unloaded state on a level, undeflected road.

    girder (equivalent beam m/phi, EI/phi, Eq. 1-5, mass-proportional damping):
        M_n (q_n'' + 2 zeta omega_1 q_n' + omega_n^2 q_n) = sum_i F_i phi_n(x_i(t)),  M_n = m l / (2 phi)
    tire i at x_i(t) = x_rear(t) + offset_i, deck w(x) = sum_n phi_n(x) q_n (0 off the span):
        compression d_i = u_i - w(x_i) + r(x_i),  rate d_i' = u_i' - dw/dt|_(x_i) + v r'(x_i),
        dw/dt|_(x_i) = sum_n (phi_n q_n' + v phi_n' q_n),
        F_i = k d_i + c d_i' while d_i > 0 and that force > 0, else 0
    half car (wheel u_f, u_r; body u_b; pitch theta, rear down positive):
        suspension compressions s_f = u_b - r_1 theta - u_f, s_r = u_b + r_2 theta - u_r;
        m_ti u_i'' = m_ti g + (k_ai s_i + c_ai s_i') - F_i; m_b u_b'' = m_b g - S_f - S_r;
        I theta'' = r_1 S_f - r_2 S_r.

Time stepping: Newmark's average acceleration (unconditionally stable, second order) on
the coupled linear system of each step, with the tires' contact states found by an
active-set iteration within the step. Outputs by mode acceleration: the exact static
state under the current tire forces plus the modal series of the dynamic remainder,
    y(x) = y_static(x; F) + sum_n phi_n(x) (q_n - q_n,static),
so that the moment converges with the modes as the deflection does.
"""

import functools
import math
from dataclasses import asdict, dataclass

import numpy as np

from models.response import Response
from models.scenario import Crossing, MovingForce, SprungMass
from models.settings import check_output_step

from .beam import mode_curvature_factors, mode_shapes, point_load_deflection_m, point_load_moment_Nm
from .half_car import FRONT_WHEEL, REAR_WHEEL, gravity_N, masses, suspension_matrices

MODEL = "analytic[crossing]"
MAX_ACTIVE_SET_ITERATIONS = 8


@dataclass(frozen=True)
class CrossingSettings:
    """Numerical settings of the modal crossing model."""

    mode_count: int = 20
    step_s: float = 5e-4
    output_step_s: float = 1e-3

    def __post_init__(self):
        if not isinstance(self.mode_count, int) or isinstance(self.mode_count, bool) or self.mode_count < 1:
            raise ValueError(f"mode_count = {self.mode_count!r}: expected a whole number >= 1")
        for name in ("step_s", "output_step_s"):
            value = getattr(self, name)
            if not isinstance(value, (int, float)) or not math.isfinite(value) or value <= 0:
                raise ValueError(f"{name} = {value!r}: expected a finite number > 0")
        check_output_step(self.output_step_s, self.step_s)


@dataclass
class CrossingTire:
    name: str
    offset_m: float
    dof: int            # the vehicle coordinate the tire pushes (the wheel, or the sprung mass)
    stiffness_N_m: float
    damping_N_s_m: float


class NewmarkCrossing:
    """The stepping of a crossing, whatever the structure (the girder here, the deck in analytic/deck_crossing.py):
    attributes mass, stiffness, damping, gravity [N] over the coordinates (the structure's first), tires
    (CrossingTire), n (the structure's coordinates), force_N (a moving force on the first tire's path, or 0); a
    coupling(times) of the tires' rows: {"x", "shapes", "g", "h", "r", "r_rate"} per time and tire."""

    def assembled(self, coupling: dict, k: int, active) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(K, C, F) of the linear system at step k with the given tire contact states."""
        K, C, F = self.stiffness.copy(), self.damping.copy(), self.gravity.copy()
        if self.force_N:
            F[:self.n] += self.force_N * coupling["shapes"][k, 0]
        for j, tire in enumerate(self.tires):
            if active[j]:
                g, h = coupling["g"][k, j], coupling["h"][k, j]
                K += np.outer(g, tire.stiffness_N_m * g + tire.damping_N_s_m * h)
                C += tire.damping_N_s_m * np.outer(g, g)
                F -= g * (tire.stiffness_N_m * coupling["r"][k, j] + tire.damping_N_s_m * coupling["r_rate"][k, j])
        return K, C, F

    @functools.cached_property
    def tire_laws(self) -> tuple[np.ndarray, np.ndarray]:
        """(k [N/m], c [N s/m]) of each tire."""
        return (np.array([tire.stiffness_N_m for tire in self.tires]),
                np.array([tire.damping_N_s_m for tire in self.tires]))

    def compressions(self, coupling: dict, k, state, velocity) -> tuple[np.ndarray, np.ndarray]:
        """(d, d') of every tire at step k (an index: state (coordinate,); or an array of steps: state (step,
        coordinate), d (step, tire))."""
        g, h = coupling["g"][k], coupling["h"][k]
        return (_rows_dot(g, state) + coupling["r"][k],
                _rows_dot(g, velocity) + _rows_dot(h, state) + coupling["r_rate"][k])

    def linear_forces(self, coupling, k, state, velocity) -> np.ndarray:
        """The tires' linear-law forces k d + c d' (meaningful where d > 0), and d; k as in compressions."""
        d, rate = self.compressions(coupling, k, state, velocity)
        stiffness, damping = self.tire_laws
        return np.where(d > 0, stiffness * d + damping * rate, -1.0), d

    def static_start(self, coupling) -> np.ndarray:
        """The static state at t = 0 with every tire on the road (an error if one would lift)."""
        K, _, F = self.assembled(coupling, 0, [True] * len(self.tires))
        state = np.linalg.solve(K, F)
        forces, _ = self.linear_forces(coupling, 0, state, np.zeros_like(state))
        if np.any(forces <= 0):
            raise ValueError("crossing: a tire carries no load in the static start; expected every tire on the road")
        return state

    def integrate(self, duration_s: float, step_s: float, output_step_s: float):
        """(coupling, [(state, velocity) every output step], steps per output) by Newmark's average acceleration."""
        per_output = int(round(output_step_s / step_s))
        steps = int(round(duration_s / step_s))
        coupling = self.coupling(np.arange(steps + 1) * step_s)
        x = self.static_start(coupling)
        v = np.zeros_like(x)
        active = [True] * len(self.tires)
        K, C, F = self.assembled(coupling, 0, active)
        a = np.linalg.solve(self.mass, F - K @ x - C @ v)
        states = [(x, v)]
        stepper = NewmarkStepper(self, coupling, step_s)
        for k in range(1, steps + 1):
            x, v, a, active = stepper.step(k, x, v, a, active)
            if k % per_output == 0:
                states.append((x, v))
        return coupling, states, per_output


def _rows_dot(rows: np.ndarray, vector: np.ndarray) -> np.ndarray:
    """rows . vector: (tire, n) . (n,), or per step (step, tire, n) . (step, n) -> (step, tire)."""
    return (rows @ vector[..., None])[..., 0]


class ModalCrossing(NewmarkCrossing):
    """The assembled system of one parameter set and one crossing on the equivalent girder."""

    def __init__(self, params, crossing: Crossing, settings: CrossingSettings):
        crossing.check_start(params)
        self.params, self.crossing, self.settings = params, crossing, settings
        b = params.bridge
        self.n = settings.mode_count
        self.span = b.span_m
        phi = b.distribution_coefficient
        modal_mass = b.mass_per_length_kg_m / phi * b.span_m / 2.0
        omegas = np.array([b.natural_frequency_rad_s(k) for k in range(1, self.n + 1)])
        self.modal_stiffness = modal_mass * omegas**2
        self.bending_stiffness = b.bending_stiffness_Nm2 / phi
        masses, stiffness, damping, gravity, self.tires = self._vehicle(params, crossing)
        size = self.n + len(masses)
        self.mass = np.diag(np.concatenate([np.full(self.n, modal_mass), masses]))
        self.stiffness = np.zeros((size, size))
        self.damping = np.zeros((size, size))
        self.stiffness[:self.n, :self.n] = np.diag(self.modal_stiffness)
        self.damping[:self.n, :self.n] = np.diag(np.full(self.n, 2 * b.damping_ratio * omegas[0] * modal_mass))
        self.stiffness[self.n:, self.n:] = stiffness
        self.damping[self.n:, self.n:] = damping
        self.gravity = np.concatenate([np.zeros(self.n), gravity])
        self.force_N = crossing.load.force_N if isinstance(crossing.load, MovingForce) else 0.0

    def _vehicle(self, params, crossing):
        """(masses, stiffness, damping, gravity force, tires) of the vehicle coordinates."""
        g = params.test.gravity_m_s2
        load = crossing.load
        if isinstance(load, MovingForce):
            return np.zeros(0), np.zeros((0, 0)), np.zeros((0, 0)), np.zeros(0), []
        if isinstance(load, SprungMass):
            tire = CrossingTire("rear", 0.0, self.n, load.stiffness_N_m, load.damping_N_s_m)
            return (np.array([load.mass_kg]), np.zeros((1, 1)), np.zeros((1, 1)), np.array([load.mass_kg * g]), [tire])
        v = params.vehicle  # the half-car's coordinates (analytic/half_car.py) after the n modes
        stiffness, damping = suspension_matrices(v)
        offsets = crossing.axle_offsets_m(params)
        tires = [CrossingTire("front", offsets["front"], self.n + FRONT_WHEEL, v.front_tire_stiffness_N_m,
                              v.front_tire_damping_N_s_m),
                 CrossingTire("rear", offsets["rear"], self.n + REAR_WHEEL, v.rear_tire_stiffness_N_m,
                              v.rear_tire_damping_N_s_m)]
        return masses(v), stiffness, damping, gravity_N(v, g), tires

    def coupling(self, times_s: np.ndarray) -> dict[str, np.ndarray]:
        """Per time and tire: x [m], g and h of d = g.x + r, d' = g.x' + h.x + v r', r and v r'.

        Off the span the deck does not move (phi_n = 0 there: the approach slabs)."""
        offsets = np.array([tire.offset_m for tire in self.tires] or [0.0])
        x = np.add.outer(self.crossing.rear_axle_x_m(times_s), offsets)          # (time, tire)
        on_span = (x > 0.0) & (x < self.span)
        wavenumbers = np.arange(1, self.n + 1) * np.pi / self.span
        shapes = np.where(on_span[..., None], np.sin(x[..., None] * wavenumbers), 0.0)
        slopes = np.where(on_span[..., None], wavenumbers * np.cos(x[..., None] * wavenumbers), 0.0)
        size = len(self.gravity)
        g = np.zeros(x.shape + (size,))
        g[..., :self.n] = -shapes
        for j, tire in enumerate(self.tires):
            g[:, j, tire.dof] = 1.0
        h = np.zeros_like(g)
        h[..., :self.n] = -slopes * self.crossing.speed_m_s
        return {"x": x, "shapes": shapes, "g": g, "h": h, "r": self.crossing.profile_at(x),
                "r_rate": self.crossing.profile_slope_at(x) * self.crossing.speed_m_s}


def simulate_crossing(params, crossing: Crossing, settings: CrossingSettings = CrossingSettings()) -> Response:
    """The crossing by Newmark's average acceleration; the shared Response (front tire zero for a one-point load)."""
    system = ModalCrossing(params, crossing, settings)
    coupling, states, per_output = system.integrate(crossing.duration_s, settings.step_s, settings.output_step_s)
    return _response(system, coupling, states, per_output, settings)


class NewmarkStepper:
    """Newmark's average acceleration on one crossing's system: each step's matrix M + dt/2 C + dt^2/4 K is the
    structure's and vehicle's constant part A plus one rank-one term per tire in contact (g_j against
    w_j = (dt/2 c_j + dt^2/4 k_j) g_j + dt^2/4 c_j h_j), solved by the Woodbury identity on A^-1 (formed once):
    (A + G^T W)^-1 b = y - Z (I + W Z)^-1 W y, y = A^-1 b, Z = A^-1 G^T; the same solution as the assembled
    system's LU (to round-off) in O(n^2) a step instead of O(n^3)."""

    def __init__(self, system, coupling: dict, step_s: float):
        self.system, self.coupling, self.dt = system, coupling, step_s
        dt = step_s
        self.base_inverse = np.linalg.inv(system.mass + dt / 2.0 * system.damping + dt * dt / 4.0 * system.stiffness)
        self.stiffness, self.damping = system.tire_laws

    def step(self, k: int, x, v, a, active):
        """(x, v, a, contact states) at step k from step k - 1, iterating the tires' contact states until they
        agree with the solution."""
        system, coupling, dt = self.system, self.coupling, self.dt
        predictor_x = x + dt * v + dt * dt / 4.0 * a
        predictor_v = v + dt / 2.0 * a
        force = system.gravity.copy()
        if system.force_N:
            force[:system.n] += system.force_N * coupling["shapes"][k, 0]
        free = self.base_inverse @ (force - system.stiffness @ predictor_x - system.damping @ predictor_v)
        g, h, r, r_rate = coupling["g"][k], coupling["h"][k], coupling["r"][k], coupling["r_rate"][k]
        for _ in range(MAX_ACTIVE_SET_ITERATIONS):
            a_new = self._acceleration(free, np.flatnonzero(active), g, h, r, r_rate, predictor_x, predictor_v)
            x_new = predictor_x + dt * dt / 4.0 * a_new
            v_new = predictor_v + dt / 2.0 * a_new
            state = list(system.linear_forces(coupling, k, x_new, v_new)[0] > 0)
            if state == active:
                return x_new, v_new, a_new, active
            active = state
        raise RuntimeError(f"{MODEL}: the tire contact states did not settle at t = {k * dt:.6g} s")

    def _acceleration(self, free, tires, g, h, r, r_rate, predictor_x, predictor_v):
        """The step's acceleration with the given tires in contact: A^-1 of the right-hand side less the tires'
        forces at the predictor, corrected by Woodbury for their terms in the matrix."""
        if not len(tires):
            return free
        dt, k, c = self.dt, self.stiffness[tires], self.damping[tires]
        rows, rates = g[tires], h[tires]
        forces = k * (rows @ predictor_x + r[tires]) + c * (rates @ predictor_x + rows @ predictor_v + r_rate[tires])
        weights = ((dt / 2.0 * c + dt * dt / 4.0 * k)[:, None] * rows) + (dt * dt / 4.0 * c)[:, None] * rates
        z = self.base_inverse @ rows.T
        y = free - z @ forces
        return y - z @ np.linalg.solve(np.eye(len(tires)) + weights @ z, weights @ y)


def _outputs(system, coupling, steps, states) -> tuple:
    """(mid-span deflection, moment, tire forces, tire compressions) at the given steps (forces and compressions
    (sample, tire)), by mode acceleration: the exact static state under the tires' forces (and a moving force)
    on the span plus the modal series of the dynamic remainder."""
    x = np.array([state for state, _ in states])
    linear, compressions = system.linear_forces(coupling, steps, x, np.array([velocity for _, velocity in states]))
    forces = np.maximum(linear, 0.0)
    positions = coupling["x"][steps][:, :len(system.tires)]
    loads = forces
    if system.force_N:  # a verification force carries no tire (ModalCrossing._vehicle)
        positions, loads = coupling["x"][steps][:, :1], np.full((len(steps), 1), system.force_N)
    loads = np.where((positions > 0.0) & (positions < system.span), loads, 0.0)
    midspan = system.span / 2.0
    span, n = system.span, system.n
    static_deflection = point_load_deflection_m(midspan, positions, loads, span, system.bending_stiffness).sum(axis=1)
    static_moment = point_load_moment_Nm(midspan, positions, loads, span).sum(axis=1)
    static_modes = np.einsum("st,stn->sn", loads, mode_shapes(positions, span, n)) / system.modal_stiffness
    dynamic = x[:, :n] - static_modes
    deflection = static_deflection + dynamic @ mode_shapes(midspan, span, n)
    phi = system.params.bridge.distribution_coefficient
    moment = phi * (static_moment + system.bending_stiffness * (dynamic @ mode_curvature_factors(midspan, span, n)))
    return deflection, moment, forces, compressions


def _response(system, coupling, states, per_output, settings) -> Response:
    from models.contact import contact_events

    steps = np.arange(len(states)) * per_output
    deflection, moment, tire_forces, tire_compressions = _outputs(system, coupling, steps, states)
    times = np.arange(len(states)) * settings.output_step_s
    forces = {tire: np.zeros(len(times)) for tire in ("front", "rear")}
    compressions = {tire: np.full(len(times), -1.0) for tire in ("front", "rear")}  # no tire: an open gap
    for j, tire in enumerate(system.tires):
        forces[tire.name] = tire_forces[:, j]
        compressions[tire.name] = tire_compressions[:, j]
    contact = contact_events(system.params, times, forces, compressions)
    return Response(model=MODEL, height_m=system.crossing.obstacle.height_m if system.crossing.obstacle else 0.0,
                    time_s=times, midspan_deflection_m=deflection, midspan_moment_Nm=moment,
                    front_tire_force_N=forces["front"], rear_tire_force_N=forces["rear"],
                    front_tire_compression_m=compressions["front"], rear_tire_compression_m=compressions["rear"],
                    contact=contact, peak_midspan_deflection_m=float(deflection.max()),
                    peak_midspan_moment_Nm=float(moment.max()),
                    settings={"model": MODEL, **asdict(settings), "scenario": "crossing",
                              "crossing": _crossing_summary(system.crossing)})


def _crossing_summary(crossing: Crossing) -> dict:
    return {"speed_m_s": crossing.speed_m_s, "rear_axle_start_m": crossing.rear_axle_start_m,
            "duration_s": crossing.duration_s,
            "obstacle": asdict(crossing.obstacle) if crossing.obstacle else None,
            "load": {type(crossing.load).__name__: asdict(crossing.load)} if crossing.load else None}
