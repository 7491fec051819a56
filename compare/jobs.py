"""The study contract of `python -m compare.run`: a study is a module with

    NAME                      the --study value
    OPTIONS                   the argparse dests of its own options (add_arguments adds them)
    add_arguments(parser)     its own options
    prepare(args) -> Job      every input checked before any computation (a ValueError names the first bad one)
    run(job, files, argv, progress) -> int
                              its models run through the registry, its report set written into `files`;
                              the exit code (0, or 1 when a model failed: the set still shows every result)

compare/run.py dispatches over a table of these; this module holds what they share.
"""

import shlex
from dataclasses import dataclass
from pathlib import Path

from models.errors import ParameterError

from compare.report.frame import write_report
from compare.report.output import write_json
from compare.report.provenance import git_commit, software_versions, tool_version, utc_now

REPORT_NAME = "bump_audit"


@dataclass
class Job:
    """A checked run: everything is validated before it is made."""

    study: str
    params: object
    inputs: object
    out: Path
    name: str
    files: tuple
    animate: bool = False


DROP_TIME_ORIGIN = ("every history starts at the model's release of the obstacle; plots and the CSV column "
                    "time_from_first_rear_landing_s put t = 0 at each model's first rear-tire landing")


def meta(job: Job, argv, progress, quick: bool, engines, time_origin: str = DROP_TIME_ORIGIN) -> dict:
    return {"case": job.params.name, "citation": job.params.citation, "quick": quick, "engines": list(engines),
            "study": job.study, "command": " ".join(["python -m compare.run", shlex.join(argv)]).strip(),
            "tool_version": tool_version(),
            "input_files": [{"path": p, "sha256": h} for p, h in job.files],
            "versions": software_versions(), "git_commit": git_commit(), "date": utc_now(),
            "run_time_s": progress.elapsed_s,
            "time_origin": time_origin}


def write_pdf_and_json(job: Job, files, data: dict, histories: dict, pages, progress) -> None:
    """The study's PDF and JSON into the set (the JSON last, with the run's time)."""
    progress("writing the report")
    write_report(files.path(f"{job.name}.pdf"), data, histories, pages)
    data["meta"]["run_time_s"] = progress.elapsed_s
    write_json(files.path(f"{job.name}.json"), data)


def design_moment(args, params) -> tuple[float | None, str]:
    """M_s from --design-moment or the file; a ParameterError when --design-moment meets a design-moment table
    (the table governs every section, a single number would silently override or be overridden)."""
    if args.design_moment is not None:
        if params.bridge.design_moment_envelope == "table" or params.bridge.design_moment_envelope_Nm is not None:
            raise ParameterError(f"--design-moment {args.design_moment}: the parameter file gives a design-moment "
                                 "table (bridge.design_moment_envelope_x_m / _Nm), which governs; expected one of "
                                 "the two: drop --design-moment, or --set bridge.design_moment_envelope=midspan "
                                 "without the table")
        return args.design_moment, "--design-moment"
    in_file = params.bridge.design_moment_Nm
    return in_file, (params.sources.get("bridge.design_moment_Nm", "") if in_file is not None else "")
