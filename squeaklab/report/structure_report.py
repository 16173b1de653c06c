"""``squeaklab structure``: a structure's own modes (the head on it, out of the cup), a figure
of their shapes, and the assembled matrices as a ``matrices`` file to inspect, edit and feed
back in."""
from __future__ import annotations

import csv
import io
import math
from pathlib import Path

import numpy as np

from ..base import files
from ..inputs.structure import FreeModes, Reduction, write_structure
from .style import subplots, write_png

SHAPES_SHOWN = 6                 # elastic modes in the figure
MAX_DOF_ROWS = 60               # a matrices figure lists every DOF up to this many, else the named nodes'
SHAPE_SCALE = 0.25               # the largest displacement drawn as this fraction of the stem's length


def modes_csv(modes: FreeModes) -> str:
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(FreeModes.COLUMNS)
    for row in modes.rows():
        writer.writerow([row[0], row[1], f"{row[2]:.6g}", *("inf" if math.isinf(v) else f"{v:.6g}" for v in row[3:])])
    return buffer.getvalue()


def _summary(setup, modes: FreeModes) -> dict:
    reduction: Reduction = setup.reduction
    model = reduction.model
    elastic = ~modes.rigid
    return {
        "stem": setup.body.label,
        "source": model.source,
        "degrees_of_freedom": model.size,
        "head_mass_kg": reduction.head_mass_kg,
        "total_mass_kg": float(reduction.reduced_mass_kg[0, 0]) if np.count_nonzero(modes.rigid) else None,
        "rigid_body_modes": int(np.count_nonzero(modes.rigid)),
        "free_modes_Hz": [float(f) for f in modes.frequency_Hz[elastic]],
        "head_held_modes_Hz": [float(f) for f in reduction.mode_frequencies_Hz],
        "mode_cutoff_Hz": setup.config.stem.mode_cutoff_Hz,
        "head_held_modes_dropped": reduction.dropped_modes,
        "nodes": {name: list(dofs) for name, dofs in model.nodes().items()},
        "output_node": reduction.output_node,
    }


def _mass_text(masses) -> str:
    return "/".join("∞" if math.isinf(v) else f"{v:.3g}" for v in masses)


