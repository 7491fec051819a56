"""python -m compare.sweep: a population of bridges and trucks, on dask.distributed, cached case by case.

    python -m compare.sweep --spec models/data/sweeps/girders.toml [--workers 2] [--scheduler ADDRESS] [--out reports]

Runs every case x model of the spec (compare/sweep/spec.py) on a LocalCluster of --workers
processes (one thread each, BLAS pinned to one thread), or on the cluster at --scheduler;
tasks hold about a second of work; every result is cached on disk by its CaseSpec's hash
(OUT/sweep_cache/), so a re-run or an extended spec computes only the new cases; a case
that fails is recorded with its message and the sweep goes on. Writes the set
OUT/bump_audit_sweep/: sweep_cases.csv (every case x model), sweep_errors.csv (every
method reading against the verified model of its case), sweep.json, sweep.pdf.
"""

import os
import sys
import time
from pathlib import Path

from models import interrupts
from models.cli import add_version_argument, argument_parser, fail, interruptible
from models.errors import ParameterError
from models.runtime import THREAD_VARIABLES

from compare.report.output import ReportSet, write_csv, write_json
from compare.sweep.cases import Cache, batches, estimated_cost_s, run_batch
from compare.sweep.spec import case_specs, load_spec, result_count
from compare.sweep.summary import error_rows, summary

NAME = "bump_audit_sweep"


def parse_args(argv):
    parser = argument_parser("compare.sweep", description=__doc__.splitlines()[0])
    add_version_argument(parser)
    parser.add_argument("--spec", type=Path, required=True, help="sweep spec (TOML; compare/sweep/spec.py)")
    parser.add_argument("--workers", type=int, default=2, help="LocalCluster worker processes (default 2)")
    parser.add_argument("--scheduler", default=None, metavar="ADDRESS", help="an existing dask scheduler to use")
    parser.add_argument("--out", type=Path, default=Path("reports"), help="output folder (default reports/)")
    parser.add_argument("--yes", action="store_true",
                        help=f"run a sweep of more than {MAX_RESULTS_UNASKED} case x model results")
    return parser.parse_args(argv)


class ProgressBar:
    """[#####-----] done/total cases, elapsed and the time left, on one stderr line.

    The time left is the elapsed time scaled by the estimated work left (compare/sweep/cases.py:
    an engine case costs far more than a reading), not by the count of cases left.
    """

    def __init__(self, cases, stream=None):
        self.total, self.done, self.start = len(cases), 0, time.perf_counter()
        self.stream = sys.stderr if stream is None else stream
        self.work, self.work_done = sum(map(estimated_cost_s, cases)), 0.0

    def advance(self, cases) -> None:
        self.done += len(cases)
        self.work_done += sum(map(estimated_cost_s, cases))
        elapsed = time.perf_counter() - self.start
        left = max(0.0, elapsed / self.work_done * (self.work - self.work_done)) if self.work_done else float("nan")
        filled = int(30 * self.work_done / max(self.work, 1e-12))
        self.stream.write(f"\r[{'#' * filled}{'-' * (30 - filled)}] {self.done}/{self.total} case x model results  "
                          f"{elapsed:6.1f} s, about {left:6.1f} s left")
        self.stream.flush()
        if self.done >= self.total:
            self.stream.write("\n")


SCHEDULER_TIMEOUT_S = 5
POLL_S = 2.0             # how often a waiting sweep checks that its cluster still has workers (at most)

SECONDS_PER_RESULT = 0.14  # the shipped sweep: 3100 results in 7.4 min on 2 workers


def client_for(scheduler: str | None, workers: int, timeout_s: float = SCHEDULER_TIMEOUT_S):
    """A dask Client: of the cluster at `scheduler`, else of a new LocalCluster (one thread per worker)."""
    import dask
    from distributed import Client, LocalCluster

    if scheduler:
        try:
            return Client(scheduler, timeout=timeout_s), None
        except (OSError, TimeoutError, ValueError, TypeError) as error:
            raise ParameterError(f"--scheduler {scheduler!r}: no dask scheduler answered within {timeout_s:g} s "
                                 f"({type(error).__name__}: {error}); expected the address of a running scheduler, "
                                 "e.g. tcp://127.0.0.1:8786, or leave --scheduler out for a local cluster") from None
    threads = {name: os.environ.get(name, "1") for name in THREAD_VARIABLES}  # the command's (models/runtime.py)
    environment = dask.config.get("distributed.nanny.pre-spawn-environ", {}) | threads
    with dask.config.set({"distributed.nanny.pre-spawn-environ": environment}):
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=":0")
    client = Client(cluster)
    print(f"dask dashboard: {client.dashboard_link}", file=sys.stderr)
    return client, cluster


def run_sweep(spec, cache_folder, scheduler=None, workers: int = 2, client=None, progress=sys.stderr,
              workers_lost_s: float = 30.0) -> dict:
    """Every record of the spec (from the cache where present) and how many were computed now.

    client: a dask Client to use (else one of the cluster at `scheduler`, else of a new LocalCluster).
    """
    cases = case_specs(spec)
    cache = Cache(cache_folder)
    todo = [case for case in cases if cache.get(case) is None]
    if todo:
        own, cluster = client is None, None
        try:
            if own:
                with interrupts.deferred():  # a signal while the cluster starts ends the run once it has started
                    client, cluster = client_for(scheduler, workers)
            _compute(client, todo, cache, ProgressBar(todo, progress) if progress else None, workers_lost_s)
        finally:
            if own:
                with interrupts.deferred():
                    _close(client, cluster)
    return {"records": [cache.get(case) for case in cases], "computed": len(todo), "cached": len(cases) - len(todo)}


