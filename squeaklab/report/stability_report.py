"""``squeaklab stability``: the stability map's folder (stability.csv, stability.json,
stability.png) and its figure."""
from __future__ import annotations

import textwrap

from pathlib import Path

import numpy as np

from ..base import files
from ..inputs.parameters import friction_label
from ..linear.stability import (SELF_EXCITED_GROWTH_1_S, CriticalFriction, DampingCalibration,
                                StabilityMap)
from ..linear.modes import NAN_COMPLEX, ModeTable, RootLocus
from .document import si
from .run_figures import spans
from .style import subplots, write_png


def critical_text(critical: CriticalFriction) -> str:
    """'critical friction.static 0.31 (c_d = 0.667 c_f, negative slope)' or why none was found."""
    what = ("critical friction level (held over the gait)" if critical.key == "friction.boundary"
            else f"critical {critical.key}")
    if critical.value is None:
        return f"{what}: {critical.status}"
    ratio = f"c_d = {critical.dynamic_ratio:.3g} c_f, " if critical.dynamic_ratio is not None else ""
    return f"{what} {critical.value:.3g} ({ratio}{critical.mechanism})"


def film_onset_lines(film) -> list[str]:
    """What loss of film reaches a lubricated design's onset (``FilmOnset``), in words."""
    def where(onset: dict) -> str:
        return (f"first at t = {onset['at_time_s']:.3f} s with λ {onset['film_ratio']:.3g} and a friction level "
                f"{onset['friction_level']:.3g} ({onset['frequency_Hz']:.0f} Hz, {onset['mechanism']})")

    lines = [f"the film reaches the critical level where λ falls below {film.film_ratio:.3g}"
             if film.film_ratio is not None else "no film ratio gives the critical level (it is not between "
             "friction.full_film and friction.boundary)"]
    lines.append(f"stripe wear: squeaks from head Rq {film.head_roughness_m * 1e9:.3g} nm and liner Rq "
                 f"{film.liner_roughness_m * 1e9:.3g} nm ({film.roughness_scale:.3g} × the config's), "
                 + where(film.roughness_onset) if film.roughness_scale is not None
                 else f"stripe wear: {film.roughness_status}")
    lines.append(f"drying: squeaks below a viscosity of {film.viscosity_Pa_s * 1e3:.3g} mPa s, "
                 + where(film.viscosity_onset) if film.viscosity_Pa_s is not None
                 else f"drying: {film.viscosity_status}")
    return lines


REGIMES = (("self-excited, negative slope", "tab:red"), ("self-excited, mode coupling", "tab:blue"),
           ("unstable, slower than self-excited", "0.6"), ("non-oscillatory divergence", "tab:purple"))


def _regime_strip(ax, m) -> list:
    """The regime of each instant as a colored strip along the top of ``ax`` (not a wash over
    the data); returns legend handles for the regimes that occur."""
    from matplotlib.patches import Patch

    t = m.time_s
    masks = (m.mechanism == "negative slope", m.mechanism == "mode coupling", m.unstable & ~m.self_excited,
             m.divergent)
    handles = []
    for (label, color), where in zip(REGIMES, masks):
        bars = [(a0, a1 - a0) for a0, a1 in spans(t, where)]
        if bars:
            ax.broken_barh(bars, (0.93, 0.07), transform=ax.get_xaxis_transform(), color=color, lw=0)
            handles.append(Patch(color=color, label=f"{label} ({100 * np.mean(where):.0f} % of the gait)"))
    return handles


def _drawn_label(values, label):
    """A legend names only what is drawn: a curve that is nowhere finite gets no entry."""
    return label if np.any(np.isfinite(values)) else None


