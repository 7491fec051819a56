"""The MJCF document of the bump test: a chain of rigid links carrying the half-car.

Plane x-z (x along the span from the pin, z up); every hinge turns about +y.
- Beam: links between stations x_0 = 0 < ... < x_N = l (hinges at the rear axle and at
  mid-span). The chain is rooted at the roller (x = l: slide in x, free rotation) and
  its last link is pinned to the world at x = 0 by an equality `connect` (a pin at both
  ends would lock a chain of inextensible links). Link i carries mass (m/phi) dx_i and
  rotational inertia (m/phi) dx_i^3 / 12; the hinge between links of lengths dx_a, dx_b
  has stiffness (EI/phi) / ((dx_a + dx_b) / 2). gravcomp cancels the beam's self-weight.
- Beam damping (multibody/common.py): "mass_proportional", a vertical damper from
  each link's mass centre to a world anchor DAMPER_ANCHOR_DEPTH_M below it (spatial
  tendon), 2 zeta omega_1 times the link's mass (Eq. 1's C dy/dt); or
  "stiffness_proportional", hinge damping 2 zeta k / omega_1.
- Vehicle: wheels on vertical slides, the body on a vertical slide and a pitch hinge;
  suspensions are spatial tendons (linear spring-dampers). Each tire is the
  frictionless contact pair (condim 1) of its wheel's sphere and a small deck geom on
  the link under the axle, which cannot pull. In the static state the tires are
  tendons (two-sided): `obstacle` holds the rear tire on the obstacle of height h,
  `front_tire_static` the front tire on the deck; release turns them off and the
  contacts on. With front_tire = "two_sided" the front tire stays a tendon.
- Curvature armature (curvature_armature_mjcf): selective mass scaling of the chain's
  shortest waves, which caps its highest modes so that a larger step is stable.
- Solver: PGS by default (SOLVERS; MujocoSettings.solver); with the pin and two
  frictionless contacts (5 rows) it reaches the same forces as Newton (tests: histories
  within 1e-6) without Newton's dense factorisation per step (-20 % per step). The
  static phases use Newton (model.exact_constraint_solver).
- Integrator "Euler": semi-implicit, joint (hinge) damping implicit. The chain's mass
  matrix is dense, so "implicitfast" with the dampers' tendon damping costs a dense
  factorisation per step (3x slower at 60 links) and gave a 0.06 % step error at
  0.1 ms where Euler gives 0.01 %; the dampers (2 zeta omega_1 dt ~ 1e-3) need no
  implicit treatment.
"""

from dataclasses import dataclass

import numpy as np

from ..common import BODY_HEIGHT_M, WHEEL_HEIGHT_M, equivalent_beam, stations_with_nodes_at

DECK_GEOM_HALF_SIZE_M = (0.05, 0.5, 0.05)
CONNECT_TIMECONST_STEPS = 2.0  # equality solref time constant, in time steps (MuJoCo's minimum)
NEAR_HARD_IMPEDANCE = 0.9999   # solimp of the pin: the equality is nearly hard
DAMPER_ANCHOR_DEPTH_M = 10.0   # mass-proportional dampers: world anchors this far below the links
SOLVERS = ("PGS", "Newton")


@dataclass(frozen=True)
class ChainLayout:
    """Stations of the links and the indices that matter."""

    stations_m: np.ndarray

    @property
    def lengths_m(self) -> np.ndarray:
        return np.diff(self.stations_m)

    def station(self, x_m: float) -> int:
        index = int(np.argmin(np.abs(self.stations_m - x_m)))
        if abs(self.stations_m[index] - x_m) > 1e-9:
            raise ValueError(f"no hinge at x = {x_m} m")
        return index

    def link_containing(self, x_m: float) -> int:
        """Index j of the link spanning [x_j, x_{j+1}] that contains x."""
        return int(np.clip(np.searchsorted(self.stations_m, x_m, side="right") - 1, 0, len(self.lengths_m) - 1))

    def hinge_stiffness_Nm_rad(self, bending_stiffness_Nm2: float) -> np.ndarray:
        """Stiffness of the hinge at each interior station 1..N-1."""
        lengths = self.lengths_m
        return bending_stiffness_Nm2 / (0.5 * (lengths[:-1] + lengths[1:]))


def _n(value) -> str:
    """A number as MJCF text (full precision, no numpy repr)."""
    return repr(float(value))


