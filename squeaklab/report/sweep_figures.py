"""Figures of a sweep, drawn from its table (``summary.csv`` rows) and its fits.

- ``head_size_law``: the stance, swing and dominant squeak f0 against the head radius on
  log-log axes, with the power laws of ``analysis.fits`` and their exponents' 95 % intervals.
- ``squeak_map``: does it squeak (color) and the dominant f0 (numbers, contours) over the
  first two axes; further axes are held at their first value.
- ``critical_friction_figure``: the onset friction per design.
- ``columns_figure``: any swept key against any result column (``squeaklab sweep-plot``).
- ``answers_figure``: a one-axis sweep's answers against its key: the verdict, the pitch per
  phase and how long it squeaks.
"""
from __future__ import annotations

import math

import numpy as np

from ..analysis.fits import HEAD_RADIUS, as_float, group_rows
from .style import figure, subplots

PHASE_COLORS = {"stance": "tab:red", "swing": "tab:blue", "dominant": "k"}
KIND_STATE = {"silent": 0.0, "ringing": 1.0, "squeak": 2.0}     # the squeak map's colors


# Result columns carry their unit in the name; config keys carry it in their Field.
COLUMN_UNITS = (("_J_per_cycle", "J/cycle"), ("_N_s_m", "N s/m"), ("_m_s", "m/s"), ("_Hz", "Hz"), ("_Pa", "Pa"),
                ("_Nm", "N m"), ("_deg", "°"), ("_m", "m"), ("_s", "s"), ("_N", "N"))


READABLE = {"m": (1e3, "mm"), "Hz": (1e-3, "kHz"), "Pa": (1e-6, "MPa"), "deg": (1.0, "°")}


SMALL_LENGTHS = ("radial_clearance_m", "penetration_m")            # tens of µm


STIFF = ("youngs_modulus_Pa",)


# result columns in words (their units follow from the name); anything else keeps its name
COLUMN_NAMES = {
    "squeak_s": "self-excited squeak time", "f0_median": "median squeak f0", "f0_stance": "median stance squeak f0",
    "f0_swing": "median swing squeak f0", "f0_dominant": "dominant squeak f0",
    "f0_dominant_stance": "dominant stance f0", "f0_dominant_swing": "dominant swing f0",
    "sounding_s": "sounding time", "f0_p5": "f0, 5th percentile", "f0_p95": "f0, 95th percentile",
    "max_penetration": "largest penetration", "peak_pressure": "peak contact pressure",
    "max_moment": "largest moment |M|", "min_edge_margin": "smallest margin to the rim",
    "sliding_distance": "sliding distance per cycle", "wear": "Archard wear index",
    "critical_friction": "critical friction", "linear_critical_friction": "critical friction (linear map)",
    "onset_frequency": "pitch at the onset", "onset_time": "onset instant in the gait",
}


def axis_scale(key: str) -> tuple[float, str]:
    """The factor and axis label that show a config key or result column in readable units
    (lengths in mm, clearance and penetration in µm, f0 in kHz, pressure in MPa)."""
    from ..inputs.config import FIELDS

    if key == HEAD_RADIUS:                       # users speak of head diameters
        return 2e3, "head diameter 2R_b (mm)"
    if key in FIELDS:
        unit = FIELDS[key].unit
        name = key[: -len(f"_{unit}")] if unit and key.endswith(f"_{unit}") else key   # the unit once
    else:
        suffix, unit = next(((s, u) for s, u in COLUMN_UNITS if key.endswith(s)), ("", ""))
        name = key[: -len(suffix)] if suffix else key
        name = COLUMN_NAMES.get(name, COLUMN_NAMES.get(key, name))
    if not unit:
        return 1.0, name
    factor, shown = READABLE.get(unit, (1.0, unit))
    if key.endswith(SMALL_LENGTHS):
        factor, shown = 1e6, "µm"
    elif key.endswith(STIFF):
        factor, shown = 1e-9, "GPa"
    return factor, f"{name} ({shown})"


