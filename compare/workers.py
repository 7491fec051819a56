"""Slow model runs in worker processes, for a study that makes many (the slab bridge's engine searches, the
engine decks): one pool, one way to report a worker that died, one way to end them on an interrupt."""

import multiprocessing


def run_in_workers(tasks: dict, size: int, done) -> dict:
    """{key: (model name, function, args)} -> {key: function(*args)}, run in `size` spawned processes (a model is
    built in its worker from picklable inputs); a worker that died gives that model's failed run {"error":
    "<model>: worker process failed: ..."}; done(key) as each result is collected. An interrupt (or any error)
    terminates every worker at once. No tasks: no pool."""
    if not tasks:
        return {}
    pool = multiprocessing.get_context("spawn").Pool(size)
    try:
        pending = {key: (model, pool.apply_async(function, args)) for key, (model, function, args) in tasks.items()}
        results = {}
        for key, (model, result) in pending.items():
            try:
                results[key] = result.get()
            except Exception as error:  # a worker that died is a failed run of its model
                results[key] = {"error": f"{model}: worker process failed: {error}"}
            done(key)
        pool.close()
        return results
    finally:
        pool.terminate()  # an interrupt ends every worker at once
        pool.join()
