"""Helpers for the analysis scripts that rebuild a thesis case as a heave record: write it, run a
controller on it over a scoring window on the testbed (the identified plant with its loop latency, as
`heavecomp reproduce` runs it), and scale it until the thesis PID's error there is the testbed's (the
rule `calibrate_cases` applies to the reconstructed cases)."""

from pathlib import Path

import heavecomp
import numpy as np
from heavecomp.reproduce.assumptions import TESTBED_LATENCY_S
from heavecomp.reproduce.registry import PID


def write(path: Path, t: np.ndarray, h: np.ndarray) -> None:
    np.savetxt(path, np.column_stack([t, h]), delimiter=",", header="time_s,heave_m", comments="")


def on_record(path: Path, controller: dict, preview, window: tuple[float, float]) -> float:
    """The error std [rev] of `controller` with `preview` on the record, scored over `window` [s], on the
    testbed (with its loop latency)."""
    s = heavecomp.scenario(reference="heave-file", heave_file=path, score_from_s=window[0], score_to_s=window[1])
    run = {**s, "controller": controller, "preview": preview, "command_delay_s": TESTBED_LATENCY_S}
    return heavecomp.run_scenario(run).metrics.error_std_rev


def calibrated(t: np.ndarray, shape: np.ndarray, path: Path, pid_target: float, window: tuple[float, float]) -> float:
    """The peak [m] at which the thesis PID's error on `shape` (peak 1) is `pid_target` (bisection);
    leaves the record at that peak in `path`."""
    lo, hi = 0.3, 5.0
    for _ in range(30):
        peak = 0.5 * (lo + hi)
        write(path, t, shape * peak)
        lo, hi = (peak, hi) if on_record(path, PID, "exact", window) < pid_target else (lo, peak)
    write(path, t, shape * peak)
    return peak
