"""Batch studies: the cartesian product of scenario values, run locally or on Dask."""
