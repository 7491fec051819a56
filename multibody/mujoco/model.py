"""MuJoCo model of the bump test: a chain of rigid links, the half-car, contact tires.

    response = simulate_drop(params, height_m=0.25, settings=MujocoSettings())

Procedure (as the Exudyn model): the static state with the rear tire on the obstacle
(tendons `obstacle` and `front_tire_static`, two-sided, contacts off), found by
Newton's method on qacc(q) = 0; the step is checked (or chosen) by the spectral
radius of the one-step transition matrix there; then the tires are released (tendons
off, contacts on) and the system is stepped in blocks, one block per output sample.
"""

import math
from contextlib import contextmanager
from dataclasses import asdict, dataclass

import mujoco
import numpy as np

from models.errors import EngineError
from models.response import Response
from models.sensors import check_stations, sensor_columns
from models.settings import EngineSettings, check_choice, check_positive
from models.span import SpanHistories, interpolated, span_stations_m

from ..common import (
    BODY_HEIGHT_M, WHEEL_HEIGHT_M, attached_tires, check_axles_inside_span, engine_response,
    equivalent_beam,
)
from .mjcf import SOLVERS, ChainLayout, body_name, chain_layout, model_mjcf

ENGINE = "mujoco"
TIRES = ("front", "rear")
CONTACT_IMPEDANCE = 1e-4      # solimp d: the solver's own share of the contact force is ~d
STATIC_TOLERANCE = 1e-12      # Newton step norm [m, rad] at which the static state is accepted
STATIC_MAX_ITERATIONS = 20
FD_STEP = 1e-7                # finite-difference step of the static Jacobian [m, rad]
PROBE_PENETRATION_M = 1e-2
PROBE_RATE_M_S = 1.0
PROBE_LIFT_M = 0.2            # the other wheel is held this far above the deck while one tire is probed
FIRST_STEP_S = 2.5e-4         # the automatic step starts at max_step_s (default this), or just below
CURVATURE_ARMATURE_RATIO = 0.5  # beta of mjcf.curvature_armature_mjcf: 34 links at 0.25 ms on Sec. 4.1 (from 0.3)
MIN_STEP_S = 1e-7             # the automatic step gives up below this
STABILITY_TOLERANCE = 1e-6    # an undamped system's spectral radius is 1 up to finite-difference round-off
GAP_SEARCH_M = 100.0          # mj_geomDistance's search distance for the tire gap
VEHICLE_POINTS = ("front_wheel", "rear_wheel", "body_front", "body_rear")  # sites of the span outputs' vehicle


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
            ratio = self.output_step_s / self.step_s
            if ratio < 1 - 1e-9 or abs(ratio - round(ratio)) > 1e-6 * ratio:
                raise ValueError(f"output_step_s = {self.output_step_s} s: expected a multiple of step_s = {self.step_s} s")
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


def bump_mjcf(params, layout: ChainLayout, height_m: float, step_s: float, settings: MujocoSettings,
              contact_solrefs=None) -> str:
    """The drop's MJCF document under these settings (contact_solrefs: calibrated ones, else placeholders)."""
    return model_mjcf(params, layout, height_m, step_s, settings.beam_damping, settings.front_tire,
                      contact_solrefs=contact_solrefs, contact_impedance=CONTACT_IMPEDANCE,
                      armature_ratio=settings.curvature_armature_ratio, solver=settings.solver)


