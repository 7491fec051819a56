"""MuJoCo model of the bump test: a chain of rigid links, the half-car, a contact rear tire.

    response = simulate_drop(params, height_m=0.25, settings=MujocoSettings())

Procedure (as the Exudyn model): the static state with the rear tire on the obstacle
(the `obstacle` tendon, two-sided, reaction into the deck at x = c; contacts off),
found by Newton's method on qacc(q) = 0; then the obstacle is removed (tendon off,
contact on) and the system is stepped in blocks, one block per output sample.
"""

import math
from dataclasses import asdict, dataclass

import mujoco
import numpy as np

from models.response import Response

from ..common import EngineError, check_axles_inside_span, check_positive, engine_response, equivalent_beam
from .mjcf import WHEEL_HEIGHT_M, ChainLayout, body_name, chain_layout, model_mjcf

ENGINE = "mujoco"
CONTACT_IMPEDANCE = 1e-4      # solimp d: the solver's own share of the contact force is ~d
STATIC_TOLERANCE = 1e-12      # Newton step norm [m, rad] at which the static state is accepted
STATIC_MAX_ITERATIONS = 20
FD_STEP = 1e-7                # finite-difference step of the static Jacobian [m, rad]
PROBE_PENETRATION_M = 1e-2
PROBE_RATE_M_S = 1.0


@dataclass(frozen=True)
class MujocoSettings:
    """Numerical settings of the MuJoCo model (see the convergence test for the defaults)."""

    link_count: int = 30
    step_s: float = 1e-4
    duration_s: float = 2.0
    output_step_s: float = 1e-3

    def __post_init__(self):
        check_positive("link_count", self.link_count, integer=True)
        if self.link_count < 6:
            raise ValueError(f"link_count = {self.link_count}: expected at least 6 links (a chain of fewer cannot bend like the beam)")
        for name in ("step_s", "duration_s", "output_step_s"):
            check_positive(name, getattr(self, name))
        if not self.step_s <= self.output_step_s <= self.duration_s:
            raise ValueError(f"output_step_s = {self.output_step_s} s: expected between step_s = {self.step_s} s "
                             f"and duration_s = {self.duration_s} s")
        ratio = self.output_step_s / self.step_s
        if abs(ratio - round(ratio)) > 1e-6 * ratio:
            raise ValueError(f"output_step_s = {self.output_step_s} s: expected a multiple of step_s = {self.step_s} s")

    @property
    def steps_per_output(self) -> int:
        return int(round(self.output_step_s / self.step_s))

    @property
    def output_count(self) -> int:
        return int(round(self.duration_s / self.output_step_s))


class BumpModel:
    """A compiled MJCF model of one parameter set at one height, with its named parts."""

    def __init__(self, params, height_m: float, settings: MujocoSettings):
        if not math.isfinite(height_m) or height_m < 0:
            raise ValueError(f"height_m = {height_m!r}: expected a finite bump height >= 0 m")
        check_axles_inside_span(params, ENGINE)
        self.params = params
        self.height_m = height_m
        self.settings = settings
        self.layout: ChainLayout = chain_layout(params, settings.link_count)
        self.xml = model_mjcf(params, self.layout, height_m, settings.step_s, params.bridge.damping_ratio,
                              contact_impedance=CONTACT_IMPEDANCE)
        self.model = mujoco.MjModel.from_xml_string(self.xml)
        self.data = mujoco.MjData(self.model)
        midspan_station = self.layout.station(params.bridge.span_m / 2.0)
        self.midspan_body = self.model.body(body_name(midspan_station - 1)).id
        self.midspan_hinge = self.model.joint(f"hinge{midspan_station}").qposadr[0]
        _, bending = equivalent_beam(params)
        hinge_k = self.layout.hinge_stiffness_Nm_rad(bending)[midspan_station - 1]
        # girder moment = phi x hinge moment; a sagging chain turns the hinge positively about +y
        self.moment_per_radian = params.bridge.distribution_coefficient * hinge_k
        self.tendon = {name: self.model.tendon(name).id for name in ("front_tire", "obstacle")}
        self.rear_wheel_z = self.model.joint("rear_wheel_z").qposadr[0]

    def set_contact(self, enabled: bool) -> None:
        flags = self.model.opt.disableflags
        bit = int(mujoco.mjtDisableBit.mjDSBL_CONTACT)
        self.model.opt.disableflags = flags & ~bit if enabled else flags | bit

    def remove_obstacle(self) -> None:
        self.model.tendon_stiffness[self.tendon["obstacle"]] = 0.0
        self.model.tendon_damping[self.tendon["obstacle"]] = 0.0
        self.set_contact(True)

    def initial_pose(self) -> None:
        """Rear wheel up by h, body pitched rigidly about the front wheel."""
        v = self.params.vehicle
        qpos = self.data.qpos
        qpos[:] = 0.0
        qpos[self.rear_wheel_z] = self.height_m
        qpos[self.model.joint("body_z").qposadr[0]] = self.height_m * v.front_axle_to_body_centre_m / v.axle_spacing_m
        qpos[self.model.joint("body_pitch").qposadr[0]] = math.asin(self.height_m / v.axle_spacing_m)
        self.data.qvel[:] = 0.0


