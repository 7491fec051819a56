"""The compiled MJCF model of one drop (one parameter set, height and step) with its named parts."""

import math
from contextlib import contextmanager

import mujoco
import numpy as np

from ..common import WHEEL_HEIGHT_M, equivalent_beam
from .mjcf import ChainLayout, body_name, chain_layout, model_mjcf
from .settings import MujocoSettings

TIRES = ("front", "rear")
CONTACT_IMPEDANCE = 1e-4      # solimp d: the solver's own share of the contact force is ~d
GAP_SEARCH_M = 100.0          # mj_geomDistance's search distance for the tire gap
VEHICLE_POINTS = ("front_wheel", "rear_wheel", "body_front", "body_rear")  # sites of the span outputs' vehicle


def bump_mjcf(params, layout: ChainLayout, height_m: float, step_s: float, settings: MujocoSettings,
              contact_solrefs=None) -> str:
    """The drop's MJCF document under these settings (contact_solrefs: calibrated ones, else placeholders)."""
    return model_mjcf(params, layout, height_m, step_s, settings.beam_damping, settings.front_tire,
                      contact_solrefs=contact_solrefs, contact_impedance=CONTACT_IMPEDANCE,
                      armature_ratio=settings.curvature_armature_ratio, solver=settings.solver)


class BumpModel:
    """A compiled MJCF model of one parameter set at one height and step, with its named parts."""

    def __init__(self, params, height_m: float, settings: MujocoSettings, step_s: float | None = None):
        settings.check_inputs(params)
        self.params = params
        self.height_m = params.check_bump_height(height_m)
        self.settings = settings
        self.step_s = step_s or settings.first_step_s
        self.layout: ChainLayout = chain_layout(params, settings.link_count, settings.acceleration_stations_m)
        self.xml = bump_mjcf(params, self.layout, self.height_m, self.step_s, settings)
        self.model = mujoco.MjModel.from_xml_string(self.xml)
        self.data = mujoco.MjData(self.model)
        midspan_station = self.layout.station(params.bridge.span_m / 2.0)
        self.midspan_body = self.model.body(body_name(midspan_station - 1)).id
        self.station_bodies = {x: self.model.body(body_name(self.layout.station(x) - 1)).id
                               for x in settings.acceleration_stations_m}
        self.midspan_hinge = self.model.joint(f"hinge{midspan_station}").qposadr[0]
        count = settings.link_count
        self.hinges = np.array([self.model.joint(f"hinge{j}").qposadr[0] for j in range(1, count)])
        self.node_bodies = np.array([self.model.body(body_name(j)).id for j in range(count)])  # frames at x_1 .. x_N
        self.vehicle_sites = np.array([self.model.site(name).id for name in VEHICLE_POINTS])
        _, bending = equivalent_beam(params)
        hinge_k = self.layout.hinge_stiffness_Nm_rad(bending)[midspan_station - 1]
        # girder moment = phi x hinge moment; a sagging chain turns the hinge positively about +y
        self.moment_per_radian = params.bridge.distribution_coefficient * hinge_k
        self.tendon = {name: self.model.tendon(name).id for name in ("front_tire_static", "obstacle")}
        self.wheel_z = {tire: self.model.joint(f"{tire}_wheel_z").qposadr[0] for tire in TIRES}
        self.contact_tires = TIRES if settings.front_tire == "compression_only" else ("rear",)
        self.pair = {tire: self.model.pair(f"{tire}_tire").id for tire in self.contact_tires}
        self.geoms = {tire: (self.model.geom(f"deck_{tire}").id, self.model.geom(f"{tire}_tire").id) for tire in TIRES}

    def set_contact(self, enabled: bool) -> None:
        flags = self.model.opt.disableflags
        bit = int(mujoco.mjtDisableBit.mjDSBL_CONTACT)
        self.model.opt.disableflags = flags & ~bit if enabled else flags | bit

    def release(self) -> None:
        """The obstacle is removed; the tires that can separate become contacts."""
        static = ["obstacle"] + (["front_tire_static"] if "front" in self.contact_tires else [])
        for name in static:
            self.model.tendon_stiffness[self.tendon[name]] = 0.0
            self.model.tendon_damping[self.tendon[name]] = 0.0
        self.set_contact(True)

    def initial_pose(self) -> None:
        """Rear wheel up by h, body pitched rigidly about the front wheel."""
        v = self.params.vehicle
        qpos = self.data.qpos
        qpos[:] = 0.0
        qpos[self.wheel_z["rear"]] = self.height_m
        qpos[self.model.joint("body_z").qposadr[0]] = self.height_m * v.front_axle_to_body_centre_m / v.axle_spacing_m
        qpos[self.model.joint("body_pitch").qposadr[0]] = math.asin(self.height_m / v.axle_spacing_m)
        self.data.qvel[:] = 0.0

    def tire_forces_N(self) -> dict[str, float]:
        """Force of each tire, compression positive: contact normal force, or the two-sided tendon's."""
        m, d = self.model, self.data
        forces = {tire: 0.0 for tire in TIRES}
        wrench = np.zeros(6)
        deck_to_tire = {self.geoms[tire][0]: tire for tire in self.contact_tires}
        for i in range(d.ncon):
            tire = next((deck_to_tire[g] for g in d.contact.geom[i] if g in deck_to_tire), None)  # either order
            if tire is not None:
                mujoco.mj_contactForce(m, d, i, wrench)
                forces[tire] += wrench[0]
        if "front" not in self.contact_tires:
            v = self.params.vehicle
            tendon = self.tendon["front_tire_static"]
            forces["front"] = (v.front_tire_stiffness_N_m * (WHEEL_HEIGHT_M - d.ten_length[tendon])
                               - v.front_tire_damping_N_s_m * d.ten_velocity[tendon])
        return forces

    def tire_compressions_m(self) -> dict[str, float]:
        """Compression of each tire [m]: the penetration of wheel sphere and deck geom (negative: a gap)."""
        if "front" not in self.contact_tires:
            compressions = {"front": WHEEL_HEIGHT_M - float(self.data.ten_length[self.tendon["front_tire_static"]])}
        else:
            compressions = {}
        for tire in self.contact_tires:
            deck, wheel = self.geoms[tire]
            compressions[tire] = -mujoco.mj_geomDistance(self.model, self.data, deck, wheel, GAP_SEARCH_M, None)
        return compressions


@contextmanager
def exact_constraint_solver(m):
    """MuJoCo's Newton solver inside the block (exact for these few constraint rows), the model's own after.

    The static state, the tire calibration and the stability check difference forces at
    steps of 1e-7 .. 1e-6: PGS's iteration tolerance would be noise there (the static
    Newton on a 30 m girder with a 39 t truck did not converge), while in the stepping
    it only moves the histories by 1e-6 of their peaks (tests).
    """
    saved = m.opt.solver
    m.opt.solver = mujoco.mjtSolver.mjSOL_NEWTON
    try:
        yield
    finally:
        m.opt.solver = saved