def stability_figure(m, critical=None, run_track=None):
    """Growth rate and frequency of the modes over the gait, with the steady-sliding state
    that explains them; the regime of each instant in a strip along the top."""
    fig, ax = subplots(3, 1, figsize=(11, 8.8), sharex=True, gridspec_kw={"height_ratios": [1.2, 1.2, 1]})
    t = m.time_s
    onset = critical is not None and critical.value is not None and critical.at_time_s is not None
    regimes = _regime_strip(ax[0], m)
    _growth_panel(ax[0], m, critical)
    _frequency_panel(ax[1], m, critical if onset else None, run_track)
    if onset:                 # where the gait first self-excites at the onset friction
        for axis in ax:
            axis.axvline(critical.at_time_s, color="tab:red", ls=":", lw=1.2,
                         label=f"onset at {critical.key}\n= {critical.value:.3g}: t = {critical.at_time_s:.3f} s"
                         if axis is ax[0] else None)
    lines, _ = ax[0].get_legend_handles_labels()
    # legends beside the data, never on it
    ax[0].legend(handles=lines + regimes, loc="upper left", bbox_to_anchor=(1.01, 1.0),
                 borderaxespad=0.0, frameon=False, fontsize=8)
    ax[1].legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0, frameon=False, fontsize=8)
    _sliding_state_panel(ax[2], m)
    ax[0].set_xlim(t[0], t[-1] + (t[1] - t[0] if t.size > 1 else 0))
    fig.subplots_adjust(left=0.07, right=0.7, bottom=0.07, top=0.89, hspace=0.22)
    return fig


TITLE_WIDTH_CHARS = 110          # of a 9 pt title over the map's axes


def _growth_panel(ax, m, critical) -> None:
    """The largest growth rate of any mode and of the most unstable oscillatory one, titled with the
    friction, the stem and the share of the gait that self-excites."""
    t = m.time_s
    ax.plot(t, m.growth_rate_1_s, color="k", lw=1.3, label="largest growth, any mode")
    ax.plot(t, m.oscillatory_growth_rate_1_s, color="tab:gray", lw=1, ls=":",
            label=_drawn_label(m.oscillatory_growth_rate_1_s, "most unstable oscillatory mode"))
    ax.axhline(0.0, color="tab:red", lw=0.8, ls="--")
    ax.set_ylabel("growth rate (1/s)")
    drawn = np.r_[m.growth_rate_1_s, m.oscillatory_growth_rate_1_s]
    low, high = np.nanmin(drawn), np.nanmax(drawn)
    ax.set_ylim(min(low, 0.0) * 1.1, max(high, 0.0) * 1.18 + 1e-6)   # room for the strip
    s = m.settings
    friction = s["friction"]
    law = friction_label(friction)
    crit = f"; {critical_text(critical)}" if critical is not None else ""
    # each line wrapped to the axes' width: a long friction label or critical-friction text would
    # otherwise run off both edges of the figure
    damping = si(s["support_damping_N_s_m"], "N s/m").replace(" ", "\u00a0")       # one value, one line
    lines = [f"Linear stability of steady sliding — {law}, support damping {damping}",
             s.get("stem") or "rigid stem",
             f"self-excited (growth ≥ {SELF_EXCITED_GROWTH_1_S:g} 1/s, friction feeding it) over "
             f"{si(100 * np.mean(m.self_excited), '%')} of the gait{crit}"]
    ax.set_title("\n".join(textwrap.fill(line, TITLE_WIDTH_CHARS) for line in lines), fontsize=9)


def _frequency_panel(ax, m, onset, run_track) -> None:
    """The most unstable oscillatory mode's frequency beside the pendulum's, a run's squeak f0 and
    the onset mode (``onset``: the critical friction where it was found, else None)."""
    t = m.time_s
    frequency = np.where(m.motion == "tangential", m.frequency_Hz, np.nan)
    ax.plot(t, frequency / 1e3, color="k", lw=1.3, label=_drawn_label(frequency, "most unstable oscillatory mode"))
    ax.plot(t, m.pendulum_frequency_Hz / 1e3, color="tab:blue", lw=1, ls="--",
            label="pendulum √(F/(m(c+δ)))/2π,\nF the load")
    if run_track is not None:
        rt, rf = run_track
        ax.plot(rt, np.asarray(rf) / 1e3, ".", ms=3, color="tab:orange", label="run: squeak f0")
    if onset is not None and onset.frequency_Hz is not None:
        ax.plot(onset.at_time_s, onset.frequency_Hz / 1e3, "*", color="tab:red", ms=12,
                label=f"onset mode, {si(onset.frequency_Hz, 'Hz')}")
    ax.set_ylabel("frequency (kHz)")
    shown = np.r_[m.pendulum_frequency_Hz, frequency, [onset.frequency_Hz or 0.0] if onset is not None else [], 1.0]
    ax.set_ylim(0, 1.1 * np.nanmax(shown) / 1e3)
    in_contact = np.isfinite(m.growth_rate_1_s)
    tangential = float(np.mean(m.motion[in_contact] == "tangential")) if in_contact.any() else 1.0
    if tangential < 0.5:      # heavy support damping: the tangential modes do not oscillate
        ax.text(1.01, 0.0, f"The tangential modes are\nover-damped (real eigenvalues)\nat "
                f"{100 * (1 - tangential):.0f} % of the instants: no\noscillatory tangential mode\nto draw there.",
                transform=ax.transAxes, fontsize=8, color="0.3", va="bottom")


