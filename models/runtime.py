"""The one runtime set-up of every entry point: BLAS and OpenMP thread pools of one thread.

The suite's linear algebra is on small matrices (20 x 20 modal systems, 120 x 1960 SVDs):
beside one other busy process on a 2-core machine, two BLAS threads spinning over them made
the paper reading's 2 s response 14 ms instead of 1.5 ms. Every command therefore runs with
one thread per pool, and so do the processes it starts (the slab study's workers, a sweep's
Dask workers: the environment is inherited). A user who sets OMP_NUM_THREADS,
OPENBLAS_NUM_THREADS or MKL_NUM_THREADS keeps their setting.
"""

import os

THREAD_VARIABLES = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")


def pin_threads() -> dict:
    """One thread per BLAS/OpenMP pool unless the user chose otherwise; returns the setting in force."""
    chosen = {name: os.environ[name] for name in THREAD_VARIABLES if name in os.environ}
    if chosen:
        return {"threads": chosen, "chosen_by": "the user's environment"}
    from threadpoolctl import threadpool_limits

    for name in THREAD_VARIABLES:
        os.environ[name] = "1"
    threadpool_limits(limits=1)
    return {"threads": {name: "1" for name in THREAD_VARIABLES}, "chosen_by": "bump-audit (one thread per pool)"}


def thread_setting() -> dict:
    """The pools' current setting, as pin_threads reports it (for benchmarks and report provenance)."""
    from threadpoolctl import threadpool_info

    return {"environment": {name: os.environ.get(name) for name in THREAD_VARIABLES},
            "pools": sorted({(pool["internal_api"], pool["num_threads"]) for pool in threadpool_info()})}
