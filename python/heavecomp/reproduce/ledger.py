"""The fidelity ledger: every thesis number a run reproduces, tagged **calibration** (heavecomp fitted
or built a parameter from it, so it cannot validate that parameter) or **validation** (nothing was
fitted to it), with ours beside it; and the rows beyond the thesis against their targets.

A row *agrees* when ours is within ±25 % of the thesis (0.75 ≤ ours/thesis ≤ 1.25). The split is the
registry's (``Experiment.calibration``), decided before any fit and written down with its reason.
"""

from __future__ import annotations

import re
import statistics
from typing import Any

#: ours/thesis within this of 1 agrees
TOLERANCE = 0.25


def agrees(ratio: float | None) -> bool:
    """Whether ours is within ±25 % of the thesis."""
    return ratio is not None and abs(ratio - 1.0) <= TOLERANCE


def tag_row(experiment, label: str, thesis: float | None, ratio: float | None) -> dict[str, Any]:
    """The ledger fields of one row: ``tag`` (calibration | validation | beyond | None: nothing to
    compare) and ``why`` (a calibration's reason), ``miss_why`` (a validation row outside ±25 %:
    what is known of why, if the registry says) or ``target`` (the largest ratio that meets a
    beyond-the-thesis target)."""
    for pattern, limit in experiment.targets.items():
        if re.match(pattern, label):
            return {"tag": "beyond", "target": limit}
    if thesis is None or not experiment.in_ledger:
        return {"tag": None}
    for pattern, why in experiment.calibration.items():
        if re.match(pattern, label):
            return {"tag": "calibration", "why": why}
    if not agrees(ratio):
        for pattern, why in experiment.misses.items():
            if re.match(pattern, label):
                return {"tag": "validation", "miss_why": why}
    return {"tag": "validation"}


def _counts(rows: list[dict[str, Any]]) -> dict[str, Any]:
    ratios = [r["ratio"] for r in rows if r["ratio"] is not None and r["ratio"] > 0]
    return {
        "rows": len(rows),
        "within_25_percent": sum(agrees(r["ratio"]) for r in rows),
        "median_ratio": statistics.median(ratios) if ratios else None,
    }


def summary(experiments: dict[str, dict[str, Any]]) -> dict[str, Any]:
    """The ledger of a run's results (``results["experiments"]``): its rows, and per tag and per
    experiment how many agree; the beyond-the-thesis rows and how many meet their target."""

    def tagged(*tags: str) -> list[dict[str, Any]]:
        return [{"experiment": n, **r} for n, e in experiments.items() for r in e["rows"] if r.get("tag") in tags]

    rows, beyond = tagged(*LEDGER_TAGS), tagged("beyond")
    per_experiment = {
        name: {
            "all": _counts([r for r in rows if r["experiment"] == name]),
            **{tag: _counts([r for r in rows if r["experiment"] == name and r["tag"] == tag]) for tag in LEDGER_TAGS},
        }
        for name in experiments
        if any(r["experiment"] == name for r in rows)
    }
    return {
        "tolerance": TOLERANCE,
        "rows": rows,
        "by_tag": {tag: _counts([r for r in rows if r["tag"] == tag]) for tag in LEDGER_TAGS},
        "by_experiment": per_experiment,
        "beyond": {
            "rows": beyond,
            "met": sum(r["ratio"] is not None and r["ratio"] <= r["target"] for r in beyond),
            "total": len(beyond),
        },
    }


LEDGER_TAGS = ("calibration", "validation")