def chain_layout(params, link_count: int, extra_stations_m=()) -> ChainLayout:
    """Hinges at both axles (a point load between hinges would be smeared over its link), mid-span and any
    extra station (sensors)."""
    span = params.bridge.span_m
    return ChainLayout(stations_with_nodes_at(span, link_count, [params.rear_axle_x_m, params.front_axle_x_m, span / 2.0,
                                                                 *extra_stations_m]))


def body_name(link: int) -> str:
    """Link j spans [x_j, x_{j+1}]; its body frame sits at x_{j+1} (the chain runs from x = l)."""
    return f"link{link}"


def curvature_armature_mjcf(params, layout: ChainLayout, armature_ratio: float) -> str:
    """Selective mass scaling: fixed tendons on the second difference of the hinge angles,
    q_{i-1} - 2 q_i + q_{i+1} (i = 2 .. N-2), each with armature beta (m/phi) dx^3 / 12
    (dx the mean of hinge i's two links); "" for beta = 0.

    The inertia acts on how fast the curvature's second difference changes: nothing on
    the chain's translation, its rigid rotation or a uniform curvature. On a uniform
    chain of N links mode n (hinge angles ~ sin(n pi i / N)) gains the kinetic-energy
    share beta pi^4 n^4 / (12 N^4) (2 sin(n pi / (2 N)))^4, so its frequency falls by half
    that: 4e-5 on mode 5, 1e-3 on mode 8 of 34 links at beta = 0.5; the zig-zag mode
    (omega^2 = 48 EI / (m dx^4) without it) and its neighbours are capped, so a larger
    Euler step is stable. (An armature on the hinges themselves, the share without the
    sine factor, moved mode 5 by 0.5 % and the undamped peak moment by -0.7 %.)
    """
    if armature_ratio == 0.0:
        return ""
    mass_per_length, _ = equivalent_beam(params)
    lengths = layout.lengths_m
    count = len(lengths)
    tendons = []
    for i in range(2, count - 1):
        dx = 0.5 * (lengths[i - 1] + lengths[i])
        inertia = armature_ratio * mass_per_length * dx ** 3 / 12.0
        tendons.append(f'<fixed name="curvature{i}" armature="{_n(inertia)}"><joint joint="hinge{i - 1}" coef="1"/>'
                       f'<joint joint="hinge{i}" coef="-2"/><joint joint="hinge{i + 1}" coef="1"/></fixed>')
    return "\n    ".join(tendons)


def beam_mjcf(params, layout: ChainLayout, damping_ratio: float, beam_damping: str) -> str:
    """The chain: bodies nested from the roller (last link) down to the pinned first link.

    With "stiffness_proportional" the hinges carry d = 2 zeta k / omega_1, so mode 1 has
    the damping ratio zeta and mode n about zeta omega_n / omega_1; with
    "mass_proportional" the hinges are undamped (the dampers are in damper_tendons_mjcf)
    and each link carries a site "damper{j}" at its mass centre.
    """
    mass_per_length, bending = equivalent_beam(params)
    stiffness = layout.hinge_stiffness_Nm_rad(bending)
    omega_1 = params.bridge.natural_frequency_rad_s(1)
    hinge_damping_ratio = damping_ratio if beam_damping == "stiffness_proportional" else 0.0
    lengths = layout.lengths_m
    count = len(lengths)
    parts = []
    for j in reversed(range(count)):
        x_end = layout.stations_m[j + 1]
        if j == count - 1:
            pos = f"{_n(x_end)} 0 0"
            joints = ('<joint name="roller_slide" type="slide" axis="1 0 0"/>'
                      '<joint name="roller_hinge" type="hinge" axis="0 1 0"/>')
        else:
            pos = f"{_n(-lengths[j + 1])} 0 0"
            k = stiffness[j]
            joints = (f'<joint name="hinge{j + 1}" type="hinge" axis="0 1 0" stiffness="{_n(k)}" '
                      f'damping="{_n(2.0 * hinge_damping_ratio * k / omega_1)}"/>')
        mass = mass_per_length * lengths[j]
        inertia = mass * lengths[j] ** 2 / 12.0
        parts.append(
            f'<body name="{body_name(j)}" pos="{pos}" gravcomp="1">{joints}'
            f'<inertial pos="{_n(-lengths[j] / 2.0)} 0 0" mass="{_n(mass)}" diaginertia="{_n(inertia)} {_n(inertia)} {_n(inertia)}"/>'
            f'<site name="{body_name(j)}_end" pos="0 0 0"/>'
            f'<site name="damper{j}" pos="{_n(-lengths[j] / 2.0)} 0 0"/>'
        )
    return "\n".join(parts) + "</body>" * count


