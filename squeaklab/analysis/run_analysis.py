"""Every analysis of one simulation or recording, gathered for the report and summary."""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from . import loads, paths
from .penetration import Harmonics, harmonic_analysis
from .pitch import F0Track, track_f0
from .spectral import Spectrogram, highpass, project, spectrogram
from .stickslip import Phase, phase_fractions, segment_stick_slip
from .verdict import Verdict, squeak_verdict

F0_MIN_HZ, F0_MAX_HZ = 300.0, 8000.0
GAIT_LOWPASS_HZ = 50.0          # below it: the contact point's gait-scale path
ENVELOPE_WINDOW_S = 0.005


@dataclass
class SoundAnalysis:
    """What applies to any sound or vibration signal."""
    signal: np.ndarray
    sample_rate_Hz: float
    t0: float
    unit: str
    spectrogram: Spectrogram
    track: F0Track
    verdict: Verdict
    harmonics: list[Harmonics]


@dataclass
class RunAnalysis:
    run: object
    sound: SoundAnalysis
    axis: np.ndarray
    at_s: list[float]
    penetration: list[Harmonics]
    phases: list[Phase]
    numbers: dict = field(default_factory=dict)
    series: dict = field(default_factory=dict)


# The squeak verdict's level threshold, by the unit of the signal: 1 m/s^2 RMS of head
# acceleration, and -60 dB re full scale for a recording.
MIN_LEVEL_BY_UNIT = {"m/s²": 1.0, "FS": 1e-3}


def squeak_track(signal, fs: float, unit: str, t0: float = 0.0) -> tuple[F0Track, Verdict]:
    """The f0 track and the squeak verdict, in times from ``t0``."""
    track = track_f0(signal, fs, F0_MIN_HZ, min(F0_MAX_HZ, 0.45 * fs))
    verdict = squeak_verdict(signal, track, min_level=MIN_LEVEL_BY_UNIT[unit])
    # frame times index the signal until here; from now on they are run times
    track.time_s = track.time_s + t0
    verdict.intervals_s = [(a + t0, b + t0) for a, b in verdict.intervals_s]
    return track, verdict


def analyse_sound(signal, fs: float, at_s: list[float], unit: str, t0: float = 0.0) -> SoundAnalysis:
    track, verdict = squeak_track(signal, fs, unit, t0)
    spec = spectrogram(signal, fs, t0=t0)
    time = t0 + np.arange(len(signal)) / fs
    # harmonics of the squeak: its fundamental is searched in the tracker's band (the normal
    # contact mode near 30 kHz is no squeak fundamental)
    harmonics = [harmonic_analysis(time, signal, at, window_s=0.02, fmin=F0_MIN_HZ,
                                   fmax=min(F0_MAX_HZ, 0.45 * fs)) for at in at_s]
    return SoundAnalysis(np.asarray(signal), fs, t0, unit, spec, track, verdict, harmonics)


def _lowpass(x, fs, cutoff):
    from scipy.signal import butter, sosfiltfilt

    return sosfiltfilt(butter(4, cutoff, btype="lowpass", fs=fs, output="sos"), x, axis=0)


