"""``squeaklab simulate``: a run's result file and, on request, its listening WAV.

Everything that can be refused is checked before the compiled core starts (the config and
its gait file, the output names, whether the run is long enough to listen to), so a bad
input costs no compile and writes nothing.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from ..base import files
from ..base.errors import IntegrationError, SqueaklabError, name
from ..inputs.bodies import stem_label
from ..inputs.setup import prepare
from ..simulation.driver import simulate
from ..simulation.result import Result
from ..sound.listening import Listening, check_listenable, check_wav_target, default_wav_path, write_listening

DEFAULT_RUN = "squeaklab-run.npz"


@dataclass
class SimulationFiles:
    """What ``simulate_files`` wrote: the result file, the run, and its listening WAV (if asked)."""
    path: Path
    result: Result
    listening: Listening | None = None
    wav_path: Path | None = None
    sidecar_path: Path | None = None

    def line(self) -> str:
        """The run in one line: what was written, the work it took and what the head did."""
        md, run = self.result.metadata, self.result
        first = md["impact_velocity_m_s"]["first_onset_m_s"]
        return (f"wrote {self.path}: {md['duration_s']:.3f} s at {md['sample_rate_Hz']:.0f} Hz, "
                f"{stem_label(run.config)}, {md['solver_method']}: "
                f"{md['accepted_steps']:,} steps ({md['rejected_steps']:,} rejected) in "
                f"{md['wall_time_s']:.2f} s; max penetration {1e6 * run.penetration_m.max():.3f} µm, "
                f"peak normal force {run.normal_force_N.max():.0f} N (first impacts included)"
                + (f", first impact δ̇⁻ {first:.3f} m/s" if first is not None else ""))


def simulate_files(source=None, overrides=None, out=None, *, overwrite: bool = False, wav: bool = False,
                   progress=None) -> SimulationFiles:
    """Simulate the config ``source`` (a TOML path, a dict, a Config or a Setup) with
    ``overrides`` and save the result to ``out`` (default ``squeaklab-run.npz``; a folder gets
    that name inside); with ``wav``, also its listening WAV in ``audio_out/``.

    A run that fails part-way is saved all the same (``complete: false``) and the
    ``IntegrationError`` says where; a WAV that cannot be made leaves the result written."""
    setup = prepare(source, overrides)
    cfg = setup.config
    gait = setup.gait                       # a bad gait file is refused before any compile
    path = files.output_path(out, DEFAULT_RUN)
    inputs = [p for p in (source if isinstance(source, (str, Path)) else None, cfg.gait.file or None) if p]
    files.check_output(path, overwrite=overwrite, inputs=inputs, suffixes=(".npz",))
    if wav:
        try:
            check_wav_target(default_wav_path(path), overwrite, inputs)
            check_listenable(cfg.gait.cycles * gait.period_s)
        except SqueaklabError as exc:
            raise SqueaklabError(f"{name('wav=True')}: {exc.template}") from None
    try:
        result = simulate(setup, progress=progress)
    except IntegrationError as exc:
        saved = exc.result.save(path, overwrite=overwrite)
        raise IntegrationError(f"{exc.template}; the samples computed so far are in {saved}", exc.result) from None
    result.save(path, overwrite=overwrite)
    written = SimulationFiles(path, result)
    if wav:
        try:
            written.listening, written.wav_path, written.sidecar_path = write_listening(
                result, path, None, overwrite=overwrite, inputs=inputs)
        except SqueaklabError as exc:
            raise SqueaklabError(f"wrote {path}, but no WAV: {exc.template}") from None
    return written
