"""Each analysis on an input whose answer is known."""
import math

import numpy as np
import pytest

from squeaklab.analysis import loads, paths
from squeaklab.analysis.penetration import harmonic_analysis
from squeaklab.analysis.spectral import principal_axis, spectrogram, vibration_signal
from squeaklab.analysis.stickslip import phase_fractions, segment_stick_slip
from squeaklab.analysis.verdict import squeak_verdict
from squeaklab.analysis import track_f0
from signals import tone


def test_spectrogram_finds_a_tone_and_conserves_its_power():
    fs, f, amplitude = 48000, 3000.0, 2.0
    t = np.arange(fs) / fs
    s = spectrogram(amplitude * np.sin(2 * np.pi * f * t), fs, window_s=0.02)
    mean_psd = (10 ** (s.power_dB / 10)).mean(axis=1)
    assert s.frequency_Hz[np.argmax(mean_psd)] == pytest.approx(f, abs=s.resolution_Hz)
    assert np.sum(mean_psd) * s.resolution_Hz == pytest.approx(amplitude**2 / 2, rel=0.02)
    assert s.resolution_Hz == pytest.approx(50.0) and s.overlap == pytest.approx(0.75)


def test_vibration_signal_projects_on_the_principal_axis():
    fs = 200000
    t = np.arange(20000) / fs
    direction = np.array([1.0, 2.0, 2.0]) / 3.0
    gait = np.column_stack([np.sin(2 * np.pi * t), np.cos(2 * np.pi * t), t])   # slow, removed
    acc = np.outer(10 * np.sin(2 * np.pi * 2500 * t), direction) + 100 * gait
    signal, axis = vibration_signal(acc, fs)
    assert np.allclose(axis, direction, atol=1e-3)
    middle = slice(2000, -2000)
    assert np.allclose(signal[middle], 10 * np.sin(2 * np.pi * 2500 * t[middle]), atol=0.05)
    assert np.allclose(principal_axis(np.outer(t, -direction)), direction)


def test_penetration_harmonics_are_recovered_exactly():
    fs = 200000
    t = np.arange(int(0.04 * fs)) / fs
    amps = [10e-9, 3e-9, 1e-9]
    slow = 2.5e-6 + 1e-7 * t                       # the gait trend is removed
    x = slow + sum(a * np.sin(2 * np.pi * 2800 * (k + 1) * t + k) for k, a in enumerate(amps))
    h = harmonic_analysis(t, x, at_s=0.02, window_s=0.02, n_harmonics=4)
    assert h.fundamental_Hz == pytest.approx(2800.0, rel=1e-4)
    assert np.allclose(h.amplitudes_m[:3], amps, rtol=1e-3)
    assert h.amplitudes_m[3] < 1e-12
    assert h.thd == pytest.approx(math.hypot(3, 1) / 10, rel=1e-3)


def test_stick_slip_segmentation_of_a_known_pattern():
    fs = 200000
    t = np.arange(int(0.4 * fs)) / fs
    v0 = 1e-4
    speed = np.full(t.size, 1e-2)                    # slip
    speed[t < 0.1] = 1e-6                            # stick for 100 ms
    alternating = (t >= 0.2) & (t < 0.3)
    speed[alternating & ((t * 2000).astype(int) % 2 == 0)] = 1e-6   # 0.5 ms stick, 0.5 ms slip
    phases = segment_stick_slip(t, speed, v0)
    expected = [("stick", 0.0, 0.1), ("slip", 0.1, 0.2), ("stick-slip", 0.2, 0.3), ("slip", 0.3, 0.4)]
    assert [p.label for p in phases] == [e[0] for e in expected]
    for p, (_, start, end) in zip(phases, expected):    # boundaries within half a 1 ms cycle
        assert p.start_s == pytest.approx(start, abs=6e-4) and p.end_s == pytest.approx(end, abs=6e-4)
    fractions = phase_fractions(phases)
    assert fractions["stick"] == pytest.approx(0.25, abs=2e-3)
    assert fractions["stick-slip"] == pytest.approx(0.25, abs=2e-3)


