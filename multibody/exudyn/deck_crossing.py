"""Exudyn model of a crossing of the deck of slabs (deck.py): the half-car at a constant speed over the block.

Exudyn 1.13 has no sliding joint for its 3D beams (ObjectJointSliding2D is the planar cable's), so each of the
four tires is an ObjectGenericODE2 over its wheel's node and every node of the slab under its wheel line: a
force element whose force and Jacobian are this module's (MovingTire). At time t the tire's deck point is at
x_j(t) = x_rear(t) + its axle's offset on its wheel line, z_j; on the span, in element e (nodes a, b) at
xi = (x_j - x_a) / (x_b - x_a), the point's rise over its rest height is the element's linear interpolation
(the geometrically exact beam's own, two-node) of the nodes' rise less the twist's lever:

    w_j = sum_(n = a, b) N_n (u_y,n - e_j rot_x,n),   N_a = 1 - xi, N_b = xi,   e_j = z_j - z_slab [m]

(small rotations; Exudyn's rotation about x takes a point at +z down, as in the joints), and off the span 0 (the
rigid approach). The tire's compression c = r(x_j) - (y_wheel - w_j) [m] (positive pressed, r the block's
profile), its rate c' = r'(x_j) v - (y_wheel' - w_j') (the deck point's material velocity, as MuJoCo's deck
tires), the force the drop's law: two-sided k c + d c' in the static state at t = 0, then compression-only
(common.released_tire_force) with half the axle's k and d per tire. The force F pushes the wheel up and the deck
point down: generalised forces +F on y_wheel, -N_n F on u_y,n and +N_n e_j F on rot_x,n; the Jacobian
(k, d) g g^T with g = dc/dq while the tire carries load (modified Newton: a tangent, not the exact one at the
switch). The vehicle is the drop's planar half-car (model._add_vehicle), rigid in roll.
"""

import dataclasses
from dataclasses import asdict

import exudyn as exu
import numpy as np
from exudyn.itemInterface import MarkerNodeCoordinate, NodePointGround, ObjectGenericODE2, SensorBody

from models.deck import DECK_WHEELS, wheel_points
from models.scenario import Crossing

from ..common import deck_response, float_sign, released_tire_force
from .deck import ENGINE, ExudynDeckSettings, _check_midspan_stencil, _midspan_sensors, _quiet_allocation_check, build_deck, midspan_moment_Nm
from .model import CROSSING_MAX_STEP_S, _add_vehicle, _solve_dynamic, assembled_static_state, stored_data

WHEEL_COORDINATES = 2   # the wheel's NodePoint2D: x (held), y
NODE_COORDINATES = 6    # a slab node: u_x, u_y, u_z, rot_x, rot_y, rot_z
UY, ROTX = 1, 3


