"""Exudyn model of the bump test: an ANCF cable beam, the half-car, compression-only tires.

Plane: x along the span from the pin, y up (Exudyn's frame); results are converted to
the shared convention (deflection down, sagging moment positive). Self-weight of the
beam is excluded, gravity acts on the vehicle only (as the paper's FEM output).

    response = simulate_drop(params, height_m=0.25, settings=ExudynSettings())
"""

import contextlib
import dataclasses
import math
import sys
from dataclasses import asdict, dataclass

import exudyn as exu
from exudyn.utilities import CreateSymbolicUserFunction
from exudyn.itemInterface import (
    CartesianSpringDamper, CoordinateConstraint, LoadMassProportional, MarkerBodyMass,
    MarkerBodyPosition, MarkerNodeCoordinate, MarkerNodePosition, MassPoint2D,
    NodePoint2D, NodeRigidBody2D, ObjectRigidBody2D, SensorMarker, SensorObject,
)

from models import interrupts
from models.errors import EngineError
from models.response import Response
from models.sensors import check_stations, sensor_columns
from models.settings import EngineSettings, check_choice, check_positive
from models.span import span_stations_m

from ..common import (  # released_tire_force: the one compression-only law (here also for the crossing)
    BODY_HEIGHT_M, WHEEL_HEIGHT_M, attached_tires, check_axles_inside_span, engine_response, released_tire_force,
)
from .beam import ELEMENT_INTEGRATION, ExudynBeam, build_beam

ENGINE = "exudyn"
esym = exu.symbolic
# The static state's Newton goal: its residual / the first one. The residual's round-off floor grows with the element
# count and the axial stiffness (measured, Newton iterations 3-25 on a 1 mm drop: 1e-9..1.4e-8 at 40 elements on the
# Section 4.1, Section 5, short, heavy and user girders; 5e-8..1.3e-7 on VBI-2D's girder at 40 and 2e-7..3.3e-7 at 80
# elements, alike at either element_integration): 1e-7 had lain inside that floor, so VBI-2D's static state converged
# only where an iteration's round-off dipped below it, and at 80 elements never. The second iteration reaches the floor.
STATIC_RELATIVE_TOLERANCE = 1e-6
STATIC_ABSOLUTE_TOLERANCE = 1e-4  # N; wheel loads are ~1e5 N
MAX_STEP_S = 2.5e-4               # a drop's automatic step never exceeds this (its peak moment's convergence: README)
CROSSING_MAX_STEP_S = 1e-3        # a crossing's (verified against VBI-2D and Fryba at this step: tests/)
# The accurate setting of the report's integrator check: the default step / 16 at spectral radius 1. The
# trapezoidal rule's period error (omega dt)^2 / 12 then keeps the phase of mode 9 of a 25 m girder (482 Hz) within
# 0.2 rad over the 0.34 s to its peak moment; measured on the twelve drops of the README: -0.33 .. +0.24 % against
# the corrected method, at about 15 times the default's cost.
ACCURATE_STEP_DIVISOR = 16
ACCURATE_SPECTRAL_RADIUS = 1.0
STEPS_PER_CONTACT_PERIOD = 60     # automatic step: the shortest wheel-hop period / 60
MIN_STEPS_PER_CONTACT_PERIOD = 20 # an explicit step coarser than period / 20 is refused
LINEAR_SOLVERS = {"sparse": exu.LinearSolverType.EigenSparse, "dense": exu.LinearSolverType.EXUdense}
TIRE_FUNCTIONS = ("symbolic", "python")
# Newton's convergence in the time steps: "residual", the residual relative to the step's first (Exudyn's standard);
# "increment", the Newton increment (Exudyn's newton.residualMode 1, its absolute tolerance the relative one), which
# Exudyn's documentation advises where round-off keeps a small residual from the relative goal (the deck: deck.py)
NEWTON_CONVERGENCE = ("residual", "increment")
# Newton's goal in a time step: the residual at 1e-4 of the step's first. The model is linear but for the tires and
# the ANCF's geometric terms, so one iteration nearly solves a step; at 1e-6 a second one only confirmed it. Measured
# against a run converged to 1e-12 (the increment) on the Section 4.1, short and heavy girders and Section 4.1 with
# E I x 100 and x 0.05, h = 0.1 and 0.25 m, and on three crossings: every peak (moment, deflection, tire forces)
# within 7e-5, against 1e-7 at 1e-6; 1.0-1.15 iterations a step instead of 1.9-2.0 (1.5-1.8 on the soft girder),
# -30 % of a drop's time (-17 % of a crossing's). The default step's own error against step / 16 on those girders:
# 5e-4 .. 7.7e-3 on the peak moment, 1e-5 .. 3.5e-4 on the deflection and the tire forces (README).
NEWTON_RELATIVE_TOLERANCE = 1e-4


