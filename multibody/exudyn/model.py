"""Exudyn model of the bump test: an ANCF cable beam, the half-car, a unilateral rear tire.

Plane: x along the span from the pin, y up (Exudyn's frame); results are converted to
the shared convention (deflection down, sagging moment positive). Self-weight of the
beam is excluded, gravity acts on the vehicle only (as the paper's FEM output).

    response = simulate_drop(params, height_m=0.25, settings=ExudynSettings())
"""

import math
from dataclasses import asdict, dataclass

import exudyn as exu
import numpy as np
from exudyn.itemInterface import (
    CartesianSpringDamper, CoordinateConstraint, LoadMassProportional, MarkerBodyMass,
    MarkerBodyPosition, MarkerNodeCoordinate, MarkerNodePosition, MassPoint2D,
    NodePoint2D, NodeRigidBody2D, ObjectRigidBody2D, SensorObject,
)

from models.response import Response

from ..common import EngineError, check_axles_inside_span, check_positive, engine_response
from .beam import BEAM_DAMPING, ExudynBeam, build_beam

ENGINE = "exudyn"
WHEEL_HEIGHT_M = 0.5   # wheel centre above the deck line in the reference state (geometry only)
BODY_HEIGHT_M = 1.5    # body mass centre above the deck line in the reference state
STATIC_RELATIVE_TOLERANCE = 1e-7
STATIC_ABSOLUTE_TOLERANCE = 1e-4  # N; wheel loads are ~1e5 N


@dataclass(frozen=True)
class ExudynSettings:
    """Numerical settings of the Exudyn model (see the convergence test for the defaults)."""

    element_count: int = 40
    step_s: float = 1e-3
    duration_s: float = 2.0
    output_step_s: float | None = None  # None: every time step
    beam_damping: str = "mass_proportional"
    spectral_radius: float = 0.9
    newton_relative_tolerance: float = 1e-6

    def __post_init__(self):
        check_positive("element_count", self.element_count, integer=True)
        if self.element_count < 4:
            raise ValueError(f"element_count = {self.element_count}: expected at least 4 elements")
        check_positive("step_s", self.step_s)
        check_positive("duration_s", self.duration_s)
        if self.step_s > self.duration_s:
            raise ValueError(f"step_s = {self.step_s} s is larger than duration_s = {self.duration_s} s")
        if self.output_step_s is not None:
            check_positive("output_step_s", self.output_step_s)
            if not self.step_s <= self.output_step_s <= self.duration_s:
                raise ValueError(
                    f"output_step_s = {self.output_step_s} s: expected between step_s = {self.step_s} s "
                    f"and duration_s = {self.duration_s} s"
                )
        if self.beam_damping not in BEAM_DAMPING:
            raise ValueError(f"beam_damping = {self.beam_damping!r}: expected one of {BEAM_DAMPING}")
        if not 0 <= self.spectral_radius <= 1:
            raise ValueError(f"spectral_radius = {self.spectral_radius!r}: expected a number in [0, 1]")
        check_positive("newton_relative_tolerance", self.newton_relative_tolerance)

    @property
    def step_count(self) -> int:
        return int(round(self.duration_s / self.step_s))


class RearTire:
    """Compression-only spring-damper between the deck at x = c and the rear wheel.

    compression = obstacle - (y_wheel - y_deck - offset) [m]; force = k compression +
    c d(compression)/dt, compression positive. With the obstacle in place (static
    step) the law is two-sided; after its removal a force is carried only while the
    tire is compressed and the force is compressive.
    """

    def __init__(self, obstacle_m: float):
        self.obstacle_m = obstacle_m
        self.two_sided = True

    def remove_obstacle(self) -> None:
        self.obstacle_m = 0.0
        self.two_sided = False

    def __call__(self, mbs, t, item, displacement, velocity, stiffness, damping, offset):
        compression = self.obstacle_m - displacement[1]
        force = stiffness[1] * compression - damping[1] * velocity[1]
        if not self.two_sided and (compression <= 0.0 or force < 0.0):
            force = 0.0
        return [0.0, -force, 0.0]


