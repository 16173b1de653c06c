"""squeaklab: why ceramic-on-ceramic hips squeak.

``simulate(config)`` integrates the spatial head-in-cup model over gait cycles;
``load_result(path)`` reads a saved run; ``stability(config)`` maps the linear stability
of steady sliding over the gait; ``critical_friction(config)`` finds the friction at which
it starts to squeak; ``squeak_summary(run)`` answers "does it squeak, at what pitch, in
stance and in swing". ``prepare(config)`` resolves a config once into the ``Setup`` all of
them take. Heavy modules (numba, scipy) load on first use.

The folders follow the data (``docs/architecture.md``): ``inputs`` (config, gait, Setup) ->
``core`` (compiled physics) -> ``simulation`` (driver, result file) and ``linear`` (stability)
-> ``analysis`` (which asks ``linear`` whether friction feeds a tone) -> ``sound`` and
``report`` -> ``sweep`` -> ``commands`` (one module per command); ``base`` holds the plumbing
and ``cli`` the command line.
"""
from __future__ import annotations

__version__ = "0.6.0"

_LAZY = {
    "simulate": ("simulation.driver", "simulate"),
    "load_result": ("simulation.result", "load_result"),
    "Result": ("simulation.result", "Result"),
    "resolve_config": ("inputs.config", "resolve_config"),
    "prepare": ("inputs.setup", "prepare"),
    "Setup": ("inputs.setup", "Setup"),
    "Gait": ("inputs.gait", "Gait"),
    "stability": ("linear.stability", "stability"),
    "critical_friction": ("linear.stability", "critical_friction"),
    "squeak_summary": ("analysis.squeak", "squeak_summary"),
    "track_f0": ("analysis.pitch", "track_f0"),
}
__all__ = [*_LAZY, "__version__"]


def __getattr__(name):
    if name in _LAZY:
        import importlib

        module, attribute = _LAZY[name]
        return getattr(importlib.import_module(f".{module}", __name__), attribute)
    raise AttributeError(f"module 'squeaklab' has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(__all__))
