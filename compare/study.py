"""The validation study of Section 4.1: every number the report shows, as one dict.

Each section function returns JSON-able data; report.py only draws what is here,
so the JSON written beside the PDF holds every figure in it.
"""

import dataclasses
import sys
import time

import numpy as np

from analytic import AnalyticModel, MethodSettings
from analytic.limit import limit_height
from analytic.readings import CHOICES, DEFAULT_READING, reading as build_reading
from multibody.common import EngineError

from .engines import check_engine_inputs, engine_runner
from .errors import PAPER_ERRORS, claim_verdict, compare_peaks

REFERENCE_HEIGHT_M = 0.25   # Sec. 4.1 gives no design moment: the method's moment at 0.25 m is used
PAPER_REDUCTION = 0.90      # Sec. 4.1, "the reduction coefficient is 90 %"
TYPICAL_DAMPING_RATIO = 0.02
CONVERGENCE_MODES = (2, 3, 5, 7, 10, 15, 20, 30, 40)
CORRECTION_STEPS = (  # from the consistent reading to the method done as mechanics, one change at a time
    ("consistent: Eqs. 9-10 corrected, plastic impact", ""),
    ("+ no impulse at landing", "eq16_impact=continuous"),
    ("+ stage I as the coupled fall", "stage1=coupled_fall"),
    ("+ compression-only tires in stage III", "stage3_contact=compression_only"),
    ("+ mode-acceleration moments (= mechanics)", "eq17_moment=mode_acceleration"),
)
DEFAULT_BEAM_DAMPING = "mass_proportional"      # both engines, as the method's Eq. 1 / eq5_damping default
OTHER_BEAM_DAMPING = "stiffness_proportional"   # the damping-law sensitivity


class Progress:
    """Progress lines on stderr: elapsed time, then what is being done."""

    def __init__(self, stream=sys.stderr):
        self.start = time.perf_counter()
        self.stream = stream

    def __call__(self, message: str) -> None:
        print(f"[{time.perf_counter() - self.start:6.1f} s] {message}", file=self.stream, flush=True)

    @property
    def elapsed_s(self) -> float:
        return time.perf_counter() - self.start


def with_damping(params, damping_ratio: float):
    return dataclasses.replace(params, bridge=dataclasses.replace(params.bridge, damping_ratio=damping_ratio))


def height_key(height_m: float) -> str:
    return f"{height_m:.3f}"


class Study:
    """Runs the models once each and keeps their responses for every section."""

    def __init__(self, params, heights, engines, readings, quick: bool, progress: Progress):
        self.heights = tuple(params.check_bump_height(h) for h in heights)
        for name in engines:
            check_engine_inputs(name, params, quick)
        self.params, self.engines, self.quick = params, tuple(engines), quick
        self.readings = tuple(readings) if DEFAULT_READING in readings else (DEFAULT_READING, *readings)
        self.progress = progress
        self.runners = {name: engine_runner(name, quick) for name in self.engines}
        self.engine_time_s = {name: 0.0 for name in self.engines}
        self.failures = []
        self.method = {name: AnalyticModel(params, name) for name in self.readings}
        self.analytic = {name: {h: model.run(h) for h in self.heights} for name, model in self.method.items()}
        self.engine = {name: {h: self.run_engine(name, params, h) for h in self.heights} for name in self.engines}

    def run_engine(self, name, params, height_m, purpose="drop", runner=None):
        """The engine's Response (by `runner`, default the study's settings), or None with the failure recorded."""
        self.progress(f"{name}: {purpose} at h = {height_m:.3f} m")
        start = time.perf_counter()
        try:
            return (runner or self.runners[name])(params, height_m)
        except EngineError as error:
            self.failures.append({"engine": name, "height_m": height_m, "purpose": purpose, "error": str(error)})
            self.progress(f"{name}: FAILED at h = {height_m:.3f} m: {error}")
            return None
        finally:
            self.engine_time_s[name] += time.perf_counter() - start

    def default_method(self, height_m):
        return self.analytic[DEFAULT_READING][height_m]


def error_rows(study: Study) -> list[dict]:
    """Peak deflection and moment: the method (each reading) against each engine."""
    rows = []
    for reading_name, by_height in study.analytic.items():
        for height, method in by_height.items():
            for engine, response in ((e, study.engine[e][height]) for e in study.engines):
                if response is None:
                    continue
                for comparison in compare_peaks(method, response):
                    rows.append({
                        "reading": reading_name, "height_m": height, "engine": engine,
                        "quantity": comparison.quantity, "method": comparison.method,
                        "engine_value": comparison.engine, "method_error": comparison.method_error,
                        "engine_excess": comparison.engine_excess,
                        "paper_engine_excess": PAPER_ERRORS.get(round(height, 3)),
                    })
    return rows


