"""One scenario, one answer: the same scenario run by Rust alone (`heavecomp_sim::run`, through the
`run_scenarios` example, which resolves it itself), by the Python API and by the CLI gives the same
trace, bit for bit — every plant, controller (best included), reference kind, load and sensor."""

import json
import shutil
import subprocess
import sys
from pathlib import Path

import heavecomp
import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[1]

SINE = {"reference": "sine", "freq_hz": 0.15, "amplitude_rev": 2.0, "duration_s": 8.0}
CASE = {"duration_s": 12.0, "score_from_s": 2.0, "reference": "case"}
HYD = {"plant": "hydraulic"}

CASES: dict[str, dict] = {
    "identified/mpc/sine": {**SINE, "controller": "mpc"},
    "identified/pid/sine": {**SINE, "controller": "pid", "freq_hz": 0.1},
    "identified/best/sine": {**SINE, "controller": "best"},
    "identified/mpc/step": {
        "controller": "mpc",
        "reference": "step",
        "amplitude_rev": 1.0,
        "step_at_s": 1.0,
        "duration_s": 5.0,
    },  # fmt: skip
    "identified/pid/step": {"controller": "pid", "reference": "step", "amplitude_rev": 0.5, "duration_s": 5.0},
    "identified/mpc/case a": {**CASE, "controller": "mpc", "case": "a"},
    "identified/mpc/case b noisy, hold": {**CASE, "controller": "mpc", "case": "b", "noise": True, "preview": "hold"},
    "identified/best/case c, ar preview": {**CASE, "controller": "best", "case": "c", "preview": "ar"},
    "identified/mpc/sea": {
        "controller": "mpc",
        "reference": "sea",
        "hs_m": 2.5,
        "tp_s": 8.0,
        "seed": 3,
        "duration_s": 10.0,
    },  # fmt: skip
    "identified/pid/sea, lever arm": {
        "controller": "pid",
        "reference": "sea",
        "hs_m": 2.0,
        "tp_s": 9.0,
        "seed": 4,
        "lever_arm_m": (10.0, 2.0, 5.0),
        "duration_s": 10.0,
    },  # fmt: skip
    "identified/open loop/voltage ramp": {"reference": "voltage-ramp", "duration_s": 20.0},
    "identified/mpc/heave file": {"controller": "mpc", "reference": "heave-file", "heave_file": "HEAVE"},
    "identified/mpc + integral/sine": {**SINE, "controller": "mpc", "integral": 10.0},
    "identified/mpc Np 10 Nc 2 R 1/sine": {**SINE, "controller": "mpc", "np": 10, "nc": 2, "r": 1.0},
    "identified/mpc/sine, 1 cm sensor at 100 Hz": {
        **SINE,
        "controller": "mpc",
        "motion": {"resolution_m": 0.01, "rate_hz": 100.0, "smoothing_samples": 5},
    },  # fmt: skip
    "hydraulic/mpc/sine": {**SINE, **HYD, "controller": "mpc"},
    "hydraulic/pid/sine": {**SINE, **HYD, "controller": "pid"},
    "hydraulic/best/case a": {**CASE, **HYD, "controller": "best", "case": "a"},
    "hydraulic/mpc/case a, 1800 N·m + CBV": {
        **CASE,
        **HYD,
        "controller": "mpc",
        "case": "a",
        "load_nm": 1800.0,
        "cbv": True,
    },  # fmt: skip
    "hydraulic/best/case a, 1800 N·m + CBV": {
        **CASE,
        **HYD,
        "controller": "best",
        "case": "a",
        "load_nm": 1800.0,
        "cbv": True,
    },  # fmt: skip
    "hydraulic/best/case a, 300 m cable": {**CASE, **HYD, "controller": "best", "case": "a", "cable_length_m": 300.0},
    "hydraulic/mpc/sine, 10 m cable": {**SINE, **HYD, "controller": "mpc", "cable_length_m": 10.0},
    "hydraulic/pid/step": {**HYD, "controller": "pid", "reference": "step", "amplitude_rev": 1.0, "duration_s": 4.0},
    "hydraulic/mpc/sine, 1 ms command delay": {**SINE, **HYD, "controller": "mpc", "command_delay_s": 0.001},
    "hydraulic/best noisy-sensor/case b noisy": {
        **CASE,
        **HYD,
        "controller": "best",
        "case": "b",
        "noise": True,
        "tuned": "noisy-sensor",
    },  # fmt: skip
}
# compared column by column; solve_ns is a wall-clock measurement
COLUMNS = [c for c in heavecomp.Trace.__dataclass_fields__ if c != "solve_ns"]


