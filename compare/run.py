"""python -m compare.run: the audit of the paper's method against the multibody models.

Runs the case (default: the paper's Section 4.1 validation case at h = 0.20 and
0.25 m) with the analytic method (every reading) and both engines, and writes to
--out a PDF report, a JSON file with every number the PDF shows, and CSV time
histories. Exit code 0 when every model ran, 1 when an engine failed (the report is
still written and shows the failure), 2 on bad input.
"""

import argparse
import sys
from pathlib import Path

from analytic import PRESETS
from models.cli import DEFAULT_PARAMETER_SET, add_parameter_arguments, fail, parameters_from_args
from models.slab_bridge import SlabBridgeError, load_slab_bridge

from .engines import ENGINE_NAMES
from .output import write_csv, write_json
from .provenance import git_commit, software_versions, utc_now
from .report import write_report
from .slab_report import SLAB_PAGES
from .slab_study import METHOD_READINGS, run_slab_study
from .study import Progress, run_study

UNIT_SUFFIXES = (("_kg_m3", "kg/m^3"), ("_kg_m2", "kg m^2"), ("_N_s_m", "N s/m"), ("_m_s2", "m/s^2"), ("_N_m", "N/m"),
                 ("_Nm", "N m"), ("_Pa", "Pa"), ("_kg", "kg"), ("_m4", "m^4"), ("_m2", "m^2"), ("_m", "m"))
REPORT_NAME = "bump_audit"
STUDIES = ("validation", "slab-bridge")
DEFAULT_SLABS = Path(__file__).resolve().parent.parent / "models" / "tan2017_section5_slabs.toml"


def parse_args(argv):
    parser = argparse.ArgumentParser(prog="python -m compare.run", description=__doc__.splitlines()[0],
                                     epilog="Readings: see python -m analytic --help.")
    add_parameter_arguments(parser, height=False, default=None)
    parser.add_argument("--study", choices=STUDIES, default=STUDIES[0],
                        help="validation: the paper's Sec. 4.1 check (default); slab-bridge: its Sec. 5 limit "
                        "heights of the 5-slab bridge and Eq. 19 (parameters from --slabs)")
    parser.add_argument("--slabs", type=Path, default=DEFAULT_SLABS, metavar="FILE",
                        help="slab-bridge description for --study slab-bridge (default: the paper's Sec. 5 bridge)")
    parser.add_argument("--heights", type=_heights, default=None, metavar="H1,H2",
                        help="bump heights [m] (default: the parameter file's test.bump_heights_m)")
    parser.add_argument("--engines", type=_names(ENGINE_NAMES), default=ENGINE_NAMES, metavar="E1,E2",
                        help=f"engines to run, of {', '.join(ENGINE_NAMES)} (default: all)")
    parser.add_argument("--readings", type=lambda text: tuple(text.split(",")), default=tuple(PRESETS),
                        metavar="R1,R2", help=f"readings of the method (default: {', '.join(PRESETS)}); "
                        "a reading may add choices after ';', e.g. consistent;eq16_impact=vehicle_at_rest")
    parser.add_argument("--out", type=Path, default=Path("reports"), help="output folder (default: reports/)")
    parser.add_argument("--quick", action="store_true", help="coarse engine settings for a fast look (marked on every page)")
    return parser.parse_args(argv)


def _heights(text):
    try:
        values = tuple(float(part) for part in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"--heights {text!r}: expected comma-separated numbers in m") from None
    if any(not 0 <= h < float("inf") for h in values):
        raise argparse.ArgumentTypeError(f"--heights {text!r}: expected heights >= 0 m")
    return values


def _names(allowed):
    def parse(text):
        names = tuple(part.strip() for part in text.split(",") if part.strip())
        unknown = [n for n in names if n not in allowed]
        if unknown:
            raise argparse.ArgumentTypeError(f"unknown engine {unknown[0]!r}; expected some of {', '.join(allowed)}")
        return names
    return parse


def unit_of(key: str) -> str:
    return next((unit for suffix, unit in UNIT_SUFFIXES if key.endswith(suffix)), "-")


def parameter_rows(params) -> list[dict]:
    return [{"key": key, "value": value, "unit": unit_of(key), "source": params.sources.get(key, "")}
            for key, value in params.values().items() if value is not None]


def main(argv=None) -> int:
    args = parse_args(argv)
    if args.study == "slab-bridge":
        return run_slab_bridge(args)
    args.params = args.params or DEFAULT_PARAMETER_SET
    params = parameters_from_args(args)
    heights = args.heights or params.test.bump_heights_m
    readings = tuple(r.replace(";", ",") for r in args.readings)
    progress = Progress()
    try:
        results, histories = run_study(params, heights, args.engines, readings, args.quick, progress)
    except ValueError as error:
        fail(str(error))
    results["meta"] = meta(params, args, progress, heights_m=list(heights), readings=list(readings))
    results["parameters"] = parameter_rows(params)
    results["histories_csv"] = write_histories(args.out, histories)
    progress("writing the report")
    writing = progress.elapsed_s
    write_report(args.out / f"{REPORT_NAME}.pdf", results, histories)
    results["timings_s"]["report (PDF, CSV)"] = progress.elapsed_s - writing
    results["meta"]["run_time_s"] = progress.elapsed_s
    write_json(args.out / f"{REPORT_NAME}.json", results)
    progress(f"wrote {args.out / REPORT_NAME}.pdf, .json and {len(histories)} CSV files")
    return 1 if results["failures"] else 0


def meta(params, args, progress, **extra) -> dict:
    return {"case": params.name, "citation": params.citation, "quick": args.quick, "engines": list(args.engines),
            "versions": software_versions(), "git_commit": git_commit(), "date": utc_now(),
            "run_time_s": progress.elapsed_s, "heights_m": [], "readings": [], **extra}


def run_slab_bridge(args) -> int:
    """The Section 5 study: its own PDF and JSON (bump_audit_slab_bridge.*)."""
    try:
        bridge = load_slab_bridge(args.slabs)
    except SlabBridgeError as error:
        fail(str(error))
    args.params = args.params or bridge.parameter_file
    params = parameters_from_args(args)
    progress = Progress()
    try:
        slab = run_slab_study(params, bridge, args.engines, args.quick, progress)
    except (ValueError, SlabBridgeError) as error:
        fail(str(error))
    data = {"meta": meta(params, args, progress, readings=list(METHOD_READINGS), slab_file=str(args.slabs)),
            "parameters": parameter_rows(params), "slab_bridge": slab, "failures": []}
    name = f"{REPORT_NAME}_slab_bridge"
    progress("writing the report")
    write_report(args.out / f"{name}.pdf", data, {}, pages=SLAB_PAGES)
    data["meta"]["run_time_s"] = progress.elapsed_s
    write_json(args.out / f"{name}.json", data)
    progress(f"wrote {args.out / name}.pdf and .json")
    return 1 if slab["failures"] else 0


def write_histories(folder: Path, histories: dict) -> list[str]:
    names = []
    for (height, model), columns in histories.items():
        name = f"{REPORT_NAME}_h{height}_{model.replace('[', '_').replace(']', '')}.csv"
        write_csv(folder / name, columns)
        names.append(name)
    return names


if __name__ == "__main__":
    sys.exit(main())
