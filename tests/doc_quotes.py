"""The numbers the README and the docs quote from `heavecomp reproduce` (checked against a full run's
results, tests/test_reproduce.py's) and from quick `heavecomp run`s, so that a change that moves one fails
until its text is re-measured. Each check finds the sentence or table row by a pattern and compares the
digits the text gives."""

import re
from pathlib import Path

import heavecomp
from heavecomp.reproduce.assumptions import TESTBED_LATENCY_S

REPO = Path(__file__).resolve().parents[1]


def _quoted(doc: str, pattern: str) -> tuple[str, ...]:
    """The groups of `pattern` in a document of the repository, whitespace folded (prose wraps)."""
    text = " ".join((REPO / doc).read_text().split())
    m = re.search(pattern, text)
    assert m, f"{doc} no longer says {pattern!r}: re-measure it and update this check"
    return m.groups()


def check_the_docs_quote_this_run(res: dict) -> None:
    """The numbers the README and docs/{reproduce,theory,identification,hydraulic,scenarios,tuning}.md
    quote from `heavecomp reproduce` are this run's, so a change that moves one fails here until the text
    is re-measured."""
    rows = {(name, r["label"]): r for name, e in res["experiments"].items() for r in e["rows"]}
    _check_readme(res, rows)
    _check_reproduce_md(res)
    _check_theory_md(rows)
    _check_hydraulic_md(rows)
    _check_scenarios_md(rows)
    _check_tuning_md(rows)
    _check_identification_md(rows)


def _rounds_to(quoted: str, value: float) -> bool:
    """Whether `value` rounds to the number a document quotes, to the digits it quotes."""
    decimals = len(quoted.partition(".")[2])
    return abs(float(quoted) - value) <= 0.5 * 10.0**-decimals + 1e-12


#: the test cases: their name in the rows, and in the docs' tables
CASE_NAMES = {"benchmark": "Benchmark", "a": "A", "b": "B", "c": "C"}


def _four(rows: dict, name: str, label: str) -> str:
    """heavecomp's value of a row of this run as the docs quote it, to 4 decimals."""
    return f"{rows[name, label]['ours']:.4f}"


def _ledger_counts(res: dict) -> tuple[dict, dict, int]:
    """The validation and calibration counts and how many orderings hold."""
    by_tag = res["ledger"]["by_tag"]
    return by_tag["validation"], by_tag["calibration"], sum(c["holds"] == c["of"] for c in res["orderings"])


def _span(rows: dict, label: str) -> tuple[str, str]:
    """The smallest and largest ratio of best's rows whose label matches `label`, to 2 decimals."""
    ratios = [r["ratio"] for (name, lab), r in rows.items() if name == "best" and re.fullmatch(label, lab)]
    assert ratios, label
    return f"{min(ratios):.2f}", f"{max(ratios):.2f}"


