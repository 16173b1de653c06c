"""The report folder of ``squeaklab analyze`` (report.html, report.md, figures/, summary.json).

The report is one ``document.Document``, rendered to Markdown and to self-contained HTML;
summary.json holds every number in SI units. The squeak answer comes first: does it
squeak, at what pitch, in stance and in swing.
"""
from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..analysis.vibration import MAX_RINGDOWN_S, RINGDOWN_DB
from ..base import files
from ..inputs.bodies import stem_label
from ..inputs.parameters import contact_label, friction_label
from .document import (Bullets, Document, Figure, Paragraph, Section, Table, count, number, percent,
                       si, si_range, to_html, to_markdown, yes_no)

# --- the squeak section, shared by runs and recordings -----------------------------------------

def squeak_section(summary, voiced_fraction: float, level_rule: str) -> Section:
    s = summary
    intervals = ", ".join(si_range(a, b, "s") for a, b in s.intervals_s[:8]) + (" …" if len(s.intervals_s) > 8 else "")
    w = s.whole
    judged = s.rule.get("judged", True)          # False for a recording: sounding or silent
    what = {"squeak": f"a self-excited squeak ({w.mechanism})",
            "sounding": "a sustained tone (a recording; self-excitation is judged for runs only)",
            "ringing": "a tone that friction does not feed (ringing)", "silent": "no sustained tone"}[w.kind]
    verdict = f"**Squeaks: {yes_no(s.squeaks)}**" if judged else f"**Sounding: {yes_no(s.squeaks)}**"
    head = (f"{verdict} — {what}. Voiced over {percent(voiced_fraction)} of the analyzed "
            f"time; sounding {si(w.sounding_s, 's')} in {count(len(s.intervals_s), 'interval')}"
            + (f" ({intervals})" if s.intervals_s else "")
            + (f", of it self-excited {si(w.squeak_s, 's')}." if judged else "."))
    if w.sounding_s > 0:
        parts = [f"Dominant f0 **{si(s.whole.f0_dominant_Hz, 'Hz')}**"]
        for phase in (s.stance, s.swing):
            if phase is not None:
                parts.append(f"{phase.phase} ({phase.kind}) median {si(phase.f0_median_Hz, 'Hz')}" if phase.sounds
                             else f"silent in {phase.phase}")
        head += " " + "; ".join(parts) + "."
    rows = []
    for phase in s.phases():
        rows.append([{"whole": "whole cycle"}.get(phase.phase, phase.phase),
                     phase.kind + (f" ({phase.mechanism})" if phase.mechanism else ""), si(phase.analyzed_s, "s"),
                     si(phase.sounding_s, "s"), si(phase.squeak_s, "s") if judged else "not judged",
                     si(phase.f0_median_Hz, "Hz"),
                     si_range(phase.f0_p5_Hz, phase.f0_p95_Hz, "Hz"), si(phase.f0_dominant_Hz, "Hz"),
                     si(phase.level_rms, s.unit)])
    rule = s.rule
    bullets = [
        f"Voiced: the strongest harmonic at h = 1 or 2 stands ≥ {rule['min_prominence_dB']:g} dB above its "
        f"local floor (median power within ±{si(rule['local_floor_half_width_Hz'], 'Hz')}, harmonic windows "
        f"excluded) and {level_rule}; frames of {si(rule['frame_s'], 's')} (and a quarter of that for "
        f"fast glides) every {si(rule['hop_s'], 's')}, f0 searched in {si_range(*rule['search_Hz'], 'Hz')}.",
        f"Sounding: voiced frames in runs of ≥ {rule['min_run_frames']}. Self-excited: {rule['self_excited']}. "
        + (f"It squeaks when sounding, self-excited frames add up to ≥ {si(rule['min_duration_s'], 's')}; a tone "
           "that is not self-excited is ringing (a neutral or decaying mode rung by the gait or the start)."
           if judged else f"It is sounding when sounding frames add up to ≥ {si(rule['min_duration_s'], 's')}, "
           "else silent."),
        "Dominant f0: the median of f0 weighted by each frame's energy (half the squeak energy lies below it).",
    ]
    if "stance" in rule:
        bullets.append(f"Stance: {rule['stance']}; swing otherwise.")
    return Section("Squeak", [Paragraph(head),
                              Table(["phase", "kind", "analyzed", "sounding", "self-excited", "median f0", "5–95 % f0",
                                     "dominant f0", "RMS level"], rows),
                              Bullets(bullets)])


