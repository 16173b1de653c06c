"""``squeaklab`` commands (installed as ``squeaklab.cli``).

Each command declares its options, calls one library function and prints. The library
raises its own errors, naming Python parameters; ``main`` is the one place that turns any
error into one line on stderr and an exit code (2: bad input, 1: the work failed,
130/143: interrupted). Heavy imports happen inside the commands, so ``--help`` is instant.
"""
from __future__ import annotations

import itertools
import os
import signal
import sys
import time
from pathlib import Path
from typing import List, Optional

import typer

from squeaklab import __version__

app = typer.Typer(add_completion=False, invoke_without_command=True, rich_markup_mode=None,
                  pretty_exceptions_enable=False,
                  help="Simulate, analyze and listen to ceramic-on-ceramic hip squeak.")

SIGNAL_EXIT = {signal.SIGINT: 130, signal.SIGTERM: 143}

# Option declarations shared by several commands. Every option's Python name is the name of the
# library parameter it feeds, so the library's messages (which name Python parameters) read with
# this command line's flags (``flags_of``).
CONFIG_OPTION = typer.Option(None, "--config", "-c", metavar="FILE", help="TOML config file.")
SET_OPTION = typer.Option([], "--set", "-s", metavar="SECTION.KEY=VALUE",
                          help="Override one config value (repeatable; each key once).")
OVERWRITE_OPTION = typer.Option(False, "--overwrite", metavar="", help="Replace an existing output.")
QUIET_OPTION = typer.Option(False, "--quiet", "-q", metavar="", help="No progress (the result line stays).")
BODY_OPTION = typer.Option("head", "--body", metavar="head|stem",
                           help="Whose vibration: the head's, or the stem's (the compliant stem body, or a "
                                "structure's stem.output_node: by default where the load acts).")


def _plain_argument_help() -> None:
    """Arguments in help as options are: the metavar alone (Typer adds a Python type such as
    ``<list[Path]>``), and usage lines in POSIX form, ``RUN.npz`` required and ``[RUN.npz]...``
    optional and repeatable (Typer writes ``{RUN.npz}``). Typer has no public switch for this,
    so two methods of ``typer.core.TyperArgument`` are replaced: pyproject.toml pins typer to
    the minor version this was checked against, and a test checks the usage lines."""
    from typer.core import TyperArgument

    def usage(self) -> str:
        name = self.display_name_raw if self.required else f"[{self.display_name_raw}]"
        return name + ("..." if self.nargs != 1 else "")

    TyperArgument._usage_display_name = usage
    TyperArgument.display_type_rich = lambda self, ctx: None


_plain_argument_help()


def _version(value: bool) -> None:
    if value:
        typer.echo(f"squeaklab {__version__}")
        raise typer.Exit(0)


@app.callback()
def _main_options(ctx: typer.Context,
                  version: bool = typer.Option(False, "--version", metavar="", is_eager=True,
                                               callback=_version, help="Print the version and exit.")):
    """Simulate, analyze and listen to ceramic-on-ceramic hip squeak."""
    if ctx.invoked_subcommand is None:       # bare `squeaklab`: the help, exit 0
        typer.echo(ctx.get_help())
        raise typer.Exit(0)


def _say(text: str) -> None:
    typer.echo(text)


def _say_folder(path: Path, lines: list[str]) -> None:
    """A command's result lines, then the folder it wrote and what is in it."""
    for line in lines:
        _say(line)
    _say(f"wrote {path}/ ({', '.join(sorted(p.name for p in path.iterdir()))})")


def _progress(label: str, quiet: bool, unit: str = "steps"):
    if quiet:
        return None
    from squeaklab.cli.progress import ProgressLine, SimulationProgress

    return SimulationProgress(label) if label == "simulate" else ProgressLine(label, unit=unit)


def _warn_if_clipped(listening) -> None:
    if listening is not None and listening.clipped_samples:
        typer.echo(f"warning: {listening.clipped_samples} samples clipped at the fixed gain "
                   f"{listening.gain_m_s2_per_full_scale:g} m/s² per full scale", err=True)


def _wav_line(listening, wav_path, sidecar, pcm16: bool = False) -> str:
    seconds = listening.samples.shape[0] / listening.sample_rate_Hz
    return (f"wrote {wav_path} ({seconds:.2f} s, {listening.sample_rate_Hz} Hz, "
            f"{listening.channels} channel{'s' if listening.channels > 1 else ''}, "
            f"{'PCM_16' if pcm16 else 'PCM_24'}; full scale = {listening.gain_m_s2_per_full_scale:.4g} m/s²) "
            f"and {sidecar.name}")


