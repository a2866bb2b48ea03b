"""Type stubs of the Rust extension ``heavecomp._core`` (crates/heavecomp-py): checked against the
built module by ``python -m mypy.stubtest heavecomp._core`` in CI."""

import os
from collections.abc import Sequence
from typing import Any

import numpy as np
import numpy.typing as npt

__all__ = [
    "HeavecompError",
    "ConfigError",
    "DataError",
    "run_scenario",
    "resolve_scenario",
    "recorded_model",
    "runtime_configs",
    "write_key",
    "best_profile",
    "check_tuned",
    "MAX_DEPTH",
    "TRACE_COLUMNS",
    "STATUS_NAMES",
    "M_PER_REV",
    "DRUM_DIAMETER_M",
    "TESTBED_LATENCY_S",
    "BEST_SPACE",
    "payload_compensation",
    "drum_turns",
    "discretize_model",
    "reference_series",
    "score_prediction",
    "resample_uniform",
    "parse_motion",
    "hydraulic_derivative",
    "hydraulic_trajectory",
    "PREDICT_METHODS",
    "__version__",
]

__version__: str
PREDICT_METHODS: list[str]
BEST_SPACE: tuple[dict[str, Any], ...]
MAX_DEPTH: int
TRACE_COLUMNS: list[tuple[str, str, str]]
STATUS_NAMES: list[tuple[int, str]]
M_PER_REV: float
DRUM_DIAMETER_M: float
TESTBED_LATENCY_S: float

class HeavecompError(Exception):
    """Base class of every heavecomp error."""

    field: str | None
    bound: str | None
    value: float | None

class ConfigError(HeavecompError):
    """A configuration value is out of range, inconsistent or unknown; ``field`` names it."""

class DataError(HeavecompError):
    """Input data (a heave record, ...) is unusable; the message says where."""

def run_scenario(scenario: Any) -> dict[str, Any]: ...
def resolve_scenario(scenario: Any = None) -> dict[str, Any]: ...
def recorded_model(plant: Any) -> dict[str, Any] | None: ...
def runtime_configs(
    scenario: Any,
    motion_format: str,
    mru_rate_hz: float,
    key_file: str | os.PathLike[str],
    smoothing_samples: int | None = None,
) -> tuple[dict[str, Any], dict[str, Any]]: ...
def write_key(path: str | os.PathLike[str]) -> None: ...
def best_profile(name: str) -> dict[str, Any]: ...
def check_tuned(values: Any) -> dict[str, Any]: ...
def payload_compensation(load: Any) -> dict[str, Any] | None: ...
def drum_turns(drum: Any, lines_m: list[float]) -> tuple[list[float], float]: ...
def discretize_model(ts_s: float, model: Any = None) -> tuple[list[list[float]], list[float]]: ...
def reference_series(
    reference: Any, ts_s: float = 0.05, duration_s: float | None = None
) -> dict[str, npt.NDArray[np.float64]]: ...
def score_prediction(
    method: Any,
    measured: npt.NDArray[np.float64],
    rate_hz: float = 20.0,
    horizons_s: Sequence[float] = ...,
    warmup_s: float = 120.0,
    window_s: float = 120.0,
    noise_peak_m: float | None = None,
    seed: int = 0,
    snapshot_at_s: float | None = None,
) -> dict[str, Any]: ...
def resample_uniform(
    t_s: npt.NDArray[np.float64], heave_m: npt.NDArray[np.float64], rate_hz: float, max_gap_s: float
) -> npt.NDArray[np.float64]: ...
def parse_motion(
    fmt: str, messages: Sequence[bytes], heave_sign: float
) -> tuple[npt.NDArray[np.float64], list[str | None]]: ...
def hydraulic_derivative(plant: Any, y: Sequence[float], valve_v: float) -> npt.NDArray[np.float64]: ...
def hydraulic_trajectory(
    plant: Any, valve_v: float, dt_s: float, n_steps: int
) -> tuple[npt.NDArray[np.float64], str | None]: ...
