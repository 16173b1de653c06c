"""Adaptive Runge-Kutta-Fehlberg 4(5), explicit, compiled: ``solver.method = "rkf45"``, the
reference method.

The method is its tableau (C, A, B, E below, as in scipy's ``rk.py``) plus one generic
embedded step. We propagate the 5th-order solution (local extrapolation) and control the
error of the embedded 4th-order one, as Shampine & Watts' RKF45 code does. Step control,
dense output and contact onsets are those of ``common``.
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from . import layout as L
from . import common, contact
from .common import combine_stages, stage_sum
from .jit import implements, kernel
from .model import rhs

# Fehlberg (1969), formula 2 of table III.
RKF45_C = np.array([0.0, 1 / 4, 3 / 8, 12 / 13, 1.0, 1 / 2])
RKF45_A = np.array([
    [0.0, 0.0, 0.0, 0.0, 0.0],
    [1 / 4, 0.0, 0.0, 0.0, 0.0],
    [3 / 32, 9 / 32, 0.0, 0.0, 0.0],
    [1932 / 2197, -7200 / 2197, 7296 / 2197, 0.0, 0.0],
    [439 / 216, -8.0, 3680 / 513, -845 / 4104, 0.0],
    [-8 / 27, 2.0, -3544 / 2565, 1859 / 4104, -11 / 40],
])
RKF45_B5 = np.array([16 / 135, 0.0, 6656 / 12825, 28561 / 56430, -9 / 50, 2 / 55])
RKF45_B4 = np.array([25 / 216, 0.0, 1408 / 2565, 2197 / 4104, -1 / 5, 0.0])
RKF45_E = RKF45_B5 - RKF45_B4
RKF45_WEIGHTS = np.array([RKF45_B5, RKF45_E])   # the solution's weights, then the error's
ERROR_EXPONENT = -1.0 / 5.0   # the error estimate is of order 4: h^(4+1)
N_STAGES = 6


class RKF45(NamedTuple):
    """Runge-Kutta-Fehlberg 4(5) (the tableau is fixed; no parameters)."""


class RKF45Work(NamedTuple):
    """The stages k (N_STAGES, n); k[0] is the loop's f0 (f(t, y) of one step is the first stage
    of the next: no copy)."""
    k: np.ndarray


@kernel
def rk_stages(t, h, carried, problem, y, k, y_new, err, ev, track_penetration):
    """One embedded step from (t, y), with k[0] = f(t, y).

    Writes the 5th-order solution into ``y_new`` and the error estimate into ``err``; the stage
    states are formed in ``y_new`` too, before the solution replaces them (a kernel of ten
    arguments: the fewer words a call passes, the cheaper the step). Returns the deepest
    contact depth over the stages when ``track_penetration`` is set (else -inf): Fehlberg's
    stage 2 has zero weight in both solutions, so a contact force felt only there would be
    invisible to the error estimate.
    """
    n = y.shape[0]
    deepest = -math.inf
    for s in range(1, N_STAGES):
        for i in range(n):
            y_new[i] = y[i] + h * stage_sum(RKF45_A, s, k, s, i)
        if track_penetration:
            deepest = max(deepest, contact.depth(y_new, problem.model))
        rhs(t + RKF45_C[s] * h, y_new, carried, problem, ev, k[s])
    combine_stages(y, k, RKF45_WEIGHTS, h, y_new, err)
    return deepest


@implements(common.trial_step, inline=True)
def trial_step(method, work, step, t, h, carried, problem, track_penetration, counters):
    """The RKF45 step (``rk_stages``)."""
    return rk_stages(t, h, carried, problem, step.y, work.k, step.y_new, step.err, step.ev,
                     track_penetration)


@implements(common.workspace, allocates=True)
def workspace(method, n):
    k = np.empty((N_STAGES, n))
    return RKF45Work(k), k[0]


@implements(common.restart, inline=True)
def restart(method, work):
    return None                         # nothing is remembered between steps


@implements(common.step_cap, inline=True)
def step_cap(method, work, step, t, carried, problem, counters):
    return problem.settings[L.SET_MAX_STEP_S]


@implements(common.error_exponent, inline=True)
def error_exponent(method, work):
    return ERROR_EXPONENT


@implements(common.step_accepted, inline=True)
def step_accepted(method, work, step, h, carried, problem, counters):
    counters[L.COUNT_EXPLICIT_STEPS] += 1
