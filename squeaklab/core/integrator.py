"""The integration loop. ``method`` is an ``auto.Auto`` (``METHODS``: the switching method, or
one of its two methods pinned), so numba compiles the loop once per body; the loop calls the
operations of ``common``'s protocol as ``auto`` implements them, which call RKF45's and
Rosenbrock's. The loop owns what every method shares: the step budget, acceptance, contact
onsets, samples and the state carried from one call to the next.
"""
from __future__ import annotations

import math

import numpy as np

from . import layout as L
from . import auto, contact
from .auto import error_exponent, restart, step_accepted, step_cap, trial_step, workspace
from .common import (PI_FIRST_NORM, grown_step, grown_step_pi, hermite, next_sample_due, shrunk_step, step_error,
                     step_length)
from .jit import allocating_kernel, kernel
from .model import rhs, state_size, write_sample
from .problem import StepArrays

# solver.method: each a value of the one Auto type (layout.METHOD_CODES)
METHODS = {name: auto.Auto(pinned=code) for name, code in L.METHOD_CODES.items()}


@allocating_kernel
def loop_arrays(method, body):
    """The method's workspace and the loop's arrays (``StepArrays``) for the state of the body
    ``body``: a run allocates them once and passes them to every call of ``advance``."""
    n = state_size(body)
    work, f0 = workspace(method, n)
    return work, StepArrays(np.empty(n), f0, np.empty(n), np.empty(n), np.empty(n), np.empty(n), np.empty(L.N_EV))


@kernel
def advance(state, counters, onsets, t_stop, t_end, problem, out, method, work, step):
    """Advance ``state`` (layout.STATE_*) of ``problem`` (``problem.Problem``) by ``method``
    until ``t_stop`` (a progress checkpoint) or ``t_end`` (the end of the run), writing every
    output sample on the way, on the arrays of ``loop_arrays`` (without reference counting).

    Sample k of ``out`` is at ``settings[SET_FIRST_SAMPLE_S] + k / settings[SET_SAMPLE_RATE_HZ]``;
    sample 0 is the initial state, written by the first call. ``counters`` carries step counts,
    the next sample index and the status (layout.STATUS_*) from one call to the next; ``onsets``
    (rows of layout.ONSET_*) logs the first contact onsets. Each call starts the method anew
    (``restart``). Returns nothing: on failure the status says why and ``state`` holds the last
    accepted point.

    The driver calls it from Python, window by window: a compiled caller would link the whole
    loop into its own module, which numba optimizes again (seconds of every first run's compile).
    What it does once per call or per contact onset stays in kernels of its own (``resume``,
    ``suspend``, ``begin_contact``, ``redo_to_onset``): compiled into the loop, they cost the
    default cycle 3-6 % (measured side by side), the hot loop's code being larger."""
    restart(method, work)
    y, f0, y_new, f_new, ev = step.y, step.f0, step.y_new, step.f_new, step.ev
    settings = problem.settings
    n = y.shape[0]
    t, h, carried = resume(state, counters, step, problem, out)
    model, min_step = problem.model, settings[L.SET_MIN_STEP_S]
    previous_rejected = False
    pi_control = settings[L.SET_STEP_CONTROL] == L.STEP_CONTROL_PI
    previous_norm = PI_FIRST_NORM
    status = L.STATUS_RUNNING
    while t < t_stop and t < t_end:
        if counters[L.COUNT_ACCEPTED] >= counters[L.COUNT_MAX_STEPS]:
            status = L.STATUS_STEP_BUDGET
            break
        cap = step_cap(method, work, step, t, carried, problem, counters)
        h, last = step_length(t, h, t_end, cap)
        free_flight = contact.depth(y, model) <= 0.0
        deepest = trial_step(method, work, step, t, h, carried, problem, free_flight, counters)
        norm = step_error(y, y_new, step.err, settings, deepest, free_flight)
        if not (norm <= 1.0):
            counters[L.COUNT_REJECTED] += 1
            h = shrunk_step(h, norm, error_exponent(method, work))
            previous_rejected = True
            if h < min_step:
                status = L.STATUS_NON_FINITE if not math.isfinite(norm) else L.STATUS_STEP_UNDERFLOW
                break
            continue
        t_new = t_end if last else t + h
        rhs(t_new, y_new, carried, problem, ev, f_new)
        h_step = t_new - t
        if free_flight and contact.depth(y_new, model) > 0.0:
            h_step = redo_to_onset(method, work, step, t, h_step, carried, problem, free_flight, counters)
            t_new = t + h_step
            last = False
        onset = free_flight and contact.depth(y_new, model) > 0.0
        if next_sample_due(counters, settings, t_new):
            # most steps are far shorter than the sample interval: test before the call
            write_samples(t, t_new, h_step, step, carried, problem, counters, out)
        counters[L.COUNT_ACCEPTED] += 1
        t = t_end if last else t_new
        for i in range(n):
            y[i] = y_new[i]
            f0[i] = f_new[i]
        step_accepted(method, work, step, h_step, carried, problem, counters)
        if not last:  # a step shortened to land on t_end says nothing about the next one
            if pi_control:
                h = grown_step_pi(h, norm, previous_norm, previous_rejected, error_exponent(method, work))
            else:
                h = grown_step(h, norm, previous_rejected, error_exponent(method, work))
        previous_norm = norm
        if onset:
            carried, h = begin_contact(t, h, step, problem, counters, onsets)
        previous_rejected = False
    suspend(state, counters, t, h, carried, y, status, t_end)


