"""squeaklab: why ceramic-on-ceramic hips squeak.

``simulate(config)`` integrates the spatial head-in-cup model over gait cycles;
``load_result(path)`` reads a saved run. Heavy modules (numba, scipy) load on first use.
"""
from __future__ import annotations

__version__ = "0.1.0"
__all__ = ["simulate", "load_result", "resolve_config", "Gait", "Result", "__version__"]


def __getattr__(name):
    if name == "simulate":
        from .simulation import simulate
        return simulate
    if name == "load_result":
        from .results import load_result
        return load_result
    if name == "Result":
        from .results import Result
        return Result
    if name == "resolve_config":
        from .config import resolve_config
        return resolve_config
    if name == "Gait":
        from .gait import Gait
        return Gait
    raise AttributeError(f"module 'squeaklab' has no attribute {name!r}")
