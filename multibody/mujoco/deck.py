"""MuJoCo model of the drop on a deck of slabs, and of a crossing of it (models/deck.py; the document:
deck_mjcf.py; the tires, forces applied each step: deck_tires.py). The static state on the obstacle: Newton
on qacc(q) = 0 (finite-difference Jacobian, static.py's) with both tires two-sided and the rear ones h higher;
then the obstacle is removed and the system is stepped (semi-implicit Euler) at step_s.
"""

import dataclasses
import math
from dataclasses import asdict, dataclass

import mujoco
import numpy as np

from models.errors import EngineError
from models.settings import EngineSettings, check_choice, check_output_step, check_positive

from models.deck import VEHICLE_ROLL, roll_inertia_kg_m2

from ..common import check_axles_inside_span, deck_response, half_sine_nodal_loads_N, LINE_LOAD_N_M
from . import static
from .deck_mjcf import damper_sites, deck_mjcf, station_body
from .deck_tires import CrossingDeckTires, DeckTires, DropDeckTires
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


def simulate_deck_crossing(params, crossing, settings: MujocoDeckSettings = MujocoDeckSettings()):
    """The truck crossing the deck at speed over the block (models/scenario.py Crossing): the static state at the
    start with every tire on the road, then the crossing; the shared Response of the governing slab."""
    settings.check_inputs(params)
    crossing.check_start(params)
    if crossing.load is not None:
        raise ValueError(f"{ENGINE}_deck: a crossing's load {type(crossing.load).__name__}: the deck carries the vehicle")
    layout, m, d = built(params, settings)
    tires = CrossingDeckTires(m, d, params, crossing, layout)
    solve_static(m, d, tires)
    if np.any(tires.forces_N() <= 0.0):
        raise ValueError(f"{ENGINE}_deck: a tire carries no load at the crossing's start; expected every tire on the road")
    release(m, d, params, settings, layout, tires)
    height = crossing.obstacle.height_m if crossing.obstacle else 0.0
    return _record(m, d, params, height, dataclasses.replace(settings, duration_s=crossing.duration_s), layout, tires)


def built(params, settings: MujocoDeckSettings):
    """(chain layout, MjModel, MjData) of the deck (check_inputs first)."""
    layout = chain_layout(params, settings.link_count)
    m = settings.model(params, layout)
    return layout, m, mujoco.MjData(m)


def release(m, d, params, settings: MujocoDeckSettings, layout, tires: DeckTires) -> None:
    """From the static state to the stepping: the tires' released law, and the mass-proportional dampers as one
    generalised matrix at that state (damping_matrix)."""
    tires.release()
    if settings.beam_damping == "mass_proportional" and params.bridge.damping_ratio > 0:
        tires.damping = damping_matrix(m, d, damper_sites(params, layout))


def slab_dofs(m) -> list[int]:
    """The slabs' degrees of freedom (joints s<i>_...), not the vehicle's."""
    return [int(m.jnt_dofadr[j]) for j in range(m.njnt) if m.joint(j).name[0] == "s"]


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
    layout, m, d = built(params, settings)
    tires = DropDeckTires(m, d, params, height_m)
    _initial_pose(m, d, params, height_m)
    solve_static(m, d, tires)
    release(m, d, params, settings, layout, tires)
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
    """Step and sample every output_step_s until settings.duration_s (d.time from 0: the release, or the start).

    Each step is MuJoCo's split step: mj_step1 (the state's kinematics and velocities), the tires' forces from
    them (tires.apply), mj_step2 (accelerations, the Euler update): the forces of the step's own state."""
    deck = params.deck
    midspan = layout.station(params.bridge.span_m / 2.0)
    bodies = [m.body(station_body(i, midspan, layout)).id for i in range(deck.slab_count)]
    hinges, per_radian = midspan_hinges(m, params, layout)
    count = int(round(settings.duration_s / settings.output_step_s)) + 1
    steps = int(round(settings.output_step_s / settings.step))
    deflections, moments = np.empty((count, deck.slab_count)), np.empty((count, deck.slab_count))
    forces, compressions = np.empty((4, count)), np.empty((4, count))
    mujoco.mj_step1(m, d)
    for k in range(count):
        if k:
            for _ in range(steps):
                tires.apply()
                mujoco.mj_step2(m, d)
                mujoco.mj_step1(m, d)
            if not np.all(np.isfinite(d.qpos)) or d.warning.number.any():
                raise EngineError(ENGINE, d.time, "the deck's state became non-finite or MuJoCo warned (step?)")
        deflections[k] = -d.xpos[bodies, 2]
        moments[k] = per_radian * d.qpos[hinges]
        state = tires.state()
        forces[:, k], compressions[:, k] = tires.forces_N(state), state[0]
    return deck_response(ENGINE + "_deck", params, height_m, np.arange(count) * settings.output_step_s, deflections,
                         moments, forces, compressions, settings={"engine": ENGINE, "mujoco_version": mujoco.__version__,
                                                                  **asdict(settings), "step_used_s": settings.step})