def calibrate_rear_tire(bump: BumpModel) -> tuple[float, float]:
    """Direct solref (-k', -b') whose contact force is k_a2 penetration + c_a2 rate [N].

    The contact force is linear in solref's stiffness and damping entries (the solver's
    a0 term cancels in differences), so two probes each give the force per unit entry
    at the actual inverse mass and impedance of the contact.
    """
    m, d = bump.model, bump.data
    pair = m.pair("rear_tire").id
    saved_qpos, saved_flags = d.qpos.copy(), m.opt.disableflags
    bump.set_contact(True)
    m.tendon_stiffness[bump.tendon["obstacle"]] = 0.0
    d.qpos[:] = 0.0
    d.qpos[bump.rear_wheel_z] = -PROBE_PENETRATION_M

    def force(stiffness, damping, rate):
        m.pair_solref[pair] = [-stiffness, -damping]
        d.qvel[:] = 0.0
        d.qvel[m.joint("rear_wheel_z").dofadr[0]] = -rate
        mujoco.mj_forward(m, d)
        return _rear_contact_force(m, d)

    per_stiffness = (force(2.0, 0.0, 0.0) - force(1.0, 0.0, 0.0)) / PROBE_PENETRATION_M
    per_damping = (force(1.0, 2.0, PROBE_RATE_M_S) - force(1.0, 1.0, PROBE_RATE_M_S)) / PROBE_RATE_M_S
    v = bump.params.vehicle
    solref = (float(-v.rear_tire_stiffness_N_m / per_stiffness), float(-v.rear_tire_damping_N_s_m / per_damping))
    m.pair_solref[pair] = solref
    m.tendon_stiffness[bump.tendon["obstacle"]] = v.rear_tire_stiffness_N_m
    m.opt.disableflags = saved_flags
    d.qpos[:] = saved_qpos
    d.qvel[:] = 0.0
    return solref


def _rear_contact_force(m, d) -> float:
    """Normal force of the rear tire contact [N] (0 when not touching)."""
    wrench = np.zeros(6)
    total = 0.0
    for i in range(d.ncon):
        mujoco.mj_contactForce(m, d, i, wrench)
        total += wrench[0]
    return total


def solve_static(m, d) -> int:
    """Newton's method on qacc(q) = 0 at zero velocity; returns the iterations used.

    The Jacobian d qacc / d q is finite-differenced column by column (every joint is
    a hinge or a slide, so qpos and qvel have the same size).
    """
    d.qvel[:] = 0.0
    for iteration in range(1, STATIC_MAX_ITERATIONS + 1):
        mujoco.mj_forward(m, d)
        residual = d.qacc.copy()
        jacobian = np.empty((m.nv, m.nv))
        base = d.qpos.copy()
        for j in range(m.nv):
            d.qpos[:] = base
            d.qpos[j] += FD_STEP
            mujoco.mj_forward(m, d)
            jacobian[:, j] = (d.qacc - residual) / FD_STEP
        step = np.linalg.solve(jacobian, -residual)
        d.qpos[:] = base + step
        if np.linalg.norm(step) < STATIC_TOLERANCE:
            mujoco.mj_forward(m, d)
            return iteration
    raise EngineError(ENGINE, 0.0, f"static state not found in {STATIC_MAX_ITERATIONS} Newton iterations")


