"""``squeaklab compare``: runs and recordings in, their f0 sets compared, and the folder
``report.compare_report`` writes of it."""
from __future__ import annotations

from pathlib import Path

from ..analysis.compare import check_window, compare, f0_of_recording, f0_of_run
from ..base import files
from ..base.errors import SqueaklabError, name
from ..report.compare_report import sentences, write_comparison


def compare_files(run_paths: list, recording_paths: list, out, *, channel: int | None = None,
                  start_s: float | None = None, end_s: float | None = None,
                  overwrite: bool = False) -> tuple[Path, list[str]]:
    """Load the runs and recordings, compare them and write the folder ``out``; returns
    (folder, the comparison in sentences)."""
    from ..sound.recordings import read_recording
    from ..simulation.result import load_result

    if not run_paths and not recording_paths:
        raise SqueaklabError(f"compare: give at least one run ({name('run_paths')}) or recording "
                             f"({name('recording_paths')})")
    check_window(start_s, end_s)
    for param, paths, what in (("run_paths", run_paths, "a result file"),
                               ("recording_paths", recording_paths, "an audio file")):
        for path in paths:                   # all of them before the first is loaded
            files.check_input(path, param, what)
    files.check_output(out, overwrite=overwrite, folder=True, inputs=[*run_paths, *recording_paths])
    sets = [f0_of_run(load_result(p), Path(p).stem) for p in run_paths]
    sets += [f0_of_recording(read_recording(p, channel), Path(p).name, start_s, end_s)
             for p in recording_paths]
    path = write_comparison(sets, out, overwrite)
    return path, sentences(compare(sets))
