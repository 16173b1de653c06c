"""Adaptive Runge-Kutta-Fehlberg 4(5) for the head-in-cup model, compiled: the tableau, the
step, and the helpers every method shares (error norm, step control, dense output, contact
onset, sampling); ``core.integrator.integrate`` drives them.

The method is its tableau (C, A, B, E below, as in scipy's ``rk.py``) plus one generic
embedded step. We propagate the 5th-order solution (local extrapolation) and control the
error of the embedded 4th-order one, as Shampine & Watts' RKF45 code does.

Dense output is the cubic Hermite interpolant on (y_n, f_n, y_{n+1}, f_{n+1}): third
order, and free, because f_{n+1} is the first stage of the next step anyway.

Contact onset (delta crossing 0 upwards, eq. 28) is checked after every accepted step. The
crossing time is found by bisection on the interpolant, the step is redone up to it, and
the normal velocity there becomes delta-dot^(-) of the new contact, floored at
``IMPACT_VELOCITY_FLOOR_M_S`` so that a grazing start does not make the dissipation blow up.
"""
from __future__ import annotations

import math

import numpy as np
from . import layout as L
from .jit import inline_kernel, kernel
from .model import evaluate, write_sample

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
ERROR_EXPONENT = -1.0 / 5.0   # the error estimate is of order 4: h^(4+1)
SAFETY = 0.9
MIN_FACTOR = 0.2
MAX_FACTOR = 5.0
N_STAGES = 6
# an onset found right at the start of a step still advances time by this fraction of it
MIN_ONSET_FRACTION = 1e-6
# a free-flight step may reach no deeper than this into the cup; deeper, it is retried
ONSET_OVERSHOOT_M = 1e-9
OVERSHOOT_NORM = 32.0        # the error norm charged to such a step: the controller then takes 0.45 h


@inline_kernel
def _derivative(y, ev, stem, dydt):
    for i in range(3):
        dydt[i] = y[3 + i]
        dydt[3 + i] = ev[L.EV_ACCELERATION + i]
    if stem is not None:
        for i in range(3):
            dydt[L.Y_STEM_POSITION + i] = y[L.Y_STEM_VELOCITY + i]
            dydt[L.Y_STEM_VELOCITY + i] = ev[L.EV_STEM_ACCELERATION + i]


@inline_kernel
def _penetration(y, clearance_m):
    return math.sqrt(y[0] * y[0] + y[1] * y[1] + y[2] * y[2]) - clearance_m


@kernel
def rk_step(t, y, h, k, y_new, y_stage, err, ev, impact_velocity, model, stem, table, knots_per_s,
            track_penetration):
    """One embedded step from (t, y) with k[0] = f(t, y) already set.

    Writes the 5th-order solution into ``y_new`` and the error estimate into ``err``.
    Returns the deepest penetration over the stages when ``track_penetration`` is set
    (else -inf): Fehlberg's stage 2 has zero weight in both solutions, so a contact
    force felt only there would be invisible to the error estimate.
    """
    n = y.shape[0]
    deepest = -math.inf
    for s in range(1, N_STAGES):
        for i in range(n):
            acc = 0.0
            for j in range(s):
                acc += RKF45_A[s, j] * k[j, i]
            y_stage[i] = y[i] + h * acc
        if track_penetration:
            deepest = max(deepest, _penetration(y_stage, model[L.CLEARANCE_M]))
        evaluate(t + RKF45_C[s] * h, y_stage, impact_velocity, model, stem, table, knots_per_s, ev)
        _derivative(y_stage, ev, stem, k[s])
    for i in range(n):
        acc = 0.0
        e = 0.0
        for s in range(N_STAGES):
            acc += RKF45_B5[s] * k[s, i]
            e += RKF45_E[s] * k[s, i]
        y_new[i] = y[i] + h * acc
        err[i] = h * e
    return deepest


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


@kernel
def _error_norm(y, y_new, err, settings):
    """RMS of the scaled error of the head's six entries (layout.Y_*)."""
    rtol = settings[L.SET_RTOL]
    total = 0.0
    for i in range(6):
        atol = settings[L.SET_ATOL_POSITION] if i < 3 else settings[L.SET_ATOL_VELOCITY]
        scale = atol + rtol * max(abs(y[i]), abs(y_new[i]))
        q = err[i] / scale
        total += q * q
    return math.sqrt(total / 6.0)


