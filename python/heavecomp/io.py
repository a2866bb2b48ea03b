"""Reading recorded motion and vessel data.

Tables are CSV (a header row; blank lines and lines starting with ``#`` skipped; extra columns
ignored) or Parquet (with ``pyarrow`` installed). Every problem is reported with the file, the line (or
row) and the column.

* Heave records: ``time_s, heave_m`` — heave in metres, **positive up**.
* Heave RAOs: ``freq_hz, amplitude, phase_deg`` — heave per metre of wave amplitude against
  encounter frequency.

Missing data is never used silently. A heave sample is *missing* when ``flag_primary`` (CDIP/Datawell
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

MISSING_FLAG = 9
SENTINEL_M = -999.0  # values at or below are the "missing" sentinel (-999.99 in CDIP records)
GAP_FACTOR = 3.0


class _Table:
    """Raw cells of the wanted columns, with a location label per row ("line 7", "row 3")."""

    def __init__(self, path: Path, columns: dict[str, list], where: list[str]):
        self.path, self.columns, self.where = path, columns, where

    def numbers(self, name: str) -> np.ndarray:
        out = np.empty(len(self.where))
        for i, cell in enumerate(self.columns[name]):
            try:
                v = float(cell)
            except (TypeError, ValueError):
                raise DataError(
                    f"{self.path} {self.where[i]}: {name} = {str(cell).strip()!r} is not a number"
                ) from None
            if not math.isfinite(v):
                raise DataError(f"{self.path} {self.where[i]}: {name} is {v}")
            out[i] = v
        return out


def read_table(path: str | Path, required: tuple[str, ...], optional: tuple[str, ...] = ()) -> _Table:
    """The `required` (and present `optional`) columns of a CSV or Parquet table as raw cells, with a
    location per row for error messages; missing file or columns are a :class:`DataError`."""
    p = Path(path)
    if not p.is_file():
        raise DataError(f"{p}: no such file")
    if p.suffix.lower() in (".parquet", ".pq"):
        return _read_parquet(p, required, optional)
    with p.open(newline="") as fh:
        lines = [(n, s) for n, s in enumerate(fh, start=1) if s.strip() and not s.lstrip().startswith("#")]
    if not lines:
        raise DataError(f"{p}: empty file (expected a header with {', '.join(required)})")
    rows = list(csv.reader(s for _, s in lines))
    header = [c.strip() for c in rows[0]]
    _check_columns(p, header, required)
    wanted = [c for c in (*required, *optional) if c in header]
    cols: dict[str, list] = {c: [] for c in wanted}
    where = []
    for (line_no, _), row in zip(lines[1:], rows[1:]):
        for c in wanted:
            i = header.index(c)
            if i >= len(row):
                if c in required:
                    raise DataError(f"{p} line {line_no}: no value for {c}")
                cols[c].append("")
            else:
                cols[c].append(row[i])
        where.append(f"line {line_no}")
    return _Table(p, cols, where)


def _read_parquet(p: Path, required: tuple[str, ...], optional: tuple[str, ...]) -> _Table:
    try:
        import pyarrow.parquet as pq
    except ImportError:
        raise DataError(f"{p}: reading Parquet needs pyarrow (pip install pyarrow)") from None
    try:
        table = pq.read_table(p)
    except Exception as e:  # pyarrow raises several types for unreadable files
        raise DataError(f"{p}: not a readable Parquet file ({e})") from None
    header = table.column_names
    _check_columns(p, header, required)
    cols = {c: table.column(c).to_pylist() for c in (*required, *optional) if c in header}
    return _Table(p, cols, [f"row {i}" for i in range(table.num_rows)])


def _check_columns(p: Path, header: list[str], required: tuple[str, ...]) -> None:
    missing = [c for c in required if c not in header]
    if missing:
        raise DataError(
            f"{p}: missing column{'s' if len(missing) > 1 else ''} {', '.join(missing)} (found: {', '.join(header)})"
        )


def read_heave(path: str | Path, gaps: str = "error") -> tuple[np.ndarray, np.ndarray]:
    """Reads ``time_s, heave_m`` from a CSV or Parquet file.

    Returns ``(t_s, heave_m)`` as float arrays. Raises :class:`DataError` for a missing file, missing
    columns, a non-numeric or NaN value, time that does not strictly increase, and — unless
    ``gaps="interpolate"`` — missing samples or gaps (see the module docstring).
    """
    t, h, _ = read_heave_counted(path, gaps)
    return t, h


def read_heave_counted(path: str | Path, gaps: str = "error") -> tuple[np.ndarray, np.ndarray, dict[str, int]]:
    """:func:`read_heave`, also returning how many samples were dropped and why
    (``{"flagged_missing": n, "sentinel": n}``, with ``gaps="interpolate"``)."""
    if gaps not in ("error", "interpolate"):
        raise DataError(f"gaps = {gaps!r} is not one of error, interpolate")
    tab = read_table(path, ("time_s", "heave_m"), ("flag_primary",))
    t, h = tab.numbers("time_s"), tab.numbers("heave_m")
    flags = tab.columns.get("flag_primary")
    sentinel = h <= SENTINEL_M
    flagged = np.zeros(len(h), dtype=bool)
    if flags is not None:
        flagged = np.array([str(f).strip() in (str(MISSING_FLAG), f"{MISSING_FLAG}.0") for f in flags], dtype=bool)
    missing = sentinel | flagged
    counts = {"flagged_missing": int((flagged & ~sentinel).sum()), "sentinel": int(sentinel.sum())}
    for i in range(1, len(t)):
        if t[i] <= t[i - 1]:
            raise DataError(f"{tab.path} {tab.where[i]}: time_s = {t[i]} does not increase (previous {t[i - 1]})")
    if missing.any():
        if gaps == "error":
            i = int(np.argmax(missing))
            why = (
                f"flag_primary = {MISSING_FLAG}"
                if h[i] > SENTINEL_M
                else f"heave_m = {h[i]} is the missing-value sentinel"
            )
            raise DataError(f"{tab.path} {tab.where[i]}: missing sample ({why}); use gaps='interpolate' (--fill-gaps)")
        keep = ~missing
        t, h, where = t[keep], h[keep], [w for w, k in zip(tab.where, keep) if k]
    else:
        where = tab.where
    if len(t) < 2:
        raise DataError(f"{tab.path}: needs at least 2 samples, has {len(t)}")
    if len(t) >= 3 and gaps == "error":
        dt = np.diff(t)
        k = int(np.argmax(dt))
        med = float(np.median(dt))
        if dt[k] > GAP_FACTOR * med:
            raise DataError(
                f"{tab.path} {where[k + 1]}: gap of {dt[k]:g} s in time_s (median step {med:g} s); "
                "use gaps='interpolate' (--fill-gaps)"
            )
    return t, h, counts


def read_rao(path: str | Path) -> dict[str, list[float]]:
    """Reads a heave RAO table ``freq_hz, amplitude, phase_deg`` (CSV or Parquet) into the dict the
    simulator takes (``{"kind": "table", ...}``); the simulator checks the values (increasing positive
    frequencies, non-negative amplitudes) and names the row of any problem."""
    tab = read_table(path, ("freq_hz", "amplitude", "phase_deg"))
    if len(tab.where) < 2:
        raise DataError(f"{tab.path}: an RAO table needs at least 2 rows, has {len(tab.where)}")
    return {
        "kind": "table",
        "freq_hz": tab.numbers("freq_hz").tolist(),
        "amplitude": tab.numbers("amplitude").tolist(),
        "phase_deg": tab.numbers("phase_deg").tolist(),
    }
