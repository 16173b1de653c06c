"""Predicted squeak frequencies beside measured ones: ``squeaklab compare``.

For each run: the distribution of f0 over its sounding frames (the squeak verdict's), and
whether it falls inside each measured range. For each recording: its f0 track. Between a
run and a recording: the ratio of median f0 and the overlap of their f0 distributions
(overlapping coefficient of histograms on a logarithmic frequency axis, 1/12-octave bins:
1 = identical, 0 = disjoint).
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..base.errors import SqueaklabError, name
from .literature import MEASURED_SQUEAKS, Measurement

BINS_PER_OCTAVE = 12
RANGE_HZ = (100.0, 20000.0)


@dataclass
class F0Set:
    """The f0 values of one run or recording, with where they came from."""
    label: str
    kind: str                         # "run" or "recording"
    time_s: np.ndarray                # frame times of the values
    f0_Hz: np.ndarray                 # sounding (run) or voiced (recording) frames only
    squeaks: bool
    note: str = ""
    summary: object = None            # the SqueakSummary behind it (per-phase numbers)

    @property
    def median_Hz(self) -> float:
        return float(np.median(self.f0_Hz)) if self.f0_Hz.size else float("nan")


def _sounding(sq, label: str, kind: str, note: str = "") -> F0Set:
    keep = sq.verdict.sounding
    return F0Set(label, kind, sq.track.time_s[keep], sq.track.f0_Hz[keep], sq.summary.squeaks, note,
                 sq.summary)


def f0_of_run(run, label: str) -> F0Set:
    from .squeak import analyse_run_squeak

    return _sounding(analyse_run_squeak(run), label, "run")


def f0_of_recording(recording, label: str, start_s: float | None = None,
                    end_s: float | None = None) -> F0Set:
    from .squeak import analyse_squeak

    fs = recording.sample_rate_Hz
    duration = recording.signal.size / fs
    start = 0.0 if start_s is None else start_s
    end = duration if end_s is None else end_s
    if not 0.0 <= start < duration:
        raise SqueaklabError(f"{name('start_s')} {start_s!r}: outside the recording (0 to {duration:.4g} s)")
    if not start < end <= duration:
        raise SqueaklabError(f"{name('end_s')} {end_s!r}: must be after the start and within the "
                             f"recording ({start:.4g} to {duration:.4g} s)")
    piece = recording.signal[int(round(start * fs)):int(round(end * fs))]
    note = (f"{100 * recording.clipped_fraction:.3g} % of samples clipped"
            if recording.clipped_fraction else "")
    return _sounding(analyse_squeak(piece, fs, "FS", t0=start), label, "recording", note)


def histogram(f0_Hz: np.ndarray) -> np.ndarray:
    edges = np.geomspace(*RANGE_HZ, int(np.log2(RANGE_HZ[1] / RANGE_HZ[0]) * BINS_PER_OCTAVE) + 1)
    counts, _ = np.histogram(f0_Hz, edges)
    total = counts.sum()
    return counts / total if total else counts.astype(float)


def overlap(a: np.ndarray, b: np.ndarray) -> float:
    """Overlapping coefficient of two f0 distributions (1/12-octave bins), 0..1."""
    if a.size == 0 or b.size == 0:
        return float("nan")
    return float(np.minimum(histogram(a), histogram(b)).sum())


def fraction_inside(f0_Hz: np.ndarray, m: Measurement, tolerance: float = 0.05) -> float:
    """Share of f0 values inside a measured range (a single value counts as +-5 %)."""
    if f0_Hz.size == 0:
        return float("nan")
    lo, hi = (m.low_Hz * (1 - tolerance), m.high_Hz * (1 + tolerance)) if m.low_Hz == m.high_Hz \
        else (m.low_Hz, m.high_Hz)
    return float(np.mean((f0_Hz >= lo) & (f0_Hz <= hi)))


def _words_inside(share: float) -> str:
    if not np.isfinite(share):
        return "no squeak to compare"
    if share >= 0.95:
        return "inside"
    if share <= 0.05:
        return "outside"
    return f"partly inside ({100 * share:.0f} %)"


def compare(sets: list[F0Set]) -> dict:
    """The comparison table: per prediction against each measurement and each recording."""
    if not sets:
        raise SqueaklabError("compare: give at least one run or recording")
    runs = [s for s in sets if s.kind == "run"]
    recordings = [s for s in sets if s.kind == "recording"]
    rows = []
    for s in sets:
        f = s.f0_Hz
        row = {"label": s.label, "kind": s.kind, "squeaks": s.squeaks, "frames": int(f.size),
               "median_Hz": s.median_Hz,
               "p5_Hz": float(np.percentile(f, 5)) if f.size else float("nan"),
               "p95_Hz": float(np.percentile(f, 95)) if f.size else float("nan"),
               "note": s.note,
               "phases": s.summary.row() if s.summary is not None else {}}
        if s.kind == "run":
            row["literature"] = {m.key: {"fraction_inside": fraction_inside(f, m),
                                         "verdict": _words_inside(fraction_inside(f, m))}
                                 for m in MEASURED_SQUEAKS}
            row["recordings"] = {r.label: {"median_ratio": s.median_Hz / r.median_Hz
                                           if r.f0_Hz.size and f.size else float("nan"),
                                           "overlap": overlap(f, r.f0_Hz)} for r in recordings}
        rows.append(row)
    return {"rows": rows, "literature": [m.__dict__ for m in MEASURED_SQUEAKS],
            "method": {"overlap": f"overlapping coefficient of f0 histograms, 1/{BINS_PER_OCTAVE}-octave bins",
                       "inside": "share of sounding f0 frames inside the range (single values ±5 %)"},
            "runs": len(runs), "recordings": len(recordings)}


def sentences(table: dict) -> list[str]:
    from ..report.document import si, si_range

    out = []
    recs = {r["label"]: r for r in table["rows"] if r["kind"] == "recording"}
    for row in table["rows"]:
        if row["kind"] != "run":
            continue
        if not row["frames"]:
            out.append(f"{row['label']}: does not squeak (no sounding frames); nothing to compare.")
            continue
        invivo = row["literature"]["walter-in-vivo"]["verdict"]
        sim = row["literature"]["odwyer-iso14242-1"]["verdict"]
        phases = row["phases"]
        pitch = f"dominant f0 {si(phases.get('f0_dominant_Hz'), 'Hz')}"
        if "f0_stance_Hz" in phases:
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
            out.append(f"{label}: no squeak found in the recording.")
    return out


SETTING_COLOURS = {"in vivo": "tab:green", "hip simulator": "tab:orange", "model": "tab:gray"}


def figure(sets: list[F0Set], table: dict):
    """Published values (bars, single values as diamonds, coloured by setting) beside the f0
    distribution of each run and recording (one colour each, the same in both panels)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D

    colours = plt.get_cmap("tab10")
    palette = [colours(i) for i in (0, 3, 4, 5, 6, 8, 9)]      # none of the settings' hues
    own = {s.label: palette[i % len(palette)] for i, s in enumerate(sets)}
    fig, (ax, tracks) = plt.subplots(1, 2, figsize=(15, 0.42 * (len(MEASURED_SQUEAKS) + len(sets)) + 3),
                                     gridspec_kw={"width_ratios": [2.2, 1.5]}, layout="constrained")
    labels = []
    y = 0
    for m in MEASURED_SQUEAKS:
        colour = SETTING_COLOURS[m.setting]
        if m.low_Hz == m.high_Hz:
            ax.plot(m.low_Hz, y, "D", color=colour, ms=7)
        else:
            ax.plot([m.low_Hz, m.high_Hz], [y, y], lw=7, color=colour, alpha=0.7, solid_capstyle="butt")
        labels.append(f"{m.setting}: {m.condition}" + (f" ({m.head_diameter_mm:g} mm)" if m.head_diameter_mm else ""))
        y += 1
    for s in sets:
        colour = own[s.label]
        if s.f0_Hz.size:
            parts = ax.violinplot([s.f0_Hz], positions=[y], orientation="horizontal", widths=0.8,
                                  showmedians=True)
            for body in parts["bodies"]:
                body.set_facecolor(colour)
                body.set_edgecolor(colour)
                body.set_alpha(0.6)
            for key in ("cbars", "cmins", "cmaxes", "cmedians"):
                parts[key].set_color(colour)
            tracks.plot(s.time_s, s.f0_Hz / 1e3, ".", ms=2.5, color=colour, label=s.label)
        labels.append(f"{s.kind}: {s.label}" + ("" if s.f0_Hz.size else " (no squeak)"))
        y += 1
    ax.set_yticks(range(len(labels)), labels)
    from ..report.run_figures import log_axis

    log_axis(ax, "x")
    ax.set_xlim(*RANGE_HZ)
    ax.set_xlabel("squeak fundamental frequency (Hz)")
    ax.set_title("Published ranges and values against predicted and recorded f0 (sounding frames)")
    ax.invert_yaxis()
    ax.legend(handles=[Line2D([], [], color=c, lw=6, label=k) for k, c in SETTING_COLOURS.items()]
              + [Line2D([], [], color="k", marker="D", lw=0, label="single published value")],
              loc="lower left", bbox_to_anchor=(0.0, 1.06), ncol=4, frameon=False, borderaxespad=0.0)
    tracks.set_xlabel("time (s)")
    tracks.set_ylabel("f0 (kHz)")
    tracks.set_ylim(bottom=0)
    tracks.set_title("f0 over time (sounding frames)")
    if any(s.f0_Hz.size for s in sets):
        tracks.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False, markerscale=4)
    return fig


