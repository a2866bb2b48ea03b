"""Shared fixtures. The real-record tests read the full records when ../shared/data (or
$HEAVECOMP_SHARED_DATA) is there, else the samples shipped in tests/data (each test uses only what the
sample holds)."""

from __future__ import annotations

import os
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
SHARED_DATA = Path(os.environ.get("HEAVECOMP_SHARED_DATA", REPO.parent / "shared" / "data"))
SAMPLES = Path(__file__).resolve().parent / "data"


@pytest.fixture(params=["full", "sample"] if SHARED_DATA.is_dir() else ["sample"])
def shared_data(request) -> Path:
    """The real records: the full ones if present, and always the shipped samples."""
    return SHARED_DATA if request.param == "full" else SAMPLES


@pytest.fixture
def heave_csv(tmp_path):
    """Writes a small heave CSV from rows and returns its path."""

    def write(text: str, name: str = "heave.csv") -> Path:
        p = tmp_path / name
        p.write_text(text)
        return p

    return write


@pytest.fixture(scope="session")
def dask_cluster():
    """A Dask scheduler and two one-thread workers on 127.0.0.1; yields the scheduler address."""
    pytest.importorskip("dask.distributed")
    # the interpreter's own dask (python -m dask), found whether or not its bin folder is on PATH
    dask = [sys.executable, "-m", "dask"]
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    addr = f"tcp://127.0.0.1:{port}"
    quiet = {"stdout": subprocess.DEVNULL, "stderr": subprocess.DEVNULL}
    procs = [
        subprocess.Popen([*dask, "scheduler", "--host", "127.0.0.1", "--port", str(port), "--no-dashboard"], **quiet)
    ]
    try:
        time.sleep(2)
        for _ in range(2):
            worker = [*dask, "worker", addr, "--host", "127.0.0.1", "--nthreads", "1", "--no-dashboard"]
            procs.append(subprocess.Popen(worker, **quiet))
        yield addr
    finally:
        for p in procs:
            p.terminate()
        for p in procs:
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:  # a worker still finishing a task: stop it
                p.kill()
                p.wait()


@pytest.fixture(scope="session")
def heavecomp_rt() -> Path:
    """The runtime's binary (and heavecomp-hil beside it), built by cargo (debug)."""
    import shutil

    if not shutil.which("cargo"):
        pytest.skip("needs cargo to build heavecomp-rt")
    b = subprocess.run(
        ["cargo", "build", "-q", "-p", "heavecomp-rt", "-p", "heavecomp-hil", "--bins"],
        cwd=REPO,
        capture_output=True,
        text=True,
        timeout=900,
    )
    assert b.returncode == 0, b.stderr
    return REPO / "target" / "debug" / "heavecomp-rt"