def check_step_is_stable(m, d, link_count: int) -> float:
    """Spectral radius of the one-step transition matrix; a ValueError if it exceeds 1."""
    transition = np.zeros((2 * m.nv, 2 * m.nv))
    mujoco.mjd_transitionFD(m, d, 1e-6, True, transition, None, None, None)
    radius = float(np.max(np.abs(np.linalg.eigvals(transition))))
    if radius > 1.0 + 1e-9:
        raise ValueError(
            f"step_s = {m.opt.timestep} s is unstable for {link_count} links "
            f"(transition spectral radius {radius:.6f} > 1): use a smaller step or fewer links"
        )
    return radius


def simulate_drop(params, height_m: float, settings: MujocoSettings = MujocoSettings()) -> Response:
    """Static state on the obstacle of height h, then the drop; the shared Response."""
    bump = BumpModel(params, height_m, settings)
    calibrate_rear_tire(bump)
    bump.set_contact(False)
    bump.initial_pose()
    solve_static(bump.model, bump.data)
    check_step_is_stable(bump.model, bump.data, settings.link_count)
    bump.remove_obstacle()
    bump.data.time = 0.0
    return _response(bump, _step_and_record(bump))


def export_mjcf(params, height_m: float, settings: MujocoSettings = MujocoSettings()) -> str:
    """The MJCF document with the calibrated rear tire, as simulate_drop builds it.

    It holds the vehicle on the obstacle (tendon `obstacle`); set that tendon's
    stiffness and damping to 0 to let the rear drop in MuJoCo's own viewer.
    """
    bump = BumpModel(params, height_m, settings)
    solref = calibrate_rear_tire(bump)
    return model_mjcf(params, bump.layout, height_m, settings.step_s, params.bridge.damping_ratio,
                      contact_solref=solref, contact_impedance=CONTACT_IMPEDANCE)


def _step_and_record(bump: BumpModel) -> dict[str, np.ndarray]:
    m, d, s = bump.model, bump.data, bump.settings
    count = s.output_count + 1
    record = {name: np.empty(count) for name in ("time", "deflection", "hinge", "front_length", "front_rate", "rear")}
    front = bump.tendon["front_tire"]
    for k in range(count):
        if k:
            mujoco.mj_step(m, d, nstep=s.steps_per_output)
        mujoco.mj_forward(m, d)
        _check_health(m, d)
        record["time"][k] = k * s.output_step_s
        record["deflection"][k] = -d.xpos[bump.midspan_body][2]
        record["hinge"][k] = d.qpos[bump.midspan_hinge]
        record["front_length"][k] = d.ten_length[front]
        record["front_rate"][k] = d.ten_velocity[front]
        record["rear"][k] = _rear_contact_force(m, d)
    return record


def _check_health(m, d) -> None:
    """An EngineError on a non-finite state or on any MuJoCo warning."""
    if not np.all(np.isfinite(d.qpos)):
        raise EngineError(ENGINE, d.time, "the state became non-finite (unstable step?)")
    for kind, warning in enumerate(d.warning):
        if warning.number:
            name = mujoco.mjtWarning(kind).name
            raise EngineError(ENGINE, d.time, f"MuJoCo warning {name} (count {warning.number})")


def _response(bump: BumpModel, record: dict) -> Response:
    v = bump.params.vehicle
    front = v.front_tire_stiffness_N_m * (WHEEL_HEIGHT_M - record["front_length"]) - v.front_tire_damping_N_s_m * record["front_rate"]
    return engine_response(
        model=ENGINE,
        height_m=bump.height_m,
        times_s=record["time"],
        deflection_m=record["deflection"],
        moment_Nm=bump.moment_per_radian * record["hinge"],
        front_N=front,
        rear_N=record["rear"],
        settings={"engine": ENGINE, "mujoco_version": mujoco.__version__, **asdict(bump.settings),
                  "beam_damping": "stiffness_proportional"},
    )

