"""The squeak answer: does it squeak, at what pitch, in stance and in swing.

``squeak_summary(run)`` is the one function a report and a design sweep both use. It runs
the vibration pipeline (``vibration.py``), tracks f0 on the three axes together
(``pitch.py``), decides which frames sound (``verdict.py``) and summarizes them per gait
phase, because the squeak of a cycle is bimodal: high in stance (loaded), low in swing.

Phases come from the gait's load: a frame is in **stance** when the load magnitude at its
center is at least ``STANCE_LOAD_FRACTION`` (25 %) of the way from the run's smallest to
its largest load (975 N for ISO 14242-1's 300 N to 3 kN), otherwise in **swing**.

Per phase: sounding time, median f0 and its 5-95 % range over the sounding frames, and
the *dominant* f0: the median weighted by each frame's energy (mean-square level), i.e.
the pitch below which half the squeak's energy lies. The whole-cycle dominant f0 is the
number to sweep: it sits in the loud phase instead of flipping between the two modes.
"""
from __future__ import annotations

from dataclasses import asdict, dataclass, field

import numpy as np

from .bands import squeak_f0_band
from .pitch import F0Track, track_f0
from .record import Record
from ..linear.stability import SELF_EXCITED_GROWTH_1_S, stability_of_run
from .verdict import MIN_LEVEL_BY_UNIT, MIN_PROMINENCE_BY_UNIT, Verdict, squeak_verdict

STANCE_LOAD_FRACTION = 0.25


@dataclass(frozen=True)
class PhaseSqueak:
    """The squeak of one gait phase (or of the whole cycle)."""
    phase: str
    analyzed_s: float            # settled time in this phase
    sounding_s: float            # tonal (see ``verdict``)
    squeak_s: float              # tonal and self-excited
    kind: str                    # 'squeak', 'ringing' (tonal, not self-excited) or 'silent'; a recording's
                                 # 'sounding' or 'silent' (self-excitation is judged for runs only)
    mechanism: str               # of a squeak: 'negative slope', 'mode coupling' ('' otherwise)
    f0_median_Hz: float          # nan when nothing sounds
    f0_p5_Hz: float
    f0_p95_Hz: float
    f0_dominant_Hz: float        # energy-weighted median (f0s: of the squeak frames where the phase squeaks)
    level_rms: float             # RMS level over the frames that set the pitch (signal units)

    @property
    def sounds(self) -> bool:
        return self.sounding_s > 0


@dataclass(frozen=True)
class SqueakRow(Record):
    """The squeak answer as the flat numbers a sweep tabulates (SI units); the per-phase
    fields are None for a recording (no gait), nan for a phase that does not sound."""
    squeaks: bool
    kind: str
    kind_stance: str | None
    kind_swing: str | None
    mechanism: str
    squeak_s: float
    f0_median_Hz: float
    f0_stance_Hz: float | None
    f0_swing_Hz: float | None
    f0_dominant_Hz: float
    f0_dominant_stance_Hz: float | None
    f0_dominant_swing_Hz: float | None
    sounding_s: float
    sounding_stance_s: float | None
    sounding_swing_s: float | None
    f0_p5_Hz: float
    f0_p95_Hz: float
    f0_p5_stance_Hz: float | None
    f0_p95_stance_Hz: float | None
    f0_p5_swing_Hz: float | None
    f0_p95_swing_Hz: float | None


