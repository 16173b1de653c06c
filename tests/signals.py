"""Synthetic test signals with known answers (shared by tests and benchmarks)."""
import numpy as np


def tone(f0, fs, duration_s, harmonics=1, glide_to=None):
    """(t, x, instantaneous f0): harmonics with amplitude 1/h, only those below Nyquist;
    ``glide_to`` makes an exponential glide from f0 to that frequency."""
    t = np.arange(int(duration_s * fs)) / fs
    if glide_to is None:
        phase = 2 * np.pi * f0 * t
        inst = np.full_like(t, f0)
    else:
        a = np.log(glide_to / f0) / duration_s
        inst = f0 * np.exp(a * t)
        phase = 2 * np.pi * f0 * (np.exp(a * t) - 1) / a
    x = np.zeros_like(t)
    for h in range(1, harmonics + 1):
        x += (h * inst < 0.49 * fs) * np.sin(h * phase) / h
    return t, x, inst


def with_noise(x, snr_db, rng):
    power = np.mean(x**2)
    return x + rng.standard_normal(x.size) * np.sqrt(power / 10 ** (snr_db / 10))


def cents(estimate, truth):
    return 1200 * np.log2(estimate / truth)
