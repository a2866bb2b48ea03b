"""Automated tuning of the ``best`` controller (``heavecomp tune``): Optuna over an ensemble of
scenarios, on the values of :mod:`heavecomp.tuned`.

Objective: the geometric mean over the ensemble of error std(best) / error std(thesis MPC), each
case against the thesis MPC on the same plant and preview, so that every case weighs the same
whatever its size. A run that faults (a plant integration failure) scores +∞. Trials are evaluated
in batches of ``parallel`` (Optuna's ask/tell), each batch's runs spread over the local process pool
or a Dask cluster (:mod:`heavecomp.sweep`), so the result does not depend on the executor.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from typing import Any

from heavecomp.api import best_controller, run_scenario
from heavecomp.errors import ConfigError, DataError
from heavecomp.reproduce.registry import TUNING_CASES
from heavecomp.sweep import execute
from heavecomp.tuned import SPACE, UNTUNED, TuneResult, apply, check_params


def score_one(scenario: dict[str, Any], _keep: bool = False) -> float:
    """Error std [rev] of one run — on an elastic cable the payload's motion std — +∞ if the plant's
    integration fails (top level, so it pickles).
    Any other error is the caller's and is raised (every point of SPACE is a valid controller)."""
    r = run_scenario(scenario)
    if r.fault is not None:
        return math.inf
    # on an elastic cable what compensation is for is the payload's motion, not the drum's tracking
    return float((r.payload_metrics or r.metrics).error_std_rev)


def _objective(errors: list[float], baseline: list[float]) -> tuple[float, list[float]]:
    ratios = [e / b if b > 0 else math.inf for e, b in zip(errors, baseline)]
    if not all(math.isfinite(x) and x > 0 for x in ratios):
        return math.inf, ratios
    return math.exp(sum(math.log(x) for x in ratios) / len(ratios)), ratios


def tune(
    cases: dict[str, dict[str, Any]] | None = None,
    trials: int = 40,
    seed: int = 0,
    parallel: int = 2,
    workers: int | None = None,
    dask_scheduler: str | None = None,
    progress=None,
    start: dict[str, Any] | Iterable[dict[str, Any]] | None = None,
) -> TuneResult:
    """Tunes ``best`` on ``cases`` (name → scenario with plant and preview set; default the
    registry's ``TUNING_CASES``): the baseline runs the thesis MPC on each, the trials ``best``.
    The search starts from the untuned values and then ``start``, one set of values or several
    (the CLI passes the profile's recorded values, then the other profiles')."""
    try:
        import optuna
    except ImportError:
        raise ConfigError("heavecomp tune needs optuna (pip install 'heavecomp[tune]')") from None
    if cases is None:
        cases = TUNING_CASES
    if not cases:
        raise ConfigError("tune needs at least one case")
    if not (isinstance(trials, int) and trials >= 1):
        raise ConfigError(f"trials = {trials!r} is out of range: must be an integer >= 1")
    if not (isinstance(parallel, int) and parallel >= 1):
        raise ConfigError(f"parallel = {parallel!r} is out of range: must be an integer >= 1")
    names = list(cases)
    bests = {n: best_controller(cases[n], tuned=UNTUNED) for n in names}
    tick = progress or (lambda: None)

    def run_all(scenarios: list[dict[str, Any]]) -> list[float]:
        return execute([(s, False) for s in scenarios], workers, dask_scheduler, tick, fn=score_one)

    baseline = run_all([{**cases[n], "controller": {"kind": "mpc"}} for n in names])
    if not all(math.isfinite(b) for b in baseline):
        bad = [n for n, b in zip(names, baseline) if not math.isfinite(b)]
        raise DataError(f"the thesis MPC faults on {', '.join(bad)}: no baseline to tune against")

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    study = optuna.create_study(direction="minimize", sampler=optuna.samplers.TPESampler(seed=seed))
    # the untuned controller is the first point, then the start points (the last tuning first):
    # a retuning never ends worse than any of them on the ensemble
    starts = [] if start is None else [start] if isinstance(start, dict) else list(start)
    queued = [dict(UNTUNED)]
    for p in map(check_params, starts):
        if p not in queued:
            queued.append(p)
    for p in queued:
        study.enqueue_trial(p)
    history: list[dict[str, Any]] = []
    done = 0
    while done < trials:
        batch = [study.ask() for _ in range(min(parallel, trials - done))]
        params = []
        for t in batch:
            # (np ≥ 3 ≥ nc: every point of SPACE is feasible)
            params.append(
                {
                    k: t.suggest_int(k, int(lo), int(hi))
                    if kind == "int"
                    else t.suggest_float(k, lo, hi, log=kind == "log")
                    for k, (lo, hi, kind) in SPACE.items()
                }
            )
        errors = run_all([apply(bests[n], p) for p in params for n in names])
        for i, (t, p) in enumerate(zip(batch, params)):
            obj, ratios = _objective(errors[i * len(names) : (i + 1) * len(names)], baseline)
            study.tell(t, obj if math.isfinite(obj) else 1e9)
            history.append({"number": t.number, "params": p, "objective": obj, "ratios": dict(zip(names, ratios))})
        done += len(batch)
    best = min(history, key=lambda h: h["objective"])
    untuned = history[0]["objective"]  # trial 0 is the untuned controller
    return TuneResult(check_params(best["params"]), best["objective"], best["ratios"], history, names, seed, untuned)
