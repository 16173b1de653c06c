"""Spectrograms: what an acoustic engineer looks at first."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .bands import AUDIBLE_MAX_HZ

WINDOW_S = 0.02
OVERLAP = 0.75
DYNAMIC_RANGE_DB = 80.0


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


def spectrogram(signal, fs: float, window_s: float = WINDOW_S, overlap: float = OVERLAP,
                dynamic_range_dB: float = DYNAMIC_RANGE_DB, t0: float = 0.0,
                max_frequency_Hz: float = AUDIBLE_MAX_HZ, floor_dB: float | None = None) -> Spectrogram:
    """Hann-windowed short-time PSD with scipy's ``ShortTimeFFT``, linear frequency axis.

    Parameters
    ----------
    signal : array (N,) or (N, channels)
        Channels (e.g. the three axes of a vibration) are summed as powers: the total PSD,
        which does not depend on how the axes are oriented.
    fs : sample rate, Hz
    window_s : window length, s (frequency resolution ~ 1/window_s)
    overlap : fraction of the window shared by neighbouring frames (0..1)
    dynamic_range_dB : values more than this below the maximum (or below ``floor_dB``,
        when given, so that several spectrograms share one color scale) are clipped
    t0 : time of the first sample, s
    max_frequency_Hz : bins above this are dropped (default 20 kHz)

    Examples
    --------
    >>> fs = 48000; t = np.arange(fs) / fs
    >>> s = spectrogram(np.sin(2 * np.pi * 3000 * t), fs)
    >>> float(s.frequency_Hz[np.argmax(s.power_dB.mean(axis=1))])
    3000.0
    """
    x = np.asarray(signal, dtype=float)
    x = x[:, None] if x.ndim == 1 else x
    times, freqs, psds, resolution, real_overlap = _channel_psds(x, fs, window_s, overlap, max_frequency_Hz)
    return _as_spectrogram(sum(psds), times + t0, freqs, resolution, real_overlap, dynamic_range_dB,
                           1.0 / resolution, floor_dB)


def spectrograms(signal, fs: float, t0: float = 0.0, window_s: float = WINDOW_S,
                 overlap: float = OVERLAP, dynamic_range_dB: float = DYNAMIC_RANGE_DB,
                 max_frequency_Hz: float = AUDIBLE_MAX_HZ) -> tuple[Spectrogram, list[Spectrogram]]:
    """The total spectrogram of (N, channels) and one per channel, all on the total's
    color scale (its maximum less ``dynamic_range_dB``); each channel's STFT is taken once."""
    x = np.asarray(signal, dtype=float)
    times, freqs, psds, resolution, real_overlap = _channel_psds(x, fs, window_s, overlap, max_frequency_Hz)
    total = _as_spectrogram(sum(psds), times + t0, freqs, resolution, real_overlap, dynamic_range_dB,
                            1.0 / resolution, None)
    floor = float(total.power_dB.max()) - dynamic_range_dB
    return total, [_as_spectrogram(p, times + t0, freqs, resolution, real_overlap, dynamic_range_dB,
                                   1.0 / resolution, floor) for p in psds]


def welch_psd(signal, fs: float, window_s: float, overlap: float = 0.5,
              max_frequency_Hz: float = AUDIBLE_MAX_HZ) -> tuple[np.ndarray, np.ndarray]:
    """Welch's averaged PSD of (N,) or (N, channels), the channels' powers summed: the mean of
    the spectrogram's frames (periodic Hann, one-sided, density scaling; scipy.signal.welch's
    estimate for a signal whose frames have the whole signal's mean, without importing
    scipy.signal). Returns (frequencies Hz, PSD in unit^2/Hz)."""
    x = np.asarray(signal, dtype=float)
    x = x[:, None] if x.ndim == 1 else x
    _, freqs, psds, _, _ = _channel_psds(x, fs, window_s, overlap, max_frequency_Hz)
    return freqs, sum(psds).mean(axis=1)


def _channel_psds(x: np.ndarray, fs: float, window_s: float, overlap: float, max_frequency_Hz: float):
    """One-sided PSD (power of the negative frequencies folded in) of periodic-Hann frames
    centered every hop, only frames wholly inside the signal; per channel."""
    n = max(16, int(round(window_s * fs)))
    hop = max(1, int(round(n * (1.0 - overlap))))
    window = 0.5 - 0.5 * np.cos(2 * np.pi * np.arange(n) / n)
    freqs = np.fft.rfftfreq(n, 1.0 / fs)
    keep = freqs <= max_frequency_Hz
    fold = np.full(freqs.size, 2.0)
    fold[0] = 1.0
    if n % 2 == 0:
        fold[-1] = 1.0                            # the Nyquist bin has no negative twin
    scale = (fold / (fs * np.sum(window ** 2)))[keep]
    first = -(-(n // 2) // hop)                   # first center with the whole frame inside
    centers = np.arange(first, (x.shape[0] - (n - n // 2)) // hop + 1) * hop
    if centers.size == 0:
        centers = np.array([n // 2])
        x = np.pad(x, ((0, max(0, n - x.shape[0])), (0, 0)))
    psds = []
    for c in range(x.shape[1]):
        column = x[:, c] - x[:, c].mean()
        frames = np.lib.stride_tricks.sliding_window_view(column, n)[centers - n // 2]
        spectrum = np.fft.rfft(frames * window, axis=1)[:, keep]
        psds.append((spectrum.real ** 2 + spectrum.imag ** 2).T * scale[:, None])
    return centers / fs, freqs[keep], psds, fs / n, 1.0 - hop / n


def _as_spectrogram(psd, times, freqs, resolution, overlap, dynamic_range_dB, window_s, floor_dB):
    db = 10.0 * np.log10(np.maximum(psd, 1e-300))
    db = np.maximum(db, floor_dB if floor_dB is not None else db.max() - dynamic_range_dB)
    return Spectrogram(times, freqs, db, resolution, overlap, dynamic_range_dB, window_s)