@app.command("config")
def config_command() -> None:
    """Print the complete default config, commented, ready to copy and edit."""
    from squeaklab.inputs.config import default_config_toml

    typer.echo(default_config_toml(), nl=False)


@app.command("simulate")
def simulate_command(
    source: Optional[Path] = CONFIG_OPTION,
    overrides: List[str] = SET_OPTION,
    out: Optional[str] = typer.Option(None, "--out", "-o", metavar="FILE",
                                      help="Result file (.npz) to write [default: squeaklab-run.npz]; "
                                           "a folder gets that name inside."),
    overwrite: bool = OVERWRITE_OPTION,
    quiet: bool = QUIET_OPTION,
    wav: bool = typer.Option(False, "--wav", metavar="", help="Also write the listening WAV into audio_out/."),
) -> None:
    """Integrate the head-in-cup model over the configured gait cycles."""
    from squeaklab.commands.simulate import simulate_files

    written = simulate_files(source, overrides, out, overwrite=overwrite, wav=wav,
                             progress=_progress("simulate", quiet))
    _say(written.line())
    if written.listening is not None:
        _warn_if_clipped(written.listening)
        _say(_wav_line(written.listening, written.wav_path, written.sidecar_path))


@app.command("listen")
def listen_command(
    source: Path = typer.Argument(..., metavar="RUN.npz", help="A squeaklab result."),
    out: Optional[str] = typer.Option(None, "--out", "-o", metavar="FILE",
                                      help="WAV file (default: audio_out/<run>.wav)."),
    repeat: int = typer.Option(1, "--repeat", metavar="N", help="Play the run N times back to back."),
    axis: str = typer.Option("principal", "--axis", metavar="principal|x|y|z|tangential|xyz",
                             help="One channel along the principal vibration axis or x, y, z; "
                                  "tangential: 2 channels in the contact plane; xyz: 3 channels."),
    rate: int = typer.Option(48_000, "--rate", metavar="48000|44100", help="Sample rate of the WAV, Hz."),
    gain_m_s2_per_full_scale: Optional[float] = typer.Option(
        None, "--gain", metavar="M/S²", help="Fixed scale, m/s² per full scale (default: peak at -1 dBFS)."),
    pcm16: bool = typer.Option(False, "--pcm16", metavar="", help="16-bit with TPDF dither (default 24-bit)."),
    body: str = BODY_OPTION,
    overwrite: bool = OVERWRITE_OPTION,
    quiet: bool = QUIET_OPTION,
) -> None:
    """Write a WAV of the head (or stem) vibration and a JSON sidecar with the scale, to listen to."""
    from squeaklab.commands.listen import listen_to_file

    listening, wav_path, sidecar = listen_to_file(source, out, axis=axis, repeat=repeat, rate=rate,
                                                  gain_m_s2_per_full_scale=gain_m_s2_per_full_scale, pcm16=pcm16,
                                                  overwrite=overwrite, body=body,
                                                  progress=_progress("listen", quiet, unit="stages"))
    _warn_if_clipped(listening)
    _say(_wav_line(listening, wav_path, sidecar, pcm16))


@app.command("analyze")
def analyze_command(
    source: Path = typer.Argument(..., metavar="SOURCE",
                                  help="A squeaklab result (.npz) or a recording (WAV/FLAC/OGG)."),
    out: Optional[str] = typer.Option(None, "--out", "-o", metavar="DIR",
                                      help="Report folder (default: <source>-report next to it)."),
    at_s: List[float] = typer.Option([], "--at", metavar="SECONDS",
                                     help="Time for zooms and harmonics (repeatable) [default: where the squeak "
                                          "is loudest]."),
    channel: Optional[int] = typer.Option(None, "--channel", metavar="N",
                                          help="Audio channel (0-based); default: the mix."),
    voicing_db: Optional[float] = typer.Option(None, "--voicing-db", metavar="DB",
                                               help="Recordings: how far a frame's strongest harmonic must stand above "
                                                    "its local floor to count as a tone [default: 15]."),
    body: str = BODY_OPTION,
    no_figures: bool = typer.Option(False, "--no-figures", metavar="",
                                    help="Leave out the figures (summary.json, report.md and report.html only)."),
    overwrite: bool = OVERWRITE_OPTION,
    quiet: bool = QUIET_OPTION,
) -> None:
    """Report on a simulation or a recorded squeak: report.html, report.md, figures/, summary.json.
    The answer line comes as soon as summary.json and report.md are written; the figures follow,
    and the folder appears whole once they are drawn."""
    from squeaklab.commands.analyze import analyze_source

    progress = _progress("analyze", quiet)

    def answer(folder, line):
        if progress is not None:
            progress.clear()
        _say(f"{folder}/: {line}" + ("" if no_figures else " (drawing the figures)"))

    path, _ = analyze_source(source, out, at_s=at_s, channel=channel, overwrite=overwrite, voicing_db=voicing_db,
                             progress=progress, body=body, figures=not no_figures, on_answer=answer)
    _say(f"wrote {path}/ (report.html, report.md, summary.json" + (")" if no_figures else ", figures/)"))


