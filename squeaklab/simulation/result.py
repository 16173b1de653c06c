"""The result of a simulation: named arrays in SI units plus JSON metadata, in one .npz.

Every array is described once, in ``schema.RESULT_ARRAYS``; ``load_result`` checks a file
against it (names, dtype, shapes, declared sizes, finite values, metadata) before loading,
so a damaged or foreign file ends in one ``ResultFileError`` line, never a traceback or a
giant allocation.
"""
from __future__ import annotations

import functools
import json
import math
import zipfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..base import files
from ..base.budget import check_memory, human_bytes
from ..base.errors import ResultFileError
from ..inputs.bodies import body_class
from .schema import DTYPE, MAX_METADATA_BYTES, METADATA_FIELDS, RESULT_ARRAYS, arrays_for

RESULT_SUFFIX = ".npz"


@dataclass
class Result:
    """A run's arrays (``result.position_m`` etc., see ``schema.RESULT_ARRAYS``) and metadata."""
    arrays: dict[str, np.ndarray]
    metadata: dict

    def __getattr__(self, name):
        arrays = self.__dict__.get("arrays", {})
        if name in arrays:
            return arrays[name]
        raise AttributeError(name)

    def __dir__(self):
        return sorted(set(super().__dir__()) | set(self.arrays))

    def __repr__(self) -> str:
        md = self.metadata
        n = len(self.arrays.get("time_s", ()))
        state = "complete" if self.complete else "incomplete"
        fs = md.get("sample_rate_Hz")
        rate = f" at {fs / 1e3:g} kHz" if isinstance(fs, (int, float)) else ""
        return (f"<Result {md.get('duration_s', float('nan')):.4g} s{rate}, {n} samples, {state}; "
                f"{len(self.arrays)} arrays: {', '.join(list(self.arrays)[:4])}, …>")

    @property
    def complete(self) -> bool:
        return bool(self.metadata.get("complete", False))

    def digest(self) -> str:
        """sha256 of every array (its name, then its bytes, in name order), 16 hex digits: the same
        run to the bit gives the same digest (a refactoring must keep it; a physics change does not)."""
        import hashlib

        h = hashlib.sha256()
        for key in sorted(self.arrays):
            h.update(key.encode())
            h.update(np.ascontiguousarray(self.arrays[key]).tobytes())
        return h.hexdigest()[:16]

    # Typed views, computed on first use; whoever made the Result with them at hand (simulate,
    # load_result) sets them (a cached_property may be assigned).
    @functools.cached_property
    def config(self):
        """The run's resolved config (a ``Config``; ``metadata["config"]`` is its plain data)."""
        from ..inputs.config import resolve_config

        return resolve_config(self.metadata["config"])

    @functools.cached_property
    def derived(self):
        """The run's derived constants (a ``Derived``; ``metadata["derived"]`` as stored)."""
        from ..inputs.parameters import Derived, derive

        try:
            return Derived(**self.metadata["derived"])
        except (KeyError, TypeError):      # a file without (or with older) derived constants
            return derive(self.config)

    def save(self, path: str | Path, overwrite: bool = False) -> Path:
        """Write atomically (see ``squeaklab.base.files``); an existing file is kept unless
        ``overwrite``."""
        path = files.check_output(path, overwrite=overwrite, suffixes=(RESULT_SUFFIX,), param="path")
        metadata = np.array(files.to_json(self.metadata, indent=None))
        return files.write_file(path, lambda fh: np.savez(fh, metadata=metadata, **self.arrays),
                                overwrite=overwrite)


def _fail(where: str, problem: str) -> ResultFileError:
    return ResultFileError(f"{where}: {problem}")


def _member_headers(zf: zipfile.ZipFile, where: str) -> dict[str, tuple[tuple, np.dtype]]:
    """Shape and dtype of every .npy member, with its declared size checked against the
    bytes actually stored (a header that promises more than the file holds is damage)."""
    headers = {}
    for info in zf.infolist():
        if not info.filename.endswith(".npy"):
            continue
        key = info.filename[:-4]
        with zf.open(info) as fh:
            try:
                version = np.lib.format.read_magic(fh)
                reader = (np.lib.format.read_array_header_1_0 if version == (1, 0)
                          else np.lib.format.read_array_header_2_0)
                shape, _, dtype = reader(fh)
            except ValueError as exc:
                raise _fail(where, f"array {key!r} has a damaged header ({exc})") from None
            header_bytes = fh.tell()
        if dtype.hasobject:
            raise _fail(where, f"array {key!r} holds Python objects; only numbers are read")
        declared = math.prod(shape) * dtype.itemsize
        if declared != info.file_size - header_bytes:
            raise _fail(where, f"array {key!r} declares {human_bytes(declared)} but the file holds "
                               f"{human_bytes(max(0, info.file_size - header_bytes))}; it is damaged")
        headers[key] = (shape, dtype)
    return headers


