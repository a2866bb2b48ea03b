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
from array import array
from pathlib import Path

import numpy as np

from heavecomp.errors import DataError

MISSING_FLAG = 9
# values in [-1000, -999] m are the "missing" sentinel (-999.99 in CDIP records); anything further
# out is not a heave at all, and the simulator refuses it
SENTINEL_M = (-1000.0, -999.0)
GAP_FACTOR = 3.0
# how far past a run's end a controller may preview the record [s]: the MPC's longest horizon,
# 400 samples at 20 Hz, with room to spare
PREVIEW_MARGIN_S = 60.0


class _Table:
    """The wanted columns as float arrays (NaN where a cell is empty or "nan"), with where each row
    came from (a line of the file, or a Parquet row) for error messages."""

    def __init__(self, path: Path, columns: dict[str, np.ndarray], lines: np.ndarray | None, n: int):
        self.path, self.columns, self._lines, self.n = path, columns, lines, n

    def where(self, i: int) -> str:
        return f"line {int(self._lines[i])}" if self._lines is not None else f"row {i}"

    def values(self, name: str) -> np.ndarray:
        """The column as it is (NaN where missing)."""
        return self.columns[name]

    def numbers(self, name: str) -> np.ndarray:
        """The column, every value finite (else a :class:`DataError` naming the line)."""
        v = self.columns[name]
        bad = ~np.isfinite(v)
        if bad.any():
            i = int(np.argmax(bad))
            raise DataError(f"{self.path} {self.where(i)}: {name} is {v[i]}")
        return v

    def select(self, keep: np.ndarray) -> _Table:
        """The rows where ``keep`` holds."""
        lines = self._lines[keep] if self._lines is not None else None
        return _Table(self.path, {c: v[keep] for c, v in self.columns.items()}, lines, int(keep.sum()))


def read_table(path: str | Path, required: tuple[str, ...], optional: tuple[str, ...] = ()) -> _Table:
    """The `required` (and present `optional`) columns of a CSV or Parquet table as float arrays, with
    a location per row for error messages; a missing file or column, text that is not UTF-8 and a
    cell that is not a number are a :class:`DataError` naming the line and column.

    A CSV is read in one streaming pass into packed arrays (8 bytes a value and a line number per
    row), so memory stays within a few times the file's size (``docs/analysis/big_heave_file.py``
    measures it); a UTF-8 byte-order mark is skipped."""
    p = Path(path)
    if not p.is_file():
        raise DataError(f"{p}: no such file")
    if p.suffix.lower() in (".parquet", ".pq"):
        return _read_parquet(p, required, optional)
    try:
        with p.open(newline="", encoding="utf-8-sig") as fh:
            return _read_csv(p, fh, required, optional)
    except UnicodeDecodeError as e:
        raise DataError(f"{p}: not UTF-8 text (byte 0x{e.object[e.start]:02x})") from None
    except csv.Error as e:
        raise DataError(f"{p}: not a CSV file ({e})") from None


def _read_csv(p: Path, fh, required: tuple[str, ...], optional: tuple[str, ...]) -> _Table:
    reader = csv.reader(fh)
    header = None
    for row in reader:
        if row and row[0].strip() and not row[0].lstrip().startswith("#"):
            header = [c.strip() for c in row]
            break
    if header is None:
        raise DataError(f"{p}: empty file (expected a header with {', '.join(required)})")
    _check_columns(p, header, required)
    wanted = [(c, header.index(c), c in required) for c in (*required, *optional) if c in header]
    cols = {c: array("d") for c, _, _ in wanted}
    lines = array("q")
    nan = math.nan
    for row in reader:
        if not row or (len(row) == 1 and not row[0].strip()) or row[0].lstrip().startswith("#"):
            continue
        for c, i, req in wanted:
            cell = row[i].strip() if i < len(row) else ""
            if not cell:
                if req:
                    raise DataError(f"{p} line {reader.line_num}: no value for {c}")
                cols[c].append(nan)
                continue
            try:
                cols[c].append(float(cell))
            except ValueError:
                raise DataError(f"{p} line {reader.line_num}: {c} = {cell!r} is not a number") from None
        lines.append(reader.line_num)
    arrays = {c: np.frombuffer(v, dtype=float) if len(v) else np.empty(0) for c, v in cols.items()}
    return _Table(p, arrays, np.frombuffer(lines, dtype=np.int64) if len(lines) else np.empty(0, np.int64), len(lines))


