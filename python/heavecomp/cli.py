"""The ``heavecomp`` command line.

Every user mistake (an unknown option value, an out-of-range number, a bad file) ends in one line
``heavecomp: error: ...`` naming the problem and a non-zero exit status (2 for usage errors, 1 for
configuration and data errors) — never a traceback. Heavy imports (matplotlib) happen only when a
plot is asked for, so ``heavecomp --help`` stays fast.
"""

from __future__ import annotations

import json
import sys
import tomllib
from enum import Enum
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer

from heavecomp import _core
from heavecomp.cli_options import (
    FIELD_TO_OPTION,
    REFERENCE_OPTIONS,
    PlantName,
    reference_options,
    resolved_default,
    scenario_keywords,
    scenario_options,
)
from heavecomp.ioutil import strict_json

app = typer.Typer(
    name="heavecomp",
    help="Active heave compensation of hydraulic winches: simulate, control, identify, reproduce the thesis.",
    add_completion=False,
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,
)


def _value(choice: Enum | None) -> str | None:
    return choice.value if choice is not None else None


def _scenario_from_options(o: dict[str, Any], reference_needed: bool = True) -> dict[str, Any]:
    """The scenario of a command's options (cli_options.OPTIONS): the file, then the options over it.
    Without ``reference_needed`` no reference is added unless one is given."""
    from heavecomp.api import scenario

    base = _load_scenario_file(o["scenario_file"]) if o.get("scenario_file") else {}
    ref, opts = reference_options(o, base)
    if ref is None and opts and "reference" in base:
        raise typer.BadParameter("reference options need --reference (the scenario file's is not overridden)")
    s = scenario(base, reference=ref, **scenario_keywords(o), **opts)
    if not reference_needed and ref is None and "reference" not in base:
        s.pop("reference", None)
    if o.get("model") is not None:
        from heavecomp.identify import apply_model, read_model

        s = apply_model(s, read_model(o["model"]))
    return s


def _option_names(e: Exception) -> str:
    """The error's message, led by the option that sets its field (the field Rust names, ``.field``)."""
    msg = str(e)
    field = getattr(e, "field", None) or ""
    path = field.removeprefix("scenario.")
    if path in FIELD_TO_OPTION and msg.startswith(field):
        return f"{FIELD_TO_OPTION[path]} ({path}){msg[len(field) :]}"
    return msg


def _click_exception() -> type[Exception] | None:
    try:
        import click
    except ImportError:
        return None
    return click.ClickException


def _load_scenario_file(path: Path) -> dict[str, Any]:
    from heavecomp.errors import DataError
    from heavecomp.ioutil import check_nesting, read_text

    text = read_text(path)
    try:
        doc = json.loads(text) if path.suffix == ".json" else tomllib.loads(text)
    except (json.JSONDecodeError, tomllib.TOMLDecodeError) as e:
        raise DataError(f"{path}: {e}") from None
    except RecursionError:
        raise DataError(f"{path}: nested too deep to be a scenario") from None
    check_nesting(doc, str(path))
    return doc


def _version(value: bool) -> None:
    if value:
        from heavecomp import __version__

        typer.echo(f"heavecomp {__version__}")
        raise typer.Exit()


@app.callback()
def _root(
    version: Annotated[
        bool, typer.Option("--version", help="Print the version and exit.", is_eager=True, callback=_version)
    ] = False,
) -> None:
    """Active heave compensation of hydraulic winches: simulate, control, identify, reproduce the thesis."""


