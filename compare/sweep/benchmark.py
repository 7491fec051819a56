"""python -m compare.sweep.benchmark: the sweep's speed figures, measured in one run (not a test).

Target: the shipped spec (models/data/sweeps/girders.toml: 1000 cases of three method readings,
50 of each engine, every model at its own limit height) in <= 10 min on 2 cores; the
speed-up of 2 workers over 1, measured on a subset of the same spec in the same run.
Every run starts from an empty cache.
"""

import dataclasses
import tempfile
import time
from pathlib import Path

from models.cli import add_version_argument, argument_parser
from models.files import SWEEPS_DIR

from compare.sweep.command import run_sweep
from compare.sweep.spec import load_spec

SHIPPED = SWEEPS_DIR / "girders.toml"


def timed_sweep_s(spec, workers: int) -> tuple[float, dict]:
    with tempfile.TemporaryDirectory() as folder:
        start = time.perf_counter()
        result = run_sweep(spec, Path(folder) / "cache", workers=workers, progress=None)
        return time.perf_counter() - start, result


def main(argv=None) -> None:
    parser = argument_parser("compare.sweep.benchmark", description=__doc__.splitlines()[0])
    add_version_argument(parser)
    parser.add_argument("--spec", type=Path, default=SHIPPED, help="sweep spec (default: the shipped one)")
    parser.add_argument("--subset-cases", type=int, default=100, help="cases of the 1-vs-2-worker subset")
    parser.add_argument("--subset-engine-cases", type=int, default=4, help="engine cases of the subset")
    parser.add_argument("--skip-full", action="store_true", help="only the 1-vs-2-worker subset")
    args = parser.parse_args(argv)
    spec = load_spec(args.spec)
    subset = dataclasses.replace(spec, cases=args.subset_cases, engine_cases=args.subset_engine_cases)
    one, _ = timed_sweep_s(subset, 1)
    two, result = timed_sweep_s(subset, 2)
    print(f"subset ({len(result['records'])} case x model results): 1 worker {one:.1f} s, 2 workers {two:.1f} s, "
          f"speed-up {one / two:.2f}x (cluster start-up included)")
    if not args.skip_full:
        seconds, result = timed_sweep_s(spec, 2)
        failed = sum(record["status"] == "failed" for record in result["records"])
        print(f"full spec {spec.name}: {len(result['records'])} results ({failed} failed) in {seconds:.1f} s "
              f"= {seconds / 60:.1f} min on 2 workers (target <= 10 min)")


if __name__ == "__main__":
    main()
