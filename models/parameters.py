"""Typed, immutable parameter objects shared by every model (SI units).

Geometry: x runs along the span from the pin (x = 0) to the roller (x = l).
The rear axle stands at x = c, the front axle at x = c + a.
"""

import dataclasses
import math
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Mapping

from .checks import check_geometry, checked_value
from .deck import Deck
from .errors import ParameterError
from .reference import Reference
from .schema import KEYS_BY_PATH


@dataclass(frozen=True)
class Bridge:
    """One simply supported Euler-Bernoulli girder."""

    span_m: float
    second_moment_of_area_m4: float
    youngs_modulus_Pa: float
    density_kg_m3: float
    cross_section_area_m2: float
    damping_ratio: float
    distribution_coefficient: float
    design_moment_Nm: float | None = None
    design_moment_envelope: str | None = None             # models/span.py: None = from what is given
    design_moment_envelope_x_m: tuple[float, ...] | None = None
    design_moment_envelope_Nm: tuple[float, ...] | None = None
    bottom_fibre_distance_m: float | None = None

    @property
    def bending_stiffness_Nm2(self) -> float:
        """EI [N m^2]."""
        return self.youngs_modulus_Pa * self.second_moment_of_area_m4

    @property
    def mass_per_length_kg_m(self) -> float:
        """m = density * A [kg/m]."""
        return self.density_kg_m3 * self.cross_section_area_m2

    def natural_frequency_rad_s(self, mode: int) -> float:
        """omega_n = (n pi / l)^2 sqrt(EI / m) [rad/s]."""
        wavenumber = mode * math.pi / self.span_m
        return wavenumber**2 * math.sqrt(self.bending_stiffness_Nm2 / self.mass_per_length_kg_m)


@dataclass(frozen=True)
class Vehicle:
    """The 4-DOF planar half-car (Section 3.1, Fig. 2)."""

    front_wheel_mass_kg: float
    rear_wheel_mass_kg: float
    body_mass_kg: float
    body_pitch_inertia_kg_m2: float
    front_tire_stiffness_N_m: float
    rear_tire_stiffness_N_m: float
    front_tire_damping_N_s_m: float
    rear_tire_damping_N_s_m: float
    front_suspension_stiffness_N_m: float
    rear_suspension_stiffness_N_m: float
    front_suspension_damping_N_s_m: float
    rear_suspension_damping_N_s_m: float
    front_axle_to_body_centre_m: float
    rear_axle_to_body_centre_m: float
    axle_spacing_m: float
    tire_linear_force_ratio_max: float
    tire_linear_compression_ratio_max: float

    @property
    def total_mass_kg(self) -> float:
        return self.front_wheel_mass_kg + self.rear_wheel_mass_kg + self.body_mass_kg

    def static_axle_loads_N(self, gravity_m_s2: float) -> tuple[float, float]:
        """(front, rear) static tire loads by the lever rule, compression positive.

        The body's weight splits as r_2 / a to the front axle and r_1 / a to the rear.
        """
        body_weight = self.body_mass_kg * gravity_m_s2
        share_front = self.rear_axle_to_body_centre_m / self.axle_spacing_m
        front = self.front_wheel_mass_kg * gravity_m_s2 + body_weight * share_front
        rear = self.rear_wheel_mass_kg * gravity_m_s2 + body_weight * (1.0 - share_front)
        return front, rear


@dataclass(frozen=True)
class BumpTest:
    """Where the obstacle stands and which heights to run."""

    rear_axle_position_m: float
    bump_heights_m: tuple[float, ...]
    gravity_m_s2: float
    obstacle_up_ramp_m: float | None = None      # the crossing's block (models/README.md): None = not given
    obstacle_top_m: float | None = None
    obstacle_down_ramp_m: float | None = None
    crossing_speeds_m_s: tuple[float, ...] | None = None