@app.command()
@scenario_options()
def run(
    json_out: Annotated[bool, typer.Option("--json", help="Print one JSON object instead of a table.")] = False,
    trace_csv: Annotated[Path | None, typer.Option("--trace", help="Write the trace to this CSV file.")] = None,
    plot: Annotated[Path | None, typer.Option(help="Save a position/error figure (PNG, SVG, PDF).")] = None,
    **options: Any,
) -> None:
    """Run one closed-loop simulation and print its tracking metrics."""
    from heavecomp.api import run_scenario

    if plot:
        from heavecomp.plots import check_figure_path

        check_figure_path(plot)
    res = run_scenario(_scenario_from_options(options))
    if trace_csv:
        res.trace.to_csv(trace_csv)
    if plot:
        from heavecomp.plots import tracking_figure

        tracking_figure(res, title=_title(res)).savefig(plot, dpi=120)
    summary = res.summary()
    ramp = _ramp_measurement(res) if res.controller == "open-loop" else None
    if ramp is not None:
        # an open-loop ramp tracks nothing: what it measures is the static curve (thesis §3.4)
        summary["ramp"] = ramp
    if json_out:
        typer.echo(strict_json(summary))
    elif ramp is not None:
        _print_ramp(res, ramp)
    else:
        _print_summary(res, summary)
    if res.fault is not None:
        print(f"heavecomp: error: {res.fault.message()}", file=sys.stderr)
        raise typer.Exit(code=3)


class MotionFormat(str, Enum):
    tss1 = "tss1"
    psxn23 = "psxn23"


@app.command("rt-config")
@scenario_options()
def rt_config(
    out: Annotated[Path, typer.Option("--out", help="The runtime's configuration to write (TOML).")],
    hil_out: Annotated[
        Path | None,
        typer.Option(help="Also write the matching HIL plant's configuration (TOML): the plant, and the heave given."),
    ] = None,
    motion_format: Annotated[
        MotionFormat, typer.Option(help="The motion sensor's message format.")
    ] = MotionFormat.tss1,
    mru_rate_hz: Annotated[
        float, typer.Option(help="The motion sensor's message rate [Hz] (the HIL plant sends at it).")
    ] = 200.0,
    telemetry: Annotated[str, typer.Option(help="The runtime's telemetry file.")] = "telemetry.jsonl",
    key_file: Annotated[
        Path | None,
        typer.Option(
            help="The plant protocol's pre-shared key file, made (mode 600) if it is not there; "
            "the plant needs the same key. [default: plant.key beside --out]"
        ),
    ] = None,
    **options: Any,
) -> None:
    """Write the configuration that runs this controller in the real-time runtime (heavecomp-rt run),
    with the same values as `run` simulates — --controller best with its identified model, tuned values
    and payload damping — and, with --hil-out, the HIL plant's (heavecomp-hil plant). Both authenticate
    the plant protocol with one key file."""
    import os

    from heavecomp import rtconfig

    s = _scenario_from_options(options, reference_needed=False)
    fmt = MotionFormat(motion_format).value
    key = key_file if key_file is not None else out.parent / "plant.key"
    # each file names the key relative to itself
    rel = lambda cfg: os.path.relpath(key.absolute(), cfg.absolute().parent)  # noqa: E731
    rt = rtconfig.runtime_config(s, motion_format=fmt, mru_rate_hz=mru_rate_hz, telemetry=telemetry, key_file=rel(out))
    rtconfig.write_toml(rt, out, f"heavecomp-rt run --config {out.name}  (written by heavecomp rt-config)")
    typer.echo(f"wrote {out}", err=True)
    if rtconfig.write_key(key):
        typer.echo(f"wrote {key}: a new key, readable by you only; give the plant the same key", err=True)
    if hil_out is not None:
        hil = rtconfig.hil_config(s, motion_format=fmt, mru_rate_hz=mru_rate_hz, key_file=rel(hil_out))
        comment = f"heavecomp-hil plant --config {hil_out.name}  (written by heavecomp rt-config)"
        rtconfig.write_toml(hil, hil_out, comment)
        typer.echo(f"wrote {hil_out}", err=True)


scenario_app = typer.Typer(help="Scenario tools: export what a reference produces.", no_args_is_help=True)
app.add_typer(scenario_app, name="scenario")