def _sliding_state_panel(ax, m) -> None:
    """The steady-sliding state behind the modes: normal force and sliding speed."""
    t = m.time_s
    ax.plot(t, m.normal_force_N / 1e3, color="tab:brown", lw=1.2)
    ax.set_ylabel("normal force (kN)", color="tab:brown")
    ax.set_ylim(bottom=0)
    speed = ax.twinx()
    speed.plot(t, m.sliding_speed_m_s * 1e3, color="tab:green", lw=1)
    speed.set_ylabel("sliding speed R_b|Ω×n| (mm/s)", color="tab:green")
    speed.set_ylim(bottom=0)
    speed.grid(False)
    ax.set_xlabel("time in the gait cycle (s)")
    ax.set_title("steady-sliding state")


CSV_COLUMNS = ("time_s", "growth_rate_1_s", "frequency_Hz", "damping_ratio", "divergent",
               "oscillatory_growth_rate_1_s", "motion", "pendulum_frequency_Hz", "normal_force_N",
               "sliding_speed_m_s", "friction_coefficient", "self_excited", "mechanism",
               "slope_free_growth_rate_1_s", "coupled_mode_low_Hz", "coupled_mode_high_Hz")


def _csv_text(columns, rows) -> str:
    """CSV of ``rows`` (NaN as an empty cell, booleans as true/false)."""
    import csv
    import io

    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(columns)
    for values in rows:
        row = []
        for value in values:
            if isinstance(value, (bool, np.bool_)):
                row.append(str(bool(value)).lower())
            elif isinstance(value, str):
                row.append(value)
            else:
                row.append("" if not np.isfinite(value) else f"{float(value):.10g}")
        writer.writerow(row)
    return buffer.getvalue()


def stability_csv(m: StabilityMap) -> str:
    """The map as CSV, one row per instant (``CSV_COLUMNS``)."""
    n = m.time_s.size
    nan = np.full(n, np.nan)
    coupled = m.coupled_modes_Hz if m.coupled_modes_Hz is not None else np.full((n, 2), np.nan)
    data = {name: getattr(m, name) for name in CSV_COLUMNS[:13]}
    data["slope_free_growth_rate_1_s"] = (m.slope_free_growth_rate_1_s if m.slope_free_growth_rate_1_s is not None
                                          else nan)
    data["coupled_mode_low_Hz"], data["coupled_mode_high_Hz"] = coupled[:, 0], coupled[:, 1]
    return _csv_text(CSV_COLUMNS, zip(*(data[c] for c in CSV_COLUMNS)))


def modes_csv(tables: list[ModeTable]) -> str:
    """Every eigenpair at each ``--modes-at`` instant (``ModeTable.COLUMNS``)."""
    return _csv_text(ModeTable.COLUMNS, [row for table in tables for row in table.rows()])


def _symlog_ticks(axis, values, which: str = "x") -> None:
    """Ticks of a symlog axis (linear within +-10) at 0 and at the decades each side reaches:
    every decade where a side spans three or fewer, every second one beyond, so that each side is
    labeled and the labels do not run into each other."""
    finite = np.asarray(values, dtype=float)
    finite = finite[np.isfinite(finite)]
    low, high = (float(finite.min()), float(finite.max())) if finite.size else (-10.0, 10.0)

    def side(reach: float) -> np.ndarray:
        if reach < 10.0:
            return np.array([10.0]) if reach > 5.0 else np.zeros(0)
        decades = 10.0 ** np.arange(1, np.floor(np.log10(reach * 1.0001)) + 1)
        return decades[::-1][::2][::-1] if decades.size > 3 else decades

    ticks = np.r_[-side(-low)[::-1], 0.0, side(high)]
    (axis.set_xticks if which == "x" else axis.set_yticks)(ticks)