def _harmonics_line(h, unit: str) -> str:
    amps = ", ".join(si(x, unit) for x in h.amplitudes[:6] if np.isfinite(x))
    return (f"At {si(h.at_s, 's')}: f0 {si(h.fundamental_Hz, 'Hz')}; harmonic amplitudes {amps or '—'}; "
            f"THD {percent(h.thd) if np.isfinite(h.thd) else '—'}")


# --- runs --------------------------------------------------------------------------------------

def run_document(a, source: str) -> Document:
    """The report of a run's analysis ``a`` (``RunAnalysis``): the squeak first, then the run, each
    body's vibration, penetration, stick and slip, paths and loads."""
    body = a.vibration.body
    squeak = squeak_section(a.squeak.summary, a.squeak_numbers.voiced_fraction,
                            f"the frame's RMS {body} acceleration (all three axes) is ≥ 1 m/s²")
    squeak.blocks[-1].items.append(f"Signal: {a.squeak_numbers.signal}; so the pitch and the verdict do not "
                                   "depend on how the frame is oriented.")
    sections = [squeak, _run_section(a, source), _vibration_section(a)]
    sections += [stem_section(a.stem)] if a.stem is not None else []
    sections += [_penetration_section(a), _stick_slip_section(a.stick_slip_stats), _friction_section(a),
                 _paths_section(a), _loads_section(a)]
    return Document("squeaklab report" + (f": the {body}'s vibration" if body != "head" else ""), sections)


def _run_section(a, source: str) -> Section:
    cfg, info, pen = a.run.config, a.run_info, a.penetration
    imp, fr = cfg.implant, cfg.friction
    return Section("Run", [Bullets([
        f"Source: {source or 'in memory'}; {si(info.duration_s, 's')} at {si(info.sample_rate_Hz, 'Hz')}; "
        f"complete: {yes_no(info.complete)}.",
        f"Implant: head radius {si(imp.head_radius_m, 'm')}, radial clearance {si(imp.radial_clearance_m, 'm')}, "
        f"{imp.material}; contact law {contact_label(cfg.contact.as_dict())}; friction {friction_label(fr.as_dict())}; "
        f"support damping {si(cfg.support.damping_N_s_m, 'N s/m')}; gait {cfg.gait.file or cfg.gait.preset}.",
        f"Stem: {stem_label(cfg)}; vibration analyzed: the "
        f"{a.vibration.body}'s; integrator {cfg.solver.method} (relative tolerance {cfg.solver.rtol * 1e6:g} × 10⁻⁶, "
        f"{info.accepted_steps or 0:,} accepted steps).",
        f"Settled contact from {si(info.settled_from_s - a.vibration.ringdown_s, 's')} "
        f"(after {count(info.contact_onsets or 0, 'contact onset')}); "
        f"everything below is over the settled contact. While settling δ reached {si(pen.max_during_settling_m, 'm')} "
        f"and the normal force {si(pen.max_force_during_settling_N, 'N')}."
        + f" The vibration is analyzed from {si(info.settled_from_s, 's')}: the start-up ring-down "
          f"({si(a.vibration.ringdown_s, 's')}, until the slowest of the system's modes above 150 Hz that die out "
          f"within {MAX_RINGDOWN_S:g} s has decayed by {RINGDOWN_DB:g} dB) is left out, whichever way the run started.",
    ])])