def head_size_law(rows: list[dict], keys: list[str], fits: list[dict]):
    """The squeak f0 against the head diameter (data: markers with the 5-95 % spread of each
    phase's frames), with the fitted power laws as lines (``analysis.fits``; the exponent of
    D is that of R)."""
    groups = group_rows(rows, keys, HEAD_RADIUS)
    fig = figure((7.5, 5.0))
    ax = fig.add_subplot()
    handles, unfitted = [], []
    for g, (label, members) in enumerate(groups.items()):
        suffix = "" if len(groups) == 1 else ", " + ", ".join(f"{k.split('.')[-1]} = {v}" for k, v in label)
        _head_size_group(ax, members, [f for f in fits if f["group"] == dict(label)], "osD^v<>"[g % 7], suffix,
                         handles, unfitted)
    if unfitted:
        from matplotlib.lines import Line2D

        handles.append(Line2D([], [], ls="none", label="markers without a line: fewer than 3 head sizes "
                              "squeak in that phase, no power law fitted"))
    _head_size_axes(ax, rows)
    # The legend goes under the axes, and the figure grows by its height, so it never covers data.
    columns = 3 if len(groups) == 1 else 2         # one design family: a column per phase (data, fit)
    legend_in = 0.2 * math.ceil(len(handles) / columns)
    height_in = 4.6 + legend_in
    fig.set_size_inches(11.0, height_in)
    if handles:
        fig.legend(handles=handles, loc="lower center", bbox_to_anchor=(0.5, 0.01), frameon=False, fontsize=8,
                   ncol=columns)
    fig.subplots_adjust(left=0.1, right=0.97, bottom=(0.75 + legend_in) / height_in, top=1 - 0.6 / height_in)
    return fig


def _head_size_group(ax, members: list[dict], fits: list[dict], marker: str, suffix: str, handles: list,
                     unfitted: list) -> None:
    """One design family's points (median f0 with the 5-95 % spread of its frames; the dominant
    f0 hollow) and fitted power laws, each phase in its color; legend entries into ``handles``."""
    from matplotlib.lines import Line2D

    from ..analysis.fits import PHASE_COLUMNS

    spread = {"stance": ("f0_p5_stance_Hz", "f0_p95_stance_Hz"), "swing": ("f0_p5_swing_Hz", "f0_p95_swing_Hz")}
    radius = np.array([as_float(r[HEAD_RADIUS]) for r in members])
    order = np.argsort(radius)
    diameter_mm = 2e3 * radius[order]
    for phase, column in PHASE_COLUMNS:
        color = PHASE_COLORS[phase]
        f0 = np.array([as_float(r.get(column)) for r in members])[order] / 1e3
        if phase in spread:           # data: the median with the 5-95 % spread of the phase's frames
            low, high = (np.array([as_float(r.get(c)) for r in members])[order] / 1e3 for c in spread[phase])
            ax.errorbar(diameter_mm, f0, yerr=[np.clip(f0 - low, 0, None), np.clip(high - f0, 0, None)],
                        fmt=marker, color=color, ms=6, capsize=3, lw=0.9)
            data_label = f"{phase}{suffix}: median f0, bar 5–95 % of its frames"
        else:
            ax.plot(diameter_mm, f0, marker, color=color, ms=6, mfc="none")
            data_label = f"{phase}{suffix}: energy-weighted f0"
        handles.append(Line2D([], [], color=color, marker=marker, ls="none",
                              mfc="none" if phase not in spread else color, label=data_label))
        fit = next((f for f in fits if f["phase"] == phase), None)
        if fit is None:
            if np.isfinite(f0).any():
                unfitted.append(f"{phase}{suffix}")
            continue
        grid = np.geomspace(radius.min(), radius.max(), 50)
        lo, hi = fit["exponent_ci95"]
        ax.plot(2e3 * grid, fit["prefactor"] * grid ** fit["exponent"] / 1e3, "-", color=color, lw=1.2, alpha=0.8)
        handles.append(Line2D([], [], color=color, lw=1.2, label=(
            f"   fit: f ∝ $D^{{{fit['exponent']:.2f}}}$ (95 %: {lo:.2f} to {hi:.2f})")))


