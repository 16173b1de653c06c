"""Figures of a sweep, drawn from its table (``summary.csv`` rows).

- ``head_size_law.png`` (when ``implant.head_radius_m`` is swept): the stance and swing
  squeak f0 against the head radius on log-log axes, with the fitted power law f ∝ R^k per
  phase and its exponent's 95 % confidence interval (ordinary least squares on log f vs
  log R, Student t with n − 2 degrees of freedom); the fits also go to ``fits.json``.
- ``squeak_map.png`` (two axes or more): does it squeak (colour) and the dominant f0 (numbers,
  contours) over the first two axes; further axes are held at their first value.
- ``critical_friction.png`` (a critical-friction search): the onset friction per design.
- ``plot_columns``: any swept key against any result column (``squeaklab sweep-plot``).
"""
from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np

from ..base import files
from ..report.document import si
from ..base.errors import SqueaklabError

HEAD_RADIUS = "implant.head_radius_m"
PHASE_COLUMNS = (("stance", "f0_stance_Hz", "tab:red"), ("swing", "f0_swing_Hz", "tab:blue"),
                 ("dominant", "f0_dominant_Hz", "k"))


def _save(fig, path: Path) -> Path:
    import matplotlib.pyplot as plt

    path.parent.mkdir(exist_ok=True)
    files.write_file(path, lambda fh: fig.savefig(fh, format="png"), overwrite=True)
    plt.close(fig)
    return path


# Result columns carry their unit in the name; config keys carry it in their Field.
COLUMN_UNITS = (("_J_per_cycle", "J/cycle"), ("_N_s_m", "N s/m"), ("_m_s", "m/s"), ("_Hz", "Hz"), ("_Pa", "Pa"),
                ("_Nm", "N m"), ("_deg", "°"), ("_m", "m"), ("_s", "s"), ("_N", "N"))
READABLE = {"m": (1e3, "mm"), "Hz": (1e-3, "kHz"), "Pa": (1e-6, "MPa"), "deg": (1.0, "°")}
SMALL_LENGTHS = ("radial_clearance_m", "penetration_m")            # tens of µm
STIFF = ("youngs_modulus_Pa",)


def axis_scale(key: str) -> tuple[float, str]:
    """The factor and axis label that show a config key or result column in readable units
    (lengths in mm, clearance and penetration in µm, f0 in kHz, pressure in MPa)."""
    from ..inputs.config import FIELDS

    if key in FIELDS:
        name, unit = key, FIELDS[key].unit
    else:
        suffix, unit = next(((s, u) for s, u in COLUMN_UNITS if key.endswith(s)), ("", ""))
        name = key[: -len(suffix)] if suffix else key
    if not unit:
        return 1.0, key
    factor, shown = READABLE.get(unit, (1.0, unit))
    if key.endswith(SMALL_LENGTHS):
        factor, shown = 1e6, "µm"
    elif key.endswith(STIFF):
        factor, shown = 1e-9, "GPa"
    return factor, f"{name} ({shown})"


def _float(value) -> float:
    try:
        return float(value)
    except (TypeError, ValueError):
        return math.nan


def power_law(x, y) -> dict | None:
    """Fit y = A x^k: exponent k, its standard error and 95 % interval, and A."""
    from scipy.stats import t as student

    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    keep = np.isfinite(x) & np.isfinite(y) & (x > 0) & (y > 0)
    x, y = np.log(x[keep]), np.log(y[keep])
    n = x.size
    if n < 3 or np.ptp(x) == 0:
        return None
    k, a = np.polyfit(x, y, 1)
    residual = y - (a + k * x)
    se = math.sqrt(float(residual @ residual) / (n - 2) / float(np.sum((x - x.mean()) ** 2)))
    half = float(student.ppf(0.975, n - 2)) * se
    return {"exponent": float(k), "exponent_se": se, "exponent_ci95": [float(k - half), float(k + half)],
            "prefactor": float(math.exp(a)), "points": int(n)}


