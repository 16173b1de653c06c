"""Every failure listed in the hardening issue, one case each: bad input is one line with a
non-zero exit, damaged files are refused, writes are atomic, inputs are never replaced."""
import io
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import soundfile

import squeaklab
from squeaklab.base.errors import SqueaklabError
from squeaklab.simulation.schema import RESULT_ARRAYS

from clirun import assert_one_line_error, run_cli

QUICK = ["--set", "gait.period_s=0.05"]      # 50 ms of gait: ~0.2 s to simulate
ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def run_file(tmp_path_factory):
    """A valid, analysable 0.2 s run on disk (and its Result)."""
    folder = tmp_path_factory.mktemp("run")
    run = squeaklab.simulate({"gait": {"period_s": 0.2}})
    return run.save(folder / "run.npz"), run


def files_in(folder: Path) -> list[str]:
    return sorted(str(p.relative_to(folder)) for p in folder.rglob("*"))


# --- sizes and ranges: refused before anything is allocated ---------------------------------

BIG_INT = "1" + "0" * 30
SIZE_CASES = {
    "sample_rate_1e12": (["--set", "solver.sample_rate_Hz=1e12"],
                         "solver.sample_rate_Hz = 1000000000000.0: must be a number in [40000, 2e+06] Hz"),
    "sample_rate_1e300": (["--set", "solver.sample_rate_Hz=1e300"], "solver.sample_rate_Hz = 1e+300: must be"),
    "cycles_2000": (["--set", "gait.cycles=2000"], "gait.cycles = 2000"),
    "cycles_1000_over_budget": (["--set", "gait.cycles=1000", "--set", "resources.memory_budget_MiB=1000"],
                                "MiB"),
    "period_1e6": (["--set", "gait.period_s=1e6"], "gait.period_s = 1000000.0: must be"),
    "period_1e-9_one_sample": (["--set", "gait.period_s=1e-9"], "gait.period_s = 1e-09: must be"),
    "cycles_1e30": (["--set", f"gait.cycles={BIG_INT}"], "gait.cycles"),
    "max_steps_1e20": (["--set", "solver.max_steps=99999999999999999999"], "solver.max_steps"),
    "radius_400_digits": (["--set", "implant.head_radius_m=" + "9" * 400], "implant.head_radius_m"),
    "radius_1e200": (["--set", "implant.head_radius_m=1e200"], "must be a number in [0.005, 0.04] m"),
    "config_dev_zero": (["--config", "/dev/zero"], "/dev/zero"),
    "gait_file_dev_zero": (["--set", "gait.file=/dev/zero", "--set", "gait.load_frame=cup"], "/dev/zero"),
    "static_below_dynamic": (["--set", "friction.static=0.05", "--set", "friction.dynamic=0.1"],
                             "friction.static"),
    "duplicate_set": (["--set", "friction.static=0.2", "--set", "friction.static=0.3"], "twice"),
    "newline_key": (["--set", "fric\ntion.static=0.2"], "\\n"),
    "unknown_option": (["--frobnicate"], "--frobnicate"),
    "unreadable_config": (["--config", "/nonexistent/c.toml"], "/nonexistent/c.toml"),
}


@pytest.mark.parametrize("args, fragment", SIZE_CASES.values(), ids=SIZE_CASES.keys())
def test_simulate_refuses_in_one_line_and_writes_nothing(tmp_path, args, fragment):
    line = assert_one_line_error(run_cli("simulate", "--out", tmp_path / "r.npz", "--quiet", *args), fragment)
    assert "\n" not in line and files_in(tmp_path) == []


def test_gait_file_loads_and_angles_are_bounded(tmp_path):
    gait = tmp_path / "g.csv"
    rows = "\n".join(f"{t},0,0,1e300,0,0,0" for t in np.linspace(0, 1, 11))
    gait.write_text("time_s,load_x_N,load_y_N,load_z_N,flexion_deg,abduction_deg,rotation_deg\n" + rows + "\n")
    cup = ["--set", "gait.load_frame=cup"]
    assert_one_line_error(run_cli("simulate", "--set", f"gait.file={gait}", *cup, "--out", tmp_path / "r.npz"),
                          "20000")
    gait.write_text(gait.read_text().replace("1e300", "1000").replace(",0,0,0\n", ",400,0,0\n"))
    assert_one_line_error(run_cli("simulate", "--set", f"gait.file={gait}", *cup, "--out", tmp_path / "r.npz"),
                          "180")
    assert files_in(tmp_path) == ["g.csv"]


