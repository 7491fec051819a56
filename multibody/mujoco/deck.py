"""MuJoCo model of the drop on a deck of slabs (models/deck.py; the document: deck_mjcf.py).

The tires are computed here, one per wheel line under each axle, by the engines' one compression-only law
(common.released_tire_force, on arrays: f = k c + d c' while compressed and compressive, else 0; half the axle's
k and d each), from the tire point's and the deck point's heights and vertical velocities, and
applied each step as equal and opposite vertical forces (mj_applyFT). The static state on the obstacle: Newton
on qacc(q) = 0 (finite-difference Jacobian, static.py's) with both tires two-sided and the rear ones h higher;
then the obstacle is removed and the system is stepped (semi-implicit Euler) at step_s.
"""

import bisect
import dataclasses
import math
from dataclasses import asdict, dataclass

import mujoco
import numpy as np

from models.errors import EngineError
from models.settings import EngineSettings, check_choice, check_output_step, check_positive

from models.deck import DECK_WHEELS, VEHICLE_ROLL, roll_inertia_kg_m2, wheel_points

from ..common import check_axles_inside_span, deck_response, half_sine_nodal_loads_N, LINE_LOAD_N_M, released_tire_force
from . import static
from .deck_mjcf import WHEEL_AXLE, damper_sites, deck_mjcf, link_name, station_body
from .mjcf import SOLVERS, chain_layout
from .settings import ENGINE

STEP_S = 2e-4       # 20 links of the Section 5 slab: the zig-zag mode's omega dt = 1.66 (stable below 2)
MAX_ZIGZAG_OMEGA_DT = 1.9  # the explicit hinges' stability margin: a step with more is refused
STATIC_TOLERANCE_M = 1e-10


@dataclass(frozen=True)
class MujocoDeckSettings(EngineSettings):
    """link_count links per slab; step_s the time step (None: STEP_S); output_step_s a multiple of it; solver
    MuJoCo's constraint solver in the stepping (PGS: the same forces as Newton here, cheaper per step)."""

    link_count: int = 20
    output_step_s: float = 1e-3
    solver: str = "PGS"
    vehicle_roll: str = "rigid"

    def __post_init__(self):
        super().__post_init__()
        check_positive("link_count", self.link_count, integer=True)
        check_choice("vehicle_roll", self.vehicle_roll, VEHICLE_ROLL)
        check_positive("output_step_s", self.output_step_s)
        check_choice("solver", self.solver, SOLVERS)
        check_output_step(self.output_step_s, self.step, "the step")

    @property
    def step(self) -> float:
        return self.step_s or STEP_S

    def check_inputs(self, params) -> None:
        if params.deck is None:
            raise ValueError(f"{ENGINE}_deck: {params.name} has no [deck] (models/README.md)")
        if self.span_outputs or self.acceleration_stations_m or self.front_tire != "compression_only":
            raise ValueError(f"{ENGINE}_deck: span outputs, acceleration sensors and a two-sided front tire are not "
                             "modelled on the deck")
        check_axles_inside_span(params, ENGINE)
        roll_inertia_kg_m2(f"{ENGINE}_deck", params, self.vehicle_roll)
        self.check_step(params)

    def model(self, params, layout):
        """The MjModel of the drop (check_inputs first)."""
        roll = roll_inertia_kg_m2(f"{ENGINE}_deck", params, self.vehicle_roll)
        return mujoco.MjModel.from_xml_string(deck_mjcf(params, layout, self.step, self.beam_damping, self.solver, roll))

    def check_step(self, params) -> None:
        """The bending hinges are explicit: omega dt of the chain's zig-zag mode, (48 EI / (m dx^4))^0.5 dt, below
        MAX_ZIGZAG_OMEGA_DT for every slab (a ValueError names the step to use)."""
        dx = params.bridge.span_m / self.link_count
        deck = params.deck
        omega = max(math.sqrt(48.0 * ei / (m * dx**4)) for ei, m in zip(deck.slab_bending_stiffnesses_Nm2,
                                                                          deck.slab_masses_kg_m))
        if omega * self.step > MAX_ZIGZAG_OMEGA_DT:
            raise ValueError(f"{ENGINE}_deck: step {self.step} s with {self.link_count} links: the chain's zig-zag "
                             f"mode ({omega:.4g} rad/s) needs a step <= {MAX_ZIGZAG_OMEGA_DT / omega:.3g} s")


