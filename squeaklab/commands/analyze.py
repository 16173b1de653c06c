"""``squeaklab analyze``: a result file or a recording in, its analysis, and the report folder
``report.run_report`` writes of it."""
from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from ..base import files
from ..base.errors import SqueaklabError, name
from ..report.run_report import ReportOptions, summary_line, write_recording_report, write_run_report


def analyze_run_report(run, out, at_s: list[float] | None = None, overwrite: bool = False,
                       source: str = "", progress=None, body: str = "head",
                       options: ReportOptions | None = None) -> Path:
    """Analyze a Result (the vibration of ``body``: 'head', or 'stem' with a compliant stem)
    and write its report folder ``out`` (``options``: ``ReportOptions``)."""
    from ..analysis.run_analysis import analyze_run

    files.check_output(out, overwrite=overwrite, folder=True)
    a = analyze_run(run, at_s, body=body, progress=None if progress is None else
                    (lambda done, total, stage: progress(done, 2 * total, stage)))
    drawing = None if progress is None else (lambda done, total, stage: progress(total + done, 2 * total, stage))
    return write_run_report(a, Path(out), source, overwrite, drawing, options or ReportOptions())


def analyze_audio_report(recording, out, at_s: list[float] | None = None, overwrite: bool = False,
                         progress=None, voicing_db: float | None = None,
                         options: ReportOptions | None = None) -> Path:
    """Analyze a recorded squeak (``analysis.recording.analyze_recording``) and write its report
    folder ``out``."""
    from ..analysis.recording import analyze_recording

    files.check_output(out, overwrite=overwrite, folder=True)
    return write_recording_report(analyze_recording(recording, at_s, voicing_db), Path(out), overwrite, progress,
                                  options or ReportOptions())


def source_kind(source: str | Path) -> str:
    """'result' or 'audio', or a one-line error for anything else."""
    source = Path(source)
    if not source.is_file():
        raise SqueaklabError(f"{str(source)!r}: no such file")
    with source.open("rb") as fh:
        head = fh.read(4)
    if not head:
        raise SqueaklabError(f"{str(source)!r}: is empty")
    if head.startswith(b"PK") or source.suffix == ".npz":
        return "result"
    from ..sound.recordings import is_audio

    if is_audio(source):
        return "audio"
    raise SqueaklabError(f"{str(source)!r}: neither a squeaklab result (.npz) nor an audio file "
                         "(WAV, FLAC, OGG)")


def analyze_source(source: str | Path, out: str | Path | None = None, *, at_s=None,
                   channel: int | None = None, overwrite: bool = False, progress=None,
                   voicing_db: float | None = None, body: str = "head", figures: bool = True,
                   on_answer: Callable[[Path, str], None] | None = None):
    """Report on a result file or a recording; returns (report folder, one-line summary).
    The folder defaults to ``<source>-report`` beside the source. ``voicing_db`` (recordings
    only) is how far a frame's strongest harmonic must stand above its local floor; ``body``
    (results only) which body's vibration is analyzed; ``figures`` False leaves the figures out;
    ``on_answer(folder, line)`` is called with the folder the report will be and the one-line
    summary as soon as summary.json and report.md are written, before the figures are drawn."""
    source = Path(source)
    suffix = "" if body == "head" else f"-{body}"          # a stem's report beside the head's, not over it
    out = Path(files.require_name(out)) if out is not None else source.with_name(f"{source.stem}{suffix}-report")
    kind = source_kind(source)
    if body != "head" and kind != "result":
        raise SqueaklabError(f"{name('body')} = {body!r}: applies to simulation results; a recording is one signal")
    if voicing_db is not None and kind == "result":
        raise SqueaklabError(f"{name('voicing_db')}: applies to recordings; a run is judged at 20 dB (a "
                             "simulation has no noise floor to set it against)")
    files.check_output(out, overwrite=overwrite, folder=True, inputs=[source])

    answer = []                          # the line, made once from the summary as it is written

    def answered(summary: dict) -> None:
        line = summary_line(summary)
        answer.append(f"{body} vibration: {line}" if body != "head" else line)
        if on_answer is not None:
            on_answer(out, answer[0])

    options = ReportOptions(figures, answered)
    if kind == "result":
        from ..simulation.result import load_result

        path = analyze_run_report(load_result(source), out, at_s, overwrite, str(source), progress, body, options)
    else:
        from ..sound.recordings import read_recording

        path = analyze_audio_report(read_recording(source, channel), out, at_s, overwrite, progress, voicing_db,
                                    options)
    return path, answer[0]
