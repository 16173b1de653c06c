"""Where the compiled core is cached."""
import os
import subprocess
import sys
from pathlib import Path

from squeaklab.core import _cache


def test_user_setting_wins(monkeypatch, tmp_path):
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path))
    assert _cache.choose_cache_dir() == str(tmp_path)


def test_read_only_package_falls_back_to_the_user_cache(monkeypatch, tmp_path):
    monkeypatch.delenv("NUMBA_CACHE_DIR", raising=False)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    monkeypatch.setattr(_cache.os, "access", lambda *a, **k: False)
    assert _cache.choose_cache_dir() == str(tmp_path / "squeaklab" / "numba")
    monkeypatch.setattr(_cache.os, "access", lambda *a, **k: True)
    assert _cache.choose_cache_dir() is None        # numba's own in-tree cache


def test_compiled_functions_are_cached_in_numba_cache_dir(tmp_path):
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path))
    code = ("import numpy as np; from squeaklab.core.forcing import eval_forcing_rate;"
            "out = np.empty(1); eval_forcing_rate(0.1, np.zeros((4, 6, 4)), 4.0, 3, out, 0, 1)")
    subprocess.run([sys.executable, "-c", code], env=env, check=True, timeout=120)
    assert any(p.suffix == ".nbi" for p in Path(tmp_path).rglob("*"))