class DeckTires:
    """The four tires of the drop as applied forces: compression = r - (z_tire + y_s phi - z_deck) [m], down
    positive, r the obstacle under the rear tires until the release (phi the vehicle's roll hinge about +x where it
    has one, y_s the tire's offset from the centre line); each deck point a site on the body at its station."""

    def __init__(self, model, data, params, height_m: float):
        self.model, self.data = model, data
        v = params.vehicle
        axle = {"front": (v.front_tire_stiffness_N_m, v.front_tire_damping_N_s_m),
                "rear": (v.rear_tire_stiffness_N_m, v.rear_tire_damping_N_s_m)}
        self.tires = []  # (tire site, wheel body, k, c, axle)
        for wheel in DECK_WHEELS:
            name, side = wheel.split("_")
            k, c = axle[name]
            self.tires.append((model.site(f"tire_{name}_{side}").id, model.body(WHEEL_AXLE[name]).id, k / 2.0, c / 2.0,
                               name))
        self.stiffness = np.array([t[2] for t in self.tires])
        self.damping_N_s_m = np.array([t[3] for t in self.tires])
        half = params.deck.track_width_m / 2.0
        self.offsets_m = np.array([half if wheel.endswith("right") else -half for wheel in DECK_WHEELS])
        roll = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, "vehicle_roll")  # -1: rigid in roll
        self.roll = None if roll < 0 else (int(model.jnt_qposadr[roll]), int(model.jnt_dofadr[roll]))
        self.obstacle_m = height_m
        self.two_sided = True
        self.damping = None  # the generalised damping matrix of the stepping (damping_matrix), none in the statics
        self.velocity = np.zeros(6)
        self._sites = [model.site(f"deck_{wheel}").id for wheel in DECK_WHEELS] if height_m is not None else []

    def release(self) -> None:
        self.obstacle_m, self.two_sided = 0.0, False

    def deck_points(self) -> list[tuple[float, float, int | None, np.ndarray | None]]:
        """Per tire (z [m], vertical velocity [m/s], body or None, world point) of the deck point under it."""
        m, d, points = self.model, self.data, []
        for site in self._sites:
            mujoco.mj_objectVelocity(m, d, mujoco.mjtObj.mjOBJ_SITE, site, self.velocity, 0)
            points.append((d.site_xpos[site][2], self.velocity[5], int(m.site_bodyid[site]), d.site_xpos[site].copy()))
        return points

    def road(self) -> tuple[np.ndarray, np.ndarray]:
        """(r, its rate) under each tire [m, m/s]: the obstacle under the rear tires (none after the release)."""
        return np.array([self.obstacle_m if t[4] == "rear" else 0.0 for t in self.tires]), np.zeros(len(self.tires))

    def state(self) -> tuple[np.ndarray, np.ndarray, list]:
        """(compressions [m], their rates [m/s], the deck points) of the tires at the current kinematics."""
        m, d = self.model, self.data
        points = self.deck_points()
        road, road_rate = self.road()
        heights, rates = [], []
        for (site, *_), (z_deck, v_deck, _, _) in zip(self.tires, points):
            mujoco.mj_objectVelocity(m, d, mujoco.mjtObj.mjOBJ_SITE, site, self.velocity, 0)
            heights.append(d.site_xpos[site][2] - z_deck)
            rates.append(v_deck - self.velocity[5])
        roll, roll_rate = (0.0, 0.0) if self.roll is None else (d.qpos[self.roll[0]], d.qvel[self.roll[1]])
        return (road - np.array(heights) - self.offsets_m * roll, road_rate + np.array(rates) - self.offsets_m * roll_rate,
                points)

    def compressions(self) -> np.ndarray:
        return self.state()[0]

    def forces_N(self, state=None) -> np.ndarray:
        """Each tire's force [N], compression positive (the released law, or two-sided before release)."""
        compression, rate, _ = self.state() if state is None else state
        if self.two_sided:
            return self.stiffness * compression + self.damping_N_s_m * rate
        return released_tire_force(compression, rate, self.stiffness, self.damping_N_s_m, np.sign)

    def apply(self) -> np.ndarray:
        """The tire forces and the beam's mass-proportional damping (`damping`, generalised) into qfrc_applied (the
        state's kinematics computed); returns the tire forces."""
        d = self.data
        d.qfrc_applied[:] = 0.0 if self.damping is None else -(self.damping @ d.qvel)
        state = self.state()
        forces = self.forces_N(state)
        for (tire, wheel_body, *_), (_, _, body, point), force in zip(self.tires, state[2], forces):
            mujoco.mj_applyFT(self.model, d, np.array([0.0, 0.0, force]), np.zeros(3), d.site_xpos[tire].copy(),
                              wheel_body, d.qfrc_applied)
            if body is not None and force:
                mujoco.mj_applyFT(self.model, d, np.array([0.0, 0.0, -force]), np.zeros(3), point, body,
                                  d.qfrc_applied)
        if self.roll is not None:  # an upward force at y_s turns the vehicle about +x by y_s F
            d.qfrc_applied[self.roll[1]] += self.offsets_m @ forces
        return forces