def write_comparison(sets: list[F0Set], out: Path, overwrite: bool = False) -> Path:
    from ..base import files

    table = compare(sets)
    words = sentences(table)

    def fill(folder: Path):
        import matplotlib.pyplot as plt

        fig = figure(sets, table)
        fig.savefig(folder / "compare.png")
        plt.close(fig)
        (folder / "compare.json").write_text(files.to_json({**table, "sentences": words}))
        md = ["# Squeak frequencies: predicted, recorded, published", "", *[f"- {w}" for w in words], "",
              "| kind | label | squeaks | sounding frames | median f0 (Hz) | 5–95 % (Hz) | note |",
              "|---|---|---|---|---|---|---|"]
        for r in table["rows"]:
            md.append(f"| {r['kind']} | {r['label']} | {'yes' if r['squeaks'] else 'no'} | {r['frames']} | "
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


def compare_files(run_paths: list, recording_paths: list, out, *, channel: int | None = None,
                  start_s: float | None = None, end_s: float | None = None,
                  overwrite: bool = False) -> tuple[Path, list[str]]:
    """Load the runs and recordings, compare them and write the folder ``out``; returns
    (folder, the comparison in sentences)."""
    from ..base import files
    from ..sound.recordings import read_recording
    from ..simulation.result import load_result

    if not run_paths and not recording_paths:
        raise SqueaklabError(f"compare: give at least one run ({name('run_paths')}) or recording "
                             f"({name('recording_paths')})")
    files.check_output(out, overwrite=overwrite, folder=True, inputs=[*run_paths, *recording_paths])
    sets = [f0_of_run(load_result(p), Path(p).stem) for p in run_paths]
    sets += [f0_of_recording(read_recording(p, channel), Path(p).name, start_s, end_s)
             for p in recording_paths]
    path = write_comparison(sets, out, overwrite)
    return path, sentences(compare(sets))
