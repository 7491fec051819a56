"""The MJCF document of a crossing: the chain of links (mjcf.beam_mjcf) and the vehicle on a carriage
driven at constant speed; the tires are not geometry but a law (crossing_tires.py).

- Vehicle: a carriage on a slide in x, driven by a velocity actuator (kv = KV_PER_MASS
  times the vehicle mass); on it the wheels (slides in z), the body (slide in z, pitch
  hinge), suspensions as spatial tendons. No contact: each tire's force, compression-only,
  from the deck point under the wheel plus the obstacle's profile there, is applied to the
  wheel and, opposite, to the link under it at that point, at every step (the control
  callback of crossing_tires.py). The road is therefore exactly deck + profile, whatever
  the block's length, and loads the link beneath each wheel.
- The approach slabs are rigid and level with the supports: off the span the road is the
  profile alone.
"""

from models.scenario import Crossing, MovingForce, SprungMass

from ..common import BODY_HEIGHT_M, WHEEL_HEIGHT_M

from .mjcf import (
    CONNECT_TIMECONST_STEPS, NEAR_HARD_IMPEDANCE, ChainLayout, _n, beam_mjcf,
    curvature_armature_mjcf,
    body_name, damper_anchors_mjcf, damper_tendons_mjcf,
)

KV_PER_MASS = 1000.0          # 1/s: the drive's time constant is 1 ms


def _wheel(name: str, x_m: float, mass_kg: float) -> str:
    """A wheel: a slide in z (`name`_wheel_z, up positive: 0 where the undeformed tire touches the level deck)."""
    return (f'<body name="{name}_wheel" pos="{_n(x_m)} 0 {WHEEL_HEIGHT_M}">'
            f'<joint name="{name}_wheel_z" type="slide" axis="0 0 1"/>'
            f'<inertial pos="0 0 0" mass="{_n(mass_kg)}" diaginertia="1 1 1"/><site name="{name}_wheel"/></body>')


def load_mjcf(params, crossing: Crossing) -> tuple[str, float]:
    """The carriage's children (relative to the rear axle) and the total moving mass [kg]."""
    load = crossing.load
    if isinstance(load, MovingForce):  # the force acts on the deck directly; the carriage carries F / g in x
        return "", load.force_N / params.test.gravity_m_s2
    if isinstance(load, SprungMass):
        return _wheel("rear", 0.0, load.mass_kg), load.mass_kg
    v = params.vehicle
    wheels = _wheel("front", v.axle_spacing_m, v.front_wheel_mass_kg) + _wheel("rear", 0.0, v.rear_wheel_mass_kg)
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
        return 0.0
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
    mass_dampers = beam_damping == "mass_proportional" and zeta > 0
    children, moving_mass = load_mjcf(params, crossing)
    pin = f'solref="{_n(CONNECT_TIMECONST_STEPS * step_s)} 1" solimp="{NEAR_HARD_IMPEDANCE} {NEAR_HARD_IMPEDANCE} 0.001"'
    carried = _on_carriage(params, crossing)
    return f"""<mujoco model="vehicle crossing an obstacle">
  <compiler angle="radian"/>
  <option timestep="{_n(step_s)}" integrator="Euler" solver="{settings.solver}" gravity="0 0 {_n(-params.test.gravity_m_s2)}" cone="pyramidal"/>
  <default><geom contype="0" conaffinity="0"/></default>
  <worldbody>
    {beam}
    {damper_anchors_mjcf(layout) if mass_dampers else ""}
    <body name="carriage" pos="{_n(crossing.rear_axle_start_m)} 0 0">
      <joint name="carriage_x" type="slide" axis="1 0 0"/>
      <inertial pos="0 0 0" mass="{_n(max(1.0, moving_mass - carried))}" diaginertia="1 1 1"/>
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
    <velocity name="drive" joint="carriage_x" kv="{_n(KV_PER_MASS * max(moving_mass, carried + 1.0))}"/>
  </actuator>
</mujoco>
"""
