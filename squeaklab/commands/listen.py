"""``squeaklab listen``: a result file in, its listening WAV and sidecar out (``sound.listening``)."""
from __future__ import annotations

from pathlib import Path

from ..sound.listening import write_listening


def listen_to_file(source: str | Path, out: str | Path | None = None, progress=None, **options):
    """``squeaklab listen``: ``write_listening`` of the result file ``source`` (``options`` as
    there; ``progress(done, total, stage)`` once the run is read and once written). Returns
    (Listening, wav path, sidecar path)."""
    from ..simulation.result import load_result

    run = load_result(source)
    if progress is not None:
        progress(1, 2, "run read; the listening signal")
    written = write_listening(run, source, out, **options)
    if progress is not None:
        progress(2, 2, "written")
    return written
