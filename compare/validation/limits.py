"""Eq. 18 for every model: limit heights, their conditioning, the reduction factor, the recommendation.

M_s is compared with the vehicle-induced mid-span moment (static + dynamic, the girder's
self-weight excluded, as the paper's Eq. 18): a user enters the moment the girder may
carry from the test vehicle, i.e. its design live-load moment (with the impact factor
the design used), not the total design moment including dead load. Without one, no
limit height is computed and the report says so; nothing is invented.
"""

import numpy as np

from models import interrupts
from models.errors import EngineError

from compare.registry import DEFAULT_READING, GUIDE_MODEL, method_guide, method_model, method_name

SCAN_STEP_M = 0.01   # the readings' M(h) every 1 cm from 0 to SCAN_FINE_TO_M (the chart and its inverse) ...
SCAN_FINE_TO_M = 0.5
SCAN_COARSE_STEP_M = 0.025  # ... and every 2.5 cm from there to the search bound
CHART_POINTS = 12    # the design moments of the limit height against M_s table


def limit_heights(study) -> dict:
    """{model: LimitHeight summary} for every method reading and engine (engine: None if it failed); every
    engine's search is guided by the corrected method's scan of the same case."""
    design, bound = study.inputs.design_moment_Nm, study.inputs.bound
    scans = {name: study.models[name].limit_height(study.params, design, bound) for name in map(method_name, study.readings)}
    result = {name: found.summary() for name, found in scans.items()}
    guide = method_guide(study.params, design, bound, scans.get(GUIDE_MODEL)) if study.engines else None
    for engine in study.engines:
        result[engine] = engine_limit_height(study, engine, design, bound, guide)
    return result


def engine_limit_height(study, engine: str, design_Nm: float, bound, guide):
    """The engine's LimitHeight summary, with the linear-tire flags of the run nearest the limit."""
    tire_flags = {}

    def response(h):
        found = study.run_model(engine, study.params, h, purpose="limit-height search")
        if found is None:
            raise EngineError(engine, 0.0, f"failed during the limit-height search at h = {h:.4g} m")
        tire_flags[h] = found.contact.outside_linear_range()
        return found

    try:
        found = study.models[engine].limit_height(study.params, design_Nm, bound, guide, run=response)
    except EngineError as error:
        interrupts.raise_if_requested(error)
        study.failures.append({"engine": engine, "height_m": None, "purpose": "limit-height search", "error": str(error)})
        return None
    nearest = min(tire_flags, key=lambda h: abs(h - (found.height_m or found.searched_up_to_m)))
    return found.summary() | {"tire_flags_near_limit": tire_flags[nearest], "tire_flags_at_m": nearest}


def reduction_factors(limits: dict, engines, readings) -> dict:
    """h_lim(engine) / h_lim(method reading), where both are reached: the reduction the engines imply."""
    ratios = {}
    for name in readings:
        method = limits.get(f"analytic[{name}]")
        for engine in engines:
            found = limits.get(engine)
            if method and found and method["status"] == found["status"] == "reached":
                ratios.setdefault(name, {})[engine] = found["height_m"] / method["height_m"]
    return ratios


def source_reduction_verdict(reference, ratios: dict) -> list[dict]:
    """The source's reduction factor (only when the input carries one) against the engines' ratios."""
    if reference.reduction_factor is None:
        return []
    rule = reference.reduction_factor
    return [{"reading": DEFAULT_READING, "engine": engine, "ratio": ratio, "source_factor": rule,
             "source": reference.reduction_factor_source, "conservative": bool(rule <= ratio)}
            for engine, ratio in ratios.get(DEFAULT_READING, {}).items()]


def recommendation(limits: dict, engines) -> dict | None:
    """The lowest verified engine limit height, with the spread of the engines and its conditioning."""
    found = {e: limits[e] for e in engines if limits.get(e) and limits[e]["status"] == "reached"}
    if not found:
        return None
    engine = min(found, key=lambda e: found[e]["height_m"])
    heights = [f["height_m"] for f in found.values()]
    chosen = found[engine]
    return {"height_m": chosen["height_m"], "engine": engine, "engines_spread_m": max(heights) - min(heights),
            "height_per_percent_m": chosen["height_per_percent_m"], "engines": len(found),
            "tire_flags": chosen.get("tire_flags_near_limit", []), "non_monotonic": chosen["non_monotonic"],
            "intervals_text": chosen["intervals_text"], "largest_ratio_below": chosen["largest_ratio_below"],
            "evaluations_below": chosen["evaluations_below"]}


def moment_curves(study) -> dict:
    """Peak mid-span moment against h: every method reading every SCAN_STEP_M from 0 to SCAN_FINE_TO_M and every
    SCAN_COARSE_STEP_M from there to the search bound, every engine at its run heights;
    {model: [[h [m], M [N m]], ...]}."""
    bound = study.inputs.bound.height_m
    fine = np.arange(0.0, min(bound, SCAN_FINE_TO_M) + 1e-12, SCAN_STEP_M)
    grid = np.concatenate([fine, np.arange(fine[-1] + SCAN_COARSE_STEP_M, bound + 1e-12, SCAN_COARSE_STEP_M)])
    curves = {}
    for reading in study.readings:
        model = method_model(study.params, reading, span_outputs=True)
        curves[method_name(reading)] = [[float(h), model.peak_midspan_moment_Nm(float(h))] for h in grid]
    for engine in study.engines:
        curves[engine] = [[h, r.peak_midspan_moment_Nm] for h, r in study.runs[engine].items() if r is not None]
    return curves


def first_crossing_on_scan(curve, design_Nm: float) -> float | None:
    """inf {h: M(h) >= M_s} on a scanned curve [[h, M], ...] (linear between its points), None if never."""
    h, m = np.asarray(curve, float).T
    above = np.flatnonzero(m >= design_Nm)
    if not len(above):
        return None
    i = int(above[0])
    if i == 0:
        return float(h[0])
    return float(h[i - 1] + (design_Nm - m[i - 1]) / (m[i] - m[i - 1]) * (h[i] - h[i - 1]))


def limit_chart(curves: dict, engines) -> dict:
    """The limit height against the design moment, the inverse of each reading's scanned M(h) (its first
    crossing, so a non-monotonic M(h) shows as a jump), over M_s from the least static moment to the largest
    peak scanned; each engine's runs as points (M(h_i), h_i): an upper bound of its h_lim at that M_s."""
    readings = {model: curve for model, curve in curves.items() if model not in engines and curve}
    if not readings:
        return {}
    low = min(curve[0][1] for curve in readings.values())
    high = max(max(m for _, m in curve) for curve in readings.values())
    design = np.linspace(low, high, CHART_POINTS)
    return {"design_moments_Nm": design.tolist(),
            "limit_heights_m": {model: [first_crossing_on_scan(curve, float(d)) for d in design]
                                for model, curve in readings.items()},
            "engine_upper_bounds": {engine: [[m, h] for h, m in curves[engine]] for engine in engines if curves.get(engine)},
            "scan_step_m": SCAN_STEP_M, "scan_fine_to_m": SCAN_FINE_TO_M, "scan_coarse_step_m": SCAN_COARSE_STEP_M}
