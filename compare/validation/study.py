"""The validation study of one parameter set: every number the report shows, as one dict.

Each section function returns JSON-able data; report.py only draws what is here, so
the JSON written beside the PDF holds every figure in it. Nothing here is specific to
a paper: a source's claims enter only through the parameter file's [reference] table.
"""

import time
from dataclasses import dataclass

from models import interrupts
from models.height_bound import height_bound
from models.errors import EngineError

from compare.report.progress import Progress
from compare.registry import (
    DEFAULT_READING, GUIDE_MODEL, check_model_inputs, method_model, method_name, model_entry, model_runner,
)
from compare.validation.claims import claim_readings
from compare.validation.errors import claim_verdict, compare_peaks
from compare.flags import (
    contact_flags, convergence_flags, disagreement_flags, failure_flags, integrator_flags, limit_flags,
)
from compare.keys import height_key
from compare.validation.limits import limit_chart, limit_heights, moment_curves, recommendation, reduction_factors, source_reduction_verdict
from compare.validation.method_audit import assumptions, audit_rows, correction_ladder, energy_audit, modal_convergence
from compare.validation.span_results import critical_limit, span_section
from compare.validation.verdict import verdict

TYPICAL_DAMPING_RATIO = 0.02
DEFAULT_BEAM_DAMPING = "mass_proportional"      # both engines, as the method's Eq. 1 / eq5_damping default
OTHER_BEAM_DAMPING = "stiffness_proportional"   # the damping-law sensitivity


@dataclass(frozen=True)
class StudyInputs:
    """What a validation study runs: checked by check() before any computation."""

    params: object
    heights_m: tuple[float, ...]
    engines: tuple[str, ...]
    readings: tuple[str, ...]
    quick: bool = False
    design_moment_Nm: float | None = None
    design_moment_source: str = ""
    max_height_m: float | None = None  # the limit search's upper end (None: the models' range, models/height_bound.py)

    def check(self) -> "StudyInputs":
        """The inputs as they are, or a ValueError naming the first bad one."""
        bound = height_bound(self.params)
        for h in self.heights_m:
            self.params.check_bump_height(h)
            if h > bound.height_m:
                raise ValueError(f"bump height h = {h} m: expected at most {bound.height_m:.4g} m ({bound.reason})")
        if len(set(self.heights_m)) != len(self.heights_m):
            raise ValueError(f"heights {list(self.heights_m)}: each height once, please")
        for name in self.engines:
            check_model_inputs(name, self.params, self.quick)
        height_bound(self.params, self.max_height_m)
        return self

    @property
    def bound(self):
        """The limit search's upper end and why (a HeightBound)."""
        return height_bound(self.params, self.max_height_m)


class Study:
    """Runs every model once at each height, through the registry, and keeps the responses for every section.

    models: {name: runner} (the readings as analytic[<reading>], then the engines); runs: {name: {h: Response,
    or None for an engine that failed (the failure recorded)}}.
    """

    def __init__(self, inputs: StudyInputs, progress: Progress):
        self.inputs = inputs.check()
        self.params, self.heights, self.engines, self.quick = inputs.params, inputs.heights_m, inputs.engines, inputs.quick
        self.readings = inputs.readings if DEFAULT_READING in inputs.readings else (DEFAULT_READING, *inputs.readings)
        self.progress = progress
        names = [method_name(r) for r in self.readings] + list(self.engines)
        self.models = {name: model_runner(name, self.quick, span_outputs=True) for name in names}
        self.engine_time_s = {name: 0.0 for name in self.engines}
        self.failures = []
        self.runs = {name: {h: self.run_model(name, self.params, h) for h in self.heights} for name in names}

    def run_model(self, name, params, height_m, purpose="drop", runner=None):
        """The model's Response (by `runner`, default the study's settings); an engine that fails gives None with
        the failure recorded (a reading's error is an error)."""
        runner = runner or self.models[name]
        if name not in self.engines:
            return runner(params, height_m)
        self.progress(f"{name}: {purpose} at h = {height_m:.4g} m")
        start = time.perf_counter()
        try:
            return runner(params, height_m)
        except EngineError as error:
            interrupts.raise_if_requested()  # a signal inside the solver is an interrupt, not a failure
            self.failures.append({"engine": name, "height_m": height_m, "purpose": purpose, "error": str(error)})
            self.progress(f"{name}: FAILED at h = {height_m:.4g} m: {error}")
            return None
        finally:
            self.engine_time_s[name] += time.perf_counter() - start

    def reading_runs(self) -> dict:
        """{reading: {h: Response}} of the method's readings."""
        return {reading: self.runs[method_name(reading)] for reading in self.readings}

    def default_method(self, height_m):
        return self.runs[method_name(DEFAULT_READING)][height_m]

    def responses(self) -> dict:
        """{model: {height: Response}} of every reading and every engine run that succeeded."""
        return {name: {h: r for h, r in by_height.items() if r is not None} for name, by_height in self.runs.items()}


