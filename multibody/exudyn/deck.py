"""Exudyn model of the drop on a deck of slabs (models/deck.py): one 3D beam per slab, hinged edges.

Frame: x along the span from the pin, y up (as the girder model), z across the deck (the deck's y, from its edge at
slab 1). Each slab is a chain of ObjectBeamGeometricallyExact elements (Simo-Reissner, two rigid-body nodes with
Lie-group rotation vectors). Exudyn 1.13 has two 3D beams with torsion, this one and ObjectANCFBeam (both marked
"under construction" in its documentation; the ANCF cable has no torsion): this one because its nodes carry the
twist as a coordinate, so a joint is one linear equation on two nodes, and it solved statically and dynamically
here (verified against modal_deck: tests/test_deck_engines.py). Section: EI (vertical bending, about local z), GJ
(twist about x), mass m and polar mass moment I_p per length; Euler-Bernoulli as the other deck models: the shear
and axial stiffnesses are STIFF_FACTOR (10 pi / l)^2 EI and the bending rotary inertia ROTARY_INERTIA_FACTOR I_p
(their effect on the first ten frequencies: a few tenths of a per cent; stiffer or lighter stall the Newton
iterations). The linear element's curvature is constant per element: the mid-span moment is extrapolated
linearly from the two elements on each side (exact where the moment is linear, as between point loads) and
averaged over both sides.

Supports: fork bearings (deflection and twist held at both ends, the pin also holds x); every node is held
laterally (z: the deck's in-plane stiffness is not the question). Joints at every interior node: "hinged", the
edges' vertical displacements equal, a linear constraint on the nodes' coordinates (small rotations; an
ObjectJointGeneric between MarkerBodyRigid edges, geometrically exact, gives the same static state to 1e-8 at
2.5 x the cost: six equations per joint instead of one); "rigid" also the twists equal. Damping (beam_damping) as
modal_deck's: mass-proportional dashpots on every node's vertical and twist coordinates (2 zeta omega_r m and
I_p per tributary length) or stiffness-proportional section damping (2 zeta / omega_r on EI and GJ), omega_r the
deck's beam frequency. The vehicle: the girder model's half-car (model.py), each axle on two tires, one per wheel
line, half its tire stiffness and damping each, each compression-only, the tires force elements of our own over the
slab's nodes (deck_tires.py: the drop's and the crossing's, deck_crossing.py); rigid in roll, or (vehicle_roll =
"free") one roll coordinate with deck.vehicle_roll_inertia_kg_m2 moved by the tires alone (models/deck.py).
"""

from contextlib import contextmanager
from dataclasses import asdict, dataclass

import exudyn as exu
import numpy as np
from exudyn.itemInterface import (
    CoordinateConstraint, CoordinateVectorConstraint, LoadForceVector, MarkerBodyRigid, MarkerNodeCoordinate,
    MarkerNodeCoordinates, MarkerNodePosition, MarkerNodeRigid, NodePointGround, NodeRigidBodyRotVecLG,
    ObjectBeamGeometricallyExact, ObjectGround, ObjectJointGeneric, SensorBody, SensorNode,
)

from models.deck import VEHICLE_ROLL, roll_inertia_kg_m2, wheel_points
from models.settings import check_choice

from ..common import check_axles_inside_span, deck_response, half_sine_nodal_loads_N, LINE_LOAD_N_M, stations_with_nodes_at
from .beam import add_grounded_dashpots
from .deck_tires import add_deck_tires, add_roll_node, tire_histories
from .model import (ENGINE, ExudynSettings, _messages_to_stderr, _solve_dynamic, add_half_car, assembled_static_state,
                    stored_data)

