"""The compiled physics core: pure numba functions on float64 arrays.

Nothing here imports the friendly layer (``squeaklab.*`` outside ``core``); units and
validation live there. Import this package lazily: compiling or loading the cache costs
a fraction of a second that ``squeaklab --help`` should not pay.
"""
from . import _cache

_cache.configure()

from . import layout  # noqa: E402
from .model import evaluate, friction_coefficient, normal_force, write_sample  # noqa: E402
from .rkf45 import derivative, integrate  # noqa: E402

__all__ = ["layout", "evaluate", "friction_coefficient", "normal_force", "write_sample",
           "integrate", "derivative"]
