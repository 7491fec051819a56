"""The girder as Exudyn ANCF cable elements (ObjectANCFCable2D), pin at x = 0, roller at x = l.

The beam carries the full wheel loads with mass m/phi and stiffness EI/phi (see
multibody/common.py); its girder moment is EI times the element curvature.

Beam damping, matched to the damping ratio zeta on the first mode:
- "mass_proportional": the paper's Eq. 1 term C dy/dt, as grounded dashpots at the
  nodes, 2 zeta omega_1 (m/phi) times each node's tributary length. Mode n is damped
  with zeta omega_1 / omega_n, as the analytic method's default (eq5_damping).
- "stiffness_proportional": a bending damping moment d dkappa/dt with
  d = 2 zeta (EI/phi) / omega_1. Mode n is damped with zeta omega_n / omega_1.
"""

from dataclasses import dataclass

import exudyn as exu
import numpy as np
from exudyn.itemInterface import (
    CoordinateConstraint, MarkerBodyPosition, MarkerNodeCoordinate, NodePoint2DSlope1,
    NodePointGround, ObjectANCFCable2D, ObjectConnectorCoordinateSpringDamper, SensorBody,
    SensorNode,
)

from models.span import SpanHistories

from ..common import equivalent_beam, stations_with_nodes_at

# ObjectANCFCable2D's Gauss orders (its useReducedOrderIntegration): "reduced" 7 for the axial virtual work, 3 for the
# bending one, exact for the small-strain element's integrands (the cubic's curvature is linear, its axial strain
# quadratic, their products of degree 2 and 4); "full" 9 and 5, Exudyn's default. Measured (seven girders, Section
# 4.1 with E I x 100 and x 0.05, h = 0.1 and 0.25 m, VBI-2D's two crossings): every peak (moment, deflection, tire
# forces) of the two within 1.4e-6, a drop about 8 % faster reduced (alternating runs; python -m compare.benchmark).
ELEMENT_INTEGRATION = {"reduced": 1, "full": 0}


@dataclass
class ExudynBeam:
    """Handles of the beam's items in one Exudyn system."""

    mbs: object
    stations_m: np.ndarray
    nodes: list
    elements: list
    bending_stiffness_Nm2: float  # the girder's EI (moment = EI kappa)
    ground: dict  # {0: marker of the ground's x coordinate, 1: of its y coordinate}

    def element_at(self, x_m: float) -> tuple[int, float]:
        """(element index, local coordinate [m]) of the element containing x."""
        index = int(np.clip(np.searchsorted(self.stations_m, x_m, side="right") - 1, 0, len(self.elements) - 1))
        return index, x_m - self.stations_m[index]

    def node_at(self, x_m: float) -> int:
        index = int(np.argmin(np.abs(self.stations_m - x_m)))
        if abs(self.stations_m[index] - x_m) > 1e-9:
            raise ValueError(f"no beam node at x = {x_m} m")
        return index

    def position_marker(self, x_m: float):
        index, local = self.element_at(x_m)
        return self.mbs.AddMarker(MarkerBodyPosition(bodyNumber=self.elements[index], localPosition=[local, 0.0, 0.0]))

    def node_sensor(self, x_m: float, variable):
        """A stored sensor of the node at x (columns t, x, y, z of the variable)."""
        return self.mbs.AddSensor(SensorNode(nodeNumber=self.nodes[self.node_at(x_m)], outputVariableType=variable,
                                             storeInternal=True, writeToFile=False))

    def add_midspan_sensors(self, x_m: float) -> dict:
        """Displacement of the node at x, curvature just left and right of it."""
        node = self.node_at(x_m)
        lengths = np.diff(self.stations_m)
        sensor = dict(storeInternal=True, writeToFile=False)
        curvature = exu.OutputVariableType.CurvatureLocal
        return {
            "deflection": self.mbs.AddSensor(SensorNode(nodeNumber=self.nodes[node], outputVariableType=exu.OutputVariableType.Displacement, **sensor)),
            "curvature_left": self.mbs.AddSensor(SensorBody(bodyNumber=self.elements[node - 1], localPosition=[lengths[node - 1], 0.0, 0.0], outputVariableType=curvature, **sensor)),
            "curvature_right": self.mbs.AddSensor(SensorBody(bodyNumber=self.elements[node], localPosition=[0.0, 0.0, 0.0], outputVariableType=curvature, **sensor)),
        }

    def add_span_sensors(self, stations_m) -> dict:
        """Per station: the displacement at it, and the curvature on each element side that meets it."""
        sensor = dict(storeInternal=True, writeToFile=False)
        lengths = np.diff(self.stations_m)
        result = {}
        for j, x in enumerate(stations_m):
            index, local = self.element_at(x)
            sides = [(index, local)]
            if abs(local) < 1e-9 and index > 0:
                sides = [(index - 1, lengths[index - 1]), (index, 0.0)]
            result[f"span_deflection {j}"] = self.mbs.AddSensor(SensorBody(
                bodyNumber=self.elements[index], localPosition=[local, 0.0, 0.0],
                outputVariableType=exu.OutputVariableType.Displacement, **sensor))
            for k, (element, position) in enumerate(sides):
                result[f"span_curvature {j} {k}"] = self.mbs.AddSensor(SensorBody(
                    bodyNumber=self.elements[element], localPosition=[position, 0.0, 0.0],
                    outputVariableType=exu.OutputVariableType.CurvatureLocal, **sensor))
        return result

    def span_histories(self, data: dict, stations_m) -> SpanHistories:
        """Deflection (down) and girder moment EI kappa (sagging; the mean of both sides at a node)."""
        deflection = np.column_stack([-data[f"span_deflection {j}"][:, 2] for j in range(len(stations_m))])
        moment = np.column_stack([
            self.bending_stiffness_Nm2 * np.mean([data[name][:, 1] for name in data if name.startswith(f"span_curvature {j} ")],
                                                 axis=0)
            for j in range(len(stations_m))])
        return SpanHistories(np.asarray(stations_m, float), deflection, moment)

    def midspan_moment_Nm(self, data: dict) -> np.ndarray:
        """Girder moment EI kappa at the node (sagging positive), mean of both sides."""
        kappa = 0.5 * (data["curvature_left"][:, 1] + data["curvature_right"][:, 1])
        return self.bending_stiffness_Nm2 * kappa


