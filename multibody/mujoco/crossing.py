"""MuJoCo model of a crossing: the chain of links, the obstacle as geometry, the vehicle driven over it.

    response = simulate_crossing(params, Crossing(...), MujocoSettings())

The document is crossing_mjcf.py's. Procedure: the static state at the start (Newton on
qacc = 0 over every degree of freedom but the carriage's, with the feet in contact), the
step chosen as for the drop (model.at_stable_step: the largest output_step / (n 2^k) <=
max_step_s, and at most crossing_largest_step_s, whose one-step transition is stable
there), then the carriage gets the speed and the system is stepped in blocks, one block
per output sample.
"""

import dataclasses

import mujoco
import numpy as np

from models.response import Response
from models.scenario import Crossing, MovingForce

from ..common import engine_response, equivalent_beam, stations_with_nodes_at
from .crossing_mjcf import FOOT_MASS_KG, crossing_mjcf
from .mjcf import ChainLayout, body_name
from .model import (
    ENGINE, MujocoSettings, at_stable_step, sampled_steps, solve_static,
)

TIRES = ("front", "rear")
START_PENETRATION_M = 1e-5
CONTACT_STATIC_TOLERANCE_M = 1e-9  # a foot on two link boxes leaves finite-difference noise near 1e-11 m
CONTACT_STABILITY_TOLERANCE = 1e-4 # a foot over a hinge (two link boxes) shows a radius of 1 + 2e-5
CROSSING_MAX_STEP_S = 1e-3 / 8  # the crossing's step, at most: the step converged against 0.1 ms (the foot
                                # contact's time constant is 8 steps): a sprung mass at 10 km/h +0.39 % at 1/6 ms,
                                # -0.01 % at 1/8 ms; the block at 10 km/h (h = 0.25 m) +0.9 % in moment at 0.25 ms
FOOT_TRAVEL_PER_STEP_M = 7e-4   # and at most this far a step (about a third of the 2 mm foot): 20 km/h over the block
                                # +0.3 % at 0.69 mm (0.125 ms), +6 % at 1.1 mm, +25 % at 1.4 mm


class CrossingModel:
    """A compiled crossing model with its named parts."""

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
        self.feet = {t: m.geom(f"{t}_foot").id for t in self.tires}
        self.foot_tires = {geom: tire for tire, geom in self.feet.items()}
        self.tire_joints = {} if isinstance(crossing.load, MovingForce) else {t: m.joint(f"{t}_tire") for t in self.tires}

    def initial_pose(self) -> None:
        """The Newton start: tires compressed by their static loads, every foot START_PENETRATION_M into the
        road (a contact exists only once the surfaces overlap)."""
        d, m = self.data, self.model
        d.qpos[:] = 0.0
        load = self.crossing.load
        if isinstance(load, MovingForce):
            lift = float(self.crossing.profile_at(self.crossing.rear_axle_start_m))
            d.qpos[m.joint("force_z").qposadr[0]] = lift - START_PENETRATION_M
        elif load is not None:
            compression = load.mass_kg * self.params.test.gravity_m_s2 / load.stiffness_N_m
            lift = float(self.crossing.profile_at(self.crossing.rear_axle_start_m))
            d.qpos[self.tire_joints["rear"].qposadr[0]] = compression
            d.qpos[m.joint("rear_wheel_z").qposadr[0]] = lift - compression - START_PENETRATION_M
        else:
            front, rear = self.params.static_tire_compressions_m()
            lift = {tire: float(self.crossing.profile_at(self.crossing.rear_axle_start_m + offset))
                    for tire, offset in self.crossing.axle_offsets_m(self.params).items()}
            for tire, compression in (("front", front), ("rear", rear)):
                d.qpos[self.tire_joints[tire].qposadr[0]] = compression
                d.qpos[m.joint(f"{tire}_wheel_z").qposadr[0]] = lift[tire] - compression - START_PENETRATION_M
            d.qpos[m.joint("body_z").qposadr[0]] = 0.5 * (lift["front"] + lift["rear"] - front - rear)
        d.qvel[:] = 0.0

    def apply_load(self) -> None:
        """A verification force: F on the point less its own weight (so that the deck carries F)."""
        load = self.crossing.load
        if isinstance(load, MovingForce):
            body = self.model.body("force_point").id
            self.data.xfrc_applied[body, 2] = -(load.force_N - FOOT_MASS_KG * self.params.test.gravity_m_s2)

    def tire_forces_N(self) -> dict[str, float]:
        """Vertical force of each foot on the road: its contacts' normal forces (frictionless, condim 1: one
        constraint row each, efc_force) times the normal's vertical component."""
        d, owner = self.data, self.foot_tires
        forces = {t: 0.0 for t in TIRES}
        for i in range(d.ncon):
            contact = d.contact[i]
            first, second = contact.geom
            tire = owner.get(first) or owner.get(second)
            if tire:
                forces[tire] += float(d.efc_force[contact.efc_address]) * abs(float(contact.frame[2]))
        return forces

    def tire_compressions_m(self, forces) -> dict[str, float]:
        """The tire joint's compression while the foot is on the road; a lifted foot: minus its height above
        the road under it (the nearest surface geom below)."""
        d = self.data
        result = {t: -1.0 for t in TIRES}
        for tire, joint in self.tire_joints.items():
            result[tire] = float(d.qpos[joint.qposadr[0]]) if forces[tire] > 0 else -self._gap(tire)
        return result

    def _gap(self, tire: str) -> float:
        foot = self.feet[tire]
        distances = [mujoco.mj_geomDistance(self.model, self.data, foot, g, 10.0, None)
                     for g in range(self.model.ngeom) if self.model.geom_contype[g] & 1]
        return float(min(distances))


