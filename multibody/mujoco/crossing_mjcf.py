"""The MJCF document of a crossing: the chain of links (mjcf.beam_mjcf) with a deck surface, the
obstacle as geometry, approach slabs, and the vehicle on a carriage driven at constant speed.

- Deck: one box per link whose top is the link's centre line (z = 0 undeformed); the
  approach slabs are world boxes before x = 0 and after x = l, level with the supports.
- Obstacle: boxes whose top faces are its profile (up-ramp, top, down-ramp; a vertical
  drop edge is the top box's end), cut at the supports and at every link joint, each
  piece fixed to the link under it (or to the world off the span): every part of the
  road moves with, and loads, the link beneath it, whatever the faces' lengths, and
  neighbouring pieces meet at the same profile point (a face fixed whole to one link
  would carry a wheel on a rigid lever to that link and leave a step at its end).
- Vehicle: a carriage on a slide in x, driven by a velocity actuator (kv = KV_PER_MASS
  times the vehicle mass: the speed holds within F_x / kv against the ramps' horizontal
  contact forces); on it the wheels (slides in z), the body (slide in z, pitch hinge),
  suspensions as spatial tendons. Each tire is a slide joint in z between its wheel and a
  foot of FOOT_MASS_KG (taken from the wheel's mass) with stiffness k_a, damping c_a and
  the range [0, ...]: it can only be compressed. The foot is a sphere of FOOT_RADIUS_M in
  near-hard frictionless contact with the deck and the obstacle, which can only push: so
  the tire force on the deck is max(0, k_a d + c_a d') as the foot's mass goes to 0 (its
  own frequency on the tire, sqrt(k_a / m_foot), lies far above the wheel hop).
- Contacts only between feet (conaffinity 1) and deck, slabs, obstacle (contype 1),
  near-hard (FOOT_TIMECONST_STEPS, FOOT_IMPEDANCE).
"""

import math

import numpy as np

from models.scenario import Crossing, MovingForce, SprungMass

from .mjcf import (
    BODY_HEIGHT_M, CONNECT_TIMECONST_STEPS, NEAR_HARD_IMPEDANCE, WHEEL_HEIGHT_M, ChainLayout, _n, beam_mjcf,
    curvature_armature_mjcf,
    body_name, damper_anchors_mjcf, damper_tendons_mjcf,
)

FOOT_MASS_KG = 5.0
FOOT_RADIUS_M = 0.002
KV_PER_MASS = 1000.0          # 1/s: the drive's time constant is 1 ms
FOOT_TIMECONST_STEPS = 8.0    # the foot contact: solref time constant in steps and impedance; the one-step
FOOT_IMPEDANCE = 0.99         # transition is stable there (radius 1: 0.9999 gives ~100, 4 steps 1.03: chatter)
DECK_HALF_WIDTH_M = 0.5
DECK_HALF_DEPTH_M = 0.05
SLAB_LENGTH_M = 200.0
OBSTACLE_HALF_THICKNESS_M = 0.02
MIN_PIECE_M = 1e-6            # a profile piece shorter than this (a cut at a face's end) is left out
SURFACE = 'contype="1" conaffinity="0" condim="1"'
FOOT = 'contype="0" conaffinity="1" condim="1"'


def _box(name: str, x0: float, z0: float, x1: float, z1: float, frame_x: float = 0.0) -> str:
    """A box whose top face runs from (x0, z0) to (x1, z1), in a body frame at x = frame_x."""
    length = math.hypot(x1 - x0, z1 - z0)
    angle = math.atan2(z1 - z0, x1 - x0)          # rising in +x: a negative rotation about +y
    t = OBSTACLE_HALF_THICKNESS_M
    cx, cz = (x0 + x1) / 2 + t * math.sin(angle), (z0 + z1) / 2 - t * math.cos(angle)
    return (f'<geom name="{name}" type="box" size="{_n(length / 2)} {DECK_HALF_WIDTH_M} {_n(t)}" '
            f'pos="{_n(cx - frame_x)} 0 {_n(cz)}" euler="0 {_n(-angle)} 0" {SURFACE} mass="0"/>')


def obstacle_pieces(crossing: Crossing) -> list[tuple[str, float, float, float, float]]:
    """(name, x0, z0, x1, z1) of each face of the obstacle's profile."""
    o = crossing.obstacle
    if o is None:
        return []
    top_start = o.start_x_m + o.up_ramp_m
    pieces = [("obstacle_up", o.start_x_m, 0.0, top_start, o.height_m)]
    if o.top_m > 0:
        pieces.append(("obstacle_top", top_start, o.height_m, o.edge_x_m, o.height_m))
    if o.down_ramp_m > 0:
        pieces.append(("obstacle_down", o.edge_x_m, o.height_m, o.end_x_m, 0.0))
    return pieces


