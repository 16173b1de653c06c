"""The report's figures. Each function takes an analysis and returns a matplotlib Figure.

Conventions, for a reader who prints them: units on every axis; the settling of a start at
the cup center shaded grey and left out of the axis limits; legends outside the data;
spectrograms that are compared share one color scale; dense signals (200 kHz over a gait
cycle) drawn as their min/max envelope per pixel column, which looks the same as every
sample and draws in a fraction of the time.
"""
from __future__ import annotations

import textwrap
from dataclasses import dataclass
from collections.abc import Callable

import numpy as np

from ..analysis.stickslip import speed_distribution
from ..base.intervals import runs
from .document import si, si_range
from .style import figure, log_axis, subplots

UM = 1e6
MM = 1e3
ENVELOPE_BINS = 1500
MAX_PATH_POINTS = 12_000
PATH_COLOR_STEPS = 300
SETTLING = {"color": "0.82", "lw": 0, "zorder": 0}
PHASE_COLORS = {"stance": "tab:red", "swing": "tab:blue", "whole": "tab:purple"}
EDGE = {"color": "#1b7f79", "lw": 0, "zorder": 3}
STICK_COLORS = {"stick": "tab:red", "stick-slip": "tab:orange", "slip": "tab:green"}


def _envelope(t, y, bins: int = ENVELOPE_BINS):
    """Bin centers and the min and max of ``y`` (N,) or (N, k) in each of ``bins`` bins."""
    y = np.asarray(y)
    n = len(t)
    if n <= 2 * bins:
        return np.asarray(t), y, y
    per = n // bins
    used = per * bins
    shaped = y[:used].reshape((bins, per) + y.shape[1:])
    centers = np.asarray(t)[:used].reshape(bins, per).mean(axis=1)
    return centers, shaped.min(axis=1), shaped.max(axis=1)


def _band(ax, t, y, color, label=None, lw=0.8):
    """Draw a dense signal as its envelope (a filled band with its mid line)."""
    tc, lo, hi = _envelope(t, y)
    ax.fill_between(tc, lo, hi, color=color, alpha=0.45, lw=0, label=label)
    ax.plot(tc, 0.5 * (lo + hi), color=color, lw=lw)


def _strided(points, limit: int = MAX_PATH_POINTS):
    step = max(1, len(points) // limit)
    return points[::step]


def _settling(ax, a, label=True) -> bool:
    """Shade the settling of a center start and mark where the settled contact begins (a few
    ms of a gait cycle: the line keeps it visible); False when the run starts settled."""
    t0, ts = float(a.run.time_s[0]), a.vibration.start_s
    if ts <= t0:
        return False
    ax.axvspan(t0, ts, **SETTLING)
    ax.axvline(ts, color="0.45", ls="--", lw=0.8,
               label=f"settled from {si(ts, 's')}\n(before it: excluded)" if label else None)
    return True


def _limits(ax, *arrays, pad=0.06, floor=None):
    values = np.concatenate([np.ravel(np.asarray(x, dtype=float)) for x in arrays])
    values = values[np.isfinite(values)]
    if values.size == 0:
        return
    lo, hi = float(values.min()), float(values.max())
    span = hi - lo or abs(hi) or 1.0
    ax.set_ylim(lo - pad * span if floor is None else floor, hi + pad * span)


def _time_axis(ax, a, label=True):
    ax.set_xlim(float(a.run.time_s[0]), float(a.run.time_s[-1]))
    if label:
        ax.set_xlabel("time (s)")


EDGE_LABEL = "on the liner's edge"


def _edge_strip(ax, intervals_s, label: bool = True, bottom: float = 0.0):
    """Mark where the liner's edge carries part of the contact: a strip across the time axis at
    ``bottom`` (axes height), for a panel where nothing is drawn there (above the f0 track's top,
    a spectrogram's top beside the sounding bands, the rim margin's top while on the edge)."""
    for i, (a0, a1) in enumerate(intervals_s):
        ax.axvspan(a0, a1, ymin=bottom, ymax=bottom + 0.035, **EDGE,
                   label=EDGE_LABEL if label and i == 0 else None)


def _edge_shade(ax, intervals_s, label: bool = True):
    """The same, as a pale band behind the data, for a panel whose curve may pass anywhere."""
    for i, (a0, a1) in enumerate(intervals_s):
        ax.axvspan(a0, a1, color=EDGE["color"], alpha=0.12, lw=0, zorder=0,
                   label=EDGE_LABEL if label and i == 0 else None)


def _colorbar(fig, mesh, axes, label: str, width: float = 0.013, gap: float = 0.01):
    """A color bar in its own axes just right of ``axes`` (one or several), placed by hand
    because the figures do not use a layout engine (it costs ~0.5 s a figure). Call it after
    ``subplots_adjust``: the positions are read from the subplot parameters, without a draw
    (none of these axes has a fixed aspect, which only a draw would apply)."""
    boxes = [a.get_position() for a in np.atleast_1d(axes)]
    x1 = max(b.x1 for b in boxes)
    y0, y1 = min(b.y0 for b in boxes), max(b.y1 for b in boxes)
    cax = fig.add_axes([x1 + gap, y0, width, y1 - y0])
    fig.colorbar(mesh, cax=cax).set_label(label)
    return cax


def _outside_legend(ax, **kw):
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0, frameon=False, **kw)


def _cup_plane(ax):
    """x-y projection of the cup, as the paper's Figs. 5-6: equal scales, mm; the axes box
    shrinks to the data's shape rather than the limits widening into empty space."""
    ax.set_xlabel("x, lateral → medial (mm)")
    ax.set_ylabel("y, posterior → anterior (mm)")
    ax.set_aspect("equal", adjustable="box")


def _path_density(ax, points_mm, cmap: str, label: str):
    """Where a vibrating path spends its time, as a 2-D histogram (log counts; rasterized):
    a path of thousands of fast oscillations drawn as a line fills its area with ink."""
    from matplotlib import colormaps
    from matplotlib.colors import LogNorm
    from matplotlib.lines import Line2D

    span = np.ptp(points_mm, axis=0).max() or 1.0
    bins = [max(2, int(np.ceil(200 * np.ptp(points_mm[:, k]) / span))) for k in (0, 1)]   # square cells
    counts, xe, ye = np.histogram2d(points_mm[:, 0], points_mm[:, 1], bins=bins)
    ax.pcolormesh(xe, ye, np.where(counts > 0, counts, np.nan).T, cmap=cmap, norm=LogNorm(), rasterized=True,
                  shading="flat")
    return Line2D([], [], color=colormaps[cmap](0.7), lw=6, label=label)       # the legend's entry