@dataclass(frozen=True)
class ParameterSet:
    """A bridge, a vehicle and a test, with the source of every value.

    `sources` maps "section.key" to where the value came from (a paper section,
    an assumption, or "--set" for a command-line override).
    """

    name: str
    bridge: Bridge
    vehicle: Vehicle
    test: BumpTest
    sources: Mapping[str, str] = field(default_factory=dict)
    citation: str = ""
    notes: tuple[str, ...] = ()
    reference: Reference = Reference()  # what the source claims about this case
    files: tuple[tuple[str, str], ...] = ()  # (path, sha256) of the file and every file it is based on
    deck: Deck | None = None  # the slabs side by side ([deck], models/deck.py): None = a single girder

    def __post_init__(self):
        object.__setattr__(self, "sources", MappingProxyType(dict(self.sources)))

    def __reduce__(self):
        """Picklable (for worker processes) although `sources` is a read-only mapping."""
        return (ParameterSet, (self.name, self.bridge, self.vehicle, self.test, dict(self.sources), self.citation,
                               self.notes, self.reference, self.files, self.deck))

    @property
    def rear_axle_x_m(self) -> float:
        return self.test.rear_axle_position_m

    @property
    def front_axle_x_m(self) -> float:
        return self.test.rear_axle_position_m + self.vehicle.axle_spacing_m

    def static_axle_loads_N(self) -> tuple[float, float]:
        """(front, rear) static tire loads of the whole vehicle [N]."""
        return self.vehicle.static_axle_loads_N(self.test.gravity_m_s2)

    def static_tire_compressions_m(self) -> tuple[float, float]:
        """(front, rear) static tire compressions W_i / k_ai [m]."""
        front, rear = self.static_axle_loads_N()
        v = self.vehicle
        return front / v.front_tire_stiffness_N_m, rear / v.rear_tire_stiffness_N_m

    def check_bump_height(self, height_m) -> float:
        """h as a float, or a ParameterError: finite, >= 0 and below the axle spacing a.

        The rear axle on the obstacle is h above the front axle's level; at h >= a the
        vehicle would stand on its tail (the pitch sin(theta) = h / a has no solution).
        """
        a = self.vehicle.axle_spacing_m
        if isinstance(height_m, bool) or not isinstance(height_m, (int, float)) or not math.isfinite(height_m) \
                or not 0 <= height_m < a:
            raise ParameterError(f"bump height h = {height_m!r} m: expected a finite number in [0, {a}) m "
                                 f"(0 up to the axle spacing vehicle.axle_spacing_m = {a} m)")
        return float(height_m)

    def with_values(self, values: Mapping[str, object], source: str = "varied by the study") -> "ParameterSet":
        """This set with some "section.key" values replaced, each checked against its key's kind (models/schema.py:
        None only for an optional key) and the changed set against the geometry, as a file's; their source
        becomes `source`. A ParameterError names the first bad one."""
        sections = {}
        for key_path, value in values.items():
            key = KEYS_BY_PATH.get(key_path)
            if key is None:
                raise ParameterError(f"{key_path}: expected a parameter key of models/README.md")
            checked = None if value is None and key.optional else checked_value(
                key, list(value) if isinstance(value, tuple) else value, "with_values")
            section, name = key_path.split(".")
            sections.setdefault(section, {})[name] = checked
        if "deck" in sections and self.deck is None:
            raise ParameterError(f"{', '.join(k for k in values if k.startswith('deck.'))}: this parameter set has no "
                                 "[deck] to change (give the whole deck: with_deck)")
        replaced = {section: dataclasses.replace(getattr(self, section), **changes) for section, changes in sections.items()}
        changed = dataclasses.replace(self, **replaced, sources=dict(self.sources) | {k: source for k in values})
        origins = {key_path: "with_values" if key_path in values else "the parameter set" for key_path in KEYS_BY_PATH}
        check_geometry(origins, changed.bridge, changed.vehicle, changed.test)
        return changed

    def with_deck(self, deck: Deck | None, source: str) -> "ParameterSet":
        """This set with its deck replaced (None: a single girder again); every deck value's source `source`."""
        sources = {k: v for k, v in self.sources.items() if not k.startswith("deck.")}
        if deck is not None:
            sources |= {f"deck.{name}": source for name in deck.__dataclass_fields__}
        return dataclasses.replace(self, deck=deck, sources=sources)

    def values(self) -> dict[str, float | tuple | None]:
        """Flat "section.key" -> value mapping, in schema order."""
        flat = {}
        for section in ("bridge", "vehicle", "test") + (("deck",) if self.deck is not None else ()):
            obj = getattr(self, section)
            for name in obj.__dataclass_fields__:
                flat[f"{section}.{name}"] = getattr(obj, name)
        return flat