class MovingTire:
    """One tire of the crossing as an ObjectGenericODE2's user functions (module docstring): its coordinates are
    [x_wheel, y_wheel, then each slab node's six]."""

    def __init__(self, crossing: Crossing, offset_x_m: float, lever_m: float, stations_m, stiffness_N_m: float,
                 damping_N_s_m: float):
        self.crossing, self.offset_x_m, self.lever_m = crossing, offset_x_m, lever_m
        self.stations_m = np.asarray(stations_m, float)
        self.span_m = float(self.stations_m[-1])
        self.stiffness, self.damping = stiffness_N_m, damping_N_s_m
        self.size = WHEEL_COORDINATES + NODE_COORDINATES * len(self.stations_m)
        self.two_sided = True  # the static state at t = 0 (Exudyn's static solver runs its own load-step time)

    def release(self) -> None:
        self.two_sided = False

    def x_m(self, t: float) -> float:
        return float(self.crossing.rear_axle_x_m(0.0 if self.two_sided else t)) + self.offset_x_m

    def gradient(self, x_m: float) -> dict[int, float]:
        """dc/dq: {coordinate index: coefficient} of the compression at the deck point at x."""
        gradient = {1: -1.0}
        if 0.0 < x_m < self.span_m:
            e = min(int(np.searchsorted(self.stations_m, x_m, side="right")) - 1, len(self.stations_m) - 2)
            xi = (x_m - self.stations_m[e]) / (self.stations_m[e + 1] - self.stations_m[e])
            for node, weight in ((e, 1.0 - xi), (e + 1, xi)):
                if weight:
                    base = WHEEL_COORDINATES + NODE_COORDINATES * node
                    gradient[base + UY] = weight
                    if self.lever_m:
                        gradient[base + ROTX] = -self.lever_m * weight
        return gradient

    def state(self, t: float, q, q_t) -> tuple[float, float, dict[int, float]]:
        """(compression [m], its rate [m/s], dc/dq) at time t and the object's coordinates."""
        x = self.x_m(t)
        gradient = self.gradient(x)
        if self.crossing.obstacle is None:
            road, slope = 0.0, 0.0
        else:
            road, slope = self.crossing.obstacle.height_slope(x)
        compression = road + sum(c * float(q[i]) for i, c in gradient.items())
        rate = slope * self.crossing.speed_m_s * (not self.two_sided) + sum(c * float(q_t[i]) for i, c in gradient.items())
        return float(compression), float(rate), gradient

    def force_N(self, compression: float, rate: float) -> float:
        if self.two_sided:
            return self.stiffness * compression + self.damping * rate
        return released_tire_force(compression, rate, self.stiffness, self.damping, float_sign)

    def forces(self, mbs, t, item, q, q_t):
        """The generalised forces -F dc/dq (ObjectGenericODE2's forceUserFunction, on its right-hand side)."""
        compression, rate, gradient = self.state(t, q, q_t)
        force = self.force_N(compression, rate)
        out = np.zeros(self.size)
        for i, c in gradient.items():
            out[i] = -force * c
        return out

    def jacobian(self, mbs, t, item, q, q_t, factor, factor_t):
        """The left-hand side's derivative (f_ODE2 k + f_ODE2_t d) g g^T while the tire carries load, as sparse
        triplets (an exudyn MatrixContainer: no zero entries)."""
        compression, rate, gradient = self.state(t, q, q_t)
        matrix = exu.MatrixContainer()
        scale = factor * self.stiffness + factor_t * self.damping
        if self.force_N(compression, rate) > 0.0 or self.two_sided:
            rows = [[i, j, scale * gi * gj] for i, gi in gradient.items() for j, gj in gradient.items()]
        else:
            rows = [[1, 1, 1e-300]]  # not in contact: no stiffness (one negligible entry: the container's shape)
        matrix.SetWithSparseMatrix(np.array(rows), self.size, self.size)
        return matrix

    def histories(self, time_s, q, q_t) -> tuple[np.ndarray, np.ndarray]:
        """(force [N], compression [m]) at each stored sample (rows of the object's coordinates)."""
        forces, compressions = np.empty(len(time_s)), np.empty(len(time_s))
        for k, t in enumerate(time_s):
            compression, rate, _ = self.state(t, q[k], q_t[k])
            forces[k], compressions[k] = self.force_N(compression, rate), compression
        return forces, compressions


def simulate_deck_crossing(params, crossing: Crossing, settings: ExudynDeckSettings = ExudynDeckSettings()):
    """The truck crossing the deck at speed over the block: the static state at the start with every tire on
    the road, then the crossing; the shared Response of the governing slab (every slab's in `slabs`)."""
    settings.check_inputs(params)
    crossing.check_start(params)
    if crossing.load is not None:
        raise ValueError(f"{ENGINE}_deck: a crossing's load {type(crossing.load).__name__}: the deck carries the vehicle")
    settings = dataclasses.replace(settings, duration_s=crossing.duration_s)
    step = settings.step_for(params, CROSSING_MAX_STEP_S)
    mbs = exu.SystemContainer().AddSystem()
    midspan = params.bridge.span_m / 2.0
    stations, slabs = build_deck(mbs, params, settings, [midspan])
    _check_midspan_stencil(stations, midspan)
    ground_x = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=mbs.AddNode(NodePointGround()), coordinate=0))
    _, points = _add_vehicle(mbs, ground_x, params, 0.0, {}, {"front": {}, "rear": {}})
    tires, sensors = _add_moving_tires(mbs, params, crossing, stations, slabs, points)
    for i, slab in enumerate(slabs):
        for name, sensor in _midspan_sensors(mbs, slab, stations, midspan).items():
            sensors[f"slab{i} {name}"] = sensor
    simulation = assembled_static_state(mbs, settings, step)
    for tire in tires.values():
        tire.release()
    with _quiet_allocation_check():
        _solve_dynamic(mbs, simulation, settings)
    return _crossing_response(mbs, sensors, params, crossing, settings, step, tires, len(stations))


