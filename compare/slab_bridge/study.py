"""The slab-bridge study: limit bump heights of each load case by every model, under every phi definition.

For each case the girder is one slab carrying phi of the truck (phi by the hinged-slab
method and a named definition, models/distribution.py); the limit height solves Eq. 18
against the design moment with each model. Engine searches run in worker processes,
one per (engine, phi): definitions that give a case the same phi share it; an interrupt
terminates them at once. Where the slab file carries them: the source's Eq. 19 audited,
and the section search (compare/slab_bridge/section_search.py).
"""

import dataclasses
from dataclasses import dataclass

import numpy as np

from analytic import practical_limit_height_m
from models.distribution import PHI_DEFINITIONS
from models.height_bound import height_bound
from models.slab_bridge import influence_matrix

from compare.flags import contact_flags, flag_lines
from compare.registry import DEFAULT_READING, check_model_inputs, method_guide, method_model, method_name, model_runner
from compare.deck3d.runs import checked_deck_models, deck_verdict, run_deck_cases, slab_cases
from compare.slab_bridge.section_search import search as section_search
from compare.workers import run_in_workers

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
    phi_definitions: tuple[str, ...] = tuple(PHI_DEFINITIONS)
    deck_models: tuple[str, ...] = ("modal_deck",)

    def check(self) -> "SlabInputs":
        if self.design_moment_Nm is None:
            raise ValueError("the slab-bridge study needs a design moment: bridge.design_moment_Nm in the parameter "
                             "file or --design-moment (N m)")
        unknown = [d for d in self.phi_definitions if d not in PHI_DEFINITIONS]
        if unknown or not self.phi_definitions or len(set(self.phi_definitions)) != len(self.phi_definitions):
            raise ValueError(f"--phi-definition {list(self.phi_definitions)}: expected distinct names of "
                             f"{', '.join(PHI_DEFINITIONS)}")
        for definition in self.phi_definitions:
            for phi in self.bridge.coefficients(self.params, definition).values():
                for name in self.engines:
                    check_model_inputs(name, with_phi(self.params, phi), self.quick)
        for case in self.bridge.cases:
            deck = self.params.with_deck(self.bridge.deck(self.params, case), "the slab file")
            for name in checked_deck_models(self.deck_models):
                check_model_inputs(name, deck, self.quick)
        return self


def with_phi(params, phi: float):
    """The girder carrying phi of the vehicle."""
    return params.with_values({"bridge.distribution_coefficient": phi}, "the study's phi")


def engine_case(engine: str, quick: bool, params, design_Nm: float) -> dict:
    """One engine on one case: moment-vs-height points, the limit height, its response there.

    Runs in a worker process; failures come back as text.
    """
    run = model_runner(engine, quick)
    response = run.recording(params)
    responses = response.runs
    try:
        bound = height_bound(params)
        for h in CURVE_HEIGHTS_M:
            if h <= bound.height_m:
                response(h)
        found = run.limit_height(params, design_Nm, bound, method_guide(params, design_Nm, bound), run=response)
        at_limit = response(found.height_m) if found.reached else None
    except Exception as error:  # an engine or search failure is reported, not raised
        return {"error": f"{engine}: {error}"}
    curve = sorted((h, r.peak_midspan_moment_Nm) for h, r in responses.items())
    return _case_result(found, curve, at_limit)


def method_case(params, design_Nm: float, reading: str) -> dict:
    model = method_model(params, reading)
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
        result["flags_at_limit"] = contact_flags({"model": {found.height_m: at_limit}})
    return result


def slab_flags(results_by_definition: dict) -> list[dict]:
    """The drop's flags of every model's run at its limit height, named by definition, case and model."""
    flags = []
    for definition, by_case in results_by_definition.items():
        for case, by_model in by_case.items():
            for model, result in by_model.items():
                for flag in result.get("flags_at_limit", []):
                    flags.append(flag | {"model": model, "case": case, "phi_definition": definition})
    return flags