def test_sliding_track_of_a_pure_flexion_is_an_arc():
    n = 1001
    angles = np.zeros((n, 3))
    angles[:, 0] = np.linspace(0.0, 30.0, n)          # flexion 0 -> 30 deg about x
    normal = np.tile([0.0, 0.0, 1.0], (n, 1))           # contact at the pole throughout
    track = paths.sliding_track(angles, 0.016, 0, normal)
    assert paths.path_length(track)[-1] == pytest.approx(0.016 * math.radians(30.0), rel=1e-6)
    assert paths.path_length(paths.contact_point_on_cup(normal, 0.01605))[-1] == 0.0
    on_head = paths.contact_point_on_head(normal, angles, 0.016)
    assert paths.path_length(on_head)[-1] == pytest.approx(0.016 * math.radians(30.0), rel=1e-6)


def test_sliding_distance_and_wear_index_of_constant_sliding():
    t = np.linspace(0.0, 2.0, 2001)
    v = np.tile([0.03, 0.04, 0.0], (t.size, 1))        # 0.05 m/s
    assert paths.sliding_distance(t, v)[-1] == pytest.approx(0.1)
    assert loads.archard_sliding_work(t, np.full(t.size, 2000.0), v) == pytest.approx(200.0)
    omega = np.tile([2.0, 0.0, 0.0], (t.size, 1))
    load = np.tile([0.0, 0.0, 1000.0], (t.size, 1))
    assert loads.ideal_sliding_work(t, load, omega, 0.016) == pytest.approx(1000 * 0.032 * 2)


def test_cup_pole_and_edge_margin():
    assert np.allclose(loads.cup_pole(45.0, 0.0), [math.sqrt(0.5), 0.0, math.sqrt(0.5)])
    assert np.allclose(loads.cup_pole(0.0, 0.0), [0.0, 0.0, 1.0])
    assert loads.cup_pole(45.0, 20.0)[1] < 0             # anteverted: the pole leans back
    pole = loads.cup_pole(45.0, 0.0)
    a, rc = 0.002, 0.016
    margin = loads.edge_margin_deg(pole[None], np.array([a]), rc, 45.0, 0.0, 170.0)
    assert margin[0] == pytest.approx(85.0 - math.degrees(a / rc))
    # at 80 deg from the pole with a 6 deg patch, a 170 deg liner is edge loading
    tilted = np.array([[math.sin(math.radians(125)), 0.0, math.cos(math.radians(125))]])
    assert loads.edge_margin_deg(tilted, np.array([rc * math.radians(6)]), rc, 45, 0, 170)[0] < 0
    assert loads.intervals_where(np.arange(6.0), [0, 1, 1, 0, 1, 0]) == [(1.0, 2.0), (4.0, 4.0)]


def test_envelope_range_of_a_sine_is_twice_its_amplitude():
    fs = 100000
    t = np.arange(fs // 10) / fs
    lo, hi = loads.sliding_envelope(3.0 * np.sin(2 * np.pi * 2500 * t), fs, 0.005)  # crests on samples
    assert np.allclose((hi - lo)[1000:-1000], 6.0, rtol=1e-3)


def test_squeak_verdict_on_a_tone_burst_and_on_noise():
    fs = 48000
    rng = np.random.default_rng(5)
    t, x, _ = tone(2755.0, fs, 2.0, 4)
    burst = np.where((t > 0.5) & (t < 1.5), 50.0 * x, 0.0) + 0.05 * rng.standard_normal(t.size)
    v = squeak_verdict(burst, track_f0(burst, fs))
    assert v.squeaks and v.fundamental_median_Hz == pytest.approx(2755.0, rel=1e-3)
    assert v.sounding_s == pytest.approx(1.0, abs=0.06)
    assert v.intervals_s[0][0] == pytest.approx(0.5, abs=0.04)
    quiet = 0.05 * rng.standard_normal(t.size)
    assert not squeak_verdict(quiet, track_f0(quiet, fs)).squeaks
