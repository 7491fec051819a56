"""Exudyn model of a crossing: the vehicle at a constant speed over an obstacle on the ANCF beam.

    response = simulate_crossing(params, Crossing(...), ExudynSettings())

Each tire stands on a follower: a point of FOLLOWER_MASS_KG held on the beam by a sliding
joint (ObjectJointSliding2D over every element) whose x is prescribed, x_i(t) = x_i(0) +
v t, kept at the support while the axle is off the span (the approach slabs are rigid and
level with the supports). The tire is the drop model's vertical spring-damper between
follower and wheel, compression-only, with the obstacle's profile r(x_i(t)) and its rate
v r'(x_i) added to the compression in the user function: a point follower of deck +
profile. Every spring acts in y only, so the vehicle's own x stays a reference. The start
is the static state at t = 0 (tires two-sided there, as in the drop), then the dynamic
solve from t = 0 with the tires compression-only.
"""

import dataclasses

import exudyn as exu
import numpy as np
from exudyn.itemInterface import (
    CoordinateConstraint, LoadForceVector, LoadMassProportional, MarkerBodyCable2DCoordinates, MarkerBodyMass,
    MarkerNodeCoordinate, MarkerNodePosition, MassPoint2D, NodeGenericData, NodePoint2D,
    ObjectJointSliding2D,
)

from models.response import Response
from models.scenario import Crossing, MovingForce, SprungMass

from ..common import WHEEL_HEIGHT_M, engine_response
from .beam import build_beam
from .model import (
    CROSSING_MAX_STEP_S, ENGINE, ExudynSettings, _add_vehicle, _connector_sensor, _solve_dynamic, _vertical_spring,
    assembled_static_state, released_tire_force, stored_data,
)

FOLLOWER_MASS_KG = 1.0   # the contact point's own mass (it moves with the deck: negligible against m l)
END_MARGIN = 1e-4        # a follower at a support stays this fraction of the span inside it (the deflected
                         # cable is longer than its chord: at the chord's end the sliding joint would leave it)


class ProfileTire:
    """The compression-only tire over the obstacle: compression = r(x(t)) - (rise of the wheel over the
    follower), rate = v r'(x(t)) - its rate; a force only while compressed and compressive."""

    def __init__(self, crossing: Crossing, offset_m: float):
        self.crossing, self.offset_m = crossing, offset_m
        self.two_sided = True

    def release(self) -> None:
        self.two_sided = False

    def __call__(self, mbs, t, item, displacement, velocity, stiffness, damping, offset):
        _, height, slope = self.crossing.road_at(0.0 if self.two_sided else t, self.offset_m)  # static: t = 0
        compression = height - displacement[1]
        rate = slope * self.crossing.speed_m_s - velocity[1]
        force = (stiffness[1] * compression + damping[1] * rate if self.two_sided
                 else released_tire_force(compression, rate, stiffness[1], damping[1]))
        return [0.0, -force, 0.0]


class _FollowerPath:
    """x(t) of one follower, as a CoordinateConstraint offset from its reference x."""

    def __init__(self, crossing: Crossing, offset_m: float, span_m: float, reference_x_m: float):
        self.crossing, self.offset_m, self.reference_x_m = crossing, offset_m, reference_x_m
        self.low, self.high = END_MARGIN * span_m, (1.0 - END_MARGIN) * span_m
        self.moving = False  # Exudyn's static solver runs its own load-step time: the start is t = 0

    def release(self) -> None:
        self.moving = True

    def x_m(self, t: float) -> float:
        return min(max(self.crossing.axle_x_m(t, self.offset_m), self.low), self.high)

    def __call__(self, mbs, t, item, offset):
        return self.x_m(t if self.moving else 0.0) - self.reference_x_m


def _add_follower(mbs, beam, ground_x, crossing: Crossing, offset_m: float):
    """A follower point on the beam at the axle's x (prescribed), free in y but held on the beam;
    (its position marker, its path)."""
    span = float(beam.stations_m[-1])
    path = _FollowerPath(crossing, offset_m, span, 0.0)
    start = path.x_m(0.0)
    path.reference_x_m = start
    element, _ = beam.element_at(start)
    y0 = 0.0
    node = mbs.AddNode(NodePoint2D(referenceCoordinates=[start, y0]))
    mbs.AddObject(MassPoint2D(nodeNumber=node, mass=FOLLOWER_MASS_KG))
    x_marker = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=node, coordinate=0))
    mbs.AddObject(CoordinateConstraint(markerNumbers=[ground_x, x_marker], offsetUserFunction=path))
    cable_markers = [mbs.AddMarker(MarkerBodyCable2DCoordinates(bodyNumber=e)) for e in beam.elements]
    # the joint's data: the element index in the list and the sliding coordinate along the whole beam [m]
    data = mbs.AddNode(NodeGenericData(initialCoordinates=[element, start], numberOfDataCoordinates=2))
    position = mbs.AddMarker(MarkerNodePosition(nodeNumber=node))
    mbs.AddObject(ObjectJointSliding2D(markerNumbers=[position, cable_markers[element]],
                                       slidingMarkerNumbers=cable_markers,
                                       slidingMarkerOffsets=[float(x) for x in beam.stations_m[:-1]],
                                       nodeNumber=data))
    return position, path


