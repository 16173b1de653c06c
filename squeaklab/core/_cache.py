"""Where numba keeps its compiled-function cache.

numba writes its cache next to the source (``__pycache__``). An installed package is
often read-only (system site-packages, a container image), so we decide once, before
any ``@njit(cache=True)`` function is created:

1. ``NUMBA_CACHE_DIR`` set by the user: honoured as it is.
2. the package directory writable: numba's default in-tree cache.
3. otherwise: ``$XDG_CACHE_HOME/squeaklab/numba`` (``~/.cache/squeaklab/numba``).
"""
from __future__ import annotations

import os
from pathlib import Path

PACKAGE_DIR = Path(__file__).resolve().parent


def user_cache_dir() -> Path:
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "squeaklab" / "numba"


def _writable(directory: Path) -> bool:
    pycache = directory / "__pycache__"
    target = pycache if pycache.exists() else directory
    return os.access(target, os.W_OK | os.X_OK)


def choose_cache_dir(package_dir: Path = PACKAGE_DIR) -> str | None:
    """The cache directory to give numba, or None for numba's in-tree default."""
    if os.environ.get("NUMBA_CACHE_DIR"):
        return os.environ["NUMBA_CACHE_DIR"]
    if _writable(package_dir):
        return None
    return str(user_cache_dir())


def configure() -> str | None:
    chosen = choose_cache_dir()
    if chosen is not None:
        os.environ.setdefault("NUMBA_CACHE_DIR", chosen)
        import numba  # imported here so the env var is read if numba is new to the process

        # numba reads the env var at its own import; set the live value too in case
        # numba was imported before squeaklab.
        numba.config.CACHE_DIR = chosen
    return chosen
