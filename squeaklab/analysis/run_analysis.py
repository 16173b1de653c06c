"""Every analysis of one simulation, gathered for the report and its summary.json.

All statistics, levels and axes are taken over the settled contact (``vibration.py``): the
settling bounces of a start at the cup centre are shown shaded in the figures and counted
nowhere else.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .bands import GAIT_HIGHPASS_HZ, squeak_f0_band
from . import loads, paths
from .harmonics import Harmonics, harmonic_analysis
from ..inputs.gait import femur_rotation
from .spectral import Spectrogram, spectrograms
from .squeak import SqueakAnalysis, analyse_run_squeak
from .stickslip import StickSlipWindows, phase_fractions, stick_slip_windows
from .vibration import Vibration, vibration_of_run

GAIT_LOWPASS_HZ = 50.0          # below it: the contact point's gait-scale path
ENVELOPE_WINDOW_S = 0.005
STAGES = ("vibration and squeak", "spectrograms", "harmonics", "stick and slip",
          "contact paths", "loads and wear")


@dataclass
class RunAnalysis:
    run: object
    vibration: Vibration
    squeak: SqueakAnalysis
    spectrogram: Spectrogram                 # total PSD (sum over the three axes)
    axis_spectrograms: list[Spectrogram]     # x, y, z on the total's colour scale
    vibration_harmonics: list[Harmonics]
    penetration_harmonics: list[Harmonics]
    stick_slip: StickSlipWindows
    at_s: list[float]
    numbers: dict = field(default_factory=dict)
    series: dict = field(default_factory=dict)

    @property
    def settled(self) -> int:
        return self.vibration.start_index


def harmonics_numbers(h: Harmonics) -> dict:
    """A harmonic analysis for summary.json."""
    return {"at_s": h.at_s, "window_s": h.window_s, "fundamental_Hz": h.fundamental_Hz,
            "amplitudes": [None if not np.isfinite(a) else float(a) for a in h.amplitudes],
            "thd": h.thd}


def _stick_slip_numbers(w: StickSlipWindows, squeak: SqueakAnalysis) -> dict:
    track = squeak.track
    f0 = np.interp(w.centre_s, track.time_s, np.nan_to_num(track.f0_Hz, nan=0.0))
    sounding = np.interp(w.centre_s, track.time_s, squeak.verdict.sounding.astype(float)) > 0.5
    alternating = sounding & (w.alternation_Hz > 0) & (f0 > 0)
    ratio = w.alternation_Hz[alternating] / f0[alternating]
    phases = w.phases()
    return {
        "v0_m_s": w.v0_m_s, "window_s": w.window_s,
        "rule": "stick: duty >= 95 %, slip: duty <= 5 %, else stick-slip; gross slip when |mean v_t| "
                "> sqrt(2) RMS(v_t - mean)",
        "fractions": {k: float(v) for k, v in phase_fractions(phases).items()},
        "duty_median": float(np.median(w.duty)), "duty_range": [float(w.duty.min()), float(w.duty.max())],
        "gross_slip_fraction": float(w.gross_slip.mean()),
        "alternation_to_f0_median": float(np.median(ratio)) if ratio.size else None,
        "alternation_windows": int(ratio.size),
        "intervals": [{"label": p.label, "start_s": p.start_s, "end_s": p.end_s,
                       "duration_s": p.duration_s} for p in phases],
    }


@dataclass
class SettledSeries:
    """The per-sample series behind the design numbers, over the settled contact."""
    edge_margin_deg: np.ndarray
    sliding_distance_m: np.ndarray      # cumulative ∫|v_t| dt
    per_cycle: float                    # scales a settled-contact total to one gait cycle


def settled_series(run, vibration: Vibration) -> SettledSeries:
    cfg = run.metadata["config"]
    s = vibration.start_index
    t = run.time_s[s:]
    settled_s = float(t[-1] - t[0])
    imp = cfg["implant"]
    margin = loads.edge_margin_deg(run.contact_normal[s:], run.contact_radius_m[s:],
                                   run.metadata["derived"]["cup_radius_m"], imp["cup_inclination_deg"],
                                   imp["cup_anteversion_deg"], imp["cup_coverage_deg"])
    return SettledSeries(margin, paths.sliding_distance(t, run.sliding_velocity_m_s[s:]),
                         cfg["gait"]["period_s"] / settled_s if settled_s > 0 else math.nan)


def design_metrics(run, vibration: Vibration, series: SettledSeries | None = None) -> dict:
    """The design numbers a sweep tabulates, over the settled contact (SI units): largest
    penetration, peak Hertz pressure, largest |moment|, smallest edge margin, and the
    relative sliding distance and Archard wear index scaled to one gait cycle."""
    series = series if series is not None else settled_series(run, vibration)
    s = vibration.start_index
    margin = series.edge_margin_deg
    return {
        "max_penetration_m": float(run.penetration_m[s:].max()),
        "peak_pressure_Pa": float(run.contact_pressure_Pa[s:].max()),
        "max_moment_Nm": float(np.linalg.norm(run.moment_Nm[s:], axis=1).max()),
        "min_edge_margin_deg": float(np.nanmin(margin)) if np.any(np.isfinite(margin)) else math.nan,
        "sliding_distance_m": float(series.sliding_distance_m[-1]) * series.per_cycle,
        "wear_J_per_cycle": loads.archard_sliding_work(run.time_s[s:], run.normal_force_N[s:],
                                                       run.sliding_velocity_m_s[s:]) * series.per_cycle,
    }


def analyse_run(run, at_s: list[float], progress=None, vibration: Vibration | None = None) -> RunAnalysis:
    """Analyse a Result; ``progress(done, total, stage)`` is called between stages;
    ``vibration`` is the run's ``vibration_of_run``, when the caller has it already."""
    def step(i):
        if progress is not None:
            progress(i, len(STAGES), STAGES[min(i, len(STAGES) - 1)])

    md = run.metadata
    cfg, derived = md["config"], md["derived"]
    fs = float(md["sample_rate_Hz"])
    t = run.time_s
    step(0)
    vib = vibration if vibration is not None else vibration_of_run(run)
    s = vib.start_index
    squeak = analyse_run_squeak(run, vib)
    step(1)
    total, axes = spectrograms(vib.acceleration_m_s2, fs, t0=vib.start_s)
    step(2)
    fmin, fmax = squeak_f0_band(fs)
    vib_harmonics = [harmonic_analysis(vib.time_s, vib.acceleration_m_s2, at, fmin=fmin, fmax=fmax)
                     for at in at_s]
    pen_harmonics = [harmonic_analysis(t, run.penetration_m, at) for at in at_s]
    step(3)
    v0 = cfg["friction"]["v0_m_s"]
    windows = stick_slip_windows(t[s:], run.sliding_velocity_m_s[s:], v0)
    step(4)
    rb, rc = cfg["implant"]["head_radius_m"], derived["cup_radius_m"]
    normal = run.contact_normal[s:]
    contact = paths.contact_point_on_cup(normal, rc)
    ideal = paths.ideal_contact_normal(run.load_N[s:]) * rc
    gait_scale = paths.gait_scale_normal(normal, fs, GAIT_LOWPASS_HZ) * rc
    settled = settled_series(run, vib)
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
    step(5)
    margin = settled.edge_margin_deg
    edge = loads.intervals_where(t[s:], margin <= 0)
    moment_lo, moment_hi = loads.sliding_envelope(run.moment_Nm[s:], fs, ENVELOPE_WINDOW_S)
    pressure_lo, pressure_hi = loads.sliding_envelope(run.contact_pressure_Pa[s:], fs, ENVELOPE_WINDOW_S)
    clear = min(len(moment_lo) - 1, int(ENVELOPE_WINDOW_S * fs))   # the envelope's own edge
    settled_s = float(t[-1] - t[s])
    metrics = design_metrics(run, vib, settled)
    wear = metrics["wear_J_per_cycle"]
    wear_ideal = (loads.ideal_sliding_work(t[s:], run.load_N[s:], run.angular_velocity_rad_s[s:], rb)
                  * settled.per_cycle)

    summary = squeak.summary
    numbers = {
        "run": {"duration_s": md["duration_s"], "sample_rate_Hz": fs, "complete": md["complete"],
                "accepted_steps": md.get("accepted_steps"), "contact_onsets": md.get("contact_onsets"),
                "settled_from_s": vib.start_s, "settled_duration_s": settled_s,
                "config": cfg, "derived": derived},
        "squeak": {**summary.as_dict(),
                   "signal": f"head acceleration after the settled contact, high-passed at "
                             f"{GAIT_HIGHPASS_HZ:g} Hz, all three axes (summed power spectra)",
                   "voiced_fraction": float(squeak.track.voiced.mean()),
                   "principal_axis": vib.principal_axis.tolist(),
                   "tangential_axes": vib.tangential_axes.tolist(),
                   "mean_contact_normal": vib.mean_normal.tolist()},
        "vibration_harmonics": [harmonics_numbers(h) for h in vib_harmonics],
        "penetration_harmonics": [harmonics_numbers(h) for h in pen_harmonics],
        "design": metrics,
        "penetration": {"max_m": metrics["max_penetration_m"], "min_m": float(run.penetration_m[s:].min()),
                        "in_contact_fraction": float((run.penetration_m[s:] > 0).mean()),
                        "max_during_settling_m": float(run.penetration_m[:s + 1].max()),
                        "max_force_during_settling_N": float(run.normal_force_N[:s + 1].max())},
        "stick_slip": _stick_slip_numbers(windows, squeak),
        "paths": {
            "tracked_from_s": vib.start_s,
            "contact_path_length_m": float(lengths["contact_path_m"][-1]),
            "contact_path_gait_scale_length_m": float(lengths["contact_path_gait_scale_m"][-1]),
            "ideal_path_length_m": float(lengths["ideal_path_m"][-1]),
            "sliding_track_length_m": float(lengths["sliding_track_m"][-1]),
            "sliding_distance_m": float(lengths["sliding_distance_m"][-1]),
            "angle_from_ideal_deg": {"mean": float(np.nanmean(offset)), "max": float(np.nanmax(offset))},
        },
        "vibration": paths.vibration_amplitude(run.position_m[s:], fs),
        "moments": {"max_abs_Nm": np.abs(run.moment_Nm[s:]).max(axis=0).tolist(),
                    "max_oscillation_range_Nm": (moment_hi - moment_lo)[clear:-clear or None].max(axis=0).tolist(),
                    "envelope_window_s": ENVELOPE_WINDOW_S},
        "contact_stress": {"max_pressure_Pa": metrics["peak_pressure_Pa"],
                           "max_contact_radius_m": float(run.contact_radius_m[s:].max()),
                           "max_oscillation_range_Pa": float((pressure_hi - pressure_lo)[clear:-clear or None].max())},
        "edge_loading": {"min_margin_deg": metrics["min_edge_margin_deg"], "intervals_s": edge,
                         "edge_loaded": bool(edge)},
        "wear": {"archard_sliding_work_J_per_cycle": wear, "ideal_joint_J_per_cycle": wear_ideal,
                 "ratio_to_ideal": wear / wear_ideal if wear_ideal > 0 else math.nan,
                 "basis": "the settled contact, scaled to one gait cycle"},
    }
    series = {"contact": contact, "ideal": ideal, "gait_scale": gait_scale, "track": track,
              "on_head": on_head, "lengths": lengths, "margin": margin,
              "moment_envelope": (moment_lo, moment_hi), "pressure_envelope": (pressure_lo, pressure_hi)}
    step(len(STAGES))
    return RunAnalysis(run, vib, squeak, total, axes, vib_harmonics, pen_harmonics, windows,
                       list(at_s), numbers, series)