def run_slab_study(inputs: SlabInputs, progress) -> dict:
    """Every case by every model under every phi definition; Eq. 19 and the section search where given."""
    params, bridge, design = inputs.params, inputs.bridge, inputs.design_moment_Nm
    phis = {d: bridge.coefficients(params, d) for d in inputs.phi_definitions}
    unique = sorted({phi for by_case in phis.values() for phi in by_case.values()})
    method = {phi: {f"analytic[{r}]": method_case(with_phi(params, phi), design, r) for r in METHOD_READINGS}
              for phi in unique}
    engine = run_engine_cases(inputs, unique, progress)
    results = {d: {case: method[phi] | engine[phi] for case, phi in by_case.items()} for d, by_case in phis.items()}
    deck = run_deck_cases(inputs.deck_models, slab_cases(inputs), phis, design, inputs.quick, progress, WORKERS)
    progress("slab bridge: section search")
    found = section_search(params, bridge, design, inputs.phi_definitions)
    return summarise(inputs, phis, results, found, deck)


def run_engine_cases(inputs: SlabInputs, phis, progress) -> dict:
    """{phi: {engine: case result}}: one worker task per (engine, phi)."""
    tasks = {(e, phi): (e, engine_case, (e, inputs.quick, with_phi(inputs.params, phi), inputs.design_moment_Nm))
             for e in inputs.engines for phi in phis}
    progress(f"slab bridge: engine limit-height searches ({len(tasks)}: {len(inputs.engines)} engines x {len(phis)} "
             f"distinct phi, {WORKERS} processes)")
    done = run_in_workers(tasks, WORKERS, lambda key: progress(f"slab bridge: {key[0]} phi = {key[1]:.4f} done"))
    return {phi: {e: done[(e, phi)] for e in inputs.engines} for phi in phis}


def summarise(inputs: SlabInputs, phis: dict, results: dict, found: dict, deck: dict) -> dict:
    """The study's data: `results[case][model]` of the primary (first) definition, and for every definition
    `results_by_definition`, `phi` and `limit_heights_m` (lists in the order of the cases, None where not reached)."""
    params, bridge, design = inputs.params, inputs.bridge, inputs.design_moment_Nm
    primary = inputs.phi_definitions[0]
    names = [c.name for c in bridge.cases]
    models = list(results[primary][names[0]])
    limit_heights = {d: {m: [results[d][c][m].get("limit_height_m") for c in names] for m in models} for d in results}
    eq19 = bridge.eq19
    audit = eq19_audit(bridge, phis, limit_heights) if eq19 else None
    summary = {
        "design_moment_Nm": design, "design_moment_source": inputs.design_moment_source,
        "phi_definitions": {d: PHI_DEFINITIONS[d] for d in inputs.phi_definitions}, "primary_definition": primary,
        "phi": {d: [phis[d][c] for c in names] for d in phis},
        "limit_heights_m": limit_heights, "search_bound": height_bound(params).summary(),
        "gamma": bridge.gamma(params),
        "influence_matrix": influence_matrix(bridge.slab_count, bridge.gamma(params)),
        "slab": dataclasses.asdict(bridge.slab) | {"I_m4": bridge.slab.second_moment_of_area_m4,
                                                  "I_T_m4": bridge.slab.torsion_constant_m4, "A_m2": bridge.slab.area_m2},
        "cases": [{"name": c.name, "slab": c.slab, "vehicle_centre_y_m": bridge.placement(c).centre_y_m,
                   "phi": phis[primary][c.name], "paper_phi": c.paper_distribution_coefficient,
                   "paper_limit_height_m": c.paper_limit_height_m,
                   "eq19_height_m": audit["predictions_m"][primary][i] if audit else None}
                  for i, c in enumerate(bridge.cases)],
        "results": results[primary], "results_by_definition": results,
        "eq19": audit, "eq19_coefficient_m": eq19.printed_coefficient_m if eq19 else None,
        "eq19_safe": audit["safe"][primary] if audit else {},
        "section_search": found,
        "figures": dict(bridge.figures),
        "fits": {m: _fit(list(zip([phis[primary][c] for c in names], limit_heights[primary][m]))) for m in models},
        "sensitivity": method_sensitivity(params, design),
        "failures": [{"engine": m, "purpose": f"slab bridge {d}, {c}", "error": r["error"]}
                     for d, by_case in results.items() for c, by_model in by_case.items()
                     for m, r in by_model.items() if "error" in r]
        + [{"engine": m, "purpose": f"slab bridge deck, {c}", "error": r["error"]}
           for m, by_case in deck["results"].items() for c, r in by_case.items() if "error" in r],
        "deck": deck,
    }
    summary["verdict"] = slab_verdict(summary)
    return summary