def crossing_largest_step_s(crossing: Crossing) -> float:
    """The largest step the foot contact is validated at [s]: min(CROSSING_MAX_STEP_S, FOOT_TRAVEL_PER_STEP_M / v).

    Measured on the Section 4.1 block crossings (h = 0.25 m, vertical edge) and a sprung mass: the step
    that resolves the foot's contact in time (its solref time constant is 8 steps) and
    its passage over the edge and the link boxes' joints in space. Below about 0.06 ms a
    foot on a tire spring is unstable (transition radius 1.009): at 30 km/h (0.083 ms)
    it is not.
    """
    return min(CROSSING_MAX_STEP_S, FOOT_TRAVEL_PER_STEP_M / crossing.speed_m_s)


def static_crossing(params, crossing: Crossing, settings: MujocoSettings) -> tuple[CrossingModel, float]:
    """The model in its static start at a stable step; and the transition's spectral radius."""
    def static(step):
        model = CrossingModel(params, crossing, settings, step)
        model.initial_pose()
        model.apply_load()
        dofs = [j for j in range(model.model.nv) if j != model.carriage.dofadr[0]]
        solve_static(model.model, model.data, dofs, CONTACT_STATIC_TOLERANCE_M)
        return model

    what = f"the crossing with {settings.link_count} links"
    return at_stable_step(static, settings, CONTACT_STABILITY_TOLERANCE, what)


def simulate_crossing(params, crossing: Crossing, settings: MujocoSettings = MujocoSettings()) -> Response:
    """The crossing; the shared Response (for a one-point verification load, the front tire stays empty)."""
    crossing.check_start(params)
    largest = crossing_largest_step_s(crossing)
    if settings.step_s is not None and settings.step_s > largest * (1 + 1e-9):
        raise ValueError(f"step_s = {settings.step_s} s: expected at most {largest:.4g} s for a crossing at "
                         f"{crossing.speed_m_s} m/s (multibody/mujoco/crossing.py, crossing_largest_step_s)")
    settings = dataclasses.replace(settings, duration_s=crossing.duration_s,
                                   max_step_s=min(settings.max_step_s, largest))
    model, radius = static_crossing(params, crossing, settings)
    m, d = model.model, model.data
    d.qvel[model.carriage.dofadr[0]] = crossing.speed_m_s
    d.ctrl[m.actuator("drive").id] = crossing.speed_m_s
    d.time = 0.0
    record = _step_and_record(model)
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
        forces = model.tire_forces_N()
        for tire, compression in model.tire_compressions_m(forces).items():
            record[f"{tire}_force"][k] = forces[tire]
            record[f"{tire}_compression"][k] = compression
    return record
