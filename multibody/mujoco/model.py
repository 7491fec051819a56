"""MuJoCo model of the bump test: a chain of rigid links, the half-car, contact tires.

    response = simulate_drop(params, height_m=0.25, settings=MujocoSettings())

Procedure (as the Exudyn model): the static state with the rear tire on the obstacle
(tendons `obstacle` and `front_tire_static`, two-sided, contacts off), found by
Newton's method on qacc(q) = 0; the step is checked (or chosen) by the spectral
radius of the one-step transition matrix there; then the tires are released (tendons
off, contacts on) and the system is stepped in blocks, one block per output sample.

By job: settings.py (MujocoSettings), bump.py (the compiled model and its parts), tires.py (the contact
tires' calibration), static.py (the static state), stepping.py (the stable step and the stepping); this
module runs the drop and makes its Response.
"""

from dataclasses import asdict

import mujoco
import numpy as np

from models.response import Response
from models.sensors import sensor_columns
from models.span import SpanHistories, interpolated, span_stations_m

from ..common import BODY_HEIGHT_M, WHEEL_HEIGHT_M, attached_tires, engine_response, equivalent_beam
from .bump import TIRES, VEHICLE_POINTS, BumpModel
from .settings import ENGINE, MujocoSettings
from .stepping import sampled_steps
from .static import static_model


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