def shapes_figure(setup, modes: FreeModes):
    """The first elastic modes: for a built beam its drawing, deformed, in the view (neck plane
    or the plane across it) that shows the mode's motion best; for matrices the size of each
    DOF's motion per mode."""
    model = setup.reduction.model
    elastic = np.flatnonzero(~modes.rigid)[:SHAPES_SHOWN]
    if model.node_positions_m is None:
        return _dof_figure(setup, modes, elastic)
    from ..inputs.parameters import stem_directions

    stem = setup.config.stem
    axis, bending = stem_directions(stem.axis, stem.bending_axis)[:2]
    across = np.cross(axis, bending)
    nodes = model.node_positions_m
    length = float(np.ptp(nodes @ axis)) or 1.0
    columns = 3
    rows = max(1, math.ceil(elastic.size / columns))
    fig, axes = subplots(rows, columns, figsize=(3.4 * columns, 3.9 * rows), squeeze=False)
    for ax in axes.flat[elastic.size:]:
        ax.set_visible(False)
    for ax, k in zip(axes.flat, elastic):
        motion = modes.shapes[model.position_dofs, k]            # (nodes, 3)
        in_plane = np.linalg.norm(motion @ bending)
        out_of_plane = np.linalg.norm(motion @ across)
        side, side_name = (bending, "bending_axis") if in_plane >= out_of_plane else (across, "axis × bending_axis")
        scale = SHAPE_SCALE * length / max(float(np.abs(motion).max()), 1e-300)
        ax.plot(1e3 * nodes @ side, 1e3 * nodes @ axis, color="0.6", lw=3, solid_capstyle="round",
                label="at rest")
        moved = nodes + scale * motion
        ax.plot(1e3 * moved @ side, 1e3 * moved @ axis, "-o", color="tab:red", ms=2.5, lw=1.4, label="mode shape")
        ax.plot(0.0, 0.0, "o", ms=9, mfc="white", mec="k", label="head center at rest")
        femur = modes.shapes[list(model.load_dofs), k] * scale
        middle = nodes[: max(2, nodes.shape[0] // 2)].mean(axis=0)    # drawn beside the shaft it holds
        ax.annotate("", xy=(1e3 * (middle + femur) @ side, 1e3 * (middle + femur) @ axis),
                    xytext=(1e3 * middle @ side, 1e3 * middle @ axis),
                    arrowprops={"arrowstyle": "->", "color": "tab:blue", "lw": 1.4})
        ax.plot(1e3 * middle @ side, 1e3 * middle @ axis, "s", ms=6, color="tab:blue", label="femur body's motion")
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_xlabel(f"along {side_name} (mm)")
        ax.set_ylabel("along stem axis (mm)")
        ax.set_title(f"mode {k + 1}: {modes.frequency_Hz[k]:.0f} Hz\nmass at head x/y/z "
                     f"{_mass_text(modes.effective_mass_kg[k])} kg", fontsize=8)
    handles, labels = axes.flat[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=4, fontsize=8, frameon=False)
    fig.suptitle(f"{setup.body.label}\nfree modes with the head on, out of the cup (displacements "
                 f"exaggerated, all by one scale per mode); the effective mass a mode puts at the head per axis",
                 fontsize=9)
    fig.subplots_adjust(left=0.08, right=0.98, bottom=0.08 + 0.25 / (3.9 * rows), top=1 - 1.15 / (3.9 * rows),
                        hspace=0.55, wspace=0.45)
    return fig


def _dof_figure(setup, modes: FreeModes, elastic: np.ndarray):
    from matplotlib import cm, colors

    model = setup.reduction.model
    labels = {i: str(i) for i in range(model.size)}
    for name, dofs in model.nodes().items():
        for axis_name, dof in zip("xyz", dofs):
            labels[dof] = f"{name} {axis_name} ({dof})"
    # a large model: the named nodes' rows only (a row per DOF of 2000 would be meters tall)
    shown = (np.arange(model.size) if model.size <= MAX_DOF_ROWS
             else np.array(sorted({d for dofs in model.nodes().values() for d in dofs})))
    magnitude = np.abs(modes.shapes[:, elastic])
    magnitude = (magnitude / np.maximum(magnitude.max(axis=0), 1e-300))[shown]
    fig, ax = subplots(1, 1, figsize=(8.0, 0.25 * shown.size + 2.4), layout="constrained")
    norm = colors.Normalize(0.0, 1.0)
    ax.imshow(magnitude, aspect="auto", cmap="viridis", norm=norm, interpolation="nearest")
    ax.set_xticks(range(elastic.size), [f"{k + 1}\n{modes.frequency_Hz[k]:.0f} Hz" for k in elastic], fontsize=7)
    ax.set_yticks(range(shown.size), [labels[int(i)] for i in shown], fontsize=7)
    ax.grid(False)
    ax.set_xlabel("elastic mode (free, head on)")
    which = ("each degree of freedom moves" if shown.size == model.size
             else f"the named nodes' {shown.size} of {model.size} DOFs move")
    ax.set_title(f"{setup.body.label}\nhow much {which} in each free mode "
                 "(head on, out of the cup)", fontsize=9)
    fig.colorbar(cm.ScalarMappable(norm=norm, cmap="viridis"), ax=ax, label="|φ| relative to the mode's largest")
    return fig


def write_structure_folder(out, setup, modes: FreeModes, overwrite: bool = False) -> tuple[Path, dict]:
    """``out/`` with structure_modes.csv (the free modes with the head on, their frequencies and
    effective masses at the head per axis; rigid-body modes marked), structure_modes.png (their
    shapes), structure.npz (the assembled matrices, ``stem.model = "matrices"`` format) and
    structure.json; returns (folder, structure.json's content)."""
    summary = _summary(setup, modes)

    def fill(folder):
        (folder / "structure_modes.csv").write_text(modes_csv(modes))
        (folder / "structure.json").write_text(files.to_json(summary))
        write_structure(setup.reduction.model, folder / "structure.npz")
        write_png(lambda: shapes_figure(setup, modes), folder / "structure_modes.png")

    return files.write_folder(out, fill, overwrite=overwrite), summary


def structure_lines(setup, modes: FreeModes, summary: dict) -> list[str]:
    """The structure and its reduction in two lines, for the terminal."""
    reduction = setup.reduction
    elastic = modes.frequency_Hz[~modes.rigid]
    first = ", ".join(f"{f:.0f}" for f in elastic[:4])
    return [f"{summary['stem']}: {reduction.model.size} degrees of freedom, "
            + (f"{summary['total_mass_kg']:.3g} kg with the {reduction.head_mass_kg * 1e3:.0f} g head, "
               if summary["total_mass_kg"] is not None else "")
            + f"{summary['rigid_body_modes']} rigid-body modes; first free modes {first} Hz",
            f"with the head held: {reduction.modes} modes up to {setup.config.stem.mode_cutoff_Hz:g} Hz kept "
            f"({reduction.dropped_modes} above it left to the static response), lowest "
            + ", ".join(f"{f:.0f}" for f in reduction.mode_frequencies_Hz[:3]) + " Hz"]