def damper_anchors_mjcf(layout: ChainLayout) -> str:
    """World sites below each link's mass centre (anchors of the mass-proportional dampers)."""
    centres = 0.5 * (layout.stations_m[:-1] + layout.stations_m[1:])
    return "".join(f'<site name="damper{j}_anchor" pos="{_n(x)} 0 {_n(-DAMPER_ANCHOR_DEPTH_M)}"/>'
                   for j, x in enumerate(centres))


def damper_tendons_mjcf(params, layout: ChainLayout, damping_ratio: float) -> str:
    """Eq. 1's C dy/dt per link: a vertical damper 2 zeta omega_1 (m/phi) dx_j to the world."""
    mass_per_length, _ = equivalent_beam(params)
    rate = 2.0 * damping_ratio * params.bridge.natural_frequency_rad_s(1)
    return "\n    ".join(
        f'<spatial name="damper{j}" damping="{_n(rate * mass_per_length * dx)}">'
        f'<site site="damper{j}_anchor"/><site site="damper{j}"/></spatial>'
        for j, dx in enumerate(layout.lengths_m))


def vehicle_mjcf(params) -> str:
    """Wheels and body as free-in-z bodies in their reference (unloaded, level) pose."""
    v = params.vehicle
    rear, front = params.rear_axle_x_m, params.front_axle_x_m
    radius = WHEEL_HEIGHT_M
    return f"""
    <!-- vehicle (the parameter file): masses m_t1, m_t2, m_b, pitch inertia I_b -->
    <body name="front_wheel" pos="{_n(front)} 0 {WHEEL_HEIGHT_M}">
      <joint name="front_wheel_z" type="slide" axis="0 0 1"/>
      <inertial pos="0 0 0" mass="{_n(v.front_wheel_mass_kg)}" diaginertia="1 1 1"/>
      <geom name="front_tire" type="sphere" size="{radius}" mass="0"/>
      <site name="front_wheel"/>
    </body>
    <body name="rear_wheel" pos="{_n(rear)} 0 {WHEEL_HEIGHT_M}">
      <joint name="rear_wheel_z" type="slide" axis="0 0 1"/>
      <inertial pos="0 0 0" mass="{_n(v.rear_wheel_mass_kg)}" diaginertia="1 1 1"/>
      <geom name="rear_tire" type="sphere" size="{radius}" mass="0"/>
      <site name="rear_wheel"/>
    </body>
    <body name="vehicle_body" pos="{_n(rear + v.rear_axle_to_body_centre_m)} 0 {BODY_HEIGHT_M}">
      <joint name="body_z" type="slide" axis="0 0 1"/>
      <joint name="body_pitch" type="hinge" axis="0 1 0"/>
      <inertial pos="0 0 0" mass="{_n(v.body_mass_kg)}" diaginertia="{_n(v.body_pitch_inertia_kg_m2)} {_n(v.body_pitch_inertia_kg_m2)} {_n(v.body_pitch_inertia_kg_m2)}"/>
      <site name="body_front" pos="{_n(v.front_axle_to_body_centre_m)} 0 0"/>
      <site name="body_rear" pos="{_n(-v.rear_axle_to_body_centre_m)} 0 0"/>
    </body>"""


def deck_attachments_mjcf(params, layout: ChainLayout) -> dict[int, str]:
    """Sites and contact geoms under the axles, keyed by the link body they belong to."""
    rear_link = layout.station(params.rear_axle_x_m) - 1  # link ending at x = c (frame at c)
    front_link = layout.link_containing(params.front_axle_x_m)
    front_local = params.front_axle_x_m - layout.stations_m[front_link + 1]
    hx, hy, hz = DECK_GEOM_HALF_SIZE_M

    def deck(name, x_local):
        return (f'<site name="{name}" pos="{_n(x_local)} 0 0"/>'
                f'<geom name="{name}" type="box" size="{hx} {hy} {hz}" pos="{_n(x_local)} 0 {-hz}" mass="0"/>')

    items = {rear_link: deck("deck_rear", 0.0)}
    items[front_link] = items.get(front_link, "") + deck("deck_front", front_local)
    return items


