"""Result files: round trip and the refusal of what is not one."""
import numpy as np
import pytest

import squeaklab
from squeaklab.base.errors import OutputError, ResultFileError
from squeaklab.simulation.result import RESULT_ARRAYS


@pytest.fixture(scope="module")
def short_run():
    return squeaklab.simulate(duration_s=0.005)


def test_round_trip_keeps_every_array_and_the_metadata(tmp_path, short_run):
    path = short_run.save(tmp_path / "r.npz")
    back = squeaklab.load_result(path)
    assert set(back.arrays) == set(short_run.arrays) == {s.name for s in RESULT_ARRAYS
                                                         if not (s.body_array or s.film_array or s.edge_array)}
    for name in short_run.arrays:
        assert np.array_equal(getattr(back, name), short_run.arrays[name]), name
    assert back.metadata == short_run.metadata | {}      # JSON-clean
    n = back.time_s.size
    for name in ("position_m", "velocity_m_s", "acceleration_m_s2", "friction_force_N",
                 "sliding_velocity_m_s", "contact_normal", "load_N", "angular_velocity_rad_s",
                 "moment_Nm"):
        assert getattr(back, name).shape == (n, 3), name


def test_saved_file_has_ordinary_permissions(tmp_path, short_run):
    import os
    path = short_run.save(tmp_path / "r.npz")
    mask = os.umask(0)
    os.umask(mask)
    assert path.stat().st_mode & 0o777 == 0o666 & ~mask


def test_save_refuses_to_overwrite(tmp_path, short_run):
    path = short_run.save(tmp_path / "r.npz")
    with pytest.raises(OutputError, match="exists"):
        short_run.save(path)
    short_run.save(path, overwrite=True)


@pytest.mark.parametrize("content, fragment", [
    (b"", "not a readable squeaklab result"),
    (b"hello, not a zip", "not a readable squeaklab result"),
])
def test_not_a_result(tmp_path, content, fragment):
    path = tmp_path / "x.npz"
    path.write_bytes(content)
    with pytest.raises(ResultFileError, match=fragment):
        squeaklab.load_result(path)


def test_truncated_and_incomplete_results(tmp_path, short_run):
    path = short_run.save(tmp_path / "r.npz")
    data = path.read_bytes()
    cut = tmp_path / "cut.npz"
    cut.write_bytes(data[: len(data) // 2])
    with pytest.raises(ResultFileError):
        squeaklab.load_result(cut)
    partial = tmp_path / "partial.npz"
    np.savez(partial, time_s=short_run.time_s)
    with pytest.raises(ResultFileError, match="missing array"):
        squeaklab.load_result(partial)
    with pytest.raises(ResultFileError, match="no such file"):
        squeaklab.load_result(tmp_path / "nothing.npz")
