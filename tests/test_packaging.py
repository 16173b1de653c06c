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


def test_the_readme_documents_the_result_schema_and_its_first_two_commands():
    from squeaklab.simulation.schema import RESULT_ARRAYS

    readme = (ROOT / "README.md").read_text()
    for spec in RESULT_ARRAYS:
        row = f"| `{spec.name}` | {spec.shape_text} | {spec.unit} |"
        assert row in readme, row
    blocks = readme.split("```bash\n")
    assert blocks[1].startswith("python3 -m venv .venv && . .venv/bin/activate && pip install -e \".[test]\"")
    assert blocks[2].startswith("python -m pytest -q\n")
    ci = (ROOT / ".ci" / "run").read_text()
    assert "python -m pytest -q" in ci