def _read_parquet(p: Path, required: tuple[str, ...], optional: tuple[str, ...]) -> _Table:
    try:
        import pyarrow.parquet as pq
    except ImportError:
        raise DataError(f"{p}: reading Parquet needs pyarrow (pip install 'heavecomp[parquet]')") from None
    try:
        table = pq.read_table(p)
    except Exception as e:  # pyarrow raises several types for unreadable files
        raise DataError(f"{p}: not a readable Parquet file ({e})") from None
    header = table.column_names
    _check_columns(p, header, required)
    cols = {}
    for c in (*required, *optional):
        if c not in header:
            continue
        try:
            cols[c] = np.array([math.nan if v is None else float(v) for v in table.column(c).to_pylist()])
        except (TypeError, ValueError):
            raise DataError(f"{p}: column {c} is not numeric ({table.schema.field(c).type})") from None
    return _Table(p, cols, None, table.num_rows)


def _check_columns(p: Path, header: list[str], required: tuple[str, ...]) -> None:
    missing = [c for c in required if c not in header]
    if missing:
        raise DataError(
            f"{p}: missing column{'s' if len(missing) > 1 else ''} {', '.join(missing)} (found: {', '.join(header)})"
        )


def heave_file_window(path: str | Path) -> tuple[float, float] | None:
    """The scoring window a heave CSV declares in its last line, a comment as ``heavecomp scenario
    export`` writes it (``# heavecomp scenario export: score_from_s = 120.0, score_to_s = 240.0``)."""
    p = Path(path)
    if p.suffix.lower() != ".csv" or not p.is_file():
        return None
    with p.open("rb") as fh:
        fh.seek(max(0, p.stat().st_size - 256))
        tail = fh.read().decode("utf-8", errors="replace").strip().splitlines()
    if not tail or not tail[-1].startswith("# heavecomp scenario export:"):
        return None
    pairs = (part.split("=", 1) for part in tail[-1].split(":", 1)[1].split(",") if "=" in part)
    fields = {k.strip(): v for k, v in pairs}
    try:
        return float(fields["score_from_s"]), float(fields["score_to_s"])
    except (KeyError, ValueError):
        return None  # not ours after all: the file's own reader decides about the rest


def gap_limit_s(t_s: np.ndarray) -> float:
    """The longest time step that is not a gap: :data:`GAP_FACTOR` × the median step [s]."""
    return GAP_FACTOR * float(np.median(np.diff(t_s)))


def longest_gap(t_s: np.ndarray) -> tuple[int, float] | None:
    """The index before the longest step and the step [s], if it is a gap (:func:`gap_limit_s`)."""
    if len(t_s) < 3:
        return None
    dt = np.diff(t_s)
    k = int(np.argmax(dt))
    return (k, float(dt[k])) if dt[k] > gap_limit_s(t_s) else None