def _add_moving_tires(mbs, params, crossing, stations, slabs, points) -> tuple[dict, dict]:
    """Each wheel line's tire (MovingTire) on the slab under it; (the tires, their coordinate sensors)."""
    v, deck = params.vehicle, params.deck
    axle = {"front": (v.front_tire_stiffness_N_m, v.front_tire_damping_N_s_m),
            "rear": (v.rear_tire_stiffness_N_m, v.rear_tire_damping_N_s_m)}
    offsets = crossing.axle_offsets_m(params)
    tires, sensors = {}, {}
    for name, (axle_name, _, y) in wheel_points(params).items():
        slab = slabs[deck.slab_at(y)]
        stiffness, damping = axle[axle_name]
        tire = MovingTire(crossing, offsets[axle_name], y - slab.centre_z_m, stations, stiffness / 2.0, damping / 2.0)
        wheel = mbs.GetMarker(points[f"{axle_name}_wheel"][0])["nodeNumber"]
        empty = exu.MatrixContainer()
        empty.SetWithSparseMatrix(np.array([[1, 1, 1e-300]]), tire.size, tire.size)
        item = mbs.AddObject(ObjectGenericODE2(nodeNumbers=[wheel, *slab.nodes], massMatrix=empty,
                                               forceUserFunction=tire.forces, jacobianUserFunction=tire.jacobian))
        for kind, variable in (("q", exu.OutputVariableType.Coordinates), ("q_t", exu.OutputVariableType.Coordinates_t)):
            sensors[f"{name} {kind}"] = mbs.AddSensor(SensorBody(bodyNumber=item, outputVariableType=variable,
                                                                   storeInternal=True, writeToFile=False))
        tires[name] = tire
    return tires, sensors


def _crossing_response(mbs, sensors, params, crossing, settings, step_s, tires, node_count):
    """Histories in the shared convention (Exudyn's y up: deflection down); each tire's force and compression
    from its stored coordinates by its own law."""
    data = stored_data(mbs, sensors)
    deck = params.deck
    time = data["slab0 deflection"][:, 0]
    deflections = np.column_stack([-data[f"slab{i} deflection"][:, 2] for i in range(deck.slab_count)])
    moments = np.column_stack([midspan_moment_Nm({k.split(" ", 1)[1]: v[:, 3] for k, v in data.items()
                                                  if k.startswith(f"slab{i} ") and not k.endswith("deflection")},
                                                 deck.slab_bending_stiffnesses_Nm2[i]) for i in range(deck.slab_count)])
    forces, compressions = np.empty((len(DECK_WHEELS), len(time))), np.empty((len(DECK_WHEELS), len(time)))
    for j, name in enumerate(DECK_WHEELS):
        forces[j], compressions[j] = tires[name].histories(time, data[f"{name} q"][:, 1:], data[f"{name} q_t"][:, 1:])
    height = crossing.obstacle.height_m if crossing.obstacle else 0.0
    return deck_response(ENGINE + "_deck", params, height, time, deflections, moments, forces, compressions,
                         settings={"engine": ENGINE, "exudyn_version": exu.__version__, **asdict(settings),
                                   "step_used_s": step_s, "nodes_per_slab": node_count, "joint": deck.joint,
                                   "scenario": "crossing"})
