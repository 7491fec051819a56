"""The source's claim judged under its own description of its FEM model, reading by reading.

A source that claims "the FEM peak is larger than the method's by X %" (the input's [reference] claims)
describes its FEM model only in words; the suite's engines are one reading of those words. Each named reading
below changes one thing the words leave open, runs an engine (PREFERRED_ENGINE if it ran) at the claimed
heights, and judges the claim
(within CLAIM_TOLERANCE) against the method's reading it is made about (the paper's, DEFAULT_READING):

- front_two_sided: the front wheel's node coupled to the beam (a two-sided front tire) instead of a
  compression-only one;
- rear_stiff_contact: the rear wheel's node a stiff contact element (its tire CONTACT_STIFFNESS_FACTOR x
  stiffer) instead of the tire;
- area_low / area_high: the cross-section area the source does not give, AREA_FACTORS x the input's
  (the girder's mass per length, method and engine alike);
- stiffness_damping: the damping ratio applied stiffness-proportionally instead of mass-proportionally (the
  damping page's runs);
- each also with the error of the dynamic part (the peak less the static deflection under the vehicle at rest)
  instead of the total, the words "dynamic displacement" read literally.

No reading is tuned to reach the claim; the page says which, if any, come within the tolerance.
"""

from compare.registry import DEFAULT_READING, method_model, model_runner
from compare.validation.errors import CLAIM_TOLERANCE, claim_verdict

PREFERRED_ENGINE = "mujoco"      # the faster engine (the two agree within 0.3 % on these drops: the report's errors)
CONTACT_STIFFNESS_FACTOR = 10.0   # a contact element an order stiffer than the tire (MuJoCo's step falls as its root)
AREA_FACTORS = (0.5, 2.0)
# The readings' own runs at the engine's quick settings: its peaks move by a few tenths of a per cent (the
# benchmark's 20-link row: +0.4 / +0.2 %), against a claim judged within 2 points and readings 30-160 points
# away from it on the paper's case; the runs that need no reading of their own are the study's.
CLAIM_QUICK = True


def readings(params) -> dict:
    """{name: (the parameter set, the engine's setting changes)} of the readings that need runs of their own
    (the engines as they are, and the other damping law, are the study's own runs)."""
    v, b = params.vehicle, params.bridge
    area = {f"area_{name}": params.with_values({"bridge.cross_section_area_m2": factor * b.cross_section_area_m2},
                                               f"a reading of the source's FEM: A x {factor:g}")
            for name, factor in zip(("low", "high"), AREA_FACTORS)}
    stiff = params.with_values({"vehicle.rear_tire_stiffness_N_m": CONTACT_STIFFNESS_FACTOR * v.rear_tire_stiffness_N_m},
                               "a reading of the source's FEM: the rear wheel on a stiff contact")
    return {"front_two_sided": (params, {"front_tire": "two_sided"}), "rear_stiff_contact": (stiff, {}),
            **{name: (p, {}) for name, p in area.items()}}


def claim_readings(study, damping_law: list[dict]) -> list[dict]:
    """Per reading and claimed height: the measured engine excess, total and dynamic part, and the verdicts."""
    heights = [h for h in study.heights if study.params.reference.claim_at(h) is not None]
    engine = PREFERRED_ENGINE if PREFERRED_ENGINE in study.engines else next(iter(study.engines), None)
    if not heights or engine is None:
        return []
    measured = {("engines_as_they_are", h): (study.params, study.runs[engine][h] and
                                             study.runs[engine][h].peak_midspan_deflection_m) for h in heights}
    for row in damping_law:
        if row["engine"] == engine and row["height_m"] in heights:
            measured[("stiffness_damping", row["height_m"])] = (study.params, row["peak_deflection_m"][row["other_law"]])
    for name, (params, changes) in readings(study.params).items():
        runner = model_runner(engine, CLAIM_QUICK, **changes)
        for h in heights:
            response = study.run_model(engine, params, h, f"the source's claim, reading {name}", runner)
            measured[(name, h)] = (params, response and response.peak_midspan_deflection_m)
    methods = {}  # the paper's reading per parameter set (most readings share the study's)
    rows = []
    for (name, h), (params, engine_peak) in measured.items():
        if engine_peak is None:
            rows.append({"reading": name, "height_m": h, "engine": engine, "error": "the engine failed (see the flags)"})
            continue
        claim = study.params.reference.claim_at(h)
        if id(params) not in methods:
            methods[id(params)] = method_model(params, DEFAULT_READING)
        method = methods[id(params)]
        static = method.static_midspan()[0]
        predicted = method.run(h).peak_midspan_deflection_m
        total, dynamic = engine_peak / predicted - 1, (engine_peak - static) / (predicted - static) - 1
        rows.append({"reading": name, "height_m": h, "engine": engine, "claimed": claim.value, "source": claim.source,
                     "total_excess": total, "dynamic_excess": dynamic, "total_verdict": claim_verdict(total, claim.value),
                     "dynamic_verdict": claim_verdict(dynamic, claim.value), "tolerance": CLAIM_TOLERANCE})
    return rows
