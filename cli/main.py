"""``squeaklab`` commands. Heavy imports happen inside the commands so --help is instant."""
from __future__ import annotations

import sys
from pathlib import Path
from typing import List, Optional

import typer

app = typer.Typer(add_completion=False, no_args_is_help=True,
                  help="Simulate, analyse and listen to ceramic-on-ceramic hip squeak.")

DEFAULT_RUN = Path("squeaklab-run.npz")


def _fail(message: str, code: int = 2) -> None:
    typer.echo(f"error: {message}", err=True)
    raise typer.Exit(code)


@app.command("config")
def config_command() -> None:
    """Print the complete default config, commented, ready to copy and edit."""
    from squeaklab.config import default_config_toml

    typer.echo(default_config_toml(), nl=False)


@app.command("simulate")
def simulate_command(
    config: Optional[Path] = typer.Option(None, "--config", "-c", help="TOML config file."),
    set_: List[str] = typer.Option([], "--set", "-s", metavar="SECTION.KEY=VALUE",
                                   help="Override one config value (repeatable)."),
    out: Path = typer.Option(DEFAULT_RUN, "--out", "-o", help="Result file (.npz) to write."),
    overwrite: bool = typer.Option(False, "--overwrite", help="Replace an existing --out."),
    quiet: bool = typer.Option(False, "--quiet", "-q", help="No progress or summary."),
    wav: bool = typer.Option(False, "--wav", help="Also write the listening WAV into audio_out/."),
) -> None:
    """Integrate the head-in-cup model over the configured gait cycles."""
    from squeaklab.config import resolve_config
    from squeaklab.errors import IntegrationError, SqueaklabError
    from squeaklab.gait import gait_from_config
    from squeaklab.results import check_output_path

    from .progress import ProgressLine

    try:
        cfg = resolve_config(config, set_)
        gait = gait_from_config(cfg["gait"])    # a bad gait file fails before any compile
        check_output_path(out, overwrite)
        if wav:
            from squeaklab.listen import check_wav_target, default_wav_path

            check_wav_target(default_wav_path(out), overwrite)
    except SqueaklabError as exc:
        _fail(str(exc))

    from squeaklab.simulation import simulate

    progress = None if quiet else ProgressLine("simulate")
    try:
        result = simulate(cfg, gait=gait, progress=progress)
    except IntegrationError as exc:
        path = exc.result.save(out, overwrite=overwrite)
        typer.echo(f"error: {exc}; the samples computed so far are in {path}", err=True)
        raise typer.Exit(1)
    except SqueaklabError as exc:
        _fail(str(exc))
    path = result.save(out, overwrite=overwrite)
    if not quiet:
        md = result.metadata
        pen = result.penetration_m
        typer.echo(
            f"wrote {path}: {md['duration_s']:.3f} s at {md['sample_rate_Hz']:.0f} Hz, "
            f"{md['accepted_steps']:,} steps ({md['rejected_steps']:,} rejected) in "
            f"{md['wall_time_s']:.2f} s; max penetration {1e6 * pen.max():.3f} um, "
            f"max normal force {result.normal_force_N.max():.0f} N, first impact "
            f"delta-dot(-) {max(md['impact_velocity_m_s']['values_in_use']):.3f} m/s")
    if wav:
        _write_listening(result, path, None, overwrite=overwrite, quiet=quiet)


def _write_listening(run, source: Path, out: Optional[Path], *, axis="principal", repeat=1,
                     rate=48_000, gain=None, subtype="PCM_24", overwrite=False, quiet=False) -> None:
    from squeaklab.errors import SqueaklabError
    from squeaklab.listen import default_wav_path, listening_signal, write_wav

    try:
        target = out or default_wav_path(source)
        listening = listening_signal(run, axis=axis, repeat=repeat, rate=rate,
                                     gain_m_s2_per_full_scale=gain, source=str(source))
        wav_path, sidecar = write_wav(listening, target, subtype=subtype, overwrite=overwrite)
    except SqueaklabError as exc:
        _fail(str(exc))
    if listening.clipped_samples:
        typer.echo(f"warning: {listening.clipped_samples} samples clipped at the fixed gain "
                   f"{listening.gain_m_s2_per_full_scale:g} m/s² per full scale", err=True)
    if not quiet:
        seconds = listening.samples.size / listening.sample_rate_Hz
        typer.echo(f"wrote {wav_path} ({seconds:.2f} s, {listening.sample_rate_Hz} Hz, {subtype}; "
                   f"full scale = {listening.gain_m_s2_per_full_scale:.4g} m/s²) and {sidecar.name}")