class CrossingDeckTires(DeckTires):
    """The four tires of a crossing: each deck point moves with the truck, x_j(t) = x_rear(t) + its axle's offset,
    on its wheel line: on the span, the point of the slab's body that contains it (rigid between its hinges; its
    vertical velocity the material point's, as the girder crossing's road); off it, the rigid approach (0). The
    road r(x) is the block's profile, its rate r'(x) v."""

    def __init__(self, model, data, params, crossing, layout):
        super().__init__(model, data, params, None)
        self.crossing, self.span_m = crossing, params.bridge.span_m
        self.stations_m = [float(x) for x in layout.stations_m]  # plain floats: looked up at every step
        deck = params.deck
        self.offsets_x_m = [crossing.axle_offsets_m(params)[t[4]] for t in self.tires]
        self.lines = [(deck.slab_at(y), y - deck.centres_y_m[deck.slab_at(y)]) for _, _, y in
                      wheel_points(params).values()]
        mujoco.mj_kinematics(model, data)  # the bodies' frames at rest (the chains straight at qpos = 0)
        self.frames_x_m = {}
        for slab in range(deck.slab_count):
            for link in range(len(layout.lengths_m)):
                for half in ("lower", "upper"):
                    body = model.body(link_name(slab, link, half)).id
                    self.frames_x_m[(slab, link, half)] = (body, float(data.xpos[body][0]))
        self.jacobian = np.zeros((3, model.nv))
        self.obstacle_m = 0.0

    def positions_m(self) -> list[float]:
        x_rear = float(self.crossing.rear_axle_x_m(self.data.time))
        return [x_rear + offset for offset in self.offsets_x_m]

    def deck_points(self):
        m, d, points = self.model, self.data, []
        for x, (slab, offset_y) in zip(self.positions_m(), self.lines):
            if not 0.0 < x < self.span_m:
                points.append((0.0, 0.0, None, None))
                continue
            link = min(bisect.bisect_right(self.stations_m, x) - 1, len(self.stations_m) - 2)  # the link over x
            middle = 0.5 * (self.stations_m[link] + self.stations_m[link + 1])
            body, frame_x = self.frames_x_m[(slab, link, "lower" if x < middle else "upper")]
            point = d.xpos[body] + d.xmat[body].reshape(3, 3) @ np.array([x - frame_x, offset_y, 0.0])
            mujoco.mj_jac(m, d, self.jacobian, None, point, body)
            points.append((point[2], self.jacobian[2] @ d.qvel, body, point))
        return points

    def road(self):
        if self.crossing.obstacle is None:
            return np.zeros(len(self.tires)), np.zeros(len(self.tires))
        pairs = [self.crossing.obstacle.height_slope(x) for x in self.positions_m()]
        return np.array([r for r, _ in pairs]), np.array([slope for _, slope in pairs]) * self.crossing.speed_m_s


def simulate_deck_crossing(params, crossing, settings: MujocoDeckSettings = MujocoDeckSettings()):
    """The truck crossing the deck at speed over the block (models/scenario.py Crossing): the static state at the
    start with every tire on the road, then the crossing; the shared Response of the governing slab."""
    settings.check_inputs(params)
    crossing.check_start(params)
    if crossing.load is not None:
        raise ValueError(f"{ENGINE}_deck: a crossing's load {type(crossing.load).__name__}: the deck carries the vehicle")
    layout = chain_layout(params, settings.link_count)
    m = settings.model(params, layout)
    d = mujoco.MjData(m)
    tires = CrossingDeckTires(m, d, params, crossing, layout)
    solve_static(m, d, tires)
    if np.any(tires.forces_N() <= 0.0):
        raise ValueError(f"{ENGINE}_deck: a tire carries no load at the crossing's start; expected every tire on the road")
    tires.two_sided = False
    if settings.beam_damping == "mass_proportional" and params.bridge.damping_ratio > 0:
        tires.damping = damping_matrix(m, d, damper_sites(params, layout))
    height = crossing.obstacle.height_m if crossing.obstacle else 0.0
    return _record(m, d, params, height, dataclasses.replace(settings, duration_s=crossing.duration_s), layout, tires)


