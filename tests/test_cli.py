"""The CLI contract (`heavecomp run ... [--json]`) and its errors: one line, non-zero exit, no
traceback."""

import json
import re
import subprocess
import sys

import pytest

JSON_KEYS = {"error_std_rev", "error_std_m", "error_max_abs_rev", "n_scored", "controller", "plant", "wall_time_s"}


def cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "heavecomp", *args], capture_output=True, text=True, timeout=120)


def test_run_json_contract():
    p = cli(
        "run",
        "--controller",
        "mpc",
        "--plant",
        "identified",
        "--reference",
        "sine",
        "--freq-hz",
        "0.1",
        "--amplitude-rev",
        "2",
        "--duration-s",
        "20",
        "--score-from-s",
        "2",
        "--np",
        "5",
        "--nc",
        "1",
        "--q",
        "10",
        "--r",
        "0.5",
        "--json",
    )
    assert p.returncode == 0, p.stderr
    out = json.loads(p.stdout)
    assert JSON_KEYS <= out.keys()
    assert out["controller"] == "mpc" and out["plant"] == "identified" and out["n_scored"] == 361
    assert set(out["solve_time_us"]) >= {"median", "p99"}
    assert 0 < out["error_std_rev"] < 0.05


def test_best_is_reported_as_best():
    p = cli("run", "--controller", "best", "--reference", "sine", "--duration-s", "10", "--json")
    assert p.returncode == 0, p.stderr
    assert json.loads(p.stdout)["controller"] == "best"


def test_a_motion_sensor_resolution_is_scored_against_the_true_heave():
    base = ("run", "--reference", "sine", "--amplitude-rev", "0.3", "--duration-s", "20", "--json")
    exact = json.loads(cli(*base).stdout)
    p = cli(*base, "--motion-resolution-m", "0.01")
    assert p.returncode == 0, p.stderr
    out = json.loads(p.stdout)
    assert "true_metrics" not in exact and out["true_metrics"]["n_scored"] == out["n_scored"]
    assert out["error_std_rev"] != exact["error_std_rev"]
    # the same sensor at 200 Hz, smoothed over 20 samples as the runtime does: a smaller rounding error
    p = cli(*base, "--motion-resolution-m", "0.01", "--motion-rate-hz", "200", "--motion-smoothing", "20")
    assert p.returncode == 0, p.stderr
    smoothed = json.loads(p.stdout)
    assert abs(smoothed["error_std_rev"] - smoothed["true_metrics"]["error_std_rev"]) < abs(
        out["error_std_rev"] - out["true_metrics"]["error_std_rev"]
    )


def test_run_heave_file(heave_csv):
    rows = "\n".join(f"{0.1 * k:.1f},{0.5 * __import__('math').sin(0.1 * k):.6f}" for k in range(600))
    p = cli(
        "run",
        "--controller",
        "pid",
        "--reference",
        "heave-file",
        "--heave-file",
        str(heave_csv("time_s,heave_m\n" + rows + "\n")),
        "--json",
    )
    assert p.returncode == 0, p.stderr
    out = json.loads(p.stdout)
    assert out["reference"] == "heave" and out["score_to_s"] == pytest.approx(59.9)


def test_human_summary_and_trace_csv(tmp_path):
    trace = tmp_path / "trace.csv"
    p = cli("run", "--duration-s", "5", "--trace", str(trace))
    assert p.returncode == 0, p.stderr
    assert "tracking error std" in p.stdout
    header = trace.read_text().splitlines()[0]
    assert header.startswith("time_s,reference_rev,position_rev,error_rev")


@pytest.mark.parametrize(
    "args, needle, code",
    [
        (["run", "--controller", "lqr"], "'lqr' is not one of", 2),
        (["run", "--freq-hz", "0"], "--freq-hz (reference.freq_hz): 0 Hz is out of range", 1),
        (["run", "--freq-hz", "-0.2"], "--freq-hz", 1),
        (["run", "--freq-hz", "15"], "Nyquist", 1),
        (["run", "--duration-s", "-5"], "--duration-s (duration_s) = -5 is out of range", 1),
        (["run", "--nc", "9"], "--nc (mpc.nc) = 9 is out of range: must be in [1, min(np, 60)]", 1),
        (["run", "--reference", "heave-file"], "needs --heave-file", 2),
        (["run", "--reference", "heave-file", "--heave-file", "/no/such.csv"], "no such file", 1),
        (["run", "--bogus"], "No such option", 2),
        (["run", "--motion-resolution-m", "0"], "--motion-resolution-m (motion.resolution_m) = 0 is out of range", 1),
        (["run", "--motion-rate-hz", "30"], "--motion-rate-hz (motion.rate_hz) = 30 is out of range", 1),
        (["run", "--command-delay-s", "0.05"], "--command-delay-s (command_delay_s) = 0.05 is out of range", 1),
    ],
)
def test_user_mistakes_give_one_line(args, needle, code):
    p = cli(*args)
    assert p.returncode == code, (p.returncode, p.stderr)
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1, p.stderr
    assert lines[0].startswith("heavecomp: error:") and needle in lines[0], lines[0]
    assert "Traceback" not in p.stderr