@app.command("listen")
def listen_command(
    run_path: Path = typer.Argument(..., metavar="RUN.npz", help="A squeaklab result."),
    out: Optional[Path] = typer.Option(None, "--out", "-o", help="WAV file (default: audio_out/<run>.wav)."),
    repeat: int = typer.Option(1, "--repeat", help="Play the run this many times back to back."),
    axis: str = typer.Option("principal", "--axis", help="x, y, z or principal (largest vibration)."),
    rate: int = typer.Option(48_000, "--rate", help="48000 or 44100 Hz."),
    gain: Optional[float] = typer.Option(None, "--gain", help="Fixed scale, m/s² per full scale "
                                         "(default: peak at -1 dBFS)."),
    pcm16: bool = typer.Option(False, "--pcm16", help="16-bit with TPDF dither (default 24-bit)."),
    overwrite: bool = typer.Option(False, "--overwrite", help="Replace an existing WAV."),
) -> None:
    """Write a WAV of the head vibration (and a JSON sidecar with the scale) to listen to."""
    from squeaklab.errors import SqueaklabError
    from squeaklab.results import load_result

    try:
        run = load_result(run_path)
    except SqueaklabError as exc:
        _fail(str(exc))
    _write_listening(run, run_path, out, axis=axis, repeat=repeat, rate=rate, gain=gain,
                     subtype="PCM_16" if pcm16 else "PCM_24", overwrite=overwrite)


@app.command("analyze")
def analyze_command(
    source: Path = typer.Argument(..., help="A squeaklab result (.npz) or a recording (WAV/FLAC/OGG)."),
    out: Optional[Path] = typer.Option(None, "--out", "-o",
                                       help="Report folder (default: <source>-report next to it)."),
    at: List[float] = typer.Option([], "--at", help="Time (s) for zooms and harmonics (repeatable)."),
    channel: Optional[int] = typer.Option(None, "--channel", help="Audio channel (0-based); default: mix."),
    overwrite: bool = typer.Option(False, "--overwrite", help="Replace an existing report folder."),
) -> None:
    """Report on a simulation or a recorded squeak: report.md, report.html, figures/, summary.json."""
    from squeaklab.errors import SqueaklabError

    out = out or source.with_name(f"{source.stem}-report")
    try:
        kind = _source_kind(source)
        if kind == "result":
            from squeaklab.report import analyze_run_report
            from squeaklab.results import load_result

            run = load_result(source)
            path = analyze_run_report(run, out, at, overwrite, source=str(source))
        else:
            from squeaklab.audio import read_recording
            from squeaklab.report import analyze_audio_report

            path = analyze_audio_report(read_recording(source, channel), out, at, overwrite)
    except SqueaklabError as exc:
        _fail(str(exc))
    import json

    squeak = json.loads((path / "summary.json").read_text())["squeak"]
    median = squeak["fundamental_median_Hz"]
    typer.echo(f"wrote {path}/ (report.html, report.md, summary.json, figures/): squeaks "
               f"{'yes' if squeak['squeaks'] else 'no'}"
               + (f", fundamental median {median:.0f} Hz" if median else ""))


@app.command("compare")
def compare_command(
    runs: List[Path] = typer.Argument(None, metavar="[RUN.npz ...]", help="squeaklab results."),
    recording: List[Path] = typer.Option([], "--recording", "-r", help="A recorded squeak (repeatable)."),
    channel: Optional[int] = typer.Option(None, "--channel", help="Recording channel (0-based); default: mix."),
    start: Optional[float] = typer.Option(None, "--start", help="Start of the squeak in the recordings, s."),
    end: Optional[float] = typer.Option(None, "--end", help="End of the squeak in the recordings, s."),
    out: Path = typer.Option(Path("squeaklab-compare"), "--out", "-o", help="Output folder."),
    overwrite: bool = typer.Option(False, "--overwrite", help="Replace an existing output folder."),
) -> None:
    """Predicted squeak f0 of runs beside recordings and published measurements."""
    from squeaklab.compare import compare, f0_of_recording, f0_of_run, sentences, write_comparison
    from squeaklab.errors import SqueaklabError
    from squeaklab.report import check_report_dir

    try:
        if not runs and not recording:
            raise SqueaklabError("compare: give at least one run (RUN.npz) or --recording FILE")
        check_report_dir(out, overwrite)
        from squeaklab.audio import read_recording
        from squeaklab.results import load_result

        sets = [f0_of_run(load_result(p), p.stem) for p in runs or []]
        sets += [f0_of_recording(read_recording(p, channel), p.name, start, end) for p in recording]
        path = write_comparison(sets, out, overwrite)
    except SqueaklabError as exc:
        _fail(str(exc))
    for line in sentences(compare(sets)):
        typer.echo(line)
    typer.echo(f"wrote {path}/ (compare.png, compare.md, compare.json)")


def _source_kind(source: Path) -> str:
    """'result' or 'audio', or a one-line error for anything else."""
    from squeaklab.errors import SqueaklabError

    if not source.is_file():
        raise SqueaklabError(f"{str(source)!r}: no such file")
    with source.open("rb") as fh:
        head = fh.read(4)
    if not head:
        raise SqueaklabError(f"{str(source)!r}: is empty")
    if head.startswith(b"PK") or source.suffix == ".npz":
        return "result"
    from squeaklab.audio import is_audio

    if is_audio(source):
        return "audio"
    raise SqueaklabError(f"{str(source)!r}: neither a squeaklab result (.npz) nor an audio file "
                         "(WAV, FLAC, OGG)")


def run() -> None:
    """Console-script entry point: user errors never end in a traceback."""
    try:
        app()
    except KeyboardInterrupt:
        typer.echo("interrupted", err=True)
        sys.exit(130)