def error_rows(study: Study) -> list[dict]:
    """Peak deflection and moment: the method (each reading) against each engine."""
    rows = []
    for reading_name, by_height in study.reading_runs().items():
        for height, method in by_height.items():
            for engine, response in ((e, study.runs[e][height]) for e in study.engines):
                if response is None:
                    continue
                for comparison in compare_peaks(method, response):
                    rows.append({
                        "reading": reading_name, "height_m": height, "engine": engine,
                        "quantity": comparison.quantity, "method": comparison.method,
                        "engine_value": comparison.engine, "method_error": comparison.method_error,
                        "engine_excess": comparison.engine_excess,
                    })
    return rows


def source_claims(study: Study, rows: list[dict]) -> list[dict]:
    """The input's [reference] claims on the peak deflection, judged by the default reading's numbers."""
    claims = []
    for row in rows:
        claim = study.params.reference.claim_at(row["height_m"])
        if claim is None or row["reading"] != DEFAULT_READING or row["quantity"] != "peak_midspan_deflection_m":
            continue
        claims.append({
            "height_m": row["height_m"], "engine": row["engine"], "claimed_engine_excess": claim.value,
            "source": claim.source, "measured_engine_excess": row["engine_excess"],
            "verdict": claim_verdict(row["engine_excess"], claim.value),
        })
    return claims


def damping_sensitivity(study: Study) -> list[dict]:
    """Peaks with the parameter file's damping ratio and with a typical 0.02, every model."""
    rows = []
    given = study.params.bridge.damping_ratio
    for ratio in dict.fromkeys((given, TYPICAL_DAMPING_RATIO)):
        params = study.params.with_values({"bridge.damping_ratio": ratio}, "damping sensitivity")
        for h in study.heights:
            models = {method_name(DEFAULT_READING): model_runner(method_name(DEFAULT_READING))(params, h)}
            for engine in study.engines:
                same = ratio == given
                models[engine] = study.runs[engine][h] if same else study.run_model(engine, params, h, f"damping {ratio}")
            for name, response in models.items():
                if response is not None:
                    rows.append({"model": name, "damping_ratio": ratio, "height_m": h, "is_input": ratio == given,
                                 "peak_deflection_m": response.peak_midspan_deflection_m,
                                 "peak_moment_Nm": response.peak_midspan_moment_Nm})
    return rows


def damping_law_sensitivity(study: Study) -> list[dict]:
    """Each engine with the other beam damping law: its own item, not an engine disagreement."""
    rows = []
    for engine in study.engines:
        other = model_runner(engine, study.quick, beam_damping=OTHER_BEAM_DAMPING)
        for h in study.heights:
            default = study.runs[engine][h]
            response = study.run_model(engine, study.params, h, f"beam damping {OTHER_BEAM_DAMPING}", other)
            if default is None or response is None:
                continue
            rows.append({
                "engine": engine, "height_m": h, "default_law": DEFAULT_BEAM_DAMPING, "other_law": OTHER_BEAM_DAMPING,
                "peak_deflection_m": {DEFAULT_BEAM_DAMPING: default.peak_midspan_deflection_m,
                                      OTHER_BEAM_DAMPING: response.peak_midspan_deflection_m},
                "peak_moment_Nm": {DEFAULT_BEAM_DAMPING: default.peak_midspan_moment_Nm,
                                   OTHER_BEAM_DAMPING: response.peak_midspan_moment_Nm},
                "deflection_change": response.peak_midspan_deflection_m / default.peak_midspan_deflection_m - 1,
                "moment_change": response.peak_midspan_moment_Nm / default.peak_midspan_moment_Nm - 1,
            })
    return rows


