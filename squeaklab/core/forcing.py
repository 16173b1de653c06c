"""Periodic piecewise-cubic forcing (load and head angular velocity), compiled.

The table has shape ``(n_intervals, N_FORCING, 4)`` on a uniform grid over one period:
``table[i, ch]`` holds the cubic's coefficients (highest power first) in the local
coordinate ``x = tau - i * dt``, as scipy's ``CubicSpline.c`` does. A uniform grid makes
the interval lookup one division instead of a search in the hot loop.
"""
from __future__ import annotations

import math

from numba import njit


@njit(cache=True, inline="always")
def _locate(t, period_s, n_intervals):
    tau = t - period_s * math.floor(t / period_s)
    dt = period_s / n_intervals
    i = int(tau / dt)
    if i >= n_intervals:
        i = n_intervals - 1
    elif i < 0:
        i = 0
    return i, tau - i * dt


@njit(cache=True)
def eval_forcing(t, table, period_s, out, offset):
    """Write the forcing channels at time ``t`` into ``out[offset:offset + N_FORCING]``."""
    i, x = _locate(t, period_s, table.shape[0])
    for ch in range(table.shape[1]):
        c = table[i, ch]
        out[offset + ch] = ((c[0] * x + c[1]) * x + c[2]) * x + c[3]


@njit(cache=True)
def eval_forcing_rate(t, table, period_s, channel, out, offset, count):
    """Time derivative of ``count`` channels from ``channel`` into ``out[offset:...]``."""
    i, x = _locate(t, period_s, table.shape[0])
    for k in range(count):
        c = table[i, channel + k]
        out[offset + k] = (3.0 * c[0] * x + 2.0 * c[1]) * x + c[2]