@scenario_app.command("export")
@scenario_options("reference", *REFERENCE_OPTIONS, "duration_s", "scenario_file")
def scenario_export(
    out: Annotated[Path, typer.Option("--out", help="CSV file to write: time_s, heave_m, reference_rev.")],
    ts_s: Annotated[float | None, typer.Option(help="Sample interval [s]. [default: the controller's]")] = None,
    **options: Any,
) -> None:
    """Write the heave and motor set-point a reference produces, as CSV (heave positive up)."""
    from heavecomp.api import reference_series
    from heavecomp.ioutil import atomic_write_text

    base = _load_scenario_file(options["scenario_file"]) if options.get("scenario_file") else {}
    ref, opts = reference_options(options, base)
    if ts_s is None:
        ts_s = resolved_default("default", "controller.ts_s")
    series = reference_series(base, ts_s=ts_s, duration_s=options.get("duration_s"), reference=ref, **opts)
    rows = zip(series["time_s"], series["heave_m"], series["reference_rev"])
    # the reference's own scoring window (a thesis case's 120–240 s), which a heave-file run of
    # this file takes as its default
    # (a trailing comment: CSV readers take a first line as the header, comment or not)
    window = series["score_window_s"]
    # 17 significant digits: a float64 round-trips, so a run of the file is the run of the case
    text = "time_s,heave_m,reference_rev\n" + "".join(f"{t:.6f},{h:.17g},{r:.17g}\n" for t, h, r in rows)
    text += f"# heavecomp scenario export: score_from_s = {window[0]!r}, score_to_s = {window[1]!r}\n"
    atomic_write_text(out, text)
    typer.echo(f"wrote {len(series['time_s'])} samples to {out}", err=True)


if TYPE_CHECKING:  # statically a str Enum; its members are the core's predictors and "all"

    class Method(str, Enum):
        all = "all"

else:
    Method = Enum("Method", {m: m for m in (*_core.PREDICT_METHODS, "all")}, type=str)


class SpectrumWindow(str, Enum):
    rectangular = "rectangular"
    hann = "hann"


@app.command()
def predict(
    input_file: Annotated[
        Path,
        typer.Option(
            "--input", help="Heave CSV/Parquet (time_s, heave_m[, flag_primary]) or motion log (.nmea, .nmea.gz)."
        ),
    ],
    method: Annotated[Method, typer.Option(help="Predictor, or all of them.")] = Method.all,
    horizons_s: Annotated[str, typer.Option(help="Horizons [s], comma-separated.")] = "0.25,0.5,1,2,5",
    rate_hz: Annotated[float, typer.Option(help="Prediction rate [Hz] (the controller's).")] = 20.0,
    warmup_s: Annotated[float, typer.Option(help="Warm-up before scoring [s].")] = 120.0,
    duration_s: Annotated[float | None, typer.Option(help="Score only the first this many seconds.")] = None,
    noise_peak_m: Annotated[
        float | None,
        typer.Option(help="Add uniform noise in ±this [m] (thesis: 0.05); score against the clean record."),
    ] = None,
    seed: Annotated[int, typer.Option(help="Seed of the added noise.")] = 0,
    heave_sign: Annotated[
        float | None, typer.Option(help="Sign making heave positive up (default: the format's; PSXN,23 is down +).")
    ] = None,
    spectrum_window: Annotated[
        SpectrumWindow | None,
        typer.Option(help="The thesis method's window on the spectrum it picks its modes from (default rectangular)."),
    ] = None,
    json_out: Annotated[bool, typer.Option("--json", help="Print JSON instead of a table.")] = False,
    plot: Annotated[
        Path | None, typer.Option(help="Save a figure: prediction at one instant, error vs horizon.")
    ] = None,
) -> None:
    """Score heave predictors on a record: NRMSE per horizon, one rule for every method."""
    from heavecomp.prediction import METHODS, predict_record
    from heavecomp.progress import progress

    try:
        horizons = [float(h) for h in horizons_s.split(",") if h.strip()]
    except ValueError:
        raise typer.BadParameter(f"--horizons-s {horizons_s!r}: expected numbers separated by commas") from None
    methods: list[str | dict] = list(METHODS) if method == Method.all else [method.value]
    if spectrum_window is not None:
        if "thesis" not in methods:
            raise typer.BadParameter(f"--spectrum-window applies to the thesis method, not {method.value}")
        methods[methods.index("thesis")] = {"kind": "harmonic", "spectrum_window": spectrum_window.value}
    if plot:
        from heavecomp.plots import check_figure_path

        check_figure_path(plot)
    snapshot_at = warmup_s + 60.0  # the figure's snapshot of each prediction
    with progress("scoring", len(methods), enabled=not json_out) as advance:
        results = predict_record(
            input_file, methods, horizons, rate_hz, warmup_s, duration_s, noise_peak_m, seed,
            snapshot_at if plot else None, heave_sign,
            progress=advance,
        )  # fmt: skip
    for r, m in zip(results, methods):
        r.method = "thesis" if isinstance(m, dict) else r.method
        if r.rejected.get("diverged"):
            print(
                f"heavecomp: warning: {r.method} diverged at {rate_hz:g} Hz: {r.rejected['diverged']} predictions "
                "were not finite and are not scored",
                file=sys.stderr,
            )
    if plot:
        from heavecomp.plots import prediction_figure

        prediction_figure(input_file, results, rate_hz, snapshot_at, heave_sign).savefig(plot, dpi=110)
    if json_out:
        out = [r.to_dict() for r in results]
        typer.echo(strict_json(out[0] if method != Method.all else out))
        return
    from rich.console import Console
    from rich.table import Table

    t = Table(title=f"NRMSE of heave prediction on {input_file.name}")
    t.add_column("method")
    for h in horizons:
        t.add_column(f"{h:g} s", justify="right")
    for r in results:
        t.add_row(r.method, *(f"{v:.3f}" if v == v else "—" for v in r.nrmse))
    Console().print(t)
    n = results[0].n_scored
    typer.echo(f"scored samples: {n[0]} (at {horizons[0]:g} s); rejected: {results[0].rejected or 'none'}")


