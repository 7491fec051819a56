"""The deck's tires as forces applied each step (deck.py): the drop's at fixed deck points, a crossing's moving.

One compression-only law for the engines (common.released_tire_force, on arrays: f = k c + d c' while compressed
and compressive, else 0), half the axle's k and d for each of an axle's two tires (one per wheel line); forces equal
and opposite on the wheel and the deck body under it (mj_applyFT), and through the tire's offset on the vehicle's
roll hinge where it has one.
"""

import bisect

import mujoco
import numpy as np

from models.deck import DECK_WHEELS, wheel_points, wheel_tires

from ..common import released_tire_force
from .deck_mjcf import WHEEL_AXLE, link_name


class DeckTires:
    """The four tires as applied forces: compression = r - (z_tire + y_s phi - z_deck) [m], down positive (phi the
    vehicle's roll hinge about +x where it has one, y_s the tire's offset from the centre line). Where the deck
    point under each tire is (deck_points) and what road is on it (road) are the drop's and the crossing's own."""

    def __init__(self, model, data, params):
        self.model, self.data = model, data
        self.tires = []  # (tire site, wheel body, axle)
        for wheel in DECK_WHEELS:
            name, side = wheel.split("_")
            self.tires.append((model.site(f"tire_{name}_{side}").id, model.body(WHEEL_AXLE[name]).id, name))
        laws = wheel_tires(params)
        self.stiffness, self.damping_N_s_m, self.offsets_m = np.array([laws[wheel] for wheel in DECK_WHEELS]).T
        roll = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, "vehicle_roll")  # -1: rigid in roll
        self.roll = None if roll < 0 else (int(model.jnt_qposadr[roll]), int(model.jnt_dofadr[roll]))
        self.two_sided = True
        self.damping = None  # the generalised damping matrix of the stepping (damping_matrix), none in the statics
        self.velocity = np.zeros(6)

    def release(self) -> None:
        """From the static state to the stepping: the released law."""
        self.two_sided = False

    def deck_points(self) -> list[tuple[float, float, int | None, np.ndarray | None]]:
        """Per tire (z [m], vertical velocity [m/s], body or None, world point) of the deck point under it."""
        raise NotImplementedError

    def road(self) -> tuple[np.ndarray, np.ndarray]:
        """(r, its rate) under each tire [m, m/s]."""
        raise NotImplementedError

    def state(self) -> tuple[np.ndarray, np.ndarray, list]:
        """(compressions [m], their rates [m/s], the deck points) of the tires at the current kinematics."""
        m, d = self.model, self.data
        points = self.deck_points()
        road, road_rate = self.road()
        heights, rates = [], []
        for (site, _, _), (z_deck, v_deck, _, _) in zip(self.tires, points):
            mujoco.mj_objectVelocity(m, d, mujoco.mjtObj.mjOBJ_SITE, site, self.velocity, 0)
            heights.append(d.site_xpos[site][2] - z_deck)
            rates.append(v_deck - self.velocity[5])
        roll, roll_rate = (0.0, 0.0) if self.roll is None else (d.qpos[self.roll[0]], d.qvel[self.roll[1]])
        return (road - np.array(heights) - self.offsets_m * roll, road_rate + np.array(rates) - self.offsets_m * roll_rate,
                points)

    def forces_N(self, state=None) -> np.ndarray:
        """Each tire's force [N], compression positive (the released law, or two-sided before release)."""
        compression, rate, _ = self.state() if state is None else state
        if self.two_sided:
            return self.stiffness * compression + self.damping_N_s_m * rate
        return released_tire_force(compression, rate, self.stiffness, self.damping_N_s_m, np.sign)

    def apply(self) -> np.ndarray:
        """The tire forces and the beam's mass-proportional damping (`damping`, generalised) into qfrc_applied (the
        state's kinematics computed); returns the tire forces."""
        d = self.data
        d.qfrc_applied[:] = 0.0 if self.damping is None else -(self.damping @ d.qvel)
        state = self.state()
        forces = self.forces_N(state)
        for (tire, wheel_body, _), (_, _, body, point), force in zip(self.tires, state[2], forces):
            mujoco.mj_applyFT(self.model, d, np.array([0.0, 0.0, force]), np.zeros(3), d.site_xpos[tire].copy(),
                              wheel_body, d.qfrc_applied)
            if body is not None and force:
                mujoco.mj_applyFT(self.model, d, np.array([0.0, 0.0, -force]), np.zeros(3), point, body,
                                  d.qfrc_applied)
        if self.roll is not None:  # an upward force at y_s turns the vehicle about +x by y_s F
            d.qfrc_applied[self.roll[1]] += self.offsets_m @ forces
        return forces