def modes_figure(tables: list[ModeTable], title: str):
    """Frequency against growth rate of every mode at the instants asked, colored by the
    stem's share of the mode's kinetic energy."""
    from matplotlib import cm, colors

    fig, ax = subplots(1, 1, figsize=(8.5, 5.6))
    norm = colors.Normalize(0.0, 1.0)
    markers = "osD^v<>ph*"
    for i, table in enumerate(tables):
        marker = markers[i % len(markers)]
        ax.scatter(table.growth_rate_1_s, table.frequency_Hz / 1e3, c=table.stem_energy_share, cmap="coolwarm",
                   norm=norm, marker=marker, s=46, edgecolors="k", linewidths=0.6, zorder=3)
        ax.scatter([], [], marker=marker, s=46, facecolors="white", edgecolors="k", linewidths=0.6,
                   label=f"t = {table.time_s:.3f} s" + ("" if table.in_contact else " (no contact)"))
        for k in range(table.frequency_Hz.size):
            ax.annotate(str(k + 1), (table.growth_rate_1_s[k], table.frequency_Hz[k] / 1e3), fontsize=7,
                        xytext=(4, 3), textcoords="offset points", color="0.25")
    ax.axvline(0.0, color="k", lw=0.8)
    ax.axvline(SELF_EXCITED_GROWTH_1_S, color="tab:red", lw=0.8, ls=":",
               label=f"self-excited from {SELF_EXCITED_GROWTH_1_S:g} 1/s")
    ax.set_xscale("symlog", linthresh=10.0)
    _symlog_ticks(ax, np.r_[[SELF_EXCITED_GROWTH_1_S], np.concatenate([t.growth_rate_1_s for t in tables])])
    ax.set_xlabel("growth rate Re λ (1/s; symmetric log scale, linear within ±10)")
    ax.set_ylabel("frequency Im λ / 2π (kHz)")
    # room around the markers: a real eigenvalue sits at 0 Hz, the fastest decay at the left edge
    top = max(float(np.nanmax(t.frequency_Hz)) for t in tables) / 1e3 if tables else 1.0
    ax.set_ylim(-0.04 * top, 1.06 * top)
    ax.margins(x=0.06)
    ax.set_title(title, fontsize=9)
    fig.colorbar(cm.ScalarMappable(norm=norm, cmap="coolwarm"), ax=ax,
                 label="stem share of the mode's kinetic energy (0 head, 1 stem)")
    ax.legend(loc="upper right", fontsize=8)
    fig.subplots_adjust(left=0.09, right=0.97, bottom=0.11, top=0.9)
    return fig


