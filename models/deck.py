"""A deck of parallel slabs (or girders) side by side, each simply supported over the span, joined along
its edges: the [deck] table of a parameter file (models/README.md), or built from a slab-bridge file's
section (models/slab_bridge.py).

Coordinates: y across the deck from its edge at slab 1 [m]; slab i spans [y_(i-1), y_i] with its shear
centre at the middle. Each slab bends (deflection w, down positive) and twists (theta, positive when its
edge at larger y goes down): a point at y on slab i deflects w_i + (y - yc_i) theta_i (small angles).
Joints between neighbours (JOINTS): "hinged" carries vertical shear only (the edge deflections equal, the
hinged-slab method of Section 5); "rigid" also carries the transverse moment (the twists equal too: the
cross-section then moves as one rigid line).

The vehicle on the deck (VEHICLE_ROLL, a setting of every deck model): "rigid" in roll as the paper's half-car
(an axle's two tires on their wheel lines, the axle kept level: whatever roll moment the tires' forces make is
taken by nothing the model names); "free", the whole vehicle (body and axles, the suspensions rigid in roll) one
roll coordinate with the deck's vehicle_roll_inertia_kg_m2 about its centre line, on its tires alone (roll stiffness
k t^2 / 4 per axle). The paper gives no roll inertia: "free" needs the key, never a guess.
"""

import math
from dataclasses import dataclass

import numpy as np

from .errors import ParameterError

JOINTS = ("hinged", "rigid")
VEHICLE_ROLL = ("rigid", "free")
DECK_WHEELS = ("front_left", "front_right", "rear_left", "rear_right")  # left: the wheel line nearer slab 1
SLAB_KEYS = ("slab_widths_m", "slab_bending_stiffnesses_Nm2", "slab_torsional_stiffnesses_Nm2",
             "slab_masses_kg_m", "slab_polar_inertias_kg_m")


@dataclass(frozen=True)
class Deck:
    """Per slab: width b [m], bending stiffness EI [N m^2], torsional stiffness GJ [N m^2], mass m [kg/m] and
    polar mass moment I_p [kg m^2 / m] about its axis; the joint type; the vehicle's wheel lines (its centre
    line at y = vehicle_centre_y_m, the two wheels of each axle track_width_m apart)."""

    slab_widths_m: tuple[float, ...]
    slab_bending_stiffnesses_Nm2: tuple[float, ...]
    slab_torsional_stiffnesses_Nm2: tuple[float, ...]
    slab_masses_kg_m: tuple[float, ...]
    slab_polar_inertias_kg_m: tuple[float, ...]
    joint: str
    vehicle_centre_y_m: float
    track_width_m: float
    vehicle_roll_inertia_kg_m2: float | None = None  # the vehicle's roll mass moment about its centre line; optional

    def __post_init__(self):
        counts = {key: len(getattr(self, key)) for key in SLAB_KEYS}
        if len(set(counts.values())) != 1 or counts["slab_widths_m"] < 2:
            raise ParameterError(f"deck: {', '.join(f'{k} has {n}' for k, n in counts.items())} values: expected "
                                 "one per slab, the same number (at least 2) in every list")
        for key in SLAB_KEYS:
            values = getattr(self, key)
            if not all(isinstance(v, (int, float)) and math.isfinite(v) and v > 0 for v in values):
                raise ParameterError(f"deck.{key} = {list(values)}: expected finite numbers > 0")
        roll = self.vehicle_roll_inertia_kg_m2
        if roll is not None and not (isinstance(roll, (int, float)) and not isinstance(roll, bool)
                                     and math.isfinite(roll) and roll > 0):
            raise ParameterError(f"deck.vehicle_roll_inertia_kg_m2 = {roll!r}: expected a finite number > 0 [kg m^2] "
                                 "(or leave it out: the vehicle then rolls only in the 'free' setting, which needs it)")
        if self.joint not in JOINTS:
            raise ParameterError(f"deck.joint = {self.joint!r}: expected one of {', '.join(JOINTS)}")
        for y in self.wheel_lines_y_m:
            if not 0.0 <= y <= self.width_m:
                raise ParameterError(
                    f"deck.vehicle_centre_y_m = {self.vehicle_centre_y_m} m with deck.track_width_m = "
                    f"{self.track_width_m} m puts a wheel line at y = {y:.6g} m: expected on the deck [0, "
                    f"{self.width_m:.6g}] m")

    @property
    def slab_count(self) -> int:
        return len(self.slab_widths_m)

    @property
    def width_m(self) -> float:
        return float(sum(self.slab_widths_m))

    @property
    def edges_y_m(self) -> tuple[float, ...]:
        """y of the slab edges, 0 .. the deck's width (slab i between edges i-1 and i)."""
        edges = [0.0]
        for width in self.slab_widths_m:
            edges.append(edges[-1] + width)
        return tuple(edges)

    @property
    def centres_y_m(self) -> tuple[float, ...]:
        edges = self.edges_y_m
        return tuple((a + b) / 2.0 for a, b in zip(edges, edges[1:]))

    @property
    def wheel_lines_y_m(self) -> tuple[float, float]:
        """(y of the wheel line nearer slab 1, y of the other)."""
        half = self.track_width_m / 2.0
        return self.vehicle_centre_y_m - half, self.vehicle_centre_y_m + half

    def slab_at(self, y_m: float) -> int:
        """The 0-based slab under y (a wheel on a joint line: the slab at smaller y; the hinged joint makes
        both give the same deflection there)."""
        for index, right in enumerate(self.edges_y_m[1:]):
            if y_m <= right + 1e-12:
                return index
        raise ParameterError(f"y = {y_m} m: expected on the deck [0, {self.width_m}] m")

    def beam_frequency_rad_s(self, span_m: float) -> float:
        """omega_1 = (pi / l)^2 sqrt(sum EI / sum m) [rad/s]: the deck's first bending frequency as one beam (its
        first mode for identical slabs), the reference of every deck model's damping law (a ratio zeta there)."""
        return (math.pi / span_m) ** 2 * math.sqrt(self.total_bending_stiffness_Nm2 / self.total_mass_kg_m)

    @property
    def total_bending_stiffness_Nm2(self) -> float:
        return float(sum(self.slab_bending_stiffnesses_Nm2))

    @property
    def total_mass_kg_m(self) -> float:
        return float(sum(self.slab_masses_kg_m))