# --- the squeak ------------------------------------------------------------------------------

def _f0_panels(ax_f0, ax_hist, sq) -> list[str]:
    """f0 of the sounding frames per phase (squeak frames filled, ringing ones hollow), the
    dominant f0 lines and the energy-weighted distribution; returns the note's lines."""
    tr, v, s = sq.track, sq.verdict, sq.summary
    phases = [("stance", sq.stance), ("swing", ~sq.stance)] if sq.stance is not None else [("whole", None)]
    sounding_f0 = tr.f0_Hz[v.sounding]
    top = float(sounding_f0.max()) / 1e3 if sounding_f0.size else 1.0
    bins = np.geomspace(200.0, max(400.0, 1.1 * 1e3 * top), 48) / 1e3
    lines = []
    for name, mask in phases:
        keep = v.sounding & (mask if mask is not None else True)
        color = PHASE_COLORS[name]
        phase = getattr(s, name)
        squeak = keep & v.squeak if v.squeak is not None else keep
        frames = "squeak frames" if s.rule.get("judged", True) else "sounding frames"      # a recording: sounding
        ax_f0.plot(tr.time_s[squeak], tr.f0_Hz[squeak] / 1e3, ".", ms=4, color=color,
                   label=f"{name}, {frames}" if squeak.any() else None)
        ringing = keep & ~squeak
        if ringing.any():        # a tone that friction does not feed: hollow
            ax_f0.plot(tr.time_s[ringing], tr.f0_Hz[ringing] / 1e3, "o", ms=3, mfc="none", mec=color, mew=0.6,
                       label=f"{name}, ringing (not self-excited)")
        if phase.sounds:
            ax_f0.axhline(phase.f0_dominant_Hz / 1e3, color=color, ls="--", lw=1)
            weights = tr.level[keep] ** 2
            ax_hist.hist(tr.f0_Hz[keep] / 1e3, bins=bins,
                         weights=weights / max(np.sum(tr.level[v.sounding] ** 2), 1e-300),
                         orientation="horizontal", color=color, alpha=0.65, label=name)
            lines += [f"{name}: sounding {si(phase.sounding_s, 's')}",
                      f"   median {si(phase.f0_median_Hz, 'Hz')}",
                      f"   5–95 %: {si_range(phase.f0_p5_Hz, phase.f0_p95_Hz, 'Hz')}",
                      f"   dominant {si(phase.f0_dominant_Hz, 'Hz')}", ""]
        else:
            lines += [f"{name}: silent", ""]
    if s.whole.sounds and sq.stance is not None:
        ax_f0.axhline(s.whole.f0_dominant_Hz / 1e3, color="k", ls=":", lw=1.2)
        lines = [f"whole cycle: dominant {si(s.whole.f0_dominant_Hz, 'Hz')}", "   (dotted line)", ""] + lines
    ax_f0.set_ylim(0, 1.15 * top)
    return lines


def _level_and_load(fig, grid, ax_f0, ax_level, sq, run, has_gait):
    """The frame level against the voicing gate and (for a run) the load with the stance
    threshold; returns the bottom axes. Legends sit above the axes, never over a curve."""
    tr, s = sq.track, sq.summary
    level_db = 20 * np.log10(np.maximum(tr.level, 1e-12))
    ax_level.plot(tr.time_s, level_db, color="k", lw=1, label="frame RMS level")
    threshold = tr.rule["min_level"]
    if threshold > 0:
        ax_level.axhline(20 * np.log10(threshold), color="tab:red", ls="--", lw=1,
                         label=f"voicing level {threshold:g} {s.unit}")
    ax_level.set_ylabel(f"level (dB re 1 {s.unit})")
    above = {"loc": "lower right", "bbox_to_anchor": (1.0, 1.0), "ncol": 2, "frameon": False, "borderaxespad": 0.2}
    ax_level.legend(**above)
    if not has_gait:
        return ax_level
    ax_load = fig.add_subplot(grid[2, 0], sharex=ax_f0)
    ax_level.tick_params(labelbottom=False)
    t_ds = _strided(run.time_s, 3000)
    ax_load.plot(t_ds, np.linalg.norm(_strided(run.load_N, 3000), axis=1) / 1e3, color="tab:brown", lw=1.2,
                 label="|load|")
    ax_load.axhline(s.stance_threshold_N / 1e3, color="tab:brown", ls=":", lw=1, label="stance threshold")
    ax_load.set_ylabel("load (kN)")
    ax_load.legend(**above)
    return ax_load


def squeak_figure(sq, title: str, run=None, edge_intervals_s=()):
    """f0 of the sounding frames over time, colored by gait phase, its energy-weighted
    distribution per phase, the frame level against the voicing threshold and (for a run)
    the load that decides stance and swing; where the liner's edge carries the contact, a strip."""
    has_gait = run is not None and sq.stance is not None
    fig = figure(figsize=(11, 7.4 if has_gait else 6))
    rows = [2.3, 1, 1] if has_gait else [2.3, 1]
    grid = fig.add_gridspec(len(rows), 2, width_ratios=[4, 1.35], height_ratios=rows)
    ax_f0 = fig.add_subplot(grid[0, 0])
    ax_hist = fig.add_subplot(grid[0, 1], sharey=ax_f0)
    ax_level = fig.add_subplot(grid[1, 0], sharex=ax_f0)
    tr, s = sq.track, sq.summary
    lines = _f0_panels(ax_f0, ax_hist, sq)
    _edge_strip(ax_f0, edge_intervals_s, bottom=0.965)   # the axis reaches 1.15 x the top f0: free
    ax_f0.set_ylabel("f0 (kHz); dashed: dominant")
    verdict_text = {"squeak": f"squeaks ({s.whole.mechanism})" if s.whole.mechanism else "squeaks",
                    "sounding": "a sustained tone",
                    "ringing": "does not squeak: its tone is ringing, not fed by friction",
                    "silent": "does not squeak (silent)" if s.rule.get("judged", True) else "silent"}[s.whole.kind]
    judged = (f", self-excited {si(s.whole.squeak_s, 's')}" if s.rule.get("judged", True)
              else " (a recording: self-excitation is judged for runs only)")
    ax_f0.set_title(f"{title}: {verdict_text} — sounding {si(s.whole.sounding_s, 's')}{judged}")
    ax_f0.legend(loc="lower left", markerscale=2)
    ax_f0.tick_params(labelbottom=False)
    ax_hist.set_xlabel("share of the tone's energy")
    ax_hist.set_title("f0 distribution (energy-weighted)")
    ax_hist.tick_params(labelleft=False)
    ax_note = fig.add_subplot(grid[1:, 1])
    ax_note.axis("off")
    ax_note.text(0.04, 0.8, "\n".join(lines), va="top", ha="left", fontsize=8.5, linespacing=1.35,
                 transform=ax_note.transAxes)
    last = _level_and_load(fig, grid, ax_f0, ax_level, sq, run, has_gait)
    for ax in [ax_f0, ax_level] + ([last] if has_gait else []):
        for a0, a1 in (spans(tr.time_s, sq.stance) if sq.stance is not None else []):
            ax.axvspan(a0 - 0.5 * tr.hop_s, a1 - 0.5 * tr.hop_s, color=PHASE_COLORS["stance"], alpha=0.06, lw=0)
    last.set_xlabel("time (s); stance shaded" if sq.stance is not None else "time (s)")
    ax_f0.set_xlim(float(tr.time_s[0]), float(tr.time_s[-1]))
    fig.subplots_adjust(left=0.07, right=0.98, bottom=0.07, top=0.95, hspace=0.3, wspace=0.05)
    return fig


