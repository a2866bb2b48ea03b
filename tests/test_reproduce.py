"""`heavecomp reproduce`: registry, outputs, atomic writes, executors (local, Dask), the report in a
browser."""

import collections
import html as html_module
import json
import re
import shutil
import subprocess
import sys

import pytest
from doc_quotes import check_the_docs_quote_this_run
from heavecomp import ConfigError
from heavecomp.reproduce import EXPERIMENTS, engine, reproduce
from heavecomp.reproduce.orderings import CLAIMS, Claim, change, check, row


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
    # a figure for every section, and the summary's
    assert html.count("src='data:image/png;base64,") >= len(res["experiments"]) + 1
    assert "http://" not in html and "https://" not in html  # no network needed
    assert "Sine tracking" in p.stdout
    # the summary, the legend and the contents come before the first section
    first = html.index("<h2 id='ch3-identification'")
    for part in ("<h2 id='summary'>", "<p class='legend'><b>Colours.</b>", "<nav><b>Contents</b>"):
        assert html.index(part) < first, part
    _check_ledger(res, html)


def _check_ledger(res: dict, html: str) -> None:
    """Every thesis number is tagged, a calibration says why, every validation row that misses says what
    is known of why (in results.json and in the report's list of misses), and the ledger counts its rows."""
    from heavecomp.reproduce.ledger import agrees

    tagged = []
    for name, e in res["experiments"].items():
        for r in e["rows"]:
            if EXPERIMENTS[name].targets:
                # beyond the thesis: a row with a target, or one shown beside them (a baseline's own)
                assert (r["tag"] == "beyond" and r["target"] > 0) or r["tag"] is None, r
            elif r["thesis"] is not None and EXPERIMENTS[name].in_ledger:
                assert r["tag"] in ("calibration", "validation"), r
                assert (r["tag"] == "calibration") == bool(r.get("why")), r
                missed = r["tag"] == "validation" and not agrees(r["ratio"])
                assert missed == bool(r.get("miss_why")), r
                if missed:
                    assert html_module.escape(r["label"]) in html and html_module.escape(r["miss_why"]) in html
                tagged.append(r)
            else:
                assert r["tag"] is None, r
    # the published orderings: each counted from its pairs, keeping the thesis's own numbers where they are
    # published (so none is mistyped), and listed in the report
    for c in res["orderings"]:
        assert c["holds"] == sum(p["ours"][0] < p["ours"][1] for p in c["pairs"]) and c["of"] == len(c["pairs"])
        assert c["thesis_holds"] in (None, c["of"]), c
        assert html_module.escape(c["claim"]) in html
        # a claim heavecomp's numbers break says what is known of why, in results.json and the report
        assert ("why_not" in c) == (c["holds"] < c["of"]), c
        if "why_not" in c:
            assert c["why_not"] != "not known" and html_module.escape(c["why_not"]) in html, c
        # and how far apart each broken pair of errors is (a tie reads as one)
        for p in c["pairs"]:
            smaller, larger = p["ours"]
            if not p["holds"] and smaller > 0 and larger > 0:
                assert f"({100 * (smaller / larger - 1):.1f} % apart)" in html, p
    led = res["ledger"]
    assert len(led["rows"]) == len(tagged) > 0
    for tag in ("calibration", "validation"):
        rows = [r for r in tagged if r["tag"] == tag]
        assert led["by_tag"][tag]["rows"] == len(rows)
        assert led["by_tag"][tag]["within_25_percent"] == sum(agrees(r["ratio"]) for r in rows)