def simulate_crossing(params, crossing: Crossing, settings: ExudynSettings = ExudynSettings()) -> Response:
    """The crossing; the shared Response (for a one-point verification load, the front tire stays empty)."""
    crossing.check_start(params)
    settings = dataclasses.replace(settings, duration_s=crossing.duration_s)
    step = settings.step_for(params, CROSSING_MAX_STEP_S)
    mbs = exu.SystemContainer().AddSystem()
    midspan = params.bridge.span_m / 2.0
    beam = build_beam(mbs, params, settings, required_x_m=[midspan])
    ground_x = beam.ground[0]
    offsets = crossing.axle_offsets_m(params)
    followers = {name: _add_follower(mbs, beam, ground_x, crossing, offset) for name, offset in offsets.items()}
    deck = {name: marker for name, (marker, _) in followers.items()}
    tires = {name: ProfileTire(crossing, offset) for name, offset in offsets.items()}
    connectors = _add_load(mbs, ground_x, params, crossing, tires, deck)
    sensors = beam.add_midspan_sensors(midspan)
    for tire, connector in connectors.items():
        sensors[f"{tire}_force"] = _connector_sensor(mbs, connector, exu.OutputVariableType.Force)
        sensors[f"{tire}_displacement"] = _connector_sensor(mbs, connector, exu.OutputVariableType.Displacement)
    simulation = assembled_static_state(mbs, settings, step)
    for item in (*tires.values(), *(path for _, path in followers.values())):
        item.release()
    _solve_dynamic(mbs, simulation, settings)
    return _response(mbs, sensors, params, crossing, settings, step, beam)


def _add_load(mbs, ground_x, params, crossing: Crossing, tires: dict, deck: dict) -> dict:
    """The vehicle (the drop model's half car on the followers), or a verification load; its tire connectors."""
    load = crossing.load
    if isinstance(load, MovingForce):
        mbs.AddLoad(LoadForceVector(markerNumber=deck["rear"], loadVector=[0.0, -load.force_N, 0.0]))
        return {}
    if isinstance(load, SprungMass):
        node = mbs.AddNode(NodePoint2D(referenceCoordinates=[0.0, WHEEL_HEIGHT_M]))
        body = mbs.AddObject(MassPoint2D(nodeNumber=node, mass=load.mass_kg))
        mbs.AddObject(CoordinateConstraint(markerNumbers=[ground_x, mbs.AddMarker(MarkerNodeCoordinate(
            nodeNumber=node, coordinate=0))]))
        mbs.AddLoad(LoadMassProportional(markerNumber=mbs.AddMarker(MarkerBodyMass(bodyNumber=body)),
                                         loadVector=[0.0, -params.test.gravity_m_s2, 0.0]))
        mass_marker = mbs.AddMarker(MarkerNodePosition(nodeNumber=node))
        return {"rear": _vertical_spring(mbs, deck["rear"], mass_marker, load.stiffness_N_m, load.damping_N_s_m,
                                         [0.0, WHEEL_HEIGHT_M, 0.0], tires["rear"])}
    return _add_vehicle(mbs, ground_x, params, 0.0, tires, deck)[0]


def _response(mbs, sensors, params, crossing, settings, step_s, beam) -> Response:
    """Histories in the shared convention (deflection and compression down); an absent tire: zero force and an
    open gap."""
    data = stored_data(mbs, sensors)
    time = data["deflection"][:, 0]
    histories = {"time_s": time, "midspan_deflection_m": -data["deflection"][:, 2],
                 "midspan_moment_Nm": beam.midspan_moment_Nm(data)}
    for tire in ("front", "rear"):
        if f"{tire}_force" in data:
            x = crossing.rear_axle_x_m(time) + crossing.axle_offsets_m(params)[tire]
            histories[f"{tire}_tire_force_N"] = -data[f"{tire}_force"][:, 2]
            histories[f"{tire}_tire_compression_m"] = crossing.profile_at(x) - data[f"{tire}_displacement"][:, 2]
        else:
            histories[f"{tire}_tire_force_N"] = np.zeros_like(time)
            histories[f"{tire}_tire_compression_m"] = np.full_like(time, -1.0)
    return engine_response(ENGINE, params, crossing.obstacle.height_m if crossing.obstacle else 0.0, histories,
                           settings={"engine": ENGINE, "exudyn_version": exu.__version__,
                                     **dataclasses.asdict(settings), "step_used_s": step_s,
                                     "node_count": len(beam.stations_m), "scenario": "crossing"})
