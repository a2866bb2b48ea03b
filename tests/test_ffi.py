"""The C interface: a C program using the generated header drives the same control loop as the
Rust one and produces bit-identical commands (thesis future work 4: one implementation)."""

import shutil
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]


def _run(cmd, **kw):
    return subprocess.run(cmd, cwd=REPO, capture_output=True, text=True, timeout=600, **kw)


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    if not (shutil.which("cargo") and (shutil.which("cc") or shutil.which("gcc"))):
        pytest.skip("needs cargo and a C compiler")
    b = _run(["cargo", "build", "-q", "-p", "heavecomp-ffi", "--lib", "--examples"])
    assert b.returncode == 0, b.stderr
    exe = tmp_path_factory.mktemp("c") / "loop"
    cc = shutil.which("cc") or shutil.which("gcc")
    c = _run(
        [cc, "-O2", "-std=c11", "-Wall", "-Wextra", "-Werror", "-Icrates/heavecomp-ffi/include", "examples/c/loop.c",
         "-Ltarget/debug", "-l:libheavecomp_ffi.a", "-lm", "-lpthread", "-ldl", "-o", str(exe)]
    )  # fmt: skip
    assert c.returncode == 0, c.stderr
    return exe


def test_header_is_generated_and_declares_the_api():
    h = (REPO / "crates/heavecomp-ffi/include/heavecomp.h").read_text()
    for name in ("hc_loop_new", "hc_loop_step", "hc_loop_valve_output", "hc_loop_reset", "hc_loop_free"):
        assert name in h


def test_c_program_matches_the_rust_loop(built):
    c = _run([str(built)])
    assert c.returncode == 0, c.stderr
    assert "refused as expected: mpc.nc = 9 is out of range" in c.stderr
    r = _run([str(REPO / "target/debug/examples/rust_loop")])
    assert r.returncode == 0, r.stderr
    parse = lambda text: [tuple(float(x) for x in line.split()) for line in text.splitlines()]  # noqa: E731
    rows_c, rows_r = parse(c.stdout), parse(r.stdout)
    assert len(rows_c) == len(rows_r) == 200
    assert rows_c == rows_r  # the same numbers to the printed 13 digits: one implementation
