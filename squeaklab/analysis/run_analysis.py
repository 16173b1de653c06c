"""Every analysis of one simulation, as typed sections for the report, summary.json and sweeps.

All statistics, levels and axes are taken over the settled contact (``vibration.py``): the
settling bounces of a start at the cup center are shown shaded in the figures and counted
nowhere else. Each section is a frozen ``Record`` whose ``as_dict()`` is its part of
summary.json; ``RunAnalysis.summary()`` gathers them.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..base.errors import SqueaklabError, name
from ..base.intervals import intervals_where, overlap_s
from ..inputs.gait import femur_rotation
from ..inputs.bodies import stem_label
from ..inputs.rim import cup_pole
from . import loads, paths
from .bands import GAIT_HIGHPASS_HZ, squeak_f0_band
from .harmonics import Harmonics, harmonic_analysis
from .lubrication import Lubrication, friction_numbers, lubrication_of_run
from .record import Record, plain
from .spectral import Spectrogram, spectrograms
from .squeak import SqueakAnalysis, analyze_run_squeak
from .stem import StemMotion, StemSeries, stem_motion
from .stickslip import StickSlipWindows, phase_fractions, stick_slip_windows
from .vibration import Vibration, vibration_of_run

GAIT_LOWPASS_HZ = 50.0          # below it: the contact point's gait-scale path
ENVELOPE_WINDOW_S = 0.005
STAGES = ("vibration and squeak", "spectrograms", "harmonics", "stick and slip",
          "contact paths", "loads and wear")


# --- the sections ----------------------------------------------------------------------------

@dataclass(frozen=True)
class RunInfo(Record):
    duration_s: float
    sample_rate_Hz: float
    complete: bool
    accepted_steps: int | None
    contact_onsets: int | None
    settled_from_s: float
    settled_duration_s: float
    config: dict
    derived: dict


@dataclass(frozen=True)
class SqueakNumbers(Record):
    """The squeak summary (``SqueakSummary.as_dict``) and the signal it was found in."""
    summary: dict
    signal: str
    voiced_fraction: float
    principal_axis: tuple
    tangential_axes: tuple
    mean_contact_normal: tuple

    def as_dict(self) -> dict:
        out = super().as_dict()
        return {**out.pop("summary"), **out}


@dataclass(frozen=True)
class DesignMetrics(Record):
    """The design numbers a sweep tabulates, over the settled contact (SI units): largest
    penetration, peak Hertz pressure, largest |moment| (norm of the vector), smallest edge
    margin, the relative sliding distance and Archard wear index scaled to one cycle, the largest
    friction ratio |F_f|/F_n and friction moment |R_b n x F_f| (``lubrication.friction_numbers``),
    and with the lubricated law the film: smallest and median film ratio and the share of the
    time in boundary lubrication (NaN with the other laws). Edge contact: the time per cycle the
    liner's edge carries part of the contact, and the edge patch's largest Hertz pressure (0 when
    the contact never reaches it), and how long of that the run squeaks (NaN without its squeak
    summary)."""
    max_penetration_m: float
    peak_pressure_Pa: float
    max_moment_Nm: float
    min_edge_margin_deg: float
    edge_contact_s: float
    max_edge_pressure_Pa: float
    squeak_in_edge_contact_s: float
    sliding_distance_m: float
    wear_J_per_cycle: float
    friction_max: float
    max_friction_moment_Nm: float
    film_ratio_min: float
    film_ratio_median: float
    boundary_fraction: float


@dataclass(frozen=True)
class PenetrationStats(Record):
    max_m: float
    min_m: float
    in_contact_fraction: float
    max_during_settling_m: float
    max_force_during_settling_N: float


@dataclass(frozen=True)
class StickSlipStats(Record):
    v0_m_s: float
    window_s: float
    rule: str
    fractions: dict
    duty_median: float
    duty_range: tuple
    gross_slip_fraction: float
    alternation_to_f0_median: float | None
    alternation_windows: int
    intervals: tuple


@dataclass(frozen=True)
class PathLengths(Record):
    tracked_from_s: float
    contact_path_length_m: float
    contact_path_gait_scale_length_m: float
    ideal_path_length_m: float
    sliding_track_length_m: float
    sliding_distance_settled_m: float    # ∫|v_t| dt over the settled contact (design: per cycle)
    angle_from_ideal_deg: dict


@dataclass(frozen=True)
class VibrationAmplitude(Record):
    rms_m: tuple
    peak_to_peak_m: tuple


@dataclass(frozen=True)
class Moments(Record):
    max_magnitude_Nm: float          # the largest |M|: DesignMetrics.max_moment_Nm
    max_abs_Nm: tuple                # the largest |M_x|, |M_y|, |M_z|
    max_oscillation_range_Nm: tuple
    envelope_window_s: float


@dataclass(frozen=True)
class ContactStress(Record):
    max_pressure_Pa: float
    max_contact_radius_m: float
    max_oscillation_range_Pa: float


@dataclass(frozen=True)
class EdgeLoading(Record):
    """Where the contact meets the liner's rim, over the settled contact: the smallest margin from
    the seat's patch to the cap's edge (``intervals_s``: where it is <= 0); the time per cycle the
    edge itself carries part of the contact (``edge_intervals_s``), its patch's largest Hertz
    pressure, and how long of that the run squeaks."""
    min_margin_deg: float
    intervals_s: tuple
    edge_loaded: bool
    edge_contact_s: float
    edge_intervals_s: tuple
    max_edge_pressure_Pa: float
    squeak_in_edge_contact_s: float


@dataclass(frozen=True)
class Wear(Record):
    archard_sliding_work_J_per_cycle: float
    ideal_joint_J_per_cycle: float
    ratio_to_ideal: float
    basis: str


@dataclass
class PathSeries:
    """The per-sample paths behind ``PathLengths``, for the figures (settled contact)."""
    contact: np.ndarray
    ideal: np.ndarray
    gait_scale: np.ndarray
    track: np.ndarray
    on_head: np.ndarray
    lengths: dict
    on_edge: np.ndarray           # bool per sample: the liner's edge carries part of the contact
    cap_edge: np.ndarray          # the cap's edge on the cup's sphere (points, 3), m


@dataclass
class LoadSeries:
    margin: np.ndarray
    moment_envelope: tuple
    pressure_envelope: tuple


@dataclass
class RunAnalysis:
    run: object
    vibration: Vibration
    squeak: SqueakAnalysis
    spectrogram: Spectrogram                 # total PSD (sum over the three axes)
    axis_spectrograms: list[Spectrogram]     # x, y, z on the total's color scale
    vibration_harmonics: list[Harmonics]
    penetration_harmonics: list[Harmonics]
    stick_slip: StickSlipWindows
    at_s: list[float]
    run_info: RunInfo
    squeak_numbers: SqueakNumbers
    design: DesignMetrics
    penetration: PenetrationStats
    stick_slip_stats: StickSlipStats
    paths: PathLengths
    vibration_amplitude: VibrationAmplitude
    moments: Moments
    contact_stress: ContactStress
    edge_loading: EdgeLoading
    wear: Wear
    path_series: PathSeries
    load_series: LoadSeries
    stem: StemMotion | None = None           # a run whose stem moves: the stem's own motion
    stem_series: StemSeries | None = None
    lubrication: Lubrication | None = None     # friction.law = "lubricated": the film

    @property
    def settled(self) -> int:
        return self.vibration.start_index

    def summary(self) -> dict:
        """summary.json as plain JSON data: every section's ``as_dict()``."""
        return plain({"run": self.run_info, "squeak": self.squeak_numbers,
                      "vibration_harmonics": self.vibration_harmonics,
                      "penetration_harmonics": self.penetration_harmonics,
                      "design": self.design, "penetration": self.penetration, "stick_slip": self.stick_slip_stats,
                      "paths": self.paths, "vibration": self.vibration_amplitude, "moments": self.moments,
                      "contact_stress": self.contact_stress, "edge_loading": self.edge_loading,
                      "wear": self.wear, **({"stem": self.stem} if self.stem is not None else {}),
                      **({"lubrication": self.lubrication} if self.lubrication is not None else {})})


