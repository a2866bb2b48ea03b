"""Automated tuning of the ``best`` controller (``heavecomp tune``): Optuna over an ensemble of scenarios.

The tuned quantities sit on top of :func:`heavecomp.api.best_controller` (thesis MPC + parallel
integral + the plant's identified model):

* ``corner_scale`` and ``gain_scale`` — factors on the identified first-order model's corner and
  static gain. The step fit sees the spool's rate-limited deadband crossing as lag, so its corner
  (17 rad/s on the hydraulic plant) is below the frequency response's (57 rad/s); where between
  them the MPC's model works best is an empirical question (the thesis's Fig. 4.20 varies the same
  knob);
* ``r`` — the MPC's input-rate weight R (Q stays 10, eq. 4.1: only the ratio matters);
* ``np`` and ``nc`` — the horizons;
* ``ki_v_per_rev_s`` — the parallel integral gain (§5.5.1).

Objective: the geometric mean over the ensemble of error std(best) / error std(thesis MPC), each
case against the thesis MPC on the same plant and preview, so that every case weighs the same
whatever its size. A run that faults (a plant integration failure) scores +∞. Trials are evaluated
in batches of ``parallel`` (Optuna's ask/tell), each batch's runs spread over the local process pool
or a Dask cluster (the reproduce backends), so the result does not depend on the executor.
"""

from __future__ import annotations

import math
import tomllib
from collections.abc import Iterable
from dataclasses import dataclass, field
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from heavecomp import _core
from heavecomp.errors import ConfigError, DataError
from heavecomp.ioutil import atomic_write_text

# name → (low, high, kind): "log" and "float" are continuous, "int" integer (heavecomp_core::best::SPACE)
_SCALES = {"log": "log", "linear": "float", "int": "int"}
SPACE: dict[str, tuple[float, float, str]] = {
    d["name"]: (int(d["low"]), int(d["high"]), "int")
    if d["scale"] == "int"
    else (d["low"], d["high"], _SCALES[d["scale"]])
    for d in _core.BEST_SPACE
}

# the untuned controller (the thesis MPC's weights and horizons, the identified model as it is,
# Ki = 10): the search's first point (heavecomp_core::best::TunedValues::default)
UNTUNED: dict[str, float] = _core.best_profile("untuned")

# the recorded tuning profiles (heavecomp_core::best::Profile, recorded in heavecomp-core's
# recorded/tuned_*.toml by `heavecomp tune --profile NAME`), each tuned on its own ensemble
# (heavecomp.reproduce.registry.TUNING_ENSEMBLES): "default" on clean motion-sensor data,
# "noisy-sensor" on the thesis's noisy test cases (a sensor with ±0.05 m noise), "cable" and
# "short-cable" on elastic-cable loads (100–1000 m and 10–30 m long), scored by the payload's motion
PROFILES: tuple[str, ...] = ("default", "noisy-sensor", "cable", "short-cable")


def tuned_values(source: str | Path) -> dict[str, float]:
    """Tuned values from a recorded profile's name (:data:`PROFILES`) or a file ``heavecomp tune`` wrote."""
    if str(source) in PROFILES:
        return dict(RECORDED_PROFILES[str(source)])
    if not Path(source).is_file():
        raise DataError(f"{source}: neither a recorded tuning profile ({', '.join(PROFILES)}) nor a file")
    return read_tuned(source)


def check_params(p: dict[str, Any]) -> dict[str, float]:
    """The tuned values, checked in Rust against :data:`SPACE` (names and ranges), missing ones untuned."""
    return _core.check_tuned(p)


def apply(best_scenario: dict[str, Any], params: dict[str, Any], keep: Iterable[str] = ()) -> dict[str, Any]:
    """The ``best`` scenario (from :func:`~heavecomp.api.best_controller`) with tuned values as
    its controller's fields; the fields named in ``keep`` stay as the scenario has them."""
    p = check_params(params)
    keep = set(keep)
    s = dict(best_scenario)
    s["controller"] = {**s["controller"], **{k: v for k, v in p.items() if k not in keep}}
    return s


@dataclass
class TuneResult:
    """The best trial, its objective and per-case ratios, and every trial."""

    params: dict[str, float]
    objective: float
    ratios: dict[str, float]
    trials: list[dict[str, Any]] = field(default_factory=list)
    cases: list[str] = field(default_factory=list)
    seed: int = 0
    untuned_objective: float = math.nan


def score_one(scenario: dict[str, Any], _keep: bool = False) -> float:
    """Error std [rev] of one run — on an elastic cable the payload's motion std — +∞ if the plant's
    integration fails (top level, so it pickles).
    Any other error is the caller's and is raised (every point of SPACE is a valid controller)."""
    from heavecomp.api import run_scenario
    from heavecomp.errors import HeavecompError

    try:
        r = run_scenario(scenario)
    except HeavecompError as e:
        # the extension's exception classes do not pickle across processes; the message does
        raise RuntimeError(f"{type(e).__name__}: {e}") from None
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
    from heavecomp.api import best_controller
    from heavecomp.reproduce.runner import _execute

    if cases is None:
        from heavecomp.reproduce.registry import TUNING_CASES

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
        return _execute([(s, False) for s in scenarios], workers, dask_scheduler, tick, fn=score_one)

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


def write_tuned(path: str | Path, result: TuneResult, command: str = "") -> None:
    """Writes the tuned values and their provenance as TOML (read back by :func:`read_tuned`)."""
    when = datetime.now(UTC).strftime("%Y-%m-%dT%H:%M:%SZ")
    lines = [
        "# heavecomp tune: values for --controller best (heavecomp.tune.SPACE), and how they were found",
        "[tuned]",
        *(f"{k} = {v!r}" for k, v in result.params.items()),
        "",
        "[provenance]",
        f'date = "{when}"',
        f"command = {command!r}" if command else 'command = ""',
        f"seed = {result.seed}",
        f"trials = {len(result.trials)}",
        f"objective = {result.objective:.6g}  # geometric mean of error std(best) / error std(thesis MPC)",
        f"untuned_objective = {result.untuned_objective:.6g}",
        "",
        "[provenance.ratios]  # per tuning case: error std(best) / error std(thesis MPC)",
        *(f"{_toml_key(n)} = {r:.6g}" for n, r in result.ratios.items()),
        "",
    ]
    atomic_write_text(Path(path), "\n".join(lines))


def _toml_key(name: str) -> str:
    return '"' + name.replace("\\", "\\\\").replace('"', '\\"') + '"'


def read_tuned(path: str | Path) -> dict[str, float]:
    """The ``[tuned]`` table of a file written by :func:`write_tuned`, checked."""
    p = Path(path)
    if not p.is_file():
        raise DataError(f"{p}: no such file")
    try:
        doc = tomllib.loads(p.read_text())
    except tomllib.TOMLDecodeError as e:
        raise DataError(f"{p}: not TOML ({e})") from None
    if not isinstance(doc.get("tuned"), dict):
        raise DataError(f"{p}: no [tuned] table")
    return check_params(doc["tuned"])


# the recorded profiles (read once at import); `--controller best` uses the default one
RECORDED_PROFILES: dict[str, dict[str, float]] = {name: _core.best_profile(name) for name in PROFILES}
RECORDED: dict[str, float] = RECORDED_PROFILES["default"]