def root_locus_figure(locus: RootLocus):
    """The eigenvalues at the onset instant as friction rises: the complex plane, and the
    frequencies and growth rates against friction (two modes meeting is mode coupling)."""
    from matplotlib import cm, colors

    fig, ax = subplots(1, 3, figsize=(13, 5.2))
    f = locus.friction
    values = locus.eigenvalues
    # oscillatory modes only (a real eigenvalue has no pitch), above 10 Hz
    upper = np.where(values.imag > 2 * np.pi * 10.0, values, NAN_COMPLEX)
    norm = colors.Normalize(f.min(), f.max())
    colors = cm.viridis(norm(f))
    for k in range(f.size):
        ax[0].scatter(upper[k].real, upper[k].imag / (2e3 * np.pi), color=colors[k], s=7, zorder=2)
    for axis in ax[1:]:
        for k in range(upper.shape[1]):
            y = upper[:, k].imag / (2e3 * np.pi) if axis is ax[1] else upper[:, k].real
            axis.plot(f, y, ".", color="0.7", ms=2.5, zorder=1)
    branches = ((locus.onset_branch, "tab:red", "the mode that goes unstable"),
                (locus.partner_branch, "tab:blue", "the mode nearest it in frequency at the onset"))
    for branch, color, label in branches:
        if branch is None:
            continue
        ax[0].plot(branch.real, branch.imag / (2e3 * np.pi), color=color, lw=1.2, label=label, zorder=3)
        ax[1].plot(f, branch.imag / (2e3 * np.pi), color=color, lw=1.4, label=label)
        ax[2].plot(f, branch.real, color=color, lw=1.4, label=label)
    ax[0].axvline(0.0, color="k", lw=0.8)
    ax[0].set_xscale("symlog", linthresh=10.0)
    _symlog_ticks(ax[0], upper.real)
    ax[0].set_xlabel("Re λ (1/s; symlog, linear within ±10)")
    ax[0].set_ylabel("Im λ / 2π (kHz)")
    ax[0].set_ylim(bottom=0)
    ax[0].set_title("(a) oscillatory eigenvalues, colored by friction", fontsize=9)
    fig.colorbar(cm.ScalarMappable(norm=norm, cmap="viridis"), ax=ax[0], label=locus.key)
    if locus.coupled_modes_Hz is not None and np.all(np.isfinite(locus.coupled_modes_Hz)):
        for i, value in enumerate(locus.coupled_modes_Hz):
            ax[1].axhline(value / 1e3, color="0.35", ls="--", lw=0.9,
                          label="frictionless modes nearest the onset mode" if i == 0 else None)
    ax[1].set_xlabel(locus.key)
    ax[1].set_ylabel("frequency (kHz)")
    ax[1].set_ylim(bottom=0)
    ax[1].set_title("(b) frequencies (grey: all modes)", fontsize=9)
    ax[2].axhline(0.0, color="k", lw=0.8)
    ax[2].axhline(SELF_EXCITED_GROWTH_1_S, color="tab:red", lw=0.8, ls=":",
                  label=f"self-excited from {SELF_EXCITED_GROWTH_1_S:g} 1/s")
    ax[2].set_yscale("symlog", linthresh=10.0)
    _symlog_ticks(ax[2], upper.real, "y")
    ax[2].set_xlabel(locus.key)
    ax[2].set_ylabel("growth rate Re λ (1/s; symlog)")
    ax[2].set_title("(c) growth rates", fontsize=9)
    if locus.critical is not None:
        for axis in ax[1:]:
            axis.axvline(locus.critical, color="k", ls=":", lw=1.0, label=f"critical {locus.critical:.3g}")
    handles = {}
    for axis in ax:
        for handle, label in zip(*axis.get_legend_handles_labels()):
            handles.setdefault(label, handle)
    fig.legend(handles.values(), handles.keys(), loc="lower center", ncol=3, fontsize=8, frameon=False)
    fig.suptitle(f"Root locus at t = {locus.time_s:.3f} s of the gait (the instant that self-excites first) "
                 f"as {locus.key} rises", fontsize=10)
    fig.subplots_adjust(left=0.05, right=0.98, bottom=0.25, top=0.88, wspace=0.38)
    return fig


def write_stability(m: StabilityMap, out, *, critical: CriticalFriction | None = None,
                    calibration: DampingCalibration | None = None, run_track=None,
                    modes: list[ModeTable] | None = None, locus: RootLocus | None = None,
                    overwrite: bool = False) -> Path:
    """``out/`` with stability.csv, stability.json and stability.png (see ``figure``); with
    ``modes``, modes.csv and modes.png; with ``locus``, root_locus.png.
    ``run_track`` is an optional (time_s, f0_Hz) of a simulated run to overlay."""
    summary = m.summary()
    if critical is not None:
        summary["critical_friction"] = critical.summary()
    if calibration is not None:
        summary["calibration"] = calibration.summary()
    if locus is not None:
        summary["root_locus"] = {"time_s": locus.time_s, "key": locus.key,
                                 "friction_range": [float(locus.friction[0]), float(locus.friction[-1])],
                                 "points": int(locus.friction.size),
                                 "frictionless_pair_nearest_onset_Hz": locus.coupled_modes_Hz}
    friction = m.settings["friction"]
    law = friction_label(friction)
    title = f"Modes of steady sliding — {m.settings.get('stem') or 'rigid stem'}; {law}"

    def fill(folder):
        (folder / "stability.csv").write_text(stability_csv(m))
        (folder / "stability.json").write_text(files.to_json(summary))
        write_png(lambda: stability_figure(m, critical, run_track), folder / "stability.png")
        if modes:
            (folder / "modes.csv").write_text(modes_csv(modes))
            write_png(lambda: modes_figure(modes, title), folder / "modes.png")
        if locus is not None:
            write_png(lambda: root_locus_figure(locus), folder / "root_locus.png")

    return files.write_folder(out, fill, overwrite=overwrite)


