"""Spectrograms and the vibration signal an acoustic engineer listens to."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

GAIT_HIGHPASS_HZ = 150.0    # the gait motion lives below ~20 Hz; squeaks start at ~400 Hz


@dataclass
class Spectrogram:
    """Power spectral density in dB re 1 (signal unit)^2/Hz, frequency along axis 0."""
    time_s: np.ndarray
    frequency_Hz: np.ndarray
    power_dB: np.ndarray
    resolution_Hz: float
    overlap: float
    dynamic_range_dB: float
    window_s: float


def spectrogram(signal, fs: float, window_s: float = 0.02, overlap: float = 0.75,
                dynamic_range_dB: float = 80.0, t0: float = 0.0) -> Spectrogram:
    """Hann-windowed short-time PSD with scipy's ``ShortTimeFFT``, linear frequency axis.

    Parameters
    ----------
    signal : 1-D array; fs : sample rate, Hz
    window_s : window length, s (frequency resolution ~ 1/window_s)
    overlap : fraction of the window shared by neighbouring frames (0..1)
    dynamic_range_dB : values more than this below the maximum are clipped
    t0 : time of the first sample, s

    Examples
    --------
    >>> fs = 48000; t = np.arange(fs) / fs
    >>> s = spectrogram(np.sin(2 * np.pi * 3000 * t), fs)
    >>> float(s.frequency_Hz[np.argmax(s.power_dB.mean(axis=1))])
    3000.0
    """
    from scipy.signal import ShortTimeFFT
    from scipy.signal.windows import hann

    x = np.asarray(signal, dtype=float)
    n = max(16, int(round(window_s * fs)))
    hop = max(1, int(round(n * (1.0 - overlap))))
    # onesided2X: the one-sided PSD carries the power of the negative frequencies too
    stft = ShortTimeFFT(hann(n, sym=False), hop=hop, fs=fs, fft_mode="onesided2X", scale_to="psd")
    psd = stft.spectrogram(x - x.mean())
    lo, hi = stft.lower_border_end[1], stft.upper_border_begin(x.size)[1]
    psd = psd[:, lo:hi] if hi > lo else psd
    times = stft.t(x.size)[lo:hi] if hi > lo else stft.t(x.size)
    db = 10.0 * np.log10(np.maximum(psd, 1e-300))
    db = np.maximum(db, db.max() - dynamic_range_dB)
    return Spectrogram(times + t0, stft.f, db, fs / n, 1.0 - hop / n, dynamic_range_dB, n / fs)


def highpass(signal, fs: float, cutoff_Hz: float = GAIT_HIGHPASS_HZ, axis: int = 0) -> np.ndarray:
    """Zero-phase 4th-order Butterworth high-pass (removes the gait motion)."""
    from scipy.signal import butter, sosfiltfilt

    x = np.asarray(signal, dtype=float)
    sos = butter(4, cutoff_Hz, btype="highpass", fs=fs, output="sos")
    # pad by three cutoff periods (odd extension): the default few dozen samples leave an
    # edge transient that takes tens of ms to decay
    padlen = min(x.shape[axis] - 1, int(3 * fs / cutoff_Hz))
    return sosfiltfilt(sos, x, axis=axis, padlen=padlen)


def principal_axis(vectors) -> np.ndarray:
    """Unit vector of largest variance of (N, 3) samples (their first principal axis)."""
    v = np.asarray(vectors, dtype=float)
    v = v - v.mean(axis=0)
    _, _, vt = np.linalg.svd(v, full_matrices=False)
    axis = vt[0]
    return axis if axis[np.argmax(np.abs(axis))] > 0 else -axis


def vibration_signal(acceleration_m_s2, fs: float, axis="principal") -> tuple[np.ndarray, np.ndarray]:
    """High-passed head acceleration projected on an axis: (signal in m/s^2, unit axis).

    ``axis`` is 'x', 'y', 'z', 'principal' (largest vibration energy) or a 3-vector. A linear
    projection, never the magnitude, which would rectify and double the frequencies.
    """
    return project(highpass(acceleration_m_s2, fs, axis=0), axis)


def project(vectors, axis="principal") -> tuple[np.ndarray, np.ndarray]:
    """(N, 3) samples along 'x', 'y', 'z', 'principal' or a 3-vector: (signal, unit axis)."""
    hp = np.asarray(vectors, dtype=float)
    if isinstance(axis, str):
        if axis == "principal":
            direction = principal_axis(hp)
        else:
            direction = np.eye(3)["xyz".index(axis)]
    else:
        direction = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    return hp @ direction, direction