def profile_pieces(layout: ChainLayout, crossing: Crossing, span_m: float) -> list[tuple[int | None, tuple]]:
    """(link, (name, x0, z0, x1, z1)): every face of the obstacle cut at the supports and at every link joint,
    each piece with the link under it (None: off the span, on the world). Neighbouring pieces meet at the same
    point of the profile, so the road has no step or gap at a joint that the true profile does not have."""
    cuts = np.concatenate([[-np.inf], layout.stations_m, [np.inf]])
    pieces = []
    for name, x0, z0, x1, z1 in obstacle_pieces(crossing):
        inside = cuts[(cuts > x0) & (cuts < x1)]
        edges = np.concatenate([[x0], inside, [x1]])
        for k, (a, b) in enumerate(zip(edges[:-1], edges[1:])):
            if b - a < MIN_PIECE_M:
                continue
            za, zb = (z0 + (z1 - z0) * (x - x0) / (x1 - x0) for x in (a, b))
            middle = 0.5 * (a + b)
            link = layout.link_containing(middle) if 0.0 < middle < span_m else None
            pieces.append((link, (f"{name}{k}", float(a), float(za), float(b), float(zb))))
    return pieces


def deck_geoms(layout: ChainLayout, crossing: Crossing, span_m: float) -> tuple[dict[int, str], str]:
    """({link: its deck box and obstacle pieces}, world geoms: the approach slabs and any piece off the span)."""
    per_link = {}
    for j, length in enumerate(layout.lengths_m):
        per_link[j] = (f'<geom name="deck{j}" type="box" size="{_n(length / 2)} {DECK_HALF_WIDTH_M} '
                       f'{DECK_HALF_DEPTH_M}" pos="{_n(-length / 2)} 0 {-DECK_HALF_DEPTH_M}" {SURFACE} mass="0"/>')
    world = (f'<geom name="approach" type="box" size="{SLAB_LENGTH_M / 2} {DECK_HALF_WIDTH_M} {DECK_HALF_DEPTH_M}" '
             f'pos="{-SLAB_LENGTH_M / 2} 0 {-DECK_HALF_DEPTH_M}" {SURFACE}/>'
             f'<geom name="departure" type="box" size="{SLAB_LENGTH_M / 2} {DECK_HALF_WIDTH_M} {DECK_HALF_DEPTH_M}" '
             f'pos="{_n(span_m + SLAB_LENGTH_M / 2)} 0 {-DECK_HALF_DEPTH_M}" {SURFACE}/>')
    for link, piece in profile_pieces(layout, crossing, span_m):
        if link is None:
            world += _box(*piece)
        else:
            per_link[link] += _box(*piece, frame_x=layout.stations_m[link + 1])
    return per_link, world


def _foot(name: str, stiffness: float, damping: float) -> str:
    """A tire: the slide `name`_tire (compression up) to a foot sphere on the road."""
    return (f'<body name="{name}_foot" pos="0 0 {_n(-WHEEL_HEIGHT_M + FOOT_RADIUS_M)}">'
            f'<joint name="{name}_tire" type="slide" axis="0 0 1" stiffness="{_n(stiffness)}" damping="{_n(damping)}" '
            f'limited="true" range="0 {_n(WHEEL_HEIGHT_M)}"/>'
            f'<inertial pos="0 0 0" mass="{FOOT_MASS_KG}" diaginertia="1e-3 1e-3 1e-3"/>'
            f'<geom name="{name}_foot" type="sphere" size="{FOOT_RADIUS_M}" {FOOT} mass="0"/></body>')


def load_mjcf(params, crossing: Crossing) -> tuple[str, float]:
    """The carriage's children (relative to the rear axle) and the total moving mass [kg]."""
    load = crossing.load
    if isinstance(load, MovingForce):  # the carriage carries the force's mass F / g in x only (for the drive)
        return (f'<body name="force_point" pos="0 0 {FOOT_RADIUS_M}"><joint name="force_z" type="slide" axis="0 0 1"/>'
                f'<inertial pos="0 0 0" mass="{FOOT_MASS_KG}" diaginertia="1e-3 1e-3 1e-3"/>'
                f'<geom name="rear_foot" type="sphere" size="{FOOT_RADIUS_M}" {FOOT} mass="0"/></body>'), \
            load.force_N / params.test.gravity_m_s2
    if isinstance(load, SprungMass):
        mass = max(load.mass_kg - FOOT_MASS_KG, 1e-6)
        return (f'<body name="rear_wheel" pos="0 0 {WHEEL_HEIGHT_M}"><joint name="rear_wheel_z" type="slide" axis="0 0 1"/>'
                f'<inertial pos="0 0 0" mass="{_n(mass)}" diaginertia="1 1 1"/>'
                + _foot("rear", load.stiffness_N_m, load.damping_N_s_m) + "</body>"), load.mass_kg
    v = params.vehicle
    wheels = ""
    for name, x, mass, k, c in (("front", v.axle_spacing_m, v.front_wheel_mass_kg, v.front_tire_stiffness_N_m,
                                 v.front_tire_damping_N_s_m),
                                ("rear", 0.0, v.rear_wheel_mass_kg, v.rear_tire_stiffness_N_m, v.rear_tire_damping_N_s_m)):
        wheels += (f'<body name="{name}_wheel" pos="{_n(x)} 0 {WHEEL_HEIGHT_M}">'
                   f'<joint name="{name}_wheel_z" type="slide" axis="0 0 1"/>'
                   f'<inertial pos="0 0 0" mass="{_n(mass - FOOT_MASS_KG)}" diaginertia="1 1 1"/>'
                   f'<site name="{name}_wheel"/>' + _foot(name, k, c) + "</body>")
    inertia = _n(v.body_pitch_inertia_kg_m2)
    body = (f'<body name="vehicle_body" pos="{_n(v.rear_axle_to_body_centre_m)} 0 {BODY_HEIGHT_M}">'
            f'<joint name="body_z" type="slide" axis="0 0 1"/><joint name="body_pitch" type="hinge" axis="0 1 0"/>'
            f'<inertial pos="0 0 0" mass="{_n(v.body_mass_kg)}" diaginertia="{inertia} {inertia} {inertia}"/>'
            f'<site name="body_front" pos="{_n(v.front_axle_to_body_centre_m)} 0 0"/>'
            f'<site name="body_rear" pos="{_n(-v.rear_axle_to_body_centre_m)} 0 0"/></body>')
    return wheels + body, v.total_mass_kg