def _head_size_axes(ax, rows: list[dict]) -> None:
    """Log-log axes with ticks at the swept head sizes and at 1-1.2-1.5-2-2.5-3 kHz steps (a sweep
    never spans a decade)."""
    from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter, NullLocator

    plotted = np.concatenate([np.asarray(line.get_ydata(), dtype=float) for line in ax.lines] or [np.zeros(0)])
    ax.set_xscale("log")
    ax.set_yscale("log")
    if not np.any(np.isfinite(plotted) & (plotted > 0)):
        ax.set_ylim(0.5, 5.0)                   # nothing squeaked: an empty but labelled axis
    sizes_mm = sorted({2e3 * as_float(r[HEAD_RADIUS]) for r in rows if math.isfinite(as_float(r[HEAD_RADIUS]))})
    ax.set_xticks(sizes_mm[:: max(1, math.ceil(len(sizes_mm) / 12))])
    ax.yaxis.set_major_locator(LogLocator(subs=(1.0, 1.2, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0)))
    for axis in (ax.xaxis, ax.yaxis):
        axis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:.4g}"))
        axis.set_minor_locator(NullLocator())
        axis.set_minor_formatter(NullFormatter())
    ax.set_xlabel("head diameter 2R_b (mm), log scale")
    ax.set_ylabel("squeak f0 (kHz), log scale")
    ax.set_title("Squeak pitch against head size\n"
                 "stance and swing: median f0 in each phase; dominant: energy-weighted f0", fontsize=10)
    ax.grid(True, which="major", alpha=0.3)


LEWINNEK_DEG = {"implant.cup_inclination_deg": (30.0, 50.0), "implant.cup_anteversion_deg": (5.0, 25.0)}


def _cell_coordinate(value: float, values: list[float]) -> float:
    """Where ``value`` falls on a map axis whose cells are centred at 0.5, 1.5, ... for ``values``
    (linear between the cells' values, and beyond them by the end cells' spacing)."""
    centres = np.arange(len(values)) + 0.5
    if len(values) < 2:
        return float(centres[0])
    if value <= values[0]:
        return float(0.5 + (value - values[0]) / (values[1] - values[0]))
    if value >= values[-1]:
        return float(centres[-1] + (value - values[-1]) / (values[-1] - values[-2]))
    return float(np.interp(value, values, centres))


def _lewinnek_zone(ax, kx: str, ky: str, xs: list[float], ys: list[float]) -> bool:
    """Draw the Lewinnek zone [Lewinnek 1978] when the map's axes are the cup's inclination and
    anteversion (either way round); whether it was drawn."""
    if {kx, ky} != set(LEWINNEK_DEG):
        return False
    from matplotlib.patches import Rectangle

    (x0, x1), (y0, y1) = LEWINNEK_DEG[kx], LEWINNEK_DEG[ky]
    left, right = _cell_coordinate(x0, xs), _cell_coordinate(x1, xs)
    bottom, top = _cell_coordinate(y0, ys), _cell_coordinate(y1, ys)
    ax.add_patch(Rectangle((left, bottom), right - left, top - bottom, fill=False, ls="--", lw=1.6, ec="0.15",
                           zorder=2.5))      # under the cells' numbers
    return True