def _check_readme(res: dict, rows: dict) -> None:
    """The counts, Table 4.4's and the test cases' tables, the hydraulic simulator's paragraph, best's ranges."""
    val, _, kept = _ledger_counts(res)
    n, within = _quoted("README.md", r"of the (\d+) validation numbers (\d+) are within")
    assert (int(n), int(within)) == (val["rows"], val["within_25_percent"])
    assert _quoted("README.md", r"checks the (\d+) orderings the thesis publishes .*?: (\d+) hold") == (
        str(len(res["orderings"])),
        str(kept),
    )
    # the README's tables: Table 4.4 (thesis-tables MPC, eq. 4.1 as written, PID) and the test cases
    for f in ("0.1", "0.125", "0.15", "0.2"):
        cells = _quoted("README.md", rf"\| {re.escape(f)} \| ([\d.]+) \([\d.]+\) \| ([\d.]+) \| ([\d.]+) \(")
        labels = (f"MPC {f} Hz", f"MPC {f} Hz, eq. 4.1 as written", f"PID {f} Hz")
        assert cells == tuple(_four(rows, "table-4.4", label) for label in labels), f
    for case, doc_name in CASE_NAMES.items():
        pid, exact, mpc = _quoted("README.md", rf"\| {doc_name} \| ([\d.]+) \([\d.]+\) \| ([\d.]+) \| ([\d.]+) \(")
        s = heavecomp.scenario(
            controller="mpc", weighting="thesis_tables", reference="case", case=case, command_delay_s=TESTBED_LATENCY_S
        )
        exact_ours = heavecomp.run_scenario({**s, "preview": "exact"}).metrics.error_std_rev
        assert pid == _four(rows, "test-cases", f"PID {case}") and mpc == _four(rows, "test-cases", f"MPC {case}")
        assert exact == f"{exact_ours:.4f}", case
    # the hydraulic simulator's paragraph: the PID on the sines, the loaded MPC with the CBV
    sines = _quoted("README.md", r"on the sines \(([\d.]+) / ([\d.]+) / ([\d.]+) rev against")
    assert sines == tuple(_four(rows, "ch5-simulator", f"PID {f} Hz") for f in ("0.1", "0.125", "0.15"))
    loaded = _quoted("README.md", r"because of motor leakage \(([\d.]+) against ([\d.]+) rev unloaded\)")
    assert loaded == (_four(rows, "ch5-loaded", "CBV: MPC loaded"), _four(rows, "ch5-loaded", "CBV: MPC unloaded"))
    # best's ranges: on the clean cases, on the noisy ones, and the noisy-sensor profile's
    load, clean = r"(unloaded|1800 N·m \+ CBV)", r"(sine [\d.]+ Hz|benchmark|a|b|c|sea Hs \d m, seed \d+)"
    said = _quoted("README.md", r"it is ([\d.]+)–([\d.]+) × the thesis MPC .*? and ([\d.]+)–([\d.]+) × the thesis PID")
    assert said == (
        *_span(rows, rf"{load}, {clean}: best vs thesis MPC"),
        *_span(rows, rf"{load}, {clean}: best vs thesis PID"),
    )
    noisy = _quoted("README.md", r"on the noisy cases \(([\d.]+)–([\d.]+) × MPC\)")
    assert noisy == _span(rows, rf"{load}, (a|b) \+ noise: best vs thesis MPC")
    note = " ".join(res["experiments"]["best"]["notes"])  # the report's, from the registry
    m = re.search(r"on every case but the noisy ones \(([\d.]+)–([\d.]+) × MPC\)", note)
    assert m and m.groups() == noisy, "the best experiment's note quotes another range than this run's"
    profile = rf"{load}, (a|b) \+ noise: best, noisy-sensor profile, vs thesis MPC"
    said = _quoted(
        "README.md", r"([\d.]+)–([\d.]+) × MPC as the thesis scores it and ([\d.]+)–([\d.]+) × against the true heave"
    )
    assert said == (*_span(rows, profile), *_span(rows, profile + ", against the true heave"))


def _check_reproduce_md(res: dict) -> None:
    """The ledger's table, the orderings' count, each experiment's count."""
    val, cal, kept = _ledger_counts(res)
    led = res["ledger"]
    table = r"\| validation \| (\d+) \| \*\*(\d+)\*\* \| ([\d.]+) \| \| calibration \| (\d+) \| (\d+) \| ([\d.]+) \|"
    share = _quoted("docs/reproduce.md", r"The ≥ 80 % the ledger aims at is not reached \((\d+) %\)")
    assert share == (f"{100 * val['within_25_percent'] / val['rows']:.0f}",)
    assert _quoted("docs/reproduce.md", table) == (
        str(val["rows"]),
        str(val["within_25_percent"]),
        f"{val['median_ratio']:.2f}",
        str(cal["rows"]),
        str(cal["within_25_percent"]),
        f"{cal['median_ratio']:.2f}",
    )
    beyond = led["beyond"]["rows"]
    best = [r for r in beyond if r["experiment"] == "best"]
    operation = [r for r in beyond if r["experiment"] != "best"]

    def met(rows: list[dict]) -> str:
        return str(sum(r["ratio"] <= r["target"] for r in rows))

    assert _quoted("docs/reproduce.md", r"`best` meets its target \| (\d+) \| \*\*(\d+)\*\*") == (
        str(len(best)),
        met(best),
    )
    assert _quoted("docs/reproduce.md", r"the operation experiments meet theirs .*? \| (\d+) \| \*\*(\d+)\*\*") == (
        str(len(operation)),
        met(operation),
    )
    assert _quoted("docs/reproduce.md", r"Today (\d+) of the (\d+) hold") == (str(kept), str(len(res["orderings"])))
    per = led["by_experiment"]
    counts = " ".join(_quoted("docs/reproduce.md", r"Per experiment, validation rows within ±25 %: (.*?) Under other"))
    for doc_name, name, tag in (
        ("noise", "noise", "validation"),
        ("the test cases' MPC", "test-cases", "validation"),
        ("§5.4 simulator", "ch5-simulator", "validation"),
        ("§5.5 loaded", "ch5-loaded", "validation"),
        ("Table 4.2", "table-4.2", "validation"),
        ("Table 4.4", "table-4.4", "validation"),
        ("Fig. 4.20", "fig-4.20", "validation"),
        ("Fig. 4.10's step responses", "fig-4.10", "validation"),
        ("calibration: Table 4.1", "table-4.1", "calibration"),
    ):
        said = re.search(re.escape(doc_name) + r" (\d+) of (\d+)", counts)
        assert said, (doc_name, counts)
        assert said.groups() == (str(per[name][tag]["within_25_percent"]), str(per[name][tag]["rows"])), doc_name


