"""The MJCF document of the bump test: a chain of rigid links carrying the half-car.

Plane x-z (x along the span from the pin, z up); every hinge turns about +y.
- Beam: links between stations x_0 = 0 < ... < x_N = l (hinges at the rear axle and at
  mid-span). The chain is rooted at the roller (x = l: slide in x, free rotation) and
  its last link is pinned to the world at x = 0 by an equality `connect` (a pin at both
  ends would lock a chain of inextensible links). Link i carries mass (m/phi) dx_i and
  rotational inertia (m/phi) dx_i^3 / 12; the hinge between links of lengths dx_a, dx_b
  has stiffness (EI/phi) / ((dx_a + dx_b) / 2). gravcomp cancels the beam's self-weight.
- Vehicle: wheels on vertical slides, the body on a vertical slide and a pitch hinge;
  suspensions and the front tire are spatial tendons (linear spring-dampers). The
  rear tire is the frictionless contact pair (condim 1) of the rear wheel's sphere and
  a small deck geom on the link ending at x = c, which cannot pull. A tendon
  `obstacle` holds the rear tire on the obstacle of height h in the static state.
"""

from dataclasses import dataclass

import numpy as np

from ..common import equivalent_beam, stations_with_nodes_at

WHEEL_HEIGHT_M = 0.5   # wheel centre above the deck = tire sphere radius (geometry only)
BODY_HEIGHT_M = 1.5    # body mass centre above the deck in the reference state
DECK_GEOM_HALF_SIZE_M = (0.05, 0.5, 0.05)
CONNECT_TIMECONST_STEPS = 2.0  # equality solref time constant, in time steps (MuJoCo's minimum)
NEAR_HARD_IMPEDANCE = 0.9999   # solimp of the pin: the equality is nearly hard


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


def chain_layout(params, link_count: int) -> ChainLayout:
    span = params.bridge.span_m
    return ChainLayout(stations_with_nodes_at(span, link_count, [params.rear_axle_x_m, span / 2.0]))


def body_name(link: int) -> str:
    """Link j spans [x_j, x_{j+1}]; its body frame sits at x_{j+1} (the chain runs from x = l)."""
    return f"link{link}"


def beam_mjcf(params, layout: ChainLayout, hinge_damping_ratio: float) -> str:
    """The chain: bodies nested from the roller (last link) down to the pinned first link.

    Hinge damping is stiffness-proportional, d = 2 zeta k / omega_1, so mode 1 has the
    damping ratio zeta and mode n about zeta omega_n / omega_1.
    """
    mass_per_length, bending = equivalent_beam(params)
    stiffness = layout.hinge_stiffness_Nm_rad(bending)
    omega_1 = params.bridge.natural_frequency_rad_s(1)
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
        )
    return "\n".join(parts) + "</body>" * count


def vehicle_mjcf(params) -> str:
    """Wheels and body as free-in-z bodies in their reference (unloaded, level) pose."""
    v = params.vehicle
    rear, front = params.rear_axle_x_m, params.front_axle_x_m
    radius = WHEEL_HEIGHT_M
    return f"""
    <!-- vehicle (Sec. 4.1 / the parameter file): masses m_t1, m_t2, m_b, pitch inertia I_b -->
    <body name="front_wheel" pos="{_n(front)} 0 {WHEEL_HEIGHT_M}">
      <joint name="front_wheel_z" type="slide" axis="0 0 1"/>
      <inertial pos="0 0 0" mass="{_n(v.front_wheel_mass_kg)}" diaginertia="1 1 1"/>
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
    """Sites and the rear contact geom, keyed by the link body they belong to."""
    rear_link = layout.station(params.rear_axle_x_m) - 1  # link ending at x = c (frame at c)
    front_link = layout.link_containing(params.front_axle_x_m)
    front_local = params.front_axle_x_m - layout.stations_m[front_link + 1]
    hx, hy, hz = DECK_GEOM_HALF_SIZE_M
    items = {rear_link: f'<site name="deck_rear" pos="0 0 0"/><geom name="deck_rear" type="box" size="{hx} {hy} {hz}" pos="0 0 {-hz}" mass="0"/>'}
    items[front_link] = items.get(front_link, "") + f'<site name="deck_front" pos="{_n(front_local)} 0 0"/>'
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
        spring("front_tire", "deck_front", "front_wheel", v.front_tire_stiffness_N_m,
               v.front_tire_damping_N_s_m, WHEEL_HEIGHT_M, "k_a1, c_a1"),
        spring("obstacle", "deck_rear", "rear_wheel", v.rear_tire_stiffness_N_m,
               v.rear_tire_damping_N_s_m, WHEEL_HEIGHT_M + height_m,
               "rear tire standing on the obstacle of height h (static state only)"),
    ])


def model_mjcf(params, layout: ChainLayout, height_m: float, step_s: float, hinge_damping_ratio: float,
               contact_solref=(-1.0, -0.0), contact_impedance: float = 1e-3) -> str:
    """The whole MJCF document, with the sources of the values as comments."""
    beam = beam_mjcf(params, layout, hinge_damping_ratio)
    for link, extra in deck_attachments_mjcf(params, layout).items():
        marker = f'<site name="{body_name(link)}_end" pos="0 0 0"/>'
        beam = beam.replace(marker, marker + extra, 1)
    first = body_name(0)
    g = params.test.gravity_m_s2
    source_lines = "\n".join(f"  {key} = {value!r}  [{params.sources.get(key, '')}]"
                             for key, value in params.values().items() if value is not None)
    source_lines = source_lines.replace("--", "- -")  # "--" may not stand in an XML comment
    d = contact_impedance
    return f"""<mujoco model="vehicle bump test">
<!-- {params.name.replace("--", "- -")}
{source_lines}
Beam: m/phi and EI/phi (phi = distribution coefficient); girder moment = phi x hinge moment. -->
  <compiler angle="radian"/>
  <option timestep="{_n(step_s)}" integrator="implicitfast" gravity="0 0 {_n(-g)}" cone="pyramidal"/>
  <default><geom contype="0" conaffinity="0"/></default>
  <worldbody>
    {beam}
    {vehicle_mjcf(params)}
  </worldbody>
  <equality>
    <!-- pin at x = 0 -->
    <connect name="pin" body1="{first}" anchor="{_n(-layout.lengths_m[0])} 0 0"
             solref="{_n(CONNECT_TIMECONST_STEPS * step_s)} 1" solimp="{NEAR_HARD_IMPEDANCE} {NEAR_HARD_IMPEDANCE} 0.001"/>
  </equality>
  <tendon>
    {tendons_mjcf(params, height_m)}
  </tendon>
  <contact>
    <!-- rear tire k_a2, c_a2: direct solref calibrated per unit inverse mass; constant small impedance -->
    <pair name="rear_tire" geom1="deck_rear" geom2="rear_tire" condim="1" margin="0"
          solref="{_n(contact_solref[0])} {_n(contact_solref[1])}" solimp="{_n(d)} {_n(d)} 0.001 0.5 2"/>
  </contact>
</mujoco>
"""