@kernel
def _error_norm_with_stem(head_norm, y, y_new, err, settings):
    """The RMS over all twelve entries, from the head's RMS and the stem body's six.

    Kept apart from ``_error_norm``, which stays the head's own: the rigid integration is
    compiled without this one."""
    rtol = settings[L.SET_RTOL]
    total = 6.0 * head_norm * head_norm
    for i in range(6, 12):
        atol = settings[L.SET_ATOL_POSITION] if i < 9 else settings[L.SET_ATOL_VELOCITY]
        scale = atol + rtol * max(abs(y[i]), abs(y_new[i]))
        q = err[i] / scale
        total += q * q
    return math.sqrt(total / 12.0)


@inline_kernel
def _step_length(t, h, t_end, max_step):
    """The trial step from t: at most ``max_step``, and cut to land on ``t_end``."""
    if h > max_step:
        h = max_step
    last = t + h >= t_end
    if last:
        h = t_end - t
    return h, last


@inline_kernel
def _shrunk_step(h, norm, exponent):
    """The step to retry with after a rejection of error ``norm`` (``exponent``: -1/(q+1)
    for an error estimate of order q)."""
    if math.isfinite(norm):
        return h * max(MIN_FACTOR, SAFETY * norm ** exponent)
    return h * MIN_FACTOR


@inline_kernel
def _grown_step(h, norm, previous_rejected, exponent):
    """The step after an accepted one of error ``norm`` (no growth right after a rejection)."""
    factor = MAX_FACTOR if norm == 0.0 else min(MAX_FACTOR, SAFETY * norm ** exponent)
    if previous_rejected:
        factor = min(1.0, factor)
    return h * factor


@inline_kernel
def _onset_fraction(h, y, f0, y1, f1, clearance, y_interp):
    """Fraction of the step at which delta crosses 0, by bisection on the interpolant."""
    lo = 0.0
    hi = 1.0
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        hermite(mid, h, y, f0, y1, f1, y_interp)
        if _penetration(y_interp, clearance) > 0.0:
            hi = mid
        else:
            lo = mid
    return max(hi, MIN_ONSET_FRACTION)


@kernel
def _write_samples(t, t_new, h_step, y, k, y_new, f_new, impact_velocity, model, stem, table,
                   knots_per_s, counters, out, t_first_sample, sample_rate_hz, y_interp):
    """Every output sample in (t, t_new], from this step's interpolant (f(t, y) is k[0];
    the row view is only taken when a sample is due: most steps write none)."""
    n_out = out.shape[0]
    while counters[L.COUNT_NEXT_SAMPLE] < n_out:
        idx = counters[L.COUNT_NEXT_SAMPLE]
        t_k = t_first_sample + idx / sample_rate_hz
        if t_k > t_new:
            break
        hermite((t_k - t) / h_step, h_step, y, k[0], y_new, f_new, y_interp)
        write_sample(t_k, y_interp, impact_velocity, model, stem, table, knots_per_s, out[idx])
        counters[L.COUNT_NEXT_SAMPLE] = idx + 1


@inline_kernel
def _start_contact(t, y, model, counters, onsets):
    """delta-dot(-) of the contact that starts at (t, y), logged; and the step to start
    it with: a tenth of (Hertz peak penetration at this speed) / speed, about 1/30 of the
    impact, so the first steps resolve it."""
    r = math.sqrt(y[0] * y[0] + y[1] * y[1] + y[2] * y[2])
    rate = (y[0] * y[3] + y[1] * y[4] + y[2] * y[5]) / r
    floor = model[L.IMPACT_VELOCITY_FLOOR_M_S]
    impact_velocity = rate if rate > floor else floor
    count = counters[L.COUNT_CONTACT_ONSETS]
    if count < onsets.shape[0]:
        onsets[count, L.ONSET_TIME_S] = t
        onsets[count, L.ONSET_APPROACH_M_S] = rate
        onsets[count, L.ONSET_IMPACT_VELOCITY_M_S] = impact_velocity
    counters[L.COUNT_CONTACT_ONSETS] = count + 1
    peak = (1.25 * model[L.MASS_KG] * impact_velocity * impact_velocity
            / model[L.STIFFNESS_N_M15]) ** 0.4
    return impact_velocity, 0.1 * peak / impact_velocity


@kernel
def derivative(t, y, impact_velocity, model, stem, table, knots_per_s, dydt):
    """f(t, y) of the state equation (eq. 31), for cross-checks against other solvers."""
    ev = np.empty(L.N_EV)
    evaluate(t, y, impact_velocity, model, stem, table, knots_per_s, ev)
    _derivative(y, ev, stem, dydt)