@dataclass(frozen=True)
class SqueakSummary:
    """Whole-cycle verdict and per-phase numbers (``stance``/``swing`` are None for a
    recording, which has no gait)."""
    squeaks: bool
    whole: PhaseSqueak
    stance: PhaseSqueak | None
    swing: PhaseSqueak | None
    intervals_s: tuple[tuple[float, float], ...]
    unit: str
    stance_threshold_N: float | None
    rule: dict = field(default_factory=dict)
    squeak_intervals_s: tuple[tuple[float, float], ...] = ()     # self-excited (``intervals_s``: sounding)

    def phases(self) -> list[PhaseSqueak]:
        return [p for p in (self.whole, self.stance, self.swing) if p is not None]

    def row(self) -> SqueakRow:
        """The flat numbers a sweep tabulates (SI units)."""
        def of(phase: PhaseSqueak | None, name: str):
            return None if phase is None else getattr(phase, name)

        w, stance, swing = self.whole, self.stance, self.swing
        return SqueakRow(
            squeaks=self.squeaks, kind=w.kind, kind_stance=of(stance, "kind"), kind_swing=of(swing, "kind"),
            mechanism=w.mechanism, squeak_s=w.squeak_s, f0_median_Hz=w.f0_median_Hz,
            f0_stance_Hz=of(stance, "f0_median_Hz"), f0_swing_Hz=of(swing, "f0_median_Hz"),
            f0_dominant_Hz=w.f0_dominant_Hz, f0_dominant_stance_Hz=of(stance, "f0_dominant_Hz"),
            f0_dominant_swing_Hz=of(swing, "f0_dominant_Hz"), sounding_s=w.sounding_s,
            sounding_stance_s=of(stance, "sounding_s"), sounding_swing_s=of(swing, "sounding_s"),
            f0_p5_Hz=w.f0_p5_Hz, f0_p95_Hz=w.f0_p95_Hz,
            f0_p5_stance_Hz=of(stance, "f0_p5_Hz"), f0_p95_stance_Hz=of(stance, "f0_p95_Hz"),
            f0_p5_swing_Hz=of(swing, "f0_p5_Hz"), f0_p95_swing_Hz=of(swing, "f0_p95_Hz"))

    def as_dict(self) -> dict:
        return {"squeaks": self.squeaks, "unit": self.unit, "intervals_s": [list(i) for i in self.intervals_s],
                "squeak_intervals_s": [list(i) for i in self.squeak_intervals_s],
                "stance_threshold_N": self.stance_threshold_N, "rule": self.rule,
                "phases": {p.phase: asdict(p) for p in self.phases()}}


@dataclass
class SqueakAnalysis:
    """Everything behind a SqueakSummary, for reports and figures."""
    track: F0Track
    verdict: Verdict
    summary: SqueakSummary
    stance: np.ndarray | None            # per frame, or None (a recording)
    excitation: object = None            # the frames' StabilityMap (runs), or None


def weighted_median(values: np.ndarray, weights: np.ndarray) -> float:
    """The value below which half the weight lies (nan for no values)."""
    if values.size == 0 or not np.any(weights > 0):
        return float("nan")
    order = np.argsort(values)
    cumulative = np.cumsum(weights[order])
    return float(values[order][np.searchsorted(cumulative, 0.5 * cumulative[-1])])


def _kind(squeak_s: float, sounding_s: float, min_duration_s: float) -> str:
    if squeak_s >= min_duration_s:
        return "squeak"
    return "ringing" if sounding_s >= min_duration_s else "silent"


def _phase(name: str, mask: np.ndarray, track: F0Track, verdict: Verdict, mechanisms) -> PhaseSqueak:
    """The phase's numbers; ``kind`` says whether its tone is a squeak (self-excited), ringing
    or nothing. The pitch is the squeak's (its squeak frames) where the phase squeaks, else that
    of its tone (the sounding frames): a tone that rings on beside a squeak, not fed by friction,
    does not set the pitch of the squeak."""
    hop = track.hop_s
    keep = mask & verdict.sounding
    squeak = mask & verdict.squeak
    sounding_s, squeak_s = float(keep.sum() * hop), float(squeak.sum() * hop)
    kind = _kind(squeak_s, sounding_s, verdict.thresholds["min_duration_s"])
    if mechanisms is None and kind == "squeak":     # a recording: self-excitation is judged for runs only
        kind = "sounding"
    mechanism = ""
    if kind == "squeak" and mechanisms is not None:
        names, counts = np.unique(np.asarray(mechanisms)[squeak], return_counts=True)
        mechanism = str(names[np.argmax(counts)])
    pitched = squeak if kind == "squeak" else keep
    f0 = track.f0_Hz[pitched]
    level = track.level[pitched]
    if f0.size == 0:
        nan = float("nan")
        return PhaseSqueak(name, float(mask.sum() * hop), 0.0, squeak_s, kind, mechanism, nan, nan, nan, nan, nan)
    return PhaseSqueak(name, float(mask.sum() * hop), sounding_s, squeak_s, kind, mechanism, float(np.median(f0)),
                       float(np.percentile(f0, 5)), float(np.percentile(f0, 95)),
                       weighted_median(f0, level ** 2), float(np.sqrt(np.mean(level ** 2))))


def stance_frames(frame_times_s: np.ndarray, run) -> tuple[np.ndarray, float]:
    """Per frame: in stance by the load rule (see the module docstring); and the threshold, N."""
    magnitude = np.linalg.norm(run.load_N, axis=1)
    threshold = float(magnitude.min() + STANCE_LOAD_FRACTION * (magnitude.max() - magnitude.min()))
    at_frames = np.interp(frame_times_s, run.time_s, magnitude)
    return at_frames >= threshold, threshold


