"""The one integration loop, for either method: RKF45 (``core.rkf45``, explicit, the default)
or ROS34PW2 (``core.rosenbrock``, linearly implicit), compiled.

The method is chosen by the type of one argument, ``pivots``: None for RKF45, an int64 array
(the LU pivots of the implicit step) for Rosenbrock. numba compiles one version per type and
removes the other method's code from it (``if pivots is None`` is resolved at compile time),
so the RKF45 version is the explicit loop alone, as fast as before the implicit method existed.
"""
from __future__ import annotations

import math

import numpy as np

from . import layout as L
from .jit import kernel
from .model import evaluate, state_size, write_sample
from .rkf45 import (ERROR_EXPONENT, N_STAGES, ONSET_OVERSHOOT_M, OVERSHOOT_NORM, _derivative, _error_norm,
                    _error_norm_with_stem, _grown_step, _onset_fraction, _penetration, _shrunk_step,
                    _start_contact, _step_length, _write_samples, rk_step)
from .rosenbrock import ROS_ERROR_EXPONENT, ROS_STAGES, _step_cap, linearise, ros_step


@kernel
def integrate(state, counters, onsets, t_stop, t_end, model, stem, table, knots_per_s, settings,
              out, t_first_sample, sample_rate_hz, pivots):
    """Advance ``state`` (layout.STATE_*) until ``t_stop`` (a progress checkpoint) or
    ``t_end`` (the end of the run), writing every output sample on the way.

    Sample k of ``out`` is at ``t_first_sample + k / sample_rate_hz``; sample 0 is the
    initial state, written by the first call. ``counters`` carries step counts, the next
    sample index and the status (layout.STATUS_*) from one call to the next; ``onsets``
    (rows of layout.ONSET_*) logs the first contact onsets. ``pivots`` is None (RKF45) or
    an int64 array of the state's size (Rosenbrock). Returns nothing: on failure the status
    says why and ``state`` holds the last accepted point.
    """
    n = state_size(stem)
    y = np.empty(n)
    y_new = np.empty(n)
    y_stage = np.empty(n)
    err = np.empty(n)
    f_new = np.empty(n)
    ev = np.empty(L.N_EV)
    if pivots is None:
        k = np.empty((N_STAGES, n))        # k[0] is f(t, y) (first same as last)
        exponent = ERROR_EXPONENT
    else:
        k = np.empty((ROS_STAGES, n))
        exponent = ROS_ERROR_EXPONENT
        f0 = np.empty(n)                   # f(t, y): k[0] is the first stage's increment
        rhs = np.empty(n)
        ft = np.empty(n)
        jac = np.empty((n, n))
        lu = np.empty((n, n))
        forcing = np.empty(L.N_FORCING)
        linearised = False
        velocity_rate = 0.0

    t = state[L.STATE_T]
    for i in range(n):
        y[i] = state[L.STATE_Y + i]
    h = state[L.STATE_H]
    impact_velocity = state[L.STATE_IMPACT_VELOCITY]
    clearance = model[L.CLEARANCE_M]
    max_step = settings[L.SET_MAX_STEP_S]
    min_step = settings[L.SET_MIN_STEP_S]

    if counters[L.COUNT_NEXT_SAMPLE] == 0 and out.shape[0] > 0:   # the initial state is sample 0
        write_sample(t, y, impact_velocity, model, stem, table, knots_per_s, out[0])
        counters[L.COUNT_NEXT_SAMPLE] = 1
    evaluate(t, y, impact_velocity, model, stem, table, knots_per_s, ev)
    if pivots is None:
        _derivative(y, ev, stem, k[0])
    else:
        _derivative(y, ev, stem, f0)
    previous_rejected = False
    status = L.STATUS_RUNNING

    while t < t_stop and t < t_end:
        if counters[L.COUNT_ACCEPTED] >= counters[L.COUNT_MAX_STEPS]:
            status = L.STATUS_STEP_BUDGET
            break
        if pivots is None:
            h, last = _step_length(t, h, t_end, max_step)
        else:
            if not linearised:           # J and f_t at (t, y); a rejected step keeps them
                velocity_rate = linearise(t, y, f0, impact_velocity, model, stem, table, knots_per_s, jac, ft,
                                          ev, forcing, f_new)
                counters[L.COUNT_JACOBIANS] += 1
                linearised = True
            h, last = _step_length(t, h, t_end,
                                   _step_cap(max_step, settings[L.SET_SAMPLE_INTERVAL_S], velocity_rate))
        free_flight = _penetration(y, clearance) <= 0.0
        if pivots is None:
            deepest = rk_step(t, y, h, k, y_new, y_stage, err, ev, impact_velocity, model, stem, table,
                              knots_per_s, free_flight)
        else:
            deepest = ros_step(t, y, h, f0, k, y_new, y_stage, err, ev, impact_velocity, model, stem, table,
                               knots_per_s, jac, ft, lu, pivots, rhs, free_flight)
            counters[L.COUNT_FACTORISATIONS] += 1
        norm = _error_norm(y, y_new, err, settings)
        if stem is not None:
            norm = _error_norm_with_stem(norm, y, y_new, err, settings)
        if pivots is not None:
            if deepest == math.inf:      # a singular implicit system: retry shorter
                norm = math.inf
        if free_flight and deepest > ONSET_OVERSHOOT_M and norm <= 1.0:
            norm = OVERSHOOT_NORM   # reached too deep into the cup: retry shorter
        if not (norm <= 1.0):
            counters[L.COUNT_REJECTED] += 1
            h = _shrunk_step(h, norm, exponent)
            previous_rejected = True
            if h < min_step:
                status = L.STATUS_NON_FINITE if not math.isfinite(norm) else L.STATUS_STEP_UNDERFLOW
                break
            continue

        t_new = t_end if last else t + h
        evaluate(t_new, y_new, impact_velocity, model, stem, table, knots_per_s, ev)
        _derivative(y_new, ev, stem, f_new)
        h_step = t_new - t
        onset = free_flight and _penetration(y_new, clearance) > 0.0
        if onset:
            # The force switched on inside this step, so its interpolant is poor past the
            # onset. Locate the onset on it, then redo the step up to there: that part is
            # free flight, so the state at the onset (and delta-dot(-)) comes out right.
            if pivots is None:
                h_step *= _onset_fraction(h_step, y, k[0], y_new, f_new, clearance, y_stage)
                rk_step(t, y, h_step, k, y_new, y_stage, err, ev, impact_velocity, model, stem, table,
                        knots_per_s, False)
            else:
                h_step *= _onset_fraction(h_step, y, f0, y_new, f_new, clearance, y_stage)
                ros_step(t, y, h_step, f0, k, y_new, y_stage, err, ev, impact_velocity, model, stem, table,
                         knots_per_s, jac, ft, lu, pivots, rhs, False)
                counters[L.COUNT_FACTORISATIONS] += 1
            t_new = t + h_step
            evaluate(t_new, y_new, impact_velocity, model, stem, table, knots_per_s, ev)
            _derivative(y_new, ev, stem, f_new)
            last = False
            onset = _penetration(y_new, clearance) > 0.0

        if t_first_sample + counters[L.COUNT_NEXT_SAMPLE] / sample_rate_hz <= t_new:
            # most steps are far shorter than the sample interval: test before the call
            if pivots is not None:
                for i in range(n):
                    k[0, i] = f0[i]      # _write_samples reads f(t, y) from k[0]
            _write_samples(t, t_new, h_step, y, k, y_new, f_new, impact_velocity, model, stem, table,
                           knots_per_s, counters, out, t_first_sample, sample_rate_hz, y_stage)
        counters[L.COUNT_ACCEPTED] += 1
        t = t_end if last else t_new
        if pivots is None:
            for i in range(n):
                y[i] = y_new[i]
                k[0, i] = f_new[i]
        else:
            for i in range(n):
                y[i] = y_new[i]
                f0[i] = f_new[i]
            linearised = False
        if not last:  # a step shortened to land on t_end says nothing about the next one
            h = _grown_step(h, norm, previous_rejected, exponent)
        if onset:
            impact_velocity, h_contact = _start_contact(t, y, model, counters, onsets)
            evaluate(t, y, impact_velocity, model, stem, table, knots_per_s, ev)
            if pivots is None:
                _derivative(y, ev, stem, k[0])
            else:
                _derivative(y, ev, stem, f0)
            h = min(h, h_contact)
        previous_rejected = False

    if status == L.STATUS_RUNNING and t >= t_end:
        status = L.STATUS_DONE
    state[L.STATE_T] = t
    for i in range(n):
        state[L.STATE_Y + i] = y[i]
    state[L.STATE_H] = h
    state[L.STATE_IMPACT_VELOCITY] = impact_velocity
    counters[L.COUNT_STATUS] = status
