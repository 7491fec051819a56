"""The slab-bridge study's test of phi: the deck in 3D against phi x the single girder (issue: Section 5 in 3D).

Every single-girder model carries phi of the vehicle; the 3D deck models (registry DECK_MODELS: modal_deck,
the engines' decks) carry the vehicle's wheels on the slabs themselves. Per case (its wheel lines from the slab
file) and height h:

- phi_dyn = M_slab(h) / M_beam(h): the loaded slab's peak mid-span moment over the peak moment of the whole
  deck as one beam (sum EI, sum m, phi = 1) under the whole vehicle, both by drops from h (the corrected method
  for the beam); its static counterpart is the standing vehicle's share of the loaded slab (modal_deck's
  exact series);
- the phi-based prediction of each definition, M_girder(h; phi) (the corrected method on one slab carrying
  phi), against M_slab(h): a definition is safe for the drop where M_girder >= M_slab;
- the limit height of the governing slab (the largest peak over the slabs, every slab judged against the same
  design moment M_s, as the single-girder study) by the first-crossing search, beside the phi-based ones.
"""


from analytic.limit import Guide

from compare.registry import DECK_MODELS, GUIDE_READING, method_model, model_runner
from compare.workers import run_in_workers

PHI_DYN_HEIGHTS_M = (0.1, 0.2, 0.3)
SHARED_ASSUMPTIONS = (  # what the 3D models share, so that their agreement says nothing about it
    "Euler-Bernoulli slabs (no shear deformation, no bending rotary inertia; Exudyn's beam: 0.3 % and 0.1 % at "
    "harmonic 3)",
    "small rotations (the joints' and tires' kinematics linear in the angles; Exudyn's beam itself exact)",
    "the half-car rigid in roll: each axle's two tires on one wheel, half its stiffness and damping each, the "
    "standing axle's load shared between them as the deck's flexibility makes it (tested on its own where the deck "
    "gives the vehicle's roll inertia: the roll check)",
    "the compression-only linear tire (k c + d c' while compressed and compressive)",
    "the damping law: mass- or stiffness-proportional at bridge.damping_ratio on the deck's beam frequency",
    "every slab judged against the same design moment M_s at mid-span",
)
REFERENCE_DECK_MODEL = "modal_deck"


DEFAULT_DECK_MODELS = (REFERENCE_DECK_MODEL,)  # an engine deck's 2 s drop takes 7-9 s, its search minutes: asked for


def checked_deck_models(models) -> tuple[str, ...]:
    """The study's 3D models: distinct names of DECK_MODELS, modal_deck first (the reference) and always in."""
    models = tuple(models)
    unknown = [m for m in models if m not in DECK_MODELS]
    if unknown or len(set(models)) != len(models):
        raise ValueError(f"--deck-model {list(models)}: expected distinct names of {', '.join(DECK_MODELS)}")
    return (REFERENCE_DECK_MODEL,) + tuple(m for m in models if m != REFERENCE_DECK_MODEL)


def deck_as_beam(params):
    """The whole deck as one girder under the whole vehicle: I = sum EI / E, A = sum m / density, phi = 1."""
    b, deck = params.bridge, params.deck
    return params.with_values({"bridge.second_moment_of_area_m4":
                               deck.total_bending_stiffness_Nm2 / b.youngs_modulus_Pa,
                               "bridge.cross_section_area_m2": deck.total_mass_kg_m / b.density_kg_m3,
                               "bridge.distribution_coefficient": 1.0}, "the deck as one beam").with_deck(None, "")


def deck_guide(params, quick: bool, scan) -> Guide:
    """modal_deck as the guide of an engine deck's limit search: its M(h) and its scan of the same case (made
    once, by the study)."""
    run = model_runner(REFERENCE_DECK_MODEL, quick)
    return Guide(REFERENCE_DECK_MODEL, lambda h: run(params, h).peak_midspan_moment_Nm, scan)


def deck_case(model: str, quick: bool, params, loaded_slab: int, design_Nm: float, bound, heights,
              search_limit: bool, reference_scan=None):
    """(result, limit search) of one 3D model on one case: each slab's peak moments and deflections at `heights`,
    the loaded slab's (0-based) and the governing slab's; the limit height of the governing slab if search_limit
    (an engine's guided by modal_deck's scan `reference_scan`). A failure comes back as text in the result."""
    run = model_runner(model, quick)
    response = run.recording(params)
    try:
        for h in heights:
            response(h)
        found = None
        if search_limit:
            guide = None if model == REFERENCE_DECK_MODEL else deck_guide(params, quick, reference_scan)
            found = run.limit_height(params, design_Nm, bound, guide, run=response)
    except Exception as error:  # an engine or search failure is reported, not raised
        return {"error": f"{model}: {error}"}, None
    limit = None if found is None else found.summary()
    return {"heights": {h: _slab_summary(response(h), loaded_slab) for h in heights}, "limit": limit,
            "limit_height_m": None if limit is None else limit["height_m"]}, found