# --- the stages ----------------------------------------------------------------------------------

@dataclass
class SettledSeries:
    """The per-sample series behind the design numbers, over the settled contact."""
    edge_margin_deg: np.ndarray
    sliding_distance_m: np.ndarray      # cumulative ∫|v_t| dt
    per_cycle: float                    # scales a settled-contact total to one gait cycle


def settled_series(run, vibration: Vibration) -> SettledSeries:
    cfg = run.config
    s = vibration.start_index
    t = run.time_s[s:]
    settled_s = float(t[-1] - t[0])
    imp = cfg.implant
    margin = loads.edge_margin_deg(run.contact_normal[s:], run.contact_radius_m[s:], run.derived.cup_radius_m,
                                   imp.cup_inclination_deg, imp.cup_anteversion_deg, imp.cup_coverage_deg,
                                   run.position_m[s:], imp.head_radius_m)
    return SettledSeries(margin, paths.sliding_distance(t, run.sliding_velocity_m_s[s:]),
                         cfg.gait.period_s / settled_s if settled_s > 0 else math.nan)


def on_edge(run, start_index: int = 0) -> np.ndarray:
    """Per sample from ``start_index`` on, whether the liner's edge carries part of the contact
    (all False when the run never reached it: it then holds no ``edge_force_share``)."""
    if "edge_force_share" not in run.arrays:
        return np.zeros(run.time_s.shape[0] - start_index, dtype=bool)
    return run.arrays["edge_force_share"][start_index:] > 0.0