def simulate_drop(params, height_m: float, settings: ExudynSettings = ExudynSettings()) -> Response:
    """Static state on the obstacle of height h, then the drop; the shared Response."""
    if not math.isfinite(height_m) or height_m < 0:
        raise ValueError(f"height_m = {height_m!r}: expected a finite bump height >= 0 m")
    check_axles_inside_span(params, ENGINE)
    system_container = exu.SystemContainer()
    mbs = system_container.AddSystem()
    midspan = params.bridge.span_m / 2.0
    beam = build_beam(mbs, params, settings, required_x_m=[params.rear_axle_x_m, midspan])
    tire = RearTire(height_m)
    vehicle = _add_vehicle(mbs, beam, params, height_m, tire)
    sensors = beam.add_midspan_sensors(midspan) | {
        "front": _force_sensor(mbs, vehicle["front_tire"]),
        "rear": _force_sensor(mbs, vehicle["rear_tire"]),
    }
    mbs.Assemble()
    simulation = _simulation_settings(settings)
    _solve_static(mbs, simulation)
    tire.remove_obstacle()
    _solve_dynamic(mbs, simulation, settings)
    return _response(mbs, sensors, params, height_m, settings, beam)


def _add_vehicle(mbs, beam: ExudynBeam, params, height_m: float, tire: RearTire) -> dict:
    """Wheels as mass points and the body as a 2D rigid body, on vertical springs.

    The initial state puts the rear wheel on the obstacle: rear wheel up by h, the
    body pitched rigidly about the front wheel (mass centre up by h r_1 / a).
    """
    v = params.vehicle
    g = params.test.gravity_m_s2
    rear_x, front_x = params.rear_axle_x_m, params.front_axle_x_m
    ground_x = beam.ground[0]
    front_wheel = _wheel(mbs, ground_x, front_x, v.front_wheel_mass_kg, lift_m=0.0)
    rear_wheel = _wheel(mbs, ground_x, rear_x, v.rear_wheel_mass_kg, lift_m=height_m)
    pitch = -math.asin(height_m / v.axle_spacing_m)
    body_node = mbs.AddNode(NodeRigidBody2D(
        referenceCoordinates=[rear_x + v.rear_axle_to_body_centre_m, BODY_HEIGHT_M, 0.0],
        initialCoordinates=[0.0, height_m * v.front_axle_to_body_centre_m / v.axle_spacing_m, pitch],
    ))
    body = mbs.AddObject(ObjectRigidBody2D(nodeNumber=body_node, mass=v.body_mass_kg, inertia=v.body_pitch_inertia_kg_m2))
    mbs.AddObject(CoordinateConstraint(markerNumbers=[ground_x, mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=body_node, coordinate=0))]))
    for item in (front_wheel["body"], rear_wheel["body"], body):
        mbs.AddLoad(LoadMassProportional(markerNumber=mbs.AddMarker(MarkerBodyMass(bodyNumber=item)), loadVector=[0.0, -g, 0.0]))
    body_front = mbs.AddMarker(MarkerBodyPosition(bodyNumber=body, localPosition=[v.front_axle_to_body_centre_m, 0.0, 0.0]))
    body_rear = mbs.AddMarker(MarkerBodyPosition(bodyNumber=body, localPosition=[-v.rear_axle_to_body_centre_m, 0.0, 0.0]))
    suspension_offset = [0.0, BODY_HEIGHT_M - WHEEL_HEIGHT_M, 0.0]
    _vertical_spring(mbs, front_wheel["marker"], body_front, v.front_suspension_stiffness_N_m, v.front_suspension_damping_N_s_m, suspension_offset)
    _vertical_spring(mbs, rear_wheel["marker"], body_rear, v.rear_suspension_stiffness_N_m, v.rear_suspension_damping_N_s_m, suspension_offset)
    tire_offset = [0.0, WHEEL_HEIGHT_M, 0.0]
    front_tire = _vertical_spring(mbs, beam.position_marker(front_x), front_wheel["marker"],
                                  v.front_tire_stiffness_N_m, v.front_tire_damping_N_s_m, tire_offset)
    rear_tire = _vertical_spring(mbs, beam.position_marker(rear_x), rear_wheel["marker"],
                                 v.rear_tire_stiffness_N_m, v.rear_tire_damping_N_s_m, tire_offset, tire)
    return {"front_tire": front_tire, "rear_tire": rear_tire}