class Experiment(str, Enum):
    ramp = "ramp"
    step = "step"
    frequency = "frequency"


def _deadband_edges(text: str) -> tuple[float, float]:
    """--deadband LO,HI: the valve's deadband edges [V], either side of its 6 V neutral."""
    try:
        lo, hi = (float(x) for x in text.split(","))
    except ValueError:
        lo = hi = float("nan")
    if not lo < 6.0 < hi:
        raise typer.BadParameter(f"--deadband {text!r}: expected LO,HI with LO < 6 < HI volts")
    return lo, hi


@app.command()
def identify(
    experiment: Annotated[Experiment, typer.Option(help="Identification experiment (thesis ch. 3).")],
    plant: Annotated[
        PlantName | None, typer.Option(help="Run it on this simulated plant. [default: identified]")
    ] = None,
    data: Annotated[
        Path | None, typer.Option(help="Or analyse a recording: CSV with time_s, voltage_v, velocity_rps|position_rev.")
    ] = None,
    deadband: Annotated[
        str | None, typer.Option(help="Deadband edges LO,HI [V] for the step analysis of recorded data.")
    ] = None,
    save_record: Annotated[Path | None, typer.Option(help="Also write the simulated record as CSV.")] = None,
    model_out: Annotated[
        Path | None,
        typer.Option(
            help="With --experiment step: write the identified model (deadband, gain table, MPC model) "
            "as TOML/JSON for `heavecomp run --model`."
        ),
    ] = None,
    ramp_data: Annotated[
        Path | None, typer.Option(help="With --data and --model-out: the ramp recording the gain table is built from.")
    ] = None,
    json_out: Annotated[bool, typer.Option("--json", help="Print JSON instead of a table.")] = False,
) -> None:
    """Identify the winch: deadband (ramp), velocity transfer function (step), corner (frequency)."""
    from heavecomp import identify as ident

    if data is not None and plant is not None:
        raise typer.BadParameter("give --plant or --data, not both")
    if model_out is not None and experiment.value != "step":
        raise typer.BadParameter("--model-out needs --experiment step (the transfer function comes from the steps)")
    edges = _deadband_edges(deadband) if deadband else None
    name = plant.value if plant else "identified"
    if model_out is not None:
        if data is None:
            ramp_rec = ident.plant_experiment("ramp", name)
        elif ramp_data is not None:
            ramp_rec = ident.read_record(ramp_data)
        else:
            raise typer.BadParameter(
                "--model-out with --data needs --ramp-data RAMP.csv (for the deadband and gain table)"
            )
        ramp = ident.identify_ramp(ramp_rec)
        edges = edges or (ramp["deadband_low_v"], ramp["deadband_high_v"])
    res = ident.identify(experiment.value, None if data else name, data, edges)
    if model_out is not None:
        curve = ident.static_curve(ramp_rec, (ramp["deadband_low_v"], ramp["deadband_high_v"]))
        ident.write_model(ident.winch_model(ramp, curve, res, res["source"]), model_out)
        print(f"wrote the identified model to {model_out}", file=sys.stderr)
    if save_record and data is None:
        ident.write_record(ident.plant_experiment(experiment.value, name, edges or res.get("deadband_v")), save_record)
    if json_out:
        typer.echo(strict_json(res))
        return
    from rich.console import Console
    from rich.table import Table

    t = Table(title=f"{experiment.value} identification ({res['source']})", show_header=False, box=None)
    for k, v in res.items():
        if k in ("experiment", "source") or isinstance(v, (list, dict)):
            continue
        t.add_row(k, "—" if v is None else f"{v:.4g}")
    Console().print(t)