def contact_period_s(params) -> float:
    """Shortest wheel-hop period 2 pi sqrt(m_ti / (k_ai + k_ti)) of the two wheels [s].

    The tire contact is the stiffest, fastest part of the drop: the step must resolve it.
    """
    v = params.vehicle
    hops = ((v.front_wheel_mass_kg, v.front_tire_stiffness_N_m + v.front_suspension_stiffness_N_m),
            (v.rear_wheel_mass_kg, v.rear_tire_stiffness_N_m + v.rear_suspension_stiffness_N_m))
    return min(2.0 * math.pi * math.sqrt(mass / stiffness) for mass, stiffness in hops)


# The element counts taken: the static residual's round-off floor rises with the count and the axial stiffness (at
# the static goal of 1e-6: Section 4.1 solves to 600 elements, VBI-2D's stiffer girder to 200 and fails at 320)
MAX_ELEMENTS = 160


@dataclass(frozen=True)
class ExudynSettings(EngineSettings):
    """Numerical settings of the Exudyn model (see the convergence test for the defaults; the shared fields:
    models/settings.py; the acceleration sensors are vertical node accelerations).

    step_s None: chosen per parameter set by step_for (the contact period / 60, at most max_step_s;
    max_step_s None: the scenario's own, MAX_STEP_S for a drop, CROSSING_MAX_STEP_S for a crossing).
    """

    element_count: int = 40
    max_step_s: float | None = None
    output_step_s: float | None = None  # None: every time step
    spectral_radius: float = 0.9
    newton_relative_tolerance: float = NEWTON_RELATIVE_TOLERANCE
    newton_convergence: str = "residual"  # or "increment" (NEWTON_CONVERGENCE)
    newton_max_iterations: int = 25  # Exudyn's own; past it a step is halved
    static_relative_tolerance: float = STATIC_RELATIVE_TOLERANCE  # the static state's Newton (its residual / load)
    linear_solver: str = "sparse"  # Exudyn's EigenSparse LU (same results as "dense", 2-4x faster at 40-80 elements)
    tire_function: str = "symbolic"  # the released tire law as an exudyn.symbolic function, or "python"
    element_integration: str = "reduced"  # the ANCF cable's Gauss orders (ELEMENT_INTEGRATION)

    def __post_init__(self):
        super().__post_init__()
        check_positive("element_count", self.element_count, integer=True)
        if not 4 <= self.element_count <= MAX_ELEMENTS:
            raise ValueError(f"element_count = {self.element_count}: expected 4 to {MAX_ELEMENTS} elements (beyond, "
                             "a stiff girder's static solve can fail: VBI-2D's girder fails at 320, the ANCF cable's "
                             "round-off over ever shorter elements)")
        if self.max_step_s is not None:
            check_positive("max_step_s", self.max_step_s)
        if self.output_step_s is not None:
            check_positive("output_step_s", self.output_step_s)
            if not (self.step_s or 0.0) <= self.output_step_s <= self.duration_s:
                raise ValueError(
                    f"output_step_s = {self.output_step_s} s: expected between step_s = {self.step_s} s "
                    f"and duration_s = {self.duration_s} s"
                )
        if not 0 <= self.spectral_radius <= 1:
            raise ValueError(f"spectral_radius = {self.spectral_radius!r}: expected a number in [0, 1]")
        check_positive("newton_relative_tolerance", self.newton_relative_tolerance)
        check_choice("newton_convergence", self.newton_convergence, NEWTON_CONVERGENCE)
        check_positive("newton_max_iterations", self.newton_max_iterations, integer=True)
        check_positive("static_relative_tolerance", self.static_relative_tolerance)
        check_choice("tire_function", self.tire_function, TIRE_FUNCTIONS)
        check_choice("element_integration", self.element_integration, tuple(ELEMENT_INTEGRATION))
        check_choice("linear_solver", self.linear_solver, tuple(LINEAR_SOLVERS))

    def check_inputs(self, params) -> None:
        """A ValueError for what this model refuses in a parameter set (before any computation)."""
        check_axles_inside_span(params, ENGINE)
        check_stations(params, self.acceleration_stations_m)
        self.step_for(params)

    def step_for(self, params, largest_default_s: float = MAX_STEP_S) -> float:
        """The time step for this parameter set [s]: the given one if it resolves the contact, else an error.

        Automatic: duration / ceil(duration / min(max_step_s, period / STEPS_PER_CONTACT_PERIOD)), max_step_s
        None meaning largest_default_s (the scenario's).
        """
        period = contact_period_s(params)
        if self.step_s is not None and self.step_s > period / MIN_STEPS_PER_CONTACT_PERIOD:
            raise ValueError(
                f"step_s = {self.step_s} s does not resolve the tire contact: the shortest wheel-hop period is "
                f"{period:.4g} s, expected step_s <= period / {MIN_STEPS_PER_CONTACT_PERIOD} = "
                f"{period / MIN_STEPS_PER_CONTACT_PERIOD:.3g} s (or leave the step to the model)"
            )
        largest = min(largest_default_s if self.max_step_s is None else self.max_step_s, period / STEPS_PER_CONTACT_PERIOD)
        step = self.step_s or self.duration_s / math.ceil(self.duration_s / largest - 1e-9)
        if self.output_step_s is not None and self.output_step_s < step * (1 - 1e-9):
            raise ValueError(f"output_step_s = {self.output_step_s} s: expected at least the time step {step:.4g} s")
        return step


