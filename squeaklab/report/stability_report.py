"""``squeaklab stability``: the stability map's folder (stability.csv, stability.json,
stability.png) and its figure."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..base import files
from ..inputs.config import resolve_config
from ..linear.stability import (DEFAULT_POINTS, CriticalFriction, DampingCalibration, StabilityMap,
                                calibrate_damping, critical_friction, stability)
from .document import si
from .run_figures import spans
from .style import subplots, write_png


def stability_figure(m, critical=None, run_track=None):
    """Growth rate and frequency of the modes over the gait, with the steady-sliding state
    that explains them."""
    fig, ax = subplots(3, 1, figsize=(9, 8.4), sharex=True, gridspec_kw={"height_ratios": [1.2, 1.2, 1]})
    t = m.time_s
    for axis in ax:
        for a0, a1 in spans(t, m.unstable):
            axis.axvspan(a0, a1, color="tab:red", alpha=0.10, lw=0)
        for a0, a1 in spans(t, m.divergent):
            axis.axvspan(a0, a1, color="tab:purple", alpha=0.18, lw=0)
    ax[0].plot(t, m.growth_rate_1_s / 1e3, color="k", lw=1.3, label="largest growth, any mode")
    ax[0].plot(t, m.oscillatory_growth_rate_1_s / 1e3, color="tab:gray", lw=1, ls=":",
               label="most unstable oscillatory mode")
    ax[0].axhline(0.0, color="tab:red", lw=0.8, ls="--")
    ax[0].set_ylabel("growth rate (1/ms)")
    s = m.settings
    friction = s["friction"]
    crit = ""
    if critical is not None:
        crit = (f"; critical static friction {si(critical.value)} (c_d/c_f {si(critical.dynamic_ratio)})"
                if critical.value is not None else f"; critical friction: {critical.status}")
    ax[0].set_title(f"Linear stability of steady sliding — c_f {friction['static']:g}, c_d "
                    f"{friction['dynamic']:g}, support damping {si(s['support_damping_N_s_m'], 'N s/m')}\n"
                    f"unstable over {si(100 * m.unstable.mean(), '%')} of the gait (red), non-oscillatory "
                    f"divergence {si(100 * m.divergent.mean(), '%')} (purple){crit}")
    frequency = np.where(m.motion == "tangential", m.frequency_Hz, np.nan)
    ax[1].plot(t, frequency / 1e3, color="k", lw=1.3, label="most unstable oscillatory mode")
    ax[1].plot(t, m.pendulum_frequency_Hz / 1e3, color="tab:blue", lw=1, ls="--",
               label="pendulum √(F/(m(c+δ)))/2π, F the load")
    if run_track is not None:
        rt, rf = run_track
        ax[1].plot(rt, np.asarray(rf) / 1e3, ".", ms=3, color="tab:orange", label="run: squeak f0")
    onset = critical is not None and critical.value is not None and critical.at_time_s is not None
    if onset:                 # where (and at what pitch) the gait first self-excites at the onset friction
        for axis in ax:
            axis.axvline(critical.at_time_s, color="tab:red", ls=":", lw=1.2,
                         label=f"onset at c_f {critical.value:.3g}: t = {critical.at_time_s:.3f} s" if axis is ax[0] else None)
        if critical.frequency_Hz is not None:
            ax[1].plot(critical.at_time_s, critical.frequency_Hz / 1e3, "*", color="tab:red", ms=12,
                       label=f"onset mode, {si(critical.frequency_Hz, 'Hz')}")
    ax[1].set_ylabel("frequency (kHz)")
    shown = np.r_[m.pendulum_frequency_Hz, frequency, [critical.frequency_Hz or 0.0] if onset else [], 1.0]
    top = np.nanmax(shown) / 1e3
    ax[1].set_ylim(0, 1.45 * top)     # room for the legend above the curves
    in_contact = np.isfinite(m.growth_rate_1_s)
    tangential = float(np.mean(m.motion[in_contact] == "tangential")) if in_contact.any() else 1.0
    if tangential < 0.5:      # heavy support damping: the tangential modes do not oscillate
        ax[1].text(0.01, 0.04, f"the tangential modes are over-damped (real eigenvalues) at "
                   f"{100 * (1 - tangential):.0f} % of the instants: no oscillatory tangential mode to draw there",
                   transform=ax[1].transAxes, fontsize=8, color="0.3")
    ax[0].legend(loc="lower right")
    ax[1].legend(loc="upper right", ncol=2)
    ax[2].plot(t, m.normal_force_N / 1e3, color="tab:brown", lw=1.2)
    ax[2].set_ylabel("normal force (kN)", color="tab:brown")
    ax[2].set_ylim(bottom=0)
    speed = ax[2].twinx()
    speed.plot(t, m.sliding_speed_m_s * 1e3, color="tab:green", lw=1)
    speed.set_ylabel("sliding speed R_b|Ω×n| (mm/s)", color="tab:green")
    speed.set_ylim(bottom=0)
    speed.grid(False)
    ax[2].set_xlabel("time in the gait cycle (s)")
    ax[2].set_title("steady-sliding state")
    ax[0].set_xlim(t[0], t[-1] + (t[1] - t[0] if t.size > 1 else 0))
    fig.subplots_adjust(left=0.08, right=0.92, bottom=0.07, top=0.91, hspace=0.22)
    return fig


CSV_COLUMNS = ("time_s", "growth_rate_1_s", "frequency_Hz", "damping_ratio", "divergent",
               "oscillatory_growth_rate_1_s", "motion", "pendulum_frequency_Hz", "normal_force_N",
               "sliding_speed_m_s", "friction_coefficient")


def stability_csv(m: StabilityMap) -> str:
    """The map as CSV (NaN as an empty cell), one row per instant."""
    import csv
    import io

    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(CSV_COLUMNS)
    for i in range(m.time_s.size):
        row = []
        for column in CSV_COLUMNS:
            value = getattr(m, column)[i]
            if isinstance(value, (bool, np.bool_)):
                row.append(str(bool(value)).lower())
            elif isinstance(value, str):
                row.append(value)
            else:
                row.append("" if not np.isfinite(value) else f"{float(value):.10g}")
        writer.writerow(row)
    return buffer.getvalue()


def write_stability(m: StabilityMap, out, *, critical: CriticalFriction | None = None,
                    calibration: DampingCalibration | None = None, run_track=None,
                    overwrite: bool = False) -> Path:
    """``out/`` with stability.csv, stability.json and stability.png (see ``figure``).
    ``run_track`` is an optional (time_s, f0_Hz) of a simulated run to overlay."""
    summary = m.summary()
    if critical is not None:
        summary["critical_friction"] = critical.summary()
    if calibration is not None:
        summary["calibration"] = calibration.summary()

    def fill(folder):
        (folder / "stability.csv").write_text(stability_csv(m))
        (folder / "stability.json").write_text(files.to_json(summary))
        write_png(lambda: stability_figure(m, critical, run_track), folder / "stability.png")

    return files.write_folder(out, fill, overwrite=overwrite)


def stability_report(config=None, *, overrides=None, out, points: int = DEFAULT_POINTS,
                     run_path=None, find_critical: bool = False,
                     target_friction: float | None = None, overwrite: bool = False):
    """``squeaklab stability``: the map (with the calibrated damping when ``target_friction``
    is given), optionally the critical friction and a run's f0 overlay, written to ``out``.
    Returns (folder, summary lines)."""
    cfg = resolve_config(config, overrides)
    files.check_output(out, overwrite=overwrite, folder=True,
                       inputs=[p for p in (config if isinstance(config, (str, Path)) else None,
                                           run_path) if p is not None])
    track = None
    if run_path is not None:
        from ..analysis.compare import f0_of_run
        from ..simulation.result import load_result

        sounding = f0_of_run(load_result(run_path), Path(run_path).stem)
        track = (sounding.time_s % cfg.gait.period_s, sounding.f0_Hz)
    lines = []
    calibration = None
    if target_friction is not None:
        calibration = calibrate_damping(target_friction, cfg, points=points)
        cfg = cfg.with_values({"support.damping_N_s_m": calibration.damping_N_s_m})
        found = calibration.critical
        onset = (f"puts the critical static friction at {found.value:.3g}" if found.value is not None
                 else f"leaves the critical static friction unfound ({found.status})")
        lines.append(f"support.damping_N_s_m = {calibration.damping_N_s_m:.5g} N s/m {onset}; as a modal "
                     f"damping ratio of the pendulum mode that is {calibration.modal_damping_ratio:.3g} at the "
                     f"onset ({calibration.pendulum_frequency_Hz:.0f} Hz)")
    m = stability(cfg, points=points)
    critical = calibration.critical if calibration else (critical_friction(cfg, points=points)
                                                         if find_critical else None)
    s = m.summary()
    where = (" (non-oscillatory divergence)" if s["max_growth_divergent"] else
             f" ({s['max_growth_frequency_Hz']:.0f} Hz, {s['max_oscillatory_growth_motion']})")
    if s["unstable_fraction"] > 0:
        lines.append(f"unstable over {100 * s['unstable_fraction']:.1f} % of the gait; fastest growth "
                     f"{s['max_growth_rate_1_s']:.3g} 1/s at t = {s['max_growth_time_s']:.3f} s{where}")
    else:
        lines.append(f"stable over the whole gait; the least stable mode decays at "
                     f"{-s['max_growth_rate_1_s']:.3g} 1/s (t = {s['max_growth_time_s']:.3f} s{where})")
    if critical is not None and calibration is None:
        lines.append(f"critical static friction {critical.value:.3g} (c_d = {critical.dynamic_ratio:.3g} c_f), "
                     f"first unstable at t = {critical.at_time_s:.3f} s" if critical.value is not None
                     else f"critical static friction: {critical.status} "
                          f"({critical.search[0]:g} to {critical.search[1]:g})")
    path = write_stability(m, out, critical=critical, calibration=calibration, run_track=track,
                           overwrite=overwrite)
    return path, lines