def squeak_map(rows: list[dict], keys: list[str]):
    kx, ky = keys[0], keys[1]
    held = {k: rows[0].get(k) for k in keys[2:]} if rows else {}
    rows = [r for r in rows if all(r.get(k) == v for k, v in held.items())]
    xs = sorted({as_float(r[kx]) for r in rows})
    ys = sorted({as_float(r[ky]) for r in rows})
    state = np.full((len(ys), len(xs)), np.nan)
    f0 = np.full((len(ys), len(xs)), np.nan)
    edge_s = np.zeros((len(ys), len(xs)))
    for r in rows:
        i, j = ys.index(as_float(r[ky])), xs.index(as_float(r[kx]))
        edge_s[i, j] = np.nan_to_num(as_float(r.get("edge_contact_s", 0.0)))
        state[i, j] = (-1 if r.get("error")
                       else KIND_STATE.get(r.get("kind"), float(str(r.get("squeaks")) == "True") * 2))
        f0[i, j] = as_float(r.get("f0_dominant_Hz"))
    fig, ax = subplots(figsize=(8, 6))
    from matplotlib.colors import ListedColormap

    # The verdict is the color; the pitch is the contours and, legibly, each cell's number.
    ax.pcolormesh(np.arange(len(xs) + 1), np.arange(len(ys) + 1), state,
                  cmap=ListedColormap(["0.6", "#d5ecd5", "#f6dca0", "#f0b8b8"]), vmin=-1.5, vmax=2.5)
    step_kHz = None
    if len(xs) >= 2 and len(ys) >= 2 and np.isfinite(f0).sum() >= 4:
        from matplotlib.ticker import MaxNLocator

        # labelled contours under the cells' own numbers (which sit in white boxes above them)
        levels = MaxNLocator(6).tick_values(np.nanmin(f0) / 1e3, np.nanmax(f0) / 1e3)
        step_kHz = float(levels[1] - levels[0])
        lines = ax.contour(np.arange(len(xs)) + 0.5, np.arange(len(ys)) + 0.5, f0 / 1e3, levels=levels, colors="k",
                           linewidths=0.8, alpha=0.6, zorder=2)
        # each level's label where its line runs farthest from every cell's number
        centers = np.array([(j + 0.5, i + 0.5) for i in range(len(ys)) for j in range(len(xs))])
        spots = []
        for segments in lines.allsegs:
            points = np.vstack([seg for seg in segments if len(seg)] or [np.empty((0, 2))])
            if points.size:
                clearance = np.min(np.linalg.norm(points[:, None, :] - centers[None], axis=2), axis=1)
                spots.append(tuple(points[int(np.argmax(clearance))]))
        ax.clabel(lines, fmt=lambda v: f"{v:g} kHz", fontsize=7, inline=True, inline_spacing=3, manual=spots)
    for i in range(len(ys)):
        for j in range(len(xs)):
            pitch = f"{f0[i, j] / 1e3:.2f} kHz" if np.isfinite(f0[i, j]) else ""
            text = ("error" if state[i, j] == -1 else "silent" if state[i, j] == 0
                    else f"rings {pitch}".strip() if state[i, j] == 1 else pitch or "squeaks")
            if edge_s[i, j] > 0:
                text += f"\nedge {edge_s[i, j] * 1e3:.0f} ms"
            ax.text(j + 0.5, i + 0.5, text, ha="center", va="center", fontsize=8, zorder=3,
                    bbox={"boxstyle": "round,pad=0.2", "fc": "w", "ec": "none", "alpha": 0.9})
    lewinnek = _lewinnek_zone(ax, kx, ky, xs, ys)
    (fx, label_x), (fy, label_y) = axis_scale(kx), axis_scale(ky)
    ax.set_xticks(np.arange(len(xs)) + 0.5, [f"{fx * v:.4g}" for v in xs])
    ax.set_yticks(np.arange(len(ys)) + 0.5, [f"{fy * v:.4g}" for v in ys])
    ax.set_xlabel(label_x)
    ax.set_ylabel(label_y)
    title = ("Does it squeak? red: self-excited squeak, amber: ringing (a tone friction does not feed),\n"
             "green: silent, grey: the case failed; dominant f0 written per cell"
             + (f"; its contours every {step_kHz:g} kHz" if step_kHz else "")
             + ("\nedge: time per cycle the liner's edge carries the contact" if edge_s.any() else "")
             + ("\ndashed: the Lewinnek zone (inclination 40 ± 10°, anteversion 15 ± 10°)" if lewinnek else ""))
    if held:
        title += "\nheld: " + ", ".join(f"{k} = {v}" for k, v in held.items())
    ax.set_title(title, fontsize=9)
    fig.subplots_adjust(left=0.14, right=0.98, bottom=0.11, top=0.9 - 0.03 * max(0, title.count("\n") - 1))
    return fig