def _json_option(name: str, text: str | None) -> dict:
    """A JSON object given on the command line (empty when not given)."""
    if text is None:
        return {}
    try:
        value = json.loads(text)
    except json.JSONDecodeError as e:
        raise typer.BadParameter(f"{name} {text!r}: not JSON ({e.msg})") from None
    if not isinstance(value, dict):
        raise typer.BadParameter(f"{name} {text!r}: expected a JSON object of fields")
    return value


@app.command()
def reproduce(
    quick: Annotated[bool, typer.Option("--quick", help="A representative subset (for CI).")] = False,
    only: Annotated[str | None, typer.Option(help="Comma-separated experiment names (see --list).")] = None,
    out: Annotated[Path, typer.Option(help="Output folder for results.json and report.html.")] = Path("reproduce-out"),
    workers: Annotated[int | None, typer.Option(help="Local worker processes. [default: the CPU count]")] = None,
    dask_scheduler: Annotated[
        str | None, typer.Option(help="Run on a Dask cluster instead, e.g. tcp://127.0.0.1:8786.")
    ] = None,
    list_: Annotated[bool, typer.Option("--list", help="List the experiments and exit.")] = False,
    thesis_mpc: Annotated[
        str | None,
        typer.Option(
            help='Another reading: fields changed on the thesis MPC (JSON), e.g. \'{"weighting": "as_written"}\'.'
        ),
    ] = None,
    thesis_predictor: Annotated[
        str | None,
        typer.Option(help="Another reading: fields changed on the thesis predictor (JSON), e.g. '{\"modes\": 2}'."),
    ] = None,
    testbed_latency_s: Annotated[
        float | None,
        typer.Option(
            help="Another reading: the loop latency [s] of the testbed's runs (the identified plant), "
            "instead of the 0.03 identified from Fig. 4.10's steps; 0 leaves it out."
        ),
    ] = None,
    testbed: Annotated[
        str | None,
        typer.Option(
            help="Another reading: fields changed on the testbed's plant (the identified plant, JSON), "
            'e.g. \'{"pole_rad_s": 50.27, "spool_full_travel_s": 0.1}\'.'
        ),
    ] = None,
    json_out: Annotated[
        bool, typer.Option("--json", help="Print the results (what results.json holds) as JSON instead of the tables.")
    ] = False,
) -> None:
    """Run the thesis's experiments; print ours vs the thesis; write results.json and report.html."""
    from rich.console import Console
    from rich.markup import escape
    from rich.table import Table

    from heavecomp.reproduce import EXPERIMENTS
    from heavecomp.reproduce.engine import reproduce as run_all
    from heavecomp.reproduce.orderings import kept

    console = Console()
    if list_:
        if json_out:
            keys = ("name", "source", "title", "quick")
            typer.echo(strict_json([{k: getattr(e, k) for k in keys} for e in EXPERIMENTS.values()]))
            return
        for e in EXPERIMENTS.values():
            console.print(f"{e.name:12s} {e.source:38s} {e.title}{'  [quick]' if e.quick else ''}")
        return
    if workers is not None and workers < 1:
        raise typer.BadParameter(f"--workers {workers}: must be at least 1")
    from heavecomp.reproduce.assumptions import TESTBED_LATENCY_S, Assumptions

    assumed = Assumptions(
        mpc=_json_option("--thesis-mpc", thesis_mpc),
        predictor=_json_option("--thesis-predictor", thesis_predictor),
        testbed_latency_s=TESTBED_LATENCY_S if testbed_latency_s is None else testbed_latency_s,
        testbed=_json_option("--testbed", testbed),
    )
    res = run_all(only.split(",") if only else None, quick, out, workers, dask_scheduler, assumptions=assumed)
    wrote = f"wrote {out / 'results.json'} and {out / 'report.html'} ({res['wall_time_s']:.1f} s)"
    if json_out:
        typer.echo(strict_json(res, sort_keys=True))
        Console(stderr=True).print(wrote)
        return
    for e in res["experiments"].values():
        t = Table(title=f"{e['title']} — {e['source']}", title_justify="left")
        for col in ("", "heavecomp", "thesis", "ratio", "tag"):
            t.add_column(col, justify="left" if col in ("", "tag") else "right")
        for r in e["rows"]:
            fmt = lambda v: "—" if v is None else f"{v:.4g}"  # noqa: E731
            t.add_row(escape(r["label"]), fmt(r["ours"]), fmt(r["thesis"]), fmt(r["ratio"]), r.get("tag") or "")
        console.print(t)
    ledger = res["ledger"]
    for tag in ("validation", "calibration"):
        n = ledger["by_tag"][tag]
        if n["rows"]:
            median = "" if n["median_ratio"] is None else f", median heavecomp / thesis {n['median_ratio']:.2f}"
            console.print(
                f"fidelity ledger, {tag}: {n['within_25_percent']} of {n['rows']} within "
                f"±{ledger['tolerance'] * 100:g} %{median}"
                + (
                    f"; report.html says why each of the other {n['rows'] - n['within_25_percent']} misses"
                    if tag == "validation" and n["within_25_percent"] < n["rows"]
                    else ""
                )
            )
    claims = res.get("orderings") or []
    if claims:
        console.print(
            f"published orderings: {kept(claims)} of {len(claims)} hold on heavecomp's numbers (report.html lists them)"
        )
    if ledger["beyond"]["total"]:
        console.print(f"beyond the thesis: {ledger['beyond']['met']} of {ledger['beyond']['total']} targets met")
    console.print(wrote)


