"""A viewer-ready MJCF of the drop: press play in MuJoCo's viewer, set the control `obstacle` to 0, watch.

    python -m multibody.mujoco --export bump.xml --height 0.2
    python -m mujoco.viewer --mjcf bump.xml     # then: Control panel, obstacle -> 0

The simulated document (model.bump_mjcf, tires calibrated) with, through mujoco.MjSpec:
- visual geoms (group 1, no contact, no mass): the deck on every link, the supports, the
  obstacle under the rear wheel, the truck's body; coloured wheels; a light, a side camera;
- the obstacle as an actuator `obstacle` on the tendon that holds the rear tire on it: its
  force is ctrl (k_a2 (L0 - L) - c_a2 dL/dt), the tire's own law, so ctrl = 1 is the obstacle
  and ctrl = 0 removes it; the front tire is its contact from the start (compression-only);
- the keyframe `static_on_obstacle`: the static state on the obstacle (the simulation's own
  Newton solution) with ctrl = 1. Reset to it, set ctrl to 0: the drop of simulate_drop.
- a site `midspan` at the girder's mid-span (its z is minus the mid-span deflection).
"""

import mujoco
import numpy as np

from ..common import BODY_HEIGHT_M, WHEEL_HEIGHT_M
from .mjcf import body_name
from .bump import bump_mjcf
from .settings import MujocoSettings
from .static import static_model

KEYFRAME = "static_on_obstacle"
DECK_RGBA = [0.62, 0.62, 0.6, 1.0]
SUPPORT_RGBA = [0.35, 0.35, 0.38, 1.0]
OBSTACLE_RGBA = [0.55, 0.35, 0.15, 1.0]
BODY_RGBA = [0.15, 0.35, 0.7, 1.0]
TIRE_RGBA = [0.3, 0.3, 0.32, 1.0]
HIDDEN_GROUP = 3  # the viewer shows groups 0-2: the dampers' tendons to their world anchors go here
DECK_HALF_WIDTH_M, DECK_HALF_DEPTH_M = 1.5, 0.25


def _visual(parent, **values) -> None:
    geom = parent.add_geom()
    geom.contype, geom.conaffinity, geom.group, geom.mass = 0, 0, 1, 0.0
    for name, value in values.items():
        setattr(geom, name, value)


def viewer_mjcf(params, height_m: float, settings: MujocoSettings = MujocoSettings()) -> str:
    """The MJCF text of the drop at h, ready for the viewer (module docstring)."""
    bump, _ = static_model(params, height_m, settings)
    solrefs = {tire: tuple(bump.model.pair_solref[bump.pair[tire]]) for tire in bump.contact_tires}
    solrefs.setdefault("front", (-1.0, -0.0))
    xml = bump_mjcf(params, bump.layout, bump.height_m, bump.step_s, settings, contact_solrefs=solrefs)
    spec = mujoco.MjSpec.from_string(xml)
    _add_scene(spec, params, bump)
    _obstacle_as_actuator(spec, params, bump)
    if "front" in bump.contact_tires:  # the front tire is its contact pair from the start
        front = spec.tendon("front_tire_static")
        front.stiffness, front.damping = np.zeros(3), np.zeros(3)
    key = spec.add_key()
    key.name, key.qpos, key.ctrl = KEYFRAME, bump.data.qpos.tolist(), [1.0]
    return _with_sources(spec.to_xml(), xml)


