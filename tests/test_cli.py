"""The command line: exit codes, one-line errors, files written or not."""
import io
import os
import subprocess
import sys
import tomllib
from pathlib import Path

import numpy as np
import pytest

import squeaklab
from squeaklab.inputs.config import resolve_config

from clirun import assert_one_line_error, run_cli

SHORT = ["--set", "gait.period_s=0.01", "--quiet"]   # a whole (fast) 10 ms "cycle"


def test_config_command_prints_a_complete_valid_config():
    result = run_cli("config")
    assert result.exit_code == 0
    assert resolve_config(tomllib.loads(result.stdout)) == resolve_config()


def test_simulate_writes_a_loadable_result(tmp_path):
    out = tmp_path / "run.npz"
    result = run_cli("simulate", "--out", out, *SHORT)
    assert result.exit_code == 0, result.output
    run = squeaklab.load_result(out)
    assert run.time_s[-1] == pytest.approx(0.01)
    assert run.metadata["config"]["gait"]["period_s"] == 0.01
    assert [p.name for p in tmp_path.iterdir()] == ["run.npz"]   # no temporary left behind


def test_simulate_into_a_folder_uses_the_default_name(tmp_path):
    result = run_cli("simulate", "--out", f"{tmp_path}{os.sep}", *SHORT)
    assert result.exit_code == 0, result.output
    assert (tmp_path / "squeaklab-run.npz").is_file()


def test_simulate_takes_a_config_file_and_overrides(tmp_path):
    cfg = tmp_path / "c.toml"
    cfg.write_text('[friction]\nlaw = "coulomb"\ndynamic = 0.2\n[gait]\nperiod_s = 0.01\n')
    out = tmp_path / "run.npz"
    result = run_cli("simulate", "--config", cfg, "--set", "friction.dynamic=0.3", "--out", out,
                     "--quiet")
    assert result.exit_code == 0, result.output
    used = squeaklab.load_result(out).metadata["config"]["friction"]
    assert used["law"] == "coulomb" and used["dynamic"] == 0.3


@pytest.mark.parametrize("args, fragment", [
    (["--set", "implant.head_radius=0.016"], "did you mean implant.head_radius_m?"),
    (["--set", "friction.v0_m_s=0"], "friction.v0_m_s = 0: must be a number in [1e-07, 0.1] m/s"),
    (["--set", "gait.cycles=0"], "gait.cycles = 0"),
    (["--set", "solver.sample_rate_Hz=8000"], "must be a number in [40000, 2e+06] Hz"),
    (["--config", "no-such.toml"], "--config 'no-such.toml': no such file"),
    (["--set", "gait.file=missing.csv", "--set", "gait.load_frame=cup"], "no such file"),
])
def test_bad_input_is_one_line_exit_2_and_writes_nothing(tmp_path, args, fragment):
    out = tmp_path / "run.npz"
    result = run_cli("simulate", "--out", out, *args)
    assert_one_line_error(result, fragment)
    assert not out.exists()


def test_existing_output_is_not_overwritten_without_asking(tmp_path):
    out = tmp_path / "run.npz"
    out.write_bytes(b"precious")
    result = run_cli("simulate", "--out", out, *SHORT)
    assert_one_line_error(result, "exists; pass --overwrite to replace it")
    assert out.read_bytes() == b"precious"
    result = run_cli("simulate", "--out", out, "--overwrite", *SHORT)
    assert result.exit_code == 0
    assert squeaklab.load_result(out).complete


def test_unwritable_output_directory(tmp_path):
    if os.geteuid() == 0:
        target = Path("/proc/squeaklab-run.npz")   # root may write anywhere but /proc
    else:
        locked = tmp_path / "locked"
        locked.mkdir()
        locked.chmod(0o500)
        target = locked / "run.npz"
    result = run_cli("simulate", "--out", target, *SHORT)
    assert_one_line_error(result, "is not writable")
    result = run_cli("simulate", "--out", tmp_path / "nodir" / "run.npz", *SHORT)
    assert_one_line_error(result, "does not exist")


