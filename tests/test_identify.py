"""System identification (thesis ch. 3): recovery of what was put in, on the simulator and on
recorded data generated from known parameters."""

import json
import subprocess
import sys

import numpy as np
import pytest
from doc_quotes import check_identification_md_model
from heavecomp import DataError
from heavecomp.identify import identify, plant_experiment, write_record


def cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "heavecomp", *args], capture_output=True, text=True, timeout=300)


def test_recovers_the_identified_plant():
    ramp = identify("ramp")
    assert abs(ramp["deadband_low_v"] - 5.37) < 0.05 and abs(ramp["deadband_high_v"] - 7.125) < 0.05
    assert 0 < ramp["hysteresis_v"] < 0.1  # the play left over by the 0.3 V dither
    step = identify("step")
    assert abs(step["pole_rad_s"] / 23.78 - 1) < 0.30
    assert abs(step["gain_rps_per_v"] / 1.12 - 1) < 0.15
    assert step["negative_gain_rps_per_v"] < step["positive_gain_rps_per_v"]  # the slower side
    freq = identify("frequency")
    # a first-order lag's −3 dB corner is its pole
    assert abs(freq["corner_rad_s"] / 23.78 - 1) < 0.30


def test_recovers_known_parameters_from_recorded_data(tmp_path):
    plant = {"kind": "identified", "deadband_low_v": 5.2, "deadband_high_v": 7.3, "pole_rad_s": 40.0}
    ramp_csv, step_csv, freq_csv = tmp_path / "ramp.csv", tmp_path / "step.csv", tmp_path / "freq.csv"
    write_record(plant_experiment("ramp", plant), ramp_csv)
    ramp = identify("ramp", data=ramp_csv)
    assert abs(ramp["deadband_low_v"] - 5.2) < 0.05 and abs(ramp["deadband_high_v"] - 7.3) < 0.05
    edges = (ramp["deadband_low_v"], ramp["deadband_high_v"])
    write_record(plant_experiment("step", plant, edges), step_csv)
    step = identify("step", data=step_csv, edges=edges)
    assert abs(step["pole_rad_s"] / 40 - 1) < 0.30
    write_record(plant_experiment("frequency", plant, edges), freq_csv)
    assert abs(identify("frequency", data=freq_csv)["corner_rad_s"] / 40 - 1) < 0.30


def test_cli_json_keys_and_errors(tmp_path):
    for exp, keys in [("ramp", {"deadband_low_v", "deadband_high_v"}), ("step", {"gain_rps_per_v", "pole_rad_s"})]:
        p = cli("identify", "--plant", "identified", "--experiment", exp, "--json")
        assert p.returncode == 0, p.stderr
        assert keys <= json.loads(p.stdout).keys()
    bad = tmp_path / "bad.csv"
    bad.write_text("time_s,volts\n0,6\n1,6\n")
    p = cli("identify", "--data", str(bad), "--experiment", "ramp")
    assert p.returncode == 1 and "missing column voltage_v" in p.stderr
    for edges in ("7,5", "5.4", "5.4,7.1,8", "x,7.1", "nan,7.1"):
        p = cli("identify", "--data", str(bad), "--experiment", "step", "--deadband", edges)
        assert p.returncode == 2 and f"--deadband {edges!r}" in p.stderr, (edges, p.stderr)
    with pytest.raises(DataError, match="needs a velocity_rps or position_rev column"):
        ok = tmp_path / "nov.csv"
        ok.write_text("time_s,voltage_v\n" + "".join(f"{k},6\n" for k in range(20)))
        identify("ramp", data=ok)


def test_model_file_round_trip_and_the_mpc_gains_from_it(tmp_path, capsys):
    """identify --model-out writes the deadband, the per-side gain table and the MPC model; run
    --model loads them. On the hydraulic plant the MPC with its identified model tracks better than
    with the thesis's defaults (the asymmetric valve is in the table)."""
    from heavecomp.cli import main
    from heavecomp.identify import read_model

    model = tmp_path / "winch.toml"
    with pytest.raises(SystemExit) as e:
        main(["identify", "--plant", "hydraulic", "--experiment", "step", "--model-out", str(model), "--json"])
    assert e.value.code == 0
    m = read_model(model)
    db = m["valve"]["deadband"]
    assert abs(db["lower_edge_v"] - 5.286) < 0.05 and abs(db["upper_edge_v"] - 7.145) < 0.05
    table = np.array(m["valve"]["gain_table"])
    assert np.all(np.diff(table[:, 0]) > 0) and np.all(np.diff(table[:, 1]) > 0)
    # the negative side is slower (P→B × 0.85): it needs more volts for the same demand
    u = 1.5
    assert -np.interp(-u, table[:, 0], table[:, 1]) > np.interp(u, table[:, 0], table[:, 1])
    capsys.readouterr()

    def err(*extra):
        with pytest.raises(SystemExit) as e:
            main(["run", "--plant", "hydraulic", "--reference", "sine", "--freq-hz", "0.15", "--amplitude-rev", "2",
                  "--duration-s", "20", "--score-from-s", "2", "--json", *extra])  # fmt: skip
        assert e.value.code == 0
        return json.loads(capsys.readouterr().out)["error_std_rev"]

    identified, default = err("--model", str(model)), err()
    assert identified < 0.7 * default
    check_identification_md_model(default, identified)
    # the PID takes the valve part only
    assert err("--controller", "pid", "--model", str(model)) > 0


def test_model_out_needs_the_step_experiment_and_ramp_data(tmp_path, capsys):
    from heavecomp.cli import main

    for args in (
        ["--plant", "hydraulic", "--experiment", "ramp", "--model-out", str(tmp_path / "m.toml")],
        [
            "--data",
            str(tmp_path / "s.csv"),
            "--experiment",
            "step",
            "--deadband",
            "5.3,7.1",
            "--model-out",
            str(tmp_path / "m.toml"),
        ],
    ):
        with pytest.raises(SystemExit) as e:
            main(["identify", *args])
        assert e.value.code == 2
    err = capsys.readouterr().err
    assert "--experiment step" in err and "--ramp-data" in err
    bad = tmp_path / "bad.toml"
    bad.write_text("[valve]\n")
    with pytest.raises(SystemExit) as e:
        main(["run", "--model", str(bad)])
    assert e.value.code == 1 and "no [controller] table" in capsys.readouterr().err
