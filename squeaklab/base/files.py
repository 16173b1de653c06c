"""Every file squeaklab reads as input or writes as output goes through here.

Outputs are written atomically and never clobber what a user has:

* the content goes to a temporary name in the target's own folder, then is committed in
  one step: ``os.link`` (fails if the name exists) for a new file, ``renameat2`` with
  ``RENAME_NOREPLACE`` for a new folder, ``os.replace`` only when ``overwrite`` is set;
  so two runs writing the same name at once cannot both succeed, and an interrupted run
  leaves no half-written file under the final name;
* temporary names are short (``.sqk-<hash>-<pid>-<random>.part``), whatever the length of
  the target's name, and carry the writer's process id, so the next write to the same
  place removes the leftovers of a process that was killed (SIGKILL) while writing;
* a write fault (disk full, file size limit) becomes one ``WriteError`` and the
  temporary file is removed.

Inputs are read with a size cap, and only from regular files (``/dev/zero`` is refused).
"""
from __future__ import annotations

import ctypes
import errno
import hashlib
import json
import math
import os
import secrets
import shutil
import stat
import tempfile
from pathlib import Path
from typing import BinaryIO
from collections.abc import Callable, Iterable

import numpy as np

from .budget import human_bytes
from .errors import OutputError, SqueaklabError, WriteError, name

# every output this process has committed, in order (an interrupted command says what it kept)
_COMMITTED: list[Path] = []

TEMP_PREFIX = ".sqk-"
TEMP_SUFFIX = ".part"
OLD_SUFFIX = ".old"
_EXISTS = f"exists; pass {name('overwrite=True')} to replace it"


# --- inputs ------------------------------------------------------------------------------

def check_input(path: str | Path, param: str, what: str) -> os.stat_result:
    """A one-line error unless ``path`` is an existing regular file; its stat otherwise (so a
    command can check every input before it spends time on the first)."""
    path = Path(path)
    try:
        info = path.stat()
    except FileNotFoundError:
        raise SqueaklabError(f"{name(param)} {str(path)!r}: no such file") from None
    except OSError as exc:
        raise SqueaklabError(f"{name(param)} {str(path)!r}: cannot be read ({exc.strerror})") from None
    if stat.S_ISDIR(info.st_mode):
        raise SqueaklabError(f"{name(param)} {str(path)!r}: is a directory, not {what}")
    if not stat.S_ISREG(info.st_mode):
        raise SqueaklabError(f"{name(param)} {str(path)!r}: is not a regular file ({what} expected)")
    return info


def read_input(path: str | Path, limit_bytes: int, param: str, what: str) -> bytes:
    """The bytes of a regular file of at most ``limit_bytes``; a one-line error otherwise."""
    path = Path(path)
    info = check_input(path, param, what)
    if info.st_size > limit_bytes:
        raise SqueaklabError(f"{name(param)} {str(path)!r}: is {human_bytes(info.st_size)}; {what} may "
                             f"be at most {human_bytes(limit_bytes)}")
    try:
        with path.open("rb") as fh:
            data = fh.read(limit_bytes + 1)
    except OSError as exc:
        raise SqueaklabError(f"{name(param)} {str(path)!r}: cannot be read ({exc.strerror})") from None
    if len(data) > limit_bytes:    # grew while we looked
        raise SqueaklabError(f"{name(param)} {str(path)!r}: {what} may be at most {human_bytes(limit_bytes)}")
    return data


# --- output names --------------------------------------------------------------------------

def output_path(out: str | Path | None, default_name: str, default_dir: str | Path = ".") -> Path:
    """Where an output goes: ``out`` itself, or ``default_name`` inside ``out`` when that
    names a folder (an existing one, or any path ending in a slash), or inside
    ``default_dir`` when ``out`` is None."""
    if out is None:
        return Path(default_dir) / default_name
    text = os.fspath(require_name(out))
    if text.endswith(os.sep) or Path(text).is_dir():
        return Path(text) / default_name
    return Path(text)


def require_name(out, param: str = "out"):
    """``out`` itself, unless it is an empty name (which ``Path`` would read as the current
    folder: ``--out ''`` must not write over ``.``)."""
    if isinstance(out, str) and not out.strip():
        raise OutputError(out, "is empty; give a file or folder name", param)
    return out


def _same_file(a: Path, b: Path) -> bool:
    try:
        return os.path.samefile(a, b)
    except OSError:
        return os.path.abspath(a) == os.path.abspath(b)


