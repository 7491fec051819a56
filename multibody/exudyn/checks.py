"""Reduced Exudyn models for verification against closed forms (used by the tests).

- beam_natural_frequencies_hz: the beam alone, undamped eigenvalues.
- beam_point_load_deflection_m: the beam alone under a static point load.
- simulate_dropped_mass: one mass on a compression-only tire spring, released from h
  above the deck at x = c (no vehicle, no static step).
"""

import exudyn as exu
import numpy as np
from exudyn.itemInterface import LoadForceVector, LoadMassProportional, MarkerBodyMass

from ..common import WHEEL_HEIGHT_M, engine_response
from .beam import build_beam
from .model import (
    ENGINE, UnilateralTire, _connector_sensor, _messages_to_stderr, _simulation_settings, _solve_dynamic,
    _vertical_spring, _wheel, assembled_static_state, stored_data,
)

COORDINATES_PER_NODE = 4  # x, y, slope x, slope y


def beam_natural_frequencies_hz(params, settings, count: int) -> np.ndarray:
    """The lowest `count` bending frequencies of the supported beam [Hz].

    Linearised about the straight beam, bending (y, slope y) and axial (x, slope x)
    coordinates decouple; the axial ones are held so that only bending modes remain.
    """
    mbs = exu.SystemContainer().AddSystem()
    beam = build_beam(mbs, params, settings, required_x_m=[params.bridge.span_m / 2.0])
    mbs.Assemble()
    total = COORDINATES_PER_NODE * len(beam.nodes)
    axial = [i for i in range(total) if i % COORDINATES_PER_NODE in (0, 2)]
    supports = [1, total - COORDINATES_PER_NODE + 1]
    with _messages_to_stderr():
        values, _ = mbs.ComputeODE2Eigenvalues(
            constrainedCoordinates=sorted(axial + supports), ignoreAlgebraicEquations=True, useAbsoluteValues=True)
    return np.sqrt(np.sort(values)[:count]) / (2 * np.pi)


def beam_point_load_deflection_m(params, settings, load_x_m: float, load_N: float, at_x_m: float) -> float:
    """Static deflection (down) at at_x_m under a downward point load at load_x_m."""
    mbs = exu.SystemContainer().AddSystem()
    beam = build_beam(mbs, params, settings, required_x_m=[load_x_m, at_x_m])
    mbs.AddLoad(LoadForceVector(markerNumber=beam.position_marker(load_x_m), loadVector=[0.0, -load_N, 0.0]))
    assembled_static_state(mbs, settings, settings.step_for(params))
    node = mbs.GetNodeOutput(beam.nodes[beam.node_at(at_x_m)], exu.OutputVariableType.Displacement)
    return -float(node[1])


def simulate_dropped_mass(params, mass_kg: float, tire_stiffness_N_m: float, height_m: float, settings):
    """A mass on an undamped one-sided tire spring falls from h onto the deck at x = c.

    Returns the shared Response (deflection at mid-span, rear tire force).
    """
    mbs = exu.SystemContainer().AddSystem()
    x = params.rear_axle_x_m
    midspan = params.bridge.span_m / 2.0
    beam = build_beam(mbs, params, settings, required_x_m=[x, midspan])
    wheel = _wheel(mbs, beam.ground[0], x, mass_kg, lift_m=height_m)
    g = params.test.gravity_m_s2
    mbs.AddLoad(LoadMassProportional(markerNumber=mbs.AddMarker(MarkerBodyMass(bodyNumber=wheel["body"])), loadVector=[0.0, -g, 0.0]))
    tire = UnilateralTire()
    tire.release()
    connector = _vertical_spring(mbs, beam.position_marker(x), wheel["marker"], tire_stiffness_N_m, 0.0, [0.0, WHEEL_HEIGHT_M, 0.0], tire)
    sensors = beam.add_midspan_sensors(midspan) | {
        "rear": _connector_sensor(mbs, connector, exu.OutputVariableType.Force),
        "rise": _connector_sensor(mbs, connector, exu.OutputVariableType.Displacement),
    }
    mbs.Assemble()
    _solve_dynamic(mbs, _simulation_settings(settings, settings.step_for(params)), settings)
    data = stored_data(mbs, sensors)
    rear = -data["rear"][:, 2]
    return engine_response(ENGINE, params, height_m, {
        "time_s": data["deflection"][:, 0], "midspan_deflection_m": -data["deflection"][:, 2],
        "midspan_moment_Nm": beam.midspan_moment_Nm(data), "front_tire_force_N": np.zeros_like(rear),
        "rear_tire_force_N": rear, "front_tire_compression_m": np.zeros_like(rear),
        "rear_tire_compression_m": -data["rise"][:, 2],
    }, settings={}, model=f"{ENGINE} dropped mass")


def beam_free_decay(params, settings, load_N: float = 1e5):
    """Mid-span deflection (down) after a static mid-span point load is removed at t = 0.

    Returns (times [s], deflection [m]); the decay shows the first mode's damping.
    """
    mbs = exu.SystemContainer().AddSystem()
    midspan = params.bridge.span_m / 2.0
    beam = build_beam(mbs, params, settings, required_x_m=[midspan])
    load = mbs.AddLoad(LoadForceVector(markerNumber=beam.position_marker(midspan), loadVector=[0.0, -load_N, 0.0]))
    sensors = beam.add_midspan_sensors(midspan)
    simulation = assembled_static_state(mbs, settings, settings.step_for(params))
    mbs.SetLoadParameter(load, "loadVector", [0.0, 0.0, 0.0])
    _solve_dynamic(mbs, simulation, settings)
    data = mbs.GetSensorStoredData(sensors["deflection"])
    return data[:, 0], -data[:, 2]