def paper_claim(rows: list[dict]) -> list[dict]:
    """The paper's 9.02 / 9.12 % against ours, default reading, judged by the numbers."""
    claims = []
    for row in rows:
        if row["reading"] != DEFAULT_READING or row["quantity"] != "peak_midspan_deflection_m":
            continue
        if row["paper_engine_excess"] is None:
            continue
        claims.append({
            "height_m": row["height_m"], "engine": row["engine"], "paper_engine_excess": row["paper_engine_excess"],
            "measured_engine_excess": row["engine_excess"],
            "verdict": claim_verdict(row["engine_excess"], row["paper_engine_excess"]),
        })
    return claims


def reduction_factor(study: Study) -> dict:
    """(a) the paper's way: method / engine peak deflection; (b) h_lim(engine) / h_lim(method)."""
    by_ratio = {
        engine: {height_key(h): study.default_method(h).peak_midspan_deflection_m / r.peak_midspan_deflection_m
                 for h, r in study.engine[engine].items() if r is not None}
        for engine in study.engines
    }
    design, design_source = design_moment(study)
    limits = {f"analytic[{name}]": limit_summary(model.limit_height(design)) for name, model in study.method.items()}
    for engine in study.engines:
        limits[engine] = engine_limit_height(study, engine, design)
    method_limit = limits[f"analytic[{DEFAULT_READING}]"]["height_m"]
    heights = {model: (None if found is None else found["height_m"]) for model, found in limits.items()}
    ratios = {e: (heights[e] / method_limit if heights[e] is not None else None) for e in study.engines}
    conservative = {e: (None if r is None else bool(PAPER_REDUCTION <= r)) for e, r in ratios.items()}
    return {
        "deflection_ratio": by_ratio, "design_moment_Nm": design, "design_moment_source": design_source,
        "limit_heights_m": heights, "limit_conditioning": limits, "height_ratio": ratios,
        "paper_reduction": PAPER_REDUCTION, "rule_90_conservative": conservative,
        "statement": reduction_statement(method_limit, heights, conservative),
    }


def limit_summary(found) -> dict:
    """A LimitHeight as JSON: h_lim, dM/dh there, and how far 1 % of moment moves it."""
    return {"height_m": found.height_m, "moment_slope_Nm_per_m": found.moment_slope_Nm_per_m,
            "height_per_percent_m": found.height_per_percent_m, "evaluations": found.evaluations}


def design_moment(study: Study) -> tuple[float, str]:
    given = study.params.bridge.design_moment_Nm
    if given is not None:
        return given, study.params.sources.get("bridge.design_moment_Nm", "parameter file")
    moment = study.method[DEFAULT_READING].peak_midspan_moment_Nm(REFERENCE_HEIGHT_M)
    return moment, f"stated: the method's ({DEFAULT_READING}) peak mid-span moment at h = {REFERENCE_HEIGHT_M} m"


def engine_limit_height(study: Study, engine: str, design_Nm: float):
    def peak(h):
        response = study.run_engine(engine, study.params, h, purpose="limit-height search")
        if response is None:
            raise EngineError(engine, 0.0, f"failed during the limit-height search at h = {h} m")
        return response.peak_midspan_moment_Nm

    try:
        return limit_summary(limit_height(peak, design_Nm, max_height_m=study.params.vehicle.axle_spacing_m))
    except (EngineError, ValueError) as error:
        study.failures.append({"engine": engine, "purpose": "limit-height search", "error": str(error)})
        return None


def reduction_statement(method_limit, limits, conservative) -> str:
    parts = [f"The method's limit height is {100 * method_limit:.1f} cm; 90 % of it is {90 * method_limit:.1f} cm."]
    for engine, safe in conservative.items():
        if safe is None:
            parts.append(f"{engine}: no limit height (failed).")
            continue
        verdict = "conservative (safe)" if safe else "NOT conservative: the reduced height still overloads the girder"
        parts.append(f"{engine}: limit height {100 * limits[engine]:.1f} cm, so the 90 % rule is {verdict}.")
    return " ".join(parts)


