"""MuJoCo model of a crossing: the chain of links, the obstacle as geometry, the vehicle driven over it.

    response = simulate_crossing(params, Crossing(...), MujocoSettings())

The document is crossing_mjcf.py's, the tires the law of crossing_tires.py (MuJoCo's control
callback while the model runs). Procedure: the static state at the start (Newton on qacc = 0
over every degree of freedom but the carriage's), the step chosen as for the drop
(model.at_stable_step: the largest output_step / (n 2^k) <= max_step_s, and at most
crossing_largest_step_s, whose one-step transition is stable there), then the carriage gets
the speed and the system is stepped in blocks, one block per output sample.
"""

import dataclasses

import mujoco
import numpy as np

from models.response import Response
from models.scenario import Crossing, MovingForce, SprungMass

from ..common import engine_response, equivalent_beam, stations_with_nodes_at
from .crossing_mjcf import crossing_mjcf
from .crossing_tires import TireLaw
from .mjcf import ChainLayout, body_name
from .settings import ENGINE, MujocoSettings
from .static import solve_static
from .stepping import STABILITY_TOLERANCE, at_stable_step, sampled_steps

TIRES = ("front", "rear")
STATIC_TOLERANCE_M = 1e-9
CROSSING_MAX_STEP_S = 2.5e-4   # the crossing's step, at most (the drop's): with the tire law, 1/16 ms moves the
                                # report's block crossings (0.2-0.25 m, 10-30 km/h) by at most 0.02 % in peak
                                # deflection and moment
TRAVEL_PER_STEP_M = 7e-4        # and over an obstacle the wheel travels at most this far a step: the profile
                                # resolved in space (a smooth deck has none: the load moves v dt, 4 mm at 16 m/s
                                # and 0.25 ms, along links of 0.3-1 m; Fryba's moving force at 16 and 54 m/s: DAF
                                # and residual as at the travel limit, the peak moment within 5e-4)


class CrossingModel:
    """A compiled crossing model with its named parts and its tire law."""

    def __init__(self, params, crossing: Crossing, settings: MujocoSettings, step_s: float):
        self.params, self.crossing, self.settings, self.step_s = params, crossing, settings, step_s
        span = params.bridge.span_m
        self.layout = ChainLayout(stations_with_nodes_at(span, settings.link_count, [span / 2.0]))
        self.xml = crossing_mjcf(params, self.layout, crossing, step_s, settings)
        self.model = mujoco.MjModel.from_xml_string(self.xml)
        self.data = mujoco.MjData(self.model)
        m = self.model
        station = self.layout.station(span / 2.0)
        self.midspan_body = m.body(body_name(station - 1)).id
        self.midspan_hinge = m.joint(f"hinge{station}").qposadr[0]
        hinge_k = self.layout.hinge_stiffness_Nm_rad(equivalent_beam(params)[1])[station - 1]
        self.moment_per_radian = params.bridge.distribution_coefficient * hinge_k
        self.carriage = m.joint("carriage_x")
        self.tires = [t for t in TIRES if t in crossing.axle_offsets_m(params)]
        self.law = TireLaw(self)

    def tire_stiffness_damping(self, tire: str) -> tuple[float, float]:
        load, v = self.crossing.load, self.params.vehicle
        if isinstance(load, SprungMass):
            return load.stiffness_N_m, load.damping_N_s_m
        if tire == "front":
            return v.front_tire_stiffness_N_m, v.front_tire_damping_N_s_m
        return v.rear_tire_stiffness_N_m, v.rear_tire_damping_N_s_m

    def initial_pose(self) -> None:
        """The Newton start: each wheel its static tire compression below the road at its start."""
        d, m, load = self.data, self.model, self.crossing.load
        d.qpos[:] = 0.0
        d.qvel[:] = 0.0
        if isinstance(load, MovingForce):
            return
        offsets = self.crossing.axle_offsets_m(self.params)
        lift = {t: float(self.crossing.profile_at(self.crossing.rear_axle_start_m + offsets[t])) for t in self.tires}
        if isinstance(load, SprungMass):
            compressions = {"rear": load.mass_kg * self.params.test.gravity_m_s2 / load.stiffness_N_m}
        else:
            compressions = dict(zip(TIRES, self.params.static_tire_compressions_m()))
            d.qpos[m.joint("body_z").qposadr[0]] = 0.5 * sum(lift[t] - compressions[t] for t in TIRES)
        for tire in self.tires:
            d.qpos[m.joint(f"{tire}_wheel_z").qposadr[0]] = lift[tire] - compressions[tire]

    def tire_forces_N(self) -> dict[str, float]:
        """Each tire's force on the road at the last forward evaluation (the law's, compression positive)."""
        return {t: self.law.forces_N.get(t, 0.0) for t in TIRES}

    def tire_compressions_m(self) -> dict[str, float]:
        """Each tire's compression (negative: the lifted wheel's gap above the road) at the last evaluation."""
        return {t: self.law.compressions_m.get(t, -1.0) for t in TIRES}


