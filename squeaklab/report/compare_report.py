"""``squeaklab compare``: the comparison in sentences, its figure and its folder
(compare.png, compare.md, compare.json)."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..analysis.compare import RANGE_HZ, F0Set, compare
from ..analysis.literature import MEASURED_SQUEAKS
from ..base import files
from .document import si, si_range
from .style import colormap, log_axis, write_png
from .style import figure as figure_


def sentences(table: dict) -> list[str]:
    out = []
    recs = {r["label"]: r for r in table["rows"] if r["kind"] == "recording"}
    for row in table["rows"]:
        if row["kind"] != "run":
            continue
        if not row["frames"]:
            out.append(f"{row['label']}: does not squeak (no sounding frames); nothing to compare.")
            continue
        if not row["squeaks"]:
            out.append(f"{row['label']}: does not squeak: its tone (dominant f0 "
                       f"{si(row['phases'].get('f0_dominant_Hz'), 'Hz')}) is ringing, not fed by friction.")
            continue
        invivo = row["literature"]["walter-in-vivo"]["verdict"]
        sim = row["literature"]["odwyer-iso14242-1"]["verdict"]
        phases = row["phases"]
        pitch = f"dominant f0 {si(phases.get('f0_dominant_Hz'), 'Hz')}"
        if phases.get("f0_stance_Hz") is not None:
            pitch += (f" (stance median {si(phases['f0_stance_Hz'], 'Hz')}, swing median "
                      f"{si(phases['f0_swing_Hz'], 'Hz')})")
        text = (f"{row['label']}: squeaks with {pitch}; its f0 (5–95 %: "
                f"{si_range(row['p5_Hz'], row['p95_Hz'], 'Hz')}) is {invivo} the in-vivo range "
                f"400–7500 Hz and {sim} the dry ISO 14242-1 simulator range 2–8 kHz.")
        for label, c in row["recordings"].items():
            if np.isfinite(c["median_ratio"]):
                text += (f" Against {label} (median {si(recs[label]['median_Hz'], 'Hz')}): median "
                         f"ratio {c['median_ratio']:.3f}, distribution overlap {c['overlap']:.2f}.")
            else:
                text += f" {label} has no squeak to compare with."
        out.append(text)
    for label, r in recs.items():
        if not r["frames"]:
            out.append(f"{label}: silent (no sustained tone in the recording).")
    return out


SETTING_COLORS = {"in vivo": "tab:green", "hip simulator": "tab:orange", "model": "tab:gray"}


def _violin(ax, values, y: float, color, alpha: float) -> None:
    parts = ax.violinplot([values], positions=[y], orientation="horizontal", widths=0.8, showmedians=True)
    for body in parts["bodies"]:
        body.set_facecolor(color)
        body.set_edgecolor(color)
        body.set_alpha(alpha)
    for key in ("cbars", "cmins", "cmaxes", "cmedians"):
        parts[key].set_color(color)


def _rows(s: F0Set) -> list[tuple[str, np.ndarray, float]]:
    """A run's f0 per gait phase (its squeak is bimodal); a recording's as a whole."""
    if s.stance is None:
        return [("", s.f0_Hz, 0.6)]
    return [(f", {name}", s.f0_Hz[mask], alpha) for name, mask, alpha in
            (("stance", s.stance, 0.7), ("swing", ~s.stance, 0.35))]


def figure(sets: list[F0Set], table: dict):
    """Published values (bars, single values as diamonds, colored by setting) beside the f0
    distribution of each run per gait phase and of each recording (one color each, the same
    in every panel); the f0 tracks of runs (over the gait) and of recordings (over the
    recording) on their own time axes."""
    from matplotlib.lines import Line2D

    colors = colormap("tab10")
    palette = [colors(i) for i in (0, 3, 4, 5, 6, 8, 9)]      # none of the settings' hues
    own = {s.label: palette[i % len(palette)] for i, s in enumerate(sets)}
    kinds = [k for k in ("run", "recording") if any(s.kind == k for s in sets)]
    n_rows = len(MEASURED_SQUEAKS) + sum(len(_rows(s)) for s in sets)
    fig = figure_(figsize=(15, 0.42 * n_rows + 3), layout="constrained")
    grid = fig.add_gridspec(len(kinds), 2, width_ratios=[2.2, 1.5])
    ax = fig.add_subplot(grid[:, 0])
    labels = []
    y = 0
    for m in MEASURED_SQUEAKS:
        color = SETTING_COLORS[m.setting]
        if m.low_Hz == m.high_Hz:
            ax.plot(m.low_Hz, y, "D", color=color, ms=7)
        else:
            ax.plot([m.low_Hz, m.high_Hz], [y, y], lw=7, color=color, alpha=0.7, solid_capstyle="butt")
        labels.append(f"{m.setting}: {m.condition}" + (f" ({m.head_diameter_mm:g} mm)" if m.head_diameter_mm else ""))
        y += 1
    for s in sets:
        for suffix, values, alpha in _rows(s):
            if values.size:
                _violin(ax, values, y, own[s.label], alpha)
            note = " (no tone)" if not values.size else " (ringing, not a squeak)" if not s.squeaks else ""
            labels.append(f"{s.kind}: {s.label}{suffix}{note}")
            y += 1
    ax.set_yticks(range(len(labels)), labels)
    log_axis(ax, "x")
    ax.set_xlim(*RANGE_HZ)
    ax.set_xlabel("squeak fundamental frequency (Hz)")
    ax.set_title("Published ranges and values against predicted (per gait phase) and recorded f0")
    ax.invert_yaxis()
    ax.legend(handles=[Line2D([], [], color=c, lw=6, label=k) for k, c in SETTING_COLORS.items()]
              + [Line2D([], [], color="k", marker="D", lw=0, label="single published value")],
              loc="upper left", bbox_to_anchor=(0.005, 0.93), fontsize=8, frameon=True, framealpha=0.9,
              edgecolor="none",
              title="published", title_fontsize=8)      # in the empty low-frequency corner, beside the published rows
    for row, kind in enumerate(kinds):
        tracks = fig.add_subplot(grid[row, 1])
        for s in (s for s in sets if s.kind == kind and s.f0_Hz.size):
            tracks.plot(s.time_s, s.f0_Hz / 1e3, ".", ms=2.5, color=own[s.label], label=s.label)
        tracks.set_xlabel("time in the gait cycle (s)" if kind == "run" else "time in the recording (s)")
        tracks.set_ylabel("f0 (kHz)")
        top = max((float(np.nanmax(s.f0_Hz)) for s in sets if s.kind == kind and s.f0_Hz.size), default=1e3)
        tracks.set_ylim(0, 1.12 * top / 1e3)            # a steady tone stays off the frame
        tracks.set_title(f"f0 over time, {kind}s (sounding frames)")
        if tracks.lines:
            tracks.legend(loc="lower right", fontsize=8, frameon=True, framealpha=0.9, edgecolor="none", markerscale=4)
    return fig


def write_comparison(sets: list[F0Set], out: Path, overwrite: bool = False) -> Path:
    table = compare(sets)
    words = sentences(table)

    def fill(folder: Path):
        write_png(lambda: figure(sets, table), folder / "compare.png")
        (folder / "compare.json").write_text(files.to_json({**table, "sentences": words}))
        md = ["# Squeak frequencies: predicted, recorded, published", "", *[f"- {w}" for w in words], "",
              "| kind | label | verdict (a recording: sounding or silent) | sounding frames | median f0 (Hz) | "
              "5–95 % (Hz) | note |",
              "|---|---|---|---|---|---|---|"]
        for r in table["rows"]:
            verdict = ({True: "squeaks", False: "does not squeak"} if r["kind"] == "run"
                       else {True: "sounding", False: "silent"})[bool(r["squeaks"])]
            md.append(f"| {r['kind']} | {r['label']} | {verdict} | {r['frames']} | "
                      f"{r['median_Hz']:.0f} | {r['p5_Hz']:.0f}–{r['p95_Hz']:.0f} | {r['note']} |")
        md += ["", "## Published values", "", "| setting | condition | head (mm) | f0 (Hz) | source |",
               "|---|---|---|---|---|"]
        for m in MEASURED_SQUEAKS:
            f = f"{m.low_Hz:.0f}" if m.low_Hz == m.high_Hz else f"{m.low_Hz:.0f}–{m.high_Hz:.0f}"
            md.append(f"| {m.setting} | {m.condition} | {m.head_diameter_mm or '—'} | {f} | {m.source} |")
        md += ["", f"Overlap: {table['method']['overlap']}. Inside: {table['method']['inside']}.", "",
               "![comparison](compare.png)"]
        (folder / "compare.md").write_text("\n".join(md) + "\n")

    return files.write_folder(out, fill, overwrite=overwrite)
