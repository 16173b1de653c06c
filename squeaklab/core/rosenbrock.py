"""A linearly implicit (Rosenbrock) integrator for the same model, compiled: ROS34PW2.

Why: while the contact sticks (|v_t| < v0) the friction force rises with a slope of about
2 mu F_n / v0, an eigenvalue of the order of -1e8 1/s, and an explicit method must keep
h |lambda| below about 3 however smooth the motion is. An L-stable linearly implicit method
has no such bound; its step is set by accuracy alone.

The method is ROS34PW2 of Rang & Angermann (2005): four stages, order 3 with an embedded
order-2 solution for the error estimate, L-stable and stiffly accurate. In the form of Hairer &
Wanner (1996, IV.7), with J = df/dy and f_t = df/dt at (t_n, y_n) and gamma_i the row sums of
Gamma:

    (I - gamma h J) k_i = h f(t_n + alpha_i h, y_n + sum_j a_ij k_j)
                          + gamma_i h^2 f_t + h J sum_{j<i} gamma_ij k_j
    y_{n+1} = y_n + sum_i b_i k_i,   error = sum_i (b_i - bhat_i) k_i

J is the exact analytic Jacobian of ``jacobian.state_jacobian`` (n x n: 6, 12 with a compliant
stem, 6 + 2 m with a structure) under the load and angular velocity at t_n; f_t is a forward
difference in t alone (the gait forcing is the only explicit time dependence, smooth on the
scale of milliseconds). Every body's positions move at its velocities, so J = [[0, I], [A_x,
A_v]] and the system (I - gamma h J) k = r reduces to one of half the size, E = I - gamma h A_v
- (gamma h)^2 A_x: one LU factorization of E per attempted step (partial pivoting, in place); a
rejected step keeps J and f_t (same t_n, y_n) and refactorizes only. Dense output, contact-onset
location, sampling and the failure statuses are those of ``common`` (the cubic Hermite
interpolant is third order, the method's own).
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from . import layout as L
from . import common, contact
from .common import combine_stages, stage_sum
from .forcing import eval_forcing_and_level
from .jacobian import state_jacobian
from .jit import implements, inline_kernel, kernel
from .model import rhs
from .statemap import is_position, position_entry, velocity_entry

# Rang & Angermann (2005), ROS34PW2.
ROS_GAMMA = 4.3586652150845900e-01
ROS_A = np.array([
    [0.0, 0.0, 0.0, 0.0],
    [8.7173304301691801e-01, 0.0, 0.0, 0.0],
    [8.4457060015369423e-01, -1.1299064236484185e-01, 0.0, 0.0],
    [0.0, 0.0, 1.0, 0.0],
])
ROS_G = np.array([                  # Gamma below its diagonal (the diagonal is ROS_GAMMA)
    [0.0, 0.0, 0.0, 0.0],
    [-8.7173304301691801e-01, 0.0, 0.0, 0.0],
    [-9.0338057013044082e-01, 5.4180672388095326e-02, 0.0, 0.0],
    [2.4212380706095346e-01, -1.2232505839045147e+00, 5.4526025533510214e-01, 0.0],
])
ROS_B = np.array([2.4212380706095346e-01, -1.2232505839045147e+00, 1.5452602553351020e+00,
                  4.3586652150845900e-01])
ROS_BHAT = np.array([3.7810903145819369e-01, -9.6042292212423178e-02, 5.0e-01, 2.1793326075422950e-01])
ROS_E = ROS_B - ROS_BHAT
ROS_WEIGHTS = np.array([ROS_B, ROS_E])           # the solution's weights, then the error's
ROS_C = ROS_A.sum(axis=1)                      # alpha_i
ROS_GAMMA_SUM = ROS_G.sum(axis=1) + ROS_GAMMA  # gamma_i
ROS_STAGES = 4
ROS_ERROR_EXPONENT = -1.0 / 3.0    # the embedded solution is of order 2: error ~ h^3
TIME_DIFFERENCE_S = 1e-9           # forward difference of f in t (the forcing varies over ms)
# the method's memory between steps
MEMORY_STALE = 0                   # 1: J and f_t are not those of the current point
MEMORY_VELOCITY_RATE = 1           # what step_jacobian returned there, 1/s
N_MEMORY = 2


class Rosenbrock(NamedTuple):
    """ROS34PW2 of Rang & Angermann (2005) (the tableau is fixed; no parameters)."""


class RosenbrockWork(NamedTuple):
    """The stages k (ROS_STAGES, n); J = df/dy and f_t at the step's start; the half-size
    system's LU factors and pivots; a solve's right-hand side; the memory between steps
    (MEMORY_*)."""
    k: np.ndarray
    jac: np.ndarray
    ft: np.ndarray
    lu: np.ndarray
    pivots: np.ndarray
    rhs: np.ndarray
    memory: np.ndarray


@kernel
def _lu_factor(a, piv, n):
    """LU factorization with partial pivoting of a[:n, :n], in place; returns False when a
    pivot is zero (singular)."""
    for col in range(n):
        best = col
        size = abs(a[col, col])
        for row in range(col + 1, n):
            if abs(a[row, col]) > size:
                best = row
                size = abs(a[row, col])
        piv[col] = best
        if size == 0.0:
            return False
        if best != col:
            for j in range(n):
                a[col, j], a[best, j] = a[best, j], a[col, j]
        inv = 1.0 / a[col, col]
        for row in range(col + 1, n):
            a[row, col] *= inv
            factor = a[row, col]
            if factor != 0.0:
                for j in range(col + 1, n):
                    a[row, j] -= factor * a[col, j]
    return True


@inline_kernel
def _lu_solve(a, piv, b, n):
    """Solve with the factors of ``_lu_factor``, b overwritten by the solution."""
    for i in range(n):
        p = piv[i]
        if p != i:
            b[i], b[p] = b[p], b[i]
    for i in range(n):
        acc = b[i]
        for j in range(i):
            acc -= a[i, j] * b[j]
        b[i] = acc
    for i in range(n - 1, -1, -1):
        acc = b[i]
        for j in range(i + 1, n):
            acc -= a[i, j] * b[j]
        b[i] = acc / a[i, i]


@kernel
def step_jacobian(t, y, f0, carried, problem, jac, ft, ev, y_work):
    """J = df/dy (exact) and f_t = df/dt (forward difference) at (t, y), with f0 = f(t, y);
    ``ev`` and ``y_work`` are scratch.

    Returns the largest row sum of |dv_dot/dv| (1/s), the rate at which the velocities react
    to themselves: friction's slope in stick (~1e8 1/s), far less in sliding, 0 in free flight."""
    forcing = ev[L.EV_LOAD:L.EV_LOAD + L.N_FORCING]     # load, then angular velocity, at t
    level = eval_forcing_and_level(t, problem.table, problem.knots_per_s, forcing, 0, problem.model)
    state_jacobian(y, forcing[L.FORCING_LOAD:L.FORCING_LOAD + 3], forcing[L.FORCING_OMEGA:L.FORCING_OMEGA + 3], level,
                   carried, problem.model, problem.body, jac)
    rhs(t + TIME_DIFFERENCE_S, y, carried, problem, ev, y_work)
    n = y.shape[0]
    for i in range(n):
        ft[i] = (y_work[i] - f0[i]) / TIME_DIFFERENCE_S
    rate = 0.0
    for i in range(n):
        if is_position(i, n):
            continue
        row = 0.0
        for j in range(n):
            if not is_position(j, n):
                row += abs(jac[i, j])
        rate = max(rate, row)
    return rate


