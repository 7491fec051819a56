"""Named readings: explicit choices where the paper is inconsistent or silent.

A Reading fixes one option for each choice below. Three presets:
- "paper": the equations exactly as printed (the default);
- "consistent": the printed inconsistencies corrected (Eqs. 9, 10, 16);
- "mechanics": the paper's modal framework done as correct mechanics, with no
  momentum assumption: stage I integrated as the coupled system falling from the
  static state on the obstacle, no impulse at landing (the tire is a spring), both
  tires compression-only in stage III (lift-off and re-landing located exactly),
  moments and deflections by the mode-acceleration method.
Any single choice can be changed on top of a preset, e.g.
"consistent,eq16_impact=vehicle_at_rest" (the one reading syntax of every tool).
"""

from dataclasses import dataclass, fields, replace


@dataclass(frozen=True)
class Choice:
    """One place where the paper needs a reading, and the options offered."""

    name: str
    equation: str
    issue: str
    options: dict[str, str]
    requires: dict = None  # option -> {other choice: the option it needs}

    def needs(self, option: str) -> dict[str, str]:
        return (self.requires or {}).get(option, {})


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
         "vehicle_at_rest": "the vehicle is at rest after impact: p1 = phi p0",
         "continuous": "no impulse at landing (a spring passes no finite impulse): the vehicle keeps its "
                       "stage I velocities, the deck is at rest, p1 = 0"},
    ),
    Choice(
        "eq13_distribution", "Eqs. 12-15",
        "Eq. 13 spreads the girder's momentum uniformly over the span, supports included "
        "(audit point 5); the paper names this as the cause of its 9 % gap to the FEM.",
        {"uniform": "m dy/dt(x, 0) = p1 / l (Eq. 13 as printed)",
         "point_at_rear_axle": "the impulse p1 acts at the rear axle: dq_n/dt(0) = p1 phi_n(c) / s_n "
                               "(needs eq16_impact=vehicle_at_rest: a wheel moving with a point-loaded deck has "
                               "no finite modal velocity)"},
        requires={"point_at_rear_axle": {"eq16_impact": "vehicle_at_rest"}},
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
        "stage1", "Eqs. 9-11",
        "Stage I rotates the vehicle rigidly about the front wheel, ignoring the suspensions and "
        "the bridge's rebound as the obstacle's load is removed (audit point 13).",
        {"rigid_rotation": "Eqs. 9-11: 1/2 I_f omega^2 = released potential energy; stage III starts at the "
                           "static equilibrium (u = 0) with the stage II velocities",
         "coupled_fall": "the linear vehicle-bridge system from its static state on the obstacle, rear tire out "
                         "of contact (its static load removed from deck and wheel), integrated exactly until the "
                         "rear tire touches; stage III starts from that state (needs eq16_impact=continuous: the "
                         "fall ends with the tire touching, no momentum is exchanged at that instant)"},
        requires={"coupled_fall": {"eq16_impact": "continuous"}},
    ),
    Choice(
        "stage3_contact", "Eqs. 2, 6-8",
        "Stage III keeps both tires attached for ever: a tire force may go tensile (audit point 10).",
        {"attached": "linear tires that can pull; tensile intervals are flagged",
         "compression_only": "a tire force only while compressed and compressive; each lift-off and landing "
                             "is located by root finding and the next linear phase starts there"},
    ),
    Choice(
        "eq17_moment", "Eq. 17 (and Eq. 3)",
        "The plain modal sums of moment and deflection converge like 1/n (moment) where an axle "
        "stands near the section (audit point 15).",
        {"modal_sum": "Eq. 17: exact static part of the vehicle at rest + EI sum phi_n'' q_n",
         "mode_acceleration": "exact static response to the instantaneous tire forces + sum over the modes of "
                              "(q_n - q_n,static(forces)): the dynamic correction converges like 1/n^3"},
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
    stage1: str = "rigid_rotation"
    stage3_contact: str = "attached"
    eq17_moment: str = "modal_sum"
    eq5_damping: str = "mass_proportional"

    def __post_init__(self):
        for choice in CHOICES:
            option = getattr(self, choice.name)
            if option not in choice.options:
                raise ValueError(
                    f"reading {self.name!r}: {choice.name} = {option!r}; expected one of {sorted(choice.options)}"
                )
            for other, needed in choice.needs(option).items():
                if getattr(self, other) != needed:
                    raise ValueError(f"reading {self.name!r}: {choice.name} = {option} needs {other} = {needed} "
                                     f"({choice.options[option]})")

    def choices(self) -> dict[str, str]:
        return {f.name: getattr(self, f.name) for f in fields(self) if f.name != "name"}


PRESETS = {
    "paper": Reading("paper"),
    "consistent": Reading(
        "consistent", eq9_pitch_inertia="parallel_axis", eq10_body_lever="r1",
        eq16_pitch_momentum="excluded",
    ),
    "mechanics": Reading(
        "mechanics", eq9_pitch_inertia="parallel_axis", eq10_body_lever="r1", eq16_pitch_momentum="excluded",
        eq16_impact="continuous", stage1="coupled_fall", stage3_contact="compression_only",
        eq17_moment="mode_acceleration",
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
    options = {}
    for change in changes:
        name, _, option = change.partition("=")
        if name not in CHOICES_BY_NAME:
            raise ValueError(f"reading {spec!r}: unknown choice {name!r}; expected one of {sorted(CHOICES_BY_NAME)}")
        options[name] = option
    return replace(PRESETS[preset_name], name=spec, **options)