@app.command()
def tune(
    trials: Annotated[int, typer.Option(help="Optuna trials (the first is the untuned controller).")] = 40,
    seed: Annotated[int, typer.Option(help="Seed of Optuna's TPE sampler.")] = 0,
    parallel: Annotated[int, typer.Option(help="Trials evaluated together (one batch of runs).")] = 2,
    out: Annotated[Path, typer.Option(help="TOML file for the tuned values and their provenance.")] = Path(
        "best-tuned.toml"
    ),
    workers: Annotated[int | None, typer.Option(help="Local worker processes. [default: the CPU count]")] = None,
    dask_scheduler: Annotated[
        str | None, typer.Option(help="Run on a Dask cluster instead, e.g. tcp://127.0.0.1:8786.")
    ] = None,
    profile: Annotated[
        str,
        typer.Option(
            help="Which ensemble, and whose recorded values to start from (then every other profile's): default "
            "(clean motion-sensor data), noisy-sensor (the thesis's noisy test cases), cable or short-cable "
            "(100–1000 m or 10–30 m elastic cables, scored by the payload)."
        ),
    ] = "default",
) -> None:
    """Tune --controller best with Optuna on a tuning ensemble (hydraulic plant); write the values."""
    from rich.console import Console
    from rich.markup import escape
    from rich.table import Table

    from heavecomp.progress import progress
    from heavecomp.reproduce.registry import TUNING_ENSEMBLES
    from heavecomp.tune import tune as run_tune
    from heavecomp.tuned import RECORDED_PROFILES, write_tuned

    if workers is not None and workers < 1:
        raise typer.BadParameter(f"--workers {workers}: must be at least 1")
    if profile not in TUNING_ENSEMBLES:
        raise typer.BadParameter(f"--profile {profile}: must be one of {', '.join(TUNING_ENSEMBLES)}")
    cases = TUNING_ENSEMBLES[profile]
    runs = len(cases) * (trials + 1)  # the thesis MPC's baseline, then the trials
    with progress(f"tune: {trials} trials × {len(cases)} cases", runs) as advance:
        res = run_tune(
            cases,
            trials,
            seed,
            parallel,
            workers,
            dask_scheduler,
            advance,
            start=[RECORDED_PROFILES[profile], *(v for k, v in RECORDED_PROFILES.items() if k != profile)],
        )
    command = "heavecomp tune " + " ".join(sys.argv[2:]) if len(sys.argv) > 1 else "heavecomp tune"
    write_tuned(out, res, command)
    console = Console()
    t = Table(title="best vs thesis MPC on the tuning cases (error std ratio)", title_justify="left")
    for col in ("case", "ratio"):
        t.add_column(col, justify="left" if col == "case" else "right")
    for name, ratio in res.ratios.items():
        t.add_row(escape(name), f"{ratio:.3f}")
    console.print(t)
    recorded = res.objective_at(RECORDED_PROFILES[profile])
    console.print(
        f"objective {res.objective:.4f} (untuned {res.untuned_objective:.4f}"
        + (f", the recorded {profile} values {recorded:.4f}" if recorded is not None else "")
        + "); "
        + ", ".join(f"{k} = {v:.4g}" for k, v in res.params.items())
    )
    console.print(f"wrote {out}")