@kernel
def ros_stages(t, h, carried, problem, step, work, track_penetration):
    """One ROS34PW2 step from (t, step.y) with f0 = f(t, y) and the ``jac``, ``ft`` of
    ``step_jacobian`` in ``work`` (``step_cap`` prepared them); ``work.k`` holds the four stages.

    Writes the third-order solution into ``step.y_new`` and the error estimate into ``step.err``;
    returns the deepest stage penetration when ``track_penetration`` (else -inf), or +inf when
    I - gamma h J is singular (the caller rejects the step)."""
    y, f0, y_new, y_stage, err, ev = step.y, step.f0, step.y_new, step.y_stage, step.err, step.ev
    k, jac, ft, lu, piv, solve = work.k, work.jac, work.ft, work.lu, work.pivots, work.rhs
    n = y.shape[0]
    half = n // 2
    g = ROS_GAMMA * h
    # J = [[0, I], [A_x, A_v]] over (positions, velocities): every body's positions move at its
    # velocities. So (I - g J) [a; b] = [r1; r2] is b = E^-1 (r2 + g A_x r1), a = r1 + g b with
    # E = I - g A_v - g^2 A_x, half the size: an eighth of the factorization's work.
    for r in range(half):
        row = velocity_entry(r, n)
        for c in range(half):
            lu[r, c] = -g * jac[row, velocity_entry(c, n)] - g * g * jac[row, position_entry(c, n)]
        lu[r, r] += 1.0
    if not _lu_factor(lu, piv, half):
        return math.inf
    deepest = -math.inf
    for s in range(ROS_STAGES):
        # the right-hand side h f(stage) + gamma_i h^2 f_t + h J (sum_{j<s} gamma_sj k_j), into k[s]
        if s == 0:                          # stage 1 sits at (t, y): f is known
            for i in range(n):
                k[0, i] = h * f0[i] + ROS_GAMMA_SUM[0] * h * h * ft[i]
        else:
            for i in range(n):
                y_stage[i] = y[i] + stage_sum(ROS_A, s, k, s, i)
            if track_penetration:
                deepest = max(deepest, contact.depth(y_stage, problem.model))
            rhs(t + ROS_C[s] * h, y_stage, carried, problem, ev, solve)
            for i in range(n):
                y_stage[i] = stage_sum(ROS_G, s, k, s, i)   # the stage state is no longer needed
            for r in range(half):
                row = velocity_entry(r, n)
                position = position_entry(r, n)
                coupling = 0.0
                for j in range(n):
                    coupling += jac[row, j] * y_stage[j]
                k[s, position] = h * solve[position] + ROS_GAMMA_SUM[s] * h * h * ft[position] + h * y_stage[row]
                k[s, row] = h * solve[row] + ROS_GAMMA_SUM[s] * h * h * ft[row] + h * coupling
        for r in range(half):               # r2 + g A_x r1, into solve (free now)
            row = velocity_entry(r, n)
            acc = k[s, row]
            for c in range(half):
                acc += g * jac[row, position_entry(c, n)] * k[s, position_entry(c, n)]
            solve[r] = acc
        _lu_solve(lu, piv, solve, half)
        for r in range(half):
            k[s, velocity_entry(r, n)] = solve[r]
            k[s, position_entry(r, n)] += g * solve[r]
    combine_stages(y, k, ROS_WEIGHTS, 1.0, y_new, err)    # the stages are increments, not slopes
    return deepest