def _check_theory_md(rows: dict) -> None:
    """The identified plant's PID on Table 4.4's sines."""
    said = _quoted(
        "docs/theory.md", r"the thesis PID on this plant gives ([\d.]+) / ([\d.]+) / ([\d.]+) / ([\d.]+) rev"
    )
    assert said == tuple(_four(rows, "table-4.4", f"PID {f} Hz") for f in ("0.1", "0.125", "0.15", "0.2"))


def _check_identification_md(rows: dict) -> None:
    """The ch. 3 experiments on the identified plant: deadband, first-order fit, corner, low-frequency gain."""
    n = r"([\d.]+)"
    said = _quoted(
        "docs/identification.md",
        rf"deadband {n} / {n} V .*? gain {n} rps/V .*? pole {n} rad/s .*? corner {n} rad/s, and the gain at the "
        rf"sweep's lowest tone {n} rps/V",
    )
    labels = (
        "deadband low edge [V]",
        "deadband high edge [V]",
        "velocity gain, first-order fit [rps/V]",
        "velocity pole, first-order fit [rad/s]",
        "−3 dB corner [rad/s] (thesis TF; measured 50.27)",
        "low-frequency gain, frequency response [rps/V] (testbed measured)",
    )
    values = [rows["ch3-identification", label]["ours"] for label in labels]
    assert all(_rounds_to(q, v) for q, v in zip(said, values)), (said, values)


def _check_hydraulic_md(rows: dict) -> None:
    """The simulator's identification, its sines, cases and loaded rows."""
    ident = _quoted(
        "docs/hydraulic.md",
        r"deadband low / high edge \| ([\d.]+) / ([\d.]+) V .*? first-order gain \| ([\d.]+) rps/V .*? "
        r"first-order pole \| ([\d.]+) rad/s .*? −3 dB corner \| ([\d.]+) rad/s",
    )
    # each identified value to the decimals the table gives it
    decimals = {
        "deadband low edge [V]": 3,
        "deadband high edge [V]": 3,
        "velocity gain, first-order fit [rps/V]": 2,
        "velocity pole, first-order fit [rad/s]": 1,
        "−3 dB corner [rad/s] (testbed measured)": 1,
    }
    assert ident == tuple(f"{rows['ch5-identification', label]['ours']:.{n}f}" for label, n in decimals.items())
    for controller in ("PID", "MPC"):
        cells = _quoted("docs/hydraulic.md", rf"\| {controller} \| ([\d.]+) \(.*?\| ([\d.]+) \(.*?\| ([\d.]+) \(")
        assert cells == tuple(_four(rows, "ch5-simulator", f"{controller} {f} Hz") for f in ("0.1", "0.125", "0.15"))
    cases = _quoted(
        "docs/hydraulic.md", r"simulator: Benchmark ([\d.]+) \(.*?A ([\d.]+) \(.*?B ([\d.]+) \(.*?C ([\d.]+) \("
    )
    assert cases == tuple(f"{rows['ch5-simulator', f'PID {c}']['ours']:.3g}" for c in ("benchmark", "a", "b", "c"))
    loaded = _quoted("docs/hydraulic.md", r"The MPC's error is ([\d.]+) rev, against ([\d.]+) unloaded")
    assert loaded == (_four(rows, "ch5-loaded", "CBV: MPC loaded"), _four(rows, "ch5-loaded", "CBV: MPC unloaded"))
    change = _quoted("docs/hydraulic.md", r"The loaded − unloaded increase is ([\d.]+) rev")[0]
    assert change == _four(rows, "ch5-loaded", "CBV: MPC loaded − unloaded")
    pid = _quoted("docs/hydraulic.md", r"The PID's loaded − unloaded difference is ([\d.]+) rev")[0]
    assert pid == _four(rows, "ch5-loaded", "CBV: PID loaded − unloaded")
    runaway = _quoted("docs/hydraulic.md", r"Line A cavitates and the error reaches ([\d.]+) rev")[0]
    assert _rounds_to(runaway, rows["ch5-loaded", "no CBV: MPC max |error| (thesis: beyond 0.5)"]["ours"])
    shift = _quoted("docs/hydraulic.md", r"with a mean-error shift of \+([\d.]+) rev over the run")[0]
    assert _rounds_to(shift, rows["ch5-loaded", "CBV: MPC mean-error shift (lag from leakage)"]["ours"])