def edge_intervals(run, start_index: int = 0) -> list[tuple[float, float]]:
    """The intervals, s, in which the edge carries part of the contact, from ``start_index`` on."""
    return intervals_where(run.time_s[start_index:], on_edge(run, start_index))


def squeak_in_edge_contact_s(run, vibration: Vibration, summary) -> float:
    """How long per cycle the run squeaks (``summary``: its ``SqueakSummary``; self-excited frames,
    not a tone that only rings) while the edge carries part of the contact, over the settled contact."""
    s = vibration.start_index
    settled = float(run.time_s[-1] - run.time_s[s])
    per_cycle = run.config.gait.period_s / settled if settled > 0 else math.nan
    return overlap_s(summary.squeak_intervals_s, edge_intervals(run, s)) * per_cycle


def design_metrics(run, vibration: Vibration, series: SettledSeries | None = None,
                   film: Lubrication | None = None, squeak_summary=None) -> DesignMetrics:
    """The ``DesignMetrics`` of a run (see there); ``film``: its ``lubrication_of_run``, when the
    caller has it; ``squeak_summary``: its ``SqueakSummary``, for the squeak in edge contact."""
    series = series if series is not None else settled_series(run, vibration)
    s = vibration.start_index
    margin = series.edge_margin_deg
    film = film if film is not None else lubrication_of_run(run, s, onset=False)
    return DesignMetrics(
        max_penetration_m=float(run.penetration_m[s:].max()),
        peak_pressure_Pa=float(run.contact_pressure_Pa[s:].max()),
        max_moment_Nm=float(np.linalg.norm(run.moment_Nm[s:], axis=1).max()),
        min_edge_margin_deg=float(np.nanmin(margin)) if np.any(np.isfinite(margin)) else math.nan,
        edge_contact_s=float(np.count_nonzero(on_edge(run, s))) / run.metadata["sample_rate_Hz"]
        * series.per_cycle,
        max_edge_pressure_Pa=float(run.edge_pressure_Pa[s:].max()) if "edge_pressure_Pa" in run.arrays else 0.0,
        squeak_in_edge_contact_s=math.nan if squeak_summary is None else
        squeak_in_edge_contact_s(run, vibration, squeak_summary),
        sliding_distance_m=float(series.sliding_distance_m[-1]) * series.per_cycle,
        wear_J_per_cycle=loads.archard_sliding_work(run.time_s[s:], run.normal_force_N[s:],
                                                    run.sliding_velocity_m_s[s:]) * series.per_cycle,
        **dict(zip(("friction_max", "max_friction_moment_Nm"), friction_numbers(run, s))),
        film_ratio_min=film.film_ratio_min if film else math.nan,
        film_ratio_median=film.film_ratio_median if film else math.nan,
        boundary_fraction=film.boundary_fraction if film else math.nan)