def _groups(rows: list[dict], keys: list[str], x_key: str) -> dict[tuple, list[dict]]:
    others = [k for k in keys if k != x_key]
    groups: dict[tuple, list[dict]] = {}
    for row in rows:
        groups.setdefault(tuple((k, row.get(k)) for k in others), []).append(row)
    return groups


def head_size_law(rows: list[dict], keys: list[str]):
    """The figure and the fits of the squeak f0 against the head radius."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D
    from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter, NullLocator

    groups = _groups(rows, keys, HEAD_RADIUS)
    fig = plt.figure(figsize=(7.5, 5.0))
    ax = fig.add_subplot()
    fits, handles, unfitted = [], [], []
    markers = "osD^v<>"
    for g, (label, members) in enumerate(groups.items()):
        radius = np.array([_float(r[HEAD_RADIUS]) for r in members])
        order = np.argsort(radius)
        suffix = "" if len(groups) == 1 else ", " + ", ".join(f"{k.split('.')[-1]} = {v}" for k, v in label)
        marker = markers[g % len(markers)]
        for phase, column, colour in PHASE_COLUMNS:
            f0 = np.array([_float(r.get(column)) for r in members])
            fit = power_law(radius, f0)
            ax.plot(1e3 * radius[order], f0[order] / 1e3, marker, color=colour, ms=6)
            if fit is None:
                if np.isfinite(f0).any():
                    unfitted.append(f"{phase}{suffix}")
                continue
            grid = np.geomspace(radius.min(), radius.max(), 50)
            lo, hi = fit["exponent_ci95"]
            ax.plot(1e3 * grid, fit["prefactor"] * grid ** fit["exponent"] / 1e3, "-", color=colour, lw=1.2)
            handles.append(Line2D([], [], color=colour, marker=marker, label=(
                f"{phase}{suffix}: f ∝ R^{fit['exponent']:.2f} (95 %: {lo:.2f} to {hi:.2f})")))
            fits.append({"phase": phase, "column": column, "group": dict(label), **fit})
    if unfitted:
        handles.append(Line2D([], [], ls="none", label="markers without a line: fewer than 3 head sizes "
                              "squeak in that phase, no power law fitted"))
    plotted = np.concatenate([np.asarray(line.get_ydata(), dtype=float) for line in ax.lines])
    ax.set_xscale("log")
    ax.set_yscale("log")
    if not np.any(np.isfinite(plotted) & (plotted > 0)):
        ax.set_ylim(0.5, 5.0)                   # nothing squeaked: an empty but labelled axis
    # Ticks at the swept head sizes and at 1-1.2-1.5-2-2.5-3 kHz steps: a sweep never spans a decade.
    radii_mm = sorted({1e3 * _float(r[HEAD_RADIUS]) for r in rows if math.isfinite(_float(r[HEAD_RADIUS]))})
    ax.set_xticks(radii_mm[:: max(1, math.ceil(len(radii_mm) / 12))])
    ax.yaxis.set_major_locator(LogLocator(subs=(1.0, 1.2, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0)))
    for axis in (ax.xaxis, ax.yaxis):
        axis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:.4g}"))
        axis.set_minor_locator(NullLocator())
        axis.set_minor_formatter(NullFormatter())
    ax.set_xlabel("head radius R_b (mm), log scale")
    ax.set_ylabel("squeak f0 (kHz), log scale")
    ax.set_title("Squeak pitch against head size\n"
                 "stance and swing: median f0 in each phase; dominant: energy-weighted f0", fontsize=10)
    ax.grid(True, which="major", alpha=0.3)
    # The legend goes under the axes, and the figure grows by its height, so it never covers data.
    columns = 1 if len(handles) <= 5 else 2
    legend_in = 0.2 * math.ceil(len(handles) / columns)
    height_in = 4.6 + legend_in
    fig.set_size_inches(7.5 if columns == 1 else 11.0, height_in)
    if handles:
        fig.legend(handles=handles, loc="lower center", bbox_to_anchor=(0.5, 0.01), frameon=False, fontsize=8,
                   ncol=columns)
    fig.subplots_adjust(left=0.1, right=0.97, bottom=(0.75 + legend_in) / height_in, top=1 - 0.6 / height_in)
    return fig, fits


def squeak_map(rows: list[dict], keys: list[str]):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    kx, ky = keys[0], keys[1]
    held = {k: rows[0].get(k) for k in keys[2:]} if rows else {}
    rows = [r for r in rows if all(r.get(k) == v for k, v in held.items())]
    xs = sorted({_float(r[kx]) for r in rows})
    ys = sorted({_float(r[ky]) for r in rows})
    state = np.full((len(ys), len(xs)), np.nan)
    f0 = np.full((len(ys), len(xs)), np.nan)
    for r in rows:
        i, j = ys.index(_float(r[ky])), xs.index(_float(r[kx]))
        state[i, j] = -1 if r.get("error") else float(str(r.get("squeaks")) == "True")
        f0[i, j] = _float(r.get("f0_dominant_Hz"))
    fig, ax = plt.subplots(figsize=(8, 6))
    from matplotlib.colors import ListedColormap

    # The verdict is the colour; the pitch is the contours and, legibly, each cell's number.
    ax.pcolormesh(np.arange(len(xs) + 1), np.arange(len(ys) + 1), state,
                  cmap=ListedColormap(["0.6", "#d5ecd5", "#f0b8b8"]), vmin=-1.5, vmax=1.5)
    step_kHz = None
    if len(xs) >= 2 and len(ys) >= 2 and np.isfinite(f0).sum() >= 4:
        from matplotlib.ticker import MaxNLocator

        # Unlabelled contours at a stated step: labels would land on the cells' own numbers.
        levels = MaxNLocator(6).tick_values(np.nanmin(f0) / 1e3, np.nanmax(f0) / 1e3)
        step_kHz = float(levels[1] - levels[0])
        ax.contour(np.arange(len(xs)) + 0.5, np.arange(len(ys)) + 0.5, f0 / 1e3, levels=levels, colors="k",
                   linewidths=0.8, alpha=0.6)
    for i in range(len(ys)):
        for j in range(len(xs)):
            text = ("error" if state[i, j] == -1 else "silent" if state[i, j] == 0
                    else f"{f0[i, j] / 1e3:.2f} kHz" if np.isfinite(f0[i, j]) else "squeaks")
            ax.text(j + 0.5, i + 0.5, text, ha="center", va="center", fontsize=8,
                    bbox={"boxstyle": "round,pad=0.2", "fc": "w", "ec": "none", "alpha": 0.8})
    (fx, label_x), (fy, label_y) = axis_scale(kx), axis_scale(ky)
    ax.set_xticks(np.arange(len(xs)) + 0.5, [f"{fx * v:.4g}" for v in xs])
    ax.set_yticks(np.arange(len(ys)) + 0.5, [f"{fy * v:.4g}" for v in ys])
    ax.set_xlabel(label_x)
    ax.set_ylabel(label_y)
    title = ("Does it squeak? red: squeaks, green: silent, grey: the case failed\n"
             "dominant squeak f0 written per cell"
             + (f"; contours every {step_kHz:g} kHz" if step_kHz else ""))
    if held:
        title += "\nheld: " + ", ".join(f"{k} = {v}" for k, v in held.items())
    ax.set_title(title, fontsize=9)
    fig.subplots_adjust(left=0.14, right=0.98, bottom=0.11, top=0.9)
    return fig


def critical_friction_figure(critical_rows: list[dict], keys: list[str]):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8, 5))
    key = keys[0]
    factor, label = axis_scale(key)
    x = factor * np.array([_float(r.get(key)) for r in critical_rows])
    y = np.array([_float(r.get("critical_friction")) for r in critical_rows])
    low = np.array([_float(r.get("bracket_low")) for r in critical_rows])
    order = np.argsort(x)
    below = np.clip(y - low, 0, None)[order]
    ax.errorbar(x[order], y[order], yerr=[below, np.zeros_like(below)], fmt="o-", color="k", capsize=3,
                label="time-domain onset: squeaks at the dot, silent at the foot of its bar")
    for r, xv in zip(critical_rows, x):
        if r.get("critical_friction") is None:
            ax.annotate(str(r.get("status")), (xv, 0), textcoords="offset points", xytext=(0, 8),
                        rotation=90, fontsize=7, ha="center")
    ax.axhspan(0.29, 0.39, color="tab:orange", alpha=0.15, label="Fan et al. 2013: onset 0.29–0.39")
    ax.set_xlabel(label)
    ax.set_ylabel("critical static friction μ_s")
    ax.set_ylim(bottom=0)
    ax.set_title("Static friction at which squeaking starts, per design")
    ax.legend(loc="lower right")
    fig.subplots_adjust(left=0.1, right=0.97, bottom=0.11, top=0.92)
    return fig


def write_figures(folder: Path, spec, rows: list[dict], critical_rows: list[dict]) -> list[Path]:
    """The sweep's own figures (rebuilt from its table each time it runs) and fits.json."""
    written = []
    keys = spec.keys
    figures = Path(folder) / "figures"
    if HEAD_RADIUS in keys and rows:
        fig, fits = head_size_law(rows, keys)
        written.append(_save(fig, figures / "head_size_law.png"))
        files.write_text(Path(folder) / "fits.json", files.to_json({"head_size_law": fits}), overwrite=True)
    if len(spec.axes) >= 2 and rows:
        written.append(_save(squeak_map(rows, [a.keys[0] for a in spec.axes]), figures / "squeak_map.png"))
    if critical_rows and keys:
        written.append(_save(critical_friction_figure(critical_rows, keys), figures / "critical_friction.png"))
    return written