def _title(res) -> str:
    ref = res.scenario.get("reference", {})
    if ref.get("kind") == "sine":
        sine = f"{ref['freq_hz']:g} Hz, {ref['amplitude_rev']:g} rev sine"
        return f"{res.controller.upper()} tracking a {sine} ({res.plant} plant)"
    return f"{res.controller.upper()} on the {res.plant} plant ({ref.get('kind', '?')})"


def _ramp_measurement(res) -> dict[str, Any] | None:
    """The deadband and speeds a voltage ramp measures (heavecomp.identify.identify_ramp), from the
    run's trace; None for another open-loop profile or a ramp cut short of its turn."""
    from heavecomp.errors import DataError
    from heavecomp.identify import OpenLoopRecord, identify_ramp

    ref = res.scenario.get("reference", {})
    if ref.get("kind") != "voltage_ramp":
        return None
    t = res.trace
    try:
        out = identify_ramp(OpenLoopRecord(t.time_s, t.valve_v, t.velocity_rps))
    except DataError:
        return None
    out.pop("crossings_v", None)
    return out


def _print_ramp(res, r: dict[str, Any]) -> None:
    from rich.console import Console
    from rich.table import Table

    t = Table(title=f"{_title(res)}: the static curve", show_header=False, box=None)
    t.add_row("deadband", f"{r['deadband_low_v']:.3f} – {r['deadband_high_v']:.3f} V", "speed leaves ±0.01 rps")
    t.add_row("hysteresis", f"{r['hysteresis_v']:.3f} V", "half the up/down spread")
    t.add_row("speed range", f"{r['min_speed_rps']:.3f} … {r['max_speed_rps']:.3f} rps", "")
    Console().print(t)
    typer.echo("heavecomp identify --experiment ramp also fits the speed curve; --trace writes the record")