def eq19_audit(bridge, phis: dict, limit_heights: dict) -> dict:
    """Eq. 19 against the models: its printed coefficient and what its own numbers give, h phi per case,
    and its prediction against each case's limit height, per phi definition and model."""
    eq19 = bridge.eq19
    target = next((c for c in bridge.cases if c.paper_distribution_coefficient is not None), None)
    from_own_limit = None
    if target is not None and target.paper_limit_height_m is not None and eq19.reduction is not None:
        from_own_limit = target.paper_limit_height_m * target.paper_distribution_coefficient * eq19.reduction
    names = [c.name for c in bridge.cases]
    predictions = {d: [practical_limit_height_m(phis[d][c], eq19.printed_coefficient_m) for c in names] for d in phis}
    h_phi = {d: {m: [None if h is None else h * phis[d][c] for h, c in zip(heights, names)]
                 for m, heights in by_model.items()} for d, by_model in limit_heights.items()}
    source_h_phi = [None if c.paper_limit_height_m is None or c.paper_distribution_coefficient is None
                    else c.paper_limit_height_m * c.paper_distribution_coefficient for c in bridge.cases]
    safe = {d: {f"{c}, {m}": bool(p <= h) for m, heights in by_model.items()
                for c, p, h in zip(names, predictions[d], heights) if h is not None}
            for d, by_model in limit_heights.items()}
    return {"printed_coefficient_m": eq19.printed_coefficient_m, "rebuilt_coefficient_m": eq19.rebuilt_coefficient_m,
            "base_height_m": eq19.base_height_m, "coefficient_from_source_case_limit_m": from_own_limit,
            "source_case": target.name if target else None, "source": eq19.source,
            "predictions_m": predictions, "h_times_phi_m": h_phi, "source_h_times_phi_m": source_h_phi, "safe": safe}


VERIFIED = ("analytic[mechanics]", "exudyn", "mujoco")  # the models whose mechanics the suite verifies


def slab_page_one(summary: dict, flags) -> dict:
    """Page 1's headline (the lowest limit height of a verified model over the cases, under the primary phi
    definition), the table of every model's limit height per case and definition, the flags."""
    definition = summary["primary_definition"]
    names = [c["name"] for c in summary["cases"]]
    by_model = summary["limit_heights_m"][definition]
    deck = summary["deck"]["limit_heights_3d_m"]
    verified = [(h, model, name, f"phi: {definition}") for model in VERIFIED if model in by_model
                for h, name in zip(by_model[model], names) if h is not None]
    verified += [(h, model, name, "the governing slab in 3D") for model, heights in deck.items()
                 for h, name in zip(heights, names) if h is not None]
    bound = summary["search_bound"]["height_m"]
    moment = f"M_s = {summary['design_moment_Nm'] / 1e3:.1f} kN m"
    if verified:
        h, model, name, how = min(verified)
        headline = f"Lowest limit height of a verified model: {100 * h:.1f} cm ({model}, {name}; {how})"
    else:
        headline = f"No verified model reaches {moment} up to h = {bound:.3g} m (phi: {definition}, and in 3D)"
    source = [c["paper_limit_height_m"] for c in summary["cases"]]
    rows = [[d, model] + ["not reached" if h is None else f"{100 * h:.1f}" for h in heights]
            for d, models in summary["limit_heights_m"].items() for model, heights in models.items()]
    rows += [["3D deck (no phi)", model] + ["not reached" if h is None else f"{100 * h:.1f}" for h in heights]
             for model, heights in deck.items()]
    if any(h is not None for h in source):
        rows.append(["the source", ""] + ["-" if h is None else f"{100 * h:.0f}" for h in source])
    table = {"title": f"Limit bump heights [cm] for {moment} (not reached: up to h = {bound:.3g} m, the models' range)",
             "columns": ["phi definition", "model"] + names, "rows": rows}
    return {"headline": headline, "answer": deck_verdict(summary["deck"]), "table": table, "flags": flag_lines(flags)}