def engine_deck_case(*args) -> dict:
    """deck_case's result alone (a worker's task: its search stays in the worker)."""
    return deck_case(*args)[0]


def _slab_summary(response, loaded_slab: int) -> dict:
    slabs = response.slabs
    return {"peak_moments_Nm": list(slabs.peak_moments_Nm), "peak_deflections_m": list(slabs.peak_deflections_m),
            "loaded_moment_Nm": slabs.peak_moments_Nm[loaded_slab],
            "loaded_deflection_m": slabs.peak_deflections_m[loaded_slab], "governing_slab": slabs.governing + 1}


def beam_references(params, phis_of_case: dict, heights) -> dict:
    """{"beam": {h: M_beam}, definition: {h: M_girder(h; phi)}} by the corrected method."""
    beam = method_model(deck_as_beam(params), GUIDE_READING)
    result = {"beam": {h: beam.peak_midspan_moment_Nm(h) for h in heights}}
    for definition, phi in phis_of_case.items():
        girder = method_model(params.with_values({"bridge.distribution_coefficient": phi}, "the study's phi")
                              .with_deck(None, ""), GUIDE_READING)
        result[definition] = {h: girder.peak_midspan_moment_Nm(h) for h in heights}
    return result


def static_shares(params) -> list[float]:
    """Each slab's share of the standing vehicle's mid-span moment (modal_deck's exact series)."""
    from analytic.deck import DeckModel

    moments = DeckModel(params).static_slab_moments_Nm()
    return list(moments / moments.sum())