def _print_summary(res, s: dict[str, Any]) -> None:
    from rich.console import Console
    from rich.table import Table

    t = Table(title=_title(res), show_header=False, box=None)
    t.add_row("tracking error std", f"{s['error_std_rev']:.5f} rev", f"{s['error_std_m']:.5f} m")
    t.add_row("max |error|", f"{s['error_max_abs_rev']:.5f} rev", f"{s['error_max_abs_m']:.5f} m")
    t.add_row("mean error", f"{s['error_mean_rev']:.5f} rev", "")
    for key, label in (
        ("true_metrics", "error std against the true heave"),
        ("sensor_metrics", "the sensor's own error std"),
        ("payload_metrics", "payload motion std"),
    ):
        if key in s:
            m = s[key]
            name = label
            t.add_row(name, f"{m['error_std_rev']:.5f} rev", f"{m['error_std_m']:.5f} m")
    t.add_row("scored", f"{s['n_scored']} samples", f"{s['score_from_s']:g}–{s['score_to_s']:g} s")
    if "touchdown" in s:
        td = s["touchdown"]
        t.add_row("touchdown", f"{td['speed_mps']:.3f} m/s", f"at {td['time_s']:.2f} s")
    elif res.scenario.get("seabed"):
        t.add_row("touchdown", "none", "the payload never reached the seabed")
    if "safety" in s:
        g = s["safety"]
        t.add_row("line guard", f"rendered {g['rendered_m']:.2f} m in {g['rendering_s']:.2f} s",
                  f"slack {g['slack_s']:.2f} s, at an end limit {g['at_limit_s']:.2f} s")  # fmt: skip
    st = s["solve_time_us"]
    if st["median"] == st["median"]:
        t.add_row("control step", f"median {st['median']:.2f} µs", f"p99 {st['p99']:.2f} µs")
    t.add_row("wall time", f"{s['wall_time_s'] * 1e3:.1f} ms", "")
    h = s.get("hydraulics")
    if h:
        peaks = ", ".join(f"{k} {v:.1f}" for k, v in h["peak_pressure_bar"].items())
        t.add_row("peak pressure", f"{peaks} bar", f"relief {h['relief_bar']:g} bar")
        t.add_row(
            "cavitation",
            f"{h['cavitation_s']:.3f} s" if h["cavitation"] else "none",
            "AT RELIEF PRESSURE" if h["above_relief"] else "",
        )
    Console().print(t)


def main(argv: list[str] | None = None) -> None:
    """Entry point of the ``heavecomp`` console script."""
    from heavecomp.errors import HeavecompError

    cmd = typer.main.get_command(app)
    try:
        rc = cmd.main(args=argv, prog_name="heavecomp", standalone_mode=False)
    except typer.Abort:
        print("heavecomp: interrupted", file=sys.stderr)
        sys.exit(130)
    except _CLICK_ERRORS as e:
        message = e.format_message()  # type: ignore[attr-defined]  # both usage-error classes have it
        if type(e).__name__ == "NoArgsIsHelpError":
            print(message)
            sys.exit(0)
        print(f"heavecomp: error: {message}{_help_hint(e)}", file=sys.stderr)
        sys.exit(getattr(e, "exit_code", 2))
    except HeavecompError as e:
        print(f"heavecomp: error: {_option_names(e)}", file=sys.stderr)
        sys.exit(1)
    except OSError as e:
        print(f"heavecomp: error: {e.filename or ''}: {e.strerror}", file=sys.stderr)
        sys.exit(1)
    except KeyboardInterrupt:
        print("heavecomp: interrupted", file=sys.stderr)
        sys.exit(130)
    sys.exit(rc if isinstance(rc, int) else 0)


# usage errors: typer ≥ 0.20 carries its own click (typer.TyperException); older typer uses click's
_CLICK_ERRORS: tuple[type[Exception], ...] = tuple(
    c for c in (getattr(typer, "TyperException", None), _click_exception()) if c is not None
)


def _help_hint(e: Exception) -> str:
    ctx = getattr(e, "ctx", None)
    name = getattr(getattr(ctx, "command", None), "name", None)
    return f" (see 'heavecomp {name} --help')" if name and name != "heavecomp" else ""


if __name__ == "__main__":
    main()