def integrator_convergence(study: Study) -> list[dict]:
    """Exudyn's peaks at the largest height without numerical dissipation (generalized-alpha's spectral radius 1),
    then at a quarter of its step and at its accurate setting (both at spectral radius 1: the convergence in
    the step), against its default run and against the corrected
    method (exact in time): where the lightly damped high modes carry the peak moment, it moves with the
    integrator (the phases of those modes) while the deflection does not (README: the Exudyn model). The last
    variant is the accurate setting (multibody/exudyn/model.py: ACCURATE_STEP_DIVISOR): within 0.5 % of the method
    on every drop measured, where the default is not on all."""
    if "exudyn" not in study.engines or GUIDE_MODEL not in study.runs:
        return []
    h = max(study.heights)
    default = study.runs["exudyn"][h]
    method = study.runs[GUIDE_MODEL][h]
    if default is None or method is None:
        return []
    step = default.settings["step_used_s"]
    accurate = model_entry("exudyn").accurate(step)
    variants = {"default": None, "spectral radius 1": {"spectral_radius": 1.0},
                "step / 4, spectral radius 1": {"max_step_s": step / 4, "spectral_radius": 1.0},
                f"accurate: step {accurate['max_step_s'] * 1e6:.3g} us, spectral radius {accurate['spectral_radius']:g}":
                    accurate}
    rows = []
    for label, change in variants.items():
        response = default if change is None else study.run_model(
            "exudyn", study.params, h, f"integrator check: {label}", model_runner("exudyn", study.quick, **change))
        if response is not None:
            rows.append({"engine": "exudyn", "height_m": h, "variant": label, **(change or {}),
                         "is_accurate_setting": change is accurate, "step_used_s": response.settings["step_used_s"],
                         "moment_change": response.peak_midspan_moment_Nm / default.peak_midspan_moment_Nm - 1,
                         "deflection_change": response.peak_midspan_deflection_m / default.peak_midspan_deflection_m - 1,
                         "moment_against_method": response.peak_midspan_moment_Nm / method.peak_midspan_moment_Nm - 1})
    rows.append({"engine": "analytic[mechanics]", "height_m": h, "variant": "the corrected method",
                 "moment_change": method.peak_midspan_moment_Nm / default.peak_midspan_moment_Nm - 1,
                 "deflection_change": method.peak_midspan_deflection_m / default.peak_midspan_deflection_m - 1,
                 "moment_against_method": 0.0})
    return rows


def peak_summary(study: Study) -> dict:
    """{model: {height key: peak deflection [m] and moment [N m]}} of every model that ran."""
    return {model: {height_key(h): {"height_m": h, "peak_midspan_deflection_m": r.peak_midspan_deflection_m,
                                    "peak_midspan_moment_Nm": r.peak_midspan_moment_Nm} for h, r in by_height.items()}
            for model, by_height in study.responses().items()}


def contact_summary(study: Study) -> dict:
    return {model: {height_key(h): r.contact.summary() for h, r in by_height.items()}
            for model, by_height in study.responses().items()}


def limit_section(study: Study) -> dict:
    """Eq. 18 by every model when a design moment is given; otherwise what is missing, said plainly."""
    inputs = study.inputs
    section = {"design_moment_Nm": inputs.design_moment_Nm, "design_moment_source": inputs.design_moment_source,
               "searched_up_to_m": inputs.bound.height_m, "search_bound": inputs.bound.summary(),
               "moment_curves": moment_curves(study)}
    section["limit_chart"] = limit_chart(section["moment_curves"], study.engines)
    if inputs.design_moment_Nm is None:
        section["missing"] = ("Limit heights need a design moment M_s (bridge.design_moment_Nm in the parameter file or "
                              "--design-moment): none is given, so none is computed; the peak moments against h are shown.")
        return section
    limits = limit_heights(study)
    ratios = reduction_factors(limits, study.engines, study.readings)
    section.update({"limits": limits, "reduction_factor": ratios,
                    "source_reduction": source_reduction_verdict(study.params.reference, ratios),
                    "recommended": recommendation(limits, study.engines)})
    return section


