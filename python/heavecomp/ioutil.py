"""Small file utilities."""

from __future__ import annotations

import json
import math
import os
import tempfile
from pathlib import Path
from typing import Any


def atomic_write_text(path: str | Path, text: str) -> None:
    """Writes ``text`` to ``path`` atomically: a temporary file in the same folder, renamed over the
    target, so an interrupted write never leaves a half-written file."""
    p = Path(path)
    fd, tmp = tempfile.mkstemp(dir=p.parent if str(p.parent) else ".", prefix=f".{p.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w") as fh:
            fh.write(text)
        os.chmod(tmp, 0o644)  # mkstemp creates 0600; outputs are meant to be shared
        os.replace(tmp, p)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def strict_json(o: Any, **dumps_kwargs: Any) -> str:
    """``o`` as strict JSON: a NaN or infinity (e.g. the metrics of an open-loop run) becomes null,
    in nested dicts and lists too, where ``json.dumps`` would write the non-standard ``NaN``."""

    def clean(v: Any) -> Any:
        if isinstance(v, float) and not math.isfinite(v):
            return None
        if isinstance(v, dict):
            return {k: clean(x) for k, x in v.items()}
        if isinstance(v, list | tuple):
            return [clean(x) for x in v]
        return v

    return json.dumps(clean(o), allow_nan=False, **dumps_kwargs)


def read_text(path: str | Path) -> str:
    """A text file's contents (UTF-8, a byte-order mark skipped); a missing file or bytes that are
    not UTF-8 are a :class:`~heavecomp.DataError` naming the file and where."""
    from heavecomp.errors import DataError

    p = Path(path)
    if not p.is_file():
        raise DataError(f"{p}: no such file")
    data = p.read_bytes()
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as e:
        line = data[: e.start].count(b"\n") + 1
        raise DataError(f"{p} line {line}: not UTF-8 text (byte 0x{data[e.start]:02x})") from None


def check_nesting(obj: object, what: str) -> None:
    """Refuses dicts and lists nested deeper than the Rust configuration reader accepts (or
    containing themselves), before anything recurses into them. Iterative, so it cannot overflow."""
    from heavecomp import _core
    from heavecomp.errors import ConfigError

    stack = [(obj, 1)]
    while stack:
        o, depth = stack.pop()
        children = o.values() if isinstance(o, dict) else o if isinstance(o, list | tuple) else None
        if children is None:
            continue
        if depth > _core.MAX_DEPTH:
            raise ConfigError(f"{what}: nested deeper than {_core.MAX_DEPTH} levels (or contains itself)")
        stack.extend((c, depth + 1) for c in children)
