"""Scenario library (issue: thesis test cases, sea states, vessel motion)."""

import json
import math
import subprocess
import sys

import heavecomp
import numpy as np
import pytest
from doc_quotes import check_scenarios_md_case_table, check_scenarios_md_pay_out
from heavecomp import ConfigError, DataError
from heavecomp.reproduce.assumptions import TESTBED_LATENCY_S
from scipy.signal import welch

# thesis testbed PID error std [rev] (§4.4.2; numbers.md)
TESTBED_PID = {"benchmark": 0.01911, "a": 0.01704, "b": 0.07235, "c": 0.1528}
A_PEAK_M = 1.718  # the calibrated scale of Test Case A (heavecomp_sim::cases::CaseParams::CALIBRATED)


def cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "heavecomp", *args], capture_output=True, text=True, timeout=300)


def _dominant_period_s(t, h):
    spec = np.abs(np.fft.rfft(h - h.mean())) ** 2
    f = np.fft.rfftfreq(len(h), t[1] - t[0])
    return 1.0 / f[np.argmax(spec[1:]) + 1]


def test_exported_case_a_has_the_table_3_1_shape_at_the_derived_scale(tmp_path):
    """Table 3.1 (±2.5 m, 7.5 s, 2.1 m/s) scaled to the calibrated 1.718 m peak: 7.5 s, 1.44 m/s."""
    out = tmp_path / "a.csv"
    p = cli("scenario", "export", "--reference", "case", "--case", "a", "--out", str(out))
    assert p.returncode == 0, p.stderr
    d = np.genfromtxt(out, delimiter=",", names=True)
    t, h, rev = d["time_s"], d["heave_m"], d["reference_rev"]
    assert t[-1] == pytest.approx(450.0)
    np.testing.assert_allclose(rev, h / (math.pi * 0.4064), rtol=1e-6)
    assert abs(np.abs(h).max() / A_PEAK_M - 1) < 0.10
    assert abs(_dominant_period_s(t, h) / 7.5 - 1) < 0.10
    v_peak = np.abs(np.diff(h) / np.diff(t)).max()
    assert abs(v_peak / (2.1 * A_PEAK_M / 2.5) - 1) < 0.10, v_peak


@pytest.mark.parametrize("seed", [0, 1, 2, 3])
def test_one_hour_jonswap_has_the_requested_hs_and_tp(seed):
    hs, tp = 2.5, 8.0
    s = heavecomp.reference_series(
        reference="sea", hs_m=hs, tp_s=tp, seed=seed, rao={"kind": "unit"}, duration_s=3600.0, ts_s=0.05
    )
    eta = s["heave_m"]
    assert abs(4 * eta.std() / hs - 1) < 0.05
    f, pxx = welch(eta, fs=20.0, nperseg=8192)
    k = int(np.argmax(pxx))
    # parabolic interpolation of the spectral peak
    a, b, c = pxx[k - 1], pxx[k], pxx[k + 1]
    fp = f[k] + 0.5 * (a - c) / (a - 2 * b + c) * (f[1] - f[0])
    assert abs(1 / fp / tp - 1) < 0.05, 1 / fp


@pytest.fixture(scope="module")
def pid_on_cases():
    return {c: heavecomp.run(controller="pid", reference="case", case=c).metrics for c in TESTBED_PID}


@pytest.mark.parametrize("case", sorted(TESTBED_PID))
def test_pid_on_reconstructed_cases_is_within_30_percent_of_the_testbed(pid_on_cases, case):
    m = pid_on_cases[case]
    assert m.score_from_s == 120.0 and m.score_to_s == (215.0 if case == "benchmark" else 240.0)
    assert abs(m.error_std_rev / TESTBED_PID[case] - 1) < 0.30, (case, m.error_std_rev)


@pytest.mark.parametrize("case", sorted(TESTBED_PID))
def test_the_cases_are_calibrated_on_the_reproductions_testbed(case):
    """The amplitudes are bisected (examples/calibrate_cases.rs) until the thesis PID on the identified
    plant with the testbed's loop latency gives the testbed PID's error; a case or plant change that
    moves it fails here until they are re-derived."""
    m = heavecomp.run(controller="pid", reference="case", case=case, command_delay_s=TESTBED_LATENCY_S).metrics
    assert abs(m.error_std_rev / TESTBED_PID[case] - 1) < 0.005, (case, m.error_std_rev)


