"""Periodic cubic splines without importing scipy.interpolate (half a second of start-up).

On a uniform grid the periodic spline's equations for the knot second derivatives are
circulant, so one FFT solves them exactly. Non-uniform knots (a user's gait file) go to
scipy's ``CubicSpline(bc_type="periodic")``, imported only then; both yield the same
interpolant, held in scipy's coefficient layout and evaluated by the same code.
"""
from __future__ import annotations

import numpy as np


class PeriodicSpline:
    """Periodic C2 cubic through ``(time[i], values[i])``; ``values[0] == values[-1]``.

    ``values`` has shape (n + 1, channels). ``spline(t, nu)`` evaluates the ``nu``-th
    derivative (0, 1 or 2) at ``t`` taken modulo the period.
    """

    def __init__(self, time: np.ndarray, values: np.ndarray):
        time = np.asarray(time, dtype=float)
        values = np.asarray(values, dtype=float)
        self.x = time
        self.period = time[-1] - time[0]
        steps = np.diff(time)
        if np.allclose(steps, steps[0], rtol=1e-12, atol=0.0):
            self.c = _uniform_coefficients(values, steps[0])
        else:
            from scipy.interpolate import CubicSpline

            self.c = CubicSpline(time, values, axis=0, bc_type="periodic").c

    def __call__(self, t, nu: int = 0) -> np.ndarray:
        t = np.asarray(t, dtype=float)
        tau = self.x[0] + np.mod(t - self.x[0], self.period)
        i = np.clip(np.searchsorted(self.x, tau, side="right") - 1, 0, self.c.shape[1] - 1)
        dx = (tau - self.x[i])[..., None]
        c3, c2, c1, c0 = self.c[0, i], self.c[1, i], self.c[2, i], self.c[3, i]
        if nu == 0:
            return ((c3 * dx + c2) * dx + c1) * dx + c0
        if nu == 1:
            return (3 * c3 * dx + 2 * c2) * dx + c1
        if nu == 2:
            return 6 * c3 * dx + 2 * c2
        raise ValueError(f"derivative order nu = {nu}: must be 0, 1 or 2")


def _uniform_coefficients(values: np.ndarray, h: float) -> np.ndarray:
    """(4, n, channels) coefficients, highest power first (scipy's ``CubicSpline.c``)."""
    y = values[:-1]
    n = y.shape[0]
    # M[i-1] + 4 M[i] + M[i+1] = 6 / h^2 (y[i-1] - 2 y[i] + y[i+1]), cyclic in i
    rhs = 6.0 / h**2 * (np.roll(y, 1, axis=0) - 2.0 * y + np.roll(y, -1, axis=0))
    kernel = np.zeros(n)
    kernel[0], kernel[1], kernel[-1] = 4.0, 1.0, 1.0
    m = np.fft.irfft(np.fft.rfft(rhs, axis=0) / np.fft.rfft(kernel)[:, None], n=n, axis=0)
    m_next = np.roll(m, -1, axis=0)
    y_next = np.roll(y, -1, axis=0)
    return np.stack([(m_next - m) / (6.0 * h), m / 2.0,
                     (y_next - y) / h - h * (2.0 * m + m_next) / 6.0, y])


def smooth_periodic_curve(keypoints: list[tuple[float, float]], phase: np.ndarray) -> np.ndarray:
    """A C1 periodic curve (period 1) through ``(phase, value)`` keypoints, flat at each.

    Between neighbouring keypoints it follows a cubic smoothstep, so it never overshoots:
    meant for curves described by their peaks, troughs and plateau ends.
    """
    pts = sorted(keypoints)
    x = np.array([p[0] for p in pts] + [pts[0][0] + 1.0])
    v = np.array([p[1] for p in pts] + [pts[0][1]])
    u = x[0] + np.mod(np.asarray(phase, dtype=float) - x[0], 1.0)
    i = np.clip(np.searchsorted(x, u, side="right") - 1, 0, len(pts) - 1)
    s = (u - x[i]) / (x[i + 1] - x[i])
    return v[i] + (v[i + 1] - v[i]) * s * s * (3.0 - 2.0 * s)