def check_output(path: str | Path, *, overwrite: bool = False, folder: bool = False,
                 inputs: Iterable[str | Path] = (), suffixes: tuple[str, ...] = (),
                 param: str = "out") -> Path:
    """Refuse, before any work is done, an output that could not or should not be written:
    one that exists (unless ``overwrite``), is one of the command's ``inputs``, has the
    wrong kind (a folder where a file goes, or the reverse) or suffix, or whose parent
    folder is missing or not writable."""
    path = Path(require_name(path, param))
    if suffixes and path.suffix.lower() not in suffixes:
        raise OutputError(path, f"must end in {' or '.join(suffixes)}", param)
    for source in inputs:
        if source is not None and _same_file(path, Path(source)):
            raise OutputError(path, "is an input of this command; choose another name", param)
    if path.exists() or path.is_symlink():
        if folder and not path.is_dir():
            raise OutputError(path, "is a file, not a folder", param)
        if not folder and path.is_dir():
            raise OutputError(path, "is a folder; give a file name", param)
        if not overwrite:
            raise OutputError(path, _EXISTS, param)
    parent = path.parent
    if not parent.is_dir():
        raise OutputError(path, f"folder {str(parent)!r} does not exist", param)
    if len(os.fsencode(path.name)) > 255:
        raise OutputError(path, "the name is longer than 255 bytes", param)
    try:
        tempfile.TemporaryFile(dir=parent).close()
    except OSError:
        raise OutputError(path, f"folder {str(parent)!r} is not writable", param) from None
    return path


# --- temporary names and their leftovers ----------------------------------------------------

def _digest(target: Path) -> str:
    return hashlib.sha1(os.fsencode(target.name)).hexdigest()[:8]


def temp_path(target: Path, suffix: str = TEMP_SUFFIX) -> Path:
    """A short, unique temporary name beside ``target`` that says whose it is."""
    return target.parent / (f"{TEMP_PREFIX}{_digest(target)}-{os.getpid()}-"
                            f"{secrets.token_hex(3)}{suffix}")


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def remove_stale_temps(target: Path) -> int:
    """Remove the temporary files and folders that writers of ``target`` left when they
    were killed (their process is gone). Returns how many were removed."""
    prefix = f"{TEMP_PREFIX}{_digest(target)}-"
    removed = 0
    try:
        entries = list(os.scandir(target.parent))
    except OSError:
        return 0
    for entry in entries:
        if not entry.name.startswith(prefix):
            continue
        try:
            pid = int(entry.name[len(prefix):].split("-", 1)[0])
        except ValueError:
            continue
        if pid == os.getpid() or _alive(pid):
            continue
        if entry.is_dir(follow_symlinks=False):
            shutil.rmtree(entry.path, ignore_errors=True)
        else:
            Path(entry.path).unlink(missing_ok=True)
        removed += 1
    return removed


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


# --- commits -------------------------------------------------------------------------------

_RENAME_NOREPLACE = 1
_AT_FDCWD = -100


def _renameat2():
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        function = libc.renameat2
    except (OSError, AttributeError):
        return None
    function.argtypes = [ctypes.c_int, ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_uint]
    return function


_RENAMEAT2 = _renameat2()


def rename_no_replace(source: Path, target: Path) -> None:
    """Rename, failing with FileExistsError if ``target`` exists (even an empty folder,
    which a plain rename would silently replace)."""
    if _RENAMEAT2 is not None:
        if _RENAMEAT2(_AT_FDCWD, os.fsencode(source), _AT_FDCWD, os.fsencode(target),
                      _RENAME_NOREPLACE) == 0:
            return
        err = ctypes.get_errno()
        if err == errno.EEXIST:
            raise FileExistsError(err, os.strerror(err), str(target))
        if err not in (errno.EINVAL, errno.ENOSYS, errno.EOPNOTSUPP):
            raise OSError(err, os.strerror(err), str(target))
    if os.path.lexists(target):   # no atomic no-replace rename here: the best we can do
        raise FileExistsError(errno.EEXIST, "File exists", str(target))
    os.rename(source, target)


def _commit_file(tmp: Path, target: Path, overwrite: bool) -> None:
    if overwrite:
        os.replace(tmp, target)
        return
    try:
        os.link(tmp, target)
    except FileExistsError:
        raise
    except OSError:                       # a file system without hard links
        rename_no_replace(tmp, target)
        return
    tmp.unlink()