def solve_static(m, d, tires: DeckTires) -> None:
    """The girder model's static Newton (static.solve_static) with the tires (two-sided) applied before every
    forward evaluation."""
    def forward(model, data):
        mujoco.mj_kinematics(model, data)
        mujoco.mj_comPos(model, data)
        tires.apply()
        mujoco.mj_forward(model, data)

    static.solve_static(m, d, tolerance_m=STATIC_TOLERANCE_M, forward=forward)


def _initial_pose(m, d, params, height_m: float) -> None:
    v = params.vehicle
    d.qpos[:] = 0.0
    d.qpos[m.joint("rear_wheel_z").qposadr[0]] = height_m
    d.qpos[m.joint("body_z").qposadr[0]] = height_m * v.front_axle_to_body_centre_m / v.axle_spacing_m
    d.qpos[m.joint("body_pitch").qposadr[0]] = np.arcsin(height_m / v.axle_spacing_m)


def simulate_deck_drop(params, height_m: float, settings: MujocoDeckSettings = MujocoDeckSettings()):
    """Static state on the obstacle of height h, then the drop; the shared Response of the governing slab (every
    slab's in `slabs`)."""
    height_m = params.check_bump_height(height_m)
    settings.check_inputs(params)
    layout = chain_layout(params, settings.link_count)
    m = settings.model(params, layout)
    d = mujoco.MjData(m)
    tires = DeckTires(m, d, params, height_m)
    _initial_pose(m, d, params, height_m)
    solve_static(m, d, tires)
    tires.release()
    if settings.beam_damping == "mass_proportional" and params.bridge.damping_ratio > 0:
        tires.damping = damping_matrix(m, d, damper_sites(params, layout))
    return _record(m, d, params, height_m, settings, layout, tires)


def damping_matrix(m, d, sites) -> np.ndarray:
    """C = sum_s c_s j_s^T j_s [generalised], j_s the vertical row of site s's Jacobian at the static state: the
    grounded vertical dampers of deck_mjcf.damper_sites (small rotations: C constant; explicit in the stepping,
    2 zeta omega_r dt ~ 1e-3)."""
    damping = np.zeros((m.nv, m.nv))
    rows = np.zeros((3, m.nv))
    for name, c in sites:
        mujoco.mj_jacSite(m, d, rows, None, m.site(name).id)
        damping += c * np.outer(rows[2], rows[2])
    return damping


def _record(m, d, params, height_m, settings, layout, tires):
    """Step and sample every output_step_s until settings.duration_s (d.time from 0: the release, or the start)."""
    deck = params.deck
    midspan = layout.station(params.bridge.span_m / 2.0)
    bodies = [m.body(station_body(i, midspan, layout)).id for i in range(deck.slab_count)]
    count = int(round(settings.duration_s / settings.output_step_s)) + 1
    steps = int(round(settings.output_step_s / settings.step))
    deflections, moments = np.empty((count, deck.slab_count)), np.empty((count, deck.slab_count))
    forces, compressions = np.empty((4, count)), np.empty((4, count))
    for k in range(count):
        if k:
            for _ in range(steps):
                tires.apply()
                mujoco.mj_step(m, d)
                mujoco.mj_kinematics(m, d)
                mujoco.mj_comPos(m, d)
            if not np.all(np.isfinite(d.qpos)) or d.warning.number.any():
                raise EngineError(ENGINE, d.time, "the deck's state became non-finite or MuJoCo warned (step?)")
        deflections[k] = -d.xpos[bodies, 2]
        moments[k] = midspan_moments_Nm(m, d, params, layout)
        state = tires.state()
        forces[:, k], compressions[:, k] = tires.forces_N(state), state[0]
    return deck_response(ENGINE + "_deck", params, height_m, np.arange(count) * settings.output_step_s, deflections,
                         moments, forces, compressions, settings={"engine": ENGINE, "mujoco_version": mujoco.__version__,
                                                                  **asdict(settings), "step_used_s": settings.step})


