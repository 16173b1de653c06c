"""The house rules of docs/architecture.md, checked on the source: which folder may import
which, where matplotlib may appear, what a compiled kernel module may import, and that a
sweep's columns are the typed results' fields."""
import ast
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "squeaklab"

# folder -> the folders it may import (the package root only for __version__); the data's way
ALLOWED = {
    "base": set(),
    "core": set(),
    "inputs": {"base", "core"},
    "simulation": {"base", "core", "inputs"},
    "linear": {"base", "core", "inputs"},
    "analysis": {"base", "core", "inputs", "linear"},
    "sound": {"base", "inputs", "simulation", "analysis"},
    "report": {"base", "inputs", "simulation", "analysis", "linear", "sound"},
    "sweep": {"base", "inputs", "simulation", "analysis", "linear", "report"},
    "commands": {"base", "inputs", "simulation", "analysis", "linear", "sound", "report", "sweep"},
}
FOLDERS = {p.name for p in PACKAGE.iterdir() if (p / "__init__.py").is_file()}


def _imports(path: Path):
    """Absolute names of the squeaklab modules (or packages) that ``path`` imports."""
    package = ["squeaklab", *path.parent.relative_to(PACKAGE).parts]
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package[:len(package) - (node.level - 1)]
                module = ".".join(base + ([node.module] if node.module else []))
            else:
                module = node.module or ""
            if module == "squeaklab":          # from .. import x: x may be a folder
                yield from (f"squeaklab.{a.name}" for a in node.names)
            elif module.startswith("squeaklab."):
                yield module
        elif isinstance(node, ast.Import):
            yield from (a.name for a in node.names if a.name.startswith("squeaklab"))


def _sources(folder: str):
    return sorted((PACKAGE / folder).glob("*.py"))


def test_every_folder_has_a_rule():
    assert set(ALLOWED) == FOLDERS


@pytest.mark.parametrize("folder", sorted(ALLOWED))
def test_imports_follow_the_data(folder):
    for path in _sources(folder):
        for module in _imports(path):
            if module == "squeaklab":          # the lazy public API, for simulate and friends
                continue
            target = module.split(".")[1]
            if target not in FOLDERS:
                assert target == "__version__", (path.name, module)
                continue
            assert target == folder or target in ALLOWED[folder], f"{folder}/{path.name} imports {module}"


def test_only_the_report_package_draws():
    for path in PACKAGE.rglob("*.py"):
        if path.parent.name == "report":
            continue
        text = path.read_text()
        assert "matplotlib" not in text.replace("report", ""), path


def _compiled_modules():
    """Every module that defines compiled functions (with ``core.jit``'s decorators): the core,
    and the analysis' ``_*_core``."""
    return [p for p in PACKAGE.rglob("*.py")
            if any(f"@{d}" in p.read_text() for d in ("kernel", "inline_kernel", "allocating_kernel", "implements"))]


def test_compiled_kernel_modules_import_only_numpy_numba_and_the_core():
    modules = _compiled_modules()
    assert {p.name for p in modules} >= {"rkf45.py", "rosenbrock.py", "model.py", "jacobian.py", "forcing.py",
                                          "_pitch_core.py", "_signal_core.py"}
    allowed = set(sys.stdlib_module_names) | {"numpy", "numba"}
    for path in modules + _sources("core"):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom) and node.level:
                module = node.module or ""
                inside_core = node.level == 1 and path.parent.name == "core"
                assert inside_core or module.startswith("core"), (path.name, module)
            elif isinstance(node, ast.ImportFrom):
                assert node.module.split(".")[0] in allowed, (path.name, node.module)
            elif isinstance(node, ast.Import):
                for alias in node.names:
                    assert alias.name.split(".")[0] in allowed, (path.name, alias.name)


def test_sweep_columns_are_the_typed_results_fields():
    from dataclasses import fields

    from squeaklab.analysis.run_analysis import DesignMetrics
    from squeaklab.analysis.squeak import SqueakRow
    from squeaklab.sweep.worker import RESULT_COLUMNS, RUN_COLUMNS

    expected = [f.name for f in fields(SqueakRow)] + [f.name for f in fields(DesignMetrics)] + list(RUN_COLUMNS)
    assert list(RESULT_COLUMNS) == expected
    assert len(set(RESULT_COLUMNS)) == len(RESULT_COLUMNS)


CLI = ROOT / "cli"


def test_the_cli_imports_only_the_standard_library_typer_and_squeaklab():
    allowed = set(sys.stdlib_module_names) | {"typer", "click", "squeaklab"}
    for path in sorted(CLI.glob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom) and not node.level:
                assert node.module.split(".")[0] in allowed, (path.name, node.module)
            elif isinstance(node, ast.Import):
                for alias in node.names:
                    assert alias.name.split(".")[0] in allowed, (path.name, alias.name)


def test_nothing_in_the_library_imports_the_cli():
    for path in PACKAGE.rglob("*.py"):
        for module in _imports(path):
            assert not module.startswith("squeaklab.cli"), (path.name, module)


def test_every_command_calls_one_library_function():
    """A command declares its options, calls one library function and prints (docs/architecture.md):
    its body imports exactly one name from the library."""
    tree = ast.parse((CLI / "main.py").read_text())
    commands = [node for node in tree.body if isinstance(node, ast.FunctionDef)
                and any(isinstance(d, ast.Call) and getattr(d.func, "attr", "") == "command"
                        for d in node.decorator_list)]
    assert len(commands) >= 8
    for command in commands:
        imported = [alias.name for node in ast.walk(command) if isinstance(node, ast.ImportFrom)
                    and (node.module or "").startswith("squeaklab") for alias in node.names]
        assert len(imported) == 1, (command.name, imported)


def test_the_analysis_does_not_import_scipy_signal():
    """``import scipy.signal`` costs about a second (it loads scipy.stats), a quarter of a whole
    report: the analysis and the report do without it (analysis.filters, spectral.welch_psd)."""
    import subprocess

    code = ("import sys, squeaklab.analysis.run_analysis, squeaklab.report.run_report, squeaklab.analysis.stem; "
            "print('scipy.signal' in sys.modules)")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert done.stdout.strip() == "False"


def test_ruff_finds_nothing():
    """The lint rules kept in pyproject.toml ([tool.ruff]) hold on every file."""
    import subprocess

    command = [sys.executable, "-m", "ruff", "check", "--no-cache", "--output-format", "concise", str(ROOT)]
    done = subprocess.run(command, capture_output=True, text=True, cwd=ROOT)
    assert done.returncode == 0, done.stdout + done.stderr


MAX_FUNCTION_CODE_LINES = 60


def _code_lines(lines: list[str], node: ast.FunctionDef) -> int:
    """A function's lines that hold code: not its docstring, blank lines or comments."""
    first = node.body[0]
    start = first.lineno
    if isinstance(first, ast.Expr) and isinstance(first.value, ast.Constant) and isinstance(first.value.value, str):
        start = first.end_lineno + 1
    return sum(1 for line in lines[start - 1:node.end_lineno] if line.strip() and not line.strip().startswith("#"))


def test_no_function_is_longer_than_sixty_code_lines():
    too_long = []
    for path in [*(ROOT / "squeaklab").rglob("*.py"), *(ROOT / "cli").rglob("*.py")]:
        source = path.read_text()
        lines = source.splitlines()
        for node in ast.walk(ast.parse(source)):
            if (isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef))
                    and (n := _code_lines(lines, node)) > MAX_FUNCTION_CODE_LINES):
                too_long.append(f"{path.relative_to(ROOT)}:{node.lineno} {node.name} ({n})")
    assert too_long == []