@pytest.mark.parametrize(
    "text, needle",
    [
        ("time_s,heave_m\n0,0.1\n1,NaN\n", "line 3: missing sample (heave_m is nan)"),
        ("time_s,height\n0,0.1\n1,0.2\n", "missing column heave_m"),
        ("time_s,heave_m\n0,0.1\n2,0.2\n1,0.3\n", "line 4: time_s = 1.0 does not increase"),
    ],
)
def test_bad_heave_files_give_one_line(heave_csv, text, needle):
    p = cli("run", "--reference", "heave-file", "--heave-file", str(heave_csv(text)))
    assert p.returncode == 1
    assert len(p.stderr.strip().splitlines()) == 1 and needle in p.stderr, p.stderr


def test_version_and_help():
    assert cli("--version").stdout.startswith("heavecomp ")
    h = cli("run", "--help")
    assert h.returncode == 0 and "--heave-file" in h.stdout


def test_scenario_file_with_overrides(tmp_path):
    f = tmp_path / "s.toml"
    f.write_text(
        'duration_s = 8.0\n[controller]\nkind = "mpc"\nnp = 8\n[reference]\nkind = "step"\namplitude_rev = 0.3\n'
    )
    p = cli("run", "--scenario", str(f), "--r", "1.0", "--json")
    assert p.returncode == 0, p.stderr
    assert json.loads(p.stdout)["score_to_s"] == 8.0
    bad = tmp_path / "bad.toml"
    bad.write_text("duration_s = \n")
    p = cli("run", "--scenario", str(bad))
    assert p.returncode == 1 and "bad.toml" in p.stderr


def test_a_voltage_ramp_reports_the_static_curve_it_measures():
    p = cli("run", "--reference", "voltage-ramp", "--json")
    assert p.returncode == 0, p.stderr
    ramp = json.loads(p.stdout)["ramp"]
    # the identified plant's deadband (thesis §3.4: 5.37–7.125 V), found from its own ramp
    assert 5.3 < ramp["deadband_low_v"] < 5.4 and 7.1 < ramp["deadband_high_v"] < 7.2
    p = cli("run", "--reference", "voltage-ramp")
    text = " ".join(p.stdout.split())
    assert "the static curve" in text and "deadband" in text and "nan" not in text


def test_long_jobs_show_progress_when_not_on_a_terminal(tmp_path):
    p = cli("reproduce", "--only", "table-4.4", "--out", str(tmp_path))
    assert p.returncode == 0, p.stderr
    assert "reproduce: 12 runs: 12/12 (100 %" in p.stderr
    # the ledger's count closes the output: Table 4.4's 8 rows validate
    assert re.search(r"fidelity ledger, validation: \d of 8 within ±25 %", " ".join(p.stdout.split()))


def test_an_exported_case_is_scored_over_the_cases_window(tmp_path):
    f = tmp_path / "a.csv"
    p = cli("scenario", "export", "--reference", "case", "--case", "a", "--out", str(f))
    assert p.returncode == 0, p.stderr
    assert f.read_text().splitlines()[-1] == "# heavecomp scenario export: score_from_s = 120.0, score_to_s = 240.0"
    by_file = json.loads(cli("run", "--reference", "heave-file", "--heave-file", str(f), "--json").stdout)
    by_case = json.loads(cli("run", "--reference", "case", "--case", "a", "--json").stdout)
    assert (by_file["score_from_s"], by_file["score_to_s"]) == (120.0, 240.0)
    # the file's 17 digits round-trip the set-point, and the closed loop (whose encoder quantises the
    # position) gives the same run
    assert by_file["error_std_rev"] == pytest.approx(by_case["error_std_rev"], rel=1e-9)


def _strict(text: str):
    def refuse(name):
        raise ValueError(f"non-standard JSON constant {name}")

    return json.loads(text, parse_constant=refuse)


def test_reproduce_json_is_results_json_with_the_tag_per_row(tmp_path):
    p = cli("reproduce", "--only", "table-4.4,test-cases", "--out", str(tmp_path), "--json")
    assert p.returncode == 0, p.stderr
    out = _strict(p.stdout)  # no table around it, and no NaN
    written = _strict((tmp_path / "results.json").read_text())
    assert out.pop("wall_time_s") > 0 and out == written
    rows = [r for e in out["experiments"].values() for r in e["rows"] if r["thesis"] is not None]
    assert rows and {r["tag"] for r in rows} == {"calibration", "validation"}
    assert "wrote" in p.stderr
    from heavecomp.reproduce import EXPERIMENTS

    listed = _strict(cli("reproduce", "--list", "--json").stdout)
    assert [e["name"] for e in listed] == list(EXPERIMENTS)
    assert all(e["source"] and e["title"] for e in listed)
    assert {"table-4.4", "test-cases"} <= {e["name"] for e in listed if e["quick"]}


def test_strict_json_writes_nan_as_null_at_any_depth():
    from heavecomp.ioutil import strict_json

    doc = {"a": float("nan"), "rows": [{"x": float("inf")}, (1.0, float("-inf"))], "ok": 2.5}
    assert _strict(strict_json(doc)) == {"a": None, "rows": [{"x": None}, [1.0, None]], "ok": 2.5}