def slab_verdict(summary: dict) -> list[str]:
    """Page 1 lines: per phi definition each case's phi and limit heights by every model; the section
    search; Eq. 19 audited, where the input carries the source's values."""
    lines = [f"Limit bump heights for M_s = {summary['design_moment_Nm'] / 1e3:.1f} kN m "
             f"({summary['design_moment_source']}), by phi definition:"]
    source = [c["paper_limit_height_m"] for c in summary["cases"]]
    for definition, by_model in summary["limit_heights_m"].items():
        phis = ", ".join(f"{p:.4f}" for p in summary["phi"][definition])
        lines.append(f"  {definition} (phi = {phis}):")
        for model, heights in by_model.items():
            lines.append(f"    {model:<22} " + ", ".join("not reached" if h is None else f"{100 * h:.1f} cm" for h in heights))
    bound = summary["search_bound"]
    lines.append(f"  (not reached: not up to h = {bound['height_m']:.3g} m, {bound['reason']})")
    if any(h is not None for h in source):
        lines.append("  the source's limit heights: " + ", ".join("-" if h is None else f"{100 * h:.0f} cm" for h in source))
    lines += deck_verdict(summary["deck"]) + _search_lines(summary["section_search"]) + _eq19_lines(summary)
    for failure in summary["failures"]:
        lines.append(f"FAILED: {failure['error']}")
    return lines


def _search_lines(found: dict) -> list[str]:
    if not found:
        return []
    lines = [f"Section search ({found['sections_scanned']} hollow slabs): sections giving phi({found['target_case']}) = "
             f"{found['target_phi']} within {found['tolerance']}, and the paper reading's limit heights with them:"]
    for definition, result in found["definitions"].items():
        best = result["best"]
        if best is None:
            closest = result["closest_phi"]
            lines.append(f"  {definition}: none (closest phi {closest['phi'][-1]:.4f}, "
                         f"{closest['gap']:.4f} away)")
            continue
        s = best["section"]
        lines.append(f"  {definition}: {result['matches']} sections; best {s['width_m']:.3f} x {s['depth_m']:.3f} m, "
                     f"webs {100 * s['web_m']:.1f} cm, flanges {100 * s['flange_m']:.1f} cm: phi "
                     + ", ".join(f"{p:.4f}" for p in best["phi"]) + "; limit heights "
                     + ", ".join(f"{100 * h:.1f} cm" for h in best["limit_heights_m"])
                     + f" (RMS {100 * best['rms_to_source_m']:.1f} cm from the source's)")
    return lines


def _eq19_lines(summary: dict) -> list[str]:
    audit = summary["eq19"]
    if audit is None:
        return []
    lines = [f"Eq. 19 [{audit['source']}]: h_p = {100 * audit['printed_coefficient_m']:.2f} cm / phi"]
    if audit["rebuilt_coefficient_m"] is not None:
        lines[-1] += f" (its own numbers give {100 * audit['rebuilt_coefficient_m']:.3f} cm)"
    if audit["coefficient_from_source_case_limit_m"] is not None:
        lines.append(f"  with the source's own {audit['source_case']} limit instead of the base "
                     f"{100 * audit['base_height_m']:.0f} cm the coefficient would be "
                     f"{100 * audit['coefficient_from_source_case_limit_m']:.2f} cm")
    primary = summary["primary_definition"]
    unsafe = [key for key, safe in audit["safe"][primary].items() if not safe]
    lines.append(f"  ({primary}) Eq. 19 is " + ("safe against every model's limit height." if not unsafe
                                               else "NOT safe for: " + "; ".join(unsafe)))
    return lines


def _fit(points) -> dict | None:
    valid = [(phi, h) for phi, h in points if h is not None]
    if len(valid) < 2:
        return None
    slope, intercept = np.polyfit(*zip(*valid), 1)
    return {"slope_m": float(slope), "intercept_m": float(intercept)}


def method_sensitivity(params, design) -> dict:
    """The method's limit height against phi (default reading; None where not reached)."""
    method = model_runner(method_name(DEFAULT_READING))
    heights = [method.limit_height(with_phi(params, phi), design).height_m for phi in SENSITIVITY_PHI]
    return {"phi": list(SENSITIVITY_PHI), "limit_height_m": heights}
