"""The MJCF document of the drop on a deck of slabs (models/deck.py): one chain of links per slab.

Frame: x along the span from the pin, y across the deck (the deck's y, from its edge at slab 1), z up.
- Each slab: a chain of links between common stations (mjcf.chain_layout: hinges at the axles and mid-span),
  rooted at x = l by a bending hinge about y and a twist hinge about x; each later link by a bending hinge of
  stiffness EI / dx and a twist hinge of GJ / dx (dx the mean of the two links). Link j carries m dx_j, the rotary
  inertia m dx_j^3 / 12 (bending) and I_p dx_j (twist; about z too, where no joint turns it: MuJoCo's inertia
  triangle). gravcomp: no self-weight. No slide: the chain's end at x = 0 is free along x (a pin there and a
  roller slide at x = l would make its inextensible links' second-order shortening a stiff, nonlinear force).
- Fork bearings: the height at x = 0 held (an equality on a fixed tendon, the height's linear expression in the
  chain's angles); the twist at both ends through springs of the end links' outer halves, GJ / (dx / 2) (the
  root's twist hinge at x = l, a fixed tendon on the first link's twist at x = 0): holding the end links rigidly
  made the slabs 3 % too stiff in twist at 34 links (the twist span one link short).
- Joints (every interior station): hinged, the two edges' heights equal, an equality on a fixed tendon of both
  chains' angles (one row: the shear only; a `connect` of the edge points also holds their distance along x,
  which the slabs' different bending changes at second order). A rigid joint is not modelled here.
- Damping (beam_damping): mass-proportional, two vertical dampers per link, grounded, at the link's radius of
  gyration sqrt(I_p / m) either side of its axis, zeta omega_r m dx each (their sum 2 zeta omega_r m dx on the
  deflection, 2 zeta omega_r I_p dx on the twist, as modal_deck): sites here, applied by deck.py as one
  generalised damping matrix (as 200 spatial tendons they cost 40 % of a step); stiffness-proportional, hinge
  damping 2 zeta k / omega_r on the hinges.
- Vehicle: the girder model's half-car (wheels and body on vertical slides, pitch hinge, suspensions as spatial
  tendons), each wheel carrying its two tire points at the wheel lines; the tires are forces applied in Python
  (deck.py), not contacts.
"""

import math

from models.deck import wheel_points

from ..common import BODY_HEIGHT_M, WHEEL_HEIGHT_M
from .mjcf import CONNECT_TIMECONST_STEPS, NEAR_HARD_IMPEDANCE, _n

WHEEL_AXLE = {"front": "front_wheel", "rear": "rear_wheel"}


def link_name(slab: int, link: int, half: str) -> str:
    """Link j of slab i spans [x_j, x_(j+1)] in two bodies split by its twist hinge at the link's middle: the
    "upper" half [x_(j+1/2), x_(j+1)] (its frame at x_(j+1), its bending hinge) and the "lower" half [x_j, x_(j+1/2)]
    (its frame at the middle, the twist hinge)."""
    return f"s{slab}_link{link}_{half}"


def _half_body(name: str, pos: str, joint: str, mass_kg: float, polar_kg_m2: float, dx: float, gyration: float,
               extra: str) -> str:
    """A half link of length dx / 2, its centre dx / 4 toward x = 0 from its frame; its two damper sites there."""
    half = dx / 2.0
    sites = "".join(f'<site name="{name}_damper_{side}" pos="{_n(-half / 2)} {_n(sign * gyration)} 0"/>'
                    for side, sign in (("a", -1.0), ("b", 1.0)))
    return (f'<body name="{name}" pos="{pos}" gravcomp="1">{joint}<inertial pos="{_n(-half / 2.0)} 0 0" '
            f'mass="{_n(mass_kg * half)}" diaginertia="{_n(polar_kg_m2 * half)} {_n(mass_kg * half**3 / 12.0)} '
            f'{_n(polar_kg_m2 * half)}"/>{sites}{extra}')


def _chain(params, layout, slab: int, beam_damping: str, extra: dict) -> str:
    """The slab's nested half links from x = l; extra: {link: more sites of its lower half (at a station)}."""
    deck, b = params.deck, params.bridge
    lengths, count = layout.lengths_m, len(layout.lengths_m)
    bend = deck.slab_bending_stiffnesses_Nm2[slab] / (0.5 * (lengths[:-1] + lengths[1:]))
    torsion = deck.slab_torsional_stiffnesses_Nm2[slab]
    reference = deck.beam_frequency_rad_s(b.span_m)
    ratio = b.damping_ratio if beam_damping == "stiffness_proportional" else 0.0
    mass, polar = deck.slab_masses_kg_m[slab], deck.slab_polar_inertias_kg_m[slab]
    gyration = math.sqrt(polar / mass)

    def hinge(name, axis, k):
        return (f'<joint name="s{slab}_{name}" type="hinge" axis="{axis}" stiffness="{_n(k)}" '
                f'damping="{_n(2.0 * ratio * k / reference)}"/>')

    parts = []
    for j in reversed(range(count)):
        dx = lengths[j]
        if j == count - 1:  # the root at x = l: free to turn in bending, its twist held (the fork)
            pos = f"{_n(layout.stations_m[-1])} {_n(deck.centres_y_m[slab])} 0"
            bending = f'<joint name="s{slab}_roller_hinge" type="hinge" axis="0 1 0"/>'
        else:
            pos = f"{_n(-lengths[j + 1] / 2.0)} 0 0"
            bending = hinge(f"bend{j + 1}", "0 1 0", bend[j])
        parts.append(_half_body(link_name(slab, j, "upper"), pos, bending, mass, polar, dx, gyration, ""))
        parts.append(_half_body(link_name(slab, j, "lower"), f"{_n(-dx / 2.0)} 0 0", hinge(f"twist{j}", "1 0 0", torsion / dx),
                                mass, polar, dx, gyration, extra.get(j, "")))
    return "\n".join(parts) + "</body>" * (2 * count)