def test_failed_integration_exits_1_and_keeps_the_partial_run(tmp_path):
    out = tmp_path / "run.npz"
    result = run_cli("simulate", "--out", out, "--set", "solver.max_steps=500", "--quiet")
    line = assert_one_line_error(result, "step budget", code=1)
    assert str(out) in line
    partial = squeaklab.load_result(out)
    assert not partial.complete and "step budget" in partial.metadata["failure"]


def test_console_script_reports_errors_without_traceback(tmp_path):
    out = tmp_path / "run.npz"
    proc = subprocess.run([sys.executable, "-m", "squeaklab.cli", "simulate", "--set",
                           "contact.restitution=2", "--out", str(out)],
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2
    assert proc.stderr.strip().splitlines() == [
        "error: contact.restitution = 2: must be a number in (0, 1]"]
    assert not out.exists()


def test_progress_is_shown_for_long_runs():
    from squeaklab.cli.progress import ProgressLine

    stream = io.StringIO()
    line = ProgressLine("simulate", stream)
    line.start -= 10.0                         # as if 10 s had passed
    for t in np.linspace(0.1, 1.0, 10):
        line(t, 1.0, int(t * 1e6))
    text = stream.getvalue()
    assert "simulate: 10 %" in text and "simulate: 100 %" in text


def test_version_and_bare_command():
    result = run_cli("--version")
    assert result.exit_code == 0 and result.stdout.strip() == f"squeaklab {squeaklab.__version__}"
    bare = run_cli()
    assert bare.exit_code == 0 and "Usage: squeaklab" in bare.stdout and not bare.stderr
    helped = run_cli("simulate", "--help")
    assert helped.exit_code == 0 and "<bool>" not in helped.stdout and "--overwrite" in helped.stdout


def test_compile_runs_each_variant_in_a_process_of_its_own(monkeypatch):
    """`squeaklab compile` (here one variant, which the suite compiles anyway): each variant in
    a spawned process that loads or compiles it into the shared cache, and a line per variant."""
    from squeaklab.sweep import warmup

    monkeypatch.setattr(warmup, "VARIANTS", ("rigid",))
    result = run_cli("compile", "--jobs", "1", "-q")
    assert result.exit_code == 0, result.output
    lines = result.stdout.splitlines()
    assert lines[0].split()[:2] == ["rigid", "stem"] and lines[0].endswith(" s")
    assert lines[1].startswith("compiled 1 variant in ")


def test_every_command_that_writes_progress_takes_quiet():
    import inspect

    from squeaklab.cli.main import app

    writers = {c.name: c.callback for c in app.registered_commands if "_progress(" in inspect.getsource(c.callback)}
    assert {"simulate", "analyze", "stability", "structure", "listen", "sweep", "compile"} <= set(writers)
    for name, callback in writers.items():
        assert "quiet" in inspect.signature(callback).parameters, name


def test_the_stability_and_structure_commands_report_each_stage(tmp_path):
    from squeaklab.commands.stability import stability_report
    from squeaklab.commands.structure import STRUCTURE_STAGES, structure_report

    seen = []
    stability_report(overrides=["friction.law=coulomb", "stem.model=compliant"], out=tmp_path / "map", points=20,
                     critical_friction=True, progress=lambda done, total, stage: seen.append((done, total, stage)))
    assert [stage for _, _, stage in seen] == ["map", "critical friction", "root locus", "files", "done"]
    assert [done for done, _, _ in seen] == [0, 1, 2, 3, 4] and {total for _, total, _ in seen} == {4}
    seen.clear()
    structure_report(overrides=["stem.model=beam"], out=tmp_path / "beam",
                     progress=lambda done, total, stage: seen.append((done, total, stage)))
    assert [done for done, _, _ in seen] == [0, 1, 2, 3] and seen[-1][1] == len(STRUCTURE_STAGES)


def test_a_progress_bar_on_a_terminal_is_cleared_before_a_result_line():
    from squeaklab.cli.progress import ProgressLine

    class Terminal(io.StringIO):
        def isatty(self):
            return True

    stream = Terminal()
    line = ProgressLine("analyze", stream)
    line.start -= 10.0
    line(0.5, 1.0, "figure squeak")
    line.clear()
    assert stream.getvalue().endswith("\r\x1b[K")
    quiet = ProgressLine("analyze", Terminal())
    quiet.clear()                                   # nothing shown yet: nothing to clear
    assert quiet.stream.getvalue() == ""
