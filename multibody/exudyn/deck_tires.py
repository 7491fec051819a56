"""The deck's tires (deck.py: the drop, deck_crossing.py: the crossing) as force elements of our own.

Each of the four tires is an ObjectGenericODE2 over its wheel's node, the vehicle's roll node where it rolls
(vehicle_roll = "free") and every node of the slab under its wheel line: Exudyn 1.13 has no sliding joint for its
3D beams (ObjectJointSliding2D is the planar cable's), and a marker's point is fixed, so the deck point and the
roll enter through this element's force and Jacobian. At time t the tire's deck point is at x_j(t) on its wheel
line z_j (the drop: the wheel's station, fixed; the crossing: x_rear(t) + its axle's offset); on the span, in
element e (nodes a, b) at xi = (x_j - x_a) / (x_b - x_a), its rise over its rest height is the element's linear
interpolation (the geometrically exact beam's own, two-node) of the nodes' rise less the twist's lever:

    w_j = sum_(n = a, b) N_n (u_y,n - e_j rot_x,n),   N_a = 1 - xi, N_b = xi,   e_j = z_j - z_slab [m]

(small rotations; Exudyn's rotation about x takes a point at +z down, as in the joints), and off the span 0 (the
rigid approach). The compression c = r(x_j) - (y_wheel + s_j phi - w_j) [m] (positive pressed; r the road: the
drop's obstacle under the rear tires until the release, or the crossing's block profile; s_j the tire's offset from
the vehicle's centre line, +t/2 on the right wheel line, as MuJoCo's deck; phi the roll, none when rigid in roll),
its rate the total derivative c' = r' - (y_wheel' + s_j phi' - w_j') with w_j' = sum_n N_n (u_y,n' - e_j rot_x,n')
+ x_j' sum_n N_n,x (u_y,n - e_j rot_x,n) (the deck point moving along the deflected slab at x_j' = v; 0 in a drop:
as the modal crossing's and MuJoCo's). The force is the drop's law: two-sided k c + d c' in the static state, then
compression-only (common.released_tire_force) with half the axle's k and d per tire. The generalised forces are
-F dc/dq: +F on y_wheel, +s_j F on phi, -N_n F on u_y,n and +N_n e_j F on rot_x,n; the Jacobian
g (k g + d v g_x)^T f_ODE2 + d g g^T f_ODE2_t with g = dc/dq and g_x its x-derivative, while the tire carries load
(the modified Newton's tangent, not the exact one at the switch).
"""

import bisect

import exudyn as exu
import numpy as np
from exudyn.itemInterface import NodeGenericODE2, ObjectGenericODE2, SensorBody

from models.deck import DECK_WHEELS, wheel_points, wheel_tires

from ..common import float_sign, released_tire_force

WHEEL_COORDINATES = 2   # the wheel's NodePoint2D: x (held), y
NODE_COORDINATES = 6    # a slab node: u_x, u_y, u_z, rot_x, rot_y, rot_z
UY, ROTX = 1, 3
NODE_WEIGHT_FLOOR = 1e-12  # a node's interpolation weight below this is the point standing on its neighbour