class BumpModel:
    """A compiled MJCF model of one parameter set at one height and step, with its named parts."""

    def __init__(self, params, height_m: float, settings: MujocoSettings, step_s: float | None = None):
        settings.check_inputs(params)
        self.params = params
        self.height_m = params.check_bump_height(height_m)
        self.settings = settings
        self.step_s = step_s or settings.first_step_s
        self.layout: ChainLayout = chain_layout(params, settings.link_count, settings.acceleration_stations_m)
        self.xml = bump_mjcf(params, self.layout, self.height_m, self.step_s, settings)
        self.model = mujoco.MjModel.from_xml_string(self.xml)
        self.data = mujoco.MjData(self.model)
        midspan_station = self.layout.station(params.bridge.span_m / 2.0)
        self.midspan_body = self.model.body(body_name(midspan_station - 1)).id
        self.station_bodies = {x: self.model.body(body_name(self.layout.station(x) - 1)).id
                               for x in settings.acceleration_stations_m}
        self.midspan_hinge = self.model.joint(f"hinge{midspan_station}").qposadr[0]
        count = settings.link_count
        self.hinges = np.array([self.model.joint(f"hinge{j}").qposadr[0] for j in range(1, count)])
        self.node_bodies = np.array([self.model.body(body_name(j)).id for j in range(count)])  # frames at x_1 .. x_N
        self.vehicle_sites = np.array([self.model.site(name).id for name in VEHICLE_POINTS])
        _, bending = equivalent_beam(params)
        hinge_k = self.layout.hinge_stiffness_Nm_rad(bending)[midspan_station - 1]
        # girder moment = phi x hinge moment; a sagging chain turns the hinge positively about +y
        self.moment_per_radian = params.bridge.distribution_coefficient * hinge_k
        self.tendon = {name: self.model.tendon(name).id for name in ("front_tire_static", "obstacle")}
        self.wheel_z = {tire: self.model.joint(f"{tire}_wheel_z").qposadr[0] for tire in TIRES}
        self.contact_tires = TIRES if settings.front_tire == "compression_only" else ("rear",)
        self.pair = {tire: self.model.pair(f"{tire}_tire").id for tire in self.contact_tires}
        self.geoms = {tire: (self.model.geom(f"deck_{tire}").id, self.model.geom(f"{tire}_tire").id) for tire in TIRES}

    def set_contact(self, enabled: bool) -> None:
        flags = self.model.opt.disableflags
        bit = int(mujoco.mjtDisableBit.mjDSBL_CONTACT)
        self.model.opt.disableflags = flags & ~bit if enabled else flags | bit

    def release(self) -> None:
        """The obstacle is removed; the tires that can separate become contacts."""
        static = ["obstacle"] + (["front_tire_static"] if "front" in self.contact_tires else [])
        for name in static:
            self.model.tendon_stiffness[self.tendon[name]] = 0.0
            self.model.tendon_damping[self.tendon[name]] = 0.0
        self.set_contact(True)

    def initial_pose(self) -> None:
        """Rear wheel up by h, body pitched rigidly about the front wheel."""
        v = self.params.vehicle
        qpos = self.data.qpos
        qpos[:] = 0.0
        qpos[self.wheel_z["rear"]] = self.height_m
        qpos[self.model.joint("body_z").qposadr[0]] = self.height_m * v.front_axle_to_body_centre_m / v.axle_spacing_m
        qpos[self.model.joint("body_pitch").qposadr[0]] = math.asin(self.height_m / v.axle_spacing_m)
        self.data.qvel[:] = 0.0

    def tire_forces_N(self) -> dict[str, float]:
        """Force of each tire, compression positive: contact normal force, or the two-sided tendon's."""
        m, d = self.model, self.data
        forces = {tire: 0.0 for tire in TIRES}
        wrench = np.zeros(6)
        deck_to_tire = {self.geoms[tire][0]: tire for tire in self.contact_tires}
        for i in range(d.ncon):
            tire = next((deck_to_tire[g] for g in d.contact.geom[i] if g in deck_to_tire), None)  # either order
            if tire is not None:
                mujoco.mj_contactForce(m, d, i, wrench)
                forces[tire] += wrench[0]
        if "front" not in self.contact_tires:
            v = self.params.vehicle
            tendon = self.tendon["front_tire_static"]
            forces["front"] = (v.front_tire_stiffness_N_m * (WHEEL_HEIGHT_M - d.ten_length[tendon])
                               - v.front_tire_damping_N_s_m * d.ten_velocity[tendon])
        return forces

    def tire_compressions_m(self) -> dict[str, float]:
        """Compression of each tire [m]: the penetration of wheel sphere and deck geom (negative: a gap)."""
        if "front" not in self.contact_tires:
            compressions = {"front": WHEEL_HEIGHT_M - float(self.data.ten_length[self.tendon["front_tire_static"]])}
        else:
            compressions = {}
        for tire in self.contact_tires:
            deck, wheel = self.geoms[tire]
            compressions[tire] = -mujoco.mj_geomDistance(self.model, self.data, deck, wheel, GAP_SEARCH_M, None)
        return compressions


@contextmanager
def exact_constraint_solver(m):
    """MuJoCo's Newton solver inside the block (exact for these few constraint rows), the model's own after.

    The static state, the tire calibration and the stability check difference forces at
    steps of 1e-7 .. 1e-6: PGS's iteration tolerance would be noise there (the static
    Newton on a 30 m girder with a 39 t truck did not converge), while in the stepping
    it only moves the histories by 1e-6 of their peaks (tests).
    """
    saved = m.opt.solver
    m.opt.solver = mujoco.mjtSolver.mjSOL_NEWTON
    try:
        yield
    finally:
        m.opt.solver = saved