class DropDeckTires(DeckTires):
    """The drop's tires: each deck point a site on the body at its station (deck_mjcf._deck_sites); the obstacle of
    height h under the rear tires until the release."""

    def __init__(self, model, data, params, height_m: float):
        super().__init__(model, data, params)
        self.obstacle_m = height_m
        self.sites = [model.site(f"deck_{wheel}").id for wheel in DECK_WHEELS]

    def release(self) -> None:
        super().release()
        self.obstacle_m = 0.0

    def deck_points(self):
        m, d, points = self.model, self.data, []
        for site in self.sites:
            mujoco.mj_objectVelocity(m, d, mujoco.mjtObj.mjOBJ_SITE, site, self.velocity, 0)
            points.append((d.site_xpos[site][2], self.velocity[5], int(m.site_bodyid[site]), d.site_xpos[site].copy()))
        return points

    def road(self):
        return np.array([self.obstacle_m if axle == "rear" else 0.0 for *_, axle in self.tires]), np.zeros(len(self.tires))


class CrossingDeckTires(DeckTires):
    """The four tires of a crossing: each deck point moves with the truck, x_j(t) = x_rear(t) + its axle's offset,
    on its wheel line: on the span, the point of the slab's body that contains it (rigid between its hinges; its
    vertical velocity the total derivative, the material point's plus v times the body's slope, as the modal
    crossing's and Exudyn's); off it, the rigid approach (0). The road r(x) is the block's profile, its rate
    r'(x) v."""

    def __init__(self, model, data, params, crossing, layout):
        super().__init__(model, data, params)
        self.crossing, self.span_m = crossing, params.bridge.span_m
        self.stations_m = [float(x) for x in layout.stations_m]  # plain floats: looked up at every step
        deck = params.deck
        self.offsets_x_m = [crossing.axle_offsets_m(params)[axle] for *_, axle in self.tires]
        self.lines = []  # (slab, offset from its axis [m]) of each tire's wheel line
        for _, _, y in wheel_points(params).values():
            slab = deck.slab_at(y)
            self.lines.append((slab, y - deck.centres_y_m[slab]))
        mujoco.mj_kinematics(model, data)  # the bodies' frames at rest (the chains straight at qpos = 0)
        self.frames_x_m = {}
        for slab in range(deck.slab_count):
            for link in range(len(layout.lengths_m)):
                for half in ("lower", "upper"):
                    body = model.body(link_name(slab, link, half)).id
                    self.frames_x_m[(slab, link, half)] = (body, float(data.xpos[body][0]))
        self.jacobian = np.zeros((3, model.nv))

    def positions_m(self) -> list[float]:
        return [self.crossing.axle_x_m(self.data.time, offset) for offset in self.offsets_x_m]

    def deck_points(self):
        m, d, points = self.model, self.data, []
        for x, (slab, offset_y) in zip(self.positions_m(), self.lines):
            if not 0.0 < x < self.span_m:
                points.append((0.0, 0.0, None, None))
                continue
            link = min(bisect.bisect_right(self.stations_m, x) - 1, len(self.stations_m) - 2)  # the link over x
            middle = 0.5 * (self.stations_m[link] + self.stations_m[link + 1])
            body, frame_x = self.frames_x_m[(slab, link, "lower" if x < middle else "upper")]
            rotation = d.xmat[body].reshape(3, 3)
            point = d.xpos[body] + rotation @ np.array([x - frame_x, offset_y, 0.0])
            mujoco.mj_jac(m, d, self.jacobian, None, point, body)
            slope = rotation[2, 0] / rotation[0, 0]  # dz/dx along the body at the wheel line
            speed = 0.0 if self.two_sided else self.crossing.speed_m_s  # the static start is at rest
            points.append((point[2], self.jacobian[2] @ d.qvel + slope * speed, body, point))
        return points

    def road(self):
        if self.crossing.obstacle is None:
            return np.zeros(len(self.tires)), np.zeros(len(self.tires))
        pairs = [self.crossing.obstacle.height_slope(x) for x in self.positions_m()]
        return np.array([r for r, _ in pairs]), np.array([slope for _, slope in pairs]) * self.crossing.speed_m_s
