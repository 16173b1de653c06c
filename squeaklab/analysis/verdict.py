"""Does it squeak? Sounding frames and the verdict, from an f0 track.

A frame sounds when it is voiced (a tonal line at least 20 dB above its local floor, at a
level of at least 1 m/s² RMS of head acceleration, or -60 dBFS in a recording; see
``pitch.track_f0``) and belongs to a stretch of at least ``MIN_RUN_FRAMES`` consecutive
voiced frames; the run squeaks when its sounding frames add up to ``MIN_DURATION_S``.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .pitch import F0Track
from ..base.intervals import runs

MIN_DURATION_S = 0.03       # total sounding time
MIN_RUN_FRAMES = 3          # a sounding stretch is at least this many consecutive frames
# frame RMS a squeak must reach, by the unit of the signal: head acceleration (m/s², a
# stated convention, not an audibility model) and a recording (-60 dB re full scale)
MIN_LEVEL_BY_UNIT = {"m/s²": 1.0, "FS": 1e-3}
# how far a voiced frame's strongest harmonic stands above its local floor, by the unit: a
# simulation has no noise, a recording does. 15 dB finds a tone gliding through pink noise at
# -5 dB SNR in 77 % of its frames (20 dB: 52 %) while pink noise alone is voiced in 0.3 % of
# frames, never 3 in a row, and white noise in none (docs/model.md, "Analysis")
MIN_PROMINENCE_BY_UNIT = {"m/s²": 20.0, "FS": 15.0}


@dataclass
class Verdict:
    """Per frame of the track: ``sounding`` (a tone in a stretch of >= MIN_RUN_FRAMES voiced
    frames), ``self_excited`` (friction feeds the vibration there: the linear map of the
    frame's load and angular velocity grows; all True for a recording, whose tone is taken
    as the squeak that was heard) and ``squeak`` (both). ``squeaks``: the squeak frames add
    up to ``min_duration_s``."""
    squeaks: bool
    sounding: np.ndarray
    sounding_s: float
    intervals_s: list[tuple[float, float]] = field(default_factory=list)   # of the sounding frames
    thresholds: dict = field(default_factory=dict)
    self_excited: np.ndarray | None = None
    squeak: np.ndarray | None = None
    squeak_s: float = 0.0
    squeak_intervals_s: list[tuple[float, float]] = field(default_factory=list)   # of the squeak frames


def squeak_verdict(track: F0Track, self_excited: np.ndarray | None = None, *,
                   min_duration_s: float = MIN_DURATION_S, min_run_frames: int = MIN_RUN_FRAMES) -> Verdict:
    """Sounding frames are voiced frames in stretches of >= ``min_run_frames``; squeak frames
    are the sounding ones that are ``self_excited`` (every frame when it is None); the
    signal squeaks when they add up to >= ``min_duration_s``."""
    sounding = np.zeros_like(track.voiced)
    hop_s = track.hop_s
    for s, e, on in runs(track.voiced):
        if on and e - s >= min_run_frames:
            sounding[s:e] = True
    excited = np.ones_like(sounding) if self_excited is None else np.asarray(self_excited, dtype=bool)
    squeak = sounding & excited
    sounding_s, squeak_s = float(sounding.sum() * hop_s), float(squeak.sum() * hop_s)
    thresholds = {**track.rule, "min_run_frames": min_run_frames, "min_duration_s": min_duration_s}
    return Verdict(squeak_s >= min_duration_s, sounding, sounding_s, frame_intervals(track, sounding), thresholds,
                   excited, squeak, squeak_s, frame_intervals(track, squeak))


def frame_intervals(track: F0Track, mask) -> list[tuple[float, float]]:
    """The time intervals, s, of the runs of frames where ``mask`` holds: a hop around each frame
    centre, but not before the first frame or after the last."""
    hop_s, times = track.hop_s, track.time_s
    return [(max(float(times[s] - hop_s / 2), float(times[0])), min(float(times[e - 1] + hop_s / 2), float(times[-1])))
            for s, e, on in runs(mask) if on]
