"""Running the experiments: a local process pool by default, or a Dask cluster.

Every run is a pure function of its scenario (the simulator is deterministic), so the tables are
the same whichever executor ran them; timings are reported apart and never compared.
"""

from __future__ import annotations

import json
import os
import subprocess
import time
from collections.abc import Iterable
from concurrent.futures import ProcessPoolExecutor
from dataclasses import asdict
from pathlib import Path
from typing import Any

from heavecomp.errors import ConfigError
from heavecomp.ioutil import atomic_write_text
from heavecomp.reproduce.registry import EXPERIMENTS, Experiment


def run_one(scenario: dict[str, Any], keep_trace: bool) -> dict[str, Any]:
    """Runs one scenario; returns its metrics (and its trace if asked). Top level, so it pickles."""
    from heavecomp.api import run_scenario
    from heavecomp.errors import HeavecompError

    try:
        r = run_scenario(scenario)
    except HeavecompError as e:
        # the extension's exception classes do not pickle across processes; the message does
        raise RuntimeError(f"{type(e).__name__}: {e}") from None
    metrics = asdict(r.metrics)
    if r.true_metrics is not None:
        metrics["true_error_std_rev"] = r.true_metrics.error_std_rev
    if r.payload_metrics is not None:
        metrics["payload_error_std_rev"] = r.payload_metrics.error_std_rev
    if r.hydraulics is not None:
        h = r.hydraulics
        metrics.update(cavitation=h.cavitation, peak_pressure_b_bar=h.peak_pressure_bar["b"])
    if r.fault is not None:
        raise RuntimeError(f"{scenario.get('reference', {}).get('kind')}: {r.fault.message()}")
    out: dict[str, Any] = {"metrics": metrics, "wall_time_s": r.wall_time_s}
    if keep_trace:
        t = r.trace
        out["trace"] = {k: getattr(t, k) for k in ("time_s", "reference_rev", "position_rev", "error_rev")}
    return out


def select(only: Iterable[str] | None, quick: bool) -> list[Experiment]:
    """The experiments to run: those named in `only`, else all (or the quick subset)."""
    if only:
        names = [n.strip() for n in only if n.strip()]
        unknown = [n for n in names if n not in EXPERIMENTS]
        if unknown:
            raise ConfigError(f"unknown experiment(s) {', '.join(unknown)}; known: {', '.join(EXPERIMENTS)}")
        return [EXPERIMENTS[n] for n in names]
    return [e for e in EXPERIMENTS.values() if e.quick or not quick]


def _execute(
    jobs: list[tuple[dict, bool]], workers: int | None, dask_scheduler: str | None, advance, fn=run_one
) -> list:
    """``fn(scenario, keep_trace)`` for every job, in order, on a Dask cluster, a local process pool
    or (one worker) in this process; ``advance()`` after each."""
    scenarios = [j[0] for j in jobs]
    keeps = [j[1] for j in jobs]
    if dask_scheduler:
        try:
            from dask.distributed import Client, as_completed
        except ImportError:
            raise ConfigError("--dask-scheduler needs dask.distributed (pip install 'heavecomp[dask]')") from None
        with Client(dask_scheduler, timeout=30) as client:
            futures = client.map(fn, scenarios, keeps, pure=False)
            index = {f.key: i for i, f in enumerate(futures)}
            results: list[dict] = [{}] * len(futures)
            for f in as_completed(futures):
                results[index[f.key]] = f.result()
                advance()
            return results
    n = workers or os.cpu_count() or 1
    if n <= 1:
        out = []
        for s, k in jobs:
            out.append(fn(s, k))
            advance()
        return out
    with ProcessPoolExecutor(max_workers=n) as pool:
        futures = [pool.submit(fn, s, k) for s, k in jobs]
        out = []
        for f in futures:
            out.append(f.result())
            advance()
        return out


def git_revision() -> str | None:
    """The git revision of the source tree, if it is a git checkout."""
    try:
        here = Path(__file__).resolve().parent
        r = subprocess.run(["git", "rev-parse", "HEAD"], cwd=here, capture_output=True, text=True, timeout=5)
        return r.stdout.strip() or None if r.returncode == 0 else None
    except (OSError, subprocess.SubprocessError):
        return None


def reproduce(
    only: Iterable[str] | None = None,
    quick: bool = False,
    out_dir: str | Path = "reproduce-out",
    workers: int | None = None,
    dask_scheduler: str | None = None,
    progress: bool = True,
) -> dict[str, Any]:
    """Runs the experiments and writes ``results.json`` and ``report.html`` into ``out_dir``
    (atomically: an interrupted run leaves the previous files, never half-written ones)."""
    from heavecomp import __version__

    exps = select(only, quick)
    jobs, where = [], []
    for e in exps:
        for r in e.runs(quick):
            jobs.append((r.scenario, r.keep_trace))
            where.append((e.name, r.key))
    t0 = time.perf_counter()
    from rich.progress import Progress

    with Progress(transient=True, disable=not progress) as bar:
        task = bar.add_task(f"{len(jobs)} runs", total=len(jobs))
        outputs = _execute(jobs, workers, dask_scheduler, lambda: bar.advance(task))
    per_exp: dict[str, dict[str, dict]] = {e.name: {} for e in exps}
    for (name, key), o in zip(where, outputs):
        per_exp[name][key] = o
    results: dict[str, Any] = {
        "heavecomp_version": __version__,
        "git_revision": git_revision(),
        "quick": quick,
        "experiments": {},
    }
    for e in exps:
        metrics = {k: v["metrics"] for k, v in per_exp[e.name].items()}
        rows = e.compute() if e.compute else e.rows(metrics)
        results["experiments"][e.name] = {
            "title": e.title,
            "source": e.source,
            "notes": e.notes,
            "rows": [
                {"label": r.label, "ours": r.ours, "thesis": r.thesis, "ratio": r.ratio, "unit": r.unit} for r in rows
            ],
            "scenarios": {run.key: run.scenario for run in e.runs(quick)},
        }
    wall = time.perf_counter() - t0
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    from heavecomp.reproduce.report import render

    html = render(results, exps, per_exp, wall)
    atomic_write_text(out / "results.json", json.dumps(results, indent=1, sort_keys=True))
    atomic_write_text(out / "report.html", html)
    results["wall_time_s"] = wall
    return results
