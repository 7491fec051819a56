"""--study slab-bridge: limit heights of a hinge-jointed slab bridge's load cases (from --slabs)."""

from pathlib import Path

from models.cli import given, parameters_from_args
from models.distribution import PHI_DEFINITIONS
from models.files import SHIPPED_DIR
from models.slab_file import load_slab_bridge

from compare.jobs import REPORT_NAME, Job, design_moment, meta, write_pdf_and_json
from compare.report.parameters import parameter_rows
from compare.registry import DECK_MODELS
from compare.deck3d.runs import DEFAULT_DECK_MODELS
from compare.slab_bridge.pages import SLAB_PAGES
from compare.slab_bridge.study import METHOD_READINGS, SlabInputs, run_slab_study, slab_flags, slab_page_one

NAME = "slab-bridge"
OPTIONS = {"slabs", "phi_definitions", "deck_models"}
DEFAULT_SLABS = SHIPPED_DIR / "tan2017_section5_slabs.toml"


def add_arguments(parser) -> None:
    parser.add_argument("--slabs", type=Path, default=None, metavar="FILE",
                        help="slab-bridge description for --study slab-bridge (default: the paper's Sec. 5 bridge)")
    parser.add_argument("--phi-definition", action="append", dest="phi_definitions", default=None,
                        choices=tuple(PHI_DEFINITIONS), help="a phi definition for --study slab-bridge, repeatable "
                        "(default: the slab file's slabs.phi_definition, else every one; models/distribution.py)")
    parser.add_argument("--deck-model", action="append", dest="deck_models", default=None, choices=DECK_MODELS,
                        help="a 3D deck model for --study slab-bridge, --study deck and (on a parameter file with a "
                        "[deck]) --study crossing, repeatable (default: modal_deck, which is always run; mujoco_deck: "
                        "about 7 s, exudyn_deck: about 9 s per 2 s drop)")


def prepare(args) -> Job:
    bridge = load_slab_bridge(given(args.slabs, DEFAULT_SLABS))
    args.params = given(args.params, bridge.parameter_file)
    params = parameters_from_args(args, exit_on_error=False)
    design, source = design_moment(args, params)
    definitions = tuple(given(args.phi_definitions, [bridge.phi_definition] if bridge.phi_definition else PHI_DEFINITIONS))
    decks = tuple(given(args.deck_models, DEFAULT_DECK_MODELS))
    inputs = SlabInputs(params, bridge, args.engines, args.quick, design, source, definitions, decks).check()
    return Job(NAME, params, inputs, args.out, f"{REPORT_NAME}_slab_bridge", params.files + bridge.files)


def run(job: Job, files, argv, progress) -> int:
    slab = run_slab_study(job.inputs, progress)
    # the report is the slab bridge's (every case), not its girder parameter set's alone
    data = {"meta": meta(job, argv, progress, job.inputs.quick, job.inputs.engines) | {
                "case": f"{job.inputs.bridge.name}; girder: {job.params.name}", "readings": list(METHOD_READINGS),
                "heights_m": []},
            "limit_heights_m": slab["limit_heights_m"], "phi": slab["phi"],
            "phi_dyn": slab["deck"]["phi_dyn"], "limit_heights_3d_m": slab["deck"]["limit_heights_3d_m"],
            "parameters": parameter_rows(job.params), "slab_bridge": slab, "failures": slab["failures"],
            "flags": slab_flags(slab["results_by_definition"])}
    data["verdict"] = {"lines": slab["verdict"], **slab_page_one(slab, data["flags"])}
    write_pdf_and_json(job, files, data, {}, SLAB_PAGES, progress)
    return 1 if slab["failures"] else 0