def test_full_run_has_every_experiment_and_the_thesis_trends(tmp_path):
    res = reproduce(out_dir=tmp_path, progress=False, workers=2)
    assert set(res["experiments"]) == set(EXPERIMENTS)
    rows = {r["label"]: r for r in res["experiments"]["table-4.4"]["rows"]}
    # Table 4.4's trend: the MPC leads at every frequency (at 0.1 Hz the testbed's by 6 %; this needs the
    # identified plant's fitted negative side: with the 0.85 assumed before, the MPC trailed there) and
    # the PID falls further behind as the sine speeds up
    freqs = ("0.1", "0.125", "0.15", "0.2")
    lead = [rows[f"PID {f} Hz"]["ours"] / rows[f"MPC {f} Hz"]["ours"] for f in freqs]
    assert all(b > a for a, b in zip(lead, lead[1:])) and all(x > 1 for x in lead), lead
    # eq. 4.1 as written beats the PID at every frequency
    assert all(rows[f"MPC {f} Hz, eq. 4.1 as written"]["ours"] < rows[f"PID {f} Hz"]["ours"] for f in freqs)
    # Table 4.1: the error grows with R at Q = 10 and as Q falls at R = 10 (thesis-tables weighting)
    qr = {r["label"]: r["ours"] for r in res["experiments"]["table-4.1"]["rows"]}
    up_r = [qr[f"Q = 10, R = {r:g}"] for r in (0.5, 1, 3, 5, 7, 10)]
    down_q = [qr[f"Q = {q:g}, R = 10"] for q in (10, 5, 3, 1, 0.5)]
    assert all(b > a for a, b in zip(up_r, up_r[1:])) and all(b > a for a, b in zip(down_q, down_q[1:]))
    # heavecomp's MPC, previewing its AR predictor, beats the PID on every case (with the thesis's
    # predictor as preview it does not yet on A-C: the ledger counts those rows as misses)
    cases = {r["label"]: r["ours"] for r in res["experiments"]["test-cases"]["rows"]}
    ar = "heavecomp's AR preview"
    assert all(cases[f"MPC {c}, {ar}"] < cases[f"PID {c}"] for c in ("benchmark", "a", "b", "c"))
    assert all(cases[f"MPC {c}, {ar}"] < cases[f"MPC {c}"] for c in ("benchmark", "a", "b", "c"))
    corner = {r["label"]: r["ours"] for r in res["experiments"]["fig-4.20"]["rows"]}
    assert all(corner[f"{c}: error increase at ×0.1"] > 0 for c in ("benchmark", "a", "b", "c"))
    _check_ledger(res, (tmp_path / "report.html").read_text())
    check_the_docs_quote_this_run(res)
    # every published ordering is checked (none names a row that does not exist), and these hold
    claims = {c["claim"]: c for c in res["orderings"]}
    assert len(claims) == len(CLAIMS)
    for kept in ("The MPC beats the PID on every sine", "The error grows with R at Q = 10",
                 "The exact preview beats the predicted one in every cell", "A model corner ×0.1 costs the MPC more "
                 "than one ×10", "The 20 Hz noise costs the MPC more than the PID"):  # fmt: skip
        assert claims[kept]["holds"] == claims[kept]["of"], kept
    # every reason the registry gives for a miss names rows that exist (none is left behind by a relabelling)
    for name, e in EXPERIMENTS.items():
        labels = [r["label"] for r in res["experiments"][name]["rows"]]
        for pattern in e.misses:
            assert any(re.match(pattern, label) for label in labels), (name, pattern)
    # the PID's test-case rows are what the cases were calibrated on; the MPC's validate
    tags = {r["label"]: r["tag"] for r in res["experiments"]["test-cases"]["rows"]}
    assert tags["PID a"] == "calibration" and tags["MPC a"] == "validation"
    # Table 4.1 fixed the MPC weighting's ¼: its rows calibrate, the as-written rows carry no thesis value
    t41 = res["experiments"]["table-4.1"]["rows"]
    assert {r["tag"] for r in t41 if r["thesis"] is not None} == {"calibration"}
    assert sum(r["thesis"] is None for r in t41) == 10
    # §5.5: under load the MPC lags (motor leakage its model does not know), the PID's integral removes
    # most of it, on every case (ratios to the thesis's per-case changes are in the ledger)
    loaded = {r["label"]: r for r in res["experiments"]["ch5-loaded"]["rows"]}
    for c in ("benchmark", "a", "b", "c"):
        mpc, pid = (loaded[f"{c}: {k} loaded − unloaded"]["ours"] for k in ("MPC", "PID"))
        assert mpc > pid > 0, c
    assert loaded["b: PID loaded − unloaded"]["tag"] == "validation"
    # Fig. 4.20's ×0.6–1.4 range is published once, for Test Case C (its "Test Case D")
    f420 = [r for r in res["experiments"]["fig-4.20"]["rows"] if r["thesis"] is not None and "×0.6–1.4" in r["label"]]
    assert [r["label"][:2] for r in f420] == ["c:"] * 3
    low, high, spread = (r["ours"] for r in f420)
    assert spread == pytest.approx(high / low - 1)
    beyond = [r for e in res["experiments"].values() for r in e["rows"] if r["tag"] == "beyond"]
    assert res["ledger"]["beyond"]["total"] == len(beyond) > len(res["experiments"]["best"]["rows"])
    # a layered drum: within 10 % of one layer when the set-point follows the layers, metres off when not
    drum = {r["label"]: r for r in res["experiments"]["drum-layers"]["rows"]}
    assert all(r["ratio"] <= r["target"] for r in drum.values() if r["tag"] == "beyond")
    assert all(r["ratio"] > 10 for label, r in drum.items() if "held fixed" in label)
    # best lands the payload at ≤ 0.3 m/s with either sensor; the realistic sensor hurts every controller
    landing = res["experiments"]["landing"]["rows"]
    assert all(r["ratio"] <= r["target"] for r in landing if r["tag"] == "beyond")
    assert sum(r["tag"] == "beyond" for r in landing) == 4
    sensor = [r for r in res["experiments"]["realistic-sensor"]["rows"] if r["thesis"] is not None]
    assert len(sensor) == 18 and all(r["ours"] > r["thesis"] for r in sensor)
    # every transfer: the bumpless command step within 1.1 × the abrupt one's, and in or out of AHC far smaller
    modes = {r["label"]: r for r in res["experiments"]["modes"]["rows"]}
    assert all(r["ratio"] <= r["target"] for r in modes.values() if r["tag"] == "beyond")
    for label in ("AHC → manual, best", "CT → manual, best", "manual → AHC, best", "manual → CT, best"):
        assert modes[f"{label}: largest command step, bumpless vs abrupt"]["ratio"] < 0.3
        assert modes[f"{label}: largest tension change, bumpless vs abrupt"]["ratio"] < 0.5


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


