"""Validate a study, schedule its runs (in process or on Dask) and commit each run."""