# --- damaged or degenerate result files ----------------------------------------------------

def _damaged(path: Path, run, change) -> Path:
    arrays = {k: np.array(v) for k, v in run.arrays.items()}
    metadata = json.loads(json.dumps(run.metadata))
    arrays, metadata = change(arrays, metadata)
    with open(path, "wb") as fh:
        np.savez(fh, metadata=np.array(json.dumps(metadata)), **arrays)
    return path


def _set(name, value):
    def change(arrays, metadata):
        arrays[name] = value(arrays[name])
        return arrays, metadata
    return change


def _all_empty(arrays, metadata):
    return {k: v[:0] for k, v in arrays.items()}, metadata


def _huge_header(arrays, metadata):
    return arrays, metadata                   # the header is patched after writing


DAMAGE = {
    "zero_length": (_all_empty, "holds no samples"),
    "nan_acceleration": (_set("acceleration_m_s2", lambda a: np.where(np.arange(len(a))[:, None] == 5, np.nan, a)),
                         "array 'acceleration_m_s2' holds NaN or infinite values"),
    "inf_acceleration": (_set("acceleration_m_s2", lambda a: np.where(np.arange(len(a))[:, None] == 5, np.inf, a)),
                         "array 'acceleration_m_s2' holds NaN or infinite values"),
    "empty_metadata": (lambda a, m: (a, {}), "metadata"),
    "time_0d": (_set("time_s", lambda a: np.array(1.0)), "time_s"),
    "acceleration_n_by_2": (_set("acceleration_m_s2", lambda a: a[:, :2]), "acceleration_m_s2"),
    "string_array": (_set("position_m", lambda a: a.astype(str)), "position_m"),
}


def _write_huge_header(path: Path, run) -> Path:
    """A valid file whose time_s header claims 1e11 samples (the data is not there)."""
    import zipfile

    arrays = dict(run.arrays)
    buffer = io.BytesIO()
    np.lib.format.write_array_header_1_0(buffer, {"descr": "<f8", "fortran_order": False, "shape": (10 ** 11,)})
    with zipfile.ZipFile(path, "w") as zf:
        zf.writestr("metadata.npy", _npy(np.array(json.dumps(run.metadata))))
        for name, value in arrays.items():
            zf.writestr(f"{name}.npy", buffer.getvalue() + b"\0" * 64 if name == "time_s" else _npy(value))
    return path


def _npy(value) -> bytes:
    buffer = io.BytesIO()
    np.save(buffer, value)
    return buffer.getvalue()


COMMANDS = {
    "analyze": lambda src, tmp: ["analyze", src, "--out", tmp / "rep", "--quiet"],
    "listen": lambda src, tmp: ["listen", src, "--out", tmp / "x.wav"],
    "compare": lambda src, tmp: ["compare", src, "--out", tmp / "cmp"],
}


@pytest.mark.parametrize("command", COMMANDS, ids=COMMANDS.keys())
@pytest.mark.parametrize("damage", [*DAMAGE, "header_1e11_samples"])
def test_damaged_results_are_refused_by_every_reader(tmp_path, run_file, damage, command):
    source = tmp_path / "in" / "bad.npz"
    source.parent.mkdir()
    if damage == "header_1e11_samples":
        _write_huge_header(source, run_file[1])
        fragment = "time_s"
    else:
        change, fragment = DAMAGE[damage]
        _damaged(source, run_file[1], change)
    out = tmp_path / "out"
    out.mkdir()
    result = run_cli(*COMMANDS[command](source, out))
    assert_one_line_error(result, fragment, code=result.exit_code)
    assert result.exit_code in (1, 2) and files_in(out) == []


