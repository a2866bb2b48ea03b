"""The README's examples run as written: every Python block is executed (from the repository's
root, where the files it names are), and the numbers its comments quote are what it gives; every
shell block's commands run in order in a fresh directory (what CI runs instead, and how a real-time
command is checked without running for minutes, is said in ``_as_run_here``)."""

import ast
import re
import shlex
import shutil
import subprocess
import sys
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


# --- the shell blocks ------------------------------------------------------------------------------
SHELL_BLOCKS = re.findall(r"```sh\n(.*?)```", (REPO / "README.md").read_text(), flags=re.S)


def _commands(block: str) -> list[str]:
    """A block's commands: continuation lines joined, comments dropped."""
    text = block.replace("\\\n", " ")
    out = []
    for line in text.splitlines():
        cmd = re.sub(r"\s+#.*$", "", line).strip()
        if cmd and not cmd.startswith("#"):
            out.append(cmd)
    return out


def _as_run_here(cmd: str, bin_dir: Path) -> list[str] | None:
    """The command as the test runs it, or None if something else runs it:
    * ``pip install WHEEL``, ``make run|test``: CI runs them (``.ci/run``: ``make test``, and
      ``make wheel-check`` installs the wheel ``make wheel`` builds); here the wheel's name must be
      the one it builds and the make targets must exist (``make -n``);
    * ``cargo build --release ...``: the debug build of the same binaries (the ``heavecomp_rt``
      fixture) stands in, and ``target/release/`` is ``target/debug/``;
    * a real-time command runs as its start-up check: ``heavecomp-hil plant`` and
      ``heavecomp-rt run`` as ``check``, ``heavecomp-rt replay`` at 1000 × real time for 2 s."""
    cmd = cmd.removesuffix("&").strip()
    cmd = cmd.replace("target/release/", f"{bin_dir}/")
    argv = shlex.split(cmd)
    prog = Path(argv[0]).name
    if prog in ("pip", "make", "cargo"):
        return None
    if prog == "heavecomp":
        return [sys.executable, "-m", "heavecomp", *argv[1:]]
    if prog in ("heavecomp-hil", "heavecomp-rt") and argv[1] in ("plant", "run"):
        config = argv[argv.index("--config") + 1]
        return [str(bin_dir / prog), "check", "--config", config]
    if prog == "heavecomp-rt" and argv[1] == "replay":
        return [*argv, "--speed", "1000", "--duration-s", "2"]
    return argv


def test_the_readme_has_shell_examples():
    assert len(SHELL_BLOCKS) >= 5


def test_what_ci_runs_for_the_readme_exists():
    """The lines ``_as_run_here`` leaves to CI: the wheel's name, the make targets."""
    import heavecomp

    lines = [c for b in SHELL_BLOCKS for c in _commands(b)]
    wheels = [c.split()[2] for c in lines if c.startswith("pip install ")]
    assert wheels and all(w.startswith(f"heavecomp-{heavecomp.__version__}-cp311-abi3-") for w in wheels), wheels
    makes = [c.split()[1] for c in lines if c.startswith("make ")]
    assert {"run", "test"} <= set(makes)
    for target in makes:
        p = subprocess.run(["make", "-n", target], cwd=REPO, capture_output=True, text=True)
        assert p.returncode == 0, (target, p.stderr)


def test_every_shell_block_runs_in_order(tmp_path, heavecomp_rt):
    """Every command of every block, in the README's order, in one fresh directory holding the
    repository's examples (copied: a command may write there, as `keygen` does for the later blocks)
    and its test data, as a user in a clone would."""
    shutil.copytree(REPO / "examples", tmp_path / "examples")
    (tmp_path / "tests").symlink_to(REPO / "tests")
    ran = 0
    for i, block in enumerate(SHELL_BLOCKS):
        for cmd in _commands(block):
            argv = _as_run_here(cmd, heavecomp_rt.parent)
            if argv is None:
                continue
            p = subprocess.run(argv, cwd=tmp_path, capture_output=True, text=True, timeout=600)
            assert p.returncode == 0, f"block {i}: {cmd}\n{p.stderr}"
            ran += 1
    assert ran >= 15