def read_heave(path: str | Path, gaps: str = "error", until_s: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Reads ``time_s, heave_m`` from a CSV or Parquet file.

    Returns ``(t_s, heave_m)`` as float arrays. Raises :class:`DataError` for a missing file, missing
    columns, a non-numeric or NaN value, time that does not strictly increase, and — unless
    ``gaps="interpolate"`` — missing samples or gaps (see the module docstring). With ``until_s``
    only the record up to that time and :data:`PREVIEW_MARGIN_S` beyond (what a controller may
    preview past the run's end) is used and checked: what lies further cannot spoil the run.
    """
    t, h, _ = read_heave_counted(path, gaps, until_s)
    return t, h


def read_heave_counted(
    path: str | Path, gaps: str = "error", until_s: float | None = None
) -> tuple[np.ndarray, np.ndarray, dict[str, int]]:
    """:func:`read_heave`, also returning how many samples were dropped and why
    (``{"flagged_missing": n, "sentinel": n, "not_a_number": n}``, with ``gaps="interpolate"``)."""
    if gaps not in ("error", "interpolate"):
        raise DataError(f"gaps = {gaps!r} is not one of error, interpolate")
    tab = read_table(path, ("time_s", "heave_m"), ("flag_primary",))
    t = tab.numbers("time_s")
    if len(t) >= 2 and np.any(np.diff(t) <= 0):
        i = int(np.argmax(np.diff(t) <= 0)) + 1
        raise DataError(f"{tab.path} {tab.where(i)}: time_s = {t[i]} does not increase (previous {t[i - 1]})")
    if until_s is not None and len(t):
        # up to the run's end and the longest preview past it, and one sample more (interpolation)
        last = min(int(np.searchsorted(t, t[0] + until_s + PREVIEW_MARGIN_S, side="left")), len(t) - 1)
        tab = tab.select(np.arange(len(t)) <= last)
        t = tab.numbers("time_s")
    h = tab.values("heave_m")
    flags = tab.columns.get("flag_primary")
    nonfinite = ~np.isfinite(h)
    sentinel = (h >= SENTINEL_M[0]) & (h <= SENTINEL_M[1])
    flagged = np.zeros(len(h), dtype=bool) if flags is None else flags == MISSING_FLAG
    missing = sentinel | flagged | nonfinite
    counts = {
        "flagged_missing": int((flagged & ~sentinel & ~nonfinite).sum()),
        "sentinel": int(sentinel.sum()),
        "not_a_number": int((nonfinite & ~flagged).sum()),
    }
    if missing.any():
        if gaps == "error":
            i = int(np.argmax(missing))
            if flagged[i]:
                why = f"flag_primary = {MISSING_FLAG}"
            elif nonfinite[i]:
                why = f"heave_m is {h[i]}"
            else:
                why = f"heave_m = {h[i]} is the missing-value sentinel"
            raise DataError(f"{tab.path} {tab.where(i)}: missing sample ({why}); use gaps='interpolate' (--fill-gaps)")
        keep = ~missing
        tab = tab.select(keep)
        t, h = t[keep], h[keep]
    if len(t) < 2:
        raise DataError(f"{tab.path}: needs at least 2 samples, has {len(t)}")
    gap = longest_gap(t) if gaps == "error" else None
    if gap is not None:
        k, step = gap
        raise DataError(
            f"{tab.path} {tab.where(k + 1)}: gap of {step:g} s in time_s (median step "
            f"{gap_limit_s(t) / GAP_FACTOR:g} s); use gaps='interpolate' (--fill-gaps)"
        )
    return t, h, counts


def read_rao(path: str | Path) -> dict[str, list[float]]:
    """Reads a heave RAO table ``freq_hz, amplitude, phase_deg`` (CSV or Parquet) into the dict the
    simulator takes (``{"kind": "table", ...}``); the simulator checks the values (increasing positive
    frequencies, non-negative amplitudes) and names the row of any problem."""
    tab = read_table(path, ("freq_hz", "amplitude", "phase_deg"))
    if tab.n < 2:
        raise DataError(f"{tab.path}: an RAO table needs at least 2 rows, has {tab.n}")
    return {
        "kind": "table",
        "freq_hz": tab.numbers("freq_hz").tolist(),
        "amplitude": tab.numbers("amplitude").tolist(),
        "phase_deg": tab.numbers("phase_deg").tolist(),
    }