def spectrogram_f0(spec, track, verdict, title: str, unit: str, edge_intervals_s=()):
    """Spectrogram with the f0 track and two harmonics marked on it (sparse hollow markers, so
    the partials stay visible), the sounding and squeak intervals and edge contact (top bands);
    the frequency axis reaches a little above 3 f0 (the whole band is in the per-axis spectrograms)."""
    fig, ax = subplots(figsize=(11, 5))
    mesh = ax.pcolormesh(spec.time_s, spec.frequency_Hz / 1e3, spec.power_dB, shading="auto",
                         cmap="magma", rasterized=True)
    voiced = np.flatnonzero(np.isfinite(track.f0_Hz))
    every = voiced[:: max(1, voiced.size // 70)]
    from matplotlib.lines import Line2D

    handles = []
    for k, marker in ((1, "o"), (2, "^"), (3, "s")):
        ax.plot(track.time_s[every], k * track.f0_Hz[every] / 1e3, marker, mfc="none", mec="white", ms=4,
                mew=0.9, ls="none")
        handles.append(Line2D([], [], marker=marker, mfc="none", mec="k", ls="none",   # visible on white
                              label="f0 track" if k == 1 else f"{k} × f0"))
    for i, (a0, a1) in enumerate(verdict.intervals_s):
        ax.axvspan(a0, a1, ymin=0.975, ymax=1.0, color="#5fae6e", label="sounds" if i == 0 else None)
    if verdict.squeak is not None and np.any(verdict.sounding != verdict.squeak):
        # only part of the tone is a squeak: mark that part beneath the sounding band
        squeak_runs = [(s0, e0) for s0, e0, on in runs(verdict.squeak) if on]
        for i, (s0, e0) in enumerate(squeak_runs):
            ax.axvspan(track.time_s[s0], track.time_s[e0 - 1], ymin=0.95, ymax=0.975, color="#c8553d",
                       label="self-excited (a squeak)" if i == 0 else None)
    _edge_strip(ax, edge_intervals_s, bottom=0.915)      # beneath the two bands above 3.6 f0
    top = spec.frequency_Hz[-1] / 1e3
    if voiced.size:
        top = min(top, max(5.0, np.ceil(1.2 * 3 * np.percentile(track.f0_Hz[voiced], 95) / 1e3)))
    ax.set_ylim(0, top)
    ax.set_xlim(spec.time_s[0], spec.time_s[-1])
    ax.set_xlabel("time (s)")
    ax.set_ylabel("frequency (kHz)")
    ax.grid(False)
    ax.legend(handles=handles + ax.get_legend_handles_labels()[0], loc="lower left", bbox_to_anchor=(0.0, 1.01),
              ncol=6, frameon=False, borderaxespad=0.0)
    ax.set_title(f"{title} — Hann {1e3 * spec.window_s:.0f} ms, Δf = {spec.resolution_Hz:.0f} Hz, "
                 f"{100 * spec.overlap:.0f} % overlap, {spec.dynamic_range_dB:.0f} dB range", pad=22)
    fig.subplots_adjust(left=0.06, right=0.89, bottom=0.1, top=0.86)
    _colorbar(fig, mesh, ax, f"PSD (dB re 1 ({unit})²/Hz)")
    return fig


def spectrogram_axes(a):
    fig, ax = subplots(3, 1, figsize=(10, 8), sharex=True)
    low = min(float(s.power_dB.min()) for s in a.axis_spectrograms)
    high = max(float(s.power_dB.max()) for s in a.axis_spectrograms)
    for i, (x, s) in enumerate(zip(ax, a.axis_spectrograms)):
        mesh = x.pcolormesh(s.time_s, s.frequency_Hz / 1e3, s.power_dB, shading="auto", cmap="magma",
                            rasterized=True, vmin=low, vmax=high)
        x.set_ylabel(f"{'xyz'[i]}: frequency (kHz)")
        x.grid(False)
    ax[-1].set_xlabel("time (s)")
    s = a.axis_spectrograms[0]
    ax[0].set_title(f"{a.vibration.body.capitalize()} acceleration per axis over the settled contact "
                    "(high-passed at 150 Hz) — Hann "
                    f"{1e3 * s.window_s:.0f} ms, Δf = {s.resolution_Hz:.0f} Hz, {100 * s.overlap:.0f} % overlap")
    fig.subplots_adjust(left=0.07, right=0.89, bottom=0.07, top=0.95, hspace=0.12)
    _colorbar(fig, mesh, ax, "PSD (dB re 1 (m/s²)²/Hz), one scale for all three")
    return fig


# --- gait, paths, trajectory -------------------------------------------------------------------

def gait_inputs(a):
    r = a.run
    t = _strided(r.time_s, 3000)
    fig, ax = subplots(3, 1, figsize=(9, 7.5), sharex=True)
    load = _strided(r.load_N, 3000)
    for i, name in enumerate("xyz"):
        ax[0].plot(t, load[:, i], label=f"load {name}")
    ax[0].plot(t, np.linalg.norm(load, axis=1), "k", lw=1, label="|load|")
    carrier = "the head" if "stem_position_m" not in r.arrays else "the stem"
    ax[0].set_ylabel(f"gait load on {carrier},\ncup frame (N)")
    angles = _strided(r.gait_angles_deg, 3000)
    for i, name in enumerate(("flexion", "abduction", "internal rotation")):
        ax[1].plot(t, angles[:, i], label=name)
    ax[1].set_ylabel("angle (deg)")
    omega = _strided(r.angular_velocity_rad_s, 3000)
    for i, name in enumerate("xyz"):
        ax[2].plot(t, omega[:, i], label=f"Ω {name}")
    ax[2].set_ylabel("head angular velocity (rad/s)")
    for x in ax:
        _outside_legend(x)
    _time_axis(ax[2], a)
    gait = r.metadata.get("gait", {})
    fig.suptitle(f"Gait inputs ({gait.get('name', '?')}; load given in the {gait.get('load_frame', '?')} frame)")
    fig.subplots_adjust(left=0.09, right=0.8, bottom=0.07, top=0.94, hspace=0.12)
    return fig


def sliding_track(a):
    s = a.path_series
    # the map's panel as wide as its data are at equal scales (the box shrinks to them)
    drawn = np.vstack([s.contact[:, :2], s.track[:, :2]])
    shape = np.ptp(drawn[:, 0]) / max(np.ptp(drawn[:, 1]), 1e-12)
    fig, ax = subplots(1, 2, figsize=(12, 5), gridspec_kw={"width_ratios": [float(np.clip(shape, 0.4, 1.6)), 1.2]})
    density = _path_density(ax[0], s.contact[:, :2] * MM, "Reds",
                            "contact point on the cup, with the vibration (time spent)")
    ax[0].plot(s.gait_scale[:, 0] * MM, s.gait_scale[:, 1] * MM, lw=1.5, color="darkred",
               label="contact point, gait scale (< 50 Hz)")
    ax[0].plot(s.track[:, 0] * MM, s.track[:, 1] * MM, lw=1.5, color="tab:blue",
               label="sliding track of the head point under the settled contact")
    ax[0].plot(*(s.track[0, :2] * MM), "ks", ms=7,
               label=f"start of the settled contact, t = {si(a.vibration.start_s, 's')}")
    _cup_plane(ax[0])
    handles, _ = ax[0].get_legend_handles_labels()
    ax[0].legend(handles=[density] + handles, loc="upper left", bbox_to_anchor=(0.0, -0.12), frameon=False)
    ax[0].set_title("Sliding track vs contact point path, x–y projection")
    t = a.run.time_s[a.settled:]
    lengths = s.lengths
    ax[1].plot(t, lengths["sliding_track_m"] * MM, color="tab:blue", label="sliding track of the head point")
    ax[1].plot(t, lengths["contact_path_gait_scale_m"] * MM, color="darkred", label="contact path, gait scale")
    ax[1].plot(t, lengths["sliding_distance_m"] * MM, color="tab:green", label="relative sliding ∫|v_t| dt")
    ax[1].set_xlabel("time (s)")
    ax[1].set_ylabel("distance (mm)")
    ax[1].legend(loc="upper left")
    ax[1].set_title(f"Sliding distances (the contact path with the vibration,\nnot drawn, is "
                    f"{lengths['contact_path_m'][-1] * MM:,.0f} mm long)")
    fig.subplots_adjust(left=0.07, right=0.98, bottom=0.24, top=0.93, wspace=0.25)
    return fig


def _cap_edge(axes, s, margin_deg: float):
    """Draw where the bearing cap ends (the rim's edge) on the x-y panels: its half on the
    contact's side of the cup, without widening the panels; when it lies outside them, the legend
    says how far (the seat patch's smallest margin to it)."""
    points = [s.gait_scale[:, :2], s.contact[:, :2], s.ideal[:, :2]]
    low = np.min([p.min(axis=0) for p in points], axis=0) * MM
    high = np.max([p.max(axis=0) for p in points], axis=0) * MM
    side = np.sign(np.mean(s.contact[:, 2])) or 1.0
    ring = np.where((np.sign(s.cap_edge[:, 2]) == side)[:, None], s.cap_edge[:, :2] * MM, np.nan)
    inside = np.all((ring >= low) & (ring <= high), axis=1).any()
    label = ("cap's edge (rim begins)" if inside
             else f"cap's edge: off the panels,\n{si(margin_deg, '°')} beyond the seat's patch")
    for i, x in enumerate(axes):
        x.autoscale_view()
        x.set_autoscale_on(False)
        x.plot(ring[:, 0], ring[:, 1], color="k", lw=2.2, ls=(0, (6, 2)), label=label if i == 0 else None)


def contact_paths(a):
    """Three equal-scale panels (two on the cup, one on the head) on a 2 x 2 grid, so that none is
    squeezed by another's aspect; the legends share the fourth cell, off the data."""
    s = a.path_series
    fig, grid = subplots(2, 2, figsize=(11, 9.6))
    ax = [grid[0, 0], grid[0, 1], grid[1, 0]]
    legend_cell = grid[1, 1]
    legend_cell.axis("off")
    # A load fixed in the cup frame (a hip simulator) puts the ideal joint's contact on one point.
    moves = np.ptp(s.ideal[:, :2], axis=0).max() * MM > 0.01
    ax[0].plot(s.gait_scale[:, 0] * MM, s.gait_scale[:, 1] * MM, lw=1.5, color="tab:blue",
               label="(a) dynamic model, gait scale (< 50 Hz)")
    density = _path_density(ax[1], s.contact[:, :2] * MM, "Blues",
                            "(b) dynamic model, with the vibration (time spent, log scale)")
    ax[1].plot(s.gait_scale[:, 0] * MM, s.gait_scale[:, 1] * MM, lw=0.8, color="k",
               label="(b) its gait-scale path")
    for x in ax[:2]:
        if moves:
            x.plot(s.ideal[:, 0] * MM, s.ideal[:, 1] * MM, "--", color="tab:red", lw=2,
                   label="(a, b) ideal joint (along the load)")
            x.plot(*(s.ideal[0, :2] * MM), "r^", ms=8, label="(a, b) ideal joint at the start")
        else:   # a load fixed in the cup frame (a hip simulator): the ideal contact is one point
            x.plot(*(s.ideal[0, :2] * MM), "r^", ms=8,
                   label="(a, b) ideal joint: one point (the load is fixed in the cup frame)")
        _cup_plane(x)
    _cap_edge(ax[:2], s, a.edge_loading.min_margin_deg)
    extra = []
    if s.on_edge.any():
        from matplotlib.lines import Line2D

        edge_points = _strided(s.contact[s.on_edge, :2] * MM, 3000)
        ax[1].plot(edge_points[:, 0], edge_points[:, 1], ".", ms=2, color=EDGE["color"])
        extra.append(Line2D([], [], marker="o", ls="none", ms=5, color=EDGE["color"],
                            label="(b) on the liner's edge (the edge carries part of the contact)"))
    # one scale for (a) and (b), so that the gait-scale path and the vibration compare by eye
    ax[0].set_xlim(ax[1].get_xlim())
    ax[0].set_ylim(ax[1].get_ylim())
    ax[0].set_title("(a) On the cup, gait scale")
    ax[1].set_title("(b) On the cup, with the vibration")
    head = s.on_head[:, :2] * MM
    on_head = _path_density(ax[2], head, "Greens", "(c) contact point on the head (time spent)")
    ax[2].plot(head[0, 0], head[0, 1], "ks", ms=7, label="(c) start of the settled contact")
    ax[2].set_xlabel("x, femur frame (mm)")
    ax[2].set_ylabel("y, femur frame (mm)")
    ax[2].set_aspect("equal", adjustable="box")
    ax[2].set_title("(c) On the head (turns with the femur)")
    entries = {}
    for handle in [density, on_head, *(h for x in ax for h in x.get_legend_handles_labels()[0]), *extra]:
        entries.setdefault(handle.get_label(), handle)        # the ideal joint once for (a) and (b)
    legend_cell.legend(handles=list(entries.values()), loc="center left", frameon=False, fontsize=9)
    angle = a.paths.angle_from_ideal_deg
    fig.suptitle(f"Contact point: ideal joint vs dynamic model (normal {si(angle['mean'], '°')} "
                 f"from the load on average, {si(angle['max'], '°')} at most)")
    fig.subplots_adjust(left=0.08, right=0.98, bottom=0.06, top=0.92, wspace=0.25, hspace=0.25)
    return fig


def trajectory(a):
    from matplotlib.collections import LineCollection

    r = a.run
    settled = r.position_m[a.settled:] * UM
    p = _strided(settled)
    t = _strided(r.time_s[a.settled:])
    planes = ((0, 1, "x", "y"), (0, 2, "x", "z"), (1, 2, "y", "z"))
    n_rows = 1 + len(a.at_s)
    fig, ax = subplots(n_rows, 3, figsize=(12.6, 3.6 * n_rows), squeeze=False)
    lines = None
    # colored by the time in the gait, so the paths of stance and of swing tell apart: in
    # PATH_COLOR_STEPS polylines of one color each (a segment per point costs a path object
    # each and looks no different at 1/300 of the gait per color)
    chunk = max(1, -(-(len(p) - 1) // PATH_COLOR_STEPS))
    starts = np.arange(0, len(p) - 1, chunk)
    for col, (i, j, ni, nj) in enumerate(planes):
        polylines = [p[k:k + chunk + 1][:, [i, j]] for k in starts]
        lines = LineCollection(polylines, cmap="viridis", linewidths=0.4)
        lines.set_array(np.array([t[min(k + chunk // 2, len(t) - 1)] for k in starts]))
        ax[0, col].add_collection(lines)
        ax[0, col].autoscale_view()
        ax[0, col].set_title(f"head center, {ni}–{nj} plane, settled contact")
        for row, at in enumerate(a.at_s, start=1):
            m = np.abs(r.time_s - at) <= 0.001
            ax[row, col].plot(r.position_m[m, i] * UM, r.position_m[m, j] * UM, lw=0.8, color="tab:purple")
            ax[row, col].set_title(f"zoom: {si(at, 's')} ± 1 ms")
        for row in range(n_rows):
            ax[row, col].set_xlabel(f"{ni} (µm)")
            ax[row, col].set_ylabel(f"{nj} (µm)")
            # a path's shape is only true at equal scales; plain tick values (an offset such as
            # +5.286e1 would sit on the title)
            ax[row, col].set_aspect("equal", adjustable="datalim")
            ax[row, col].ticklabel_format(useOffset=False)
    fig.subplots_adjust(left=0.07, right=0.92, bottom=0.07, top=0.95, hspace=0.42, wspace=0.33)
    _colorbar(fig, lines, ax[0], "time in the gait (s)")
    return fig


# --- stick and slip ----------------------------------------------------------------------------

def stick_slip(a):
    w = a.stick_slip
    r = a.run
    s = a.settled
    fig, ax = subplots(3, 1, figsize=(11.5, 8.2), sharex=True,
                       gridspec_kw={"height_ratios": [1.6, 1, 1]})
    edges_t, edges_v, share = speed_distribution(r.time_s[s:], r.sliding_velocity_m_s[s:], w,
                                                 a.vibration.sample_rate_Hz)
    low_v = edges_v[0]
    mesh = ax[0].pcolormesh(edges_t, edges_v, 100 * share.T, cmap="Greys", rasterized=True, vmin=0)
    log_axis(ax[0])
    ax[0].axhline(w.v0_m_s, color="tab:red", ls="--", lw=1, label=f"v0 = {si(w.v0_m_s, 'm/s')}: stick below")
    ax[0].plot(w.center_s, np.maximum(w.mean_speed_m_s, low_v), color="tab:blue", lw=1,
               label="|mean v_t| per window (gross sliding)")
    ax[0].set_ylabel("sliding speed |v_t| (m/s)")
    ax[0].set_title(f"Stick and slip per {si(w.window_s, 's')} window over the settled contact")
    ax[0].legend(loc="lower right")
    edges = np.r_[w.start_s, w.start_s[-1] + w.window_s]
    ax[1].stairs(100 * w.duty, edges, color="k", lw=1, baseline=None, label="duty cycle")
    for label, color in STICK_COLORS.items():      # the class of each window, as a band
        if np.any(w.label == label):                 # only the classes that occur
            ax[1].fill_between(edges[:-1], 0, 100, where=w.label == label, step="post", color=color,
                               alpha=0.25, lw=0, label=label)
    ax[1].set_ylim(0, 100)
    ax[1].set_ylabel("stick duty cycle (%)")
    ax[2].plot(w.center_s, w.alternation_Hz / 1e3, ".", ms=3, color="k",
               label=f"stick episodes per second\n(counted per {si(w.window_s, 's')} window:\n"
                     f"steps of {si(1 / w.window_s, 'Hz')})")
    tr, v = a.squeak.track, a.squeak.verdict
    f0_kHz = np.where(v.sounding, tr.f0_Hz, np.nan) / 1e3     # broken where silent, not drawn across
    ax[2].plot(tr.time_s, f0_kHz, color="tab:orange", lw=1.2, label="squeak f0")
    ax[2].plot(tr.time_s, 2 * f0_kHz, color="tab:orange", lw=0.8, ls="--", label="2 × f0")
    ax[2].set_ylabel("alternation rate (kHz)")
    ax[2].set_ylim(bottom=0)
    for x in ax:
        _settling(x, a, label=x is ax[1])
    _outside_legend(ax[1])
    _outside_legend(ax[2])
    _time_axis(ax[2], a)
    fig.subplots_adjust(left=0.07, right=0.7, bottom=0.07, top=0.95, hspace=0.14)
    _colorbar(fig, mesh, ax[0], "time in each speed bin\n(% of the window)")
    return fig


# --- penetration, loads ----------------------------------------------------------------------

def penetration(a):
    r = a.run
    s = a.settled
    n = len(a.penetration_harmonics)
    fig, ax = subplots(1 + n, 2, figsize=(12, 3.4 * (1 + n)), squeeze=False)
    _band(ax[0, 0], r.time_s, r.penetration_m * UM, "tab:blue")
    settles = _settling(ax[0, 0], a)
    _limits(ax[0, 0], r.penetration_m[s:] * UM)
    ax[0, 0].set_ylabel("penetration δ (µm)")
    pen = a.penetration
    deeper = pen.max_during_settling_m > pen.max_m
    ax[0, 0].set_title("Penetration depth" + (
        f"; while settling δ reached {si(pen.max_during_settling_m, 'm')}" + (" (off scale)" if deeper else "")
        if settles else " (the run starts in settled contact)"))
    if settles:
        ax[0, 0].legend(loc="center right")
    _time_axis(ax[0, 0], a)
    _band(ax[0, 1], r.time_s, r.normal_force_N, "tab:brown")
    _settling(ax[0, 1], a, label=False)
    _limits(ax[0, 1], r.normal_force_N[s:], floor=0.0)
    ax[0, 1].set_ylabel("normal force (N)")
    harder = pen.max_force_during_settling_N > float(r.normal_force_N[s:].max())
    ax[0, 1].set_title("Normal contact force" + (
        f"; while settling it peaked at {si(pen.max_force_during_settling_N, 'N')}" + (" (off scale)" if harder else "")
        if settles else ""))
    _time_axis(ax[0, 1], a)
    for x in ax[0]:
        _edge_shade(x, a.edge_loading.edge_intervals_s, label=x is ax[0, 1])
    if a.edge_loading.edge_intervals_s:
        ax[0, 1].legend(loc="center right")
    for row, h in enumerate(a.penetration_harmonics, start=1):
        ax[row, 0].plot(h.time_s * 1e3, h.detrended * 1e9, lw=0.8)
        ax[row, 0].set_xlabel("time (ms)")
        ax[row, 0].set_ylabel("δ − trend (nm)")
        ax[row, 0].set_title(f"zoom at {si(h.at_s, 's')} (mean δ {si(h.mean, 'm')})")
        keep = h.spectrum_Hz <= 20000
        ax[row, 1].plot(h.spectrum_Hz[keep] / 1e3, np.maximum(h.spectrum_dB[keep], -120.0), lw=0.8)
        ax[row, 1].set_ylim(-120, 5)
        # a fundamental and a THD only where the vibration sounds: elsewhere the largest peak of
        # the spectrum is not a tone's
        tone = _sounding_at(a, h.at_s) and np.isfinite(h.fundamental_Hz)
        if tone:
            for k in range(1, len(h.amplitudes) + 1):
                if k * h.fundamental_Hz <= 20000:
                    ax[row, 1].axvline(k * h.fundamental_Hz / 1e3, color="tab:red", ls=":", lw=0.8)
        ax[row, 1].set_xlabel("frequency (kHz)")
        ax[row, 1].set_ylabel("spectrum (dB re its peak)")
        ax[row, 1].set_title(f"f0 = {si(h.fundamental_Hz, 'Hz')}, THD {si(100 * h.thd, '%')} (dotted: harmonics)"
                             if tone else f"no tone here: the {a.vibration.body} does not sound at {si(h.at_s, 's')}")
    fig.subplots_adjust(left=0.07, right=0.98, bottom=0.08, top=0.94, hspace=0.42, wspace=0.22)
    return fig


def _sounding_at(a, at_s: float) -> bool:
    """Whether the f0 track's frame nearest ``at_s`` sounds."""
    times = a.squeak.track.time_s
    if times.size == 0:
        return False
    return bool(a.squeak.verdict.sounding[int(np.argmin(np.abs(times - at_s)))])


def moments_stress(a):
    r = a.run
    s = a.settled
    from ..analysis.run_analysis import ENVELOPE_WINDOW_S

    # half a window at each end is the running range's own edge (left out of the numbers too)
    k = max(1, min(int(ENVELOPE_WINDOW_S * a.vibration.sample_rate_Hz), (r.time_s.size - s) // 4))
    inner = slice(k, -k)
    t = r.time_s[s:][inner]
    lo, hi = (e[inner] for e in a.load_series.moment_envelope)
    plo, phi = (e[inner] for e in a.load_series.pressure_envelope)
    fig, ax = subplots(3, 1, figsize=(11, 8.4), sharex=True)
    for i, (name, color) in enumerate(zip("xyz", ("tab:blue", "tab:orange", "tab:green"))):
        tc, low, _ = _envelope(t, lo[:, i])
        _, _, high = _envelope(t, hi[:, i])
        ax[0].fill_between(tc, low, high, color=color, alpha=0.35, lw=0, label=f"M{name}, 5 ms range")
        ax[0].plot(tc, 0.5 * (low + high), color=color, lw=0.8)
    ax[0].plot([], [], color="0.3", lw=0.8, label="line: center of\neach range")
    ax[0].set_ylabel("moment from the femur (N m)")
    tc, low, _ = _envelope(t, plo)
    _, _, high = _envelope(t, phi)
    ax[1].fill_between(tc, low / 1e6, high / 1e6, color="tab:purple", alpha=0.35, lw=0,
                       label="peak Hertz p₀,\n5 ms range")
    ax[1].plot(tc, 0.5 * (low + high) / 1e6, color="tab:purple", lw=0.8, label="center of the range")
    ax[1].set_ylabel("contact pressure p₀ (MPa)")
    _band(ax[2], t, a.load_series.margin, "tab:gray", label="patch edge\nto the liner rim")
    ax[2].axhline(0, color="tab:red", ls="--", label="edge loading\nbelow 0")
    ax[2].set_ylabel("margin to the rim (deg)")
    edge = a.edge_loading.edge_intervals_s
    for x in ax[:2]:
        _edge_shade(x, edge, label=False)
    _edge_strip(ax[2], edge, bottom=0.965)      # on the edge the margin is <= 0: the top is free
    for x in ax:
        _settling(x, a, label=x is ax[0])
        _outside_legend(x)
    _limits(ax[2], a.load_series.margin, np.zeros(1))
    _time_axis(ax[2], a)
    fig.suptitle("Moments, contact stress and edge loading over the settled contact")
    fig.subplots_adjust(left=0.08, right=0.72, bottom=0.07, top=0.93, hspace=0.12)
    return fig


# --- stability ---------------------------------------------------------------------------------



def spans(t, mask):
    step = t[1] - t[0] if t.size > 1 else 0.0
    return [(t[s], t[e - 1] + step) for s, e, on in runs(mask) if on]


# --- the stem ----------------------------------------------------------------------------------

def stem_motion(a):
    """The stem against the head (above 150 Hz), the force it passes to the head, and that
    force's spectrum with the squeak's dominant f0 (a run whose stem moves)."""
    series, motion = a.stem_series, a.stem
    fig, ax = subplots(3, 1, figsize=(9, 8.4))
    for i, name in enumerate("xyz"):
        _band(ax[0], series.time_s, series.relative_displacement_m[:, i] * UM, f"C{i}", label=name)
    ax[0].set_ylabel("stem − head above\n150 Hz (µm)")
    # the model's label is long (a beam's drawing): wrapped to the axes' width, not the figure's edges
    fig.suptitle(textwrap.fill(f"The stem, {motion.model}: its motion against the head, the force it passes to the "
                               "head and that force's spectrum, over the settled contact", 95), fontsize=10)
    for i, name in enumerate("xyz"):
        _band(ax[1], series.time_s, series.force_N[:, i], f"C{i}", label=f"S {name}")
    tc, lo, hi = _envelope(series.time_s, a.run.load_N[a.settled:])
    ax[1].plot(tc, np.linalg.norm(0.5 * (lo + hi), axis=1), "k", lw=0.8, label="|gait load|")
    ax[1].set_ylabel("force of the stem\non the head (N)")
    for x in ax[:2]:
        x.set_xlabel("time (s)")
        x.set_xlim(series.time_s[0], series.time_s[-1])
        _outside_legend(x)
    kHz = series.spectrum_Hz / 1e3
    shown = series.spectrum_Hz <= 20e3
    level = 10 * np.log10(np.maximum(series.force_psd_N2_Hz[shown], 1e-30))
    ax[2].plot(kHz[shown], level, color="k", lw=0.8, label="force through the stem")
    ax[2].set_ylim(np.max(level) - 80, np.max(level) + 5)
    if np.isfinite(motion.force_dominant_Hz):
        ax[2].axvline(motion.force_dominant_Hz / 1e3, color="tab:red", ls="--", lw=0.9,
                      label=f"its peak, {si(motion.force_dominant_Hz, 'Hz')}")
    f0 = a.squeak.summary.whole.f0_dominant_Hz
    if np.isfinite(f0):
        ax[2].axvline(f0 / 1e3, color="tab:blue", ls=":", lw=1.2,
                      label=f"dominant f0 of the {a.vibration.body}, {si(f0, 'Hz')}")
    ax[2].set_xlabel("frequency (kHz)")
    ax[2].set_ylabel("PSD above 150 Hz,\nx + y + z (dB re 1 N²/Hz)")
    ax[2].set_xlim(0, kHz[shown][-1])
    _outside_legend(ax[2])
    fig.subplots_adjust(left=0.11, right=0.74, bottom=0.07, top=0.90, hspace=0.45)
    return fig


# --- the film ------------------------------------------------------------------------------------

REGIME_BANDS = (("boundary", 0.0, 1.0, "#f4cccc"), ("mixed", 1.0, 3.0, "#fff2cc"),
                ("full film", 3.0, np.inf, "#d9ead3"))


def lubrication(a):
    """The lubricated law over the gait: the film ratio with the regime bands, the film's friction
    level against the structure's onset (with the contact's own friction ratio and the sounding
    intervals), and the friction moment beside the moments measured on simulators."""
    from ..analysis.literature import MEASURED_FRICTION_MOMENTS

    r, film, s = a.run, a.lubrication, a.settled
    t = _strided(r.time_s, 4000)
    ratio = _strided(r.film_ratio, 4000)
    fig, ax = subplots(3, 1, figsize=(9, 8.4), sharex=True)
    has_film = bool(np.any(ratio > 0))
    top = max(10.0, 1.5 * float(np.nanmax(ratio)))
    bottom = min(0.1, max(1e-3, 0.5 * float(np.nanmin(ratio[ratio > 0])))) if has_film else 1e-3
    for label, lo, hi, color in REGIME_BANDS:
        ax[0].axhspan(max(lo, bottom), min(hi, top), color=color, lw=0, zorder=0,
                      label=f"{label} (λ {'< 1' if hi == 1 else '> 3' if lo == 3 else '1–3'})")
    if has_film:
        ax[0].plot(t, np.maximum(ratio, bottom), color="k", lw=1.1, label="film ratio λ = h_min / σ")
        what = (f"{film.lubricant}, η {si(film.viscosity_Pa_s, 'Pa s')}, σ {si(film.composite_roughness_m, 'm')}: "
                f"h_min {si(film.film_thickness_min_m, 'm')} to {si(float(r.film_thickness_m.max()), 'm')}")
    else:
        ax[0].text(0.5, 0.5, "no film: λ = 0 throughout, μ = μ_b", transform=ax[0].transAxes, ha="center",
                   va="center", fontsize=11)
        what = f"{film.lubricant}: no film"
    log_axis(ax[0], "y")
    ax[0].set_ylim(bottom, top)
    ax[0].set_ylabel("film ratio λ")
    ax[0].set_title(what, fontsize=10)
    _band(ax[1], r.time_s[s:], np.linalg.norm(r.friction_force_N[s:], axis=1) / np.maximum(r.normal_force_N[s:], 1e-9),
          "tab:orange", label="contact's |F_f| / F_n", lw=0.5)
    ax[1].plot(t, _strided(r.friction_coefficient, 4000), color="k", lw=1.3, label="film's level μ(λ)")
    for value, name in ((film.boundary, "μ_b"), (film.full_film, "μ_f")):
        ax[1].axhline(value, color="0.5", ls=":", lw=0.9)
        ax[1].annotate(f"{name} {value:g}", (0.0, value), xycoords=("axes fraction", "data"), xytext=(4, 2),
                       textcoords="offset points", va="bottom", fontsize=8, color="0.35")
    if film.structure_onset is not None:
        ax[1].axhline(film.structure_onset, color="tab:red", ls="--", lw=1.1,
                      label=f"structure's onset {film.structure_onset:.3g}\n(linear map, level held)")
    sounding = a.squeak.summary.intervals_s
    if sounding:
        ax[1].broken_barh([(t0, t1 - t0) for t0, t1 in sounding], (0.94, 0.06), transform=ax[1].get_xaxis_transform(),
                          color="tab:green", lw=0, label="sounding")
    ax[1].set_ylim(0.0, 1.15 * max(film.boundary, film.structure_onset or 0.0, film.level_max))
    ax[1].set_ylabel("friction coefficient")
    moment = r.config.implant.head_radius_m * np.linalg.norm(np.cross(r.contact_normal[s:], r.friction_force_N[s:]),
                                                              axis=1)
    _band(ax[2], r.time_s[s:], moment, "tab:purple", label="friction moment |R_b n × F_f|")
    for m, style in zip(MEASURED_FRICTION_MOMENTS, ("-.", "--")):
        ax[2].axhline(m.low_Nm, color="0.3", ls=style, lw=0.9, label=textwrap.fill(m.text(), 34))
    ax[2].set_ylim(0.0, 1.15 * max(float(moment.max()), max(m.low_Nm for m in MEASURED_FRICTION_MOMENTS)))
    ax[2].set_ylabel("friction moment (N m)")
    for x in ax:
        _settling(x, a, label=x is ax[0])
        _outside_legend(x, fontsize=8)
    _time_axis(ax[2], a)
    fig.subplots_adjust(left=0.09, right=0.7, bottom=0.07, top=0.95, hspace=0.14)
    return fig


# --- the registry: every figure of a run's report ---------------------------------------------

@dataclass(frozen=True)
class RunFigure:
    """One figure of a run's report: its file name (``key``.png), how it is drawn from the
    ``RunAnalysis``, its caption, what it cost to draw for the default cycle (s; the report draws
    the costliest first so that two workers finish together) and whether a run has it."""
    key: str
    draw: Callable
    caption: str
    cost_s: float
    applies: Callable = lambda a: True


def _body(a) -> str:
    return a.vibration.body.capitalize()


# drawing times: benchmarks/bench_analyze.py on the default cycle, 2026-12-17
RUN_FIGURES: tuple[RunFigure, ...] = (
    RunFigure("squeak", lambda a: squeak_figure(a.squeak, f"{_body(a)} vibration", a.run,
                                                a.edge_loading.edge_intervals_s),
              "The squeak per gait phase: f0 of the sounding frames (stance red, swing blue) with each phase's "
              "energy-weighted dominant f0 (dashed), its distribution, and the frame level against the voicing "
              "threshold with the load that decides the phases; a teal strip at the top where the liner's edge "
              "carries part of the contact.", 0.41),
    RunFigure("spectrogram", lambda a: spectrogram_f0(a.spectrogram, a.squeak.track, a.squeak.verdict,
                                                      f"{_body(a)} vibration over the settled contact, all axes",
                                                      "m/s²", a.edge_loading.edge_intervals_s),
              "Total spectrogram of the acceleration (of the head, or of the stem body with --body stem; the "
              "three axes' PSDs summed) over the settled contact, with the f0 track, 2 × f0 and 3 × f0, and the "
              "sounding and self-excited intervals (green and red, top) and edge contact (teal, beneath them).", 0.20),
    RunFigure("spectrogram_axes", spectrogram_axes,
              "Spectrograms of the same acceleration along x, y and z, on one color scale.", 0.45),
    RunFigure("gait_inputs", gait_inputs,
              "Gait inputs: load on the head in the cup frame, flexion/abduction/rotation angles and the head's "
              "angular velocity (compare Askari et al. 2014, Fig. 4).", 0.22),
    RunFigure("sliding_track", sliding_track,
              "Sliding track of the head point under the settled contact against the contact point path, and "
              "the sliding distances (compare Askari et al. 2014, Fig. 5).", 0.57),
    RunFigure("contact_paths", contact_paths,
              "Contact point on the cup, ideal joint against the dynamic model, at gait scale and with the "
              "vibration (teal: on the liner's edge), with the cap's edge where the rim begins, and on the head "
              "(compare Askari et al. 2014, Fig. 6).", 0.58),
    RunFigure("trajectory", trajectory,
              "Head center trajectory in three planes over the settled contact, with 2 ms zooms (compare Askari "
              "et al. 2014, Fig. 8).", 0.59),
    RunFigure("stick_slip", stick_slip,
              "Sliding speed distribution per 5 ms window, the stick duty cycle (colored by class) and the "
              "stick↔slip alternation rate against the squeak f0 (compare Askari et al. 2014, Fig. 9).", 0.55),
    RunFigure("penetration", penetration,
              "Penetration depth and normal force (the settling before the dashed line, left out and off scale), a "
              "zoom of δ and its spectrum "
              "with the harmonics of its fundamental (compare Askari et al. 2014, Fig. 10); pale teal: edge "
              "contact.", 0.35),
    RunFigure("moments_stress", moments_stress,
              "Moments, peak Hertz pressure and margin to the liner rim, each as its range over 5 ms (compare "
              "Askari et al. 2014, Fig. 11); teal (a pale band, a strip on the margin): the liner's edge "
              "carries part of the contact.", 0.30),
    RunFigure("lubrication", lubrication,
              "The lubricated law over the gait: the film ratio λ with the regime bands, the film's friction level "
              "μ(λ) with the contact's own friction ratio, the structure's onset (dashed red: friction feeds a "
              "mode above it) and the sounding intervals, and the friction moment beside the moments measured "
              "on simulators (Bishop et al. 2013, Schroeder et al. 2024).", 0.35,
              applies=lambda a: a.lubrication is not None),
    RunFigure("stem_motion", stem_motion,
              "The stem against the head above 150 Hz, the force it passes to the head with the gait load, and "
              "that force's spectrum with the squeak's dominant f0.", 0.35,
              applies=lambda a: a.stem is not None),
)
FIGURES_BY_KEY = {figure_.key: figure_ for figure_ in RUN_FIGURES}