def test_mpc_beats_pid_on_every_case_and_b_c_hurt_pid_most(pid_on_cases):
    mpc = {c: heavecomp.run(controller="mpc", reference="case", case=c).metrics.error_std_rev for c in TESTBED_PID}
    for c in TESTBED_PID:
        assert mpc[c] < pid_on_cases[c].error_std_rev, c
    # the thesis's observation (§4.4.2): the added high frequencies raise the PID's error far more
    assert pid_on_cases["b"].error_std_rev / mpc["b"] > pid_on_cases["a"].error_std_rev / mpc["a"]


def test_the_case_table_of_scenarios_md_is_what_the_runs_give():
    check_scenarios_md_case_table()


def test_noise_adds_error_and_the_true_heave_scores_the_load_motion():
    clean = heavecomp.run(controller="pid", reference="case", case="a")
    noisy = heavecomp.run(controller="pid", reference="case", case="a", noise=True)
    assert clean.true_metrics is None and "true_metrics" not in clean.summary()
    assert noisy.metrics.error_std_rev > clean.metrics.error_std_rev + 0.005
    # against the true heave the noise is not in the error: var(sensor-scored) = var(true) + var(noise)
    noise_rev = 0.05 / math.sqrt(3) / (math.pi * 0.4064)
    true = noisy.true_metrics.error_std_rev
    assert true < noisy.metrics.error_std_rev
    assert math.hypot(true, noise_rev) == pytest.approx(noisy.metrics.error_std_rev, rel=0.05)
    assert noisy.summary()["true_metrics"]["error_std_rev"] == true


def test_sea_state_options_reach_the_simulation():
    base = dict(reference="sea", hs_m=2.0, tp_s=7.0, seed=4, duration_s=600.0)
    mid = heavecomp.reference_series(**base)["heave_m"].std()
    bow = heavecomp.reference_series(**base, lever_arm_m=(6.0, 0.0, 0.0))["heave_m"].std()
    assert bow > mid
    fast = heavecomp.reference_series(**base, speed_mps=6.0)["heave_m"]
    assert not np.allclose(fast, heavecomp.reference_series(**base)["heave_m"])
    pm = heavecomp.reference_series(reference="sea", hs_m=2.0, tp_s=7.0, spectrum="pm", duration_s=60.0)
    assert len(pm["time_s"]) == 1201


def test_rao_table_from_a_file(tmp_path):
    rao = tmp_path / "rao.csv"
    rao.write_text("freq_hz,amplitude,phase_deg\n0.02,1.0,0\n0.2,1.0,0\n0.3,0.2,-90\n2.0,0.0,-180\n")
    s = heavecomp.reference_series(reference="sea", hs_m=2.0, tp_s=8.0, rao=str(rao), duration_s=300.0)
    unit = heavecomp.reference_series(reference="sea", hs_m=2.0, tp_s=8.0, rao={"kind": "unit"}, duration_s=300.0)
    assert 0.5 < s["heave_m"].std() / unit["heave_m"].std() < 1.0
    p = cli(
        "run", "--reference", "sea", "--hs-m", "2", "--tp-s", "8", "--rao", str(rao), "--duration-s", "60", "--json"
    )
    assert p.returncode == 0, p.stderr
    assert json.loads(p.stdout)["reference"] == "sea"