def modal_convergence(study: Study) -> dict:
    """Peak deflection and moment of every reading against the mode count n."""
    result = {"modes": list(CONVERGENCE_MODES), "readings": {}}
    for name in study.readings:
        models = [AnalyticModel(study.params, name, MethodSettings(mode_count=n)) for n in CONVERGENCE_MODES]
        by_height = {}
        for h in study.heights:
            runs = [model.run(h) for model in models]
            by_height[height_key(h)] = {"peak_deflection_m": [r.peak_midspan_deflection_m for r in runs],
                                        "peak_moment_Nm": [r.peak_midspan_moment_Nm for r in runs]}
        result["readings"][name] = by_height
    return result


def energy_audit(study: Study) -> list[dict]:
    """Drop energy, kinetic energy at landing and after stage II, per reading and height [J]."""
    return [{"reading": name, "height_m": h, **model.energy_audit(h)}
            for name, model in study.method.items() for h in study.heights]


def correction_ladder(study: Study) -> list[dict]:
    """The corrections applied one at a time from `consistent`: peaks and error against each engine."""
    rows, spec = [], "consistent"
    for label, change in CORRECTION_STEPS:
        spec = f"{spec},{change}" if change else spec
        model = AnalyticModel(study.params, spec)
        for h in study.heights:
            response = model.run(h)
            errors = {e: compare_peaks(response, r)[0].method_error
                      for e, r in ((e, study.engine[e][h]) for e in study.engines) if r is not None}
            rows.append({"step": label, "reading": spec, "height_m": h,
                         "peak_deflection_m": response.peak_midspan_deflection_m,
                         "peak_moment_Nm": response.peak_midspan_moment_Nm, "deflection_error": errors})
    return rows


def damping_sensitivity(study: Study) -> list[dict]:
    """Peaks with the paper's damping ratio and with a typical 0.02, every model."""
    rows = []
    paper_ratio = study.params.bridge.damping_ratio
    for ratio in (paper_ratio, TYPICAL_DAMPING_RATIO):
        params = with_damping(study.params, ratio)
        for h in study.heights:
            models = {f"analytic[{DEFAULT_READING}]": AnalyticModel(params).run(h)}
            for engine in study.engines:
                same = ratio == paper_ratio
                models[engine] = study.engine[engine][h] if same else study.run_engine(engine, params, h, f"damping {ratio}")
            for name, response in models.items():
                if response is not None:
                    rows.append({"model": name, "damping_ratio": ratio, "height_m": h,
                                 "peak_deflection_m": response.peak_midspan_deflection_m,
                                 "peak_moment_Nm": response.peak_midspan_moment_Nm})
    return rows


def damping_law_sensitivity(study: Study) -> list[dict]:
    """Each engine with the other beam damping law: its own item, not an engine disagreement."""
    rows = []
    for engine in study.engines:
        other = engine_runner(engine, study.quick, beam_damping=OTHER_BEAM_DAMPING)
        for h in study.heights:
            default = study.engine[engine][h]
            response = study.run_engine(engine, study.params, h, f"beam damping {OTHER_BEAM_DAMPING}", other)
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


def study_responses(study: Study) -> dict:
    """{model: {height: Response}} of the default reading and every engine that ran."""
    responses = {f"analytic[{DEFAULT_READING}]": {h: study.default_method(h) for h in study.heights}}
    for engine in study.engines:
        responses[engine] = {h: r for h, r in study.engine[engine].items() if r is not None}
    return responses


def contact_summary(study: Study) -> dict:
    return {model: {height_key(h): r.contact.summary() for h, r in by_height.items()}
            for model, by_height in study_responses(study).items()}


def contact_flags(study: Study) -> list[dict]:
    """Every wheel lift-off, tensile tire force and linear-tire range exceedance, per model and height."""
    flags = []
    for model, by_height in study_responses(study).items():
        for h, response in by_height.items():
            contact = response.contact
            for tire in contact.tires:
                if tire.leaves_deck:
                    flags.append({"model": model, "height_m": h, "kind": "wheel lift-off",
                                  "text": f"the {tire.tire} wheel leaves the deck at "
                                          f"{', '.join(f'{t:.3f}' for t in tire.liftoffs_s)} s "
                                          f"(airborne {tire.airborne_s:.3f} s in all)"})
                if tire.tensile_intervals_s:
                    flags.append({"model": model, "height_m": h, "kind": "tensile tire force",
                                  "text": f"the {tire.tire} tire force would be tensile over "
                                          + ", ".join(f"{a:.3f}-{b:.3f} s" for a, b in tire.tensile_intervals_s)
                                          + ": this linear model cannot separate, a real wheel would leave the deck"})
            flags += [{"model": model, "height_m": h, "kind": "outside the linear tire's range", "text": text}
                      for text in contact.outside_linear_range()]
    return flags