def _screenshot(browser: str, page, shot, height: int) -> None:
    p = subprocess.run(
        [browser, "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars", f"--screenshot={shot}",
         f"--window-size=1200,{height}", page.as_uri()],
        capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert p.returncode == 0, p.stderr


def _pixels_near(image, rgb: tuple[int, int, int], tol: int = 6) -> int:
    import numpy as np

    a = np.asarray(image.convert("RGB"), dtype=int)
    return int((np.abs(a - np.array(rgb)).max(axis=2) <= tol).sum())


def _section_page(html: str, name: str, out):
    """The report's head and one section, as a page of its own (to photograph it)."""
    head = html[: html.index("<body>") + len("<body>")]
    start = html.index(f"<h2 id='{name}'>")
    end = html.find("<h2 id=", start + 1)
    out.write_text(head + html[start : end if end > 0 else None] + "</body></html>")
    return out


def test_report_renders_in_headless_chromium(tmp_path):
    """The first screen shows the summary's figure (its ±25 % band) and the colour legend (its
    grey box); two sections photographed on their own show their figures. With
    HEAVECOMP_SCREENSHOTS=DIR the pictures are kept there (`make screenshots`: docs/img)."""
    import os

    from matplotlib.colors import to_rgb
    from PIL import Image

    browser = shutil.which("chromium") or shutil.which("chromium-browser")
    if not browser:
        pytest.skip("chromium not installed")
    reproduce(quick=True, out_dir=tmp_path, progress=False)
    report = tmp_path / "report.html"
    top = tmp_path / "report-top.png"
    _screenshot(browser, report, top, 1300)
    first = Image.open(top)
    band = tuple(round(255 * (0.85 + 0.15 * c)) for c in to_rgb("tab:green"))  # the band at alpha 0.15 on white
    assert _pixels_near(first, band) > 50_000, "the summary's ±25 % band is not on the first screen"
    assert _pixels_near(first, (0xF6, 0xF6, 0xF6), tol=1) > 20_000, "the colour legend is not on the first screen"
    html = report.read_text()
    shots = [top]
    for name in ("test-cases", "ch5-loaded"):
        shot = tmp_path / f"report-{name}.png"
        _screenshot(browser, _section_page(html, name, tmp_path / f"{name}.html"), shot, 1100)
        # the section's trace figure: its shaded scored window (matplotlib's 0.92 grey)
        assert _pixels_near(Image.open(shot), (235, 235, 235), tol=1) > 20_000, name
        shots.append(shot)
    if keep := os.environ.get("HEAVECOMP_SCREENSHOTS"):
        for shot in shots:
            shutil.copy(shot, keep)


def test_best_bars_show_the_thesis_metric_not_the_true_heave_rows():
    from heavecomp.reproduce.report import _best_bars

    rows = [
        {"label": "unloaded, a + noise: best vs thesis MPC", "ours": 0.031, "thesis": 0.029, "target": 0.5},
        {"label": "unloaded, a + noise: best vs thesis PID", "ours": 0.031, "thesis": 0.033, "target": 0.33},
        {"label": "unloaded, a + noise: best vs thesis MPC, against the true heave", "ours": 0.020, "thesis": 0.019},
        {"label": "unloaded, a + noise: best, noisy-sensor profile, vs thesis MPC", "ours": 0.027, "thesis": 0.029},
        {"label": "unloaded, sea Hs 1 m, seed 11: best vs thesis MPC", "ours": 0.002, "thesis": 0.01, "target": 0.5},
    ]
    ax = _best_bars(rows).axes[0]
    bars = [p for p in ax.patches if p.get_height() == p.get_height()]  # (the sea has no PID bar: NaN)
    heights = [round(p.get_height(), 4) for p in bars]
    # best / the thesis controller, grouped by series (MPC, PID), one per case (a + noise, the sea)
    assert heights == [round(0.031 / 0.029, 4), 0.2, round(0.031 / 0.033, 4)]
    # green where the target is met (the sea: 0.2 ≤ 0.5), red where it is missed
    green, red = (0.17, 0.63, 0.17), (0.84, 0.15, 0.16)
    colours = [tuple(round(c, 2) for c in p.get_facecolor()[:3]) for p in bars]
    assert colours == [red, green, red]
    assert [t.get_text() for t in ax.get_xticklabels()] == ["a + noise", "sea Hs 1 m, seed 11"]
    assert sorted(round(line.get_ydata()[0], 2) for line in ax.get_lines()) == [0.33, 0.5]


def test_a_thesis_span_is_scored_over_that_span_of_the_case():
    """§5.4's spans count from the start of a case's scored window (120 s): B over 3.5–30 s is
    scored on 123.5–150 s of the case, and only there."""
    from heavecomp.api import run_scenario
    from heavecomp.reproduce.registry import SIM_PEAK_FREE, _case

    assert ("b", (3.5, 30.0), 0.0323) in SIM_PEAK_FREE
    s = _case("b", span_s=(3.5, 30.0))
    assert (s["score_from_s"], s["score_to_s"]) == (123.5, 150.0)
    r = run_scenario({**s, "controller": {"kind": "pid"}})
    assert (r.metrics.score_from_s, r.metrics.score_to_s) == (123.5, 150.0)
    assert r.metrics.n_scored == pytest.approx((150.0 - 123.5) / 0.05 + 1, abs=1)
    whole = run_scenario({**_case("b"), "controller": {"kind": "pid"}})
    assert whole.metrics.n_scored > 4 * r.metrics.n_scored


def test_another_reading_changes_the_thesis_runs_only(tmp_path):
    """`--thesis-predictor` changes the thesis predictor wherever it previews the thesis MPC, and
    the `prediction` rows; the PID and the AR-previewed MPC are left as they were."""
    from heavecomp.reproduce.assumptions import TESTBED_LATENCY_S, Assumptions

    base = reproduce(["test-cases", "prediction"], out_dir=tmp_path / "a", progress=False)
    two = reproduce(
        ["test-cases", "prediction"],
        out_dir=tmp_path / "b",
        progress=False,
        assumptions=Assumptions(predictor={"modes": 2}),
    )
    rows = lambda res, e: {r["label"]: r["ours"] for r in res["experiments"][e]["rows"]}  # noqa: E731
    a, b = rows(base, "test-cases"), rows(two, "test-cases")
    for label in a:
        same = label.startswith("PID") or "AR preview" in label
        assert (a[label] == b[label]) == same, label
    assert rows(base, "prediction")["thesis: growth with noise"] != rows(two, "prediction")["thesis: growth with noise"]
    assert rows(base, "prediction")["ar: growth with noise"] == rows(two, "prediction")["ar: growth with noise"]
    assert two["assumptions"] == {
        "mpc": {},
        "predictor": {"modes": 2},
        "testbed_latency_s": TESTBED_LATENCY_S,
        "testbed": {},
    }
    assert base["assumptions"]["predictor"] == {}
    assert two["experiments"]["test-cases"]["scenarios"]["mpc/a"]["preview"]["predicted"]["modes"] == 2
    assert "Another reading" in (tmp_path / "b" / "report.html").read_text()
    assert "Another reading" not in (tmp_path / "a" / "report.html").read_text()


def test_the_thesis_mpc_as_written_is_the_as_written_row(tmp_path):
    """`--thesis-mpc '{"weighting": "as_written"}'` turns Table 4.4's thesis MPC into eq. 4.1 as
    written: its rows become the default run's "as written" rows, exactly."""
    p = cli("reproduce", "--only", "table-4.4", "--out", str(tmp_path), "--thesis-mpc", '{"weighting": "as_written"}')
    assert p.returncode == 0, p.stderr
    res = json.loads((tmp_path / "results.json").read_text())
    rows = {r["label"]: r["ours"] for r in res["experiments"]["table-4.4"]["rows"]}
    for f in ("0.1", "0.125", "0.15", "0.2"):
        assert rows[f"MPC {f} Hz"] == rows[f"MPC {f} Hz, eq. 4.1 as written"], f


def test_a_validation_row_says_why_only_while_it_misses():
    from heavecomp.reproduce.experiment import Experiment
    from heavecomp.reproduce.ledger import tag_row

    e = Experiment(
        "x", "X", "§0", lambda quick: [], lambda m: [], calibration={"fit": "fitted"}, misses={"row": "known"}
    )
    assert tag_row(e, "row a", 1.0, 1.5) == {"tag": "validation", "miss_why": "known"}
    assert tag_row(e, "row a", 1.0, 0.5) == {"tag": "validation", "miss_why": "known"}
    assert tag_row(e, "row a", 1.0, 1.1) == {"tag": "validation"}
    assert tag_row(e, "other", 1.0, 2.0) == {"tag": "validation"}  # a miss nothing explains yet
    assert tag_row(e, "fit row", 1.0, 2.0) == {"tag": "calibration", "why": "fitted"}
    assert tag_row(e, "row a", None, None) == {"tag": None}


class _EveryRun(dict):
    """Metrics for any run key an experiment asks for (every field 1.0, a trace at rest): its rows
    then carry the thesis's numbers without running anything."""

    def __contains__(self, key) -> bool:
        return True

    def __missing__(self, key):
        metrics = collections.defaultdict(lambda: 1.0)
        metrics["trace"] = {"time_s": [0.0, 10.0], "position_rev": [0.0, 0.0]}
        return metrics


def test_every_published_ordering_holds_on_the_thesis_numbers():
    needed = {experiment for c in CLAIMS for pair in c.pairs for side in pair for _, experiment, _ in side}
    rows = {
        n: {"rows": [{"label": r.label, "ours": r.ours, "thesis": r.thesis} for r in EXPERIMENTS[n].rows(_EveryRun())]}
        for n in needed
    }
    checked = check(rows)
    assert len(checked) == len(CLAIMS)  # every label a claim names is a row of its experiment
    for c in checked:
        in_words = "in words" in next(x.source for x in CLAIMS if x.text == c["claim"])
        assert (c["thesis_holds"] is None) == in_words, c["claim"]
        assert c["thesis_holds"] in (None, c["of"]), c["claim"]


def test_an_ordering_counts_the_pairs_heavecomp_keeps_and_skips_rows_not_run():
    exps = {
        "x": {"rows": [{"label": "a", "ours": 2.0, "thesis": 1.0}, {"label": "b", "ours": 1.0, "thesis": 3.0}]},
        "y": {"rows": [{"label": "c", "ours": 0.5, "thesis": None}]},
    }
    claims = (
        Claim("a below b", "§1", ((row("x", "a"), row("x", "b")),)),
        Claim("c below b − a", "§2", ((row("y", "c"), change("x", "b", "a")), (row("y", "c"), row("x", "b")))),
        Claim("not run", "§3", ((row("x", "a"), row("z", "d")),)),
    )
    first, second = check(exps, claims)
    assert (first["holds"], first["of"], first["thesis_holds"]) == (0, 1, 1)
    assert first["pairs"][0]["ours"] == [2.0, 1.0] and first["pairs"][0]["thesis"] == [1.0, 3.0]
    # b − a is −1 on heavecomp's numbers: 0.5 < −1 fails, 0.5 < 1 holds; c has no thesis number
    assert (second["holds"], second["of"], second["thesis_holds"]) == (1, 2, None)
    assert second["pairs"][0]["larger"] == "b − a"
    # a broken claim without a reason says so; one that holds carries none
    assert first["why_not"] == second["why_not"] == "not known"
    held = check(exps, (Claim("b below a", "§4", ((row("x", "b"), row("x", "a")),), "known"),))[0]
    assert held["holds"] == 1 and "why_not" not in held


def test_the_testbeds_loop_latency_fits_the_steps_and_the_pid_limit_tells_them_apart(tmp_path):
    """Fig. 4.10's overshoots on the testbed, for the downward step Table 4.3's negative integrals of
    e = SP − PV point to. The reproduction's testbed has a 30 ms loop latency, fitted on the P and PD
    overshoots (calibration rows): with it all three are within ±25 % of the testbed's, the PID's
    unfitted, in the published order; without it (another reading) the PD barely overshoots. With the
    PID's ±3 V as an output range its overshoot is within 2 × the testbed's, with the integral alone
    clamped over 10 ×. The latency is on the testbed's closed-loop runs only."""
    import heavecomp
    from heavecomp.reproduce.assumptions import TESTBED_LATENCY_S, Assumptions
    from heavecomp.reproduce.registry import STEP_RESPONSES, STEP_REV, step_overshoot

    assert STEP_REV < 0 and TESTBED_LATENCY_S == 0.03
    base = reproduce(["fig-4.10"], out_dir=tmp_path / "a", progress=False)
    rows = {r["label"].split()[0]: r for r in base["ledger"]["rows"] if r["experiment"] == "fig-4.10"}
    assert all(0.75 <= rows[n]["ratio"] <= 1.25 for n in ("P", "PD", "PID")), rows
    assert [rows[n]["tag"] for n in ("P", "PD", "PID")] == ["calibration", "calibration", "validation"]
    assert rows["P"]["ours"] > rows["PD"]["ours"] > rows["PID"]["ours"]
    pid = base["experiments"]["fig-4.10"]["scenarios"]["PID"]
    assert pid["command_delay_s"] == TESTBED_LATENCY_S
    clamped = {**pid, "controller": {**pid["controller"], "anti_windup": "integral_clamp"}}
    t = heavecomp.run_scenario(clamped).trace
    testbed = STEP_RESPONSES["PID"][2]
    assert rows["PID"]["ours"] < 2 * testbed
    assert step_overshoot({"time_s": t.time_s, "position_rev": t.position_rev}, STEP_REV) > 10 * testbed
    prompt = reproduce(
        ["fig-4.10"], out_dir=tmp_path / "b", progress=False, assumptions=Assumptions(testbed_latency_s=0.0)
    )
    ratios = {r["label"].split()[0]: r["ratio"] for r in prompt["experiments"]["fig-4.10"]["rows"]}
    assert ratios["P"] < 0.5 and ratios["PD"] < 0.1, ratios
    assert "command_delay_s" not in prompt["experiments"]["fig-4.10"]["scenarios"]["P"]
    assert "Another reading" in (tmp_path / "b" / "report.html").read_text()
    assert "Another reading" not in (tmp_path / "a" / "report.html").read_text()
    # the hydraulic plant (the thesis's simulator, ch. 5) is not the testbed: no latency there
    s = Assumptions().apply({"plant": {"kind": "hydraulic"}, "controller": {"kind": "pid"}})
    assert "command_delay_s" not in s


def test_the_testbeds_loop_latency_is_the_least_squares_fit_to_the_p_and_pd_overshoots():
    """TESTBED_LATENCY_S is identified, not chosen: over 15–40 ms in 1 ms steps, 30 ms minimises the
    log-ratio misfit of the P and PD overshoots to the testbed's (§4.3.5), as the docs say."""
    import math

    import heavecomp
    from heavecomp.reproduce.assumptions import TESTBED_LATENCY_S
    from heavecomp.reproduce.registry import STEP_RESPONSES, _step_runs, step_overshoot

    runs = {r.key: r.scenario for r in _step_runs(False)}

    def misfit(ms: int) -> float:
        logs = []
        for name in ("P", "PD"):
            t = heavecomp.run_scenario({**runs[name], "command_delay_s": ms / 1e3}).trace
            o = step_overshoot({"time_s": t.time_s, "position_rev": t.position_rev})
            logs.append(math.log(max(o, 1e-6) / STEP_RESPONSES[name][2]))
        return math.hypot(*logs)

    fits = {ms: misfit(ms) for ms in range(15, 41)}
    assert min(fits, key=fits.get) == round(1e3 * TESTBED_LATENCY_S), fits


def test_a_testbed_reading_changes_the_identified_plant_and_its_identification(tmp_path):
    """`Assumptions.testbed` changes the identified plant wherever it runs: the closed-loop steps and
    ch. 3's open-loop identification see the same spool, so a 0.2 s spool travel that makes the P
    overshoot more also lowers the step fit's pole; the hydraulic plant is left alone."""
    from heavecomp.reproduce.assumptions import Assumptions

    names = ["ch3-identification", "fig-4.10"]
    rows = lambda res, e: {r["label"]: r["ours"] for r in res["experiments"][e]["rows"]}  # noqa: E731
    base = reproduce(names, out_dir=tmp_path / "a", progress=False)
    slow = reproduce(
        names, out_dir=tmp_path / "b", progress=False, assumptions=Assumptions(testbed={"spool_full_travel_s": 0.2})
    )
    pole = "velocity pole, first-order fit [rad/s]"
    assert rows(slow, "ch3-identification")[pole] < 0.6 * rows(base, "ch3-identification")[pole]
    assert rows(slow, "fig-4.10")["P overshoot"] > 1.3 * rows(base, "fig-4.10")["P overshoot"]
    assert slow["experiments"]["fig-4.10"]["scenarios"]["P"]["plant"] == {
        "kind": "identified",
        "spool_full_travel_s": 0.2,
    }
    assert slow["assumptions"]["testbed"] == {"spool_full_travel_s": 0.2}
    assert "testbed (identified plant)" in (tmp_path / "b" / "report.html").read_text()
    hydraulic = {"plant": {"kind": "hydraulic"}, "controller": {"kind": "pid"}}
    assert Assumptions(testbed={"pole_rad_s": 50.27}).apply(hydraulic) == hydraulic
    with pytest.raises(ConfigError, match="plant.spool_full_travel_s"):
        Assumptions(testbed={"spool_full_travel_s": 0.0})
    with pytest.raises(ConfigError, match="kind"):
        Assumptions(testbed={"kind": "hydraulic"})
    p = cli("reproduce", "--only", "fig-4.10", "--testbed", "[0.2]", "--out", "/nonexistent/x")
    assert p.returncode != 0 and "--testbed" in p.stderr and "JSON object" in p.stderr, p.stderr


def test_a_testbed_latency_out_of_range_is_named():
    from heavecomp.reproduce.assumptions import Assumptions

    for bad in (-0.01, 0.05, float("nan"), "29 ms"):
        with pytest.raises(ConfigError, match="testbed_latency_s"):
            Assumptions(testbed_latency_s=bad)
    p = cli("reproduce", "--only", "fig-4.10", "--testbed-latency-s", "0.2", "--out", "/nonexistent/x")
    assert p.returncode != 0 and "testbed_latency_s" in p.stderr and "50 ms" in p.stderr, p.stderr


def test_the_overshoot_is_measured_in_the_steps_direction():
    """A step down overshoots below it: the overshoot is the furthest point past the step in its direction."""
    from heavecomp.reproduce.registry import STEP_AT_S, step_overshoot

    trace = {"time_s": [0.0, STEP_AT_S, STEP_AT_S + 0.5, STEP_AT_S + 1.0], "position_rev": [0.5, 0.0, -1.2, -0.9]}
    assert step_overshoot(trace, -1.0) == pytest.approx(0.2)
    # the same motion read as a step up never arrives; what came before the step does not count
    assert step_overshoot(trace, 1.0) == pytest.approx(-1.0)