class DeckTire:
    """One tire as an ObjectGenericODE2's user functions (module docstring); its coordinates [x_wheel, y_wheel,
    (phi), then the six of each slab node in `nodes`] (indices into stations_m: every node for a crossing, the
    wheel's station's for a drop). path(t, released) -> (x_j [m], x_j' [m/s]) and road(x, released) -> (r [m],
    r' [m/s]) are the drop's or the crossing's; before release() the static state's two-sided law."""

    def __init__(self, path, road, lever_m: float, roll_offset_m: float | None, stations_m, nodes, stiffness_N_m: float,
                 damping_N_s_m: float):
        self.path, self.road, self.lever_m, self.roll_offset_m = path, road, lever_m, roll_offset_m
        self.stations_m = [float(x) for x in stations_m]  # plain floats: looked up at every call
        self.span_m = self.stations_m[-1]
        self.first_node = WHEEL_COORDINATES + (roll_offset_m is not None)
        self.bases = {node: self.first_node + NODE_COORDINATES * k for k, node in enumerate(nodes)}
        self.stiffness, self.damping = stiffness_N_m, damping_N_s_m
        self.size = self.first_node + NODE_COORDINATES * len(nodes)
        self.released = False
        self.cached = (None, None, None)  # (t, released, (x, speed, g, g_x)): Newton's iterations share a time

    def release(self) -> None:
        self.released = True

    def gradient(self, x_m: float, moving: bool) -> tuple[dict[int, float], dict[int, float]]:
        """(dc/dq, its x-derivative): {coordinate index: coefficient} of the compression with the deck point at x
        (the second only where the point moves; a ValueError if x needs a node the element does not hold)."""
        gradient, along = {1: -1.0}, {}
        if self.roll_offset_m is not None:
            gradient[WHEEL_COORDINATES] = -self.roll_offset_m
        if 0.0 < x_m < self.span_m:
            e = min(bisect.bisect_right(self.stations_m, x_m) - 1, len(self.stations_m) - 2)
            length = self.stations_m[e + 1] - self.stations_m[e]
            xi = (x_m - self.stations_m[e]) / length
            for node, weight, slope in ((e, 1.0 - xi, -1.0 / length), (e + 1, xi, 1.0 / length)):
                if weight > NODE_WEIGHT_FLOOR or (moving and node in self.bases):
                    if node not in self.bases:
                        raise ValueError(f"deck tire at x = {x_m} m: node {node} is not in its element")
                    gradient[self.bases[node] + UY] = weight
                    if moving:
                        along[self.bases[node] + UY] = slope
                    if self.lever_m:
                        gradient[self.bases[node] + ROTX] = -self.lever_m * weight
                        if moving:
                            along[self.bases[node] + ROTX] = -self.lever_m * slope
        return gradient, along

    def point(self, t: float) -> tuple[float, float, dict[int, float], dict[int, float]]:
        """(x [m], x' [m/s], dc/dq, its x-derivative) at time t (kept for the time: Newton's iterations share it)."""
        cached_t, cached_released, point = self.cached
        if cached_t != t or cached_released != self.released:
            x, speed = self.path(t, self.released)
            point = (x, speed, *self.gradient(x, speed != 0.0))
            self.cached = (t, self.released, point)
        return point

    def state(self, t: float, q, q_t) -> tuple[float, float, dict[int, float]]:
        """(compression [m], its rate [m/s], dc/dq) at time t and the element's coordinates."""
        x, speed, gradient, along = self.point(t)
        road, road_rate = self.road(x, self.released)
        compression = road + sum(c * float(q[i]) for i, c in gradient.items())
        rate = road_rate + sum(c * float(q_t[i]) for i, c in gradient.items()) \
            + speed * sum(c * float(q[i]) for i, c in along.items())
        return float(compression), float(rate), gradient

    def force_N(self, compression: float, rate: float) -> float:
        if not self.released:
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
        """The left-hand side's derivative g (f_ODE2 (k g + d v g_x) + f_ODE2_t d g)^T while the tire carries load
        (before the release always), as sparse triplets (an exudyn MatrixContainer: no zero entries)."""
        compression, rate, gradient = self.state(t, q, q_t)
        if self.force_N(compression, rate) > 0.0 or not self.released:
            _, speed, _, along = self.point(t)
            position = {j: self.stiffness * gj for j, gj in gradient.items()}
            for j, slope in along.items():
                position[j] = position.get(j, 0.0) + self.damping * speed * slope
            rows = [[i, j, gi * (factor * position.get(j, 0.0) + factor_t * self.damping * gradient.get(j, 0.0))]
                    for i, gi in gradient.items() for j in position.keys() | gradient.keys()]
            rows = [row for row in rows if row[2]]
        else:
            rows = [[1, 1, 1e-300]]  # not in contact: no stiffness (one negligible entry: the container's shape)
        return _sparse(rows, self.size)

    def histories(self, time_s, q, q_t) -> tuple[np.ndarray, np.ndarray]:
        """(force [N], compression [m]) at each stored sample (rows of the element's coordinates)."""
        forces, compressions = np.empty(len(time_s)), np.empty(len(time_s))
        for k, t in enumerate(time_s):
            compression, rate, _ = self.state(t, q[k], q_t[k])
            forces[k], compressions[k] = self.force_N(compression, rate), compression
        return forces, compressions