def _vibration_section(a) -> Section:
    amplitude, body = a.vibration_amplitude, a.vibration.body
    return Section(f"{body.capitalize()} vibration", [Bullets(
        [_harmonics_line(h, "m/s²") for h in a.vibration_harmonics]
        + [f"RMS displacement of the {body} above 150 Hz per axis (x, y, z): "
           + ", ".join(si(x, "m") for x in amplitude.rms_m) + "; peak-to-peak: "
           + ", ".join(si(x, "m") for x in amplitude.peak_to_peak_m) + ".",
           "Principal vibration axis (x, y, z): " + ", ".join(number(c) for c in a.squeak_numbers.principal_axis)
           + " (it sets the one-channel listening WAV)."])])


def _penetration_section(a) -> Section:
    pen = a.penetration
    return Section("Penetration", [Bullets(
        [f"δ from {si(pen.min_m, 'm')} to {si(pen.max_m, 'm')}; in contact {percent(pen.in_contact_fraction)} "
         "of the time."]
        + [_harmonics_line(h, "m") for h in a.penetration_harmonics])])


def _stick_slip_section(st) -> Section:
    f, ratio = st.fractions, st.alternation_to_f0_median
    return Section("Stick and slip", [Bullets([
        f"Per {si(st.window_s, 's')} window: stick when |v_t| < v0 = {si(st.v0_m_s, 'm/s')} for ≥ 95 % of it, "
        "slip for ≤ 5 %, stick-slip in between.",
        f"Time in each: stick {percent(f['stick'])}, stick-slip {percent(f['stick-slip'])}, slip {percent(f['slip'])}; "
        f"stick duty cycle {percent(st.duty_range[0])} to {percent(st.duty_range[1])} "
        f"(median {percent(st.duty_median)}).",
        f"Gross slip (the mean sliding exceeds the vibration) in {percent(st.gross_slip_fraction)} of the windows; "
        "micro-slip (the vibration reverses the sliding) in the rest.",
        (f"Where it squeaks, the stick↔slip alternation runs at {number(ratio)} × the squeak f0 (median over "
         f"{count(st.alternation_windows, 'window')})." if ratio is not None
         else "No window both squeaks and alternates."),
        f"{count(len(st.intervals), 'interval')}: " + ", ".join(
            f"{i['label']} {si_range(i['start_s'], i['end_s'], 's')}" for i in st.intervals[:10])
        + (" …" if len(st.intervals) > 10 else ""),
    ])])


def _friction_section(a) -> Section:
    """The friction the contact had and, with the lubricated law, the film behind it, beside the
    friction moments measured on simulators."""
    from ..analysis.literature import MEASURED_FRICTION_MOMENTS

    d = a.design
    measured = "; ".join(m.text() for m in MEASURED_FRICTION_MOMENTS)
    items = [f"Largest friction ratio |F_f|/F_n {number(d.friction_max)}; largest friction moment |R_b n × F_f| "
             f"{si(d.max_friction_moment_Nm, 'N m')}. Measured on simulators: {measured}."]
    film = a.lubrication
    if film is not None:
        items += [
            f"Lubricant: {film.lubricant}, η {si(film.viscosity_Pa_s, 'Pa s')}; composite roughness "
            f"{si(film.composite_roughness_m, 'm')}; μ_b {number(film.boundary)}, μ_f {number(film.full_film)}.",
            f"Film thickness h_min from {si(film.film_thickness_min_m, 'm')} (median "
            f"{si(film.film_thickness_median_m, 'm')}); film ratio λ from {number(film.film_ratio_min)} (median "
            f"{number(film.film_ratio_median)}).",
            f"Regime: boundary {percent(film.boundary_fraction)} of the time, mixed {percent(film.mixed_fraction)}, "
            f"full film {percent(film.full_film_fraction)}; the film's friction level μ(λ) from "
            f"{number(film.level_min)} to {number(film.level_max)} (median {number(film.level_median)}).",
            (f"The structure's onset: friction feeds a mode from a level of {number(film.structure_onset)} on "
             f"(the linear map, that level held over the gait"
             + (f", at the run's median δ̇⁻ {si(film.onset_impact_velocity_m_s, 'm/s')}"
                if film.onset_impact_velocity_m_s is not None else "")
             + f"); μ(λ) is above it "
             f"{percent(float(np.mean(a.run.friction_coefficient[a.settled:] >= film.structure_onset)))} of the time."
             if film.structure_onset is not None else f"The structure's onset: {film.structure_onset_status}."),
            f"Rule: {film.rule}.",
        ]
    return Section("Friction" + (" and the film" if film is not None else ""), [Bullets(items)])


