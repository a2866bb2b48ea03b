"""The README's examples run as written: every Python block is executed (from the repository's
root, where the files it names are), and the numbers its comments quote are what it gives."""

import ast
import re
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
BLOCKS = re.findall(r"```python\n(.*?)```", (REPO / "README.md").read_text(), flags=re.S)


def test_the_readme_has_python_examples():
    assert BLOCKS


@pytest.mark.parametrize("code", BLOCKS, ids=[f"block {i}" for i in range(len(BLOCKS))])
def test_a_python_block_runs_and_gives_the_numbers_it_quotes(code, monkeypatch):
    monkeypatch.chdir(REPO)
    lines = code.splitlines()
    namespace: dict = {}
    checked = 0
    for stmt in ast.parse(code).body:
        exec(compile(ast.Module([stmt], []), "README", "exec"), namespace)  # the README's own code
        # `expr   # 0.0232 rev` quotes expr's value: it must be that, to the digits given
        quoted = re.search(r"#\s+(-?\d+\.\d+)\b", lines[stmt.end_lineno - 1])
        if isinstance(stmt, ast.Expr) and quoted:
            value = eval(compile(ast.Expression(stmt.value), "README", "eval"), namespace)
            digits = len(quoted.group(1).split(".")[1])
            assert round(value, digits) == float(quoted.group(1)), (ast.unparse(stmt), value)
            checked += 1
    assert checked >= 1 or "#" not in code