@app.command("compare")
def compare_command(
    run_paths: List[Path] = typer.Argument(None, metavar="RUN.npz", help="squeaklab results."),
    recording_paths: List[Path] = typer.Option([], "--recording", "-r", metavar="FILE",
                                               help="A recorded squeak (repeatable)."),
    channel: Optional[int] = typer.Option(None, "--channel", metavar="N",
                                          help="Recording channel (0-based); default: the mix."),
    start_s: Optional[float] = typer.Option(None, "--start", metavar="SECONDS",
                                            help="Start of the squeak in the recordings."),
    end_s: Optional[float] = typer.Option(None, "--end", metavar="SECONDS",
                                          help="End of the squeak in the recordings."),
    out: str = typer.Option("squeaklab-compare", "--out", "-o", metavar="DIR", help="Output folder."),
    overwrite: bool = OVERWRITE_OPTION,
) -> None:
    """Predicted squeak f0 of runs beside recordings and published measurements."""
    from squeaklab.commands.compare import compare_files

    path, words = compare_files(list(run_paths or []), list(recording_paths), out, channel=channel,
                                start_s=start_s, end_s=end_s, overwrite=overwrite)
    for line in words:
        _say(line)
    _say(f"wrote {path}/ (compare.png, compare.md, compare.json)")


@app.command("stability")
def stability_command(
    source: Optional[Path] = CONFIG_OPTION,
    overrides: List[str] = SET_OPTION,
    points: int = typer.Option(500, "--points", metavar="N", help="Instants per gait cycle."),
    out: str = typer.Option("squeaklab-stability", "--out", "-o", metavar="DIR",
                            help="Output folder: stability.csv, stability.json, stability.png."),
    run_path: Optional[Path] = typer.Option(None, "--run", metavar="RUN.npz",
                                            help="Overlay this run's squeak f0 on the frequency panel."),
    critical_friction: bool = typer.Option(False, "--critical-friction", metavar="",
                                           help="Also find the friction at which squeaking starts (friction.static "
                                                "for stribeck, friction.dynamic for coulomb, the film's level for "
                                                "lubricated, with the film ratio, roughness and viscosity that "
                                                "reach it), with its root locus."),
    target_static_friction: Optional[float] = typer.Option(
        None, "--calibrate-damping", metavar="FRICTION",
        help="Find the support damping that puts the critical friction here (e.g. 0.30) and map with it."),
    modes_at_s: List[float] = typer.Option([], "--modes-at", metavar="SECONDS",
                                           help="Write every mode at this instant of the gait to modes.csv "
                                                "and modes.png (repeatable)."),
    overwrite: bool = OVERWRITE_OPTION,
    quiet: bool = QUIET_OPTION,
) -> None:
    """Linear (complex-eigenvalue) stability of steady sliding over the gait."""
    from squeaklab.commands.stability import stability_report

    path, lines = stability_report(source, overrides=overrides, out=out, points=points, run_path=run_path,
                                   critical_friction=critical_friction, target_static_friction=target_static_friction,
                                   modes_at_s=modes_at_s, overwrite=overwrite,
                                   progress=_progress("stability", quiet, unit="stages"))
    _say_folder(path, lines)


@app.command("structure")
def structure_command(
    source: Optional[Path] = CONFIG_OPTION,
    overrides: List[str] = SET_OPTION,
    out: str = typer.Option("squeaklab-structure", "--out", "-o", metavar="DIR",
                            help="Output folder: structure_modes.csv, structure_modes.png, structure.npz, "
                                 "structure.json."),
    overwrite: bool = OVERWRITE_OPTION,
    quiet: bool = QUIET_OPTION,
) -> None:
    """The stem's structure (stem.model = beam or matrices): its own modes with the head on,
    their shapes, and its matrices as a file to edit and feed back in (stem.file)."""
    from squeaklab.commands.structure import structure_report

    path, lines = structure_report(source, overrides=overrides, out=out, overwrite=overwrite,
                                   progress=_progress("structure", quiet, unit="stages"))
    _say_folder(path, lines)