@kernel
def resume(state, counters, step, problem, out):
    """(t, h, what the contact carries) and y from ``state``; sample 0 written on the first call;
    f0 = f(t, y)."""
    y = step.y
    t, h, carried = state[L.STATE_T], state[L.STATE_H], state[L.STATE_IMPACT_VELOCITY]
    for i in range(y.shape[0]):
        y[i] = state[L.STATE_Y + i]
    if counters[L.COUNT_NEXT_SAMPLE] == 0 and out.shape[0] > 0:   # the initial state is sample 0
        write_sample(t, y, carried, problem, out[0])
        counters[L.COUNT_NEXT_SAMPLE] = 1
    rhs(t, y, carried, problem, step.ev, step.f0)
    return t, h, carried


@kernel
def suspend(state, counters, t, h, carried, y, status, t_end):
    """Keep where the loop stopped in ``state`` for the next call, and why in ``counters``."""
    if status == L.STATUS_RUNNING and t >= t_end:
        status = L.STATUS_DONE
    state[L.STATE_T], state[L.STATE_H], state[L.STATE_IMPACT_VELOCITY] = t, h, carried
    for i in range(y.shape[0]):
        state[L.STATE_Y + i] = y[i]
    counters[L.COUNT_STATUS] = status


@kernel
def begin_contact(t, h, step, problem, counters, onsets):
    """A contact starts at (t, step.y): what it carries (``contact.begin``; logged), f0 under it,
    and the next step no longer than the one that resolves the impact."""
    carried, h_contact = contact.begin(t, step.y, problem.model, counters, onsets)
    rhs(t, step.y, carried, problem, step.ev, step.f0)
    return carried, min(h, h_contact)


@kernel
def redo_to_onset(method, work, step, t, h_step, carried, problem, track_penetration, counters):
    """The contact force switched on inside the step from (t, y), so its interpolant is poor
    past the onset. Locate the onset on it, then redo the step up to there: that part is free
    flight, so the state at the onset (and what the contact carries) comes out right. Returns the
    shorter step, with ``step.y_new`` and ``step.f_new`` at its end."""
    h_step *= contact.onset_fraction(h_step, step.y, step.f0, step.y_new, step.f_new, problem.model, step.y_stage)
    trial_step(method, work, step, t, h_step, carried, problem, track_penetration, counters)
    rhs(t + h_step, step.y_new, carried, problem, step.ev, step.f_new)
    return h_step


@kernel
def write_samples(t, t_new, h_step, step, carried, problem, counters, out):
    """Every output sample in (t, t_new], from this step's interpolant between ``step.y`` and
    ``step.y_new`` (``step.y_stage`` is scratch; the row view is only taken when a sample is due:
    most steps write none)."""
    n_out = out.shape[0]
    settings = problem.settings
    while counters[L.COUNT_NEXT_SAMPLE] < n_out:
        idx = counters[L.COUNT_NEXT_SAMPLE]
        t_k = settings[L.SET_FIRST_SAMPLE_S] + idx / settings[L.SET_SAMPLE_RATE_HZ]
        if t_k > t_new:
            break
        hermite((t_k - t) / h_step, h_step, step.y, step.f0, step.y_new, step.f_new, step.y_stage)
        write_sample(t_k, step.y_stage, carried, problem, out[idx])
        counters[L.COUNT_NEXT_SAMPLE] = idx + 1


@allocating_kernel
def single_step(method, t, y, h, carried, problem, y_new, err, track_penetration):
    """One trial step of ``method`` from (t, y), prepared and taken as ``advance`` takes it:
    the solution into ``y_new``, the error estimate into ``err``; returns what ``trial_step``
    returns. For tests of a method's order on problems with a known solution."""
    n = y.shape[0]
    work, f0 = workspace(method, n)
    step = StepArrays(y.copy(), f0, np.empty(n), np.empty(n), np.empty(n), np.empty(n), np.empty(L.N_EV))
    counters = np.zeros(L.N_COUNTERS, dtype=np.int64)
    rhs(t, step.y, carried, problem, step.ev, step.f0)
    step_cap(method, work, step, t, carried, problem, counters)
    deepest = trial_step(method, work, step, t, h, carried, problem, track_penetration, counters)
    for i in range(n):
        y_new[i] = step.y_new[i]
        err[i] = step.err[i]
    return deepest
