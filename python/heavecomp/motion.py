"""Motion records for prediction: heave files and timestamped motion-sensor logs.

A log is text (optionally ``.gz``) with one message per line after an ISO-8601 timestamp, as
written by logging tools such as OpenRVDAS::

    2014-08-01T00:00:00.522000Z $PSXN,23,0.35,-1.74,218.26,0.58*13

Messages are parsed and checksum-verified by the same Rust parsers the real-time runtime uses
(``heavecomp_core::mru``). Nothing bad is used silently; every rejected line is counted by reason:
``checksum``, ``truncated``, ``too_long``, ``framing``, ``field`` (empty/not a number/out of range),
``sentinel`` (−999.99), ``invalid_status`` (TSS1 unstable flag), ``timestamp`` (missing or
unreadable), ``non_increasing_time``; and after resampling, ``gap`` (samples inside gaps).
"""

from __future__ import annotations

import gzip
from collections import Counter
from dataclasses import dataclass, field
from datetime import datetime
from pathlib import Path

import numpy as np

from heavecomp import _core
from heavecomp.errors import DataError
from heavecomp.io import gap_limit_s, read_heave_counted

# file names read as motion-sensor logs (the rest as heave tables)
LOG_SUFFIXES = (".nmea", ".nmea.gz", ".log", ".log.gz", ".txt", ".tss1", ".tss1.gz")

# message formats: (marker in the line, parser name, default heave sign to make heave positive up)
FORMATS = {"psxn23": ("$PSXN,23,", "psxn23", -1.0), "tss1": (":", "tss1", 1.0)}


@dataclass
class MotionRecord:
    """A heave record: times [s] from the first sample, heave [m] positive up, and rejections."""

    t_s: np.ndarray
    heave_m: np.ndarray
    rejected: dict[str, int] = field(default_factory=dict)
    source: str = ""


def _open_text(p: Path):
    return gzip.open(p, "rt", errors="replace") if p.suffix == ".gz" else p.open(errors="replace")


def read_motion_log(path: str | Path, fmt: str = "psxn23", heave_sign: float | None = None) -> MotionRecord:
    """Reads a timestamped log of ``$PSXN,23`` (default; heave positive down → sign −1) or TSS1
    messages. Lines of other sentence types are ignored."""
    p = Path(path)
    if not p.is_file():
        raise DataError(f"{p}: no such file")
    if fmt not in FORMATS:
        raise DataError(f"format = {fmt!r} is not one of {', '.join(FORMATS)}")
    marker, parser, default_sign = FORMATS[fmt]
    sign = default_sign if heave_sign is None else heave_sign
    rejected: Counter[str] = Counter()
    stamps: list[float] = []
    msgs: list[bytes] = []
    try:
        with _open_text(p) as fh:
            for line in fh:
                if marker not in line:
                    continue
                stamp, _, msg = line.strip().partition(" ")
                try:
                    t = datetime.fromisoformat(stamp.replace("Z", "+00:00")).timestamp()
                except ValueError:
                    rejected["timestamp"] += 1
                    continue
                stamps.append(t)
                msgs.append(msg.encode("ascii", "replace"))
    except (OSError, EOFError) as e:
        raise DataError(f"{p}: cannot read ({e})") from None
    heave, reasons = _core.parse_motion(parser, msgs, sign)
    t_out, h_out = [], []
    last = -np.inf
    for t, h, why in zip(stamps, heave, reasons):
        if why is not None:
            rejected[why] += 1
        elif t <= last:
            rejected["non_increasing_time"] += 1
        else:
            t_out.append(t)
            h_out.append(h)
            last = t
    if len(t_out) < 2:
        raise DataError(f"{p}: fewer than 2 valid {fmt} samples ({dict(rejected) or 'none found'})")
    t_arr = np.asarray(t_out)
    return MotionRecord(t_arr - t_arr[0], np.asarray(h_out), dict(rejected), str(p))


def read_record(path: str | Path, heave_sign: float | None = None) -> MotionRecord:
    """A heave CSV/Parquet file (``time_s, heave_m``, optional ``flag_primary``) or a motion log
    (``.nmea``, ``.nmea.gz``, ``.log``, ``.txt``: ``$PSXN,23``; ``.tss1``: TSS1)."""
    p = Path(path)
    name = p.name.lower()
    if name.endswith((".tss1", ".tss1.gz")):
        return read_motion_log(p, "tss1", heave_sign)
    if name.endswith(LOG_SUFFIXES):
        return read_motion_log(p, "psxn23", heave_sign)
    t, h, counts = read_heave_counted(p, gaps="interpolate")
    if heave_sign is not None:
        h = heave_sign * h
    return MotionRecord(t - t[0], h, {k: v for k, v in counts.items() if v}, str(p))


def to_uniform(rec: MotionRecord, rate_hz: float, max_gap_s: float | None = None) -> tuple[np.ndarray, int]:
    """Resamples to ``rate_hz`` (linear interpolation, in Rust); gaps longer than ``max_gap_s``
    (default :func:`heavecomp.io.gap_limit_s`, at least one sample interval) become NaN. Returns
    (samples, number of samples inside gaps)."""
    gap = max_gap_s if max_gap_s is not None else max(gap_limit_s(rec.t_s), 1.0 / rate_hz)
    u = _core.resample_uniform(rec.t_s, rec.heave_m, rate_hz, gap)
    return u, int(np.isnan(u).sum())