def _paths_section(a) -> Section:
    p = a.paths
    return Section("Contact paths", [Bullets([
        f"Contact point on the cup: {si(p.contact_path_length_m, 'm')} with the vibration, "
        f"{si(p.contact_path_gait_scale_length_m, 'm')} at gait scale (< 50 Hz); "
        f"ideal joint {si(p.ideal_path_length_m, 'm')}.",
        f"Contact normal {number(p.angle_from_ideal_deg['mean'])}° from the load on average, "
        f"{number(p.angle_from_ideal_deg['max'])}° at most.",
        f"Sliding track of the head point under the settled contact (t = {si(p.tracked_from_s, 's')}): "
        f"{si(p.sliding_track_length_m, 'm')}; relative sliding ∫|v_t|dt over the settled contact: "
        f"{si(p.sliding_distance_settled_m, 'm')} ({si(a.design.sliding_distance_m, 'm')} per gait cycle).",
    ])])


def _edge_contact_line(edge, imp) -> str:
    """Whether the liner's edge itself carried the contact, and what the linear map does not cover."""
    if edge.edge_contact_s <= 0.0:
        return (f"Edge contact: none (the contact never left the seat for the {si(imp.rim_radius_m, 'm')} edge).")
    return (f"Edge contact: {si(edge.edge_contact_s, 's')} per cycle on the {si(imp.rim_radius_m, 'm')} edge, "
            f"peak edge pressure {si(edge.max_edge_pressure_Pa, 'Pa')}; it squeaks "
            f"{si(edge.squeak_in_edge_contact_s, 's')} of that. The stability map linearizes seat contact only, "
            f"not this.")


def _loads_section(a) -> Section:
    mo, cs, edge, w, imp = a.moments, a.contact_stress, a.edge_loading, a.wear, a.run.config.implant
    return Section("Moments, stress, edge loading, wear", [Bullets([
        f"Largest |moment| {si(mo.max_magnitude_Nm, 'N m')} (per axis x, y, z: "
        + ", ".join(si(x, "N m") for x in mo.max_abs_Nm) + ")"
        + "; largest range within 5 ms: " + ", ".join(si(x, "N m") for x in mo.max_oscillation_range_Nm) + ".",
        f"Peak Hertz pressure {si(cs.max_pressure_Pa, 'Pa')}, contact radius up to {si(cs.max_contact_radius_m, 'm')}, "
        f"pressure range within 5 ms up to {si(cs.max_oscillation_range_Pa, 'Pa')}.",
        f"Edge loading: {yes_no(edge.edge_loaded)}; smallest margin from the patch edge to the liner rim "
        f"{number(edge.min_margin_deg)}° (cup {number(imp.cup_inclination_deg)}° inclination, "
        f"{number(imp.cup_anteversion_deg)}° anteversion, {number(imp.cup_coverage_deg)}° coverage).",
        _edge_contact_line(edge, imp),
        f"Wear index (Archard sliding work ∫F_n|v_t|dt): {si(w.archard_sliding_work_J_per_cycle, 'J')} per cycle; "
        f"ideal joint {si(w.ideal_joint_J_per_cycle, 'J')} (ratio {number(w.ratio_to_ideal)}).",
    ])])