@app.command("compile")
def compile_command(
    jobs: int = typer.Option(0, "--jobs", "-j", min=0, metavar="N",
                             help="Variants compiled side by side (0: one per core)."),
    quiet: bool = QUIET_OPTION,
) -> None:
    """Compile every variant of the core once (the integration loop, which runs every method, with
    a rigid, a compliant and a structure stem; the stability map's and the analysis' kernels), so
    that every later run starts from the cache: for a cluster image, a CI cache or before a sweep."""
    from squeaklab.sweep.warmup import compile_all

    start = time.perf_counter()
    compiled = compile_all(jobs or None, progress=_progress("compile", quiet, unit="variants"))
    for variant in compiled:
        _say(f"{variant.body + ' stem':15s} {variant.seconds:5.1f} s")
    _say(f"compiled {len(compiled)} variant{'s' if len(compiled) != 1 else ''} in {time.perf_counter() - start:.1f} s")


@app.command("sweep")
def sweep_command(
    source: Optional[Path] = CONFIG_OPTION,
    overrides: List[str] = SET_OPTION,
    params: List[str] = typer.Option([], "--param", "-p", metavar="SECTION.KEY=V1,V2,...|START:STOP:COUNT",
                                     help="A swept key (repeatable): a list of values or an evenly spaced range."),
    spec: Optional[Path] = typer.Option(None, "--spec", metavar="FILE",
                                        help="TOML sweep spec ([[axis]] entries; zip axes with keys = [...])."),
    critical_friction: bool = typer.Option(False, "--critical-friction", metavar="",
                                           help="Per design, find the friction at which squeaking starts "
                                                "(friction.static for stribeck, friction.dynamic for coulomb)."),
    friction_range: str = typer.Option("0.02:0.6", "--friction-range", metavar="LOW:HIGH",
                                       help="Friction searched by --critical-friction."),
    critical_method: str = typer.Option("linear", "--critical-friction-method", metavar="linear|time",
                                        help="linear: the stability map's onset of self-excitation per design; "
                                             "time: bisection on full simulations (the linear onset beside it)."),
    tolerance: float = typer.Option(0.01, "--tolerance", metavar="FRICTION",
                                    help="Bisection tolerance of --critical-friction."),
    executor: str = typer.Option("process", "--executor", metavar="serial|process|dask",
                                 help="Where the cases run."),
    workers: Optional[int] = typer.Option(None, "--workers", metavar="N",
                                          help="Worker processes (default: one per core)."),
    scheduler: Optional[str] = typer.Option(None, "--scheduler", metavar="ADDRESS",
                                            help="dask scheduler (default: DASK_SCHEDULER_ADDRESS, or a local "
                                                 "cluster)."),
    keep_runs: bool = typer.Option(False, "--keep-runs", metavar="", help="Also keep every case's result (.npz)."),
    yes: bool = typer.Option(False, "--yes", metavar="", help="Run a sweep of more than 10000 cases."),
    out: str = typer.Option(..., "--out", "-o", metavar="DIR", help="Sweep folder (an existing one is resumed)."),
    quiet: bool = QUIET_OPTION,
) -> None:
    """Run a design sweep over any config keys (resumable), tabulate and plot it."""
    from squeaklab.commands.sweep import sweep_from_options

    outcome = sweep_from_options(source, overrides, params, spec, out, yes=yes, critical_friction=critical_friction,
                                 friction_range=friction_range, tolerance=tolerance, critical_method=critical_method,
                                 executor=executor, workers=workers, scheduler=scheduler, keep_runs=keep_runs,
                                 progress=_progress("sweep", quiet, "cases"))
    for line in outcome.lines():
        _say(line)


@app.command("sweep-plot")
def sweep_plot_command(
    folder: Path = typer.Argument(..., metavar="DIR", help="A sweep folder."),
    x: str = typer.Argument(..., metavar="X", help="Column for the x axis (any numeric column: a swept key or a "
                                                   "result)."),
    y: str = typer.Argument(..., metavar="Y", help="Column for the y axis (a result)."),
    out: Optional[str] = typer.Option(None, "--out", "-o", metavar="FILE",
                                      help="PNG to write (default: DIR/figures/Y_vs_X.png)."),
    overwrite: bool = OVERWRITE_OPTION,
) -> None:
    """Plot any column of a sweep's summary.csv against another."""
    from squeaklab.sweep.plots import plot_columns

    _say(f"wrote {plot_columns(folder, x, y, out, overwrite)}")