def tendons_mjcf(params, height_m: float) -> str:
    v = params.vehicle
    suspension = BODY_HEIGHT_M - WHEEL_HEIGHT_M

    def spring(name, site_a, site_b, k, c, length, source):
        return (f'<!-- {source} -->\n    <spatial name="{name}" stiffness="{_n(k)}" damping="{_n(c)}" springlength="{_n(length)}">'
                f'<site site="{site_a}"/><site site="{site_b}"/></spatial>')

    return "\n    ".join([
        spring("front_suspension", "front_wheel", "body_front", v.front_suspension_stiffness_N_m,
               v.front_suspension_damping_N_s_m, suspension, "k_t1, c_t1"),
        spring("rear_suspension", "rear_wheel", "body_rear", v.rear_suspension_stiffness_N_m,
               v.rear_suspension_damping_N_s_m, suspension, "k_t2, c_t2"),
        spring("front_tire_static", "deck_front", "front_wheel", v.front_tire_stiffness_N_m,
               v.front_tire_damping_N_s_m, WHEEL_HEIGHT_M, "k_a1, c_a1: front tire in the static state (and for ever if two-sided)"),
        spring("obstacle", "deck_rear", "rear_wheel", v.rear_tire_stiffness_N_m,
               v.rear_tire_damping_N_s_m, WHEEL_HEIGHT_M + height_m,
               "rear tire standing on the obstacle of height h (static state only)"),
    ])


def model_mjcf(params, layout: ChainLayout, height_m: float, step_s: float, beam_damping: str,
               front_tire: str = "compression_only", contact_solrefs=None, contact_impedance: float = 1e-3,
               armature_ratio: float = 0.0, solver: str = "PGS") -> str:
    """The whole MJCF document, with the sources of the values as comments.

    contact_solrefs: {"front": (-k', -b'), "rear": (-k', -b')}, the calibrated direct solrefs.
    With front_tire = "two_sided" there is no front contact pair (the tendon stays).
    """
    zeta = params.bridge.damping_ratio
    beam = beam_mjcf(params, layout, zeta, beam_damping)
    for link, extra in deck_attachments_mjcf(params, layout).items():
        marker = f'<site name="{body_name(link)}_end" pos="0 0 0"/>'
        beam = beam.replace(marker, marker + extra, 1)
    first = body_name(0)
    g = params.test.gravity_m_s2
    source_lines = "\n".join(f"  {key} = {value!r}  [{params.sources.get(key, '')}]"
                             for key, value in params.values().items() if value is not None)
    source_lines = source_lines.replace("--", "- -")  # "--" may not stand in an XML comment
    d = contact_impedance
    solrefs = contact_solrefs or {"front": (-1.0, -0.0), "rear": (-1.0, -0.0)}
    mass_dampers = beam_damping == "mass_proportional" and zeta > 0
    anchors = damper_anchors_mjcf(layout) if mass_dampers else ""
    dampers = damper_tendons_mjcf(params, layout, zeta) if mass_dampers else ""

    def pair(tire, source):
        k, b = solrefs[tire]
        return (f'<!-- {source}: direct solref calibrated per unit inverse mass; constant small impedance -->\n'
                f'    <pair name="{tire}_tire" geom1="deck_{tire}" geom2="{tire}_tire" condim="1" margin="0" '
                f'solref="{_n(k)} {_n(b)}" solimp="{_n(d)} {_n(d)} 0.001 0.5 2"/>')

    return f"""<mujoco model="vehicle bump test">
<!-- {params.name.replace("--", "- -")}
{source_lines}
Beam: m/phi and EI/phi (phi = distribution coefficient); girder moment = phi x hinge moment. -->
  <compiler angle="radian"/>
  <option timestep="{_n(step_s)}" integrator="Euler" solver="{solver}" gravity="0 0 {_n(-g)}" cone="pyramidal"/>
  <default><geom contype="0" conaffinity="0"/></default>
  <worldbody>
    {beam}
    {anchors}
    {vehicle_mjcf(params)}
  </worldbody>
  <equality>
    <!-- pin at x = 0 -->
    <connect name="pin" body1="{first}" anchor="{_n(-layout.lengths_m[0])} 0 0"
             solref="{_n(CONNECT_TIMECONST_STEPS * step_s)} 1" solimp="{NEAR_HARD_IMPEDANCE} {NEAR_HARD_IMPEDANCE} 0.001"/>
  </equality>
  <tendon>
    {tendons_mjcf(params, height_m)}
    {dampers}
    {curvature_armature_mjcf(params, layout, armature_ratio)}
  </tendon>
  <contact>
    {pair("front", "front tire k_a1, c_a1") if front_tire == "compression_only" else ""}
    {pair("rear", "rear tire k_a2, c_a2")}
  </contact>
</mujoco>
"""