@implements(common.trial_step, inline=True)
def trial_step(method, work, step, t, h, carried, problem, track_penetration, counters):
    """The ROS34PW2 step (``ros_stages``), counted."""
    counters[L.COUNT_FACTORIZATIONS] += 1
    return ros_stages(t, h, carried, problem, step, work, track_penetration)


@inline_kernel
def capped_step(max_step, sample_interval, velocity_rate):
    """The longest step allowed: ``max_step``, but no longer than the time the velocities take
    to react to themselves (1 / velocity_rate) unless that is shorter than one sample interval.

    Why: the samples come from the cubic interpolant. Across a step longer than that reaction
    time, the interpolated velocity misses what friction does within the step, and friction's
    sensitivity in stick (~6e6 N per m/s) turns the miss into broadband noise in the sampled
    forces and accelerations (uncapped: 30-100 kHz content 6x RKF45's, the dominant f0 2.13
    instead of 2.54 kHz). With the cap they agree; in free flight it does not bind."""
    if velocity_rate > 0.0:
        return min(max_step, max(sample_interval, 1.0 / velocity_rate))
    return max_step


@implements(common.workspace, allocates=True)
def workspace(method, n):
    work = RosenbrockWork(np.empty((ROS_STAGES, n)), np.empty((n, n)), np.empty(n), np.empty((n, n)),
                          np.empty(n, dtype=np.int64), np.empty(n), np.empty(N_MEMORY))
    restart(method, work)
    return work, np.empty(n)


@implements(common.restart, inline=True)
def restart(method, work):
    work.memory[MEMORY_STALE] = 1.0
    work.memory[MEMORY_VELOCITY_RATE] = 0.0


@implements(common.step_cap, inline=True)
def step_cap(method, work, step, t, carried, problem, counters):
    memory, settings = work.memory, problem.settings
    if memory[MEMORY_STALE] != 0.0:      # J and f_t at (t, y); a rejected step keeps them
        memory[MEMORY_VELOCITY_RATE] = step_jacobian(t, step.y, step.f0, carried, problem, work.jac,
                                                     work.ft, step.ev, step.f_new)
        counters[L.COUNT_JACOBIANS] += 1
        memory[MEMORY_STALE] = 0.0
    return capped_step(settings[L.SET_MAX_STEP_S], settings[L.SET_SAMPLE_INTERVAL_S], memory[MEMORY_VELOCITY_RATE])


@implements(common.error_exponent, inline=True)
def error_exponent(method, work):
    return ROS_ERROR_EXPONENT


@implements(common.step_accepted, inline=True)
def step_accepted(method, work, step, h, carried, problem, counters):
    counters[L.COUNT_IMPLICIT_STEPS] += 1
    work.memory[MEMORY_STALE] = 1.0