def damper_sites(params, layout) -> list[tuple[str, float]]:
    """[(site, damping [N s/m])] of the mass-proportional law: per half link the two sites at its radius of
    gyration, zeta omega_r m dx / 2 each: their sum 2 zeta omega_r m dx on a link's deflection, 2 zeta omega_r I_p dx on
    its twist, as modal_deck (deck.py applies them as one generalised damping matrix)."""
    deck, b = params.deck, params.bridge
    rate = b.damping_ratio * deck.beam_frequency_rad_s(b.span_m)
    return [(f"{link_name(i, j, half)}_damper_{side}", rate * deck.slab_masses_kg_m[i] * dx / 2.0)
            for i in range(deck.slab_count) for j, dx in enumerate(layout.lengths_m)
            for half in ("upper", "lower") for side in ("a", "b")]


def _deck_sites(params, layout) -> dict[tuple[int, int], str]:
    """{(slab, link): sites of the deck points under the wheels in that link's lower half}: a wheel at station j
    sits on link j's lower half, the body that carries station j's twist."""
    deck = params.deck
    items = {}
    for wheel, (_, x, y) in wheel_points(params).items():
        slab, link = deck.slab_at(y), layout.station(x)
        items[(slab, link)] = items.get((slab, link), "") + \
            f'<site name="deck_{wheel}" pos="{_n(-layout.lengths_m[link] / 2.0)} {_n(y - deck.centres_y_m[slab])} 0"/>'
    return items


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
    order in the joint angles: every bending hinge between it and the root turns it by theta (x_k - x_j) (a turn
    about +y raises the side toward x = 0), every twist hinge between it and the root (those of links j..) by
    offset theta: the point's twist is that of the body around station j (link j-1's upper half and link j's lower
    half, between two twist hinges), so deflection and twist meet at the stations as in the joints' equation."""
    stations = layout.stations_m
    last = len(stations) - 1
    terms = [(f"s{slab}_bend{k}", stations[k] - stations[station]) for k in range(station + 1, last)]
    terms.append((f"s{slab}_roller_hinge", stations[last] - stations[station]))
    terms += [(f"s{slab}_twist{k}", offset_m) for k in range(station, last)]
    return terms


def _joint_tendons(params, layout) -> tuple[str, str]:
    """(fixed tendons, their equalities): at every interior station the edge heights of neighbouring slabs
    equal (a hinged joint's shear, linear in the angles: one row each)."""
    deck = params.deck
    tendons, equalities = [], []
    for i in range(deck.slab_count - 1):
        for j in range(1, len(layout.stations_m) - 1):
            terms = _edge_terms(i, j, deck.slab_widths_m[i] / 2.0, layout)
            terms += [(joint, -c) for joint, c in _edge_terms(i + 1, j, -deck.slab_widths_m[i + 1] / 2.0, layout)]
            name = f"joint{i}_{j}"
            tendons.append(f'<fixed name="{name}">' + "".join(f'<joint joint="{joint}" coef="{_n(c)}"/>'
                                                             for joint, c in terms) + "</fixed>")
            equalities.append(f'<tendon tendon1="{name}" polycoef="0 0 0 0 0" SOFT/>')
    return "\n    ".join(tendons), "\n    ".join(equalities)


def _support_tendons(params, layout) -> tuple[str, str]:
    """(fixed tendons, equalities) of the fork at x = 0: each slab's end held in height (free along x, so the chain
    of inextensible links is not locked) and in twist (the body around station 0, every twist hinge summed: the
    fork at x = l holds the root's twist, which has no hinge)."""
    deck = params.deck
    tendons, equalities = [], []
    for i in range(deck.slab_count):
        height = [(joint, c) for joint, c in _edge_terms(i, 0, 0.0, layout) if c != 0.0]
        twist = [(joint, 1.0) for joint, _ in _edge_terms(i, 0, 1.0, layout) if "twist" in joint]
        for name, terms in ((f"fork{i}", height), (f"fork{i}_twist", twist)):
            tendons.append(f'<fixed name="{name}">' + "".join(f'<joint joint="{joint}" coef="{_n(c)}"/>'
                                                             for joint, c in terms) + "</fixed>")
            equalities.append(f'<tendon tendon1="{name}" polycoef="0 0 0 0 0" SOFT/>')
    return "\n    ".join(tendons), "\n    ".join(equalities)


def _equalities(params, layout, step_s: float, joints: str) -> str:
    soft = f'solref="{_n(CONNECT_TIMECONST_STEPS * step_s)} 1" solimp="{NEAR_HARD_IMPEDANCE} {NEAR_HARD_IMPEDANCE} 0.001"'
    return joints.replace("SOFT", soft)


def deck_mjcf(params, layout, step_s: float, beam_damping: str, solver: str = "PGS") -> str:
    """The whole document (the tires are applied forces: deck.py); solver: MuJoCo's constraint solver of the
    stepping (the static state takes Newton's)."""
    sites = _deck_sites(params, layout)
    chains = [_chain(params, layout, i, beam_damping, {link: text for (slab, link), text in sites.items() if slab == i})
              for i in range(params.deck.slab_count)]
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
    {_vehicle(params)}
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