def calibrate_tires(bump: BumpModel) -> dict[str, tuple[float, float]]:
    """Direct solref (-k', -b') per contact tire whose force is k_a penetration + c_a rate [N].

    The contact force is linear in solref's stiffness and damping entries (the solver's
    a0 term cancels in differences), so two probes per tire each give the force per unit
    entry at the actual inverse mass and impedance of the contact (Newton's exact forces).
    The other wheel is lifted clear of the deck while one tire is probed.
    """
    with exact_constraint_solver(bump.model):
        return _probed_solrefs(bump)


def _probed_solrefs(bump: BumpModel) -> dict[str, tuple[float, float]]:
    m, d = bump.model, bump.data
    saved_qpos, saved_flags = d.qpos.copy(), m.opt.disableflags
    saved_stiffness = m.tendon_stiffness.copy()
    bump.set_contact(True)
    m.tendon_stiffness[list(bump.tendon.values())] = 0.0
    v = bump.params.vehicle
    targets = {"front": (v.front_tire_stiffness_N_m, v.front_tire_damping_N_s_m),
               "rear": (v.rear_tire_stiffness_N_m, v.rear_tire_damping_N_s_m)}
    solrefs = {}
    for tire in bump.contact_tires:
        pair = bump.pair[tire]
        d.qpos[:] = 0.0
        for other, joint in bump.wheel_z.items():
            d.qpos[joint] = -PROBE_PENETRATION_M if other == tire else PROBE_LIFT_M
        dof = m.joint(f"{tire}_wheel_z").dofadr[0]

        def force(stiffness, damping, rate):
            m.pair_solref[pair] = [-stiffness, -damping]
            d.qvel[:] = 0.0
            d.qvel[dof] = -rate
            mujoco.mj_forward(m, d)
            return bump.tire_forces_N()[tire]

        per_stiffness = (force(2.0, 0.0, 0.0) - force(1.0, 0.0, 0.0)) / PROBE_PENETRATION_M
        per_damping = (force(1.0, 2.0, PROBE_RATE_M_S) - force(1.0, 1.0, PROBE_RATE_M_S)) / PROBE_RATE_M_S
        stiffness, damping = targets[tire]
        solrefs[tire] = (float(-stiffness / per_stiffness), float(-damping / per_damping))
        m.pair_solref[pair] = solrefs[tire]
    m.tendon_stiffness[:] = saved_stiffness
    m.opt.disableflags = saved_flags
    d.qpos[:] = saved_qpos
    d.qvel[:] = 0.0
    return solrefs


def solve_static(m, d, dofs=None, tolerance_m: float = STATIC_TOLERANCE) -> int:
    """Newton's method on qacc(q) = 0 at zero velocity over `dofs` (default all), until the Newton step is
    below tolerance_m [m, rad]; returns the iterations used.

    The Jacobian d qacc / d q is finite-differenced column by column (every joint is
    a hinge or a slide, so qpos and qvel have the same size).
    """
    d.qvel[:] = 0.0
    dofs = np.arange(m.nv) if dofs is None else np.asarray(dofs)
    with exact_constraint_solver(m):
        return _newton_static(m, d, dofs, tolerance_m)


def _newton_static(m, d, dofs, tolerance_m: float) -> int:
    for iteration in range(1, STATIC_MAX_ITERATIONS + 1):
        mujoco.mj_forward(m, d)
        residual = d.qacc[dofs].copy()
        jacobian = np.empty((len(dofs), len(dofs)))
        base = d.qpos.copy()
        for column, j in enumerate(dofs):
            d.qpos[:] = base
            d.qpos[j] += FD_STEP
            mujoco.mj_forward(m, d)
            jacobian[:, column] = (d.qacc[dofs] - residual) / FD_STEP
        step = np.zeros(m.nv)
        try:
            step[dofs] = np.linalg.solve(jacobian, -residual)
        except np.linalg.LinAlgError:
            raise EngineError(ENGINE, 0.0, "the static Newton's Jacobian is singular (a stiffness or mass so far "
                              "from the others that the finite differences lose it)") from None
        d.qpos[:] = base + step
        if np.linalg.norm(step) < tolerance_m:
            mujoco.mj_forward(m, d)
            return iteration
    raise EngineError(ENGINE, 0.0, f"static state not found in {STATIC_MAX_ITERATIONS} Newton iterations")