def _check_arrays(headers: dict, where: str) -> None:
    missing = [spec.name for spec in RESULT_ARRAYS if spec.name not in headers and not spec.body_array
               and not spec.film_array and not spec.edge_array]
    if missing or "metadata" not in headers:
        raise _fail(where, "not a complete squeaklab result; missing array(s) "
                           + ", ".join(missing + ([] if "metadata" in headers else ["metadata"])))
    n = None
    for spec in (spec for spec in RESULT_ARRAYS if spec.name in headers):
        shape, dtype = headers[spec.name]
        if dtype != np.dtype(DTYPE):
            raise _fail(where, f"array {spec.name!r} has dtype {dtype}; {DTYPE} expected")
        expected = "(N,)" if spec.width == 1 else f"(N, {spec.width})"
        if len(shape) != (1 if spec.width == 1 else 2) or (spec.width > 1 and shape[1] != spec.width):
            raise _fail(where, f"array {spec.name!r} has shape {shape}; {expected} expected")
        if n is None:
            n = shape[0]
        elif shape[0] != n:
            raise _fail(where, f"array {spec.name!r} has {shape[0]} samples; time_s has {n}")
    if n == 0:
        raise _fail(where, "holds no samples")
    shape, dtype = headers["metadata"]
    if dtype.kind != "U" or shape != () or dtype.itemsize > MAX_METADATA_BYTES:
        raise _fail(where, "its metadata is not a JSON text")


def _check_metadata(metadata, where: str):
    """The metadata, with its config filled in, and that config as a ``Config``."""
    from ..inputs.config import resolve_config
    from ..base.errors import SqueaklabError

    if not isinstance(metadata, dict):
        raise _fail(where, "its metadata is not a JSON object")
    for key, types in METADATA_FIELDS.items():
        value = metadata.get(key)
        if key == "schema_version" and value is None:
            continue            # files of squeaklab 0.1.0 have no schema version
        if (isinstance(value, bool) and bool not in types) or not isinstance(value, types):
            raise _fail(where, f"its metadata lacks {key!r} or it has the wrong type")
    if not (metadata["sample_rate_Hz"] > 0 and math.isfinite(metadata["sample_rate_Hz"])):
        raise _fail(where, f"its sample rate {metadata['sample_rate_Hz']!r} is not a positive number")
    solver = metadata["config"].get("solver")
    if isinstance(solver, dict) and solver.get("initial_state") == "centre":
        solver["initial_state"] = "center"      # the spelling of files written before 0.3.0
    try:
        config = resolve_config(metadata["config"])
    except SqueaklabError as exc:
        raise _fail(where, f"its config is not valid ({exc})") from None
    metadata["config"] = config.as_dict()
    return metadata, config


def load_result(path: str | Path, budget_MiB: float = 0.0) -> Result:
    """Read and validate a result written by ``Result.save`` (``squeaklab simulate``).

    Parameters
    ----------
    path : path to a ``.npz`` result file
    budget_MiB : float
        Memory the arrays may take, MiB; 0 = half of this machine's memory.

    Returns
    -------
    Result
        Every array of ``simulation.schema.RESULT_ARRAYS`` and the metadata; the config is
        validated again (``result.config``).

    Raises
    ------
    ResultFileError
        One line naming the file and what is wrong with it (missing or damaged arrays,
        wrong shapes, non-finite values, a bad config), checked before anything is loaded.
    """
    path = Path(path)
    where = repr(str(path))
    if not path.is_file():
        raise _fail(where, "no such file")
    try:
        with zipfile.ZipFile(path) as zf:
            headers = _member_headers(zf, where)
    except zipfile.BadZipFile:
        raise _fail(where, "not a readable squeaklab result (.npz): not a zip archive") from None
    except (OSError, EOFError, zipfile.LargeZipFile) as exc:
        raise _fail(where, f"not a readable squeaklab result (.npz): {type(exc).__name__}") from None
    _check_arrays(headers, where)
    total = sum(math.prod(s) * d.itemsize for s, d in headers.values())
    check_memory(total, f"loading {where}", budget_MiB)
    present = [spec for spec in RESULT_ARRAYS if spec.name in headers]
    try:
        with np.load(path, allow_pickle=False) as data:
            arrays = {spec.name: np.asarray(data[spec.name]) for spec in present}
            text = str(data["metadata"])
    except (zipfile.BadZipFile, ValueError, OSError, EOFError) as exc:
        raise _fail(where, f"not a readable squeaklab result (.npz): {type(exc).__name__}") from None
    for spec in present:
        if not np.all(np.isfinite(arrays[spec.name])):
            raise _fail(where, f"array {spec.name!r} holds NaN or infinite values")
    if np.any(np.diff(arrays["time_s"]) <= 0):
        raise _fail(where, "its times do not increase")
    try:
        metadata = json.loads(text)
    except json.JSONDecodeError:
        raise _fail(where, "its metadata is not valid JSON") from None
    metadata, config = _check_metadata(metadata, where)
    expected = [spec.name for spec in arrays_for(body_class(config.stem.model), config.friction.law,
                                                  bool(metadata.get("edge_contact", False)))]
    if sorted(expected) != sorted(arrays):
        missing = sorted(set(expected) - set(arrays)) or sorted(set(arrays) - set(expected))
        raise _fail(where, f"its arrays do not match its stem.model = {config.stem.model!r} and friction.law = "
                           f"{config.friction.law!r} ({', '.join(missing)})")
    arrays = {name: arrays[name] for name in expected}
    result = Result(arrays, metadata)
    result.config = config            # resolved once, by the check
    return result