def midspan_moments_Nm(m, d, params, layout) -> np.ndarray:
    """Each slab's mid-span moment [N m, sagging positive]: its bending hinge's spring, EI / dx times the angle."""
    deck = params.deck
    midspan = layout.station(params.bridge.span_m / 2.0)
    hinges = [m.joint(f"s{i}_bend{midspan}").qposadr[0] for i in range(deck.slab_count)]
    lengths = layout.lengths_m
    per_radian = np.array(deck.slab_bending_stiffnesses_Nm2) / (0.5 * (lengths[midspan - 1] + lengths[midspan]))
    return per_radian * d.qpos[hinges]


def line_load_slab_moments_Nm(params, loaded_slab: int, settings: MujocoDeckSettings = MujocoDeckSettings(),
                              amplitude_N_m: float = LINE_LOAD_N_M) -> np.ndarray:
    """Every slab's mid-span moment [N m] in the static state under p sin(pi x / l) [N/m, down] on slab
    `loaded_slab`'s centre line (lumped on its stations: common.half_sine_nodal_loads_N), by the drop's static
    Newton on the slabs' coordinates (the vehicle, standing nowhere, left out)."""
    settings.check_inputs(params)
    layout = chain_layout(params, settings.link_count)
    m = settings.model(params, layout)
    d = mujoco.MjData(m)
    loads = half_sine_nodal_loads_N(layout.stations_m, amplitude_N_m)
    bodies = [m.body(station_body(loaded_slab, j, layout)).id for j in range(1, len(loads) - 1)]

    def forward(model, data):
        mujoco.mj_kinematics(model, data)
        mujoco.mj_comPos(model, data)
        data.qfrc_applied[:] = 0.0
        for body, load in zip(bodies, loads[1:-1]):
            mujoco.mj_applyFT(model, data, np.array([0.0, 0.0, -load]), np.zeros(3), data.xpos[body].copy(), body,
                              data.qfrc_applied)
        mujoco.mj_forward(model, data)

    slabs = [m.jnt_dofadr[j] for j in range(m.njnt) if m.joint(j).name[0] == "s"]  # s<i>_...: not the vehicle's
    static.solve_static(m, d, dofs=slabs, tolerance_m=STATIC_TOLERANCE_M, forward=forward)
    return midspan_moments_Nm(m, d, params, layout)


def deck_frequencies_Hz(params, settings: MujocoDeckSettings = MujocoDeckSettings(), count: int = 10) -> np.ndarray:
    """The lowest `count` undamped frequencies [Hz] of the deck alone (no vehicle), linearised about the straight
    chains: MuJoCo's mass matrix M, the hinges' stiffnesses K (diagonal: the chains carry no other spring), the
    equalities' fixed tendons as exact constraint rows G (their coefficients); K and M projected on G's null space
    (SVD), K phi = omega^2 M phi."""
    from scipy.linalg import eigh, null_space

    settings.check_inputs(params)
    layout = chain_layout(params, settings.link_count)
    m = settings.model(params, layout)
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    mass = np.zeros((m.nv, m.nv))
    mujoco.mj_fullM(m, d, mass)
    stiffness = np.zeros(m.nv)
    stiffness[m.jnt_dofadr] = m.jnt_stiffness
    rows = np.zeros((int(np.count_nonzero(m.eq_type == mujoco.mjtEq.mjEQ_TENDON)), m.nv))
    for row, tendon in enumerate(m.eq_obj1id[m.eq_type == mujoco.mjtEq.mjEQ_TENDON]):
        for wrap in range(m.tendon_adr[tendon], m.tendon_adr[tendon] + m.tendon_num[tendon]):
            rows[row, m.jnt_dofadr[m.wrap_objid[wrap]]] += m.wrap_prm[wrap]
    dofs = [m.jnt_dofadr[j] for j in range(m.njnt) if m.joint(j).name[0] == "s"]  # s<i>_...: not the vehicle's
    basis = null_space(rows[:, dofs])
    squares = eigh(basis.T @ np.diag(stiffness[dofs]) @ basis, basis.T @ mass[np.ix_(dofs, dofs)] @ basis,
                   eigvals_only=True)
    return np.sqrt(squares[:count]) / (2.0 * np.pi)