def transition_spectral_radius(m, d) -> float:
    """Largest |eigenvalue| of the one-step transition matrix at the current state (> 1: unstable)."""
    transition = np.zeros((2 * m.nv, 2 * m.nv))
    with exact_constraint_solver(m):
        mujoco.mjd_transitionFD(m, d, 1e-6, True, transition, None, None, None)
    return float(np.max(np.abs(np.linalg.eigvals(transition))))


def static_model(params, height_m: float, settings: MujocoSettings) -> tuple[BumpModel, float]:
    """The model in its static state on the obstacle, at a stable step; and its spectral radius.

    A given step that is unstable is an EngineError; the automatic step halves until stable.
    """
    def static(step):
        bump = BumpModel(params, height_m, settings, step)
        calibrate_tires(bump)
        bump.set_contact(False)
        bump.initial_pose()
        try:
            solve_static(bump.model, bump.data)
        except EngineError as error:
            raise EngineError(ENGINE, 0.0, f"{error.reason} for the vehicle on the obstacle of h = {height_m:g} m "
                              f"({drive_hint(params, height_m)})") from None
        return bump

    return at_stable_step(static, settings, STABILITY_TOLERANCE,
                          f"{settings.link_count} links (the stiffest spring on the lightest mass sets the step: "
                          f"wheels of {params.vehicle.front_wheel_mass_kg:g} and {params.vehicle.rear_wheel_mass_kg:g} kg "
                          f"on tires of {params.vehicle.front_tire_stiffness_N_m:g} and "
                          f"{params.vehicle.rear_tire_stiffness_N_m:g} N/m)")


def drive_hint(params, height_m: float) -> str:
    """What drives a static failure on the obstacle: h against the models' range, else the springs."""
    from models.height_bound import pitch_bound_m

    bound = pitch_bound_m(params)
    if height_m > bound:
        return (f"h is above the models' range {bound:.3g} m, where the vehicle's initial pitch leaves the linear "
                "half-car: a lower h")
    return "check the girder's E I and mass and the tire and suspension stiffnesses"


def at_stable_step(static, settings: MujocoSettings, tolerance: float, what: str):
    """(static(step), its transition spectral radius) at the settings' step, or the first of first_step_s / 2^k
    whose radius is <= 1 + tolerance; static(step) -> a model in its static state (.model, .data).

    A given step that is unstable is an EngineError, as is no stable step down to MIN_STEP_S.
    """
    step = settings.first_step_s
    while True:
        built = static(step)
        radius = transition_spectral_radius(built.model, built.data)
        if radius <= 1.0 + tolerance:
            return built, radius
        if settings.step_s is not None:
            raise EngineError(ENGINE, 0.0, f"step_s = {step} s is unstable for {what} (transition spectral radius "
                              f"{radius:.6f} > 1): use a smaller step, fewer links, or leave the step to the model")
        step /= 2.0
        if step < MIN_STEP_S:
            raise EngineError(ENGINE, 0.0, f"no stable step down to {MIN_STEP_S} s for {what}")


def simulate_drop(params, height_m: float, settings: MujocoSettings = MujocoSettings()) -> Response:
    """Static state on the obstacle of height h, then the drop; the shared Response."""
    bump, radius = static_model(params, height_m, settings)
    bump.release()
    bump.data.time = 0.0
    return _response(bump, _step_and_record(bump), radius)


def _step_and_record(bump: BumpModel) -> dict[str, np.ndarray]:
    m, d, s = bump.model, bump.data, bump.settings
    count = s.output_count + 1
    steps_per_output = int(round(s.output_step_s / bump.step_s))
    names = ("time", "deflection", "hinge", *(f"{tire}_{kind}" for tire in TIRES for kind in ("force", "compression")))
    record = {name: np.empty(count) for name in names}
    record |= {f"z {x!r}": np.empty(count) for x in bump.station_bodies}
    nodes_z, hinge_angles = np.empty((count, len(bump.node_bodies))), np.empty((count, len(bump.hinges)))
    vehicle_z = np.empty((count, len(VEHICLE_POINTS)))
    for k in sampled_steps(m, d, count, steps_per_output):
        record["time"][k] = k * s.output_step_s
        record["deflection"][k] = -d.xpos[bump.midspan_body][2]
        record["hinge"][k] = d.qpos[bump.midspan_hinge]
        for tire, force in bump.tire_forces_N().items():
            record[f"{tire}_force"][k] = force
        for tire, compression in bump.tire_compressions_m().items():
            record[f"{tire}_compression"][k] = compression
        for x, body in bump.station_bodies.items():
            record[f"z {x!r}"][k] = d.xpos[body][2]
        if s.span_outputs:
            nodes_z[k] = d.xpos[bump.node_bodies, 2]
            hinge_angles[k] = d.qpos[bump.hinges]
            vehicle_z[k] = d.site_xpos[bump.vehicle_sites, 2]
    if s.span_outputs:
        record["nodes_z"], record["hinge_angles"], record["vehicle_z"] = nodes_z, hinge_angles, vehicle_z
    return record


