"""Sizes a reader can take in: no file of solver/, analysis/, reports/ over MAX_FILE_LINES lines, no function (or
method, nested ones counted on their own too) over MAX_FUNCTION_LINES, unless it is listed below with its reason."""
import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("solver", "analysis", "reports")
MAX_FILE_LINES = 600
MAX_FUNCTION_LINES = 120

# "path:function": why it stays long. Empty: nothing is exempt.
LONG_ALLOWED = {}


def source_files():
    return [p for pkg in PACKAGES for p in sorted((ROOT / pkg).rglob("*.py")) if "__pycache__" not in p.parts]


def long_functions(path):
    """(qualified name, lines) of every function in the file longer than MAX_FUNCTION_LINES."""
    out = []

    def walk(node, prefix):
        for child in ast.iter_child_nodes(node):
            if isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
                name = f"{prefix}{child.name}"
                if not isinstance(child, ast.ClassDef):
                    n = child.end_lineno - child.lineno + 1
                    if n > MAX_FUNCTION_LINES:
                        out.append((name, n))
                walk(child, name + ".")
            else:
                walk(child, prefix)
    walk(ast.parse(path.read_text()), "")
    return out


@pytest.mark.parametrize("path", source_files(), ids=lambda p: str(p.relative_to(ROOT)))
def test_file_and_functions_within_limits(path):
    rel = str(path.relative_to(ROOT))
    lines = len(path.read_text().splitlines())
    assert lines <= MAX_FILE_LINES or f"{rel}:" in LONG_ALLOWED, f"{rel}: {lines} lines > {MAX_FILE_LINES}"
    too_long = [(n, k) for n, k in long_functions(path) if f"{rel}:{n}" not in LONG_ALLOWED]
    assert not too_long, f"{rel}: functions over {MAX_FUNCTION_LINES} lines: {too_long}"


def test_the_counter_sees_a_long_nested_function(tmp_path):
    body = "\n".join(f"        x{i} = {i}" for i in range(MAX_FUNCTION_LINES + 1))
    f = tmp_path / "m.py"
    f.write_text(f"def outer():\n    def inner():\n{body}\n    return inner\n")
    names = [n for n, _ in long_functions(f)]
    assert names == ["outer", "outer.inner"]
