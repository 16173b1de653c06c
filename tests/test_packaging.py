"""The wheel must hold every package: an editable install would hide a missing one."""
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_every_package_directory_is_listed_in_pyproject():
    listed = set(tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]["packages"])
    found = {"squeaklab." + ".".join(p.parent.relative_to(ROOT / "squeaklab").parts)
             for p in (ROOT / "squeaklab").rglob("__init__.py")}
    found = {name.rstrip(".") for name in found} | {"squeaklab.cli"}
    assert found == listed
