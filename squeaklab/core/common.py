"""What every integration method shares: the protocol a method follows, step control, the
error norm, the stage combination and dense output (the role of scipy's ``_ivp/common.py``).
Nothing here knows the model: a method reaches it through ``model.rhs`` and the contact's
events through ``contact``.

A method is a module with a ``NamedTuple`` class (``rkf45.RKF45``, ``rosenbrock.Rosenbrock``,
``auto.Auto``; an instance's fields are the method's parameters) and the operations below,
each under the prototype's name with the prototype's parameters (``jit.implements`` checks).
The loop (``integrator.advance``) calls ``auto``'s, which call the other two's. The arguments:
``work`` is what the method's ``workspace`` made; ``step`` the loop's arrays
(``problem.StepArrays``: y, f0, y_new, f_new, err, y_stage, ev); ``carried`` what the contact
carries from one step to the next (``contact.begin``), handed to the model untouched;
``problem`` what the run is made of (``problem.Problem``); ``counters`` the loop's counts
(layout.COUNT_*). The rules every method follows:

- ``workspace(method, n)`` allocates what its steps use, for a state of ``n`` entries, and
  returns ``(work, f0)``: ``f0`` is the array in which the loop keeps f(t, y) at the current
  point (set at the start, after an accepted step and after a contact onset); a method may
  make it one of its stages.
- ``restart(method, work)`` puts the method's own state (what it remembers between steps) back
  to where a new workspace has it. The loop calls it at the start of each call, so a run's
  result is the same whether the workspace is new or reused from the run's previous window.
- ``step_cap(method, work, step, t, carried, problem, counters)`` is the longest step
  the method may take from (t, y); it may prepare the step there (a Jacobian) and count that
  work in ``counters``; ``step.ev`` and ``step.f_new`` are free for it to use.
- ``trial_step(method, work, step, t, h, carried, problem, track_penetration,
  counters)`` attempts one step: the solution into ``step.y_new``, the local error estimate
  into ``step.err``. It returns the deepest contact depth over its stages (``contact.depth``)
  when ``track_penetration`` (so that a contact felt only by a stage is not missed), else -inf,
  or +inf when the step cannot be computed (the loop rejects it). It may be called again from
  the same point with a shorter step (a rejection, or the redo up to an onset).
- ``error_exponent(method, work)`` is -1/(q+1) for an error estimate of order q.
- ``step_accepted(method, work, step, h, carried, problem, counters)`` is told that
  the loop moved to the new point after a step of ``h`` (``step.ev``: the record there); it
  counts the step in ``counters`` (``COUNT_EXPLICIT_STEPS`` or ``COUNT_IMPLICIT_STEPS``) and
  may change how the next step is taken.

Dense output is the cubic Hermite interpolant on (y_n, f_n, y_{n+1}, f_{n+1}): third order,
and free, because f_{n+1} is needed for the next step anyway.
"""
from __future__ import annotations

import math

from . import layout as L
from .jit import inline_kernel, kernel, operation
from .statemap import is_position

SAFETY = 0.9
MIN_FACTOR = 0.2
MAX_FACTOR = 5.0
# a free-flight step may reach no deeper than this into the cup; deeper, it is retried
ONSET_OVERSHOOT_M = 1e-9
OVERSHOOT_NORM = 32.0        # the error norm charged to such a step: the controller then takes 0.45 h


# --- the protocol (implemented per method with ``jit.implements``) --------------------------------

@operation
def workspace(method, n):
    """(work, f0) for a state of ``n`` entries."""


@operation
def restart(method, work):
    """Put the method's own state in ``work`` back to its start (the loop does at each call)."""


@operation
def step_cap(method, work, step, t, carried, problem, counters):
    """The longest step the method may take from (t, step.y), s."""


@operation
def trial_step(method, work, step, t, h, carried, problem, track_penetration, counters):
    """One attempted step of length ``h``; returns the deepest stage penetration (see above)."""


@operation
def error_exponent(method, work):
    """-1/(q+1) for the method's error estimate of order q."""


@operation
def step_accepted(method, work, step, h, carried, problem, counters):
    """The loop has moved to the new point after a step of ``h``."""


# --- step control --------------------------------------------------------------------------------

@inline_kernel
def _scaled_square(e, y_i, y_new_i, atol, rtol):
    """(e / (atol + rtol max(|y_i|, |y_new_i|)))^2."""
    q = e / (atol + rtol * max(abs(y_i), abs(y_new_i)))
    return q * q