def _response_of(runner, params):
    """h -> the runner's Response for params."""
    return lambda h: runner(params, h)


def whole_span(study: Study) -> dict:
    """Envelopes, shapes and the critical section of every run; Eq. 18 at every section when the design
    envelope is more than a mid-span moment (the method's readings, then each engine guided by `mechanics`)."""
    inputs = study.inputs
    section = span_section(study.responses(), study.params, inputs.design_moment_Nm)
    limits = {}
    for name in map(method_name, study.readings):
        found = critical_limit(_response_of(study.models[name], study.params), study.params, inputs.design_moment_Nm,
                               inputs.bound, name=name)
        if found is None:
            break
        limits[name] = found
    guide = limits.get(GUIDE_MODEL, {}).get("_guide")
    if limits and guide is None and study.engines:  # the engines' guide, when the readings leave mechanics out
        guide = critical_limit(_response_of(model_runner(GUIDE_MODEL, span_outputs=True), study.params), study.params,
                               inputs.design_moment_Nm, inputs.bound, name=GUIDE_MODEL)["_guide"]
    for engine in study.engines if limits else ():
        study.progress(f"{engine}: Eq. 18 at every section")
        try:
            limits[engine] = critical_limit(_response_of(study.models[engine], study.params), study.params,
                                            inputs.design_moment_Nm, inputs.bound, guide, engine)
        except EngineError as error:
            interrupts.raise_if_requested(error)
            study.failures.append({"engine": engine, "height_m": None, "purpose": "critical section", "error": str(error)})
    for found in limits.values():
        found.pop("_guide")
    section["critical_limits"] = limits
    return section


def run_study(inputs: StudyInputs, progress: Progress) -> tuple[dict, dict, dict]:
    """All sections of the validation study, the histories' columns, and {model: {h: Response}}; engine failures
    are recorded, not raised."""
    progress(f"analytic method: readings {', '.join(inputs.readings)}")
    start = time.perf_counter()
    study = Study(inputs, progress)
    errors = error_rows(study)
    progress("limit heights (Eq. 18)" if inputs.design_moment_Nm is not None else "peak moments against h")
    limits = limit_section(study)
    progress("modal convergence, energy, damping, contact, audit")
    convergence = modal_convergence(study)
    integrator = integrator_convergence(study)
    damping_law = damping_law_sensitivity(study)
    results = {
        "peaks": peak_summary(study),
        "errors": errors,
        "claims": source_claims(study, errors),
        "limit": limits,
        "modal_convergence": convergence,
        "energy_audit": energy_audit(study),
        "correction_ladder": correction_ladder(study),
        "damping": damping_sensitivity(study),
        "damping_law": damping_law,
        "integrator_convergence": integrator,
        "claim_readings": claim_readings(study, damping_law),
        "contact": contact_summary(study),
        "audit": audit_rows(study),
        "span": whole_span(study),
        "assumptions": assumptions(study.params),
        "readings": {name: method_model(study.params, name).reading.choices() for name in study.readings},
        "reference": study.params.reference.summary(),
    }
    results["failures"] = study.failures
    results["flags"] = (contact_flags(study.responses()) + convergence_flags(convergence)
                        + integrator_flags(integrator)
                        + failure_flags(study.failures) + limit_flags(limits.get("limits"))
                        + disagreement_flags(study.responses(), (*study.engines, "analytic[mechanics]")))
    total = time.perf_counter() - start
    results["timings_s"] = {**study.engine_time_s, "analytic and bookkeeping": total - sum(study.engine_time_s.values())}
    results["verdict"] = verdict(results, study.params, study.heights, study.engines)
    return results, histories(study), study.responses()


def histories(study: Study) -> dict:
    """{(height key, model): columns} of the time histories (the CSVs), time from the first rear landing first."""
    result = {}
    for model, by_height in study.responses().items():
        for h, response in by_height.items():
            columns = response.histories()
            landing = response.contact.first_landing_s or 0.0
            result[height_key(h), model] = {"time_from_first_rear_landing_s": columns["time_s"] - landing,
                                            "model_time_s": columns.pop("time_s"), **columns}
    return result
