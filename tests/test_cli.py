"""The command line: exit codes, one-line errors, files written or not."""
import os
import subprocess
import sys
import tomllib
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

import squeaklab
from squeaklab.cli.main import app
from squeaklab.config import resolve_config

runner = CliRunner()
SHORT = ["--set", "gait.period_s=0.01", "--quiet"]   # a whole (fast) 10 ms "cycle"


def invoke(*args):
    return runner.invoke(app, list(args))


def assert_one_line_error(result, fragment):
    assert result.exit_code == 2, result.output
    lines = [line for line in result.output.splitlines() if line.strip()]
    assert len(lines) == 1 and lines[0].startswith("error: "), result.output
    assert fragment in lines[0]
    assert "Traceback" not in result.output


def test_config_command_prints_a_complete_valid_config():
    result = invoke("config")
    assert result.exit_code == 0
    assert resolve_config(tomllib.loads(result.output)) == resolve_config()


def test_simulate_writes_a_loadable_result(tmp_path):
    out = tmp_path / "run.npz"
    result = invoke("simulate", "--out", str(out), *SHORT)
    assert result.exit_code == 0, result.output
    run = squeaklab.load_result(out)
    assert run.time_s[-1] == pytest.approx(0.01)
    assert run.metadata["config"]["gait"]["period_s"] == 0.01
    assert [p.name for p in tmp_path.iterdir()] == ["run.npz"]   # no temporary left behind


def test_simulate_takes_a_config_file_and_overrides(tmp_path):
    cfg = tmp_path / "c.toml"
    cfg.write_text('[friction]\nlaw = "coulomb"\ndynamic = 0.2\n[gait]\nperiod_s = 0.01\n')
    out = tmp_path / "run.npz"
    result = invoke("simulate", "--config", str(cfg), "--set", "friction.dynamic=0.3",
                    "--out", str(out), "--quiet")
    assert result.exit_code == 0, result.output
    used = squeaklab.load_result(out).metadata["config"]["friction"]
    assert used["law"] == "coulomb" and used["dynamic"] == 0.3


@pytest.mark.parametrize("args, fragment", [
    (["--set", "implant.head_radius=0.016"], "did you mean implant.head_radius_m?"),
    (["--set", "friction.v0_m_s=0"], "friction.v0_m_s = 0.0: must be > 0 m/s"),
    (["--set", "gait.cycles=0"], "gait.cycles = 0"),
    (["--set", "solver.sample_rate_Hz=8000"], "must be >= 40000 Hz"),
    (["--config", "no-such.toml"], "no such file"),
    (["--set", "gait.file=missing.csv", "--set", "gait.load_frame=cup"], "no such file"),
])
def test_bad_input_is_one_line_exit_2_and_writes_nothing(tmp_path, args, fragment):
    out = tmp_path / "run.npz"
    result = invoke("simulate", "--out", str(out), *args)
    assert_one_line_error(result, fragment)
    assert not out.exists()


def test_existing_output_is_not_overwritten_without_asking(tmp_path):
    out = tmp_path / "run.npz"
    out.write_bytes(b"precious")
    result = invoke("simulate", "--out", str(out), *SHORT)
    assert_one_line_error(result, "exists; pass --overwrite")
    assert out.read_bytes() == b"precious"
    result = invoke("simulate", "--out", str(out), "--overwrite", *SHORT)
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
    result = invoke("simulate", "--out", str(target), *SHORT)
    assert_one_line_error(result, "is not writable")
    result = invoke("simulate", "--out", str(tmp_path / "nodir" / "run.npz"), *SHORT)
    assert_one_line_error(result, "does not exist")


def test_failed_integration_exits_1_and_keeps_the_partial_run(tmp_path):
    out = tmp_path / "run.npz"
    result = invoke("simulate", "--out", str(out), "--set", "solver.max_steps=500", "--quiet")
    assert result.exit_code == 1
    assert "step budget" in result.output and str(out) in result.output
    partial = squeaklab.load_result(out)
    assert not partial.complete and "step budget" in partial.metadata["failure"]


def test_console_script_reports_errors_without_traceback(tmp_path):
    out = tmp_path / "run.npz"
    proc = subprocess.run([sys.executable, "-m", "squeaklab.cli", "simulate", "--set",
                           "contact.restitution=2", "--out", str(out)],
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2
    assert proc.stderr.strip().splitlines() == [
        "error: contact.restitution = 2.0: must be in (0, 1]"]
    assert not out.exists()


def test_progress_is_shown_for_long_runs():
    from squeaklab.cli.progress import ProgressLine
    import io

    stream = io.StringIO()
    line = ProgressLine("simulate", stream)
    line.start -= 10.0                         # as if 10 s had passed
    for t in np.linspace(0.1, 1.0, 10):
        line(t, 1.0, int(t * 1e6))
    text = stream.getvalue()
    assert "simulate: 10 %" in text and "simulate: 100 %" in text
