"""The recorded method-vs-engine errors that CI guards (tests/baselines/section41_errors.json).

    python -m compare.validation.baseline          # print the live errors
    python -m compare.validation.baseline --write  # record them on purpose, after a model change

The errors are computed by compare.validation.study.error_rows, the function the report uses.
"""

import io
import json
import sys
from pathlib import Path

from models import builtin_parameter_file, load_parameters
from models.cli import add_version_argument, argument_parser

from compare.registry import ENGINE_NAMES
from compare.keys import height_key
from compare.validation.study import Progress, Study, StudyInputs, error_rows

BASELINE_PATH = Path(__file__).resolve().parents[2] / "tests" / "baselines" / "section41_errors.json"


def live_errors(progress=None) -> dict:
    """{engine: {height: method_error of the peak deflection, default reading}} for Sec. 4.1."""
    params = load_parameters(builtin_parameter_file("tan2017_section41"))
    inputs = StudyInputs(params, params.test.bump_heights_m, ENGINE_NAMES, ("paper",))
    study = Study(inputs, progress or Progress(io.StringIO()))
    errors = {}
    for row in error_rows(study):
        if row["quantity"] == "peak_midspan_deflection_m":
            errors.setdefault(row["engine"], {})[height_key(row["height_m"])] = row["method_error"]
    return errors


def main(argv=None) -> None:
    parser = argument_parser("compare.validation.baseline", description=__doc__.splitlines()[0])
    add_version_argument(parser)
    parser.add_argument("--write", action="store_true", help=f"record the live errors in {BASELINE_PATH}")
    args = parser.parse_args(argv)
    errors = live_errors(Progress())
    text = json.dumps({"reading": "paper", "quantity": "peak_midspan_deflection_m",
                       "definition": "(method - engine) / engine", "method_error": errors}, indent=2)
    if args.write:
        BASELINE_PATH.parent.mkdir(parents=True, exist_ok=True)
        BASELINE_PATH.write_text(text + "\n")
    print(text)


if __name__ == "__main__":
    sys.exit(main())
