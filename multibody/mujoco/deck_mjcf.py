"""The MJCF document of the drop on a deck of slabs (models/deck.py): one chain of links per slab.

Frame: x along the span from the pin, y across the deck (the deck's y, from its edge at slab 1), z up.
- Each slab: a chain of links between common stations (mjcf.chain_layout: hinges at the axles and mid-span),
  rooted at mid-span (a vertical slide, a bending hinge about y and a twist hinge about x) with a branch to each
  support; every interior station a bending hinge of EI / dx (dx the mean of its two links), every link's middle
  a twist hinge of GJ / dx_j. So each link is two half bodies, and the body around station j (link j-1's upper
  half, link j's lower half) turns in twist as one: the deflection and the twist meet at the stations, where the
  joints and the wheels are (a twist per link, one-sided at the stations, was a first-order error: the deck's
  twist-dominated frequencies 1-2 % high at 20 links). Each half carries m dx_j / 2, its bending rotary inertia
  and I_p dx_j / 2 (about z too, where no joint turns it: MuJoCo's inertia triangle). gravcomp: no self-weight.
  Rooted at mid-span, a station's height involves half the chain's joints (the equalities' rows half as dense as
  from an end: 0.33 instead of 0.6 ms a step).
- Fork bearings at x = 0 and x = l: each end's height and twist held (equalities on fixed tendons, their linear
  expressions in the chain's coordinates); along x the ends are free (a pin and a roller slide would make the
  inextensible links' second-order shortening a stiff, nonlinear force).
- Joints (every interior station): hinged, the two edges' heights equal, an equality on a fixed tendon of both
  chains' angles (one row: the shear only; a `connect` of the edge points also holds their distance along x,
  which the slabs' different bending changes at second order); rigid, the twists equal too (a second row).
- Damping (beam_damping): mass-proportional, two vertical dampers per half link, grounded, at the radius of
  gyration sqrt(I_p / m) either side of its axis, zeta omega_r m dx / 2 each (per link 2 zeta omega_r m dx on the
  deflection, 2 zeta omega_r I_p dx on the twist, as modal_deck): sites here, applied by deck.py as one
  generalised damping matrix (as 200 spatial tendons they cost 40 % of a step); stiffness-proportional, hinge
  damping 2 zeta k / omega_r on the hinges.
- Vehicle: the girder model's half-car (wheels and body on vertical slides, pitch hinge, suspensions as spatial
  tendons), each wheel carrying its two tire points at the wheel lines; the tires are forces applied in Python
  (deck.py), not contacts. Rigid in roll as the paper, or (vehicle_roll = "free") one roll hinge with the vehicle's
  roll inertia, moved by the tires' forces times their offsets from the centre line.
"""

import math

from models.deck import wheel_points

from ..common import BODY_HEIGHT_M, WHEEL_HEIGHT_M
from .mjcf import CONNECT_TIMECONST_STEPS, NEAR_HARD_IMPEDANCE, _n

WHEEL_AXLE = {"front": "front_wheel", "rear": "rear_wheel"}


def link_name(slab: int, link: int, half: str) -> str:
    """Link j of slab i spans [x_j, x_(j+1)] in two bodies split by its twist hinge at the link's middle: the
    "lower" half [x_j, x_(j+1/2)] and the "upper" half [x_(j+1/2), x_(j+1)]."""
    return f"s{slab}_link{link}_{half}"


def station_body(slab: int, station: int, layout) -> str:
    """The body whose frame is at station j (the body around j carries its twist: link j-1's upper half and link
    j's lower half, joined by station j's bending hinge): link j's lower half from mid-span on (the root at
    mid-span is link mid's), link j-1's upper half before it."""
    middle = layout.station(layout.stations_m[-1] / 2.0)
    return link_name(slab, station, "lower") if station >= middle else link_name(slab, station - 1, "upper")


def _half_body(name: str, pos: str, joints: str, centre_m: float, mass_kg: float, polar_kg_m2: float,
               length_m: float, gyration_m: float, extra: str) -> str:
    """An open body (the caller closes it): a half link of length_m at pos (MJCF text) in its parent's frame, its
    centre centre_m along x from its own frame; its two damper sites there."""
    sites = "".join(f'<site name="{name}_damper_{side}" pos="{_n(centre_m)} {_n(sign * gyration_m)} 0"/>'
                    for side, sign in (("a", -1.0), ("b", 1.0)))
    return (f'<body name="{name}" pos="{pos}" gravcomp="1">{joints}<inertial pos="{_n(centre_m)} 0 0" '
            f'mass="{_n(mass_kg * length_m)}" diaginertia="{_n(polar_kg_m2 * length_m)} '
            f'{_n(mass_kg * length_m**3 / 12.0)} {_n(polar_kg_m2 * length_m)}"/>{sites}{extra}')