def _run_info(run, vib: Vibration) -> RunInfo:
    md = run.metadata
    t = run.time_s
    return RunInfo(md["duration_s"], float(md["sample_rate_Hz"]), md["complete"], md.get("accepted_steps"),
                   md.get("contact_onsets"), vib.start_s, float(t[-1] - t[vib.start_index]),
                   md["config"], md["derived"])


def _squeak_numbers(squeak: SqueakAnalysis, vib: Vibration) -> SqueakNumbers:
    return SqueakNumbers(squeak.summary.as_dict(),
                         f"{vib.body} acceleration after the settled contact, high-passed at {GAIT_HIGHPASS_HZ:g} Hz, "
                         "all three axes (summed power spectra)",
                         float(squeak.track.voiced.mean()), vib.principal_axis.tolist(),
                         vib.tangential_axes.tolist(), vib.mean_normal.tolist())


def _stick_slip_stats(w: StickSlipWindows, squeak: SqueakAnalysis) -> StickSlipStats:
    track = squeak.track
    f0 = np.interp(w.center_s, track.time_s, np.nan_to_num(track.f0_Hz, nan=0.0))
    sounding = np.interp(w.center_s, track.time_s, squeak.verdict.sounding.astype(float)) > 0.5
    alternating = sounding & (w.alternation_Hz > 0) & (f0 > 0)
    ratio = w.alternation_Hz[alternating] / f0[alternating]
    phases = w.phases()
    return StickSlipStats(
        v0_m_s=w.v0_m_s, window_s=w.window_s,
        rule="stick: duty >= 95 %, slip: duty <= 5 %, else stick-slip; gross slip when |mean v_t| "
             "> sqrt(2) RMS(v_t - mean)",
        fractions={k: float(v) for k, v in phase_fractions(phases).items()},
        duty_median=float(np.median(w.duty)), duty_range=(float(w.duty.min()), float(w.duty.max())),
        gross_slip_fraction=float(w.gross_slip.mean()),
        alternation_to_f0_median=float(np.median(ratio)) if ratio.size else None,
        alternation_windows=int(ratio.size),
        intervals=tuple({"label": p.label, "start_s": p.start_s, "end_s": p.end_s,
                         "duration_s": p.duration_s} for p in phases))


def _paths(run, vib: Vibration, settled: SettledSeries) -> tuple[PathLengths, PathSeries]:
    s = vib.start_index
    rb, rc = run.config.implant.head_radius_m, run.derived.cup_radius_m
    normal = run.contact_normal[s:]
    contact = paths.contact_point_on_cup(normal, rc)
    ideal = paths.ideal_contact_normal(run.load_N[s:]) * rc
    gait_scale = paths.gait_scale_normal(normal, vib.sample_rate_Hz, GAIT_LOWPASS_HZ) * rc
    rotation = femur_rotation(run.gait_angles_deg[s:])
    track = paths.sliding_track(rotation, rb, 0, normal)
    on_head = paths.contact_point_on_head(normal, rotation, rb)
    del rotation
    lengths = {
        "contact_path_m": paths.path_length(contact),
        "contact_path_gait_scale_m": paths.path_length(gait_scale),
        "ideal_path_m": paths.path_length(ideal),
        "sliding_track_m": paths.path_length(track),
        "sliding_distance_m": settled.sliding_distance_m,
    }
    offset = np.degrees(np.arccos(np.clip(np.sum(paths.unit(normal) * paths.unit(run.load_N[s:]), axis=1),
                                          -1, 1)))
    numbers = PathLengths(
        tracked_from_s=vib.start_s,
        contact_path_length_m=float(lengths["contact_path_m"][-1]),
        contact_path_gait_scale_length_m=float(lengths["contact_path_gait_scale_m"][-1]),
        ideal_path_length_m=float(lengths["ideal_path_m"][-1]),
        sliding_track_length_m=float(lengths["sliding_track_m"][-1]),
        sliding_distance_settled_m=float(lengths["sliding_distance_m"][-1]),
        angle_from_ideal_deg={"mean": float(np.nanmean(offset)), "max": float(np.nanmax(offset))})
    imp = run.config.implant
    cap_edge = paths.cap_edge_circle(cup_pole(imp.cup_inclination_deg, imp.cup_anteversion_deg),
                                     imp.cup_coverage_deg, rc)
    return numbers, PathSeries(contact, ideal, gait_scale, track, on_head, lengths, on_edge(run, s),
                               cap_edge)