def flags_of(command_name: str | None) -> dict[str, str]:
    """The Python names of a command's parameters as its command line spells them: an option
    by its long flag (a switch ``X`` also as ``X=True``), an argument by its metavar."""
    import click

    group = typer.main.get_command(app)
    command = group.commands.get(command_name) if command_name else None
    flags: dict[str, str] = {}
    for param in command.params if command is not None else ():
        if isinstance(param, click.Argument):
            flags[param.name] = param.metavar or param.name.upper()
            continue
        flag = next((o for o in param.opts if o.startswith("--")), param.opts[0])
        flags[param.name] = flag
        if getattr(param, "is_flag", False):
            flags[f"{param.name}=True"] = flag
    return flags


def _command_name(argv: list[str]) -> str | None:
    return next((a for a in argv if not a.startswith("-")), None)


def _one_line(text: str) -> str:
    return " ".join(str(text).split())


def _interrupt(signum, frame):
    from squeaklab.base.errors import Interrupted

    raise Interrupted(signal.Signals(signum).name, SIGNAL_EXIT[signum])


def _usage_hint(arguments: list[str]) -> str:
    """What a usage error most likely means: a --set given as two words."""
    for i, (option, key) in enumerate(itertools.pairwise(arguments)):
        if option in ("--set", "-s") and "=" not in key:
            value = arguments[i + 2] if i + 2 < len(arguments) else "VALUE"
            return f"; {option} takes KEY=VALUE as one word: {option} {key}={value}"
    return ""


def _show_warning(message, category, filename, lineno, file=None, line=None) -> None:
    """A warning as one line on stderr, as errors are (a config key that does nothing, say)."""
    typer.echo(f"warning: {_one_line(str(message))}", err=True)


def _one_line_warnings():
    """While a command runs: squeaklab's own warnings as one line each; numba's notes about its own
    internals (a user cannot act on them) not at all."""
    import warnings

    context = warnings.catch_warnings()
    context.__enter__()
    warnings.filterwarnings("ignore", module=r"numba(\.|$)")
    warnings.showwarning = _show_warning
    return context


def main(argv: list[str] | None = None) -> int:
    """Run the command line on ``argv``; returns the exit code."""
    from squeaklab.base import files
    from squeaklab.base.errors import Interrupted, SqueaklabError

    arguments = list(sys.argv[1:] if argv is None else argv)
    written_before = files.committed_count()
    previous = {s: signal.signal(s, _interrupt) for s in SIGNAL_EXIT}
    warned = _one_line_warnings()
    try:
        code = app(args=arguments, prog_name="squeaklab", standalone_mode=False)
        return code if isinstance(code, int) else 0
    except typer.Exit as exc:
        return exc.exit_code
    except typer.TyperException as exc:       # usage errors: unknown option, bad value, ...
        typer.echo(f"error: {_one_line(exc.format_message())}{_usage_hint(arguments)}", err=True)
        return exc.exit_code
    except SqueaklabError as exc:
        typer.echo(f"error: {exc.for_cli(flags_of(_command_name(arguments)))}", err=True)
        return exc.exit_code
    except (Interrupted, KeyboardInterrupt) as exc:
        name, code = ((exc.signal_name, exc.exit_code) if isinstance(exc, Interrupted)
                      else ("SIGINT", 130))
        kept = files.committed_since(written_before)
        happened = ("the finished cases are kept: the same command again resumes the sweep"
                    if _command_name(arguments) == "sweep" else
                    f"kept what was finished ({', '.join(map(str, kept))}); nothing else was written" if kept else
                    "nothing was written, and what was there before is untouched")
        typer.echo(f"\nerror: interrupted by {name}; {happened}", err=True)
        return code
    except MemoryError:
        typer.echo("error: out of memory; lower solver.sample_rate_Hz, gait.cycles or the number of "
                   "workers, or set resources.memory_budget_MiB", err=True)
        return 1
    except OSError as exc:
        where = f": {exc.filename}" if exc.filename else ""
        typer.echo(f"error: {exc.strerror or exc}{where}", err=True)
        return 1
    except Exception as exc:
        # A bug, not a user error: still one line, with a way to get the traceback.
        if os.environ.get("SQUEAKLAB_TRACEBACK"):
            raise
        typer.echo(f"error: internal error ({type(exc).__name__}: {_one_line(str(exc))}); this is a squeaklab "
                   "bug, please report it with the command line; SQUEAKLAB_TRACEBACK=1 shows where", err=True)
        return 70
    finally:
        warned.__exit__(None, None, None)
        for s, handler in previous.items():
            signal.signal(s, handler)


def run() -> None:
    """Console-script entry point."""
    sys.exit(main())