@pytest.mark.parametrize(
    "kwargs, err, needle",
    [
        (dict(reference="sea", hs_m=0.0, tp_s=8.0), ConfigError, "reference.hs_m = 0"),
        (dict(reference="sea", hs_m=-2.0, tp_s=8.0), ConfigError, "reference.hs_m = -2"),
        (
            dict(reference="sea", hs_m=2.0, tp_s=1.5),
            ConfigError,
            "reference.tp_s = 1.5 is out of range: must be in [2, 30] s",
        ),
        (dict(reference="sea", hs_m=2.0, tp_s=31.0), ConfigError, "reference.tp_s = 31"),
        (dict(reference="sea", hs_m=2.0, tp_s=8.0, gamma=20.0), ConfigError, "reference.gamma = 20"),
        (dict(reference="sea", hs_m=2.0, tp_s=8.0, lever_arm_m=(1.0, 2.0)), ConfigError, "lever_arm_m needs 3 values"),
        (dict(reference="case", case="d"), ConfigError, "case = 'd' is not one of benchmark, a, b, c"),
        (dict(reference="case", freq_hz=0.1, case="a"), ConfigError, "do not apply to reference case"),
    ],
)
def test_bad_sea_and_case_options(kwargs, err, needle):
    with pytest.raises(err) as e:
        heavecomp.reference_series(**kwargs, duration_s=10.0)
    assert needle in str(e.value)


@pytest.mark.parametrize(
    "text, needle",
    [
        ("freq_hz,amplitude\n0.1,1\n0.2,1\n", "missing column phase_deg"),
        ("freq_hz,amplitude,phase_deg\n0.1,1,0\n0.1,1,0\n", "row 1: freq_hz = 0.1 must be > 0 and increasing"),
        ("freq_hz,amplitude,phase_deg\n0.1,1,0\n0.2,x,0\n", "line 3: amplitude = 'x' is not a number"),
        ("freq_hz,amplitude,phase_deg\n0.1,1,0\n0.2,-1,0\n", "row 1: amplitude = -1 must be finite and >= 0"),
        ("freq_hz,amplitude,phase_deg\n0.1,1,0\n", "needs at least 2 rows"),
    ],
)
def test_malformed_rao_tables_are_named(tmp_path, text, needle):
    rao = tmp_path / "rao.csv"
    rao.write_text(text)
    with pytest.raises(DataError) as e:
        heavecomp.reference_series(reference="sea", hs_m=2.0, tp_s=8.0, rao=str(rao), duration_s=10.0)
    assert needle in str(e.value)


def test_cli_errors_for_sea_and_cases_are_one_line():
    for args, needle in [
        (["run", "--reference", "sea", "--hs-m", "0", "--tp-s", "8"], "--hs-m (reference.hs_m) = 0"),
        (["run", "--reference", "sea", "--hs-m", "2", "--tp-s", "40"], "--tp-s (reference.tp_s) = 40"),
        (["run", "--reference", "sea", "--hs-m", "2"], "--reference sea needs --tp-s"),
        (["run", "--reference", "case", "--case", "e"], "'e' is not one of"),
        (
            ["run", "--reference", "sea", "--hs-m", "2", "--tp-s", "8", "--lever-arm-m", "1,x,3"],
            "expected three numbers",
        ),
    ]:
        p = cli(*args)
        assert p.returncode != 0
        lines = p.stderr.strip().splitlines()
        assert len(lines) == 1 and needle in lines[0], p.stderr


def test_parquet_heave_records(tmp_path):
    pa = pytest.importorskip("pyarrow")
    import pyarrow.parquet as pq

    t = np.arange(0, 60, 0.1)
    f = tmp_path / "heave.parquet"
    pq.write_table(pa.table({"time_s": t, "heave_m": 0.5 * np.sin(t)}), f)
    tt, h = heavecomp.read_heave(f)
    np.testing.assert_array_equal(tt, t)
    r = heavecomp.run(reference="heave-file", heave_file=f, controller="pid")
    assert r.metrics.n_scored == len(r.trace)
    bad = tmp_path / "bad.parquet"
    pq.write_table(pa.table({"time_s": t[::-1], "heave_m": t}), bad)
    with pytest.raises(DataError, match="row 1: time_s"):
        heavecomp.read_heave(bad)


