"""`heavecomp reproduce`: registry, outputs, atomic writes, executors (local, Dask), the report in a
browser."""

import json
import shutil
import subprocess
import sys

import pytest
from heavecomp import ConfigError
from heavecomp.reproduce import EXPERIMENTS, engine, reproduce


def cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "heavecomp", *args], capture_output=True, text=True, timeout=600)


def _tables(results: dict) -> dict:
    return {name: e["rows"] for name, e in results["experiments"].items()}


def test_quick_run_writes_results_and_a_self_contained_report(tmp_path):
    p = cli("reproduce", "--quick", "--out", str(tmp_path))
    assert p.returncode == 0, p.stderr
    res = json.loads((tmp_path / "results.json").read_text())
    assert res["heavecomp_version"] and "git_revision" in res and res["quick"] is True
    assert set(res["experiments"]) == {e.name for e in EXPERIMENTS.values() if e.quick}
    for name, e in res["experiments"].items():
        assert e["rows"] and all(r["ours"] > 0 for r in e["rows"])
        assert e["scenarios"] or EXPERIMENTS[name].compute  # the configuration behind every cell
    html = (tmp_path / "report.html").read_text()
    assert html.count("src='data:image/png;base64,") >= 2
    assert "http://" not in html and "https://" not in html  # no network needed
    assert "Sine tracking" in p.stdout


def test_full_run_has_every_experiment_and_the_thesis_trends(tmp_path):
    res = reproduce(out_dir=tmp_path, progress=False, workers=2)
    assert set(res["experiments"]) == set(EXPERIMENTS)
    rows = {r["label"]: r for r in res["experiments"]["table-4.4"]["rows"]}
    for f in ("0.1", "0.125", "0.15", "0.2"):
        assert rows[f"MPC {f} Hz"]["ours"] < rows[f"PID {f} Hz"]["ours"]
    cases = {r["label"]: r["ours"] for r in res["experiments"]["test-cases"]["rows"]}
    assert all(cases[f"MPC {c}"] < cases[f"PID {c}"] for c in ("benchmark", "a", "b", "c"))
    corner = {r["label"]: r["ours"] for r in res["experiments"]["fig-4.20"]["rows"]}
    assert all(corner[f"{c}: error increase at ×0.1"] > 0 for c in ("benchmark", "a", "b", "c"))


def test_unknown_experiment_is_a_clear_error():
    with pytest.raises(ConfigError, match="unknown experiment"):
        engine.select(["table-9.9"], False)
    p = cli("reproduce", "--only", "nope")
    assert p.returncode == 1 and "unknown experiment(s) nope" in p.stderr and len(p.stderr.splitlines()) == 1


def test_an_interrupted_run_leaves_no_half_written_report(tmp_path, monkeypatch):
    (tmp_path / "report.html").write_text("previous")

    def boom(*a, **k):
        raise KeyboardInterrupt

    monkeypatch.setattr(engine, "render", boom)
    with pytest.raises(KeyboardInterrupt):
        reproduce(only=["table-4.4"], out_dir=tmp_path, progress=False, workers=1)
    assert (tmp_path / "report.html").read_text() == "previous"
    assert not (tmp_path / "results.json").exists()
    assert not list(tmp_path.glob(".*.tmp"))


def test_dask_cluster_gives_the_same_tables_as_the_local_pool(tmp_path, dask_cluster):
    local = reproduce(only=["table-4.4", "noise"], out_dir=tmp_path / "local", progress=False, workers=2)
    remote = reproduce(
        only=["table-4.4", "noise"], out_dir=tmp_path / "dask", progress=False, dask_scheduler=dask_cluster
    )
    assert _tables(local) == _tables(remote)
    assert json.loads((tmp_path / "dask" / "results.json").read_text())["experiments"].keys() == {"table-4.4", "noise"}


def test_report_renders_in_headless_chromium(tmp_path):
    browser = shutil.which("chromium") or shutil.which("chromium-browser")
    if not browser:
        pytest.skip("chromium not installed")
    reproduce(only=["table-4.4"], out_dir=tmp_path, progress=False, workers=1)
    shot = tmp_path / "shot.png"
    p = subprocess.run(
        [browser, "--headless", "--no-sandbox", "--disable-gpu", f"--screenshot={shot}", "--window-size=1200,2000",
         (tmp_path / "report.html").as_uri()],
        capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert p.returncode == 0, p.stderr
    assert shot.stat().st_size > 20_000


def test_best_bars_show_the_thesis_metric_not_the_true_heave_rows():
    from heavecomp.reproduce.report import _best_bars

    rows = [
        {"label": "unloaded, a + noise: best vs thesis MPC", "ours": 0.031, "thesis": 0.029},
        {"label": "unloaded, a + noise: best vs thesis PID", "ours": 0.031, "thesis": 0.033},
        {"label": "unloaded, a + noise: best vs thesis MPC, against the true heave", "ours": 0.020, "thesis": 0.019},
        {"label": "unloaded, a + noise: best, noisy-sensor profile, vs thesis MPC", "ours": 0.027, "thesis": 0.029},
        {"label": "unloaded, sea Hs 1 m, seed 11: best vs thesis MPC", "ours": 0.002, "thesis": 0.01},
    ]
    ax = _best_bars(rows).axes[0]
    heights = [round(p.get_height(), 6) for p in ax.patches]
    # bars grouped by series (best, MPC, PID), one per case (a + noise, the sea); the sea has no PID row
    assert heights[:4] == [0.031, 0.002, 0.029, 0.01] and heights[4] == 0.033
    assert [t.get_text() for t in ax.get_xticklabels()] == ["a + noise", "sea Hs 1 m, seed 11"]