TOUCHDOWN = "worst touchdown of 5, vs the 0.2 m/s lowering"
#: the realistic-sensor experiment's seas (the same name in its rows and in docs/scenarios.md)
SEAS = [f"sea Hs 2.5 m, seed {seed}" for seed in (41, 42)]


def _check_scenarios_md(rows: dict) -> None:
    """The operation experiments: the landing's, the mode switches' and the realistic sensor's tables, the
    layered drum (`rows`: this run's rows by experiment and label)."""
    for seed in (31, 32):
        for sensor in ("ideal", "realistic"):
            row = rf"\| seed {seed}, {sensor} sensor \| ([\d.]+) m/s \| ([\d.]+) m/s \| ([\d.]+) m/s \|"
            for quoted, controller in zip(_quoted("docs/scenarios.md", row), ("best", "thesis MPC", "thesis PID")):
                label = f"Hs 2.5 m, seed {seed}, {sensor} sensor, {controller}: {TOUCHDOWN}"
                assert _rounds_to(quoted, rows["landing", label]["ours"]), (label, quoted)
    for switch in ("AHC → manual", "manual → AHC", "CT → manual", "manual → CT", "CT → AHC"):
        row = rf"\| {switch} \| ([\d.]+) V against ([\d.]+) V \| ([\d.]+) kN against ([\d.]+) kN \|"
        step, tension = (
            rows["modes", f"{switch}, best: largest {k}, bumpless vs abrupt"]
            for k in ("command step", "tension change")
        )
        values = (step["ours"], step["thesis"], 1e-3 * tension["ours"], 1e-3 * tension["thesis"])
        for quoted, value in zip(_quoted("docs/scenarios.md", row), values):
            assert _rounds_to(quoted, value), (switch, quoted, value)
    layers = rows["drum-layers", "Hs 2.5 m, seed 21, best: 5 layers vs one layer"]
    drum = _quoted("docs/scenarios.md", r"for best \(([\d.]+) against ([\d.]+) mm on seed 21\)")
    assert _rounds_to(drum[0], 1e3 * layers["ours"]) and _rounds_to(drum[1], 1e3 * layers["thesis"]), drum
    fixed = rows["drum-layers", "Hs 2.5 m, seed 21, best: 5 layers, radius held fixed vs one layer"]["ours"]
    assert _rounds_to(_quoted("docs/scenarios.md", r"the line drifts from the command by ([\d.]+) m \(std\)")[0], fixed)
    # the realistic sensor: its own error, then each controller's load motion, ideal → realistic sensor
    for case, doc_name in {**CASE_NAMES, **{sea: sea for sea in SEAS}}.items():
        change = r"([\d.]+) → ([\d.]+)"
        row = rf"\| {re.escape(doc_name)} \| ([\d.]+) \| {change} \| {change} \| {change} \|"
        cells = _quoted("docs/scenarios.md", row)
        values = [rows["realistic-sensor", f"{case}: the realistic sensor's own heave error"]["ours"]]
        for controller in ("best", "thesis MPC", "thesis PID"):
            r = rows["realistic-sensor", f"{case}, {controller}: realistic sensor vs ideal"]
            values += [r["thesis"], r["ours"]]
        assert all(_rounds_to(q, v) for q, v in zip(cells, values)), (case, cells, values)


