"""The slab-bridge study: limit bump heights of each load case by every model, and the source's Eq. 19.

For each case the girder is one slab carrying phi of the truck (phi by the hinged-slab
method, models/slab_bridge.py); the limit height solves Eq. 18 against the design
moment with each model. Engine searches run in worker processes, one per (engine,
case); an interrupt terminates them at once.
"""

import dataclasses
import multiprocessing
from dataclasses import dataclass

import numpy as np

from analytic import AnalyticModel, practical_limit_height_m
from analytic.limit import limit_height
from analytic.readings import DEFAULT_READING
from models.slab_bridge import influence_matrix

from .engines import check_engine_inputs, engine_runner

CURVE_HEIGHTS_M = (0.1, 0.2, 0.3)          # engine moment-vs-height points besides the search's own
METHOD_CURVE_HEIGHTS_M = tuple(np.round(np.arange(0.0, 0.51, 0.05), 3))
METHOD_READINGS = (DEFAULT_READING, "consistent", "mechanics")
SENSITIVITY_PHI = tuple(np.round(np.linspace(0.15, 0.45, 13), 4))
WORKERS = 2


@dataclass(frozen=True)
class SlabInputs:
    params: object
    bridge: object
    engines: tuple[str, ...]
    quick: bool = False
    design_moment_Nm: float | None = None
    design_moment_source: str = ""

    def check(self) -> "SlabInputs":
        if self.design_moment_Nm is None:
            raise ValueError("the slab-bridge study needs a design moment: bridge.design_moment_Nm in the parameter "
                             "file or --design-moment (N m)")
        phis = self.bridge.coefficients(self.params)
        for name in self.engines:
            for phi in phis.values():
                check_engine_inputs(name, with_phi(self.params, phi), self.quick)
        return self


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
        found = limit_height(lambda h: response(h).peak_midspan_moment_Nm, design_Nm,
                             max_height_m=params.vehicle.axle_spacing_m)
        at_limit = run(params, found.height_m) if found.reached else None
    except Exception as error:  # an engine or search failure is reported, not raised
        return {"error": f"{engine}: {error}"}
    curve = sorted((h, r.peak_midspan_moment_Nm) for h, r in responses.items())
    return _case_result(found, curve, at_limit)


def method_case(params, design_Nm: float, reading: str) -> dict:
    model = AnalyticModel(params, reading)
    found = model.limit_height(design_Nm)
    at_limit = model.run(found.height_m) if found.reached else None
    curve = [(float(h), model.peak_midspan_moment_Nm(float(h))) for h in METHOD_CURVE_HEIGHTS_M]
    return _case_result(found, curve, at_limit)


def _case_result(found, curve, at_limit) -> dict:
    result = {"limit": found.summary(), "limit_height_m": found.height_m, "curve": curve}
    if at_limit is not None:
        result["moment_at_limit_Nm"] = at_limit.peak_midspan_moment_Nm
        result["at_limit"] = {"time_s": at_limit.time_s, "midspan_deflection_m": at_limit.midspan_deflection_m,
                              "first_landing_s": at_limit.contact.first_landing_s}
    return result


def run_slab_study(inputs: SlabInputs, progress) -> dict:
    """Every case by every model; the source's Eq. 19 where the slab file carries it."""
    params, bridge, design = inputs.params, inputs.bridge, inputs.design_moment_Nm
    phis = bridge.coefficients(params)
    cases = {case.name: with_phi(params, phis[case.name]) for case in bridge.cases}
    results = {name: {f"analytic[{r}]": method_case(p, design, r) for r in METHOD_READINGS} for name, p in cases.items()}
    progress(f"slab bridge: engine limit-height searches ({len(inputs.engines)} engines x {len(cases)} cases, "
             f"{WORKERS} processes)")
    jobs = [(e, name) for e in inputs.engines for name in cases]
    pool = multiprocessing.get_context("spawn").Pool(WORKERS)
    try:
        pending = {job: pool.apply_async(engine_case, (job[0], inputs.quick, cases[job[1]], design)) for job in jobs}
        for (engine, name), result in pending.items():
            try:
                results[name][engine] = result.get()
            except Exception as error:  # a worker that died is a failed engine run
                results[name][engine] = {"error": f"{engine}: worker process failed: {error}"}
            progress(f"slab bridge: {engine} {name} done")
        pool.close()
    finally:
        pool.terminate()  # an interrupt ends every worker at once
        pool.join()
    return summarise(inputs, phis, results)