def analyse_run(run, at_s: list[float]) -> RunAnalysis:
    md = run.metadata
    cfg, derived = md["config"], md["derived"]
    fs = md["sample_rate_Hz"]
    t = run.time_s
    acc_hp = highpass(run.acceleration_m_s2, fs, axis=0)
    signal, axis = project(acc_hp)
    sound = analyse_sound(signal, fs, at_s, "m/s²", t0=float(t[0]))
    pen = [harmonic_analysis(t, run.penetration_m, at) for at in at_s]

    speed = np.linalg.norm(run.sliding_velocity_m_s, axis=1)
    v0 = cfg["friction"]["v0_m_s"]
    phases = segment_stick_slip(t, speed, v0)

    rb, rc = cfg["implant"]["head_radius_m"], derived["cup_radius_m"]
    start = paths.first_contact_index(run.penetration_m)
    contact = paths.contact_point_on_cup(run.contact_normal, rc)
    ideal = paths.ideal_contact_normal(run.load_N) * rc
    gait_scale = np.zeros_like(contact)     # before the first contact n is undefined
    gait_scale[start:] = paths.unit(_lowpass(run.contact_normal[start:], fs, GAIT_LOWPASS_HZ)) * rc
    settled = paths.settled_contact_index(run.impact_velocity_m_s, start)
    track = paths.sliding_track(run.gait_angles_deg, rb, start, run.contact_normal)
    on_head = paths.contact_point_on_head(run.contact_normal, run.gait_angles_deg, rb)
    lengths = {
        "contact_path_m": paths.path_length(contact[start:]),
        "contact_path_gait_scale_m": paths.path_length(gait_scale[start:]),
        "ideal_path_m": paths.path_length(ideal[start:]),
        "sliding_track_m": paths.path_length(track[start:]),
        "sliding_distance_m": paths.sliding_distance(t[start:], run.sliding_velocity_m_s[start:]),
    }
    offset = np.degrees(np.arccos(np.clip(np.sum(paths.unit(run.contact_normal[start:])
                                                 * paths.unit(run.load_N[start:]), axis=1), -1, 1)))

    imp = cfg["implant"]
    margin = loads.edge_margin_deg(run.contact_normal, run.contact_radius_m, rc,
                                   imp["cup_inclination_deg"], imp["cup_anteversion_deg"],
                                   imp["cup_coverage_deg"])
    edge = loads.intervals_where(t, margin <= 0)
    moment_lo, moment_hi = loads.sliding_envelope(run.moment_Nm, fs, ENVELOPE_WINDOW_S)
    pressure_lo, pressure_hi = loads.sliding_envelope(run.contact_pressure_Pa, fs, ENVELOPE_WINDOW_S)
    # the settling bounces after a centre start are no vibration of the running joint
    vibration = paths.vibration_amplitude(run.position_m[settled:], fs)
    clear = min(len(t) - 1, settled + int(ENVELOPE_WINDOW_S * fs))   # envelope clear of settling

    cycles = max(1, int(round(md["duration_s"] / cfg["gait"]["period_s"])))
    wear = loads.archard_sliding_work(t, run.normal_force_N, run.sliding_velocity_m_s) / cycles
    wear_ideal = loads.ideal_sliding_work(t, run.load_N, run.angular_velocity_rad_s, rb) / cycles

    v = sound.verdict
    numbers = {
        "run": {"duration_s": md["duration_s"], "sample_rate_Hz": fs, "complete": md["complete"],
                "accepted_steps": md["accepted_steps"], "config": cfg, "derived": derived},
        "squeak": {
            "squeaks": v.squeaks, "fundamental_median_Hz": v.fundamental_median_Hz,
            "fundamental_range_Hz": list(v.fundamental_range_Hz), "sounding_s": v.sounding_s,
            "intervals_s": v.intervals_s, "thresholds": v.thresholds,
            "signal": "head acceleration high-passed at 150 Hz, projected on its principal axis",
            "principal_axis": axis.tolist(),
            "voiced_fraction": float(sound.track.voiced.mean()),
        },
        "penetration_harmonics": [_harmonics_numbers(h) for h in pen],
        "vibration_harmonics": [_harmonics_numbers(h) for h in sound.harmonics],
        "penetration": {"max_m": float(run.penetration_m[settled:].max()),
                        "min_m": float(run.penetration_m[settled:].min()),
                        "settled_from_s": float(t[settled]),
                        "in_contact_fraction": float((run.penetration_m[settled:] > 0).mean()),
                        "max_during_settling_m": float(run.penetration_m[:settled + 1].max()),
                        "contact_onsets": md["contact_onsets"]},
        "stick_slip": {"v0_m_s": v0, "min_phase_s": 0.002,
                       "fractions": {k: float(x) for k, x in phase_fractions(phases).items()},
                       "stick_sample_fraction": float((speed < v0).mean()),
                       "intervals": [{"label": p.label, "start_s": float(p.start_s),
                                      "end_s": float(p.end_s), "duration_s": float(p.duration_s)}
                                     for p in phases]},
        "paths": {
            "heel_strike_index": start, "heel_strike_time_s": float(t[start]),
            "contact_path_length_m": float(lengths["contact_path_m"][-1]),
            "contact_path_gait_scale_length_m": float(lengths["contact_path_gait_scale_m"][-1]),
            "ideal_path_length_m": float(lengths["ideal_path_m"][-1]),
            "path_length_difference_m": float(lengths["contact_path_m"][-1] - lengths["ideal_path_m"][-1]),
            "gait_scale_length_difference_m": float(lengths["contact_path_gait_scale_m"][-1]
                                                    - lengths["ideal_path_m"][-1]),
            "sliding_track_length_m": float(lengths["sliding_track_m"][-1]),
            "sliding_distance_m": float(lengths["sliding_distance_m"][-1]),
            "angle_from_ideal_deg": {"mean": float(np.nanmean(offset)), "max": float(np.nanmax(offset))},
        },
        "vibration": vibration,
        "moments": {"max_abs_Nm": np.abs(run.moment_Nm[settled:]).max(axis=0).tolist(),
                    "max_oscillation_range_Nm": (moment_hi - moment_lo)[clear:].max(axis=0).tolist(),
                    "envelope_window_s": ENVELOPE_WINDOW_S},
        "contact_stress": {"max_pressure_Pa": float(run.contact_pressure_Pa[settled:].max()),
                           "max_contact_radius_m": float(run.contact_radius_m[settled:].max()),
                           "max_oscillation_range_Pa": float((pressure_hi - pressure_lo)[clear:].max())},
        "edge_loading": {"min_margin_deg": float(np.nanmin(margin)),
                         "intervals_s": edge, "edge_loaded": bool(edge)},
        "wear": {"archard_sliding_work_J_per_cycle": wear,
                 "ideal_joint_J_per_cycle": wear_ideal,
                 "ratio_to_ideal": wear / wear_ideal if wear_ideal > 0 else math.nan},
    }
    axis_spectrograms = [spectrogram(acc_hp[:, i], fs, t0=float(t[0])) for i in range(3)]
    series = {"axis_spectrograms": axis_spectrograms, "contact": contact, "ideal": ideal, "gait_scale": gait_scale, "track": track,
              "on_head": on_head, "lengths": lengths, "start": start, "margin": margin,
              "moment_envelope": (moment_lo, moment_hi),
              "pressure_envelope": (pressure_lo, pressure_hi), "speed": speed}
    return RunAnalysis(run, sound, axis, at_s, pen, phases, numbers, series)


def _harmonics_numbers(h: Harmonics) -> dict:
    return {"at_s": h.at_s, "window_s": h.window_s, "fundamental_Hz": h.fundamental_Hz,
            "amplitudes": [None if not np.isfinite(a) else float(a) for a in h.amplitudes_m],
            "thd": h.thd}
