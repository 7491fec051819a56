"""The keys a parameter file may hold, with what each value must be.

Every key carries its SI unit in its name. A *kind* says which values are
admissible; the loader checks each value against its kind and names the file,
the key, the value and the expectation when it fails.
"""

from dataclasses import dataclass

POSITIVE = "positive"          # > 0 (masses, stiffnesses, lengths)
NON_NEGATIVE = "non-negative"  # >= 0 (damping coefficients, heights)
RATIO = "ratio"                # 0 <= value < 1 (damping ratio)
SHARE = "share"                # 0 < value <= 1 (distribution coefficient phi)
ABOVE_ONE = "above one"        # > 1 (a multiple of a static value)
CHOICE = "choice"              # one of the key's choices (a word, not a number)

EXPECTED = {
    POSITIVE: "a finite number > 0",
    NON_NEGATIVE: "a finite number >= 0",
    RATIO: "a finite number in [0, 1)",
    SHARE: "a finite number in (0, 1]",
    ABOVE_ONE: "a finite number > 1",
    CHOICE: "one of the key's choices",
}


@dataclass(frozen=True)
class Key:
    """One admissible key: its section, name, kind, and whether it may be absent."""

    section: str
    name: str
    kind: str
    meaning: str
    optional: bool = False
    is_list: bool = False
    default: float | None = None  # used when an optional key is absent
    choices: tuple[str, ...] = ()  # the admissible words of a CHOICE key


    @property
    def path(self) -> str:
        return f"{self.section}.{self.name}"


KEYS = (
    Key("bridge", "span_m", POSITIVE, "span l of the simply supported girder"),
    Key("bridge", "second_moment_of_area_m4", POSITIVE, "I of the girder section"),
    Key("bridge", "youngs_modulus_Pa", POSITIVE, "E of the girder material"),
    Key("bridge", "density_kg_m3", POSITIVE, "material density"),
    Key("bridge", "cross_section_area_m2", POSITIVE, "A; m = density * A"),
    Key("bridge", "damping_ratio", RATIO, "damping ratio of the first bending mode"),
    Key("bridge", "distribution_coefficient", SHARE,
        "phi: share of the axle loads carried by the girder"),
    Key("bridge", "design_moment_Nm", POSITIVE,
        "design bending moment at mid-span (Eq. 18)", optional=True),
    Key("bridge", "design_moment_envelope", CHOICE,
        "how the design moment varies along the span (models/span.py)", optional=True,
        choices=("midspan", "constant", "parabolic", "table")),
    Key("bridge", "design_moment_envelope_x_m", NON_NEGATIVE,
        "stations of the design-moment table, increasing, within [0, l]", optional=True, is_list=True),
    Key("bridge", "design_moment_envelope_Nm", POSITIVE,
        "design moments at those stations (vehicle-induced, as Eq. 18)", optional=True, is_list=True),
    Key("bridge", "bottom_fibre_distance_m", POSITIVE,
        "distance from the neutral axis to the bottom fibre (for the mid-span strain sensor)", optional=True),
    Key("vehicle", "front_wheel_mass_kg", POSITIVE, "m_t1"),
    Key("vehicle", "rear_wheel_mass_kg", POSITIVE, "m_t2"),
    Key("vehicle", "body_mass_kg", POSITIVE, "m_b"),
    Key("vehicle", "body_pitch_inertia_kg_m2", POSITIVE, "I_b about the body's mass centre"),
    Key("vehicle", "front_tire_stiffness_N_m", POSITIVE, "k_a1"),
    Key("vehicle", "rear_tire_stiffness_N_m", POSITIVE, "k_a2"),
    Key("vehicle", "front_tire_damping_N_s_m", NON_NEGATIVE, "c_a1"),
    Key("vehicle", "rear_tire_damping_N_s_m", NON_NEGATIVE, "c_a2"),
    Key("vehicle", "front_suspension_stiffness_N_m", POSITIVE, "k_t1"),
    Key("vehicle", "rear_suspension_stiffness_N_m", POSITIVE, "k_t2"),
    Key("vehicle", "front_suspension_damping_N_s_m", NON_NEGATIVE, "c_t1"),
    Key("vehicle", "rear_suspension_damping_N_s_m", NON_NEGATIVE, "c_t2"),
    Key("vehicle", "front_axle_to_body_centre_m", POSITIVE, "r_1"),
    Key("vehicle", "rear_axle_to_body_centre_m", POSITIVE, "r_2"),
    Key("vehicle", "axle_spacing_m", POSITIVE, "a; must equal r_1 + r_2"),
    Key("vehicle", "tire_linear_force_ratio_max", ABOVE_ONE,
        "peak tire force / static tire load beyond which the linear tire is flagged as outside its range",
        optional=True, default=3.0),
    Key("vehicle", "tire_linear_compression_ratio_max", ABOVE_ONE,
        "peak tire compression / static compression beyond which the linear tire is flagged as outside its range",
        optional=True, default=3.0),
    Key("test", "rear_axle_position_m", NON_NEGATIVE, "c: rear axle (obstacle) from the pin"),
    Key("test", "bump_heights_m", NON_NEGATIVE, "obstacle heights h to run", is_list=True),
    Key("test", "gravity_m_s2", POSITIVE, "gravitational acceleration g"),
    Key("test", "obstacle_up_ramp_m", POSITIVE,
        "crossing: length of the block's ramp up to the height h (its drop edge stands at c)", optional=True),
    Key("test", "obstacle_top_m", NON_NEGATIVE, "crossing: length of the block's level top", optional=True),
    Key("test", "obstacle_down_ramp_m", NON_NEGATIVE,
        "crossing: length of the block's ramp down from its edge (0: a vertical drop edge, the paper's drop)",
        optional=True),
    Key("test", "crossing_speeds_m_s", POSITIVE, "crossing: the truck's speeds to run", optional=True, is_list=True),
    Key("deck", "slab_widths_m", POSITIVE, "deck: each slab's width b, from the deck edge at slab 1", optional=True,
        is_list=True),
    Key("deck", "slab_bending_stiffnesses_Nm2", POSITIVE, "deck: each slab's bending stiffness EI", optional=True,
        is_list=True),
    Key("deck", "slab_torsional_stiffnesses_Nm2", POSITIVE, "deck: each slab's torsional stiffness G I_T",
        optional=True, is_list=True),
    Key("deck", "slab_masses_kg_m", POSITIVE, "deck: each slab's mass per length", optional=True, is_list=True),
    Key("deck", "slab_polar_inertias_kg_m", POSITIVE,
        "deck: each slab's polar mass moment per length about its axis [kg m^2/m]", optional=True, is_list=True),
    Key("deck", "joint", CHOICE, "deck: the joints between neighbouring slabs (models/deck.py)", optional=True,
        choices=("hinged", "rigid")),
    Key("deck", "vehicle_centre_y_m", NON_NEGATIVE, "deck: the vehicle's centre line from the deck edge at slab 1",
        optional=True),
    Key("deck", "track_width_m", POSITIVE, "deck: the distance between an axle's two wheel lines", optional=True),
    Key("deck", "vehicle_roll_inertia_kg_m2", POSITIVE, "deck: the vehicle's roll mass moment about its centre line "
        "(only the deck models' vehicle_roll = 'free' uses it; a deck needs it not)", optional=True),
)
DECK_OPTIONAL = ("vehicle_roll_inertia_kg_m2",)  # a [deck] is complete without these

KEYS_BY_PATH = {key.path: key for key in KEYS}
SECTIONS = tuple(dict.fromkeys(key.section for key in KEYS))