def _wheel(mbs, ground_x, x_m: float, mass_kg: float, lift_m: float) -> dict:
    """A wheel mass point at (x, WHEEL_HEIGHT_M + lift), free in y only."""
    node = mbs.AddNode(NodePoint2D(referenceCoordinates=[x_m, WHEEL_HEIGHT_M], initialCoordinates=[0.0, lift_m]))
    body = mbs.AddObject(MassPoint2D(nodeNumber=node, mass=mass_kg))
    mbs.AddObject(CoordinateConstraint(markerNumbers=[ground_x, mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=node, coordinate=0))]))
    return {"body": body, "marker": mbs.AddMarker(MarkerNodePosition(nodeNumber=node))}


def _vertical_spring(mbs, lower, upper, stiffness, damping, offset, user_function=0):
    return mbs.AddObject(CartesianSpringDamper(
        markerNumbers=[lower, upper], stiffness=[0.0, stiffness, 0.0], damping=[0.0, damping, 0.0],
        offset=offset, springForceUserFunction=user_function,
    ))


def _force_sensor(mbs, connector):
    return mbs.AddSensor(SensorObject(objectNumber=connector, outputVariableType=exu.OutputVariableType.Force,
                                      storeInternal=True, writeToFile=False))


def _simulation_settings(settings: ExudynSettings):
    simulation = exu.SimulationSettings()
    simulation.staticSolver.newton.relativeTolerance = STATIC_RELATIVE_TOLERANCE
    simulation.staticSolver.newton.absoluteTolerance = STATIC_ABSOLUTE_TOLERANCE
    simulation.staticSolver.verboseMode = 0
    integration = simulation.timeIntegration
    integration.endTime = settings.duration_s
    integration.numberOfSteps = settings.step_count
    integration.newton.useModifiedNewton = True
    integration.newton.relativeTolerance = settings.newton_relative_tolerance
    integration.generalizedAlpha.spectralRadius = settings.spectral_radius
    integration.verboseMode = 0
    simulation.solution.file.write = False
    simulation.solution.sensors.writePeriod = settings.output_step_s or settings.step_s
    return simulation


def _solve_static(mbs, simulation) -> None:
    try:
        converged = mbs.SolveStatic(simulation, updateInitialValues=True)
    except Exception as error:  # Exudyn raises its own types from C++
        raise EngineError(ENGINE, 0.0, f"static solve failed: {error}") from error
    if not converged:
        raise EngineError(ENGINE, 0.0, "static solve did not converge")


def _solve_dynamic(mbs, simulation, settings: ExudynSettings) -> None:
    try:
        finished = mbs.SolveDynamic(simulation)
    except Exception as error:
        raise EngineError(ENGINE, mbs.systemData.GetTime(), f"dynamic solve failed: {error}") from error
    reached = mbs.systemData.GetTime()
    if not finished or reached < settings.duration_s * (1 - 1e-9):
        raise EngineError(ENGINE, reached, f"dynamic solve stopped before t = {settings.duration_s} s")


def stored_data(mbs, sensors: dict) -> dict:
    """{name: the sensor's stored rows [t, values...]}."""
    return {name: mbs.GetSensorStoredData(sensor) for name, sensor in sensors.items()}


def _response(mbs, sensors: dict, params, height_m: float, settings: ExudynSettings, beam: ExudynBeam) -> Response:
    data = stored_data(mbs, sensors)
    times = data["deflection"][:, 0]
    return engine_response(
        model=ENGINE,
        height_m=height_m,
        times_s=times,
        deflection_m=-data["deflection"][:, 2],
        moment_Nm=beam.midspan_moment_Nm(data),
        front_N=-data["front"][:, 2],
        rear_N=-data["rear"][:, 2],
        settings={"engine": ENGINE, "exudyn_version": exu.__version__, **asdict(settings),
                  "node_count": len(beam.stations_m)},
    )