def test_the_operators_pay_out_is_superposed_on_the_compensation():
    """A payload lowered at 0.2 m/s through a sea, on 300 m of cable: the set-point is the heave's
    plus the commanded line, the drum follows both, and the payload's motion is scored about the
    commanded descent (as without it, not the 36 m it sinks)."""
    from heavecomp.units import M_PER_REV

    base = dict(controller="mpc", plant="hydraulic", cable_length_m=300, cbv=True, reference="sea", hs_m=2.5)
    base.update(tp_s=8, seed=3, duration_s=200, score_from_s=60, preview="ar-adaptive")
    still = heavecomp.run_scenario(heavecomp.scenario(**base))
    lowering = heavecomp.run_scenario(heavecomp.scenario(**base, pay_out_mps=[(20.0, 0.2)]))
    line = (lowering.trace.reference_rev - still.trace.reference_rev) * M_PER_REV
    assert abs(line[-1] - 0.2 * 180) < 1e-6 and abs(line[399]) < 1e-12  # nothing before 20 s
    assert lowering.metrics.error_std_rev < 1.5 * still.metrics.error_std_rev
    assert lowering.payload_metrics.error_std_rev < 1.5 * still.payload_metrics.error_std_rev
    check_scenarios_md_pay_out(still, lowering)
    with pytest.raises(heavecomp.ConfigError, match="operator.pay_out_mps"):
        heavecomp.run_scenario(heavecomp.scenario(**base, pay_out_mps=[(0.0, 9.0)]))


def test_a_layered_drum_converts_the_set_point_through_the_layer_the_wire_is_on():
    """Paying out 150 m from a full 5-layer drum: the set-point in revolutions is the drum's own
    (more revolutions per metre as the wire comes off inner layers), the error in metres is the
    line's, and a bad drum names its field; the command line sets the same drum."""
    from heavecomp import _core

    base = dict(controller="pid", reference="sine", freq_hz=0.1, duration_s=100, pay_out_mps=[(0, 1.5)])
    r = heavecomp.run_scenario(heavecomp.scenario(**base, drum={"layers": 5}))
    turns, capacity = _core.drum_turns({"layers": 5}, [150.0])
    assert 580 < capacity < 590
    # at 100 s the line is 150 m out (the heave's sine is back at 0)
    assert r.trace.reference_rev[-1] == pytest.approx(turns[0], rel=1e-9)
    assert r.metrics.error_std_m == pytest.approx(r.metrics.error_std_rev * 2 * math.pi * 0.23, rel=0.1)
    with pytest.raises(ConfigError, match="drum.paid_out_m"):
        heavecomp.run_scenario(heavecomp.scenario(**base, drum={"paid_out_m": 1e4}))
    p = cli("run", "--controller", "pid", "--reference", "sine", "--duration-s", "100", "--pay-out-mps", "0:1.5",
            "--drum-layers", "5", "--json")  # fmt: skip
    assert p.returncode == 0, p.stderr
    assert json.loads(p.stdout)["error_std_m"] == pytest.approx(r.metrics.error_std_m, rel=1e-12)


def test_a_payload_lowered_onto_the_seabed_reports_its_touchdown_and_rests_there():
    base = dict(controller="mpc", plant="hydraulic", cable_length_m=300, cbv=True, reference="sea", hs_m=2.5)
    base.update(tp_s=8, seed=3, duration_s=100, pay_out_mps=[(10.0, 0.2)])
    r = heavecomp.run_scenario(heavecomp.scenario(**base, seabed_depth_m=4.0))
    td = r.touchdown
    assert td is not None and 28 < td.time_s < 34 and 0.05 < td.speed_mps < 0.5
    # the seabed holds it: 4 m below where it started (its weight presses it in a little), the cable
    # slack as the line pays on; payload_m is its motion about the commanded line
    end = len(r.trace.time_s) - 1
    assert r.trace.time_s[end] == 100.0
    height = r.trace.payload_m[end] - 0.2 * (r.trace.time_s[end] - 10.0)
    assert height == pytest.approx(-4.0, abs=0.05) and r.trace.tension_n[end] < 100.0
    assert heavecomp.run_scenario(heavecomp.scenario(**base)).touchdown is None
    with pytest.raises(ConfigError, match="seabed: a seabed needs a payload"):
        heavecomp.run_scenario(heavecomp.scenario(reference="sine", seabed_depth_m=4.0))
    p = cli("run", "--controller", "mpc", "--plant", "hydraulic", "--cable-length-m", "300", "--cbv",
            "--reference", "sea", "--hs-m", "2.5", "--tp-s", "8", "--seed", "3", "--duration-s", "100",
            "--pay-out-mps", "10:0.2", "--seabed-depth-m", "4")  # fmt: skip
    assert p.returncode == 0, p.stderr
    assert "touchdown" in p.stdout and f"{td.speed_mps:.3f} m/s" in p.stdout