STIFF_FACTOR = 30.0            # EA = GA = 30 (10 pi / l)^2 EI: shear deflection 0.3 % of bending at harmonic 3
ROTARY_INERTIA_FACTOR = 0.03   # bending rotary inertia 0.03 I_p: harmonic 3's frequency -0.1 % (Euler-Bernoulli: none)
# The deck's drop (README, "the 3D deck"): at 1 ms and Newton to 1e-3 the loaded slab's peaks are within 0.3 % (moment)
# and 0.03 % (deflection) of 0.25 ms and 1e-4's on the three Section 5 cases, at a seventh of the time (8 s per 2 s).
# Newton converges on its increment: the residual stalls near 1e-4..1e-3 of the step's first (round-off under the
# stiffness contrast), which in the free vibration after a crossing halved steps to 1/32 (90 s for the 7-slab deck's
# 3.3 s crossing at 20 elements); on the increment at 1e-3 it takes 13.5 s, and its peaks are those at 1e-5 within
# 1e-4 (the residual's at 1e-3 within 0.26 %); on the Section 5 drop (case 3, 40 elements) within 7e-6 (the
# residual's 1e-3 low on the moment).
NEWTON_CONVERGENCE = "increment"
NEWTON_RELATIVE_TOLERANCE = 1e-3
NEWTON_MAX_ITERATIONS = 10        # a step that stalls is halved sooner (the same peaks as with 25, 10-25 % less time)
DECK_MAX_STEP_S = 1e-3            # the girder's drop takes 0.25 ms (its moment's convergence); the deck's moves 0.3 %
# The static state's Newton: the girder's goal, 1e-6 of the first residual (model.py STATIC_RELATIVE_TOLERANCE). At 40
# elements a slab's residual has a floor of 1.1-1.3e-7 of the load (roundoff, the stiffness contrast), which a goal of
# 1e-7 met only by chance (17 iterations on the 7-slab deck); 1e-6 is 0.1 N on the 1e5 N wheel loads.
STORE = dict(storeInternal=True, writeToFile=False)


@dataclass(frozen=True)
class ExudynDeckSettings(ExudynSettings):
    """The girder model's settings (element_count per slab), with the deck's step limit and Newton; no span outputs
    or acceleration sensors on the deck; its tires are Python force elements (deck_tires.py), not the girder's
    connectors, so tire_function is "python"."""

    max_step_s: float | None = DECK_MAX_STEP_S
    newton_relative_tolerance: float = NEWTON_RELATIVE_TOLERANCE
    newton_convergence: str = NEWTON_CONVERGENCE
    newton_max_iterations: int = NEWTON_MAX_ITERATIONS
    vehicle_roll: str = "rigid"
    tire_function: str = "python"

    def __post_init__(self):
        super().__post_init__()
        check_choice("vehicle_roll", self.vehicle_roll, VEHICLE_ROLL)
        if self.tire_function != "python":
            raise ValueError(f"tire_function = {self.tire_function!r}: the deck's tires are Python force elements "
                             "(multibody/exudyn/deck_tires.py); expected 'python'")
        if self.element_integration != ExudynSettings.element_integration:
            raise ValueError(f"element_integration = {self.element_integration!r}: the girder's ANCF cable's Gauss "
                             "orders; the deck's slabs are 3D beams with their own (expected the default)")

    def check_inputs(self, params) -> None:
        if params.deck is None:
            raise ValueError(f"{ENGINE}_deck: {params.name} has no [deck] (models/README.md)")
        roll_inertia_kg_m2(f"{ENGINE}_deck", params, self.vehicle_roll)
        if self.span_outputs or self.acceleration_stations_m:
            raise ValueError(f"{ENGINE}_deck: span outputs and acceleration sensors are not modelled on the deck")
        check_axles_inside_span(params, ENGINE)
        self.step_for(params)


@dataclass
class ExudynSlab:
    """One slab's items: its nodes at `stations_m`, its elements, its centre z [m]."""

    nodes: list
    elements: list
    centre_z_m: float


def _section(deck, slab: int, span_m: float, damping: str, zeta: float, reference_rad_s: float):
    """The slab's BeamSection: stiffness diag [EA, GA_y, GA_z, GJ, EI_y, EI_z] (local y up: EI_z bends it
    vertically), inertia diag [I_p, rotary, rotary], damping on GJ and EI_z if stiffness-proportional."""
    bending, torsion = deck.slab_bending_stiffnesses_Nm2[slab], deck.slab_torsional_stiffnesses_Nm2[slab]
    stiff = STIFF_FACTOR * (10.0 * np.pi / span_m) ** 2 * bending
    section = exu.BeamSection()
    section.stiffnessMatrix = np.diag([stiff, stiff, stiff, torsion, bending, bending])
    polar = deck.slab_polar_inertias_kg_m[slab]
    section.inertia = np.diag([polar, ROTARY_INERTIA_FACTOR * polar, ROTARY_INERTIA_FACTOR * polar])
    section.massPerLength = deck.slab_masses_kg_m[slab]
    if damping == "stiffness_proportional":
        factor = 2.0 * zeta / reference_rad_s
        section.dampingMatrix = np.diag([0.0, 0.0, 0.0, factor * torsion, factor * bending, factor * bending])
    return section