def _close(client, cluster) -> None:
    if client is not None:
        client.close()
    if cluster is not None:
        cluster.close()


class SweepError(RuntimeError):
    """The sweep could not go on (its cluster lost every worker); the cache keeps what finished."""


def _compute(client, todo, cache, bar, workers_lost_s: float = 30.0) -> None:
    """Run the batches; each finished one is cached at once. With no worker left for workers_lost_s (the
    cluster's workers died or were stopped) the sweep ends with a SweepError, the cache keeping what finished."""
    from distributed import TimeoutError as DaskTimeout
    from distributed import wait

    groups = batches(todo)
    futures = client.map(run_batch, groups, pure=False)
    group_of = {future.key: group for future, group in zip(futures, groups)}
    pending, lost_since = set(futures), None
    poll_s = min(POLL_S, workers_lost_s / 2)  # the stated time kept to within half of itself
    while pending:
        try:
            done, pending = wait(pending, timeout=poll_s, return_when="FIRST_COMPLETED")
        except DaskTimeout:
            done = set()
        for future in done:
            for record in future.result():
                cache.put(record)
            if bar:
                bar.advance(group_of[future.key])
        if done or client.scheduler_info()["workers"]:
            lost_since = None
            continue
        lost_since = lost_since or time.perf_counter()
        if time.perf_counter() - lost_since > workers_lost_s:
            raise SweepError(f"the sweep's cluster has had no worker for {workers_lost_s:g} s ({len(pending)} batches "
                                 "left): the workers died or were stopped; the results finished so far are in the "
                                 "cache, a re-run computes only the rest")


MAX_RESULTS_UNASKED = 20000  # a larger sweep runs only with --yes (the shipped one: 3100 results, about 7 min)


@interruptible(message="interrupted: the results finished so far stay in the cache; nothing else written")
def main(argv=None) -> int:
    args = parse_args(argv)
    try:
        spec = load_spec(args.spec)
        if args.workers < 1:
            raise ParameterError(f"--workers {args.workers}: expected a whole number >= 1")
        results = result_count(spec)
        if results > MAX_RESULTS_UNASKED and not args.yes:
            raise ParameterError(f"{args.spec}: {results} case x model results (about {results * SECONDS_PER_RESULT / 60:.0f} "
                                 f"min on 2 workers at the shipped sweep's pace): expected at most "
                                 f"{MAX_RESULTS_UNASKED} unless --yes is given")
    except ValueError as error:
        fail(str(error))
    start = time.perf_counter()
    try:
        result = run_sweep(spec, args.out / "sweep_cache", args.scheduler, args.workers)
    except ParameterError as error:
        fail(str(error))
    except OSError as error:
        fail(f"--out {str(args.out)!r}: cannot keep the sweep's cache there ({error.strerror or error}: "
             f"{error.filename or args.out / 'sweep_cache'}); expected a writable folder")
    except SweepError as error:
        print(f"error: {error}", file=sys.stderr)
        return 1
    errors = error_rows(spec, result["records"])
    data = {"meta": _meta(spec, argv), "spec": spec.path, "name": spec.name, "computed": result["computed"],
            "cached": result["cached"], "run_time_s": time.perf_counter() - start,
            **summary(spec, result["records"], errors)}
    from compare.sweep.pages import sweep_verdict, write_sweep_report

    data["verdict"] = sweep_verdict(spec, data)
    report = ReportSet(args.out, NAME)
    try:
        with report as files:
            write_csv(files.path("sweep_cases.csv"), _columns(result["records"]))
            write_csv(files.path("sweep_errors.csv"), _columns(errors))
            write_sweep_report(files.path("sweep.pdf"), spec, data, errors)
            write_json(files.path("sweep.json"), data)
            files.commit()
    except KeyboardInterrupt:  # a signal after the commit leaves the new set and the run's own exit code
        if not report.committed:
            raise
    except OSError as error:
        print(f"error: --out {str(args.out)!r}: the report set could not be written ({error.strerror or error}); "
              "the cache keeps every result: a re-run into a writable folder only writes the report", file=sys.stderr)
        return 1
    failed = sum(1 for record in result["records"] if record["status"] == "failed")
    verdict = data["verdict"]
    print("\n".join([verdict["headline"], *verdict["answer"], *verdict["flags"]]))
    print(f"{result['computed']} computed, {result['cached']} from the cache, {failed} failed; wrote {args.out / NAME}/",
          file=sys.stderr)
    if failed and failed == len(result["records"]):
        print(f"error: every one of the {failed} case x model results failed (sweep.json: failures)", file=sys.stderr)
        return 1
    return 0


def _meta(spec, argv) -> dict:
    from compare.report.provenance import git_commit, software_versions, tool_version, utc_now

    return {"case": f"sweep {spec.name} ({spec.path})", "git_commit": git_commit(), "date": utc_now(),
            "quick": spec.quick, "tool_version": tool_version(), "versions": software_versions(),
            "command": "python -m compare.sweep " + " ".join(sys.argv[1:] if argv is None else argv),
            "base_file": spec.base_file, "base_sha256": spec.base_sha256}


def _columns(rows: list[dict]) -> dict[str, list]:
    """Rows as CSV columns (the union of the rows' keys; empty where a row has none)."""
    names = list(dict.fromkeys(key for row in rows for key in row))
    return {name: ["" if row.get(name) is None else row.get(name, "") for row in rows] for name in names}


if __name__ == "__main__":
    sys.exit(main())
