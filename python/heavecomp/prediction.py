"""Scoring heave predictors on records (``heavecomp predict``).

One rule for every method (Rust: ``heavecomp_sim::prediction``): for horizon h, the error is the
prediction made at t for t + h minus the measured value at t + h; NRMSE = RMS(error) / std(measured)
over the scored span after the warm-up (120 s); a sample is scored only if its history window and
its target are free of gaps. With ``noise_peak_m`` the predictor sees the record plus uniform noise
(the thesis's "20 Hz, 0.05 peak", §4.4.3) and is scored against the clean record.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from heavecomp import _core
from heavecomp.errors import ConfigError
from heavecomp.motion import MotionRecord, read_record, to_uniform

METHODS = tuple(_core.PREDICT_METHODS)  # thesis, kalman, ar, ar-aic
DEFAULT_HORIZONS_S = (0.25, 0.5, 1.0, 2.0, 5.0)


@dataclass
class PredictionResult:
    """One method's scores on one record."""

    method: str
    horizons_s: list[float]
    nrmse: list[float]
    n_scored: list[int]
    rejected: dict[str, int] = field(default_factory=dict)
    snapshot: np.ndarray | None = None

    def to_dict(self) -> dict[str, Any]:
        """The ``--json`` layout: ``{"method", "nrmse": {"0.25": ...}, "n_scored": {...}, "rejected"}``."""
        key = [f"{h:g}" for h in self.horizons_s]
        return {
            "method": self.method,
            "nrmse": {k: (None if not np.isfinite(v) else v) for k, v in zip(key, self.nrmse)},
            "n_scored": dict(zip(key, self.n_scored)),
            "rejected": dict(self.rejected),
        }


def predict_record(
    record: MotionRecord | str | Path,
    methods: tuple[str | dict, ...] | list[str | dict] = METHODS,
    horizons_s: tuple[float, ...] | list[float] = DEFAULT_HORIZONS_S,
    rate_hz: float = 20.0,
    warmup_s: float = 120.0,
    duration_s: float | None = None,
    noise_peak_m: float | None = None,
    seed: int = 0,
    snapshot_at_s: float | None = None,
    heave_sign: float | None = None,
    progress=None,
) -> list[PredictionResult]:
    """Scores each method on the record (a file path or a :class:`MotionRecord`). A method is a name
    (:data:`METHODS`) or a full predictor configuration, e.g. ``{"kind": "ar", "order": 120}``
    (fields: ``heavecomp_core::predict``'s ``ArConfig`` / ``HarmonicConfig``); its result is labelled
    with the configuration's JSON."""
    rec = record if isinstance(record, MotionRecord) else read_record(record, heave_sign)
    for m in methods:
        if not isinstance(m, dict) and m not in METHODS:
            raise ConfigError(f"method = {m!r} is not one of {', '.join(METHODS)} (or a configuration dict)")
    if not (np.isfinite(rate_hz) and 0 < rate_hz <= 1000):
        raise ConfigError(f"rate_hz = {rate_hz} is out of range: must be in (0, 1000]")
    u, n_gap = to_uniform(rec, rate_hz)
    if duration_s is not None:
        if not duration_s > 0:
            raise ConfigError(f"duration_s = {duration_s} is out of range: must be > 0")
        u = u[: int(duration_s * rate_hz) + 1]
    rejected = dict(rec.rejected)
    if n_gap:
        rejected["gap"] = n_gap
    out = []
    for m in methods:
        s = _core.score_prediction(
            m, np.ascontiguousarray(u), rate_hz, [float(h) for h in horizons_s], warmup_s, warmup_s,
            noise_peak_m, seed, snapshot_at_s,
        )  # fmt: skip
        label = m if isinstance(m, str) else json.dumps(m, sort_keys=True)
        # a predictor whose output went non-finite is reported, not scored as inf
        why = rejected | ({"diverged": s["diverged"]} if s["diverged"] else {})
        out.append(PredictionResult(label, s["horizons_s"], s["nrmse"], s["n_scored"], why, s["snapshot"]))
        if progress is not None:
            progress()
    return out
