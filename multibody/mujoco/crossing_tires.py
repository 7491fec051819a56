"""The crossing's tires as a law: compression-only spring-dampers from each wheel to the road under it.

The road under a wheel at x is the deck point there (the chain's link that contains x, rigid
between its hinges; the approach slabs off the span are rigid and level) plus the
obstacle's profile r(x). With the wheel's slide q (up positive, 0 where the undeformed tire
touches the level deck):

    compression d = z_deck(x) + r(x) - q,   rate d' = v_z,deck(x) + (z_deck,x + r'(x)) dx/dt - q',
    F = k_a d + c_a d'  while d > 0 and F > 0, else 0 (the damper never pulls),

v_z,deck the link's material point's vertical velocity and z_deck,x its slope (the rate the total
derivative, as the modal model's and Exudyn's follower's), F up on the wheel and down on the link at x. The law is
MuJoCo's (process-wide) control callback while the crossing runs (crossing.py installs it and
restores the previous one), so every forward evaluation (each step, the static Newton, the
stability check's finite differences) sees it, with the kinematics of its own state. A
MovingForce verification load is the same point force with F constant. As in the Exudyn
crossing and the modal model, the tire is massless and the profile is a function: nothing
of the road's shape is geometry, so a block of any length, on any links or on the approach
slab, is the same road to all three models.
"""

import bisect

from models.scenario import MovingForce

from .mjcf import body_name


class TireLaw:
    """The tires of one crossing model (crossing.CrossingModel): installed as MuJoCo's control callback.

    Written for speed (it runs at every step): plain floats, the wheel's force straight into its slide's
    generalized force, the deck's as a Cartesian force and torque at the link's mass centre (xfrc_applied,
    which MuJoCo maps to the joints in C)."""

    def __init__(self, model):
        m = model.model
        crossing, params = model.crossing, model.params
        self.span_m = params.bridge.span_m
        self.stations = [float(x) for x in model.layout.stations_m]
        self.links = [m.body(body_name(j)).id for j in range(len(self.stations) - 1)]
        self.roots = [int(m.body_rootid[link]) for link in self.links]
        self.carriage_q, self.carriage_v = model.carriage.qposadr[0], model.carriage.dofadr[0]
        self.start_m = crossing.rear_axle_start_m  # the carriage's slide is its travel from there
        self.obstacle = crossing.obstacle
        self.point_force_N = crossing.load.force_N if isinstance(crossing.load, MovingForce) else None
        self.tires = []  # (name, offset from the rear axle, wheel q index, wheel dof, k, c)
        for name, offset in crossing.axle_offsets_m(params).items():
            if self.point_force_N is not None:
                self.tires.append((name, offset, None, None, 0.0, 0.0))
                continue
            joint = m.joint(f"{name}_wheel_z")
            k, c = model.tire_stiffness_damping(name)
            self.tires.append((name, offset, joint.qposadr[0], joint.dofadr[0], k, c))
        self.forces_N = {name: 0.0 for name, *_ in self.tires}
        self.compressions_m = {name: 0.0 for name, *_ in self.tires}
        self.loaded = {name: None for name, *_ in self.tires}  # the link each tire pushed at the last call

    def road(self, d, x_m: float) -> tuple[float, float, float, int | None, float, float]:
        """(z of the deck at x [m], its material point's vertical velocity [m/s], the link's slope dz/dx, the link
        body under x (None off the span), and the point's x and z offsets from that link's mass centre [m])."""
        if not 0.0 < x_m < self.span_m:
            return 0.0, 0.0, 0.0, None, 0.0, 0.0
        j = min(bisect.bisect_right(self.stations, x_m) - 1, len(self.links) - 1)
        body, root = self.links[j], self.roots[j]
        u = x_m - self.stations[j + 1]            # along the link, in its frame (origin at its far hinge)
        ox, oy, oz = d.xpos[body].tolist()
        cos_pitch, sin_pitch = float(d.xmat[body, 0]), float(d.xmat[body, 6])
        cx, _, cz = d.xipos[body].tolist()
        px, pz = ox + cos_pitch * u, oz + sin_pitch * u
        omega_x, omega_y, _, _, _, v_z = d.cvel[body].tolist()  # [omega, v] at the subtree centre of the root
        rx, ry, _ = d.subtree_com[root].tolist()
        vz = v_z + omega_x * (oy - ry) - omega_y * (px - rx)
        return pz, vz, sin_pitch / cos_pitch, body, px - cx, pz - cz

    def __call__(self, m, d) -> None:
        wrenches = d.xfrc_applied
        for name, link in self.loaded.items():
            if link is not None:
                wrenches[link] = 0.0
                self.loaded[name] = None
        qpos, qvel = d.qpos, d.qvel
        x_carriage, v_carriage = self.start_m + float(qpos[self.carriage_q]), float(qvel[self.carriage_v])
        for name, offset, q, dof, k, c in self.tires:
            x = x_carriage + offset
            z_deck, v_deck, deck_slope, body, arm_x, arm_z = self.road(d, x)
            if self.point_force_N is not None:
                force = self.point_force_N
            else:
                r, slope = self.obstacle.height_slope(x) if self.obstacle is not None else (0.0, 0.0)
                compression = z_deck + r - float(qpos[q])
                force = k * compression + c * (v_deck + (deck_slope + slope) * v_carriage - float(qvel[dof]))
                force = force if compression > 0.0 and force > 0.0 else 0.0
                self.compressions_m[name] = compression
                d.qfrc_applied[dof] = force       # up on the wheel: its slide is vertical
            self.forces_N[name] = force
            if body is not None and force:
                wrench = wrenches[body]           # (-F e_z) at the point: force and its moment about the centre
                wrench[2] -= force
                wrench[4] += force * arm_x        # torque_y = arm_z F_x - arm_x F_z, F_z = -force
                self.loaded[name] = body
