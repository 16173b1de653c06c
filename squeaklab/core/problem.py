"""The bundles the compiled core passes around: what a run is made of (``Problem``) and the
integration loop's arrays at the current point (``StepArrays``).

numba compiles a ``NamedTuple`` argument as its fields, so a bundle costs nothing at run time
and a kernel takes a handful of arguments instead of two dozen. This module imports no numba:
the friendly layer builds a ``Problem`` (``Setup.problem``) without loading the compiler.
"""
from __future__ import annotations

from typing import NamedTuple

import numpy as np


class Problem(NamedTuple):
    """What a run or a linearization is made of."""
    model: np.ndarray              # the parameter vector (layout MASS_KG ...)
    body: np.ndarray | None        # the body behind the head: None (rigid), 1-D (compliant), 2-D (structure)
    table: np.ndarray              # the gait's forcing spline table (core.forcing)
    knots_per_s: float             # its knots per second
    settings: np.ndarray           # the solver settings (layout SET_*)


class StepArrays(NamedTuple):
    """The loop's arrays, each of the state's n entries (``ev``: layout.N_EV): the current point
    ``y`` and f(t, y) there (``f0``), a trial step's solution ``y_new``, f there (``f_new``) and
    error estimate ``err``, a stage or interpolated state ``y_stage``, and the evaluation record
    of the last evaluation ``ev``. ``f0`` is the method's (its workspace may make it a stage)."""
    y: np.ndarray
    f0: np.ndarray
    y_new: np.ndarray
    f_new: np.ndarray
    err: np.ndarray
    y_stage: np.ndarray
    ev: np.ndarray