class UnilateralTire:
    """Spring-damper between the deck and a wheel that can only push once released.

    compression = obstacle - (y_wheel - y_deck - offset) [m]; force = k compression +
    c d(compression)/dt, compression positive. Before release (the static step) the
    law is two-sided, with the obstacle of height h under the rear wheel; after
    release a force is carried only while the tire is compressed and the force is
    compressive: the damper never pulls.
    """

    def __init__(self, obstacle_m: float = 0.0):
        self.obstacle_m = obstacle_m
        self.two_sided = True

    def release(self) -> None:
        self.obstacle_m = 0.0
        self.two_sided = False

    def __call__(self, mbs, t, item, displacement, velocity, stiffness, damping, offset):
        compression, rate = self.obstacle_m - displacement[1], -velocity[1]
        force = (stiffness[1] * compression + damping[1] * rate if self.two_sided
                 else released_tire_force(compression, rate, stiffness[1], damping[1]))
        return [0.0, -force, 0.0]


def simulate_drop(params, height_m: float, settings: ExudynSettings = ExudynSettings()) -> Response:
    """Static state on the obstacle of height h, then the drop; the shared Response."""
    height_m = params.check_bump_height(height_m)
    settings.check_inputs(params)
    step = settings.step_for(params)
    mbs = exu.SystemContainer().AddSystem()
    midspan = params.bridge.span_m / 2.0
    stations = settings.acceleration_stations_m
    beam = build_beam(mbs, params, settings, required_x_m=[params.rear_axle_x_m, params.front_axle_x_m, midspan, *stations])
    tires = {"rear": UnilateralTire(height_m)}
    if settings.front_tire == "compression_only":
        tires["front"] = UnilateralTire()
    deck = {"front": beam.position_marker(params.front_axle_x_m), "rear": beam.position_marker(params.rear_axle_x_m)}
    connectors, points = _add_vehicle(mbs, beam.ground[0], params, height_m, tires, deck)
    sensors = beam.add_midspan_sensors(midspan)
    for tire, connector in connectors.items():
        sensors[f"{tire}_force"] = _connector_sensor(mbs, connector, exu.OutputVariableType.Force)
        sensors[f"{tire}_displacement"] = _connector_sensor(mbs, connector, exu.OutputVariableType.Displacement)
    for x in stations:
        sensors[f"acceleration {x!r}"] = beam.node_sensor(x, exu.OutputVariableType.Acceleration)
    if settings.span_outputs:
        sensors |= beam.add_span_sensors(span_stations_m(params))
        sensors |= {f"vehicle {name}": mbs.AddSensor(SensorMarker(markerNumber=marker, storeInternal=True,
                    writeToFile=False, outputVariableType=exu.OutputVariableType.Position))
                    for name, (marker, _) in points.items()}
    references = {name: y for name, (_, y) in points.items()}
    _static_then_drop(mbs, settings, step, tires, connectors)
    return _response(mbs, sensors, params, height_m, settings, step, beam, references)


