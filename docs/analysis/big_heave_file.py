"""Memory of reading a large heave CSV: writes a record of about ``--size-gb`` GB (20 Hz, sine plus
noise; a temporary file unless ``--path``), reads it with :func:`heavecomp.read_heave` in a fresh
process and prints the file size, the reader's peak resident memory above the interpreter's and
their ratio (target: at most 3).

    python docs/analysis/big_heave_file.py --size-gb 1
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

READER = """
import resource, sys, time
import heavecomp
before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
t0 = time.perf_counter()
t, h = heavecomp.read_heave(sys.argv[1])
dt = time.perf_counter() - t0
after = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
print(len(t), before * 1024, after * 1024, dt)
"""


def write_record(path: Path, size_bytes: int) -> int:
    """Writes rows of ``time_s,heave_m`` until the file holds ``size_bytes``; returns the rows."""
    rng = np.random.default_rng(0)
    rows, chunk = 0, 1_000_000
    with path.open("w") as fh:
        fh.write("time_s,heave_m\n")
        while fh.tell() < size_bytes:
            k = np.arange(rows, rows + chunk)
            t = k * 0.05
            h = 1.5 * np.sin(2 * np.pi * t / 9.0) + 0.01 * rng.standard_normal(chunk)
            np.savetxt(fh, np.column_stack([t, h]), fmt=("%.2f", "%.6f"), delimiter=",")
            rows += chunk
    return rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--size-gb", type=float, default=1.0)
    ap.add_argument("--path", type=Path, help="where to write the record (default: a temporary file)")
    args = ap.parse_args()
    tmp = None
    path = args.path
    if path is None:
        tmp = tempfile.NamedTemporaryFile(suffix=".csv", delete=False)
        path = Path(tmp.name)
    try:
        t0 = time.perf_counter()
        rows = write_record(path, int(args.size_gb * 1e9))
        size = path.stat().st_size
        print(f"wrote {rows} rows, {size / 1e9:.2f} GB in {time.perf_counter() - t0:.0f} s")
        out = subprocess.run([sys.executable, "-c", READER, str(path)], capture_output=True, text=True, check=True)
        n, before, after, dt = out.stdout.split()
        peak = int(after) - int(before)
        print(f"read {n} samples in {float(dt):.0f} s; peak resident memory above the interpreter's: "
              f"{peak / 1e9:.2f} GB = {peak / size:.2f} x the file")  # fmt: skip
    finally:
        if tmp is not None:
            os.unlink(path)


if __name__ == "__main__":
    main()
