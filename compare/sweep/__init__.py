"""Population sweeps on Dask (python -m compare.sweep): a spec, its cases, the cache, the summary and pages."""
