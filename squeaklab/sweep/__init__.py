"""Design sweeps: many runs over any config keys, locally or on a dask cluster, resumable.

``build_spec`` turns a base config and axes into cases; ``run_sweep`` runs (or resumes) them
into a folder of case files, ``summary.csv``, ``sweep.json`` and figures (``commands.sweep`` does
both, as ``squeaklab sweep`` does).
"""
from .run import CriticalSearch, SweepOutcome, run_sweep
from .spec import SweepSpec, build_spec

__all__ = ["CriticalSearch", "SweepOutcome", "SweepSpec", "build_spec", "run_sweep"]