def _static_then_drop(mbs, settings, step_s: float, tires: dict, connectors: dict):
    """Assemble; the static state with the tires two-sided (the rear on its obstacle); release them; the drop,
    each released tire's law symbolic where the settings say."""
    simulation = assembled_static_state(mbs, settings, step_s)
    for tire in tires.values():
        tire.release()
    compiled = [symbolic_unilateral_tire(mbs, connectors[name]) for name in tires] \
        if settings.tire_function == "symbolic" else []
    _solve_dynamic(mbs, simulation, settings)
    del compiled  # the symbolic functions live until the solve is done


def assembled_static_state(mbs, settings, step_s: float):
    """Assemble the system and solve its static state (an EngineError if it fails); returns the simulation
    settings of the solve that follows."""
    mbs.Assemble()
    simulation = _simulation_settings(settings, step_s)
    _solve_static(mbs, simulation)
    return simulation


def _unilateral_law(mbs, t, item, displacement, velocity, stiffness, damping, offset):
    """UnilateralTire's released law (released_tire_force) with exudyn.symbolic's sign."""
    return [0.0, -released_tire_force(-displacement[1], -velocity[1], stiffness[1], damping[1], esym.sign), 0.0]


def symbolic_unilateral_tire(mbs, connector):
    """The connector's tire law as an Exudyn symbolic user function (evaluated in C++: no Python call per
    Newton iteration); returns it (it must outlive the solve)."""
    function = CreateSymbolicUserFunction(mbs, _unilateral_law, "springForceUserFunction", connector)
    mbs.SetObjectParameter(connector, "springForceUserFunction", function)
    return function


def _add_vehicle(mbs, ground_x, params, height_m: float, tires: dict, deck: dict) -> tuple[dict, dict]:
    """The half-car (add_half_car) on one vertical tire per axle: `tires` the user-function law of each
    unilateral tire (a tire not in it is two-sided), `deck` the marker each axle's tire stands on ({"front": ..,
    "rear": ..}: a point of the beam, or a follower that moves along it). Returns (the tire connectors, the
    half-car's points)."""
    v = params.vehicle
    points = add_half_car(mbs, ground_x, params, height_m)
    tire_offset = [0.0, WHEEL_HEIGHT_M, 0.0]
    connectors = {}
    for axle, stiffness, damping in (("front", v.front_tire_stiffness_N_m, v.front_tire_damping_N_s_m),
                                     ("rear", v.rear_tire_stiffness_N_m, v.rear_tire_damping_N_s_m)):
        connectors[axle] = _vertical_spring(mbs, deck[axle], points[f"{axle}_wheel"][0], stiffness, damping,
                                            tire_offset, tires.get(axle, 0))
    return connectors, points


def add_half_car(mbs, ground_x, params, height_m: float) -> dict:
    """Wheels as mass points and the body as a 2D rigid body on the suspensions' vertical springs, without tires.

    The initial state puts the rear wheel on the obstacle: rear wheel up by h, the body pitched rigidly about
    the front wheel (mass centre up by h r_1 / a). Every spring acts in y only, so the vehicle's own x is a
    reference, not a position on the span. Returns the position markers of the wheel centres and the body points
    above the axles with their reference y ({"front_wheel": (marker, y), ...}).
    """
    v = params.vehicle
    g = params.test.gravity_m_s2
    rear_x, front_x = params.rear_axle_x_m, params.front_axle_x_m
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
    return {"front_wheel": (front_wheel["marker"], WHEEL_HEIGHT_M), "rear_wheel": (rear_wheel["marker"], WHEEL_HEIGHT_M),
            "body_front": (body_front, BODY_HEIGHT_M), "body_rear": (body_rear, BODY_HEIGHT_M)}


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


def _connector_sensor(mbs, connector, variable):
    return mbs.AddSensor(SensorObject(objectNumber=connector, outputVariableType=variable,
                                      storeInternal=True, writeToFile=False))


def _simulation_settings(settings: ExudynSettings, step_s: float):
    simulation = exu.SimulationSettings()
    simulation.staticSolver.newton.relativeTolerance = settings.static_relative_tolerance
    simulation.staticSolver.newton.absoluteTolerance = STATIC_ABSOLUTE_TOLERANCE
    simulation.staticSolver.verboseMode = 0
    integration = simulation.timeIntegration
    integration.endTime = settings.duration_s
    integration.numberOfSteps = int(round(settings.duration_s / step_s))
    integration.newton.useModifiedNewton = True
    integration.newton.relativeTolerance = settings.newton_relative_tolerance
    if settings.newton_convergence == "increment":
        integration.newton.residualMode = 1
        integration.newton.absoluteTolerance = settings.newton_relative_tolerance
    integration.newton.maxIterations = settings.newton_max_iterations
    integration.generalizedAlpha.spectralRadius = settings.spectral_radius
    integration.verboseMode = 0
    simulation.linearSolver.solverType = LINEAR_SOLVERS[settings.linear_solver]
    simulation.solution.file.write = False
    simulation.solution.sensors.writePeriod = settings.output_step_s or step_s
    return simulation


