"""The result of a simulation: named arrays in SI units plus JSON metadata, in one .npz."""
from __future__ import annotations

import json
import os
import tempfile
import zipfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .errors import OutputError, ResultFileError

# The arrays every result holds (later tools read exactly these names).
RESULT_ARRAYS = (
    "time_s", "position_m", "velocity_m_s", "acceleration_m_s2", "penetration_m",
    "normal_force_N", "friction_force_N", "sliding_velocity_m_s", "contact_normal",
    "load_N", "angular_velocity_rad_s", "moment_Nm", "contact_radius_m", "contact_pressure_Pa",
)
# Also written: the penetration rate, the delta-dot(-) in force at each sample, and the
# gait angles (flexion, abduction, internal rotation) so a head-fixed point can be tracked.
EXTRA_ARRAYS = ("penetration_rate_m_s", "impact_velocity_m_s", "gait_angles_deg")


@dataclass
class Result:
    arrays: dict[str, np.ndarray]
    metadata: dict

    def __getattr__(self, name):
        arrays = self.__dict__.get("arrays", {})
        if name in arrays:
            return arrays[name]
        raise AttributeError(name)

    def __dir__(self):
        return sorted(set(super().__dir__()) | set(self.arrays))

    @property
    def complete(self) -> bool:
        return bool(self.metadata.get("complete", False))

    def save(self, path: str | Path, overwrite: bool = False) -> Path:
        """Write atomically: a temporary file in the target directory, then a rename."""
        path = check_output_path(path, overwrite)
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".part", dir=path.parent)
        try:
            with os.fdopen(fd, "wb") as fh:
                np.savez(fh, metadata=np.array(json.dumps(self.metadata, sort_keys=True)),
                         **self.arrays)
            os.chmod(tmp, 0o666 & ~_umask())   # mkstemp makes 0600; a result is an ordinary file
            os.replace(tmp, path)
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise
        return path


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def check_parent_writable(path: Path, overwrite: bool) -> Path:
    """Refuse an existing ``path`` unless ``overwrite``, and a parent directory that is
    missing or not writable (files and report folders alike)."""
    if path.exists() and not overwrite:
        raise OutputError(f"--out {str(path)!r}: exists; pass --overwrite to replace it")
    parent = path.parent if str(path.parent) else Path(".")
    if not parent.is_dir():
        raise OutputError(f"--out {str(path)!r}: directory {str(parent)!r} does not exist")
    try:
        tempfile.TemporaryFile(dir=parent).close()
    except OSError:
        raise OutputError(f"--out {str(path)!r}: directory {str(parent)!r} is not writable") from None
    return path


def check_output_path(path: str | Path, overwrite: bool) -> Path:
    """An output file: not a directory, and see ``check_parent_writable``."""
    path = Path(path)
    if path.is_dir():
        raise OutputError(f"--out {str(path)!r}: is a directory; give a file name")
    return check_parent_writable(path, overwrite)


def load_result(path: str | Path) -> Result:
    """Read a result written by ``Result.save`` (``squeaklab simulate``)."""
    path = Path(path)
    where = f"{str(path)!r}"
    if not path.is_file():
        raise ResultFileError(f"{where}: no such file")
    try:
        with np.load(path, allow_pickle=False) as data:
            names = set(data.files)
            missing = [n for n in RESULT_ARRAYS + ("metadata",) if n not in names]
            if missing:
                raise ResultFileError(f"{where}: not a complete squeaklab result; missing "
                                      f"array(s) {', '.join(missing)}")
            arrays = {n: data[n] for n in data.files if n != "metadata"}
            metadata = json.loads(str(data["metadata"]))
    except ResultFileError:
        raise
    except (zipfile.BadZipFile, ValueError, OSError, EOFError, KeyError) as exc:
        raise ResultFileError(f"{where}: not a readable squeaklab result (.npz): "
                              f"{type(exc).__name__}") from None
    n = arrays["time_s"].shape[0]
    bad = [k for k, v in arrays.items() if v.shape[:1] != (n,)]
    if bad:
        raise ResultFileError(f"{where}: array(s) {', '.join(bad)} do not match time_s in length")
    return Result(arrays, metadata)