def _on_carriage(params, crossing: Crossing) -> float:
    """The mass the carriage's children already carry [kg]."""
    if isinstance(crossing.load, MovingForce):
        return FOOT_MASS_KG
    return crossing.load.mass_kg if crossing.load is not None else params.vehicle.total_mass_kg


def suspension_mjcf(params, crossing: Crossing) -> str:
    if crossing.load is not None:
        return ""
    v = params.vehicle
    length = BODY_HEIGHT_M - WHEEL_HEIGHT_M
    return "".join(
        f'<spatial name="{name}_suspension" stiffness="{_n(k)}" damping="{_n(c)}" springlength="{_n(length)}">'
        f'<site site="{name}_wheel"/><site site="body_{name}"/></spatial>'
        for name, k, c in (("front", v.front_suspension_stiffness_N_m, v.front_suspension_damping_N_s_m),
                           ("rear", v.rear_suspension_stiffness_N_m, v.rear_suspension_damping_N_s_m)))


def crossing_mjcf(params, layout: ChainLayout, crossing: Crossing, step_s: float, settings) -> str:
    """The whole MJCF document of the crossing (settings: the MujocoSettings' chain and solver)."""
    zeta = params.bridge.damping_ratio
    beam_damping = settings.beam_damping
    beam = beam_mjcf(params, layout, zeta, beam_damping)
    per_link, world = deck_geoms(layout, crossing, params.bridge.span_m)
    for link, extra in per_link.items():
        marker = f'<site name="{body_name(link)}_end" pos="0 0 0"/>'
        beam = beam.replace(marker, marker + extra, 1)
    mass_dampers = beam_damping == "mass_proportional" and zeta > 0
    children, moving_mass = load_mjcf(params, crossing)
    pin = f'solref="{_n(CONNECT_TIMECONST_STEPS * step_s)} 1" solimp="{NEAR_HARD_IMPEDANCE} {NEAR_HARD_IMPEDANCE} 0.001"'
    contact = f'solref="{_n(FOOT_TIMECONST_STEPS * step_s)} 1" solimp="{FOOT_IMPEDANCE} {FOOT_IMPEDANCE} 0.001"'
    return f"""<mujoco model="vehicle crossing an obstacle">
  <compiler angle="radian"/>
  <option timestep="{_n(step_s)}" integrator="Euler" solver="{settings.solver}" gravity="0 0 {_n(-params.test.gravity_m_s2)}" cone="pyramidal"/>
  <default><geom contype="0" conaffinity="0" {contact}/></default>
  <worldbody>
    {beam}
    {world}
    {damper_anchors_mjcf(layout) if mass_dampers else ""}
    <body name="carriage" pos="{_n(crossing.rear_axle_start_m)} 0 0">
      <joint name="carriage_x" type="slide" axis="1 0 0"/>
      <inertial pos="0 0 0" mass="{_n(max(1.0, moving_mass - _on_carriage(params, crossing)))}" diaginertia="1 1 1"/>
      {children}
    </body>
  </worldbody>
  <equality>
    <connect name="pin" body1="{body_name(0)}" anchor="{_n(-layout.lengths_m[0])} 0 0" {pin}/>
  </equality>
  <tendon>
    {suspension_mjcf(params, crossing)}
    {damper_tendons_mjcf(params, layout, zeta) if mass_dampers else ""}
    {curvature_armature_mjcf(params, layout, settings.curvature_armature_ratio)}
  </tendon>
  <actuator>
    <velocity name="drive" joint="carriage_x" kv="{_n(KV_PER_MASS * max(moving_mass, _on_carriage(params, crossing) + 1.0))}"/>
  </actuator>
</mujoco>
"""
