"""Named readings: explicit choices where the paper is inconsistent or silent.

A Reading fixes one option for each choice below. Two presets:
- "paper": the equations exactly as printed (the default);
- "consistent": the printed inconsistencies corrected.
Any single choice can be changed on top of a preset, e.g.
"consistent,eq16_impact=vehicle_at_rest".
"""

from dataclasses import dataclass, fields, replace


@dataclass(frozen=True)
class Choice:
    """One place where the paper needs a reading, and the options offered."""

    name: str
    equation: str
    issue: str
    options: dict[str, str]


CHOICES = (
    Choice(
        "eq9_pitch_inertia", "Eq. 9",
        "Inertia of the vehicle rotating about the front wheel is printed as I_b + m_t2 a^2; "
        "the body's parallel-axis term m_b r_1^2 is missing (audit point 1).",
        {"as_printed": "I_f = I_b + m_t2 a^2",
         "parallel_axis": "I_f = I_b + m_b r_1^2 + m_t2 a^2"},
    ),
    Choice(
        "eq10_body_lever", "Eq. 10",
        "Eq. 9 and Eq. 2 put the body's mass centre at r_1 from the front wheel; Eq. 10 "
        "uses r_2 (audit point 2).",
        {"as_printed": "p0 = (m_b r_2 + m_t2 a) omega",
         "r1": "p0 = (m_b r_1 + m_t2 a) omega"},
    ),
    Choice(
        "eq16_pitch_momentum", "Eq. 16",
        "Eq. 16 adds the angular momentum I_b dtheta/dt to linear momenta (audit point 3).",
        {"included": "p1 = phi [p0 - (sum of m v) - I_b dtheta/dt]",
         "excluded": "p1 = phi [p0 - (sum of m v)]"},
    ),
    Choice(
        "eq16_impact", "Eq. 16 with Eqs. 6-7",
        "Eq. 16 leaves four vehicle velocities unknown (audit point 4).",
        {"plastic": "no damper force at t = 0: each wheel moves with the deck below it, "
                    "the body rigidly with the wheels (perfectly plastic impact)",
         "vehicle_at_rest": "the vehicle is at rest after impact: p1 = phi p0"},
    ),
    Choice(
        "eq13_distribution", "Eqs. 12-15",
        "Eq. 13 spreads the girder's momentum uniformly over the span, supports included "
        "(audit point 5); the paper names this as the cause of its 9 % gap to the FEM.",
        {"uniform": "m dy/dt(x, 0) = p1 / l (Eq. 13 as printed)",
         "point_at_rear_axle": "the impulse p1 acts at the rear axle: dq_n/dt(0) = p1 phi_n(c) / s_n "
                               "(needs eq16_impact=vehicle_at_rest)"},
    ),
    Choice(
        "eq16_deck_velocity", "Eq. 16 with Eqs. 13 and 3",
        "Under the plastic reading each wheel takes the deck's velocity at t = 0; Eq. 13 "
        "gives it as p1 / (m l) everywhere, while the truncated series (Eq. 3) gives a "
        "value that converges only as 1/n at a point.",
        {"eq13_uniform": "wheel velocity p1 / (m l) (Eq. 13 exactly)",
         "modal_series": "wheel velocity sum_n phi_n(x) dq_n(0) (Eq. 15 summed to n modes)"},
    ),
    Choice(
        "eq5_damping", "Eqs. 4-5",
        "Eq. 4 damps every mode with the same 2 beta (beta = C / 2m, mass-proportional); "
        "the paper gives a damping ratio, not beta (audit point 7 keeps its value 0.2).",
        {"mass_proportional": "beta = zeta omega_1: mode n has damping ratio zeta omega_1 / omega_n",
         "uniform_modal": "every mode has damping ratio zeta (2 zeta omega_n s_n)"},
    ),
)
CHOICES_BY_NAME = {choice.name: choice for choice in CHOICES}


@dataclass(frozen=True)
class Reading:
    """One option per Choice; the name says how it was built."""

    name: str
    eq9_pitch_inertia: str = "as_printed"
    eq10_body_lever: str = "as_printed"
    eq16_pitch_momentum: str = "included"
    eq16_impact: str = "plastic"
    eq13_distribution: str = "uniform"
    eq16_deck_velocity: str = "eq13_uniform"
    eq5_damping: str = "mass_proportional"

    def __post_init__(self):
        for choice in CHOICES:
            option = getattr(self, choice.name)
            if option not in choice.options:
                raise ValueError(
                    f"reading {self.name!r}: {choice.name} = {option!r}; expected one of {sorted(choice.options)}"
                )
        if self.eq13_distribution == "point_at_rear_axle" and self.eq16_impact == "plastic":
            raise ValueError(
                f"reading {self.name!r}: eq13_distribution = point_at_rear_axle needs eq16_impact = vehicle_at_rest "
                "(a wheel moving with a point-loaded deck has no finite modal velocity)"
            )

    def choices(self) -> dict[str, str]:
        return {f.name: getattr(self, f.name) for f in fields(self) if f.name != "name"}


PRESETS = {
    "paper": Reading("paper"),
    "consistent": Reading(
        "consistent", eq9_pitch_inertia="parallel_axis", eq10_body_lever="r1",
        eq16_pitch_momentum="excluded",
    ),
}
DEFAULT_READING = "paper"


def reading(spec: "str | Reading" = DEFAULT_READING) -> Reading:
    """Build a Reading from "preset[,choice=option...]" (or return a Reading as is)."""
    if isinstance(spec, Reading):
        return spec
    preset_name, *changes = [part.strip() for part in spec.split(",")]
    if preset_name not in PRESETS:
        raise ValueError(f"reading {spec!r}: unknown preset {preset_name!r}; expected one of {sorted(PRESETS)}")
    result = PRESETS[preset_name]
    for change in changes:
        name, _, option = change.partition("=")
        if name not in CHOICES_BY_NAME:
            raise ValueError(f"reading {spec!r}: unknown choice {name!r}; expected one of {sorted(CHOICES_BY_NAME)}")
        result = replace(result, **{name: option})
    return replace(result, name=spec)