@inline_kernel
def error_norm(y, y_new, err, settings):
    """RMS of the error scaled by atol + rtol |y| over every entry of y, with the position or the
    velocity atol by the entry's kind: the head's first, then a body's entries joining its mean
    square (the head's sum is rounded through its RMS)."""
    n = y.shape[0]
    rtol, atol_x, atol_v = settings[L.SET_RTOL], settings[L.SET_ATOL_POSITION], settings[L.SET_ATOL_VELOCITY]
    total = 0.0
    for i in range(L.N_Y_HEAD):
        atol = atol_x if i < L.N_HEAD_COORDINATES else atol_v
        total += _scaled_square(err[i], y[i], y_new[i], atol, rtol)
    norm = math.sqrt(total / L.N_Y_HEAD)
    if n == L.N_Y_HEAD:
        return norm
    total = L.N_Y_HEAD * norm * norm
    for i in range(L.N_Y_HEAD, n):
        atol = atol_x if is_position(i, n) else atol_v
        total += _scaled_square(err[i], y[i], y_new[i], atol, rtol)
    return math.sqrt(total / n)


@kernel
def step_error(y, y_new, err, settings, deepest, free_flight):
    """The error norm a trial step is judged by: infinite when the step could not be computed,
    and OVERSHOOT_NORM for a free-flight step that reached too deep into the cup."""
    if deepest == math.inf:
        return math.inf
    norm = error_norm(y, y_new, err, settings)
    if free_flight and deepest > ONSET_OVERSHOOT_M and norm <= 1.0:
        norm = OVERSHOOT_NORM
    return norm


@inline_kernel
def step_length(t, h, t_end, cap):
    """The trial step from t: at most ``cap``, and cut to land on ``t_end``."""
    if h > cap:
        h = cap
    last = t + h >= t_end
    if last:
        h = t_end - t
    return h, last


@inline_kernel
def shrunk_step(h, norm, exponent):
    """The step to retry with after a rejection of error ``norm`` (``exponent``: -1/(q+1)
    for an error estimate of order q)."""
    if math.isfinite(norm):
        return h * max(MIN_FACTOR, SAFETY * norm ** exponent)
    return h * MIN_FACTOR


@inline_kernel
def grown_step(h, norm, previous_rejected, exponent):
    """The step after an accepted one of error ``norm`` (no growth right after a rejection)."""
    factor = MAX_FACTOR if norm == 0.0 else min(MAX_FACTOR, SAFETY * norm ** exponent)
    if previous_rejected:
        factor = min(1.0, factor)
    return h * factor


# Gustafsson's PI step control (Hairer, Norsett & Wanner, vol. I, IV.2; Hairer & Wanner vol. II,
# IV.2): h_new = h 0.9 err^(-0.7/k) err_prev^(0.4/k), k = q + 1. Where the step is bound by the
# stability of a stiff mode, the elementary controller's step swings across the stability limit;
# the previous error damps that swing.
PI_NOW = 0.7
PI_BEFORE = 0.4
PI_FIRST_NORM = 1e-4         # the previous error before the first accepted step (Hairer's facold)


@inline_kernel
def grown_step_pi(h, norm, previous_norm, previous_rejected, exponent):
    """``grown_step`` under the PI controller; ``previous_norm``: the last accepted step's error."""
    if norm == 0.0:
        factor = MAX_FACTOR
    else:
        factor = SAFETY * norm ** (PI_NOW * exponent) * max(previous_norm, PI_FIRST_NORM) ** (-PI_BEFORE * exponent)
        factor = max(MIN_FACTOR, min(MAX_FACTOR, factor))
    if previous_rejected:
        factor = min(1.0, factor)
    return h * factor


# --- the stage combination every method's step is made of ---------------------------------------

@inline_kernel
def stage_sum(table, row, k, stages, i):
    """sum_{j < stages} table[row, j] k[j, i]: entry i of a combination of a step's stages
    (``table``: a tableau's rows of weights, indexed in place so the loop takes no view)."""
    acc = 0.0
    for j in range(stages):
        acc += table[row, j] * k[j, i]
    return acc


@inline_kernel
def combine_stages(y, k, weights, scale, y_new, err):
    """y_new = y + scale sum_s b_s k_s and err = scale sum_s e_s k_s over every stage of ``k``
    (``weights``: the rows b, then e; ``scale``: h where the stages are slopes, 1 where they are
    increments)."""
    stages = k.shape[0]
    for i in range(y.shape[0]):
        y_new[i] = y[i] + scale * stage_sum(weights, 0, k, stages, i)
        err[i] = scale * stage_sum(weights, 1, k, stages, i)


# --- dense output and samples ---------------------------------------------------------------

@inline_kernel
def hermite(theta, h, y0, f0, y1, f1, out):
    t2 = theta * theta
    t3 = t2 * theta
    h00 = 2.0 * t3 - 3.0 * t2 + 1.0
    h10 = t3 - 2.0 * t2 + theta
    h01 = -2.0 * t3 + 3.0 * t2
    h11 = t3 - t2
    for i in range(y0.shape[0]):
        out[i] = h00 * y0[i] + h10 * h * f0[i] + h01 * y1[i] + h11 * h * f1[i]


@inline_kernel
def next_sample_due(counters, settings, t_new):
    """Whether the next output sample falls at or before ``t_new``."""
    return settings[L.SET_FIRST_SAMPLE_S] + counters[L.COUNT_NEXT_SAMPLE] / settings[L.SET_SAMPLE_RATE_HZ] <= t_new