def mode_lines(tables: list[ModeTable], asked_s=(), period_s: float | None = None) -> list[str]:
    lines = []
    for i, table in enumerate(tables):
        k = int(np.argmax(table.growth_rate_1_s))
        body = "stem" if table.stem_energy_share[k] > 0.5 else "head"
        oscillatory = int(np.count_nonzero(table.frequency_Hz > 0))
        real = table.frequency_Hz.size - oscillatory
        asked = asked_s[i] if i < len(asked_s) else table.time_s
        wrapped = (f" ({asked:.4g} s is that instant of the {period_s:.4g} s gait cycle)"
                   if period_s is not None and abs(asked - table.time_s) > 1e-12 else "")
        lines.append(f"modes at t = {table.time_s:.4g} s{wrapped}: {oscillatory} oscillatory "
                     f"pair{'s' if oscillatory != 1 else ''}"
                     + (f" and {real} real eigenvalue{'s' if real != 1 else ''}" if real else "")
                     + "; the least stable "
                     f"{table.frequency_Hz[k]:.0f} Hz, growth {table.growth_rate_1_s[k]:.3g} 1/s, "
                     f"{100 * max(table.head_energy_share[k], table.stem_energy_share[k]):.0f} % of its energy "
                     f"in the {body}")
    return lines


def calibration_line(calibration) -> str:
    found = calibration.critical
    onset = (f"puts the critical {found.key} at {found.value:.3g}" if found.value is not None
             else f"leaves the critical {found.key} unfound ({found.status})")
    return (f"support.damping_N_s_m = {calibration.damping_N_s_m:.5g} N s/m {onset}; as a modal "
            f"damping ratio of the pendulum mode that is {calibration.modal_damping_ratio:.3g} at the "
            f"onset ({calibration.pendulum_frequency_Hz:.0f} Hz)")


def map_lines(s: dict) -> list[str]:
    """The map's summary ``s`` in words: where it is unstable (or the least stable mode), and
    by which mechanism."""
    where = (" (non-oscillatory divergence)" if s["max_growth_divergent"] else
             f" ({s['max_growth_frequency_Hz']:.0f} Hz, {s['max_oscillatory_growth_motion']})")
    if s["unstable_fraction"] > 0:
        lines = [f"unstable over {100 * s['unstable_fraction']:.1f} % of the gait; fastest growth "
                 f"{s['max_growth_rate_1_s']:.3g} 1/s at t = {s['max_growth_time_s']:.3f} s{where}"]
    else:
        lines = [f"stable over the whole gait; the least stable mode decays at "
                 f"{-s['max_growth_rate_1_s']:.3g} 1/s at t = {s['max_growth_time_s']:.3f} s{where}"]
    mechanisms = s["self_excited_mechanism_fraction"]
    if any(mechanisms.values()):
        lines.append("self-excited by " + ", ".join(f"{name} over {100 * share:.1f} % of the gait"
                                                    for name, share in mechanisms.items() if share))
    return lines


def critical_lines(critical) -> list[str]:
    onset_at = (f", first self-excited at t = {critical.at_time_s:.3f} s"
                + (f", {critical.frequency_Hz:.0f} Hz" if critical.frequency_Hz is not None else "")
                if critical.value is not None else f" ({critical.search[0]:g} to {critical.search[1]:g})")
    return [critical_text(critical) + onset_at] + (film_onset_lines(critical.film) if critical.film is not None
                                                   else [])