def sampled_steps(m, d, count: int, steps_per_sample: int):
    """Yield k = 0 .. count - 1 with the state at sample k and its forward dynamics computed (positions,
    velocities, constraint forces of that instant); between samples, steps_per_sample Euler steps.

    The sample's forward evaluation is its first step's (mj_Euler integrates from it), so
    sampling costs no evaluation of its own; the health check runs at every sample.
    """
    if m.opt.integrator != mujoco.mjtIntegrator.mjINT_EULER:
        raise EngineError(ENGINE, d.time, "sampled_steps integrates with mj_Euler: the integrator must be Euler")
    for k in range(count):
        if k and steps_per_sample > 1:
            mujoco.mj_step(m, d, nstep=steps_per_sample - 1)
        mujoco.mj_forward(m, d)
        _check_health(m, d)
        yield k
        if k < count - 1:
            mujoco.mj_Euler(m, d)


def span_histories(bump: BumpModel, record: dict) -> SpanHistories:
    """The chain's node deflections (x_0 pinned) and hinge moments (0 at the supports), linear between nodes
    to the span stations: the chain is exact at its nodes, and its links carry no load between them."""
    nodes = bump.layout.stations_m
    time_count = len(record["time"])
    deflection = np.column_stack([np.zeros(time_count), -record["nodes_z"]])
    stiffness = bump.layout.hinge_stiffness_Nm_rad(equivalent_beam(bump.params)[1])
    hinge_moments = bump.params.bridge.distribution_coefficient * stiffness * record["hinge_angles"]
    moment = np.column_stack([np.zeros(time_count), hinge_moments, np.zeros(time_count)])
    stations = span_stations_m(bump.params)
    references = {"front_wheel": WHEEL_HEIGHT_M, "rear_wheel": WHEEL_HEIGHT_M, "body_front": BODY_HEIGHT_M,
                  "body_rear": BODY_HEIGHT_M}
    vehicle = {f"{name}_m": references[name] - record["vehicle_z"][:, j] for j, name in enumerate(VEHICLE_POINTS)}
    return SpanHistories(stations, interpolated(nodes, deflection, stations), interpolated(nodes, moment, stations),
                         vehicle)


def _check_health(m, d) -> None:
    """An EngineError on a non-finite state or on any MuJoCo warning so far (MuJoCo resets the state on a
    bad acceleration and only warns: a warning is a failure, caught at the sample it happened before)."""
    if not np.all(np.isfinite(d.qpos)):
        raise EngineError(ENGINE, d.time, "the state became non-finite (unstable step?)")
    counts = d.warning.number  # one array read (~1 us; a loop over the warnings costs ~0.1 ms)
    if counts.any():
        kind = int(np.flatnonzero(counts)[0])
        raise EngineError(ENGINE, d.time, f"MuJoCo warning {mujoco.mjtWarning(kind).name} (count {counts[kind]})")


def _response(bump: BumpModel, record: dict, spectral_radius: float) -> Response:
    """Histories; station accelerations (down positive) by second differences of the stations' heights
    on the output grid (exact for the frequencies a sensor resolves, << 1 / (pi output step))."""
    moment = bump.moment_per_radian * record["hinge"]
    accelerations = {x: -np.gradient(np.gradient(record[f"z {x!r}"], record["time"]), record["time"])
                     for x in bump.station_bodies}
    return engine_response(ENGINE, bump.params, bump.height_m, {
        "time_s": record["time"],
        "midspan_deflection_m": record["deflection"],
        "midspan_moment_Nm": moment,
        "front_tire_force_N": record["front_force"],
        "rear_tire_force_N": record["rear_force"],
        "front_tire_compression_m": record["front_compression"],
        "rear_tire_compression_m": record["rear_compression"],
    }, settings={"engine": ENGINE, "mujoco_version": mujoco.__version__, **asdict(bump.settings),
                 "step_used_s": bump.step_s, "transition_spectral_radius": spectral_radius},
       attached=attached_tires(bump.settings.front_tire), sensors=sensor_columns(bump.params, moment, accelerations),
       span=span_histories(bump, record) if bump.settings.span_outputs else None)