def build_deck(mbs, params, settings: ExudynSettings, required_x_m) -> tuple[np.ndarray, list[ExudynSlab]]:
    """The slabs (element_count elements each, nodes at 0, l and each required x), supports, joints, damping."""
    deck, b = params.deck, params.bridge
    stations = stations_with_nodes_at(b.span_m, settings.element_count, required_x_m)
    reference = deck.beam_frequency_rad_s(b.span_m)
    ground = mbs.AddObject(ObjectGround())
    ground_node = mbs.AddNode(NodePointGround(referenceCoordinates=[0.0, 0.0, 0.0]))
    held = {axis: mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=ground_node, coordinate=axis)) for axis in range(3)}
    slabs = []
    for i, centre in enumerate(deck.centres_y_m):
        section = _section(deck, i, b.span_m, settings.beam_damping, b.damping_ratio, reference)
        nodes = [mbs.AddNode(NodeRigidBodyRotVecLG(referenceCoordinates=[x, 0.0, centre, 0.0, 0.0, 0.0]))
                 for x in stations]
        elements = [mbs.AddObject(ObjectBeamGeometricallyExact(nodeNumbers=[nodes[j], nodes[j + 1]],
                                                               length=stations[j + 1] - stations[j], sectionData=section))
                    for j in range(len(stations) - 1)]
        slabs.append(ExudynSlab(nodes, elements, centre))
        _add_supports(mbs, ground, nodes, stations, centre)
        for node in nodes[1:-1]:
            lateral = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=node, coordinate=2))
            mbs.AddObject(CoordinateConstraint(markerNumbers=[held[2], lateral]))
        if settings.beam_damping == "mass_proportional" and b.damping_ratio > 0:
            rate = 2.0 * b.damping_ratio * reference  # on the deflection (m) and the twist (I_p)
            add_grounded_dashpots(mbs, held[1], nodes, stations, 1, rate * deck.slab_masses_kg_m[i])
            add_grounded_dashpots(mbs, held[1], nodes, stations, 3, rate * deck.slab_polar_inertias_kg_m[i])
    _add_joints(mbs, deck, slabs, len(stations))
    return stations, slabs


def _add_joints(mbs, deck, slabs, node_count: int) -> None:
    """At every interior node: the edges' vertical displacements equal (small rotations: y_i - (b_i/2) rot_x,i =
    y_(i+1) + (b_(i+1)/2) rot_x,(i+1), Exudyn's rotation about x taking a point at +z down), and for a rigid
    joint the twists equal too. CoordinateVectorConstraint: A_0 q_0 - A_1 q_1 = 0."""
    widths = deck.slab_widths_m
    for i in range(deck.slab_count - 1):
        for j in range(1, node_count - 1):  # at the supports the bearings already hold both edges
            markers = [mbs.AddMarker(MarkerNodeCoordinates(nodeNumber=slabs[k].nodes[j])) for k in (i, i + 1)]
            rows = 2 if deck.joint == "rigid" else 1
            left, right = np.zeros((rows, 6)), np.zeros((rows, 6))
            left[0, 1], left[0, 3] = 1.0, -widths[i] / 2.0
            right[0, 1], right[0, 3] = 1.0, widths[i + 1] / 2.0
            if rows == 2:
                left[1, 3] = right[1, 3] = 1.0
            mbs.AddObject(CoordinateVectorConstraint(markerNumbers=markers, scalingMarker0=left, scalingMarker1=right,
                                                     offset=[0.0] * rows))


def _add_supports(mbs, ground, nodes, stations, centre_z_m: float) -> None:
    """Fork bearings: the pin holds x, y, z and the twist; the roller y, z and the twist."""
    for node, x, axes in ((nodes[0], stations[0], [1, 1, 1, 1, 0, 0]), (nodes[-1], stations[-1], [0, 1, 1, 1, 0, 0])):
        markers = [mbs.AddMarker(MarkerBodyRigid(bodyNumber=ground, localPosition=[x, 0.0, centre_z_m])),
                   mbs.AddMarker(MarkerNodeRigid(nodeNumber=node))]
        mbs.AddObject(ObjectJointGeneric(markerNumbers=markers, constrainedAxes=axes))