def test_the_heave_filter_is_scipys_butterworth_and_the_realistic_profile_fills_the_sensor():
    """A sensor with only a heave filter, at the controller's rate: what the controller reads is
    scipy's second-order Butterworth high-pass of the heave (less its first sample, added back); the
    realistic profile resolves to the documented values and reports the sensor's own error."""
    from heavecomp import _core
    from heavecomp.units import M_PER_REV
    from scipy.signal import butter, lfilter

    base = dict(controller="pid", reference="case", case="a", duration_s=240)
    r = heavecomp.run_scenario(heavecomp.scenario(**base, motion={"heave_filter_period_s": 50.0}))
    h = heavecomp.reference_series(reference="case", case="a")["heave_m"][: len(r.trace.time_s)]
    b, a = butter(2, 1 / 50.0, "high", fs=20.0)
    expected = lfilter(b, a, h - h[0]) + h[0]
    assert np.allclose(r.trace.reference_rev * M_PER_REV, expected, atol=1e-9)
    resolved = _core.resolve_scenario({"motion": {"profile": "realistic"}})["motion"]
    assert resolved["resolution_m"] == 0.01 and resolved["rate_hz"] == 200.0 and resolved["latency_s"] == 0.005
    assert resolved["heave_filter_period_s"] == 200.0
    real = heavecomp.run_scenario(heavecomp.scenario(**base, motion={"profile": "realistic"}))
    # the filter's error on case A is a few centimetres; the load moves about that much
    assert 0.01 < real.sensor_metrics.error_std_m < 0.05
    assert real.true_metrics.error_std_m > real.metrics.error_std_m
    with pytest.raises(ConfigError, match="motion.heave_filter_period_s"):
        heavecomp.run_scenario(heavecomp.scenario(**base, motion={"heave_filter_period_s": 1.0}))


def test_the_line_guard_holds_an_end_limit_and_says_so():
    """Paying out towards a 2 m end limit while compensating a ±2.6 m heave: the limit bounds the
    set-point, easing it towards the end over the last 0.5 m, so the drum passes it only by its
    tracking error (the PID's 3 cm); stopped hard (no slow-down), the PID overshoots by 0.2 m."""
    base = dict(reference="sine", freq_hz=0.1, duration_s=30, pay_out_mps=[(1.0, 0.4)])
    most = {}
    for c, slow in (("mpc", 0.5), ("pid", 0.5), ("pid", 0.0)):
        guard = {"max_line_m": 2.0, "slow_down_m": slow}
        r = heavecomp.run_scenario(heavecomp.scenario(**base, controller=c, safety=guard))
        assert r.safety.at_limit_s > 10 and r.safety.rendered_m == 0.0
        most[c, slow] = r.trace.position_rev.max() * heavecomp.M_PER_REV
    assert most["mpc", 0.5] < 2.005 and 2.0 < most["pid", 0.5] < 2.05 and 2.1 < most["pid", 0.0] < 2.3, most
    base["controller"] = "pid"
    assert heavecomp.run_scenario(heavecomp.scenario(**base)).safety is None
    with pytest.raises(ConfigError, match="safety.max_line_m"):
        heavecomp.run_scenario(heavecomp.scenario(**base, safety={"max_line_m": -1.0}))
    p = cli("run", "--controller", "pid", "--reference", "sine", "--duration-s", "30", "--pay-out-mps", "1:0.4",
            "--max-line-m", "2", "--slow-down-m", "0")  # fmt: skip
    assert p.returncode == 0, p.stderr
    shown = " ".join(p.stdout.split())  # (the table wraps its cells)
    assert "line guard" in shown and f"at an end limit {r.safety.at_limit_s:.2f} s" in shown