#: docs/tuning.md's rows of best's table, and the part of the best experiment's labels each stands for
BEST_TABLE = {
    "sines 0.1, 0.15, 0.2 Hz": r"sine [\d.]+ Hz",
    "Benchmark": "benchmark",
    "Test Case A": "a",
    "Test Case B": "b",
    "Test Case C": "c",
    r"seas Hs 1–4 m \(seeds 11–14\)": r"sea Hs \d m, seed \d+",
    "noisy A": r"a \+ noise",
    "noisy B": r"b \+ noise",
}


def _check_tuning_md(rows: dict) -> None:
    """best's table (its error over the thesis MPC's and PID's, unloaded and loaded, each cell the range
    of the rows it stands for, to 2 decimals) and the noisy-sensor profile's."""
    columns = [(load, controller) for load in ("unloaded", r"1800 N·m \+ CBV") for controller in ("MPC", "PID")]
    for doc_name, case in BEST_TABLE.items():
        cells = _quoted("docs/tuning.md", rf"\| {doc_name} \| ([\d.–]+), ([\d.–]+) \| ([\d.–]+), ([\d.–]+) \|")
        for quoted, (load, controller) in zip(cells, columns):
            low, high = _span(rows, rf"{load}, {case}: best vs thesis {controller}")
            assert quoted == (low if low == high else f"{low}–{high}"), (doc_name, load, controller, quoted)
    # the noisy-sensor profile on the noisy cases: its error and ratios, against the sensor and the true heave
    for doc_name, case, load in (
        ("A + noise, unloaded", "a", "unloaded"),
        ("B + noise, unloaded", "b", "unloaded"),
        ("A + noise, 1800 N·m + CBV", "a", "1800 N·m + CBV"),
        ("B + noise, 1800 N·m + CBV (held out)", "b", "1800 N·m + CBV"),
    ):
        n, mpc_x, pid_x = r"([\d.]+)", r" ×(?: MPC)?", r" ×(?: PID)?"
        row = rf"\| {re.escape(doc_name)} \| {n} \({n}{mpc_x}, {n}{pid_x}\) \| {n} \({n}{mpc_x}\) \|"
        label = f"{load}, {case} + noise: best, noisy-sensor profile, vs thesis"
        mpc, pid, true = (rows["best", f"{label} {k}"] for k in ("MPC", "PID", "MPC, against the true heave"))
        values = (mpc["ours"], mpc["ratio"], pid["ratio"], true["ours"], true["ratio"])
        cells = _quoted("docs/tuning.md", row)
        assert all(_rounds_to(q, v) for q, v in zip(cells, values)), (doc_name, cells, values)


#: docs/prediction.md's MPC table: its rows' names and the previews they run
PREDICTION_MD_PREVIEWS = {
    "exact": "exact",
    "ar-adaptive": {"predicted": "ar-adaptive"},
    "ar-aic": {"predicted": "ar-aic"},
    "ar": {"predicted": "ar"},
    "kalman": {"predicted": "kalman"},
    "thesis": {"predicted": "thesis"},
    r"thesis, 3 modes \(as `heavecomp reproduce` runs the thesis's tables\)": {
        "predicted": {"kind": "harmonic", "modes": 3}
    },
    r"hold \(none\)": "hold",
}


def check_prediction_md_mpc_table() -> None:
    """docs/prediction.md's table of the MPC (eq. 4.1 as written) on the four cases under each preview."""
    for doc_name, preview in PREDICTION_MD_PREVIEWS.items():
        cells = _quoted("docs/prediction.md", rf"\| {doc_name} \| ([\d.]+) \| ([\d.]+) \| ([\d.]+) \| ([\d.]+) \|")
        for quoted, case in zip(cells, ("benchmark", "a", "b", "c")):
            s = {"reference": {"kind": "case", "case": case}, "controller": {"kind": "mpc"}, "preview": preview}
            value = heavecomp.run_scenario(s).metrics.error_std_rev
            assert _rounds_to(quoted, value), (doc_name, case, quoted, value)


