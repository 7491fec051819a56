"""--study deck: the parameter file's [deck] in 3D (models/deck.py) beside its single girder carrying phi.

The 3D models (modal_deck; an engine's deck by --deck-model) drop the vehicle on the deck's
wheel lines; beside them the corrected method on the file's girder with the file's phi, and on the whole deck
as one beam (phi_dyn). The loaded slab: the one modal_deck finds governing at the first height of the scan.
"""

from dataclasses import dataclass

from models.cli import DEFAULT_PARAMETER_SET, given, parameters_from_args
from models.errors import ParameterError

from compare.deck3d.pages import deck_page
from compare.deck3d.runs import (
    PHI_DYN_HEIGHTS_M, checked_deck_models, deck_verdict, DEFAULT_DECK_MODELS, run_deck_cases,
)
from compare.flags import flag_lines
from compare.jobs import REPORT_NAME, Job, design_moment, meta, write_pdf_and_json
from compare.registry import GUIDE_MODEL, check_model_inputs, model_runner
from compare.report.frame import cover, verdict_page
from compare.report.parameters import parameter_rows, parameters_page

NAME = "deck"
OPTIONS = {"deck_models"}  # --deck-model: added by the slab-bridge study, shared
CASE = "the file's wheel lines"
DEFINITION = "the file's phi"


@dataclass(frozen=True)
class DeckInputs:
    params: object
    models: tuple[str, ...]
    quick: bool
    design_moment_Nm: float | None
    design_moment_source: str


def add_arguments(parser) -> None:
    """No options of its own: the deck is the parameter file's [deck]; --deck-model is the slab-bridge study's."""


def prepare(args) -> Job:
    args.params = given(args.params, DEFAULT_PARAMETER_SET)
    params = parameters_from_args(args, exit_on_error=False)
    if params.deck is None:
        raise ParameterError(f"--study deck: {params.name} has no [deck] table: expected a parameter file that "
                             "describes its deck (models/README.md), e.g. models/data/cases/seven_slab_deck.toml")
    design, source = design_moment(args, params)
    models = checked_deck_models(given(args.deck_models, DEFAULT_DECK_MODELS))
    for name in models:
        check_model_inputs(name, params, args.quick)
    inputs = DeckInputs(params, models, args.quick, design, source)
    return Job(NAME, params, inputs, args.out, f"{REPORT_NAME}_deck", params.files)


def run(job: Job, files, argv, progress) -> int:
    inputs, params = job.inputs, job.params
    loaded = model_runner("modal_deck", inputs.quick)(params, PHI_DYN_HEIGHTS_M[0]).slabs.governing + 1
    phi = params.bridge.distribution_coefficient
    deck = run_deck_cases(inputs.models, {CASE: (loaded, params)}, {DEFINITION: {CASE: phi}},
                          inputs.design_moment_Nm, inputs.quick, progress, 2)
    girder = [None]
    if inputs.design_moment_Nm is not None:
        girder = [model_runner(GUIDE_MODEL).limit_height(params.with_deck(None, ""), inputs.design_moment_Nm).height_m]
    summary = {"cases": [{"name": CASE, "slab": loaded}], "phi": {DEFINITION: [phi]},
               "limit_heights_m": {DEFINITION: {GUIDE_MODEL: girder}}, "design_moment_Nm": inputs.design_moment_Nm,
               "design_moment_source": inputs.design_moment_source, "deck": deck}
    failures = [{"engine": m, "purpose": "deck", "error": r["error"]} for m, by_case in deck["results"].items()
                for r in by_case.values() if "error" in r]
    data = {"meta": meta(job, argv, progress, inputs.quick, inputs.models) | {"readings": ["mechanics"],
                                                                             "heights_m": list(PHI_DYN_HEIGHTS_M)},
            "parameters": parameter_rows(params), "deck_study": summary, "failures": failures, "flags": [],
            "phi_dyn": deck["phi_dyn"], "limit_heights_3d_m": deck["limit_heights_3d_m"],
            "limit_heights_m": summary["limit_heights_m"]}
    data["verdict"] = verdict(summary, failures)
    write_pdf_and_json(job, files, data, {}, DECK_PAGES, progress)
    return 1 if failures else 0


def verdict(summary: dict, failures: list) -> dict:
    """Page 1: the governing slab's limit height in 3D beside the girder's with the file's phi; is phi safe."""
    deck, moment = summary["deck"], summary["design_moment_Nm"]
    limits = {m: h[0] for m, h in deck["limit_heights_3d_m"].items()}
    girder = summary["limit_heights_m"][DEFINITION][GUIDE_MODEL][0]
    if moment is None:
        headline = "No design moment given: the 3D deck's moments and phi_dyn only (no limit height)"
    elif limits.get("modal_deck") is None:
        bound = deck["results"]["modal_deck"][CASE]["limit"]["searched_up_to_m"]
        headline = (f"The governing slab in 3D does not reach M_s = {moment / 1e3:.1f} kN m up to h = {bound:.3g} m "
                    "(the models' range)")
    else:
        headline = f"Limit height of the governing slab in 3D: {100 * limits['modal_deck']:.1f} cm (modal_deck)"
    lines = deck_verdict(deck)
    if moment is not None:
        lines.append(f"  the girder with the file's phi ({GUIDE_MODEL}): "
                     + ("not reached" if girder is None else f"{100 * girder:.1f} cm"))
    lines += [f"FAILED: {f['error']}" for f in failures]
    rows = [[m, "not reached" if h is None else f"{100 * h:.1f}"] for m, h in limits.items()]
    rows.append([f"{GUIDE_MODEL}, the file's phi", "not reached" if girder is None else f"{100 * girder:.1f}"])
    table = {"title": "Limit bump heights [cm]", "columns": ["model", CASE], "rows": rows}
    return {"headline": headline, "answer": lines, "table": table, "flags": flag_lines([]), "lines": lines}


def _deck_page(figure, data, histories):
    deck_page(figure, data, histories, key="deck_study")


DECK_PAGES = (("Verdict: the deck in 3D", verdict_page), ("Cover: where this report came from", cover),
              ("Parameters", parameters_page), ("The deck in 3D: is phi x the girder safe for the drop?", _deck_page))