def summarize(track: F0Track, verdict: Verdict, unit: str, stance: np.ndarray | None = None,
              stance_threshold_N: float | None = None, mechanisms=None) -> SqueakSummary:
    everywhere = np.ones(track.time_s.size, dtype=bool)
    whole = _phase("whole", everywhere, track, verdict, mechanisms)
    phases = (None, None) if stance is None else (_phase("stance", stance, track, verdict, mechanisms),
                                                  _phase("swing", ~stance, track, verdict, mechanisms))
    rule = {**verdict.thresholds, "dominant_f0": "median of f0 weighted by frame energy",
            "pitch": "of the squeak frames where a phase squeaks, else of its sounding frames",
            "self_excited": (f"the frame's linear map (its load, angular velocity and delta-dot(-) frozen) "
                             f"has a mode growing at >= {SELF_EXCITED_GROWTH_1_S:g} 1/s"
                             if mechanisms is not None else "judged for runs only: a recording is sounding or silent"),
            "kind": ("squeak: self-excited tone >= min_duration_s; ringing: a tone that is not; else silent"
                     if mechanisms is not None else "sounding: tone >= min_duration_s; else silent"),
            "judged": mechanisms is not None}
    if stance is not None:
        rule["stance"] = (f"|load| ≥ min + {STANCE_LOAD_FRACTION:g} (max − min) of the run's load "
                          f"({stance_threshold_N:.4g} N)")
    return SqueakSummary(verdict.squeaks, whole, *phases, tuple(verdict.intervals_s), unit,
                         stance_threshold_N, rule, tuple(verdict.squeak_intervals_s))


def analyze_squeak(signal, fs: float, unit: str, t0: float = 0.0, run=None,
                   min_prominence_db: float | None = None) -> SqueakAnalysis:
    """Track, judge and summarize ``signal`` (N,) or (N, channels) starting at time ``t0``;
    with ``run`` (its Result) the frames are also split into stance and swing and judged
    self-excited or not by the run's linear stability at each frame. ``min_prominence_db``
    is the voicing threshold (default by ``unit``: 20 dB for a run, 15 dB for a recording)."""
    from ..inputs.config import argument

    fmin, fmax = squeak_f0_band(fs)
    prominence = (MIN_PROMINENCE_BY_UNIT[unit] if min_prominence_db is None
                  else argument("voicing_db", min_prominence_db, low=6.0, high=60.0, unit="dB"))
    track = track_f0(signal, fs, fmin, fmax, min_level=MIN_LEVEL_BY_UNIT[unit], min_prominence_db=prominence)
    track.time_s = track.time_s + t0
    if run is None:
        verdict = squeak_verdict(track)
        return SqueakAnalysis(track, verdict, summarize(track, verdict, unit), None)
    excitation = stability_of_run(run, track.time_s)
    verdict = squeak_verdict(track, excitation.self_excited)
    stance, threshold = stance_frames(track.time_s, run)
    summary = summarize(track, verdict, unit, stance, threshold, excitation.mechanism)
    return SqueakAnalysis(track, verdict, summary, stance, excitation)


def analyze_run_squeak(run, vibration=None) -> SqueakAnalysis:
    """The squeak of a run: its settled, high-passed head acceleration on all three axes."""
    from .vibration import vibration_of_run

    vibration = vibration if vibration is not None else vibration_of_run(run)
    return analyze_squeak(vibration.acceleration_m_s2, vibration.sample_rate_Hz, "m/s²",
                          vibration.start_s, run)


def squeak_summary(run) -> SqueakSummary:
    """Does this run squeak, at what pitch, in stance and in swing? (see the module docstring)

    Parameters
    ----------
    run : Result
        At least 50 ms of settled contact.

    Returns
    -------
    SqueakSummary
        ``squeaks``, the sounding intervals, and per phase (``whole``, ``stance``, ``swing``)
        the sounding time, median, 5-95 % and energy-weighted dominant f0, Hz; ``row()`` the
        numbers a sweep tabulates.

    >>> import squeaklab
    >>> s = squeaklab.squeak_summary(squeaklab.simulate({"friction": {"law": "none"},
    ...                                                  "gait": {"period_s": 0.3}}))
    >>> s.squeaks, s.whole.sounding_s
    (False, 0.0)
    """
    return analyze_run_squeak(run).summary
