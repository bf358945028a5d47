"""The package's types: mypy's stubtest holds the stubs (the compiled module's _native.pyi and
the annotated modules) to the installed package, mypy --strict checks the package, and the
examples and tests type-check against it (through py.typed, as an IDE sees it)."""

import ast
import subprocess
import sys

import vs6d_sim
from conftest import REPO

CONFIG = str(REPO / "python" / "pyproject.toml")


def mypy(*args):
    """Run a mypy module (mypy or mypy.stubtest) on the installed package; its output on failure."""
    done = subprocess.run([sys.executable, "-m", *args], capture_output=True, text=True, cwd=REPO)
    assert done.returncode == 0, done.stdout + done.stderr
    return done.stdout


def test_stubs_match_the_installed_module():
    mypy("mypy.stubtest", "vs6d_sim", "--mypy-config-file", CONFIG)


def test_package_passes_mypy_strict():
    mypy("mypy", "--config-file", CONFIG, "--strict", "-p", "vs6d_sim")


def test_examples_and_tests_type_check_against_the_package():
    files = [str(p) for p in sorted((REPO / "python" / "examples").glob("*.py"))]
    mypy("mypy", "--config-file", CONFIG, "--check-untyped-defs", *files, str(REPO / "python" / "tests"))


def test_run_attributes_are_the_documented_arrays():
    """Each array of ``ARRAYS`` is a typed attribute of ``Run`` with the same description, so
    an IDE shows what the table says."""
    tree = ast.parse((REPO / "python" / "vs6d_sim" / "result.py").read_text())
    run = next(n for n in tree.body if isinstance(n, ast.ClassDef) and n.name == "Run")
    described = {}
    for node, after in zip(run.body, run.body[1:]):
        if isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            if ast.unparse(node.annotation) != "FloatArray":
                continue
            assert isinstance(after, ast.Expr) and isinstance(after.value, ast.Constant), node.target.id
            described[node.target.id] = after.value.value
    assert described == vs6d_sim.result.ARRAYS