def roll_inertia_kg_m2(model: str, params, vehicle_roll: str) -> float | None:
    """The vehicle's roll inertia [kg m^2] for the setting vehicle_roll (VEHICLE_ROLL): None when rigid; "free"
    without deck.vehicle_roll_inertia_kg_m2 is a ValueError naming the key (the paper gives none)."""
    if vehicle_roll not in VEHICLE_ROLL:
        raise ValueError(f"vehicle_roll = {vehicle_roll!r}: expected one of {VEHICLE_ROLL}")
    if vehicle_roll == "rigid":
        return None
    inertia = params.deck.vehicle_roll_inertia_kg_m2
    if inertia is None:
        raise ValueError(f"{model}: vehicle_roll = 'free' needs deck.vehicle_roll_inertia_kg_m2 (the vehicle's roll "
                         f"mass moment about its centre line [kg m^2]), which {params.name} does not give")
    return inertia


def wheel_points(params) -> dict:
    """{wheel of DECK_WHEELS: (axle, x [m], y across the deck [m])} of the vehicle standing on params.deck's wheel
    lines (rigid in roll: an axle's two tires on its wheel lines)."""
    left, right = params.deck.wheel_lines_y_m
    front, rear = params.front_axle_x_m, params.rear_axle_x_m
    return {"front_left": ("front", front, left), "front_right": ("front", front, right),
            "rear_left": ("rear", rear, left), "rear_right": ("rear", rear, right)}


def wheel_tires(params) -> dict:
    """{wheel of DECK_WHEELS: (stiffness [N/m], damping [N s/m], lever [m])} of every 3D model's tires: each axle's
    tire split onto its two wheel lines, half its stiffness and damping each; the lever y_j - y_c, the wheel line's
    offset from the vehicle's centre line (-t/2 on the left, +t/2 on the right: the roll's arm)."""
    v, centre = params.vehicle, params.deck.vehicle_centre_y_m
    axles = {"front": (v.front_tire_stiffness_N_m, v.front_tire_damping_N_s_m),
             "rear": (v.rear_tire_stiffness_N_m, v.rear_tire_damping_N_s_m)}
    return {wheel: (axles[axle][0] / 2.0, axles[axle][1] / 2.0, y - centre)
            for wheel, (axle, _, y) in wheel_points(params).items()}


def axle_histories(wheel_forces_N, wheel_compressions_m) -> tuple[dict, dict]:
    """({axle: force}, {axle: compression}) of the shared Response from DECK_WHEELS' histories (wheel, time): an
    axle's force the sum of its two tires', its compression their mean."""
    forces, compressions = np.asarray(wheel_forces_N, float), np.asarray(wheel_compressions_m, float)
    return ({"front": forces[0] + forces[1], "rear": forces[2] + forces[3]},
            {"front": compressions[:2].mean(axis=0), "rear": compressions[2:].mean(axis=0)})


@dataclass(frozen=True)
class SlabHistories:
    """A deck model's mid-span outputs of every slab: deflection [m, down] and sagging moment [N m], arrays
    (time, slab); their peaks (refined where the model can); the governing slab (0-based: the largest peak
    moment); each wheel's peak force [N] (front left, front right, rear left, rear right)."""

    deflection_m: np.ndarray
    moment_Nm: np.ndarray
    peak_deflections_m: tuple[float, ...]
    peak_moments_Nm: tuple[float, ...]
    governing: int
    peak_wheel_forces_N: tuple[float, ...]

    @classmethod
    def of(cls, deflection_m, moment_Nm, wheel_forces_N, peak_deflections_m=None, peak_moments_Nm=None):
        """From the histories (time, slab) and the wheels' forces (wheel, time); the peaks the samples' maxima
        unless given (refined); the governing slab the one of the largest peak moment."""
        deflection, moment = np.asarray(deflection_m, float), np.asarray(moment_Nm, float)
        deflections = deflection.max(axis=0) if peak_deflections_m is None else np.asarray(peak_deflections_m)
        moments = moment.max(axis=0) if peak_moments_Nm is None else np.asarray(peak_moments_Nm)
        return cls(deflection, moment, tuple(float(v) for v in deflections), tuple(float(v) for v in moments),
                   int(np.argmax(moments)), tuple(float(f) for f in np.max(wheel_forces_N, axis=1)))

    def columns(self) -> dict:
        """{"slab{i}_midspan_deflection_m": samples, "slab{i}_midspan_moment_Nm": samples} (1-based i)."""
        columns = {}
        for i in range(self.deflection_m.shape[1]):
            columns[f"slab{i + 1}_midspan_deflection_m"] = self.deflection_m[:, i]
            columns[f"slab{i + 1}_midspan_moment_Nm"] = self.moment_Nm[:, i]
        return columns

    def summary(self) -> dict:
        return {"peak_midspan_deflections_m": list(self.peak_deflections_m),
                "peak_midspan_moments_Nm": list(self.peak_moments_Nm), "governing_slab": self.governing + 1,
                "peak_wheel_forces_N": list(self.peak_wheel_forces_N)}
