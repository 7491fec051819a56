"""The paper's Section 5 study: limit bump heights of the 5-slab bridge by every model, and Eq. 19.

For each case the girder is one slab carrying phi of the truck (phi by the hinged-slab
method, models/slab_bridge.py); the limit height solves Eq. 18 against the design
moment 1580.8 kN m with each model. Engine searches run in parallel processes, one
per (engine, case).
"""

import dataclasses
import multiprocessing
from concurrent.futures import ProcessPoolExecutor

import numpy as np

from analytic import AnalyticModel, practical_limit_height_m
from analytic.limit import limit_height
from analytic.readings import DEFAULT_READING
from models.slab_bridge import influence_matrix

from .engines import engine_runner

CURVE_HEIGHTS_M = (0.1, 0.2, 0.3)          # engine moment-vs-height points besides the search's own
METHOD_CURVE_HEIGHTS_M = tuple(np.round(np.arange(0.0, 0.51, 0.05), 3))
METHOD_READINGS = (DEFAULT_READING, "consistent")
SENSITIVITY_PHI = tuple(np.round(np.linspace(0.15, 0.45, 13), 4))
WORKERS = 2


def with_phi(params, phi: float):
    return dataclasses.replace(params, bridge=dataclasses.replace(params.bridge, distribution_coefficient=phi))


def engine_case(engine: str, quick: bool, params, design_Nm: float) -> dict:
    """One engine on one case: moment-vs-height points, the limit height, its response there.

    Runs in a worker process; failures come back as text.
    """
    run = engine_runner(engine, quick)
    responses = {}

    def response(h):
        if h not in responses:
            responses[h] = run(params, h)
        return responses[h]

    try:
        for h in CURVE_HEIGHTS_M:
            response(h)
        found = limit_height(lambda h: response(h).peak_midspan_moment_Nm, design_Nm)
        at_limit = run(params, found.height_m)
    except Exception as error:  # an engine or search failure is reported, not raised
        return {"error": f"{engine}: {error}"}
    curve = sorted((h, r.peak_midspan_moment_Nm) for h, r in responses.items())
    return {"limit_height_m": found.height_m, "moment_at_limit_Nm": at_limit.peak_midspan_moment_Nm,
            "curve": curve, "at_limit": _history(at_limit)}


def _history(response) -> dict:
    return {"time_s": response.time_s, "midspan_deflection_m": response.midspan_deflection_m,
            "first_landing_s": response.contact.first_landing_s}


def method_case(params, design_Nm: float, reading: str) -> dict:
    model = AnalyticModel(params, reading)
    found = model.limit_height(design_Nm)
    at_limit = model.run(found.height_m)
    curve = [(float(h), model.peak_midspan_moment_Nm(float(h))) for h in METHOD_CURVE_HEIGHTS_M]
    return {"limit_height_m": found.height_m, "moment_at_limit_Nm": at_limit.peak_midspan_moment_Nm,
            "curve": curve, "at_limit": _history(at_limit)}


def run_slab_study(params, bridge, engines, quick: bool, progress) -> dict:
    """Every case by every model; Eq. 19 and the linear fit of h_lim against phi."""
    design = params.bridge.design_moment_Nm
    if design is None:
        raise ValueError("the slab-bridge study needs bridge.design_moment_Nm in the parameter file")
    phis = bridge.coefficients(params)
    cases = {case.name: with_phi(params, phis[case.name]) for case in bridge.cases}
    results = {name: {f"analytic[{r}]": method_case(p, design, r) for r in METHOD_READINGS} for name, p in cases.items()}
    progress(f"slab bridge: engine limit-height searches ({len(engines)} engines x {len(cases)} cases, {WORKERS} processes)")
    with ProcessPoolExecutor(max_workers=WORKERS, mp_context=multiprocessing.get_context("spawn")) as pool:
        futures = {(e, name): pool.submit(engine_case, e, quick, p, design) for e in engines for name, p in cases.items()}
        for (engine, name), future in futures.items():
            try:
                results[name][engine] = future.result()
            except Exception as error:  # a worker that died is a failed engine run
                results[name][engine] = {"error": f"{engine}: worker process failed: {error}"}
            progress(f"slab bridge: {engine} {name} done")
    return summarise(params, bridge, phis, results, design)


def summarise(params, bridge, phis, results, design) -> dict:
    models = list(next(iter(results.values())))
    points = {m: [(phis[c], results[c][m].get("limit_height_m")) for c in results] for m in models}
    eq19 = {c.name: practical_limit_height_m(phis[c.name]) for c in bridge.cases}
    safety = {}
    for case in bridge.cases:
        for model in models:
            limit = results[case.name][model].get("limit_height_m")
            safety[f"{case.name}, {model}"] = None if limit is None else bool(eq19[case.name] <= limit)
    return {
        "design_moment_Nm": design,
        "gamma": bridge.gamma(params),
        "influence_matrix": influence_matrix(bridge.slab_count, bridge.gamma(params)),
        "slab": dataclasses.asdict(bridge.slab) | {"I_m4": bridge.slab.second_moment_of_area_m4,
                                                  "I_T_m4": bridge.slab.torsion_constant_m4, "A_m2": bridge.slab.area_m2},
        "cases": [{"name": c.name, "slab": c.slab, "vehicle_centre_y_m": c.placement.centre_y_m,
                   "phi": phis[c.name], "paper_phi": c.paper_distribution_coefficient,
                   "paper_limit_height_m": c.paper_limit_height_m, "eq19_height_m": eq19[c.name]} for c in bridge.cases],
        "results": results,
        "fits": {m: _fit(p) for m, p in points.items()},
        "eq19_safe": safety,
        "sensitivity": method_sensitivity(params, design),
        "failures": [r["error"] for by_model in results.values() for r in by_model.values() if "error" in r],
    }


def _fit(points) -> dict | None:
    valid = [(phi, h) for phi, h in points if h is not None]
    if len(valid) < 2:
        return None
    slope, intercept = np.polyfit(*zip(*valid), 1)
    return {"slope_m": float(slope), "intercept_m": float(intercept)}


def method_sensitivity(params, design) -> dict:
    """The method's limit height against phi (default reading)."""
    heights = [AnalyticModel(with_phi(params, phi)).limit_height(design).height_m for phi in SENSITIVITY_PHI]
    return {"phi": list(SENSITIVITY_PHI), "limit_height_m": heights}