def _chain(params, layout, slab: int, beam_damping: str, extra: dict) -> str:
    """The slab's chain rooted at mid-span (link mid's lower half: vertical slide, bending and twist hinges), two
    branches of half links toward the supports; extra: {body name: more of its sites}."""
    deck, b = params.deck, params.bridge
    lengths, count = layout.lengths_m, len(layout.lengths_m)
    middle = layout.station(b.span_m / 2.0)
    bend = deck.slab_bending_stiffnesses_Nm2[slab] / (0.5 * (lengths[:-1] + lengths[1:]))  # bend[j - 1] at x_j
    torsion = deck.slab_torsional_stiffnesses_Nm2[slab]
    reference = deck.beam_frequency_rad_s(b.span_m)
    ratio = b.damping_ratio if beam_damping == "stiffness_proportional" else 0.0
    mass, polar = deck.slab_masses_kg_m[slab], deck.slab_polar_inertias_kg_m[slab]
    gyration = math.sqrt(polar / mass)

    def hinge(name, axis, k):
        return (f'<joint name="s{slab}_{name}" type="hinge" axis="{axis}" stiffness="{_n(k)}" '
                f'damping="{_n(2.0 * ratio * k / reference)}"/>')

    def body(link, half, x, joints, toward, y=0.0):  # toward: +1 the branch to x = l, -1 to x = 0
        name = link_name(slab, link, half)
        return _half_body(name, f"{_n(x)} {_n(y)} 0", joints, toward * lengths[link] / 4.0, mass, polar, lengths[link] / 2.0,
                          gyration, extra.get(name, ""))

    root = (f'<joint name="s{slab}_root_z" type="slide" axis="0 0 1"/><joint name="s{slab}_root_bend" type="hinge" '
            f'axis="0 1 0"/><joint name="s{slab}_root_twist" type="hinge" axis="1 0 0"/>')
    parts = [body(middle, "lower", b.span_m / 2.0, root, 1, deck.centres_y_m[slab])]
    for j in range(middle, count):  # toward x = l: the twist hinge at the link's middle, the bending one at x_(j+1)
        parts.append(body(j, "upper", lengths[j] / 2.0, hinge(f"twist{j}", "1 0 0", torsion / lengths[j]), 1))
        if j + 1 < count:
            parts.append(body(j + 1, "lower", lengths[j] / 2.0, hinge(f"bend{j + 1}", "0 1 0", bend[j]), 1))
    parts.append("</body>" * (2 * (count - middle) - 1))
    for j in reversed(range(middle)):  # toward x = 0: the bending hinge at x_(j+1), the twist one at the middle
        parts.append(body(j, "upper", 0.0 if j == middle - 1 else -lengths[j + 1] / 2.0,
                          hinge(f"bend{j + 1}", "0 1 0", bend[j]), -1))
        parts.append(body(j, "lower", -lengths[j] / 2.0, hinge(f"twist{j}", "1 0 0", torsion / lengths[j]), -1))
    parts.append("</body>" * (2 * middle) + "</body>")
    return "\n".join(parts)


def damper_sites(params, layout) -> list[tuple[str, float]]:
    """[(site, damping [N s/m])] of the mass-proportional law: per half link the two sites at its radius of
    gyration, zeta omega_r m dx / 2 each: their sum 2 zeta omega_r m dx on a link's deflection, 2 zeta omega_r I_p dx on
    its twist, as modal_deck (deck.py applies them as one generalised damping matrix)."""
    deck, b = params.deck, params.bridge
    rate = b.damping_ratio * deck.beam_frequency_rad_s(b.span_m)
    return [(f"{link_name(i, j, half)}_damper_{side}", rate * deck.slab_masses_kg_m[i] * dx / 2.0)
            for i in range(deck.slab_count) for j, dx in enumerate(layout.lengths_m)
            for half in ("upper", "lower") for side in ("a", "b")]


def _deck_sites(params, layout) -> dict[str, str]:
    """{body: sites of the deck points under the wheels on it}: a wheel at station j on the body at j."""
    deck = params.deck
    items = {}
    for wheel, (_, x, y) in wheel_points(params).items():
        slab = deck.slab_at(y)
        body = station_body(slab, layout.station(x), layout)
        items[body] = items.get(body, "") + f'<site name="deck_{wheel}" pos="0 {_n(y - deck.centres_y_m[slab])} 0"/>'
    return items