def _midspan_sensors(mbs, slab: ExudynSlab, stations, midspan_m: float) -> dict:
    """The mid-span node's displacement and the curvature at the centres of the two elements on each side."""
    node = int(np.argmin(np.abs(stations - midspan_m)))
    curvature = exu.OutputVariableType.CurvatureLocal
    sensors = {"deflection": mbs.AddSensor(SensorNode(nodeNumber=slab.nodes[node],
                                                      outputVariableType=exu.OutputVariableType.Displacement, **STORE))}
    sides = (("left_near", node - 1), ("left_far", node - 2), ("right_near", node), ("right_far", node + 1))
    for name, element in sides:
        sensors[name] = mbs.AddSensor(SensorBody(bodyNumber=slab.elements[element], localPosition=[0.0, 0.0, 0.0],
                                                 outputVariableType=curvature, **STORE))
    return sensors


def midspan_moment_Nm(curvatures: dict, bending_stiffness_Nm2: float):
    """EI times the node's curvature: each side's two element-centre curvatures (vertical bending, local z; a
    sample or a history) extrapolated to the node (uniform elements: kappa_near + (kappa_near - kappa_far) / 2),
    averaged over both sides (sagging positive)."""
    sides = [1.5 * curvatures[f"{side}_near"] - 0.5 * curvatures[f"{side}_far"] for side in ("left", "right")]
    return bending_stiffness_Nm2 * 0.5 * (sides[0] + sides[1])


def line_load_slab_moments_Nm(params, loaded_slab: int, settings: ExudynDeckSettings = ExudynDeckSettings(),
                              amplitude_N_m: float = LINE_LOAD_N_M) -> np.ndarray:
    """Every slab's mid-span moment [N m] in the static state under p sin(pi x / l) [N/m, down] on slab
    `loaded_slab`'s centre line (lumped on its nodes: common.half_sine_nodal_loads_N), by the drop's static
    solve, the moment as in the drop (midspan_moment_Nm)."""
    settings.check_inputs(params)
    mbs = exu.SystemContainer().AddSystem()
    midspan = params.bridge.span_m / 2.0
    stations, slabs = build_deck(mbs, params, settings, [midspan])
    _check_midspan_stencil(stations, midspan)
    loads = half_sine_nodal_loads_N(stations, amplitude_N_m)
    for node, load in zip(slabs[loaded_slab].nodes[1:-1], loads[1:-1]):
        mbs.AddLoad(LoadForceVector(markerNumber=mbs.AddMarker(MarkerNodePosition(nodeNumber=node)),
                                    loadVector=[0.0, -load, 0.0]))
    sensors = [_midspan_sensors(mbs, slab, stations, midspan) for slab in slabs]
    assembled_static_state(mbs, settings, settings.step_for(params))
    bending = params.deck.slab_bending_stiffnesses_Nm2
    return np.array([midspan_moment_Nm({name: mbs.GetSensorValues(sensor)[2] for name, sensor in slab.items()
                                        if name != "deflection"}, ei) for slab, ei in zip(sensors, bending)])


def simulate_deck_drop(params, height_m: float, settings: ExudynDeckSettings = ExudynDeckSettings()):
    """Static state with the rear wheels on the obstacle of height h, then the drop; the shared Response of the
    governing slab, with every slab's in `slabs` (multibody/common.deck_response)."""
    height_m = params.check_bump_height(height_m)
    settings.check_inputs(params)
    step = settings.step_for(params)
    mbs = exu.SystemContainer().AddSystem()
    stations, slabs = build_deck(mbs, params, settings,
                                 [params.rear_axle_x_m, params.front_axle_x_m, params.bridge.span_m / 2.0])
    paths = {name: _standing_at(x) for name, (_, x, _) in wheel_points(params).items()}

    def road(axle: str):
        obstacle = height_m if axle == "rear" else 0.0
        return lambda x_m, released: (0.0 if released else obstacle, 0.0)

    return vehicle_on_deck(mbs, params, settings, step, stations, slabs, height_m, paths, road, height_m, "drop",
                           standing=True)


def _standing_at(x_m: float):
    return lambda t, released: (x_m, 0.0)


