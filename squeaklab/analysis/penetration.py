"""The oscillation of the penetration depth around a chosen instant (seed Fig. 10b)."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import SqueaklabError


@dataclass
class Harmonics:
    at_s: float
    window_s: float
    fundamental_Hz: float            # nan if no tone was found
    amplitudes_m: np.ndarray         # amplitude of harmonics 1..n (same unit as the signal)
    thd: float                       # sqrt(sum A_k^2, k >= 2) / A_1
    mean_m: float
    time_s: np.ndarray               # the window's samples, detrended, for plotting
    detrended: np.ndarray


def harmonic_analysis(time_s, signal, at_s: float, window_s: float = 0.02,
                      n_harmonics: int = 6, fmin: float = 300.0, fmax: float = 12000.0) -> Harmonics:
    """Fundamental, harmonic amplitudes and THD of ``signal`` in a window centred on ``at_s``.

    The window is detrended (a quadratic removes the slow gait change), the fundamental
    found as in ``track_f0`` (harmonic summation over interpolated spectral peaks), and the
    amplitudes fitted by least squares to sines and cosines at k * f0, so they are exact for
    a stationary harmonic signal.

    Examples
    --------
    >>> t = np.arange(4000) / 200000.0
    >>> h = harmonic_analysis(t, 1e-7 * np.sin(2 * np.pi * 2800 * t), at_s=0.01)
    >>> round(h.fundamental_Hz), round(1e9 * h.amplitudes_m[0])
    (2800, 100)
    """
    from ._pitch_core import analyse_frames

    t = np.asarray(time_s, dtype=float)
    x = np.asarray(signal, dtype=float)
    if not t[0] <= at_s <= t[-1]:
        raise SqueaklabError(f"--at {at_s}: outside the run ({t[0]:g} to {t[-1]:g} s)")
    fs = 1.0 / np.median(np.diff(t))
    half = 0.5 * window_s
    sel = (t >= at_s - half) & (t <= at_s + half)
    if sel.sum() < 32:
        raise SqueaklabError(f"harmonic window of {window_s} s at {at_s} s holds too few samples")
    tw, xw = t[sel], x[sel]
    u = tw - tw.mean()
    trend = np.polyval(np.polyfit(u, xw, 2), u)
    detrended = xw - trend
    n_fft = 4 * int(2 ** np.ceil(np.log2(detrended.size)))
    spectrum = np.fft.rfft(detrended * np.hanning(detrended.size), n=n_fft)
    power = (spectrum.real**2 + spectrum.imag**2)[None, :]
    f0, conf, prom = np.empty(1), np.empty(1), np.empty(1)
    analyse_frames(power, fs / n_fft, fmin, min(fmax, 0.45 * fs), 15.0, 0.03, 8, f0, conf, prom)
    amplitudes = np.full(n_harmonics, np.nan)
    thd = np.nan
    if np.isfinite(f0[0]):
        k = np.arange(1, n_harmonics + 1)
        keep = k * f0[0] < 0.5 * fs
        phases = 2 * np.pi * f0[0] * np.outer(u, k[keep])
        design = np.hstack([np.sin(phases), np.cos(phases), np.ones((u.size, 1))])
        coef, *_ = np.linalg.lstsq(design, detrended, rcond=None)
        m = keep.sum()
        amplitudes[:m] = np.hypot(coef[:m], coef[m:2 * m])
        thd = float(np.sqrt(np.nansum(amplitudes[1:] ** 2)) / amplitudes[0])
    return Harmonics(at_s, window_s, float(f0[0]), amplitudes, thd, float(xw.mean()), tw, detrended)
