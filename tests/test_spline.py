"""Our FFT periodic spline is scipy's periodic CubicSpline."""
import numpy as np
import pytest
from scipy.interpolate import CubicSpline

from squeaklab.inputs.spline import PeriodicSpline, smooth_periodic_curve


@pytest.mark.parametrize("nonuniform", [False, True])
def test_periodic_spline_equals_scipy(nonuniform):
    rng = np.random.default_rng(3)
    t = np.linspace(0.0, 1.3, 41)
    if nonuniform:
        t[1:-1] += rng.uniform(-0.01, 0.01, t.size - 2)
    y = rng.standard_normal((t.size, 3))
    y[-1] = y[0]
    ours, ref = PeriodicSpline(t, y), CubicSpline(t, y, axis=0, bc_type="periodic")
    probe = np.linspace(-0.5, 3.0, 997)
    wrapped = np.mod(probe, 1.3)
    for nu in (0, 1, 2):
        assert np.allclose(ours(probe, nu), ref(wrapped, nu), rtol=1e-10, atol=1e-10)


def test_smooth_curve_hits_keypoints_flat_without_overshoot():
    keys = [(0.1, 1.0), (0.4, 3.0), (0.7, 0.5)]
    phase = np.linspace(0, 1, 20001)
    v = smooth_periodic_curve(keys, phase)
    for x, value in keys:
        assert smooth_periodic_curve(keys, np.array([x]))[0] == pytest.approx(value)
    assert v.min() == pytest.approx(0.5) and v.max() == pytest.approx(3.0)
    slope = np.gradient(v, phase)
    for x, _ in keys:
        assert abs(slope[int(round(x * 20000))]) < 1e-2