def _sparse(rows, size: int):
    matrix = exu.MatrixContainer()
    matrix.SetWithSparseMatrix(np.array(rows, float), size, size)
    return matrix


def add_roll_node(mbs, roll_inertia_kg_m2: float | None):
    """The vehicle's roll phi [rad] (vehicle_roll = "free"): one coordinate with the roll inertia [kg m^2], moved by
    the tires alone; None when rigid in roll (roll_inertia None)."""
    if roll_inertia_kg_m2 is None:
        return None
    node = mbs.AddNode(NodeGenericODE2(referenceCoordinates=[0.0], initialCoordinates=[0.0],
                                       initialCoordinates_t=[0.0], numberOfODE2Coordinates=1))
    mbs.AddObject(ObjectGenericODE2(nodeNumbers=[node], massMatrix=[[roll_inertia_kg_m2]]))
    return node


def add_deck_tires(mbs, params, stations_m, slabs, wheel_nodes: dict, paths: dict, road, roll_node=None,
                   standing: bool = False) -> tuple[dict, dict]:
    """Each wheel line's tire (DeckTire) on the slab under it: paths {wheel of DECK_WHEELS: path(t, released)},
    road(axle)(x, released) its road; wheel_nodes {axle: the wheel's node}; standing (the drop): each tire's
    element holds only the node at its station (eight coordinates instead of the slab's), else every node of the
    slab (the crossing); (the tires, their coordinate sensors)."""
    deck, laws = params.deck, wheel_tires(params)
    tires, sensors = {}, {}
    for name, (axle, _, y) in wheel_points(params).items():
        slab = slabs[deck.slab_at(y)]
        stiffness, damping, lever = laws[name]
        indices = [int(np.argmin(np.abs(np.asarray(stations_m) - paths[name](0.0, False)[0])))] if standing \
            else range(len(stations_m))
        tire = DeckTire(paths[name], road(axle), y - slab.centre_z_m, None if roll_node is None else lever, stations_m,
                        indices, stiffness, damping)
        nodes = [wheel_nodes[axle], *([] if roll_node is None else [roll_node]), *(slab.nodes[i] for i in indices)]
        item = mbs.AddObject(ObjectGenericODE2(nodeNumbers=nodes, massMatrix=_sparse([[1, 1, 1e-300]], tire.size),
                                               forceUserFunction=tire.forces, jacobianUserFunction=tire.jacobian))
        for kind, variable in (("q", exu.OutputVariableType.Coordinates), ("q_t", exu.OutputVariableType.Coordinates_t)):
            sensors[f"{name} {kind}"] = mbs.AddSensor(SensorBody(bodyNumber=item, outputVariableType=variable,
                                                                 storeInternal=True, writeToFile=False))
        tires[name] = tire
    return tires, sensors


def tire_histories(data: dict, tires: dict, time_s) -> tuple[np.ndarray, np.ndarray]:
    """(forces, compressions) (wheel of DECK_WHEELS, time) from the tires' stored coordinates by their own law."""
    forces, compressions = np.empty((len(DECK_WHEELS), len(time_s))), np.empty((len(DECK_WHEELS), len(time_s)))
    for j, name in enumerate(DECK_WHEELS):
        forces[j], compressions[j] = tires[name].histories(time_s, data[f"{name} q"][:, 1:], data[f"{name} q_t"][:, 1:])
    return forces, compressions
