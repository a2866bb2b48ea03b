"""Result objects of a run: named fields, NumPy arrays, no bare tuples."""

from __future__ import annotations

import csv
from dataclasses import asdict, dataclass, field, fields, make_dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np

from heavecomp import _core
from heavecomp.units import rev_to_m

# status codes of heavecomp_core::signals::StepStatus, by code
STATUS_NAMES: dict[int, str] = dict(_core.STATUS_NAMES)


class _TraceMethods:
    if TYPE_CHECKING:  # the columns are made at import time from Rust's list (below)
        __dataclass_fields__: ClassVar[dict[str, Any]]

        def __getattr__(self, name: str) -> np.ndarray: ...

    @property
    def error_m(self) -> np.ndarray:
        """Tracking error in metres of heave."""
        return rev_to_m(self.error_rev)

    def __len__(self) -> int:
        return len(self.time_s)

    def to_csv(self, path: str | Path) -> None:
        """Writes the trace as CSV with a header row (column names as the fields)."""
        names = [f.name for f in fields(self)]
        cols = [getattr(self, n) for n in names]
        with Path(path).open("w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(names)
            for row in zip(*cols):
                w.writerow([repr(float(v)) if isinstance(v, np.floating) else int(v) for v in row])


def _trace_doc() -> str:
    rows = "\n".join(
        f"    {name}: {what} [{unit}]" if unit else f"    {name}: {what}" for name, unit, what in _core.TRACE_COLUMNS
    )
    return f"One row per controller sample, a NumPy array per column (heavecomp_sim::trace::COLUMNS):\n\n{rows}\n"


if TYPE_CHECKING:

    class Trace(_TraceMethods):
        def __init__(self, **columns: np.ndarray) -> None: ...

else:  # the columns are Rust's (heavecomp_sim::trace::COLUMNS), listed here from there
    Trace = make_dataclass(
        "Trace",
        [(name, np.ndarray) for name, _, _ in _core.TRACE_COLUMNS],
        bases=(_TraceMethods,),
        frozen=True,
        namespace={"__doc__": _trace_doc(), "__module__": __name__},
    )


@dataclass(frozen=True)
class Metrics:
    """Tracking-error statistics over the scoring window (thesis §4.3: error standard deviation)."""

    error_std_rev: float
    error_std_m: float
    error_mean_rev: float
    error_max_abs_rev: float
    error_max_abs_m: float
    n_scored: int
    score_from_s: float
    score_to_s: float


@dataclass(frozen=True)
class SolveTime:
    """Wall time of one control step (controller + valve corrections), in microseconds."""

    median_us: float
    p99_us: float
    max_us: float


@dataclass(frozen=True)
class PlantFault:
    """The plant's integration failed: the trace stops at ``time_s``; ``state`` went to ``value``."""

    time_s: float
    state: str
    value: float

    def message(self) -> str:
        return (
            f"the plant became numerically unstable at t = {self.time_s:g} s: "
            f"state {self.state} = {self.value:g}; the trace stops there"
        )


@dataclass(frozen=True)
class HydraulicReport:
    """What the hydraulic plant reached: peak and minimum pressure per line [bar gauge], cavitation
    (a line below the oil's cavitation pressure) and relief (a line at the valve's port relief
    valves' opening pressure, or above the pump's cut-off when they are not fitted)."""

    peak_pressure_bar: dict[str, float]
    min_pressure_bar: dict[str, float]
    cavitation: bool
    cavitation_s: float
    relief_bar: float
    above_relief: bool
    peak_pump_flow_lpm: float


@dataclass(frozen=True)
class Touchdown:
    """The payload's first contact with the seabed (a scenario's ``seabed``): when, and its speed
    towards the seabed then [m/s]."""

    time_s: float
    speed_mps: float


@dataclass(frozen=True)
class TransitionReport:
    """A mode request (a scenario's ``mode_requests``) and the 10 s after it: the largest change of
    the controller's command from one sample to the next [V] and of the cable tension from its value
    at the request [N, NaN without a cable]."""

    time_s: float
    from_mode: str
    to_mode: str
    accepted: bool
    max_command_step_v: float
    max_tension_change_n: float


@dataclass(frozen=True)
class SafetyReport:
    """What the line guard (a scenario's ``safety``) did: the time it rendered, saw the wire slack and
    held the set-point at an end limit [s], and the line it rendered [m]."""

    rendering_s: float
    slack_s: float
    at_limit_s: float
    rendered_m: float


@dataclass(frozen=True)
class RunResult:
    """Everything one run produced, plus the fully resolved scenario that produced it.

    ``metrics`` score against the set-point the controller was given; for a noisy reference (a thesis
    case with sensor noise, as the thesis scored it) ``true_metrics`` score the same run against the
    noise-free set-point: the load's own motion, and ``sensor_metrics`` the sensor's own error (what
    the controller read less the true set-point). On an elastic cable ``payload_metrics`` are the
    statistics of the payload's own motion in the earth's frame (``trace.payload_m``), what heave
    compensation is for. ``transitions`` report each mode request, ``safety`` what the line guard
    did. With a seabed, ``touchdown`` is
    the payload's first contact with it (``None`` if it never reached it)."""

    trace: Trace
    metrics: Metrics
    solve_time: SolveTime
    wall_time_s: float
    controller: str
    plant: str
    scenario: dict[str, Any] = field(repr=False)
    fault: PlantFault | None = None
    hydraulics: HydraulicReport | None = None
    true_metrics: Metrics | None = None
    sensor_metrics: Metrics | None = None
    payload_metrics: Metrics | None = None
    touchdown: Touchdown | None = None
    transitions: tuple[TransitionReport, ...] = ()
    safety: SafetyReport | None = None

    @classmethod
    def _from_core(cls, d: dict[str, Any], scenario: dict[str, Any]) -> RunResult:
        return cls(
            trace=Trace(**d["trace"]),
            metrics=_metrics(d["metrics"]),
            solve_time=SolveTime(**{k: _num(v) for k, v in d["solve_time"].items()}),
            wall_time_s=d["wall_time_s"],
            controller=d["controller"],
            plant=d["plant"],
            scenario=scenario,
            fault=PlantFault(**{k: _num(v) if k != "state" else v for k, v in d["fault"].items()})
            if d["fault"]
            else None,
            hydraulics=_hydraulics(d["hydraulics"]) if d["hydraulics"] else None,
            true_metrics=_metrics(d["true_metrics"]) if d.get("true_metrics") else None,
            sensor_metrics=_metrics(d["sensor_metrics"]) if d.get("sensor_metrics") else None,
            payload_metrics=_metrics(d["payload_metrics"]) if d.get("payload_metrics") else None,
            touchdown=Touchdown(**d["touchdown"]) if d.get("touchdown") else None,
            transitions=tuple(
                TransitionReport(
                    time_s=t["time_s"],
                    from_mode=t["from"],
                    to_mode=t["to"],
                    accepted=t["accepted"],
                    max_command_step_v=_num(t["max_command_step_v"]),
                    max_tension_change_n=_num(t["max_tension_change_n"]),
                )
                for t in d.get("transitions") or ()
            ),
            safety=SafetyReport(**d["safety"]) if d.get("safety") else None,
        )

    def summary(self) -> dict[str, Any]:
        """The metrics and run information as a flat, JSON-ready dict (the CLI's ``--json`` output)."""
        out: dict[str, Any] = {"controller": self.controller, "plant": self.plant}
        out["reference"] = self.scenario.get("reference", {}).get("kind")
        out.update(asdict(self.metrics))
        out["wall_time_s"] = self.wall_time_s
        st = self.solve_time
        out["solve_time_us"] = {"median": st.median_us, "p99": st.p99_us, "max": st.max_us}
        out["status_counts"] = {
            STATUS_NAMES.get(int(c), str(int(c))): int(n)
            for c, n in zip(*np.unique(self.trace.status, return_counts=True))
        }
        if self.true_metrics is not None:
            out["true_metrics"] = asdict(self.true_metrics)
        if self.sensor_metrics is not None:
            out["sensor_metrics"] = asdict(self.sensor_metrics)
        if self.payload_metrics is not None:
            out["payload_metrics"] = asdict(self.payload_metrics)
        if self.hydraulics is not None:
            out["hydraulics"] = asdict(self.hydraulics)
        if self.touchdown is not None:
            out["touchdown"] = asdict(self.touchdown)
        if self.transitions:
            out["transitions"] = [asdict(t) for t in self.transitions]
        if self.safety is not None:
            out["safety"] = asdict(self.safety)
        out["fault"] = asdict(self.fault) if self.fault else None
        return out


def _metrics(d: dict[str, Any]) -> Metrics:
    return Metrics(**{k: _num(v) for k, v in d.items()})


def _hydraulics(d: dict[str, Any]) -> HydraulicReport:
    d = dict(d)
    for k in ("peak_pressure_bar", "min_pressure_bar"):
        d[k] = {name: float(v) for name, v in d[k]}
    return HydraulicReport(**d)


def _num(v: Any) -> Any:
    """Rust serialises NaN as None; bring it back as NaN."""
    return float("nan") if v is None else v