def stem_section(m) -> Section:
    axes = ", ".join
    return Section("The stem's own motion", [Bullets([
        f"{m.model[0].upper() + m.model[1:]}; the force it passes to the head: mean (x, y, z) "
        f"{axes(si(v, 'N') for v in m.force_mean_N)}, largest |S| {si(m.force_max_N, 'N')}; above 150 Hz "
        f"RMS {si(m.force_vibration_rms_N, 'N')}, its spectrum's peak at {si(m.force_dominant_Hz, 'Hz')}.",
        f"Stem against head above 150 Hz, RMS per axis: {axes(si(v, 'm') for v in m.relative_displacement_rms_m)}; "
        f"peak-to-peak {axes(si(v, 'm') for v in m.relative_displacement_peak_to_peak_m)}.",
        f"The vibration between them: the stem's RMS velocity is {number(m.velocity_rms_ratio)} × the head's; "
        f"its share of the summed acceleration power {percent(m.stem_acceleration_share)}.",
        f"Rule: {m.rule}.",
    ])])


FIGURE_WORKERS = 2              # the machine we target has two cores
_RENDER: tuple | None = None     # (make_figure, folder) for the forked renderers


def _render_one(key: str) -> str:
    from .style import write_png

    make_figure, folder = _RENDER
    write_png(lambda: make_figure(key), folder / "figures" / f"{key}.png")
    return key


def _quiet_child() -> None:
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)       # the parent handles interrupts
    signal.signal(signal.SIGTERM, signal.SIG_DFL)


def render_figures(keys: list[str], make_figure, folder: Path, progress=None) -> None:
    """Draw each figure ``make_figure(key)`` into ``folder/figures/<key>.png``.

    Matplotlib costs ~0.1 s per axes whatever the data, so on a multi-core machine the
    figures are drawn by forked workers (they inherit the analysis; nothing is pickled but
    the figure names). Without ``fork`` they are drawn one after the other."""
    import multiprocessing
    import os

    global _RENDER
    workers = min(FIGURE_WORKERS, len(keys), os.cpu_count() or 1)
    _RENDER = (make_figure, folder)
    try:
        if workers > 1 and "fork" in multiprocessing.get_all_start_methods():
            import matplotlib.figure  # noqa: F401  (imported once, before the fork)

            with multiprocessing.get_context("fork").Pool(workers, initializer=_quiet_child) as pool:
                for i, key in enumerate(pool.imap_unordered(_render_one, keys)):
                    if progress is not None:
                        progress(i + 1, len(keys), f"figure {key}")
        else:
            for i, key in enumerate(keys):
                _render_one(key)
                if progress is not None:
                    progress(i + 1, len(keys), f"figure {key}")
    finally:
        _RENDER = None


@dataclass(frozen=True)
class ReportOptions:
    """How a report is written: ``figures`` False leaves them out (for scripts); ``on_answer(summary)``
    is called with summary.json's content once it and report.md are written, before any figure is
    drawn (the folder is not in place yet: it is, whole, when the call that writes it returns)."""
    figures: bool = True
    on_answer: Callable[[dict], None] | None = None


def _write_report(out: Path, document: Document, figures: list[tuple[str, str]], make_figure,
                  summary: dict, overwrite: bool, progress=None, cost_s: dict | None = None,
                  options: ReportOptions = ReportOptions()) -> Path:
    """The report folder, whole or not at all: built beside ``out`` (summary.json and report.md,
    the answer, then the figures and report.html last) and moved into place in one rename once
    complete. An interrupt leaves no new folder, and with ``overwrite`` the old one untouched;
    a SIGKILL leaves a temporary folder the next write to ``out`` removes (``files.write_folder``)."""
    figures = figures if options.figures else []
    doc = Document(document.title, document.sections
                   + ([Section("Figures", [Figure(f"figures/{key}.png", caption) for key, caption in figures])]
                      if figures else []))
    # the costliest first, so that two workers finish together (longest-first scheduling)
    keys = sorted((key for key, _ in figures), key=lambda key: -(cost_s or {}).get(key, 0.0))
    text = files.to_json(summary)

    def fill(folder: Path):
        (folder / "summary.json").write_text(text)
        (folder / "report.md").write_text(to_markdown(doc))
        if options.on_answer is not None:
            options.on_answer(files.json_ready(summary))
        if keys:
            (folder / "figures").mkdir()
            render_figures(keys, make_figure, folder, progress)
        (folder / "report.html").write_text(to_html(doc, folder))

    return files.write_folder(out, fill, overwrite=overwrite)