@pytest.mark.parametrize("args, fragment", [
    (["--set", "gait.period_s=0.01", "--set", "solver.max_steps=100"], "the analysis needs at least 50 ms"),
    (["--set", "gait.period_s=0.01"], "the analysis needs at least 50 ms"),
], ids=["partial_run_max_steps_100", "10_ms_run"])
def test_short_and_partial_runs_say_too_short(tmp_path, args, fragment):
    run = tmp_path / "r.npz"
    result = run_cli("simulate", "--out", run, "--quiet", *args)
    assert result.exit_code in (0, 1) and run.is_file()
    assert_one_line_error(run_cli("analyze", run, "--out", tmp_path / "rep", "--quiet"), fragment)
    assert not (tmp_path / "rep").exists()


def test_simulate_wav_of_a_too_short_run_is_refused_before_the_run(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert_one_line_error(run_cli("simulate", "--set", "gait.period_s=0.01", "--wav", "--quiet"), "--wav")
    assert files_in(tmp_path) == []


# --- recordings ----------------------------------------------------------------------------

def test_a_one_sample_wav_is_too_short(tmp_path):
    path = tmp_path / "one.wav"
    soundfile.write(path, np.full(1, 0.5), 48_000)
    assert_one_line_error(run_cli("analyze", path, "--out", tmp_path / "rep", "--quiet"), "too short")
    assert_one_line_error(run_cli("compare", "--recording", path, "--out", tmp_path / "c"), "too short")


@pytest.mark.parametrize("riff_size_fixed", [False, True], ids=["riff_size_too", "data_chunk_only"])
def test_a_wav_whose_data_chunk_runs_past_the_end_is_refused(tmp_path, riff_size_fixed):
    path = tmp_path / "cut.wav"
    t = np.arange(48_000) / 48_000
    soundfile.write(path, 0.5 * np.sin(2 * np.pi * 2000 * t), 48_000, subtype="PCM_16")
    data = bytearray(path.read_bytes()[: 48_000])          # half the samples are gone
    if riff_size_fixed:                                    # a RIFF size that fits: only the data chunk lies
        data[4:8] = (len(data) - 8).to_bytes(4, "little")
    path.write_bytes(bytes(data))
    line = assert_one_line_error(run_cli("analyze", path, "--out", tmp_path / "rep", "--quiet"), "truncated")
    assert ("'data' chunk" in line) == riff_size_fixed
    assert not (tmp_path / "rep").exists()


# --- writing: faults, long names, races, inputs ----------------------------------------------

def test_file_size_limit_is_one_line_and_leaves_no_temp(tmp_path):
    code = ("import resource, sys; resource.setrlimit(resource.RLIMIT_FSIZE, (100_000, 100_000));"
            "from squeaklab.cli.main import main; sys.exit(main(sys.argv[1:]))")
    done = subprocess.run([sys.executable, "-c", code, "simulate", "--out", str(tmp_path / "x.npz"), "--quiet",
                           "--set", "gait.period_s=0.05"], capture_output=True, text=True, timeout=300)
    lines = [line for line in done.stderr.splitlines() if line.strip()]
    assert done.returncode == 1 and len(lines) == 1 and lines[0].startswith("error: "), done.stderr
    assert "too large" in lines[0].lower() and files_in(tmp_path) == []


def test_a_246_character_output_name_works(tmp_path):
    name = "r" * 242 + ".npz"
    result = run_cli("simulate", "--out", tmp_path / name, "--quiet", *QUICK)
    assert result.exit_code == 0, result.output
    assert files_in(tmp_path) == [name]


def _race(argvs):
    code = "import sys; from squeaklab.cli.main import main; sys.exit(main(sys.argv[1:]))"
    procs = [subprocess.Popen([sys.executable, "-c", code, *map(str, argv)], stderr=subprocess.PIPE, text=True)
             for argv in argvs]
    return [(p.wait(timeout=300), p.stderr.read()) for p in procs]


def test_two_simulates_to_the_same_out_one_wins_one_refuses(tmp_path):
    out = tmp_path / "same.npz"
    outcomes = _race([["simulate", "--out", out, "--quiet", *QUICK]] * 2)
    codes = sorted(code for code, _ in outcomes)
    assert codes == [0, 2], outcomes
    loser = next(err for code, err in outcomes if code == 2)
    assert loser.strip().startswith("error: ") and len(loser.strip().splitlines()) == 1
    assert files_in(tmp_path) == ["same.npz"] and squeaklab.load_result(out).complete


def test_two_analyses_to_the_same_report_folder_one_wins(tmp_path, run_file):
    out = tmp_path / "rep"
    outcomes = _race([["analyze", run_file[0], "--out", out, "--quiet"]] * 2)
    assert sorted(code for code, _ in outcomes) == [0, 2], outcomes
    assert (out / "summary.json").is_file()
    assert not [p for p in tmp_path.iterdir() if p.name != "rep"]          # no temp folder left


def test_inputs_are_never_overwritten(tmp_path, run_file):
    source = tmp_path / "in.npz"
    source.write_bytes(run_file[0].read_bytes())
    before = source.read_bytes()
    assert_one_line_error(run_cli("listen", source, "--out", source, "--overwrite"), "input")
    gait = tmp_path / "g.csv"
    rows = "\n".join(f"{t},0,0,-2000,0,0,0" for t in np.linspace(0, 1, 11))
    gait.write_text("time_s,load_x_N,load_y_N,load_z_N,flexion_deg,abduction_deg,rotation_deg\n" + rows + "\n")
    gait_before = gait.read_text()
    assert_one_line_error(run_cli("simulate", "--set", f"gait.file={gait}", "--set", "gait.load_frame=cup",
                                  "--out", gait, "--overwrite"), "input")
    assert source.read_bytes() == before and gait.read_text() == gait_before


@pytest.mark.parametrize("out, fragment", [
    ("x.json", ".wav"), ("x.mp3", ".wav"), ("newdir/", ".wav"),
], ids=["json", "mp3", "new_folder"])
def test_listen_output_names(tmp_path, run_file, out, fragment):
    target = str(tmp_path / out) + ("/" if out.endswith("/") else "")
    assert_one_line_error(run_cli("listen", run_file[0], "--out", target), fragment)
    assert files_in(tmp_path) == []


def test_listen_gain_must_be_finite_and_positive(tmp_path, run_file):
    for gain in ("inf", "nan", "0", "-1"):
        assert_one_line_error(run_cli("listen", run_file[0], "--gain", gain, "--out", tmp_path / "x.wav"), "--gain")
    assert files_in(tmp_path) == []


def test_listen_repeat_is_bounded_by_the_memory_budget(tmp_path, run_file):
    assert_one_line_error(run_cli("listen", run_file[0], "--repeat", "1000000000", "--out", tmp_path / "x.wav"),
                          "--repeat")
    assert files_in(tmp_path) == []


@pytest.mark.parametrize("args, fragment", [
    (["listen", "RUN", "--repeat", "abc"], "--repeat"),
    (["analyze", "RUN", "--at", "abc"], "--at"),
    (["analyze", "RUN", "--channel", "x"], "--channel"),
    (["listen", "RUN", "--axis", "w"], "--axis"),
    (["analyze", "RUN", "--frobnicate"], "--frobnicate"),
    (["nonsense"], "nonsense"),
], ids=["repeat_abc", "at_abc", "channel_x", "axis_w", "unknown_option", "unknown_command"])
def test_parse_errors_are_one_line_exit_2(run_file, args, fragment):
    args = [str(run_file[0]) if a == "RUN" else a for a in args]
    assert_one_line_error(run_cli(*args), fragment)


def test_an_unexpected_error_is_one_line_exit_70(monkeypatch, tmp_path):
    """A bug (here: the simulation the command calls raises a ValueError) is one line, exit 70."""
    import squeaklab.commands.simulate

    def broken(*args, **kwargs):
        raise ValueError("boom")

    monkeypatch.setattr(squeaklab.commands.simulate, "simulate", broken)
    assert_one_line_error(run_cli("simulate", "--out", tmp_path / "r.npz", "--quiet"), "internal error", code=70)


# --- signals -------------------------------------------------------------------------------

@pytest.mark.parametrize("signame, code", [("SIGINT", 130), ("SIGTERM", 143)])
def test_a_signal_mid_run_is_one_message_and_leaves_nothing(tmp_path, signame, code):
    import signal

    script = "import sys; from squeaklab.cli.main import main; sys.exit(main(sys.argv[1:]))"
    # RKF45 over three cycles: about ten seconds of integration, interrupted at its first progress line
    proc = subprocess.Popen([sys.executable, "-c", script, "simulate", "--out", str(tmp_path / "r.npz"),
                             "--set", "gait.cycles=3", "--set", "solver.method=rkf45"], stderr=subprocess.PIPE,
                            stdout=subprocess.PIPE, text=True, env=dict(os.environ, PYTHONUNBUFFERED="1"))
    first = proc.stderr.readline()
    assert "simulate" in first, first
    proc.send_signal(getattr(signal, signame))
    _, err = proc.communicate(timeout=60)
    err = first + err
    assert proc.returncode == code
    assert f"interrupted by {signame}" in err and "Traceback" not in err
    assert files_in(tmp_path) == []


def _analyze_until_the_figures(run_path: Path, out: Path, *extra: str) -> subprocess.Popen:
    """``analyze`` in a process of its own, returned once it has printed its answer line: it is
    drawing the figures then (the answer comes before any of them)."""
    script = "import sys; from squeaklab.cli.main import main; sys.exit(main(sys.argv[1:]))"
    proc = subprocess.Popen([sys.executable, "-c", script, "analyze", str(run_path), "--out", str(out), *extra],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env=dict(os.environ, PYTHONUNBUFFERED="1"))
    line = proc.stdout.readline()
    assert "drawing the figures" in line, line + proc.stderr.read()
    return proc


@pytest.mark.parametrize("overwrite", [False, True], ids=["new", "overwrite"])
@pytest.mark.parametrize("signame, code", [("SIGINT", 130), ("SIGTERM", 143)])
def test_a_report_interrupted_during_its_figures_leaves_no_folder_and_the_old_one_whole(
        tmp_path, run_file, signame, code, overwrite):
    import signal

    out = tmp_path / "rep"
    if overwrite:                                  # the user's previous, complete report
        out.mkdir()
        (out / "report.html").write_text("the previous report")
    before = files_in(tmp_path)
    proc = _analyze_until_the_figures(run_file[0], out, *(["--overwrite"] if overwrite else []))
    proc.send_signal(getattr(signal, signame))
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == code, err
    assert f"interrupted by {signame}; nothing was written, and what was there before is untouched" in err
    assert "Traceback" not in err
    assert files_in(tmp_path) == before
    if overwrite:
        assert (out / "report.html").read_text() == "the previous report"


def test_a_killed_report_leaves_only_a_temporary_folder_that_the_next_run_removes(tmp_path, run_file):
    import signal

    out = tmp_path / "rep"
    proc = _analyze_until_the_figures(run_file[0], out)
    proc.send_signal(signal.SIGKILL)
    proc.communicate(timeout=60)
    left = [p.name for p in tmp_path.iterdir()]
    assert len(left) == 1 and left[0].startswith(".sqk-") and not out.exists(), left
    result = run_cli("analyze", run_file[0], "--out", out, "--no-figures", "--quiet")
    assert result.exit_code == 0, result.output
    assert [p.name for p in tmp_path.iterdir()] == ["rep"]
    assert {p.name for p in out.iterdir()} == {"summary.json", "report.md", "report.html"}


def test_stale_temp_files_of_our_naming_are_removed_on_the_next_write(tmp_path):
    from squeaklab.base import files

    target = tmp_path / "out.txt"
    dead_pid = 2 ** 22 + 12345                    # above Linux's pid_max: no such process

    def named(pid, folder=False):
        prefix, _, rest = files.temp_path(target).name.partition(f"-{os.getpid()}-")
        path = tmp_path / f"{prefix}-{pid}-{rest}"
        path.mkdir() if folder else path.write_bytes(b"left behind")
        return path

    named(dead_pid), named(dead_pid, folder=True)
    live = named(os.getpid())                     # being written right now: kept
    other_target = tmp_path / files.temp_path(tmp_path / "other.txt").name.replace(f"-{os.getpid()}-",
                                                                                   f"-{dead_pid}-")
    other_target.write_bytes(b"another file's writer: not ours to judge")
    files.write_text(target, "hello")
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted([live.name, other_target.name, "out.txt"])


# --- help conventions ----------------------------------------------------------------------

COMMAND_NAMES = ["simulate", "analyze", "listen", "compare", "config", "stability", "sweep", "sweep-plot"]


@pytest.mark.parametrize("command", COMMAND_NAMES)
def test_help_follows_the_conventions(command):
    result = run_cli(command, "--help")
    assert result.exit_code == 0
    text = result.stdout
    for bad in ("<bool>", "<list[", "<str>", "<int>", "<float>", "<path>", "{", "analyse"):
        assert bad not in text, (bad, text)


def test_version_bare_command_and_axis_choices():
    assert run_cli("--version").stdout.strip() == f"squeaklab {squeaklab.__version__}"
    bare = run_cli()
    assert bare.exit_code == 0 and "Commands:" in bare.stdout
    assert "principal|x|y|z|tangential|xyz" in run_cli("listen", "--help").stdout


def test_impact_velocities_are_recorded_in_onset_order():
    run = squeaklab.simulate({"gait": {"period_s": 0.05}})
    onsets = run.metadata["impact_velocity_m_s"]
    first = onsets["onsets"][0]
    assert onsets["first_onset_m_s"] == first["approach_m_s"]
    assert [o["time_s"] for o in onsets["onsets"]] == sorted(o["time_s"] for o in onsets["onsets"])
    assert run.metadata["contact_onsets"] >= 1
    # the first onset is the drop through the clearance under gravity and heel-strike load
    assert 0 < onsets["first_onset_m_s"] < 1.0


# --- Python API ----------------------------------------------------------------------------

@pytest.mark.parametrize("kwargs, fragment", [
    ({"duration_s": -1}, "duration_s = -1"),
    ({"duration_s": float("nan")}, "duration_s = nan"),
    ({"duration_s": 0}, "duration_s = 0"),
    ({"start_time_s": float("nan")}, "start_time_s = nan"),
    ({"initial_position_m": (0, 0, 1)}, "initial_position_m"),
    ({"initial_position_m": (0, 0)}, "initial_position_m"),
    ({"overrides": ["friction.static"]}, "overrides"),
], ids=["duration_negative", "duration_nan", "duration_zero", "start_nan", "position_outside", "position_2d",
        "override_without_value"])
def test_python_api_names_its_parameter(kwargs, fragment):
    with pytest.raises(SqueaklabError) as caught:
        squeaklab.simulate(**kwargs)
    message = str(caught.value)
    assert fragment in message and "\n" not in message and "--" not in message


def test_library_errors_do_not_speak_cli(tmp_path, run_file):
    with pytest.raises(SqueaklabError) as caught:
        run_file[1].save(run_file[0])
    assert "overwrite=True" in str(caught.value) and "--overwrite" not in str(caught.value)


def test_result_repr_is_short(run_file):
    text = repr(run_file[1])
    assert len(text) < 300 and "\n" not in text and text.startswith("<Result") and "samples" in text


# --- structure -----------------------------------------------------------------------------

def test_every_result_array_has_a_unit_and_a_documented_shape():
    for spec in RESULT_ARRAYS:
        assert spec.width in (1, 3) and spec.unit is not None, spec


# --- bad input to the newer commands (issue 14) --------------------------------------------

SPEC_CASES = {
    "start_not_a_number": ('[[axis]]\nkey = "friction.static"\nstart = "a"\nstop = 0.3\ncount = 3\n',
                           "start and stop must be numbers"),
    "axis_not_a_list": ("axis = 5\n", "axis = 5: must be a list"),
    "values_not_a_list": ('[[axis]]\nkey = "friction.static"\nvalues = 0.2\n', "values = 0.2: must be a list"),
    "key_not_a_name": ('[[axis]]\nkeys = [["friction.static"]]\nvalues = [[0.1]]\n', "is not a key name"),
    "count_not_whole": ('[[axis]]\nkey = "friction.static"\nstart = 0.1\nstop = 0.3\ncount = 2.5\n',
                        "count a whole number"),
}


@pytest.mark.parametrize("body, fragment", SPEC_CASES.values(), ids=SPEC_CASES.keys())
def test_a_sweep_spec_of_the_wrong_types_is_one_line(tmp_path, body, fragment):
    spec = tmp_path / "spec.toml"
    spec.write_text(body)
    assert_one_line_error(run_cli("sweep", "--spec", spec, "--out", tmp_path / "s"), fragment)
    assert not (tmp_path / "s").exists()


@pytest.fixture(scope="module")
def small_sweep(tmp_path_factory):
    out = tmp_path_factory.mktemp("sweeps") / "small"
    result = run_cli("sweep", "--executor", "serial", "--set", "gait.period_s=0.06",
                     "--param", "friction.static=0.1,0.2", "--out", out, "--quiet")
    assert result.exit_code == 0, result.output
    return out


def _copy(folder: Path, tmp_path: Path) -> Path:
    import shutil

    return Path(shutil.copytree(folder, tmp_path / folder.name))


@pytest.mark.parametrize("damage, fragment", [
    (lambda f: (f / "sweep.json").write_text("[]"), "is not one squeaklab wrote"),
    (lambda f: (f / "sweep.json").write_text('{"identity": {"axes": [{"ke'), "cannot be read"),
    (lambda f: (f / "summary.csv").write_bytes(bytes(range(256)) * 4), "is not a CSV table"),
], ids=["manifest_a_list", "manifest_truncated", "table_garbage"])
def test_sweep_plot_of_a_damaged_folder_is_one_line(tmp_path, small_sweep, damage, fragment):
    folder = _copy(small_sweep, tmp_path)
    damage(folder)
    assert_one_line_error(run_cli("sweep-plot", folder, "friction.static", "max_penetration_m"), fragment)


def test_sweep_plot_of_a_sweep_without_figures_and_of_a_text_column(tmp_path, small_sweep):
    folder = _copy(small_sweep, tmp_path)
    result = run_cli("sweep-plot", folder, "friction.static", "max_penetration_m")
    assert result.exit_code == 0 and (folder / "figures" / "max_penetration_m_vs_friction.static.png").is_file()
    assert_one_line_error(run_cli("sweep-plot", folder, "friction.static", "config_hash"), "no numbers to plot")


def test_a_damaged_case_file_is_computed_again(tmp_path, small_sweep):
    folder = _copy(small_sweep, tmp_path)
    case = sorted((folder / "cases").glob("*.json"))[0]
    case.write_bytes(bytes(range(200, 256)) * 3)
    result = run_cli("sweep", "--executor", "serial", "--set", "gait.period_s=0.06",
                     "--param", "friction.static=0.1,0.2", "--out", folder)
    assert result.exit_code == 0, result.output
    assert "1 computed, 1 already done" in result.stdout
    json.loads(case.read_text())


@pytest.mark.parametrize("args, fragment", [
    (["simulate", "--out", ""], "--out '': is empty"),
    (["listen", "RUN", "--out", ""], "--out '': is empty"),
    (["analyze", "RUN", "--out", ""], "--out '': is empty"),
    (["stability", "--out", ""], "--out '': is empty"),
    (["sweep", "--param", "friction.static=0.1,0.2", "--out", ""], "--out '': is empty"),
    (["sweep", "--param", "friction.static=0.1,0.2", "--friction-range", "0.6:0.1", "--out", "X"],
     "--friction-range = '0.6:0.1': must satisfy 0 <= LOW < HIGH <= 2"),
    (["sweep", "--param", "friction.static=0.1,0.2", "--friction-range", "a:b", "--out", "X"],
     "must look like LOW:HIGH"),
    (["sweep", "--param", "implant.head_radius_m=0.014", "--critical-friction",
      "--critical-friction-method", "both", "--out", "X"], "--critical-friction-method = 'both'"),
    (["compare", "RUN", "--start", "3", "--end", "1", "--out", "EXISTING"], "--end 1.0: must be after the start"),
    (["simulate", "--set", "implant.foo=1"], "[implant] has head_radius_m"),
    (["analyze", "RUN", "--voicing-db", "10", "--out", "X"], "--voicing-db: applies to recordings"),
], ids=["simulate", "listen", "analyze", "stability", "sweep", "friction_range_reversed",
        "friction_range_text", "critical_method", "compare_window_first", "unknown_key_no_far_guess",
        "voicing_db_on_a_run"])
def test_arguments_are_checked_before_anything_else(tmp_path, run_file, args, fragment):
    (tmp_path / "EXISTING").mkdir()
    args = [str(run_file[0]) if a == "RUN" else str(tmp_path / a) if a in ("X", "EXISTING") else a for a in args]
    before = sorted(p.name for p in tmp_path.iterdir())
    assert_one_line_error(run_cli(*args), fragment)
    assert sorted(p.name for p in tmp_path.iterdir()) == before
