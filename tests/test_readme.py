"""The README is a contract: every shell example after the two set-up commands runs, in order,
in one fresh folder, and every Python block runs; what they write is ignored by git.

Only the size changes: commands that take ``--set`` get ``gait.period_s=0.1`` added (a
100 ms cycle), so the whole README runs in about a minute; the commands are otherwise the
README's own. ``patient.wav``, the one input the README assumes, is made here: a 2.5 kHz
squeak with two harmonics in noise.
"""
import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import soundfile

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()
BLOCKS = re.findall(r"```(\w+)\n(.*?)```", README, re.S)
SMALL = ("--set", "gait.period_s=0.1")
TAKES_SET = {"simulate", "stability", "sweep"}


def shell_commands() -> list[str]:
    """Every command line of the bash blocks after the install and test commands."""
    lines = []
    for lang, body in [b for b in BLOCKS if b[0] == "bash"][2:]:
        for line in body.replace("\\\n", " ").splitlines():
            if line.strip():
                lines.append(line)
    return lines


def smaller(line: str) -> str:
    words = shlex.split(line, comments=True)
    if len(words) >= 2 and words[0] == "squeaklab" and words[1] in TAKES_SET:
        words += SMALL
    text = shlex.join(words)
    return text.replace("' > '", " > ").replace(" '>' ", " > ")


def _patient_wav(path: Path, fs: int = 48_000, seconds: float = 4.0) -> None:
    t = np.arange(int(fs * seconds)) / fs
    tone = sum(0.3 / h * np.sin(2 * np.pi * 2500 * h * t) for h in (1, 2, 3))
    noise = 0.01 * np.random.default_rng(1).standard_normal(t.size)
    soundfile.write(path, (tone + noise).astype(np.float32), fs)


@pytest.fixture(scope="module")
def readme_folder(tmp_path_factory):
    folder = tmp_path_factory.mktemp("readme")
    _patient_wav(folder / "patient.wav")
    return folder


def test_the_readme_has_examples_to_run():
    assert len(shell_commands()) >= 15 and sum(lang == "python" for lang, _ in BLOCKS) >= 2


def test_every_shell_example_runs_in_order(readme_folder):
    env = dict(os.environ, PYTHONWARNINGS="ignore")
    bindir = Path(sys.executable).parent
    env["PATH"] = f"{bindir}{os.pathsep}{env.get('PATH', '')}"
    for line in shell_commands():
        command = smaller(line)
        done = subprocess.run(["bash", "-c", command], cwd=readme_folder, env=env, capture_output=True,
                              text=True, timeout=300)
        assert done.returncode == 0, f"{command}\n{done.stderr}"
        assert "warning" not in done.stderr.lower(), f"{command}\n{done.stderr}"


def test_every_python_block_runs(readme_folder, monkeypatch):
    monkeypatch.chdir(readme_folder)
    namespace = {"__name__": "__main__"}
    for lang, body in BLOCKS:
        if lang == "python":
            exec(compile(body, "README.md", "exec"), namespace)


def test_what_the_readme_writes_is_ignored_by_git(readme_folder):
    """Everything the examples wrote (in their own folder) would be ignored in the repository
    (``audio_out/`` is tracked for its .gitkeep: the WAVs in it must be ignored)."""
    written = []
    for path in sorted(readme_folder.iterdir()):
        if path.name == "patient.wav":
            continue
        if path.name == "audio_out":
            written += [f"audio_out/{p.name}" for p in path.iterdir()]
        else:
            written.append(path.name + ("/" if path.is_dir() else ""))
    assert written
    done = subprocess.run(["git", "check-ignore", "--no-index", *written], cwd=ROOT, capture_output=True,
                          text=True)
    ignored = set(done.stdout.split())
    assert set(written) <= ignored, sorted(set(written) - ignored)