def check_scenarios_md_case_table() -> None:
    """docs/scenarios.md's reconstructed cases: the PID and the MPC (eq. 4.1 as written, exact preview) on
    the reproduction's testbed (the identified plant with its loop latency), on which the cases are
    calibrated."""
    for doc_name, case, noise in (
        ("Benchmark", "benchmark", False),
        ("A", "a", False),
        ("B", "b", False),
        ("C", "c", False),
        ("A noisy", "a", True),
        ("B noisy", "b", True),
    ):
        cells = _quoted("docs/scenarios.md", rf"\| {doc_name} \| ([\d.]+) \([\d.]+\) \| ([\d.]+) \(")
        for quoted, controller in zip(cells, ("pid", "mpc")):
            s = {"reference": {"kind": "case", "case": case, "noise": noise}, "controller": {"kind": controller}}
            s |= {"preview": "exact", "command_delay_s": TESTBED_LATENCY_S}
            value = heavecomp.run_scenario(s).metrics.error_std_rev
            assert _rounds_to(quoted, value), (doc_name, controller, quoted, value)


def check_hydraulic_md_as_written_row() -> None:
    """docs/hydraulic.md's sine row of the MPC as written (its default) on the hydraulic plant, over §5.4's spans."""
    cells = _quoted("docs/hydraulic.md", r"\| MPC, eq. 4.1 as written \| ([\d.]+) \| ([\d.]+) \| ([\d.]+) \|")
    for quoted, (f, to) in zip(cells, ((0.1, 19.0), (0.125, 20.0), (0.15, 20.0))):
        reference = {"kind": "sine", "freq_hz": f, "amplitude_rev": 2.0}
        s = {"plant": {"kind": "hydraulic"}, "controller": {"kind": "mpc"}, "reference": reference}
        value = heavecomp.run_scenario({**s, "duration_s": 20.0, "score_from_s": 2.0, "score_to_s": to}).metrics
        assert _rounds_to(quoted, value.error_std_rev), (f, quoted, value.error_std_rev)


#: docs/prediction.md's scores table: its records, by the table's name and the file in the data folder
PREDICTION_MD_RECORDS = {
    "Seapath s330": "seapath-nbp1406-s330-2014-08-01.nmea.gz",
    "Datawell": "datawell-2005-07-01-first6h.csv",
    "CDIP 067": "cdip067-2020-12-25.csv",
}


def check_prediction_md_scores(data: Path) -> None:
    """docs/prediction.md's NRMSE table on the real records in `data`, clean and with the noise, for each
    method at its five horizons (the last column is ar-aic's and ar-adaptive's both), and the README's
    summary of it."""
    from heavecomp.prediction import predict_record

    methods = ("thesis", "kalman", "ar", "ar-aic", "ar-adaptive")
    at_1_s: dict[str, dict[str, str]] = {}
    for doc_name, file in PREDICTION_MD_RECORDS.items():
        for doc_input, noise in (("clean", None), ("\\+ noise", 0.05)):
            row = rf"\| {doc_name} \| {doc_input} \| (.*?) \| (.*?) \| (.*?) \| (.*?) \|"
            cells = [cell.strip("* ").split(" / ") for cell in _quoted("docs/prediction.md", row)]
            results = predict_record(data / file, methods, (0.25, 0.5, 1, 2, 5), duration_s=1800, noise_peak_m=noise)
            for quoted, result in zip([*cells, cells[-1]], results):
                assert all(_rounds_to(q, v) for q, v in zip(quoted, result.nrmse)), (file, noise, quoted, result)
            if noise is None:
                at_1_s[doc_name] = {m: f"{r.nrmse[2]:.3f}" for m, r in zip(methods, results)}
    # the README's summary quotes the clean records at 1 s
    n = r"([\d.]+)"
    said = _quoted(
        "README.md",
        rf"ar-adaptive {n} \(Seapath\), {n} \(Datawell\), {n} \(CDIP\) against the thesis method's {n}, {n}, "
        rf"{n} and the plain AR's {n}, {n}, {n};",
    )
    assert said == tuple(at_1_s[record][m] for m in ("ar-adaptive", "thesis", "ar") for record in PREDICTION_MD_RECORDS)


def check_scenarios_md_pay_out(still, lowering) -> None:
    """docs/scenarios.md's paying-out paragraph: the drum's error and the payload's motion, lowering and
    standing still (the runs tests/test_scenarios.py makes of its code block)."""
    n = r"([\d.]+)"
    said = _quoted(
        "docs/scenarios.md",
        rf"the drum's error is {n} rev against {n} standing still, and the payload moves {n} rev about its "
        rf"descent against {n} rev standing still",
    )
    values = (
        lowering.metrics.error_std_rev,
        still.metrics.error_std_rev,
        lowering.payload_metrics.error_std_rev,
        still.payload_metrics.error_std_rev,
    )
    assert all(_rounds_to(q, v) for q, v in zip(said, values)), (said, values)


