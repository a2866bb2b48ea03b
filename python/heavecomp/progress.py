"""Progress of a long job: rich's bar on a terminal, plain lines on stderr otherwise (a log, a CI
job, a pipe), so a run that takes minutes never looks hung."""

from __future__ import annotations

import sys
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager


@contextmanager
def progress(what: str, total: int, enabled: bool = True, every_s: float = 10.0) -> Iterator[Callable[[], None]]:
    """Yields ``advance()``, to call once per finished unit of ``total``. On a terminal a rich bar;
    elsewhere a line ``what: n/total (p %)`` at most every ``every_s`` seconds and at the end."""
    if not enabled or total <= 0:
        yield lambda: None
        return
    if sys.stderr.isatty():
        from rich.progress import Progress

        with Progress(transient=True) as bar:
            task = bar.add_task(what, total=total)
            yield lambda: bar.advance(task)
        return
    done, t0 = 0, time.monotonic()
    last = t0

    def advance() -> None:
        nonlocal done, last
        done += 1
        now = time.monotonic()
        if done == total or now - last >= every_s:
            last = now
            print(f"{what}: {done}/{total} ({100 * done / total:.0f} %, {now - t0:.0f} s)", file=sys.stderr, flush=True)

    yield advance