def crossing_largest_step_s(crossing: Crossing) -> float:
    """The largest step the crossing is validated at [s]: min(CROSSING_MAX_STEP_S, TRAVEL_PER_STEP_M / v) over an
    obstacle, so that the wheel's passage over the profile's features is resolved in time and space;
    CROSSING_MAX_STEP_S on a smooth deck (no profile to resolve)."""
    if crossing.obstacle is None:
        return CROSSING_MAX_STEP_S
    return min(CROSSING_MAX_STEP_S, TRAVEL_PER_STEP_M / crossing.speed_m_s)


def static_crossing(params, crossing: Crossing, settings: MujocoSettings) -> tuple[CrossingModel, float]:
    """The model in its static start at a stable step; and the transition's spectral radius. Each trial's
    tire law is left installed as MuJoCo's control callback (the stability check's finite differences must
    see it): the caller restores the previous callback."""
    def static(step):
        model = CrossingModel(params, crossing, settings, step)
        model.initial_pose()
        mujoco.set_mjcb_control(model.law)
        dofs = [j for j in range(model.model.nv) if j != model.carriage.dofadr[0]]
        solve_static(model.model, model.data, dofs, STATIC_TOLERANCE_M)
        return model

    return at_stable_step(static, settings, STABILITY_TOLERANCE, f"the crossing with {settings.link_count} links")


def simulate_crossing(params, crossing: Crossing, settings: MujocoSettings = MujocoSettings()) -> Response:
    """The crossing; the shared Response (for a one-point verification load, the front tire stays empty)."""
    crossing.check_start(params)
    largest = crossing_largest_step_s(crossing)
    if settings.step_s is not None and settings.step_s > largest * (1 + 1e-9):
        raise ValueError(f"step_s = {settings.step_s} s: expected at most {largest:.4g} s for a crossing at "
                         f"{crossing.speed_m_s} m/s (multibody/mujoco/crossing.py, crossing_largest_step_s)")
    settings = dataclasses.replace(settings, duration_s=crossing.duration_s,
                                   max_step_s=min(settings.max_step_s, largest))
    previous = mujoco.get_mjcb_control()
    try:
        model, radius = static_crossing(params, crossing, settings)
        m, d = model.model, model.data
        d.qvel[model.carriage.dofadr[0]] = crossing.speed_m_s
        d.ctrl[m.actuator("drive").id] = crossing.speed_m_s
        d.time = 0.0
        record = _step_and_record(model)
    finally:
        mujoco.set_mjcb_control(previous)
    speed = np.gradient(record["carriage"], record["time"])
    return engine_response(ENGINE, params, crossing.obstacle.height_m if crossing.obstacle else 0.0, {
        "time_s": record["time"],
        "midspan_deflection_m": record["deflection"],
        "midspan_moment_Nm": model.moment_per_radian * record["hinge"],
        **{f"{t}_tire_force_N": record[f"{t}_force"] for t in TIRES},
        **{f"{t}_tire_compression_m": record[f"{t}_compression"] for t in TIRES},
    }, settings={"engine": ENGINE, "mujoco_version": mujoco.__version__, **dataclasses.asdict(settings),
                 "step_used_s": model.step_s, "transition_spectral_radius": radius, "scenario": "crossing",
                 "speed_deviation_max_m_s": float(np.max(np.abs(speed[1:-1] - crossing.speed_m_s)))})


def _step_and_record(model: CrossingModel) -> dict[str, np.ndarray]:
    m, d, s = model.model, model.data, model.settings
    count = s.output_count + 1
    per_output = int(round(s.output_step_s / model.step_s))
    names = ("time", "deflection", "hinge", "carriage", *(f"{t}_{k}" for t in TIRES for k in ("force", "compression")))
    record = {name: np.empty(count) for name in names}
    carriage = model.carriage.qposadr[0]
    for k in sampled_steps(m, d, count, per_output):
        record["time"][k] = k * s.output_step_s
        record["deflection"][k] = -d.xpos[model.midspan_body][2]
        record["hinge"][k] = d.qpos[model.midspan_hinge]
        record["carriage"][k] = d.qpos[carriage]
        forces, compressions = model.tire_forces_N(), model.tire_compressions_m()
        for tire in TIRES:
            record[f"{tire}_force"][k] = forces[tire]
            record[f"{tire}_compression"][k] = compressions[tire]
    return record