def _loads(run, vib: Vibration, settled: SettledSeries, metrics: DesignMetrics):
    """Moments, contact stress, edge loading and wear, and the series the figures draw."""
    s, fs = vib.start_index, vib.sample_rate_Hz
    t = run.time_s
    margin = settled.edge_margin_deg
    edge = intervals_where(t[s:], margin <= 0)
    moment_lo, moment_hi = loads.sliding_envelope(run.moment_Nm[s:], fs, ENVELOPE_WINDOW_S)
    pressure_lo, pressure_hi = loads.sliding_envelope(run.contact_pressure_Pa[s:], fs, ENVELOPE_WINDOW_S)
    clear = min(len(moment_lo) - 1, int(ENVELOPE_WINDOW_S * fs))   # the envelope's own edge
    wear = metrics.wear_J_per_cycle
    wear_ideal = (loads.ideal_sliding_work(t[s:], run.load_N[s:], run.angular_velocity_rad_s[s:],
                                           run.config.implant.head_radius_m) * settled.per_cycle)
    moments = Moments(metrics.max_moment_Nm, np.abs(run.moment_Nm[s:]).max(axis=0).tolist(),
                      (moment_hi - moment_lo)[clear:-clear or None].max(axis=0).tolist(), ENVELOPE_WINDOW_S)
    stress = ContactStress(metrics.peak_pressure_Pa, float(run.contact_radius_m[s:].max()),
                           float((pressure_hi - pressure_lo)[clear:-clear or None].max()))
    edge_loading = EdgeLoading(metrics.min_edge_margin_deg, tuple(edge), bool(edge), metrics.edge_contact_s,
                               tuple(edge_intervals(run, s)), metrics.max_edge_pressure_Pa,
                               metrics.squeak_in_edge_contact_s)
    wear_section = Wear(wear, wear_ideal, wear / wear_ideal if wear_ideal > 0 else math.nan,
                        "the settled contact, scaled to one gait cycle")
    series = LoadSeries(margin, (moment_lo, moment_hi), (pressure_lo, pressure_hi))
    return moments, stress, edge_loading, wear_section, series


def _penetration(run, s: int, metrics: DesignMetrics) -> PenetrationStats:
    return PenetrationStats(metrics.max_penetration_m, float(run.penetration_m[s:].min()),
                            float((run.penetration_m[s:] > 0).mean()), float(run.penetration_m[:s + 1].max()),
                            float(run.normal_force_N[:s + 1].max()))


HALF_WINDOW_S = 0.01            # the harmonic analyses' 20 ms window must fit around an instant


def check_instants(at_s, t_first: float, t_last: float) -> list[float]:
    """``at_s`` as floats, each leaving room for the 20 ms harmonic window in [t_first, t_last]."""
    for at in at_s:
        if not t_first + HALF_WINDOW_S <= at <= t_last - HALF_WINDOW_S:
            raise SqueaklabError(f"{name('at_s')} {at!r}: outside the analyzed signal; allowed "
                                 f"{t_first + HALF_WINDOW_S:.4g} to {t_last - HALF_WINDOW_S:.4g} s "
                                 "(a 20 ms window must fit)")
    return [float(at) for at in at_s]