def _add_scene(spec, params, bump) -> None:
    span, h = params.bridge.span_m, bump.height_m
    lengths = bump.layout.lengths_m
    for j, length in enumerate(lengths):
        _visual(spec.body(body_name(j)), type=mujoco.mjtGeom.mjGEOM_BOX, size=[length / 2, DECK_HALF_WIDTH_M,
                DECK_HALF_DEPTH_M], pos=[-length / 2, 0.0, -DECK_HALF_DEPTH_M], rgba=DECK_RGBA)
    midspan_link = bump.layout.station(span / 2.0) - 1
    site = spec.body(body_name(midspan_link)).add_site()
    site.name, site.size = "midspan", [0.05, 0.05, 0.05]
    world = spec.worldbody
    for x in (0.0, span):
        _visual(world, type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.3, DECK_HALF_WIDTH_M, 0.75],
                pos=[x, 0.0, -2 * DECK_HALF_DEPTH_M - 0.75], rgba=SUPPORT_RGBA)
    rear_link = bump.layout.station(params.rear_axle_x_m) - 1
    if h > 0:
        _visual(spec.body(body_name(rear_link)), type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.3, 0.6, h / 2],
                pos=[0.0, 0.0, h / 2], rgba=OBSTACLE_RGBA)
    v = params.vehicle
    _visual(spec.body("vehicle_body"), type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[0.5 * (v.axle_spacing_m + 2.0), 1.1, 0.45],
            pos=[0.5 * (v.front_axle_to_body_centre_m - v.rear_axle_to_body_centre_m), 0.0, 0.3], rgba=BODY_RGBA)
    for tire in ("front", "rear"):
        spec.geom(f"{tire}_tire").rgba = TIRE_RGBA
    for tendon in spec.tendons:
        if tendon.name.startswith("damper"):
            tendon.group = HIDDEN_GROUP
    spec.visual.headlight.ambient = [0.45, 0.45, 0.45]
    spec.visual.rgba.haze = [0.85, 0.9, 0.95, 1.0]
    texture = spec.add_texture()
    texture.name, texture.type, texture.builtin = "sky", mujoco.mjtTexture.mjTEXTURE_SKYBOX, mujoco.mjtBuiltin.mjBUILTIN_GRADIENT
    texture.rgb1, texture.rgb2, texture.width, texture.height = [0.75, 0.85, 0.95], [0.95, 0.97, 1.0], 64, 64
    light = world.add_light()
    light.pos, light.dir = [span / 2, -25.0, 30.0], [0.0, 0.6, -1.0]
    camera = world.add_camera()
    camera.name, camera.pos = "side", [span / 2, -1.6 * span, BODY_HEIGHT_M]
    camera.quat = [np.sqrt(0.5), np.sqrt(0.5), 0.0, 0.0]  # looking along +y, up +z
    spec.stat.center, spec.stat.extent = [span / 2, 0.0, WHEEL_HEIGHT_M], span


def _obstacle_as_actuator(spec, params, bump) -> None:
    """The `obstacle` tendon's spring-damper as an actuator whose control switches it: ctrl (k L0 - k L - c L')."""
    tendon = spec.tendon("obstacle")
    stiffness, damping, rest = tendon.stiffness[0], tendon.damping[0], tendon.springlength[0]
    tendon.stiffness, tendon.damping = np.zeros(3), np.zeros(3)
    actuator = spec.add_actuator()
    actuator.name, actuator.target = "obstacle", "obstacle"
    actuator.trntype = mujoco.mjtTrn.mjTRN_TENDON
    actuator.gaintype, actuator.biastype = mujoco.mjtGain.mjGAIN_AFFINE, mujoco.mjtBias.mjBIAS_NONE
    gain = np.zeros(10)
    gain[:3] = [stiffness * rest, -stiffness, -damping]
    actuator.gainprm = gain
    actuator.ctrllimited, actuator.ctrlrange = 1, [0.0, 1.0]


def _with_sources(text: str, original: str) -> str:
    """The original document's source comment (every parameter and where it comes from) kept at the top."""
    start, end = original.find("<!--"), original.find("-->")
    comment = original[start:end + 3]
    head = text.find("<mujoco")
    head = text.find(">", head) + 1
    return text[:head] + "\n" + comment + "\n<!-- Drop: reset to the keyframe " + KEYFRAME + \
        ", then set the control 'obstacle' to 0. -->" + text[head:]
