"""python -m compare.limit: the limit bump height (Eq. 18) by every model, as a table or JSON.

    python -m compare.limit --params my_bridge.toml --design-moment 1.5e6
    python -m compare.limit --params tan2017_section5 --model analytic[paper] --model exudyn --json

M_s is the girder's design live-load moment [N m]: it is compared with the vehicle-induced
mid-span moment (static + dynamic), the girder's self-weight excluded (Eq. 18).
"""

import json
import sys

from models.cli import (add_parameter_arguments, add_version_argument, argument_parser, fail, given, interruptible,
                        json_default, parameters_from_args)
from models.errors import ParameterError
from models.height_bound import height_bound

from compare.registry import (
    ENGINE_NAMES, PRESETS, check_model_inputs, checked_model_name, method_guide, method_name, model_entry,
)

DEFAULT_MODELS = (method_name("paper"), method_name("mechanics"), *ENGINE_NAMES)


def parse_args(argv):
    parser = argument_parser("compare.limit", description=__doc__.splitlines()[0])
    add_version_argument(parser)
    add_parameter_arguments(parser, height=False)
    parser.add_argument("--design-moment", type=float, default=None, metavar="M",
                        help="design moment M_s [N m] (default: bridge.design_moment_Nm of the parameter file)")
    parser.add_argument("--model", action="append", dest="models", default=None, metavar="MODEL",
                        help=f"a model, repeatable (default: {', '.join(DEFAULT_MODELS)}): an engine "
                        f"({', '.join(ENGINE_NAMES)}) or a reading of the method, analytic[<reading>] (a preset of "
                        f"{', '.join(PRESETS)}, optionally with choices, e.g. analytic[consistent,eq16_impact=continuous])")
    parser.add_argument("--max-height", type=float, default=None, metavar="H",
                        help="upper end of the search [m] (default and largest: the models' range, a sin(0.245 rad), "
                        "where the initial pitch leaves the linear half-car)")
    parser.add_argument("--quick", action="store_true", help="coarse engine settings")
    parser.add_argument("--json", action="store_true", help="print JSON instead of the table")
    return parser.parse_args(argv)


def check_inputs(args):
    """(params, design moment, models) or a ParameterError / ValueError naming the bad input."""
    params = parameters_from_args(args, exit_on_error=False)
    design = args.design_moment if args.design_moment is not None else params.bridge.design_moment_Nm
    if design is None:
        raise ParameterError("no design moment: give bridge.design_moment_Nm in the parameter file or "
                             "--design-moment (N m, the girder's design live-load moment)")
    if not 0 < design < float("inf"):
        raise ParameterError(f"--design-moment {design}: expected a finite moment > 0 N m")
    height_bound(params, args.max_height)
    models = tuple(checked_model_name(name) for name in given(args.models, DEFAULT_MODELS))
    if len(set(models)) != len(models):
        raise ParameterError(f"--model: {list(models)} names a model twice")
    for model in models:
        if model_entry(model).simulate is None:
            raise ParameterError(f"--model {model}: runs crossings only, not the drop the limit height is of")
        check_model_inputs(model, params, args.quick)
    return params, design, models


def limits(params, design: float, models, quick: bool = False, max_height_m=None) -> dict:
    """{model: LimitHeight summary}: each model's first crossing and every interval above M_s; the engines
    guided by the corrected method's scan (computed once)."""
    bound = height_bound(params, max_height_m)
    guided = [model_entry(name) for name in models if model_entry(name).limit is None]
    guide = method_guide(params, design, bound) if guided else None
    result = {}
    for name in models:
        entry = model_entry(name)
        result[name] = entry.limit_height(params, design, entry.settings(quick), bound, guide).summary()
    return result


def table(found: dict, design: float) -> str:
    lines = [f"limit bump height for M_s = {design / 1e3:.1f} kN m (Eq. 18: the first height that reaches it)",
             f"{'model':<40} {'h_lim':>28} {'dM/dh [kN m/m]':>15} {'1 % of M_s [cm]':>16} {'runs':>5}"]
    for model, row in found.items():
        slope = f"{row['moment_slope_Nm_per_m'] / 1e3:.0f}" if row["moment_slope_Nm_per_m"] else "-"
        percent = f"{100 * row['height_per_percent_m']:.2f}" if row["height_per_percent_m"] else "-"
        lines.append(f"{model:<40} {row['text']:>28} {slope:>15} {percent:>16} {row['evaluations']:>5}")
    lines.append("")
    for model, row in found.items():
        flag = "  NON-MONOTONIC MOMENT" if row["non_monotonic"] else ""
        below = (f"; largest M/M_s below: {row['largest_ratio_below']:.4f} ({row['evaluations_below']} runs)"
                 if row["largest_ratio_below"] is not None else "")
        lines.append(f"{model}: {row['intervals_text']}{below}{flag}")
    bound = next(iter(found.values()), None)
    if bound:
        lines.append(f"searched up to h = {bound['searched_up_to_m']:.3g} m: {bound['bound_reason']}")
    return "\n".join(lines)


@interruptible
def main(argv=None) -> int:
    args = parse_args(argv)
    try:
        params, design, models = check_inputs(args)
    except ValueError as error:
        fail(str(error))
    found = limits(params, design, models, args.quick, args.max_height)
    if args.json:
        print(json.dumps({"design_moment_Nm": design, "limits": found}, indent=2, default=json_default, allow_nan=False))
    else:
        print(table(found, design))
    return 0


if __name__ == "__main__":
    sys.exit(main())
