"""Fundamental-frequency (squeak pitch) tracking from 300 Hz to 8 kHz and beyond.

Speech trackers decimate or search a coarse lag grid, which fails at squeak frequencies:
at 48 kHz an 8 kHz period is 6 samples. We work in the frequency domain instead:

1. frames of ~43 ms (Hann), zero-padded 4x, power spectrum;
2. spectral peaks more than ``prominence_db`` above the frame's median power (the noise
   floor), each refined by a parabola through its log power (sub-bin frequency);
3. f0 candidates = every peak frequency / 1..8 within [fmin, fmax], scored by harmonic
   summation (prominence of the peak matching each harmonic h, weighted 1/h; a candidate
   needs a peak at h = 1 or 2, so a tone above the band is no fundamental): the true
   fundamental beats its sub-octaves (they collect half the harmonics at half the
   weight) and its octave (it misses the odd harmonics);
4. f0 = least-squares fit f_h = h f0 over the matched harmonic peaks, power-weighted.

A frame is voiced when it has a peak above the prominence threshold and the harmonic peaks
hold at least ``min_confidence`` of the frame's in-band energy (the confidence).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import SqueaklabError

FRAME_S = 0.043
ZERO_PAD = 2


@dataclass
class F0Track:
    """Per-frame results: times at frame centres (s), f0 in Hz (nan when unvoiced),
    confidence (fraction of in-band energy in the harmonic peaks, 0..1), prominence of the
    fundamental above the noise floor (dB), and the voicing decision."""
    time_s: np.ndarray
    f0_Hz: np.ndarray
    confidence: np.ndarray
    prominence_dB: np.ndarray
    voiced: np.ndarray
    frame_length: int
    hop: int
    sample_rate_Hz: float


def frame_length_for(sample_rate_Hz: float) -> int:
    """Power of two nearest to FRAME_S seconds (2048 at 44.1/48 kHz)."""
    return int(2 ** round(np.log2(FRAME_S * sample_rate_Hz)))


def track_f0(signal, fs: float, fmin: float = 300.0, fmax: float = 8000.0, *,
             hop_s: float = 0.01, prominence_db: float = 15.0, min_confidence: float = 0.2,
             match_tolerance: float = 0.03) -> F0Track:
    """Track the fundamental frequency of a tonal (squeak) signal.

    Parameters
    ----------
    signal : 1-D array
        The sound or vibration (any unit; it is normalised per frame).
    fs : float
        Sample rate in Hz.
    fmin, fmax : float
        Search range of the fundamental, Hz (default 300 Hz to 8 kHz).
    hop_s : float
        Time between frame centres, s (default 10 ms).
    prominence_db : float
        A spectral peak must stand this far above the frame's median power (dB).
    min_confidence : float
        Voiced frames hold at least this fraction of in-band energy in harmonic peaks.
    match_tolerance : float
        Relative tolerance when matching a peak to a harmonic h * f0.

    Returns
    -------
    F0Track

    Examples
    --------
    >>> import numpy as np
    >>> fs = 48000
    >>> t = np.arange(fs) / fs
    >>> track = track_f0(np.sin(2 * np.pi * 2755.0 * t), fs)
    >>> round(float(np.nanmedian(track.f0_Hz)), 1)
    2755.0
    """
    from ._pitch_core import analyse_frames

    x = np.asarray(signal, dtype=float)
    if x.ndim != 1:
        raise SqueaklabError(f"track_f0: signal must be 1-D, got shape {x.shape}")
    if not 0 < fmin < fmax < fs / 2:
        raise SqueaklabError(f"track_f0: need 0 < fmin ({fmin}) < fmax ({fmax}) < fs/2 ({fs / 2})")
    n = frame_length_for(fs)
    hop = max(1, int(round(hop_s * fs)))
    if x.size < n:
        x = np.pad(x, (0, n - x.size))
    starts = np.arange(0, x.size - n + 1, hop)
    frames = np.lib.stride_tricks.sliding_window_view(x, n)[starts]
    window = np.hanning(n)
    n_fft = ZERO_PAD * n
    n_frames = frames.shape[0]
    f0 = np.empty(n_frames)
    confidence = np.empty(n_frames)
    prominence = np.empty(n_frames)
    block = 256                      # bound the memory of the batched FFT
    for i in range(0, n_frames, block):
        spectrum = np.fft.rfft((frames[i:i + block] - frames[i:i + block].mean(axis=1, keepdims=True))
                               * window, n=n_fft, axis=1)
        power = spectrum.real**2 + spectrum.imag**2
        analyse_frames(power, fs / n_fft, fmin, fmax, prominence_db, match_tolerance,
                       2 * ZERO_PAD, f0[i:i + block], confidence[i:i + block],
                       prominence[i:i + block])
    voiced = np.isfinite(f0) & (confidence >= min_confidence)
    f0 = np.where(voiced, f0, np.nan)
    times = (starts + n / 2) / fs
    return F0Track(times, f0, confidence, prominence, voiced, n, hop, fs)