def midspan_hinges(m, params, layout) -> tuple[list[int], np.ndarray]:
    """(qpos address, N m per radian) of each slab's bending hinge at mid-span: its moment [N m, sagging positive]
    is the spring's, EI / dx times the angle."""
    deck = params.deck
    midspan = layout.station(params.bridge.span_m / 2.0)
    hinges = [int(m.joint(f"s{i}_bend{midspan}").qposadr[0]) for i in range(deck.slab_count)]
    lengths = layout.lengths_m
    return hinges, np.array(deck.slab_bending_stiffnesses_Nm2) / (0.5 * (lengths[midspan - 1] + lengths[midspan]))


def midspan_moments_Nm(m, d, params, layout) -> np.ndarray:
    """Each slab's mid-span moment [N m, sagging positive] (midspan_hinges)."""
    hinges, per_radian = midspan_hinges(m, params, layout)
    return per_radian * d.qpos[hinges]


def line_load_slab_moments_Nm(params, loaded_slab: int, settings: MujocoDeckSettings = MujocoDeckSettings(),
                              amplitude_N_m: float = LINE_LOAD_N_M) -> np.ndarray:
    """Every slab's mid-span moment [N m] in the static state under p sin(pi x / l) [N/m, down] on slab
    `loaded_slab`'s centre line (lumped on its stations: common.half_sine_nodal_loads_N), by the drop's static
    Newton on the slabs' coordinates (the vehicle, standing nowhere, left out)."""
    settings.check_inputs(params)
    layout, m, d = built(params, settings)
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

    static.solve_static(m, d, dofs=slab_dofs(m), tolerance_m=STATIC_TOLERANCE_M, forward=forward)
    return midspan_moments_Nm(m, d, params, layout)


def deck_frequencies_Hz(params, settings: MujocoDeckSettings = MujocoDeckSettings(), count: int = 10) -> np.ndarray:
    """The lowest `count` undamped frequencies [Hz] of the deck alone (no vehicle), linearised about the straight
    chains: MuJoCo's mass matrix M, the hinges' stiffnesses K (diagonal: the chains carry no other spring), the
    equalities' fixed tendons as exact constraint rows G (their coefficients); K and M projected on G's null space
    (SVD), K phi = omega^2 M phi."""
    from scipy.linalg import eigh, null_space

    settings.check_inputs(params)
    _, m, d = built(params, settings)
    mujoco.mj_forward(m, d)
    mass = np.zeros((m.nv, m.nv))
    mujoco.mj_fullM(m, d, mass)
    stiffness = np.zeros(m.nv)
    stiffness[m.jnt_dofadr] = m.jnt_stiffness
    rows = np.zeros((int(np.count_nonzero(m.eq_type == mujoco.mjtEq.mjEQ_TENDON)), m.nv))
    for row, tendon in enumerate(m.eq_obj1id[m.eq_type == mujoco.mjtEq.mjEQ_TENDON]):
        for wrap in range(m.tendon_adr[tendon], m.tendon_adr[tendon] + m.tendon_num[tendon]):
            rows[row, m.jnt_dofadr[m.wrap_objid[wrap]]] += m.wrap_prm[wrap]
    dofs = slab_dofs(m)
    basis = null_space(rows[:, dofs])
    squares = eigh(basis.T @ np.diag(stiffness[dofs]) @ basis, basis.T @ mass[np.ix_(dofs, dofs)] @ basis,
                   eigvals_only=True)
    return np.sqrt(squares[:count]) / (2.0 * np.pi)
