"""Reading recorded motion.

Heave CSV files have a header row with at least the columns ``time_s`` and ``heave_m`` (heave in
metres, **positive up**); other columns are ignored, blank lines and lines starting with ``#`` are
skipped. Every problem is reported with the file, the line and the column.

Missing data is never used silently. A sample is *missing* when ``flag_primary`` (CDIP/Datawell
convention) is 9 or when heave is the sentinel −999.99; a *gap* is a time step longer than
``GAP_FACTOR`` × the median step. With ``gaps="error"`` (default) either is an error naming the line;
with ``gaps="interpolate"`` missing samples are dropped and the simulator interpolates linearly
across them and across gaps.
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np

from heavecomp.errors import DataError

REQUIRED = ("time_s", "heave_m")
MISSING_FLAG = 9
SENTINEL_M = -999.0  # values at or below are the "missing" sentinel (-999.99 in CDIP records)
GAP_FACTOR = 3.0


def read_heave_csv(path: str | Path, gaps: str = "error") -> tuple[np.ndarray, np.ndarray]:
    """Reads ``time_s, heave_m`` from a CSV file.

    Returns ``(t_s, heave_m)`` as float arrays. Raises :class:`DataError` for a missing file, missing
    columns, a non-numeric or NaN value, time that does not strictly increase, and — unless
    ``gaps="interpolate"`` — missing samples or gaps (see the module docstring).
    """
    if gaps not in ("error", "interpolate"):
        raise DataError(f"gaps = {gaps!r} is not one of error, interpolate")
    p = Path(path)
    if not p.is_file():
        raise DataError(f"{p}: no such file")
    t: list[float] = []
    h: list[float] = []
    with p.open(newline="") as fh:
        lines = [(n, line) for n, line in enumerate(fh, start=1) if line.strip() and not line.lstrip().startswith("#")]
    if not lines:
        raise DataError(f"{p}: empty file (expected a header with {', '.join(REQUIRED)})")
    rows = csv.reader(line for _, line in lines)
    header = [c.strip() for c in next(rows)]
    missing = [c for c in REQUIRED if c not in header]
    if missing:
        raise DataError(
            f"{p}: missing column{'s' if len(missing) > 1 else ''} {', '.join(missing)} (found: {', '.join(header)})"
        )
    it, ih = header.index("time_s"), header.index("heave_m")
    iflag = header.index("flag_primary") if "flag_primary" in header else None
    line_of: list[int] = []
    for (line_no, _), row in zip(lines[1:], rows):
        vals = []
        for name, i in (("time_s", it), ("heave_m", ih)):
            if i >= len(row):
                raise DataError(f"{p} line {line_no}: no value for {name}")
            try:
                v = float(row[i])
            except ValueError:
                raise DataError(f"{p} line {line_no}: {name} = {row[i].strip()!r} is not a number") from None
            if not math.isfinite(v):
                raise DataError(f"{p} line {line_no}: {name} is {v}")
            vals.append(v)
        if t and vals[0] <= t[-1]:
            raise DataError(f"{p} line {line_no}: time_s = {vals[0]} does not increase (previous {t[-1]})")
        flagged = iflag is not None and iflag < len(row) and row[iflag].strip() == str(MISSING_FLAG)
        if flagged or vals[1] <= SENTINEL_M:
            if gaps == "error":
                why = (
                    f"flag_primary = {MISSING_FLAG}"
                    if flagged
                    else f"heave_m = {vals[1]} is the missing-value sentinel"
                )
                raise DataError(f"{p} line {line_no}: missing sample ({why}); use gaps='interpolate' (--fill-gaps)")
            continue
        t.append(vals[0])
        h.append(vals[1])
        line_of.append(line_no)
    if len(t) >= 3 and gaps == "error":
        dt = np.diff(t)
        k = int(np.argmax(dt))
        if dt[k] > GAP_FACTOR * float(np.median(dt)):
            raise DataError(
                f"{p} line {line_of[k + 1]}: gap of {dt[k]:g} s in time_s (median step {float(np.median(dt)):g} s); "
                "use gaps='interpolate' (--fill-gaps)"
            )
    if len(t) < 2:
        raise DataError(f"{p}: needs at least 2 samples, has {len(t)}")
    return np.asarray(t), np.asarray(h)