def build_beam(mbs, params, settings, required_x_m) -> ExudynBeam:
    """ANCF elements with nodes at 0, l and each required x; supports; damping."""
    b = params.bridge
    mass, stiffness = equivalent_beam(params)
    stations = stations_with_nodes_at(b.span_m, settings.element_count, required_x_m)
    nodes = [mbs.AddNode(NodePoint2DSlope1(referenceCoordinates=[x, 0.0, 1.0, 0.0])) for x in stations]
    axial = b.youngs_modulus_Pa * b.cross_section_area_m2 / b.distribution_coefficient
    bending_damping = 0.0
    if settings.beam_damping == "stiffness_proportional":
        bending_damping = 2.0 * b.damping_ratio * stiffness / b.natural_frequency_rad_s(1)
    elements = [
        mbs.AddObject(ObjectANCFCable2D(
            nodeNumbers=[nodes[i], nodes[i + 1]], length=stations[i + 1] - stations[i],
            massPerLength=mass, bendingStiffness=stiffness, axialStiffness=axial,
            bendingDamping=bending_damping,
            useReducedOrderIntegration=ELEMENT_INTEGRATION[settings.element_integration],
        ))
        for i in range(len(stations) - 1)
    ]
    beam = ExudynBeam(mbs, stations, nodes, elements, b.bending_stiffness_Nm2, _ground_markers(mbs))
    _add_supports(mbs, beam)
    if settings.beam_damping == "mass_proportional" and b.damping_ratio > 0:
        # Eq. 1's C dy/dt on the vertical coordinate
        add_grounded_dashpots(mbs, beam.ground[1], beam.nodes, stations, 1,
                              2.0 * b.damping_ratio * b.natural_frequency_rad_s(1) * mass)
    return beam


def _ground_markers(mbs) -> dict:
    ground = mbs.AddNode(NodePointGround(referenceCoordinates=[0.0, 0.0, 0.0]))
    return {axis: mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=ground, coordinate=axis)) for axis in (0, 1)}


def _add_supports(mbs, beam: ExudynBeam) -> None:
    """Pin at x = 0 (x and y held), roller at x = l (y held)."""
    for node, axis in ((beam.nodes[0], 0), (beam.nodes[0], 1), (beam.nodes[-1], 1)):
        marker = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=node, coordinate=axis))
        mbs.AddObject(CoordinateConstraint(markerNumbers=[beam.ground[axis], marker]))


def add_grounded_dashpots(mbs, ground_marker, nodes, stations_m, coordinate: int, damping_per_length: float) -> None:
    """A distributed grounded damper lumped at the nodes: on each node's `coordinate`, damping_per_length
    [N s/m^2, or N m s/m for a rotation] times its tributary length (half of each element it joins)."""
    lengths = np.diff(stations_m)
    tributary = np.concatenate([[0.0], lengths]) / 2 + np.concatenate([lengths, [0.0]]) / 2
    for node, length in zip(nodes, tributary):
        marker = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=node, coordinate=coordinate))
        mbs.AddObject(ObjectConnectorCoordinateSpringDamper(
            markerNumbers=[ground_marker, marker], stiffness=0.0, damping=damping_per_length * length,
        ))