def vehicle_on_deck(mbs, params, settings, step_s: float, stations, slabs, lift_m: float, paths: dict, road,
                    height_m: float, scenario: str, standing: bool = False):
    """The half-car (its rear wheel lifted by lift_m; its roll where vehicle_roll is "free") on the deck's tires
    (deck_tires.py: paths and road the drop's or the crossing's, standing the drop's), the mid-span sensors, the
    static state with the tires two-sided, their release and the dynamic solve; the shared Response."""
    midspan = params.bridge.span_m / 2.0
    _check_midspan_stencil(stations, midspan)
    ground_x = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=mbs.AddNode(NodePointGround()), coordinate=0))
    points = add_half_car(mbs, ground_x, params, lift_m)
    wheel_nodes = {axle: mbs.GetMarker(points[f"{axle}_wheel"][0])["nodeNumber"] for axle in ("front", "rear")}
    roll = add_roll_node(mbs, roll_inertia_kg_m2(f"{ENGINE}_deck", params, settings.vehicle_roll))
    tires, sensors = add_deck_tires(mbs, params, stations, slabs, wheel_nodes, paths, road, roll, standing)
    slab_sensors = [_midspan_sensors(mbs, slab, stations, midspan) for slab in slabs]
    simulation = assembled_static_state(mbs, settings, step_s)
    for tire in tires.values():
        tire.release()
    with _quiet_allocation_check():
        _solve_dynamic(mbs, simulation, settings)
    return _deck_response(mbs, sensors, slab_sensors, tires, params, height_m, settings, step_s, len(stations),
                          scenario)


@contextmanager
def _quiet_allocation_check():
    """Exudyn's solver prints a warning when a step allocates memory; its geometrically exact beam does in every
    step (Exudyn's own, not a user function's): the check is off during the deck's solve, restored after."""
    import exudyn.solver

    saved = exudyn.solver.solverCheckMemoryAllocationsThreshold
    exudyn.solver.solverCheckMemoryAllocationsThreshold = float("inf")  # the switch in 1.13.6 is this threshold
    try:
        yield
    finally:
        exudyn.solver.solverCheckMemoryAllocationsThreshold = saved


def _check_midspan_stencil(stations, midspan_m: float) -> None:
    """The moment's extrapolation needs two equal elements on each side of mid-span."""
    node = int(np.argmin(np.abs(stations - midspan_m)))
    lengths = np.diff(stations)[node - 2:node + 2]
    if node < 2 or node > len(stations) - 3 or abs(lengths[0] - lengths[1]) > 1e-9 * lengths[1] \
            or abs(lengths[2] - lengths[3]) > 1e-9 * lengths[2]:
        raise ValueError(f"{ENGINE} deck: the elements around mid-span are not uniform ({list(lengths)} m): "
                         "choose an element_count that gives two equal elements on each side")


def _deck_response(mbs, sensors, slab_sensors, tires, params, height_m, settings, step_s, node_count, scenario: str):
    """Histories in the shared convention (Exudyn's y up: deflection down): each slab's from its mid-span sensors
    (slab_sensors, one dict per slab: _midspan_sensors); each tire's force and compression from its stored
    coordinates (sensors) by its own law (deck_tires.tire_histories)."""
    deck = params.deck
    slab_data = [stored_data(mbs, slab) for slab in slab_sensors]
    time = slab_data[0]["deflection"][:, 0]
    deflections = np.column_stack([-slab["deflection"][:, 2] for slab in slab_data])
    curvatures = [{name: rows[:, 3] for name, rows in slab.items() if name != "deflection"} for slab in slab_data]
    moments = np.column_stack([midspan_moment_Nm(slab, ei)
                               for slab, ei in zip(curvatures, deck.slab_bending_stiffnesses_Nm2)])
    forces, compressions = tire_histories(stored_data(mbs, sensors), tires, time)
    return deck_response(ENGINE + "_deck", params, height_m, time, deflections, moments, forces, compressions,
                         settings={"engine": ENGINE, "exudyn_version": exu.__version__, **asdict(settings),
                                   "step_used_s": step_s, "nodes_per_slab": node_count, "joint": deck.joint,
                                   "scenario": scenario})


def deck_frequencies_Hz(params, settings: ExudynDeckSettings = ExudynDeckSettings(), count: int = 10) -> np.ndarray:
    """The lowest `count` undamped frequencies [Hz] of the deck alone (no vehicle), from Exudyn's eigenvalues of
    the constrained system (the joints and supports projected out by its SVD of the constraint Jacobian)."""
    mbs = exu.SystemContainer().AddSystem()
    build_deck(mbs, params, settings, [params.bridge.span_m / 2.0])
    mbs.Assemble()
    with _messages_to_stderr():
        squares, _ = mbs.ComputeODE2Eigenvalues(exu.SimulationSettings(), useSparseSolver=False,
                                                ignoreAlgebraicEquations=False, convert2Frequencies=False,
                                                useAbsoluteValues=True)
    return np.sqrt(np.sort(np.abs(squares))[:count]) / (2.0 * np.pi)
