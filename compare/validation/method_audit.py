"""The audit of the method itself: modal convergence, energy, the corrections one at a time, each reading's effect."""

from analytic.readings import CHOICES

from compare.keys import height_key
from compare.registry import DEFAULT_READING, check_reading, method_model, method_name, model_runner, model_settings
from compare.validation.errors import compare_peaks

CONVERGENCE_MODES = (2, 3, 5, 7, 10, 15, 20, 30, 40)
CORRECTION_STEPS = (  # from the consistent reading to the method done as mechanics, one change at a time
    ("consistent: Eqs. 9-10 corrected, plastic impact", ""),
    ("+ no impulse at landing", "eq16_impact=continuous"),
    ("+ stage I as the coupled fall", "stage1=coupled_fall"),
    ("+ compression-only tires in stage III", "stage3_contact=compression_only"),
    ("+ mode-acceleration moments (= mechanics)", "eq17_moment=mode_acceleration"),
)
ASSUMPTIONS = (  # what the code assumes for every bridge (case-specific assumptions: the parameter file's notes)
    ("Sign of Eq. 16", "Eq. 16", "the printed '+' is read as momentum conservation (the paper's Eqs. 6-7 mix directions)"),
    ("Wheel loads, Eq. 2", "Eqs. 2, 6-7", "spring form P = k_a (y_t - y) + c_a (dy_t - dy), equivalent to the printed "
     "inertia form"),
    ("Sign convention", "Eqs. 6-7", "all displacements down from the static equilibrium; pitch positive rear-down"),
    ("Error base", "-", "a source's 'FEM larger by' has no base: both (method - engine)/engine and "
     "(engine - method)/method are given"),
    ("Mode count", "Eq. 3", f"n = {model_settings(method_name(DEFAULT_READING)).mode_count} modes (modal convergence page)"),
    ("Design moment", "Eq. 18", "compared with the vehicle-induced moment (static + dynamic), the girder's "
     "self-weight excluded: the girder's design live-load moment"),
    ("Engine beam damping", "Eq. 1", "both engines mass-proportional (Eq. 1's C dy/dt, as the method's eq5_damping "
     "default); stiffness-proportional shown as a sensitivity on the damping page"),
    ("Engine tires", "Eq. 2", "both tires compression-only in both engines (a force only while compressed and "
     "compressive: a wheel can leave the deck); the method's attached readings keep both on (tension flagged)"),
    ("MuJoCo mass scaling", "-", "an armature on the chain's curvature second differences (curvature_armature_ratio "
     "in the engine's settings) makes its step 2.5-4 x larger: mode n falls by beta pi^4 n^4 / (24 N^4) "
     "(2 sin(n pi / 2N))^4 (4e-5 on mode 5 of 34 links at beta 0.5); the sampled peak moment scatters by a few "
     "tenths of a per cent with any change of links, step or beta (undamped high modes)"),
)


def modal_convergence(study) -> dict:
    """Peak deflection and moment of every reading against the mode count n."""
    result = {"modes": list(CONVERGENCE_MODES), "readings": {}}
    for name in study.readings:
        models = [method_model(study.params, name, mode_count=n) for n in CONVERGENCE_MODES]
        by_height = {}
        for h in study.heights:
            runs = [model.run(h) for model in models]
            moments = [r.peak_midspan_moment_Nm for r in runs]
            by_height[height_key(h)] = {"peak_deflection_m": [r.peak_midspan_deflection_m for r in runs],
                                        "peak_moment_Nm": moments,
                                        "moment_change_20_to_40": moments[-1] / moments[CONVERGENCE_MODES.index(20)] - 1}
        result["readings"][name] = by_height
    return result


def energy_audit(study) -> list[dict]:
    """Drop energy, kinetic energy at landing and after stage II, per reading and height [J]."""
    models = {name: method_model(study.params, name, span_outputs=True) for name in study.readings}
    return [{"reading": name, "height_m": h, **model.energy_audit(h)} for name, model in models.items() for h in study.heights]


def correction_ladder(study) -> list[dict]:
    """The corrections applied one at a time from `consistent`: peaks and error against each engine."""
    rows, spec = [], "consistent"
    for label, change in CORRECTION_STEPS:
        spec = f"{spec},{change}" if change else spec
        run = model_runner(method_name(spec))
        for h in study.heights:
            response = run(study.params, h)
            errors = {e: compare_peaks(response, r)[0].method_error
                      for e, r in ((e, study.runs[e][h]) for e in study.engines) if r is not None}
            rows.append({"step": label, "reading": spec, "height_m": h,
                         "peak_deflection_m": response.peak_midspan_deflection_m,
                         "peak_moment_Nm": response.peak_midspan_moment_Nm, "deflection_error": errors})
    return rows


def audit_rows(study) -> list[dict]:
    """Each reading choice switched alone from the paper's reading: effect on the peak deflection."""
    rows = []
    baseline = {h: study.default_method(h).peak_midspan_deflection_m for h in study.heights}
    for choice in CHOICES:
        for option, description in choice.options.items():
            needed = "".join(f",{other}={value}" for other, value in choice.needs(option).items())
            spec = f"{DEFAULT_READING}{needed},{choice.name}={option}"
            run = model_runner(method_name(spec))
            peaks = {height_key(h): run(study.params, h).peak_midspan_deflection_m for h in study.heights}
            rows.append({
                "choice": choice.name, "equation": choice.equation, "issue": choice.issue, "option": option,
                "description": description, "is_paper": option == getattr(check_reading(DEFAULT_READING), choice.name),
                "reading": spec, "peak_deflection_m": peaks,
                "change_vs_paper": {height_key(h): peaks[height_key(h)] / baseline[h] - 1 for h in study.heights},
            })
    return rows


def assumptions(params) -> list[dict]:
    """The code's own assumptions, then the parameter file's notes (what the input says it assumed)."""
    rows = [{"what": w, "equation": e, "reading": r} for w, e, r in ASSUMPTIONS]
    return rows + [{"what": "Input", "equation": "parameter file", "reading": note} for note in params.notes]