def critical_friction_figure(critical_rows: list[dict], keys: list[str]):
    """The onset friction per design: the time-domain bisection (squeaks at the dot, silent at
    the foot of its bar) where it was run, and the linear onset of self-excitation."""
    fig, ax = subplots(figsize=(8, 5))
    key = keys[0]
    factor, label = axis_scale(key)
    x = factor * np.array([as_float(r.get(key)) for r in critical_rows])
    order = np.argsort(x)
    linear = np.array([as_float(r.get("linear_critical_friction")) for r in critical_rows])
    ax.plot(x[order], linear[order], "s--", color="tab:blue", ms=6,
            label="linear map: onset of self-excitation")
    timed = [r for r in critical_rows if r.get("method") == "time"]
    if timed:
        y = np.array([as_float(r.get("critical_friction")) for r in critical_rows])
        low = np.array([as_float(r.get("bracket_low")) for r in critical_rows])
        below = np.clip(y - low, 0, None)[order]
        ax.errorbar(x[order], y[order], yerr=[below, np.zeros_like(below)], fmt="o-", color="k", capsize=3,
                    label="time domain: squeaks at the dot,\nsilent at the foot of its bar")
    low_searched = min((as_float(r.get("search_low")) for r in critical_rows), default=np.nan)
    for r, xv in zip(critical_rows, x):
        if r.get("critical_friction") is None:
            # no onset found: its status where the search ended, at the bottom (squeaks at the lowest
            # friction searched) or the top (silent up to the highest)
            at_low = "lowest" in str(r.get("status"))
            ax.plot(xv, 0.0 if at_low else 1.0, "v" if at_low else "^", color="tab:red" if at_low else "tab:green",
                    ms=9, transform=ax.get_xaxis_transform(), clip_on=False, zorder=3)
            ax.annotate(str(r.get("status")), (xv, 0.04 if at_low else 0.96), xycoords=("data", "axes fraction"),
                        rotation=90, fontsize=8, ha="center", va="bottom" if at_low else "top")
    if not np.any(np.isfinite(linear)) and not any(r.get("critical_friction") is not None for r in critical_rows):
        ax.set_ylim(0, 0.6)                 # no onset anywhere: the statuses on the searched range
        if np.isfinite(low_searched):
            ax.axhline(low_searched, color="0.4", ls=":", lw=0.9, label=f"lowest friction searched, {low_searched:g}")
    ax.axhspan(0.29, 0.39, color="tab:orange", alpha=0.15, label="Fan et al. 2013: onset 0.29–0.39")
    ax.set_xlabel(label)
    searched = next((r.get("friction_key") for r in critical_rows if r.get("friction_key")), "friction.static")
    coefficient = "static friction μ_s" if searched == "friction.static" else "Coulomb friction μ (friction.dynamic)"
    ax.set_ylabel(f"critical {coefficient}")
    ax.set_ylim(bottom=0)
    ax.set_title(f"{coefficient[0].upper()}{coefficient[1:]} at which squeaking starts, per design")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.14), frameon=False, ncol=3, fontsize=8)
    fig.subplots_adjust(left=0.1, right=0.97, bottom=0.25, top=0.92)
    return fig