def read_table(folder: Path) -> tuple[list[dict], list[str]]:
    table = Path(folder) / "summary.csv"
    manifest = Path(folder) / "sweep.json"
    if not table.is_file() or not manifest.is_file():
        raise SqueaklabError(f"{str(folder)!r}: not a sweep folder (no summary.csv and sweep.json)")
    with table.open(newline="") as fh:
        rows = list(csv.DictReader(fh))
    keys = [k for axis in json.loads(manifest.read_text())["identity"]["axes"] for k in axis["keys"]]
    return rows, keys


def plot_columns(folder, x: str, y: str, out=None, overwrite: bool = False) -> Path:
    """``y`` against ``x`` (columns of summary.csv), one line per combination of the other
    swept keys; written to ``figures/<y>_vs_<x>.png`` unless ``out`` is given."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows, keys = read_table(Path(folder))
    columns = list(rows[0]) if rows else []
    for column in (x, y):
        if column not in columns:
            import difflib

            close = difflib.get_close_matches(column, columns, n=1)
            raise SqueaklabError(f"{column!r}: not a column of summary.csv" + (f"; did you mean {close[0]!r}?" if close else "")
                                 + f" (columns: {', '.join(columns)})")
    path = Path(out) if out else Path(folder) / "figures" / f"{y}_vs_{x}.png"
    files.check_output(path, overwrite=overwrite, suffixes=(".png",))
    fig, ax = plt.subplots(figsize=(8, 5))
    (fx, label_x), (fy, label_y) = axis_scale(x), axis_scale(y)
    for label, members in _groups(rows, [k for k in keys if k in columns], x).items():
        xv = np.array([_float(r[x]) for r in members])
        yv = np.array([_float(r[y]) if r[y] not in ("True", "False") else float(r[y] == "True") for r in members])
        order = np.argsort(xv)
        ax.plot(fx * xv[order], fy * yv[order], "o-", label=", ".join(f"{k} = {v}" for k, v in label) or None)
    ax.set_xlabel(label_x)
    ax.set_ylabel(label_y)
    if any(line.get_label() and not line.get_label().startswith("_") for line in ax.lines):
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False, fontsize=8)
        fig.subplots_adjust(right=0.68)
    ax.set_title(f"{y} against {x}")
    path.parent.mkdir(exist_ok=True)
    files.write_file(path, lambda fh: fig.savefig(fh, format="png"), overwrite=overwrite)
    plt.close(fig)
    return path