def check_identification_md_model(default_rev: float, identified_rev: float) -> None:
    """docs/identification.md's example: the MPC on the hydraulic plant's 0.15 Hz sine with the thesis's
    model and with the one identified from that plant (the runs tests/test_identify.py makes)."""
    said = _quoted("docs/identification.md", r"goes from ([\d.]+) rev with the thesis's defaults to ([\d.]+) rev")
    assert _rounds_to(said[0], default_rev) and _rounds_to(said[1], identified_rev), (said, default_rev, identified_rev)


def check_runtime_md_offline_columns() -> None:
    """docs/runtime.md's HIL payload table: its offline columns (the simulator on each row's scenario, the
    set-point exact and read through the row's sensor) and its rig / offline ratios, from the rows
    examples/rt/hil_payload.py defines, and the prose's ratios with the rig's timing modelled offline. The
    rig's own columns are real-time measurements: they are read from the table, not re-run."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("hil_payload", REPO / "examples" / "rt" / "hil_payload.py")
    assert spec is not None and spec.loader is not None
    hil_payload = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(hil_payload)
    doc, n = "docs/runtime.md", r"([\d.]+)"
    rig, same, timed = {}, {}, {}  # row: payload std [rev]
    for row, label in hil_payload._labels().items():
        measured, *cells, ratio = _quoted(
            doc, rf"\| {re.escape(label)} \| {n} \|(?: [^|]+ \|){{3}} {n} / {n} \| ([^|]+) \| ([^|]+) \|"
        )
        rig[row] = float(measured)
        sensors = ("exact", "same", "timed") if hil_payload._modelled(row) else ("exact",)
        for sensor in sensors:
            r = heavecomp.run_scenario(hil_payload.scenario(row, sensor))
            values = (r.payload_metrics.error_std_rev, hil_payload.drum(r))
            if sensor == "timed":
                timed[row] = values[0]
                continue
            payload, drum = (cells[0], cells[1]) if sensor == "exact" else cells[2].split(" / ")
            assert _rounds_to(payload, values[0]) and _rounds_to(drum, values[1]), (label, sensor, cells, values)
            if sensor == "same":
                same[row] = values[0]
                assert _rounds_to(ratio, rig[row] / values[0]), (label, ratio, rig[row] / values[0])
    finest = "best-s1-psxn23"
    others = [rig[r] / same[r] for r in same if r != finest]
    said = _quoted(
        doc,
        rf"the rig runs {n}–{n} × offline\*\* in the rows that model it, best's 5-decimal row apart \({n} ×\)",
    )
    assert said == (f"{min(others):.2f}", f"{max(others):.2f}", f"{rig[finest] / same[finest]:.2f}"), said
    said = _quoted(
        doc,
        rf"best's 5-decimal row comes to {n} × \(offline {n} rev, the rig {n}\), and the (\w+) rows together to "
        rf"{n}–{n} ×",
    )
    ratios = [rig[r] / timed[r] for r in timed]
    assert _rounds_to(said[0], rig[finest] / timed[finest]) and _rounds_to(said[1], timed[finest]), said
    assert _rounds_to(said[2], rig[finest]) and said[3] == "twelve" and len(timed) == 12, said
    assert (said[4], said[5]) == (f"{min(ratios):.2f}", f"{max(ratios):.2f}"), said
    said = _quoted(
        doc,
        rf"With the 1 cm rounding, best moves {n} / {n} rev unsmoothed / smoothed offline \(the rig {n} / {n}\), "
        rf"the MPC {n} / {n} \(the rig {n} / {n}\)",
    )
    for quoted, value in zip(
        said,
        [
            timed["best-s1"],
            timed["best-s20"],
            rig["best-s1"],
            rig["best-s20"],
            timed["mpc-s1"],
            timed["mpc-s20"],
            rig["mpc-s1"],
            rig["mpc-s20"],
        ],
    ):
        assert _rounds_to(quoted, value), (said, quoted, value)