def columns_figure(rows: list[dict], keys: list[str], x: str, y: str, ax=None):
    """``y`` against ``x`` (columns of summary.csv), one line per combination of the other
    swept keys in ``keys``; into ``ax`` when given (a panel of a larger figure), else a figure of
    its own."""
    own = ax is None
    fig, ax = subplots(figsize=(8, 5)) if own else (ax.figure, ax)
    (fx, label_x), (fy, label_y) = axis_scale(x), axis_scale(y)
    for label, members in group_rows(rows, keys, x).items():
        xv = np.array([as_float(r[x]) for r in members])
        yv = np.array([as_float(r[y]) if r[y] not in ("True", "False") else float(r[y] == "True") for r in members])
        order = np.argsort(xv)
        ax.plot(fx * xv[order], fy * yv[order], "o-", label=", ".join(f"{k} = {v}" for k, v in label) or None)
    ax.set_xlabel(label_x)
    ax.set_ylabel(label_y)
    if any(line.get_label() and not line.get_label().startswith("_") for line in ax.lines):
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False, fontsize=8)
        if own:
            fig.subplots_adjust(right=0.68)
    ax.set_title(f"{_quantity(label_y)} against {_quantity(label_x)}")
    ax.grid(True, alpha=0.3)
    return fig


VERDICT_COLORS = {"squeak": "tab:red", "ringing": "tab:orange", "silent": "tab:green"}


def _positions(values: list) -> tuple[np.ndarray, list[str] | None]:
    """Numeric values where every one is a number; else the categories in order, at 0, 1, 2..."""
    numbers = np.array([as_float(v) for v in values])
    if np.all(np.isfinite(numbers)):
        return numbers, None
    return np.arange(len(values), dtype=float), [str(v) for v in values]


def answers_figure(rows: list[dict], key: str):
    """The answers of a one-axis sweep against its key: the verdict of each case (color), the
    dominant, stance and swing f0, and the self-excited and sounding time. A key of words (a
    lubricant) is drawn as categories."""
    fig, ax = subplots(2, 1, figsize=(8, 7), sharex=True)
    x, categories = _positions([r[key] for r in rows])
    factor, label = (1.0, key) if categories else axis_scale(key)
    x = x if categories else factor * x
    order = np.argsort(x, kind="stable")
    for column, phase in (("f0_dominant_Hz", "dominant"), ("f0_stance_Hz", "stance"), ("f0_swing_Hz", "swing")):
        f0 = np.array([as_float(rows[i].get(column)) for i in order]) / 1e3
        ax[0].plot(x[order], f0, "o-" if phase == "dominant" else "s--", color=PHASE_COLORS[phase], ms=5,
                   label=f"{phase} f0" if phase != "dominant" else "dominant f0 (energy-weighted)")
    ax[0].set_ylabel("squeak f0 (kHz)")
    ax[0].set_ylim(bottom=0)
    for column, style, name in (("squeak_s", "o-", "self-excited (squeak)"), ("sounding_s", "^:", "sounding")):
        ax[1].plot(x[order], [as_float(rows[i].get(column)) for i in order], style, color="0.25", ms=5,
                   label=name)
    for i in order:                        # the verdict as the marker's face on the time panel
        kind = rows[i].get("kind", "")
        ax[1].plot(x[i], as_float(rows[i].get("squeak_s")), "o", ms=9, color=VERDICT_COLORS.get(kind, "0.6"),
                   zorder=3, clip_on=False)
    ax[1].set_ylabel("time per cycle (s)")
    ax[1].set_ylim(bottom=0)
    ax[1].set_xlabel(label)
    if categories:
        ax[1].set_xticks(x, categories)
    handles = [ax[1].plot([], [], "o", ms=9, color=c, label=f"verdict: {k}")[0] for k, c in VERDICT_COLORS.items()]
    for a in ax:
        a.grid(True, alpha=0.3)
    ax[0].legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False, fontsize=8)
    ax[1].legend(handles=ax[1].get_legend_handles_labels()[0][:2] + handles, loc="upper left",
                 bbox_to_anchor=(1.01, 1.0), frameon=False, fontsize=8)
    ax[0].set_title(f"Does it squeak, at what pitch and for how long, against {_quantity(label)}", fontsize=10)
    fig.subplots_adjust(left=0.1, right=0.72, bottom=0.09, top=0.93, hspace=0.12)
    return fig


def _quantity(label: str) -> str:
    """An axis label without its unit, for a title: 'head diameter 2R_b (mm)' -> 'head diameter 2R_b'."""
    return label.rsplit(" (", 1)[0] if label.endswith(")") else label