def _engine_error(time_s: float, what: str, error: Exception) -> Exception:
    """An EngineError; but an interrupt (a signal) that arrived inside a user function stays an interrupt.

    Exudyn wraps an exception raised in a Python user function into its own error, whose
    text names the original type.
    """
    try:
        interrupts.raise_if_requested(error)
    except KeyboardInterrupt as interrupt:
        return interrupt
    return EngineError(ENGINE, time_s, f"{what}: {error}")


STATIC_HINT = ("the static state on the obstacle: check the girder's E I and mass, the tire and suspension "
               "stiffnesses and the element count")


def _messages_to_stderr():
    """Exudyn's own console messages (exudyn.Print: its "SOLVER FAILED" banner on a failed or interrupted solve,
    its warnings) go to stderr: a command's stdout carries only its answer (compare.run: the verdict)."""
    return contextlib.redirect_stdout(sys.stderr)


def _solve_static(mbs, simulation) -> None:
    try:
        with _messages_to_stderr():
            converged = mbs.SolveStatic(simulation, updateInitialValues=True)
    except Exception as error:  # Exudyn raises its own types from C++
        raise _engine_error(0.0, f"static solve failed ({STATIC_HINT})", error) from error
    if not converged:
        raise EngineError(ENGINE, 0.0, "static solve did not converge")


def _let_signals_in(_mbs, _time_s) -> bool:
    """A pre-step user function that does nothing: a call into Python per step, where a pending signal's handler
    runs (without it a solve in C++ alone meets a SIGTERM only when it ends; about 1 us a step)."""
    return True


def _solve_dynamic(mbs, simulation, settings: ExudynSettings) -> None:
    mbs.SetPreStepUserFunction(_let_signals_in)
    try:
        with _messages_to_stderr():
            finished = mbs.SolveDynamic(simulation)
    except Exception as error:
        raise _engine_error(mbs.systemData.GetTime(), "dynamic solve failed", error) from error
    reached = mbs.systemData.GetTime()
    if not finished or reached < settings.duration_s * (1 - 1e-9):
        raise EngineError(ENGINE, reached, f"dynamic solve stopped before t = {settings.duration_s} s")


def stored_data(mbs, sensors: dict) -> dict:
    """{name: the sensor's stored rows [t, values...]}."""
    return {name: mbs.GetSensorStoredData(sensor) for name, sensor in sensors.items()}


def _response(mbs, sensors: dict, params, height_m: float, settings: ExudynSettings, step_s: float,
              beam: ExudynBeam, references: dict) -> Response:
    """Histories in the shared convention: y up in Exudyn, deflection and compression down.

    A tire's force sensor gives the force on its wheel (y up = compression); its
    displacement sensor the wheel's rise over the deck, offset subtracted (after
    release the obstacle is gone, so compression = -rise).
    """
    data = stored_data(mbs, sensors)
    moment = beam.midspan_moment_Nm(data)
    accelerations = {x: -data[f"acceleration {x!r}"][:, 2] for x in settings.acceleration_stations_m}
    return engine_response(ENGINE, params, height_m, {
        "time_s": data["deflection"][:, 0],
        "midspan_deflection_m": -data["deflection"][:, 2],
        "midspan_moment_Nm": moment,
        "front_tire_force_N": -data["front_force"][:, 2],
        "rear_tire_force_N": -data["rear_force"][:, 2],
        "front_tire_compression_m": -data["front_displacement"][:, 2],
        "rear_tire_compression_m": -data["rear_displacement"][:, 2],
    }, settings={"engine": ENGINE, "exudyn_version": exu.__version__, **asdict(settings),
                 "step_used_s": step_s, "node_count": len(beam.stations_m)},
       attached=attached_tires(settings.front_tire), sensors=sensor_columns(params, moment, accelerations),
       span=_span(beam, data, params, references) if settings.span_outputs else None)


def _span(beam: ExudynBeam, data: dict, params, references: dict):
    """The span histories, with the vehicle's points (down, from the level unloaded reference)."""
    vehicle = {f"{name}_m": references[name] - data[f"vehicle {name}"][:, 2] for name in references}
    return dataclasses.replace(beam.span_histories(data, span_stations_m(params)), vehicle_m=vehicle)