def summarise(inputs: SlabInputs, phis, results) -> dict:
    params, bridge, design = inputs.params, inputs.bridge, inputs.design_moment_Nm
    models = list(next(iter(results.values())))
    points = {m: [(phis[c], results[c][m].get("limit_height_m")) for c in results] for m in models}
    coefficient = bridge.eq19_coefficient_m
    eq19 = {c.name: practical_limit_height_m(phis[c.name], coefficient) if coefficient else None for c in bridge.cases}
    safety = {}
    for case in bridge.cases:
        for model in models:
            limit = results[case.name][model].get("limit_height_m")
            if eq19[case.name] is not None and limit is not None:
                safety[f"{case.name}, {model}"] = bool(eq19[case.name] <= limit)
    failures = [{"engine": m, "purpose": f"slab bridge {c}", "error": r["error"]}
                for c, by_model in results.items() for m, r in by_model.items() if "error" in r]
    summary = {
        "design_moment_Nm": design, "design_moment_source": inputs.design_moment_source,
        "gamma": bridge.gamma(params),
        "influence_matrix": influence_matrix(bridge.slab_count, bridge.gamma(params)),
        "slab": dataclasses.asdict(bridge.slab) | {"I_m4": bridge.slab.second_moment_of_area_m4,
                                                  "I_T_m4": bridge.slab.torsion_constant_m4, "A_m2": bridge.slab.area_m2},
        "cases": [{"name": c.name, "slab": c.slab, "vehicle_centre_y_m": c.placement.centre_y_m,
                   "phi": phis[c.name], "paper_phi": c.paper_distribution_coefficient,
                   "paper_limit_height_m": c.paper_limit_height_m, "eq19_height_m": eq19[c.name]} for c in bridge.cases],
        "eq19_coefficient_m": coefficient, "figures": dict(bridge.figures),
        "results": results,
        "fits": {m: _fit(p) for m, p in points.items()},
        "eq19_safe": safety,
        "sensitivity": method_sensitivity(params, design),
        "failures": failures,
    }
    summary["verdict"] = slab_verdict(summary)
    return summary


def slab_verdict(summary: dict) -> list[str]:
    """Page 1 lines: each case's phi and limit heights by every model, and Eq. 19 where the input has it."""
    lines = [f"Limit bump heights for M_s = {summary['design_moment_Nm'] / 1e3:.1f} kN m "
             f"({summary['design_moment_source']}):"]
    for case in summary["cases"]:
        cells = [f"{model}: {result['limit']['text'] if 'limit' in result else 'FAILED'}"
                 for model, result in summary["results"][case["name"]].items()]
        lines.append(f"  {case['name']} (slab {case['slab']}, phi = {case['phi']:.3f}): " + "; ".join(cells))
        if case["paper_limit_height_m"] is not None:
            lines.append(f"    the source gives {100 * case['paper_limit_height_m']:.0f} cm")
        if case["eq19_height_m"] is not None:
            lines.append(f"    the source's Eq. 19 gives {100 * case['eq19_height_m']:.1f} cm")
    unsafe = [key for key, safe in summary["eq19_safe"].items() if not safe]
    if summary["eq19_coefficient_m"] is not None:
        lines.append("Eq. 19 is " + ("safe against every model's limit height." if not unsafe
                                     else "NOT safe for: " + "; ".join(unsafe)))
    for failure in summary["failures"]:
        lines.append(f"FAILED: {failure['error']}")
    return lines


def _fit(points) -> dict | None:
    valid = [(phi, h) for phi, h in points if h is not None]
    if len(valid) < 2:
        return None
    slope, intercept = np.polyfit(*zip(*valid), 1)
    return {"slope_m": float(slope), "intercept_m": float(intercept)}


def method_sensitivity(params, design) -> dict:
    """The method's limit height against phi (default reading; None where not reached)."""
    heights = [AnalyticModel(with_phi(params, phi)).limit_height(design).height_m for phi in SENSITIVITY_PHI]
    return {"phi": list(SENSITIVITY_PHI), "limit_height_m": heights}