def roll_check(cases: dict, reference: dict, quick: bool) -> dict:
    """The vehicle rigid in roll (every 3D model's assumption) tested on its own: modal_deck with the roll free
    (the deck's vehicle_roll_inertia_kg_m2) against its rigid run of the study (`reference`: deck_case's results
    per case) at the middle height, the governing slab's peak moment per case; where the deck gives no roll
    inertia, said so (never a guessed one)."""
    height = PHI_DYN_HEIGHTS_M[len(PHI_DYN_HEIGHTS_M) // 2]
    inertias = {p.deck.vehicle_roll_inertia_kg_m2 for _, p in cases.values()}
    if None in inertias:
        return {"tested": False, "height_m": height,
                "why": "no vehicle roll inertia is given (deck.vehicle_roll_inertia_kg_m2, a key of a parameter "
                       "file's [deck]): not tested"}
    free_roll = model_runner(REFERENCE_DECK_MODEL, quick, vehicle_roll="free")
    rows = {}
    for name, (_, params) in cases.items():
        if "error" in reference[name]:
            rows[name] = {"error": reference[name]["error"]}
            continue
        rigid = max(reference[name]["heights"][height]["peak_moments_Nm"])
        free = free_roll(params, height).peak_midspan_moment_Nm
        rows[name] = {"rigid_Nm": rigid, "free_Nm": free, "change": free / rigid - 1.0}
    return {"tested": True, "height_m": height, "inertia_kg_m2": sorted(inertias), "cases": rows}


def roll_line(check: dict) -> str:
    """The roll check in one sentence (the deck page's)."""
    h = check["height_m"]
    if not check["tested"]:
        return f"Vehicle rigid in roll: {check['why']}."
    changes = [100 * row["change"] for row in check["cases"].values() if "change" in row]
    if not changes:
        return "Vehicle rigid in roll: not tested (modal_deck failed on every case)."
    inertia = ", ".join(f"{i:g}" for i in check["inertia_kg_m2"])
    spread = f"{changes[0]:+.2f} %" if len(changes) == 1 else f"{min(changes):+.2f} .. {max(changes):+.2f} %"
    return (f"Vehicle rigid in roll, tested on its own (modal_deck, h = {h:g} m, roll inertia {inertia} kg m^2): "
            f"the roll free moves the governing slab's peak moment by {spread}.")


def deck_summary(cases: list[dict], results: dict, references: dict, shares: dict, phis: dict) -> dict:
    """phi_dyn, the phi definitions' ratios and safety, the 3D limit heights (JSON-ready, heights as text)."""
    phi_dyn, ratios, limits = {}, {}, {}
    for model, by_case in results.items():
        phi_dyn[model] = {}
        if all(r.get("limit") is not None for r in by_case.values()):  # a model not searched is not in it
            limits[model] = [by_case[case["name"]]["limit_height_m"] for case in cases]
        for case in cases:
            result = by_case[case["name"]]
            if "error" in result:
                continue
            beam = references[case["name"]]["beam"]
            phi_dyn[model][case["name"]] = {f"{h:g}": r["loaded_moment_Nm"] / beam[h]
                                            for h, r in result["heights"].items()}
    reference = results[REFERENCE_DECK_MODEL]
    for definition in phis:
        ratios[definition] = {}
        for case in cases:
            girder = references[case["name"]][definition]
            heights = reference[case["name"]].get("heights", {})
            ratios[definition][case["name"]] = {f"{h:g}": girder[h] / r["loaded_moment_Nm"] for h, r in heights.items()}
    margins = {d: min((v for by_h in by_case.values() for v in by_h.values()), default=None)
               for d, by_case in ratios.items()}
    return {"phi_dyn": phi_dyn, "limit_heights_3d_m": limits, "girder_over_slab": ratios,
            "safe_margin": {d: None if m is None else m - 1.0 for d, m in margins.items()},
            "static_shares": shares, "reference_model": REFERENCE_DECK_MODEL}


def deck_verdict(summary: dict) -> list[str]:
    """Page 1's lines: which phi definition is safe for the drop (phi x the girder >= the loaded slab's moment in
    every case and height), and by how much."""
    margins = summary["safe_margin"]
    safe = [d for d, m in margins.items() if m is not None and m >= 0]
    lines = [f"3D deck ({summary['reference_model']}): phi x the single girder against the loaded slab's peak moment"]
    for definition, margin in margins.items():
        if margin is None:
            continue
        word = "safe" if margin >= 0 else "UNSAFE"
        lines.append(f"  {definition}: {word} for the drop: phi x girder is {100 * margin:+.1f} % of the loaded "
                     f"slab's moment at worst")
    if not safe:
        lines.append("  no phi definition is safe for the drop on this deck: use the 3D model's limit heights")
    return lines


def slab_cases(inputs) -> dict:
    """{case name: (its slab, 1-based; the parameter set with the case's deck)} of a slab-bridge study."""
    params, bridge = inputs.params, inputs.bridge
    return {case.name: (case.slab, params.with_deck(bridge.deck(params, case), "the slab file's section and case"))
            for case in bridge.cases}


def run_deck_cases(models, cases: dict, phis: dict, design_Nm: float | None, quick: bool, progress,
                   pool_size: int) -> dict:
    """Every 3D model on every case ({name: (loaded slab 1-based, parameter set with its deck)}): modal_deck
    here first, then the engine decks in worker processes (their limit searches only outside --quick: each is
    minutes; none without a design moment; guided by modal_deck's scan); the beam references (phis: {definition:
    {case: phi}}) and static shares."""
    from models.height_bound import height_bound

    models = checked_deck_models(models)
    progress(f"the deck in 3D ({', '.join(models)}; {len(cases)} case{'s' * (len(cases) > 1)})")
    results, tasks = {REFERENCE_DECK_MODEL: {}}, {}
    for name, (slab, deck_params) in cases.items():
        args = (quick, deck_params, slab - 1, design_Nm, height_bound(deck_params), PHI_DYN_HEIGHTS_M)
        results[REFERENCE_DECK_MODEL][name], scan = deck_case(REFERENCE_DECK_MODEL, *args, design_Nm is not None)
        search = not quick and scan is not None
        tasks |= {(model, name): (model, engine_deck_case, (model, *args, search, scan)) for model in models[1:]}
    done = run_in_workers(tasks, pool_size, lambda key: progress(f"{key[0]} on the deck, {key[1]} done"))
    for model in models[1:]:
        results[model] = {name: done[(model, name)] for name in cases}
    references = {name: beam_references(p, {d: phis[d][name] for d in phis}, PHI_DYN_HEIGHTS_M)
                  for name, (_, p) in cases.items()}
    shares = {name: static_shares(p) for name, (_, p) in cases.items()}
    case_rows = [{"name": name, "slab": slab} for name, (slab, _) in cases.items()]
    summary = deck_summary(case_rows, results, references, shares, phis)
    summary |= {"results": results, "beam_references_Nm": references, "models": list(models),
                "shared_assumptions": list(SHARED_ASSUMPTIONS), "roll_check": roll_check(cases, results[REFERENCE_DECK_MODEL], quick),
                "heights_m": list(PHI_DYN_HEIGHTS_M), "cases": case_rows,
                "engine_limits": "searched" if not quick else "not searched in a --quick run (minutes each)",
                "how_to_add": "--deck-model NAME (mujoco_deck: about 7 s, exudyn_deck: about 9 s per drop)",
                "not_run": [m for m in DECK_MODELS if m not in models]}
    return summary
