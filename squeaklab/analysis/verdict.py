"""Does it squeak, and at what pitch?"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .pitch import F0Track
from .runs import runs

# A frame sounds when its tonal component is clear and strong enough; the run squeaks when
# such frames last long enough. Defaults, stated in every report:
MIN_CONFIDENCE = 0.5        # at least half the in-band energy in the harmonic peaks
MIN_LEVEL = 1.0             # frame RMS of the vibration signal (m/s^2 for head acceleration)
MIN_DURATION_S = 0.03       # total sounding time
MIN_RUN_FRAMES = 3          # a sounding stretch is at least this many consecutive frames


@dataclass
class Verdict:
    squeaks: bool
    fundamental_median_Hz: float
    fundamental_range_Hz: tuple[float, float]     # 5th and 95th percentile of sounding f0
    sounding_s: float
    intervals_s: list[tuple[float, float]] = field(default_factory=list)
    thresholds: dict = field(default_factory=dict)


def frame_levels(signal, track: F0Track) -> np.ndarray:
    """RMS of the signal in each tracker frame."""
    x = np.asarray(signal, dtype=float)
    starts = (track.time_s * track.sample_rate_Hz - track.frame_length / 2).round().astype(int)
    csum = np.r_[0.0, np.cumsum(x * x)]
    lo = np.clip(starts, 0, x.size)
    hi = np.clip(starts + track.frame_length, 0, x.size)
    return np.sqrt((csum[hi] - csum[lo]) / np.maximum(hi - lo, 1))


def squeak_verdict(signal, track: F0Track, *, min_confidence: float = MIN_CONFIDENCE,
                   min_level: float = MIN_LEVEL, min_duration_s: float = MIN_DURATION_S,
                   min_run_frames: int = MIN_RUN_FRAMES) -> Verdict:
    """Squeaks when voiced frames with confidence >= ``min_confidence`` and RMS level >=
    ``min_level`` form stretches of >= ``min_run_frames`` frames totalling >=
    ``min_duration_s``. Reports the median and 5-95 % range of f0 over those frames."""
    levels = frame_levels(signal, track)
    sounding = track.voiced & (track.confidence >= min_confidence) & (levels >= min_level)
    keep = np.zeros_like(sounding)
    intervals = []
    hop_s = track.hop / track.sample_rate_Hz
    for s, e, on in runs(sounding):
        if on and e - s >= min_run_frames:
            keep[s:e] = True
            intervals.append((float(track.time_s[s] - hop_s / 2), float(track.time_s[e - 1] + hop_s / 2)))
    sounding_s = float(keep.sum() * hop_s)
    f0 = track.f0_Hz[keep]
    squeaks = sounding_s >= min_duration_s
    thresholds = {"min_confidence": min_confidence, "min_level": min_level,
                  "min_duration_s": min_duration_s, "min_run_frames": min_run_frames}
    if f0.size:
        return Verdict(squeaks, float(np.median(f0)),
                       (float(np.percentile(f0, 5)), float(np.percentile(f0, 95))),
                       sounding_s, intervals, thresholds)
    return Verdict(False, float("nan"), (float("nan"), float("nan")), 0.0, [], thresholds)