def write_run_report(a, out: Path, source: str = "", overwrite: bool = False, progress=None,
                     options: ReportOptions = ReportOptions()) -> Path:
    """The report folder ``out`` of a run's analysis ``a`` (``RunAnalysis``)."""
    from .run_figures import FIGURES_BY_KEY, RUN_FIGURES

    figures = [f for f in RUN_FIGURES if f.applies(a)]
    return _write_report(Path(out), run_document(a, source), [(f.key, f.caption) for f in figures],
                         lambda key: FIGURES_BY_KEY[key].draw(a), a.summary(), overwrite, progress,
                         {f.key: f.cost_s for f in figures}, options)


def write_recording_report(a, out: Path, overwrite: bool = False, progress=None,
                           options: ReportOptions = ReportOptions()) -> Path:
    """The report folder ``out`` of a recording's analysis ``a`` (``RecordingAnalysis``)."""
    from .run_figures import spectrogram_f0, squeak_figure

    info, sq = a.recording, a.squeak
    clip = f"{percent(info.clipped_fraction)} of the samples clipped" if info.clipped_fraction else "no clipping"
    squeak = squeak_section(sq.summary, float(sq.track.voiced.mean()), "the frame's RMS level is ≥ −60 dBFS")
    sections = [squeak,
                Section("Recording", [Bullets([f"{info.path}: {si(info.duration_s, 's')} at "
                                               f"{si(info.sample_rate_Hz, 'Hz')}, "
                                               f"{count(info.channels, 'channel')}; {clip}."]
                                              + [_harmonics_line(h, "FS") for h in a.harmonics])])]
    figures = [("squeak", "The squeak: f0 of the sounding frames, its energy-weighted distribution and the frame "
                          "level against the voicing threshold."),
               ("spectrogram", "Spectrogram of the recording with the f0 track, 2 × f0 and 3 × f0, and the "
                               "sounding intervals (green, top).")]

    def make(key):
        return (squeak_figure(sq, "Recording") if key == "squeak"
                else spectrogram_f0(a.spectrogram, sq.track, sq.verdict, "Recording", "FS"))

    return _write_report(Path(out), Document("squeaklab report: recording", sections), figures, make,
                         a.summary(), overwrite, progress, options=options)


# --- the answer line ---------------------------------------------------------------------------------

def summary_line(summary: dict) -> str:
    """One line for the terminal: the verdict and the pitch per phase."""
    squeak = summary["squeak"]
    phases = squeak["phases"]
    whole = phases["whole"]
    if not squeak["rule"].get("judged", True):          # a recording
        if whole["kind"] == "silent":
            return "sounding no (silent; a recording: self-excitation is judged for runs only)"
        return (f"sounding yes, dominant f0 {si(whole['f0_dominant_Hz'], 'Hz')} (a recording: self-excitation is "
                "judged for runs only)")
    if whole["kind"] == "silent":
        return "squeaks no (silent)"
    if whole["kind"] == "ringing":
        return f"squeaks no (ringing: a tone friction does not feed, dominant f0 {si(whole['f0_dominant_Hz'], 'Hz')})"
    mechanism = f" ({whole['mechanism']})" if whole["mechanism"] else ""
    parts = [f"squeaks yes{mechanism}, dominant f0 {si(whole['f0_dominant_Hz'], 'Hz')}"]
    parts += [f"{p} median {si(phases[p]['f0_median_Hz'], 'Hz')}" for p in ("stance", "swing")
              if p in phases and phases[p]["sounding_s"] > 0]
    return "; ".join(parts)