def _roll(params, roll_inertia_kg_m2) -> str:
    """The vehicle's roll (vehicle_roll = "free"): a hinge about x on the centre line carrying the whole vehicle's
    roll inertia; the tires' forces act on it through their offsets (deck.py), the bodies' own x-inertia is the
    placeholder's; none when rigid in roll."""
    if roll_inertia_kg_m2 is None:
        return ""
    inertia = _n(roll_inertia_kg_m2)
    return (f'<body name="vehicle_roll" pos="0 {_n(params.deck.vehicle_centre_y_m)} 0" gravcomp="1">'
            f'<joint name="vehicle_roll" type="hinge" axis="1 0 0"/>'
            f'<inertial pos="0 0 0" mass="1" diaginertia="{inertia} {inertia} {inertia}"/></body>')


def _vehicle(params) -> str:
    v, deck = params.vehicle, params.deck
    rear, front = params.rear_axle_x_m, params.front_axle_x_m
    centre = deck.vehicle_centre_y_m
    half = deck.track_width_m / 2.0

    def wheel(axle, x, mass):
        return (f'<body name="{axle}_wheel" pos="{_n(x)} {_n(centre)} {WHEEL_HEIGHT_M}">'
                f'<joint name="{axle}_wheel_z" type="slide" axis="0 0 1"/>'
                f'<inertial pos="0 0 0" mass="{_n(mass)}" diaginertia="1 1 1"/><site name="{axle}_wheel"/>'
                f'<site name="tire_{axle}_left" pos="0 {_n(-half)} {-WHEEL_HEIGHT_M}"/>'
                f'<site name="tire_{axle}_right" pos="0 {_n(half)} {-WHEEL_HEIGHT_M}"/></body>')

    inertia = _n(v.body_pitch_inertia_kg_m2)
    return (wheel("front", front, v.front_wheel_mass_kg) + wheel("rear", rear, v.rear_wheel_mass_kg)
            + f'<body name="vehicle_body" pos="{_n(rear + v.rear_axle_to_body_centre_m)} {_n(centre)} {BODY_HEIGHT_M}">'
            f'<joint name="body_z" type="slide" axis="0 0 1"/><joint name="body_pitch" type="hinge" axis="0 1 0"/>'
            f'<inertial pos="0 0 0" mass="{_n(v.body_mass_kg)}" diaginertia="{inertia} {inertia} {inertia}"/>'
            f'<site name="body_front" pos="{_n(v.front_axle_to_body_centre_m)} 0 0"/>'
            f'<site name="body_rear" pos="{_n(-v.rear_axle_to_body_centre_m)} 0 0"/></body>')


def _edge_terms(slab: int, station: int, offset_m: float, layout) -> list[tuple[str, float]]:
    """(joint, coefficient) of the height of slab `slab`'s point at station j, offset_m across its axis, to first
    order in the joint coordinates: the root's slide; every bending hinge at x_k between the point and the root
    (the root's own at mid-span) turns it by theta (x_k - x_j) (a turn about +y raises the side toward x = 0);
    every twist hinge between them, and the root's, by offset theta. The point's twist is that of the body around
    station j (between two twist hinges), so deflection and twist meet at the stations as in the joints."""
    stations = layout.stations_m
    middle = layout.station(stations[-1] / 2.0)
    x = stations[station]
    terms = [(f"s{slab}_root_z", 1.0), (f"s{slab}_root_bend", stations[middle] - x),
             (f"s{slab}_root_twist", offset_m)]
    if station < middle:
        bends, twists = range(station + 1, middle + 1), range(station, middle)
    else:
        bends, twists = range(middle + 1, station + 1), range(middle, station)
    terms += [(f"s{slab}_bend{k}", stations[k] - x) for k in bends]
    terms += [(f"s{slab}_twist{k}", offset_m) for k in twists]
    return [(joint, c) for joint, c in terms if c != 0.0]