def loudest_instant(squeak: SqueakAnalysis, t_first: float, t_last: float) -> float:
    """Where the squeak is loudest: the loudest sounding frame (a squeak frame when there is
    one), else the middle of [t_first, t_last]; kept where a 20 ms window fits."""
    verdict, track = squeak.verdict, squeak.track
    if not verdict.sounding.any():
        return 0.5 * (t_first + t_last)
    frames = verdict.squeak if verdict.squeak is not None and verdict.squeak.any() else verdict.sounding
    loudest = track.time_s[int(np.argmax(np.where(frames, track.level, -np.inf)))]
    return float(np.clip(loudest, t_first + HALF_WINDOW_S, t_last - HALF_WINDOW_S))


def analyze_run(run, at_s: list[float] | None = None, progress=None, vibration: Vibration | None = None,
                body: str = "head") -> RunAnalysis:
    """Analyze a Result: the squeak, spectrograms, harmonics, stick and slip, contact paths,
    moments, stress and wear, over the settled contact.

    Parameters
    ----------
    run : Result
        At least 50 ms of settled contact.
    at_s : list of float, optional
        Instants (s) for the harmonic analyses and the figures' zooms; default: the one where
        the squeak is loudest (``loudest_instant``).
    progress : callable(done, total, stage), optional
        Called between stages.
    vibration : Vibration, optional
        The run's ``vibration_of_run``, when the caller has it already.
    body : {"head", "stem"}
        Whose vibration is analyzed (``vibration_of_run``), when ``vibration`` is not given.

    Examples
    --------
    >>> import json, squeaklab
    >>> from squeaklab.analysis.run_analysis import analyze_run
    >>> a = analyze_run(squeaklab.simulate({"solver": {"method": "rosenbrock"}}, duration_s=0.15))
    >>> a.squeak.summary.whole.kind, a.squeak.summary.whole.mechanism, len(json.dumps(a.summary())) > 1000
    ('squeak', 'negative slope', True)
    """
    def step(i):
        if progress is not None:
            progress(i, len(STAGES), STAGES[min(i, len(STAGES) - 1)])

    fs = float(run.metadata["sample_rate_Hz"])
    step(0)
    vib = vibration if vibration is not None else vibration_of_run(run, body=body)
    s = vib.start_index
    t_last = float(run.time_s[-1])
    at_s = check_instants(at_s, vib.start_s, t_last) if at_s else None
    squeak = analyze_run_squeak(run, vib)
    at_s = at_s or [loudest_instant(squeak, vib.start_s, t_last)]
    step(1)
    total, axes = spectrograms(vib.acceleration_m_s2, fs, t0=vib.start_s)
    step(2)
    fmin, fmax = squeak_f0_band(fs)
    vib_harmonics = [harmonic_analysis(vib.time_s, vib.acceleration_m_s2, at, fmin=fmin, fmax=fmax)
                     for at in at_s]
    pen_harmonics = [harmonic_analysis(run.time_s, run.penetration_m, at) for at in at_s]
    step(3)
    windows = stick_slip_windows(run.time_s[s:], run.sliding_velocity_m_s[s:], run.config.friction.v0_m_s)
    step(4)
    settled = settled_series(run, vib)
    path_numbers, path_series = _paths(run, vib, settled)
    step(5)
    film = lubrication_of_run(run, s)
    metrics = design_metrics(run, vib, settled, film, squeak.summary)
    moments, stress, edge, wear, load_series = _loads(run, vib, settled, metrics)
    position = run.stem_position_m if vib.body == "stem" else run.position_m
    amplitude = VibrationAmplitude(**paths.vibration_amplitude(position[s:], fs))
    stem, stem_series = stem_motion(run, vib, stem_label(run.config)) or (None, None)
    step(len(STAGES))
    return RunAnalysis(run, vib, squeak, total, axes, vib_harmonics, pen_harmonics, windows, list(at_s),
                       _run_info(run, vib), _squeak_numbers(squeak, vib), metrics, _penetration(run, s, metrics),
                       _stick_slip_stats(windows, squeak), path_numbers, amplitude, moments, stress, edge,
                       wear, path_series, load_series, stem, stem_series, film)
