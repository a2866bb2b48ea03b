"""The Python package is layered: no module imports one that imports it back (function-level imports
included — an import inside a function still makes a cycle)."""

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "python" / "heavecomp"


def _module(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _imports(path: Path) -> set[str]:
    """The heavecomp modules a file imports, anywhere in it."""
    modules = {_module(p) for p in PACKAGE.rglob("*.py")}
    out = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("heavecomp"):
            names = [f"{node.module}.{a.name}" for a in node.names]
            out |= {n for n in names if n in modules} or {node.module}
        elif isinstance(node, ast.Import):
            out |= {a.name for a in node.names if a.name.startswith("heavecomp")}
    return {m for m in out if m in modules} - {_module(path)}


def _graph() -> dict[str, set[str]]:
    graph = {_module(p): _imports(p) for p in PACKAGE.rglob("*.py")}
    # a package's __init__ re-exports its modules: importing a submodule runs it, not the reverse
    return {m: {d for d in deps if not m.startswith(d + ".")} for m, deps in graph.items()}


def test_the_package_has_no_import_cycle():
    graph = _graph()
    state: dict[str, int] = {}
    cycle: list[str] = []

    def visit(m: str, path: list[str]) -> bool:
        state[m] = 1
        for d in sorted(graph.get(m, ())):
            if state.get(d) == 1:
                cycle.extend([*path[path.index(d) :], d] if d in path else [m, d])
                return True
            if state.get(d) is None and visit(d, [*path, d]):
                return True
        state[m] = 2
        return False

    for m in sorted(graph):
        if state.get(m) is None and visit(m, [m]):
            break
    assert not cycle, " → ".join(cycle)


def test_one_runner():
    # the closed loop's runner is Rust's (heavecomp_sim::runner); the package has no second one
    assert not list(PACKAGE.rglob("runner.py"))