def audit_rows(study: Study) -> list[dict]:
    """Each reading choice switched alone from the paper's reading: effect on the peak deflection."""
    rows = []
    baseline = {h: study.default_method(h).peak_midspan_deflection_m for h in study.heights}
    for choice in CHOICES:
        for option, description in choice.options.items():
            needed = "".join(f",{other}={value}" for other, value in choice.needs(option).items())
            spec = f"{DEFAULT_READING}{needed},{choice.name}={option}"
            model = AnalyticModel(study.params, spec)
            peaks = {height_key(h): model.run(h).peak_midspan_deflection_m for h in study.heights}
            rows.append({
                "choice": choice.name, "equation": choice.equation, "issue": choice.issue, "option": option,
                "description": description, "is_paper": option == getattr(build_reading(DEFAULT_READING), choice.name),
                "reading": spec, "peak_deflection_m": peaks,
                "change_vs_paper": {height_key(h): peaks[height_key(h)] / baseline[h] - 1 for h in study.heights},
            })
    return rows


FIXED_ASSUMPTIONS = (
    ("Cross-section area", "Sec. 4.1", "not given; A = 1 m^2 (1 m x 1 m fits I = 0.0832 m^4): m = 2500 kg/m, f1 = 4.08 Hz"),
    ("Damping units", "Sec. 4.1", "c values printed in N/m are read as N s/m"),
    ("Gravity", "-", "g = 9.81 m/s^2 (not given)"),
    ("Sign of Eq. 16", "Eq. 16", "the printed '+' is read as momentum conservation (the paper's Eqs. 6-7 mix directions)"),
    ("Wheel loads, Eq. 2", "Eqs. 2, 6-7", "spring form P = k_a (y_t - y) + c_a (dy_t - dy), equivalent to the printed inertia form"),
    ("Sign convention", "Eqs. 6-7", "all displacements down from the static equilibrium; pitch positive rear-down"),
    ("Damping ratio 0.2", "Sec. 4.1", "kept as printed; see the damping page for 0.02"),
    ("Error base", "Sec. 4.1", "'FEM larger by 9.02 %' has no base: both (method - engine)/engine and (engine - method)/method are given"),
    ("Mode count", "Figs. 6-7", "n = 10; the moment does not converge in n (modal convergence page)"),
    ("Design moment", "Eq. 18", "none for the Sec. 4.1 beam: the method's peak moment at h = 0.25 m"),
    ("Engine beam damping", "Eq. 1", "both engines mass-proportional (Eq. 1's C dy/dt, as the method's eq5_damping "
     "default); stiffness-proportional shown as a sensitivity on the damping page"),
    ("Engine tires", "Eq. 2", "both tires compression-only in both engines (a force only while compressed and "
     "compressive: a wheel can leave the deck); the method's stage III keeps both attached (tension flagged)"),
)


def run_study(params, heights, engines, readings, quick: bool, progress: Progress) -> dict:
    """All sections of the validation study; engine failures are recorded, not raised."""
    progress(f"analytic method: readings {', '.join(readings)}")
    start = time.perf_counter()
    study = Study(params, heights, engines, readings, quick, progress)
    errors = error_rows(study)
    progress("reduction factor: limit heights")
    reduction = reduction_factor(study)
    progress("modal convergence, damping, contact, audit")
    results = {
        "errors": errors,
        "paper_claim": paper_claim(errors),
        "reduction_factor": reduction,
        "modal_convergence": modal_convergence(study),
        "energy_audit": energy_audit(study),
        "correction_ladder": correction_ladder(study),
        "damping": damping_sensitivity(study),
        "damping_law": damping_law_sensitivity(study),
        "contact": contact_summary(study),
        "flags": contact_flags(study),
        "audit": audit_rows(study),
        "assumptions": [{"what": w, "equation": e, "reading": r} for w, e, r in FIXED_ASSUMPTIONS],
        "readings": {name: model.reading.choices() for name, model in study.method.items()},
        "failures": study.failures,
    }
    total = time.perf_counter() - start
    results["timings_s"] = {**study.engine_time_s, "analytic and bookkeeping": total - sum(study.engine_time_s.values())}
    return results, histories(study)


def histories(study: Study) -> dict:
    """{(height, model): columns} of the time histories (written as CSV)."""
    return {(height_key(h), model): response.histories()
            for model, by_height in study_responses(study).items() for h, response in by_height.items()}