def _raise_as_fault(exc: BaseException, target: Path) -> None:
    """A write fault of the system (disk full, file size limit) as one WriteError line; our
    own OutputError and everything else (interrupts included) pass through unchanged."""
    if isinstance(exc, OSError) and not isinstance(exc, OutputError):
        raise WriteError(target, f"could not be written ({exc.strerror or exc})") from None


def _write_temp(target: Path, write: Callable[[BinaryIO], None]) -> Path:
    tmp = temp_path(target)
    fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666 & ~_umask())
    try:
        with os.fdopen(fd, "wb") as fh:
            write(fh)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    return tmp


def write_files(items: list[tuple[Path, Callable[[BinaryIO], None]]], *,
                overwrite: bool = False) -> list[Path]:
    """Write several files all or nothing (a WAV and its sidecar): each ``write(fh)``
    fills its own temporary file, then all are committed; a failure removes every
    temporary file and every file this call already committed."""
    targets = [Path(p) for p, _ in items]
    for target in targets:
        check_output(target, overwrite=overwrite)
        remove_stale_temps(target)
    temps: list[Path] = []
    committed: list[Path] = []
    current = targets[0]
    try:
        for current, (_, write) in zip(targets, items):
            temps.append(_write_temp(current, write))
        for tmp, current in zip(temps, targets):
            try:
                _commit_file(tmp, current, overwrite)
            except FileExistsError:
                raise OutputError(current, _EXISTS) from None
            committed.append(current)
    except BaseException as exc:
        _undo(temps, committed)
        _raise_as_fault(exc, current)
        raise
    _COMMITTED.extend(targets)
    return targets


def committed_count() -> int:
    """How many outputs this process has committed so far."""
    return len(_COMMITTED)


def committed_since(count: int) -> list[Path]:
    """The outputs this process committed after the first ``count`` (``committed_count()``)."""
    return list(_COMMITTED[count:])


def _undo(temps: list[Path], committed: list[Path]) -> None:
    for tmp in temps:
        tmp.unlink(missing_ok=True)
    for target in committed:
        target.unlink(missing_ok=True)


def write_file(path: str | Path, write: Callable[[BinaryIO], None], *,
               overwrite: bool = False) -> Path:
    """Write one file atomically through ``write(fh)``."""
    return write_files([(Path(path), write)], overwrite=overwrite)[0]


def write_bytes(path: str | Path, data: bytes, *, overwrite: bool = False) -> Path:
    return write_file(path, lambda fh: fh.write(data), overwrite=overwrite)


def write_text(path: str | Path, text: str, *, overwrite: bool = False) -> Path:
    return write_bytes(path, text.encode("utf-8"), overwrite=overwrite)


def write_folder(path: str | Path, fill: Callable[[Path], None], *,
                 overwrite: bool = False) -> Path:
    """Build a folder with ``fill(tmp_folder)`` beside ``path``, then move it into place
    in one rename; with ``overwrite`` an existing folder is swapped out and removed."""
    target = check_output(path, overwrite=overwrite, folder=True)
    remove_stale_temps(target)
    tmp = temp_path(target)
    os.mkdir(tmp, 0o777 & ~_umask())
    try:
        fill(tmp)
        try:
            rename_no_replace(tmp, target)
        except FileExistsError:
            if not overwrite:
                raise OutputError(target, _EXISTS) from None
            old = temp_path(target, OLD_SUFFIX)
            os.rename(target, old)
            try:
                rename_no_replace(tmp, target)
            except BaseException:
                os.rename(old, target)
                raise
            shutil.rmtree(old, ignore_errors=True)
    except BaseException as exc:
        shutil.rmtree(tmp, ignore_errors=True)
        _raise_as_fault(exc, target)
        raise
    _COMMITTED.append(target)
    return target


# --- JSON ----------------------------------------------------------------------------------

def json_ready(value):
    """Plain JSON types: numpy scalars and arrays converted, NaN and inf as null, typed
    results and configs by their ``as_dict()``."""
    if callable(getattr(value, "as_dict", None)):
        return json_ready(value.as_dict())
    if isinstance(value, dict):
        return {str(k): json_ready(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [json_ready(v) for v in value]
    if isinstance(value, np.ndarray):
        return json_ready(value.tolist())
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        return float(value) if math.isfinite(float(value)) else None
    return value


def to_json(value, indent: int | None = 2) -> str:
    """Strict JSON (no NaN or Infinity literals), keys sorted."""
    return json.dumps(json_ready(value), indent=indent, sort_keys=True, allow_nan=False)
