"""getup_core is pure: numpy and the standard library only, no I/O."""
import ast
import sys
from pathlib import Path

CORE = Path(__file__).resolve().parents[1] / "getup_core"
ALLOWED = set(sys.stdlib_module_names) | {"numpy", "getup_core"}
FORBIDDEN_STDLIB = {"socket", "subprocess", "threading", "multiprocessing", "asyncio", "io", "pathlib", "os", "shutil"}
FORBIDDEN_CALLS = {"open", "print", "input"}


def _modules():
    for path in sorted(CORE.glob("*.py")):
        yield path, ast.parse(path.read_text(encoding="utf-8"), filename=str(path))


def test_core_imports_only_numpy_and_stdlib():
    for path, tree in _modules():
        for node in ast.walk(tree):
            names = []
            if isinstance(node, ast.Import):
                names = [a.name.split(".")[0] for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.level == 0:
                names = [node.module.split(".")[0]]
            for n in names:
                assert n in ALLOWED, f"{path.name} imports {n}"
                assert n not in FORBIDDEN_STDLIB, f"{path.name} imports {n} (I/O or concurrency)"


def test_core_does_no_io():
    for path, tree in _modules():
        for node in ast.walk(tree):
            if isinstance(node, ast.Call) and isinstance(node.func, ast.Name):
                assert node.func.id not in FORBIDDEN_CALLS, f"{path.name} calls {node.func.id}()"