def _joint_tendons(params, layout) -> tuple[str, str]:
    """(fixed tendons, their equalities): at every interior station the edge heights of neighbouring slabs equal
    (a hinged joint's shear, linear in the coordinates: one row each); a rigid joint also their twists."""
    deck = params.deck
    tendons, equalities = [], []
    for i in range(deck.slab_count - 1):
        for j in range(1, len(layout.stations_m) - 1):
            rows = {f"joint{i}_{j}": _edge_terms(i, j, deck.slab_widths_m[i] / 2.0, layout)
                    + [(joint, -c) for joint, c in _edge_terms(i + 1, j, -deck.slab_widths_m[i + 1] / 2.0, layout)]}
            if deck.joint == "rigid":
                rows[f"joint{i}_{j}_twist"] = _twist_terms(i, j, layout) + [(joint, -1.0) for joint, _ in
                                                                            _twist_terms(i + 1, j, layout)]
            for name, terms in rows.items():
                tendons.append(f'<fixed name="{name}">' + "".join(f'<joint joint="{joint}" coef="{_n(c)}"/>'
                                                                 for joint, c in terms) + "</fixed>")
                equalities.append(f'<tendon tendon1="{name}" polycoef="0 0 0 0 0" SOFT/>')
    return "\n    ".join(tendons), "\n    ".join(equalities)


def _twist_terms(slab: int, station: int, layout) -> list[tuple[str, float]]:
    """(joint, 1) of the twist of the body around station j: its twist hinges back to the root's."""
    return [(joint, 1.0) for joint, _ in _edge_terms(slab, station, 1.0, layout) if "twist" in joint]


def _support_tendons(params, layout) -> tuple[str, str]:
    """(fixed tendons, equalities) of the fork bearings at x = 0 and x = l: each slab's end held in height and in
    twist (the twist of the body around the end station). Along x each end is free: held at both, the chain of
    inextensible links would make its second-order shortening a stiff, nonlinear force."""
    deck = params.deck
    last = len(layout.stations_m) - 1
    tendons, equalities = [], []
    for i in range(deck.slab_count):
        for end, station in (("x0", 0), ("xl", last)):
            height = _edge_terms(i, station, 0.0, layout)
            for name, terms in ((f"fork{i}_{end}", height), (f"fork{i}_{end}_twist", _twist_terms(i, station, layout))):
                tendons.append(f'<fixed name="{name}">' + "".join(f'<joint joint="{joint}" coef="{_n(c)}"/>'
                                                                 for joint, c in terms) + "</fixed>")
                equalities.append(f'<tendon tendon1="{name}" polycoef="0 0 0 0 0" SOFT/>')
    return "\n    ".join(tendons), "\n    ".join(equalities)


def _equalities(params, layout, step_s: float, joints: str) -> str:
    soft = f'solref="{_n(CONNECT_TIMECONST_STEPS * step_s)} 1" solimp="{NEAR_HARD_IMPEDANCE} {NEAR_HARD_IMPEDANCE} 0.001"'
    return joints.replace("SOFT", soft)


def deck_mjcf(params, layout, step_s: float, beam_damping: str, solver: str = "PGS",
              roll_inertia_kg_m2: float | None = None) -> str:
    """The whole document (the tires are applied forces: deck.py); solver: MuJoCo's constraint solver of the
    stepping (the static state takes Newton's); the vehicle's roll coordinate when roll_inertia_kg_m2 is given."""
    sites = _deck_sites(params, layout)
    chains = [_chain(params, layout, i, beam_damping, sites) for i in range(params.deck.slab_count)]
    v = params.vehicle
    suspension = BODY_HEIGHT_M - WHEEL_HEIGHT_M
    springs = "\n    ".join(
        f'<spatial name="{axle}_suspension" stiffness="{_n(k)}" damping="{_n(c)}" springlength="{_n(suspension)}">'
        f'<site site="{axle}_wheel"/><site site="body_{axle}"/></spatial>'
        for axle, k, c in (("front", v.front_suspension_stiffness_N_m, v.front_suspension_damping_N_s_m),
                           ("rear", v.rear_suspension_stiffness_N_m, v.rear_suspension_damping_N_s_m)))
    g = params.test.gravity_m_s2
    joint_tendons, joint_equalities = _joint_tendons(params, layout)
    fork_tendons, fork_equalities = _support_tendons(params, layout)
    joint_tendons += "\n    " + fork_tendons
    joint_equalities += "\n    " + fork_equalities
    return f"""<mujoco model="vehicle bump test on a deck of slabs">
  <compiler angle="radian"/>
  <option timestep="{_n(step_s)}" integrator="Euler" solver="{solver}" gravity="0 0 {_n(-g)}">
    <flag contact="disable"/>
  </option>
  <worldbody>
    {"".join(chains)}
    {_vehicle(params)}{_roll(params, roll_inertia_kg_m2)}
  </worldbody>
  <equality>
    {_equalities(params, layout, step_s, joint_equalities)}
  </equality>
  <tendon>
    {springs}
    {joint_tendons}
  </tendon>
</mujoco>
"""

