"""``squeaklab structure``: a structure's config in, its free modes with the head on (out of the
cup), and the folder ``report.structure_report`` writes of them."""
from __future__ import annotations

from pathlib import Path

from ..base import files
from ..base.errors import SqueaklabError
from ..inputs.setup import prepare
from ..inputs.structure import free_modes
from ..report.structure_report import structure_lines, write_structure_folder

STRUCTURE_STAGES = ("structure", "free modes", "files")


def structure_report(source=None, *, overrides=None, out, overwrite: bool = False, progress=None):
    """``squeaklab structure``: the folder ``out`` (``report.structure_report.write_structure_folder``);
    ``progress(done, total, stage)`` after each stage. Returns (folder, summary lines)."""
    def stage(done: int) -> None:
        if progress is not None:
            progress(done, len(STRUCTURE_STAGES), STRUCTURE_STAGES[min(done, len(STRUCTURE_STAGES) - 1)])

    stage(0)
    setup = prepare(source, overrides)
    if setup.body.kind != "structure":
        raise SqueaklabError(f"stem.model = {setup.config.stem.model!r}: squeaklab structure describes a "
                             f"structure (stem.model = beam or matrices)")
    files.check_output(out, overwrite=overwrite, folder=True,
                       inputs=[p for p in (source if isinstance(source, (str, Path)) else None,) if p is not None])
    reduction = setup.reduction          # the structure read and reduced
    stage(1)
    modes = free_modes(reduction.model, reduction.head_mass_kg)
    stage(2)
    path, summary = write_structure_folder(out, setup, modes, overwrite)
    stage(len(STRUCTURE_STAGES))
    return path, structure_lines(setup, modes, summary)