@pytest.fixture(scope="module")
def scenarios(tmp_path_factory) -> dict[str, dict]:
    d = tmp_path_factory.mktemp("one-answer")
    t = np.arange(0, 10.0, 0.05)
    heave = d / "heave.csv"
    heave.write_text("time_s,heave_m\n" + "".join(f"{float(a)!r},{float(0.8 * np.sin(0.9 * a))!r}\n" for a in t))
    out = {}
    for name, opts in CASES.items():
        opts = dict(opts)
        if opts.get("heave_file") == "HEAVE":
            opts["heave_file"] = heave
        out[name] = heavecomp.scenario(**opts)
    return out


@pytest.fixture(scope="module")
def api_traces(scenarios) -> dict[str, dict]:
    return {n: _columns(heavecomp.run_scenario(s).trace) for n, s in scenarios.items()}


def _columns(trace) -> dict[str, np.ndarray]:
    return {c: np.asarray(getattr(trace, c), dtype=float) for c in COLUMNS}


def _same(a: dict[str, np.ndarray], b: dict[str, np.ndarray]) -> list[str]:
    """The columns that differ (NaN equal to NaN, otherwise bit for bit)."""
    return [c for c in COLUMNS if not (a[c].shape == b[c].shape and np.array_equal(a[c], b[c], equal_nan=True))]


def test_the_cases_cover_every_kind(scenarios):
    resolved = [heavecomp.api.resolved_scenario(s) for s in scenarios.values()]
    assert len(resolved) >= 20
    assert {r["plant"]["kind"] for r in resolved} == {"identified", "hydraulic"}
    assert {r["controller"]["kind"] for r in resolved} == {"mpc", "pid", "best"}
    kinds = {r["reference"]["kind"] for r in resolved}
    assert kinds >= {"sine", "step", "case", "sea", "heave", "voltage_ramp"}, kinds
    loads = {r["plant"].get("load", {}).get("kind") for r in resolved if r["plant"]["kind"] == "hydraulic"}
    assert loads == {"torque", "cable"}


def test_rust_alone_gives_the_python_apis_traces(scenarios, api_traces, tmp_path):
    if not shutil.which("cargo"):
        pytest.skip("needs cargo to build the Rust example")
    src, dst = tmp_path / "scenarios.json", tmp_path / "results.json"
    names = list(scenarios)
    src.write_text(json.dumps([scenarios[n] for n in names]))
    p = subprocess.run(
        ["cargo", "run", "-q", "-p", "heavecomp-sim", "--example", "run_scenarios", "--", str(src), str(dst)],
        cwd=REPO, capture_output=True, text=True, timeout=1800,
    )  # fmt: skip
    assert p.returncode == 0, p.stderr
    results = json.loads(dst.read_text())
    differ = {}
    for name, r in zip(names, results):
        assert "error" not in r, (name, r)
        rust = {c: np.array([np.nan if v is None else v for v in r["trace"][c]], dtype=float) for c in COLUMNS}
        if bad := _same(rust, api_traces[name]):
            differ[name] = bad
    assert not differ, differ


def test_the_cli_gives_the_python_apis_traces(scenarios, api_traces, tmp_path):
    differ = {}
    for i, (name, s) in enumerate(scenarios.items()):
        f, trace = tmp_path / f"s{i}.json", tmp_path / f"t{i}.csv"
        f.write_text(json.dumps(s))
        p = subprocess.run(
            [sys.executable, "-m", "heavecomp", "run", "--scenario", str(f), "--trace", str(trace), "--json"],
            capture_output=True, text=True, timeout=600,
        )  # fmt: skip
        assert p.returncode in (0, 3), (name, p.stderr)
        cli = np.genfromtxt(trace, delimiter=",", names=True)
        cols = {c: np.asarray(cli[c], dtype=float) for c in COLUMNS}
        if bad := _same(cols, api_traces[name]):
            differ[name] = bad
    assert not differ, differ
