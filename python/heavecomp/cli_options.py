"""The scenario options of the command line, in one table: option → :func:`heavecomp.scenario`
keyword → help, with the Rust field an error names. ``run``, ``rt-config`` and ``scenario export``
take their options from it (:func:`scenario_options`), so they cannot drift apart, and every
``[default: …]`` in their help is read from Rust's resolved scenario (``Scenario::resolve``), never
written here.
"""

from __future__ import annotations

import inspect
import typing
from collections.abc import Callable
from dataclasses import dataclass
from enum import Enum
from functools import cache
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer

from heavecomp import _core
from heavecomp.api import CASES, CONTROLLERS, PLANTS, PREVIEWS, REFERENCES, WEIGHTINGS


def _choices(name: str, values: tuple[str, ...]) -> Any:
    """A str-valued Enum whose members are `values`, made at import (they are the Rust core's names)."""
    return Enum(name, {v: v for v in values}, type=str)


Controller = _choices("Controller", CONTROLLERS)
if TYPE_CHECKING:  # an annotation of the CLI's; statically a str Enum, its members are PLANTS

    class PlantName(str, Enum): ...

else:
    PlantName = _choices("PlantName", PLANTS)
Reference = _choices("Reference", REFERENCES)
Case = _choices("Case", CASES)
SpectrumName = _choices("SpectrumName", ("jonswap", "pm"))
Preview = _choices("Preview", PREVIEWS)
Weighting = _choices("Weighting", WEIGHTINGS)
SensorProfile = _choices("SensorProfile", ("realistic",))

# the scenarios whose resolved values are the defaults the help shows
_PROBES: dict[str, dict[str, Any]] = {
    "default": {},
    "step": {"reference": {"kind": "step"}},
    "hydraulic": {"plant": {"kind": "hydraulic"}},
}


@dataclass(frozen=True)
class Opt:
    """One scenario option."""

    name: str  # the command's parameter name
    flag: str  # "--np", or "--cbv/--no-cbv"
    type: Any  # the value's type (an Enum for choices)
    help: str
    group: str  # "reference" (only with a reference kind), "scenario", or "file"
    api: str  # the heavecomp.scenario() keyword, "motion.<field>" / "drum.<field>" for a table's field
    fields: tuple[str, ...] = ()  # the Rust field paths an error about it names
    default: tuple[str, str] | None = None  # (probe, path) of the resolved value shown as its default
    flag_only: bool = False  # a switch: --fill-gaps

    def annotation(self) -> Any:
        help_text = self.help
        if self.default is not None:
            help_text += f" [default: {_format(resolved_default(*self.default))}]"
        option = typer.Option(self.flag, help=help_text)
        if self.flag_only:
            return Annotated[bool, option]
        return Annotated[self.type | None, option]


@cache
def _probe(name: str) -> dict[str, Any]:
    return _core.resolve_scenario(_PROBES[name])


def resolved_default(probe: str, path: str) -> Any:
    """The value at ``path`` (dotted) of Rust's resolved ``probe`` scenario."""
    node: Any = _probe(probe)
    for key in path.split("."):
        node = node[key]
    return node


def _format(v: Any) -> str:
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, float) and v.is_integer():
        return str(int(v))
    return str(v)


def _opt(name: str, flag: str, type_: Any, help_: str, group: str, api: str | None = None, **kw: Any) -> Opt:
    return Opt(name, flag, type_, help_, group, api or name, **kw)


OPTIONS: tuple[Opt, ...] = (
    # the controller and the plant
    _opt(
        "controller",
        "--controller",
        Controller,
        "Controller: the thesis MPC or PID, or best (the MPC with the "
        "plant's identified model, an integral term and tuned values).",
        "scenario",
        default=("default", "controller.kind"),
    ),
    _opt("plant", "--plant", PlantName, "Plant model.", "scenario", default=("default", "plant.kind")),
    _opt(
        "np_",
        "--np",
        int,
        "MPC prediction horizon [samples].",
        "scenario",
        "np",
        fields=("mpc.np", "controller.np"),
        default=("default", "controller.np"),
    ),
    _opt(
        "nc",
        "--nc",
        int,
        "MPC control horizon [samples].",
        "scenario",
        fields=("mpc.nc", "controller.nc"),
        default=("default", "controller.nc"),
    ),
    _opt(
        "q",
        "--q",
        float,
        "MPC tracking weight Q.",
        "scenario",
        fields=("mpc.q", "controller.q"),
        default=("default", "controller.q"),
    ),
    _opt(
        "r",
        "--r",
        float,
        "MPC input-rate weight R.",
        "scenario",
        fields=("mpc.r", "controller.r"),
        default=("default", "controller.r"),
    ),
    _opt(
        "weighting",
        "--mpc-weighting",
        Weighting,
        "Where the MPC's R acts: as_written (eq. 4.1, on the input's rate), thesis_tables (on the input, "
        "×¼: the reading the thesis's tables fit, which heavecomp reproduces them with) or reset_memory "
        "(×¼ on the rate from a previous input of 0 at every step: thesis_tables's cost at Nc = 1).",
        "scenario",
        fields=("mpc.weighting", "controller.weighting"),
        default=("default", "controller.weighting"),
    ),
    _opt(
        "integral",
        "--integral",
        float,
        "Add the thesis's parallel integral term to the MPC (§5.5.1), with this gain [V/(rev·s)].",
        "scenario",
        fields=("mpc.integral.ki_v_per_rev_s", "controller.ki_v_per_rev_s"),
    ),
    _opt(
        "preview",
        "--preview",
        Preview,
        "MPC set-point preview: exact, hold (none), or predicted by a heave predictor.",
        "scenario",
        default=("default", "preview"),
    ),
    _opt(
        "tuned",
        "--tuned",
        str,
        "--controller best: a recorded tuning profile (default; noisy-sensor: for a "
        "motion sensor with ±0.05 m noise; cable, short-cable) or a file from `heavecomp tune --out`. "
        "[default: default, or on a cable the profile for its length]",
        "scenario",
    ),
    _opt(
        "model",
        "--model",
        Path,
        "An identified model (from `heavecomp identify --model-out`): its deadband, gain table and MPC model.",
        "file",
    ),
    _opt(
        "load_nm",
        "--load-nm",
        float,
        "Hydraulic plant: constant load torque on the drum [N·m] (thesis §5.5.1: 1800).",
        "scenario",
        fields=("plant.load.torque_nm",),
        default=("hydraulic", "plant.load.torque_nm"),
    ),
    _opt(
        "cbv",
        "--cbv/--no-cbv",
        bool,
        "Hydraulic plant: fit the counter-balance valve.",
        "scenario",
        default=("hydraulic", "plant.cbv.enabled"),
    ),
    _opt(
        "cable_length_m",
        "--cable-length-m",
        float,
        "Hydraulic plant: hang the payload on this length of "
        "elastic cable [m] instead of a torque load (reports the payload's motion; best damps it).",
        "scenario",
        fields=("plant.load.length_m",),
    ),
    # timing and scoring
    _opt(
        "duration_s",
        "--duration-s",
        float,
        "Run length [s]. [default: the reference's own length, else 20]",
        "scenario",
        fields=("duration_s",),
    ),
    _opt(
        "score_from_s",
        "--score-from-s",
        float,
        "Start of the scoring window [s]. [default: the case's, else 0]",
        "scenario",
        fields=("score_from_s",),
    ),
    _opt(
        "score_to_s",
        "--score-to-s",
        float,
        "End of the scoring window [s]. [default: the case's, else the end]",
        "scenario",
        fields=("score_to_s",),
    ),
    _opt(
        "dt_s",
        "--dt-s",
        float,
        "Plant integration step [s].",
        "scenario",
        fields=("dt_s",),
        default=("default", "dt_s"),
    ),
    _opt(
        "command_delay_s",
        "--command-delay-s",
        float,
        "How long a command takes to reach the valve [s] (I/O latency).",
        "scenario",
        fields=("command_delay_s",),
        default=("default", "command_delay_s"),
    ),
    _opt(
        "pay_out_mps",
        "--pay-out-mps",
        str,
        "The operator's command on top of the compensation: TIME:SPEED steps [s:m/s of line, + pays out], "
        "comma-separated, e.g. 20:0.2,80:0 (lower at 0.2 m/s from 20 s, stop at 80 s).",
        "scenario",
        fields=("operator.pay_out_mps",),
    ),
    _opt(
        "seabed_depth_m",
        "--seabed-depth-m",
        float,
        "Land the payload on a seabed this far below where it hung at the start [m] (a payload on a cable): "
        "the run reports its touchdown speed, and the seabed holds it from then on.",
        "scenario",
        fields=("seabed.depth_m", "seabed"),
    ),
    # the motion sensor
    _opt(
        "motion_profile",
        "--motion-profile",
        SensorProfile,
        "A motion sensor as vendors specify one, for the motion options not given: realistic = a heave filter, "
        "whole centimetres, a fast rate, a few ms late (docs/scenarios.md); scored against the true heave too.",
        "scenario",
        "motion.profile",
        fields=("motion.profile",),
    ),
    _opt(
        "heave_filter_period_s",
        "--heave-filter-period-s",
        float,
        "The motion sensor's heave filter: a second-order high-pass of this corner period [s] (long periods "
        "come back attenuated and early).",
        "scenario",
        "motion.heave_filter_period_s",
        fields=("motion.heave_filter_period_s",),
    ),
    _opt(
        "motion_resolution_m",
        "--motion-resolution-m",
        float,
        "The motion sensor's heave resolution [m]: the "
        "controller sees the heave rounded to it (TSS1: 0.01); scored against the true heave too.",
        "scenario",
        "motion.resolution_m",
        fields=("motion.resolution_m",),
    ),
    _opt(
        "motion_rate_hz",
        "--motion-rate-hz",
        float,
        "The motion sensor's rate [Hz], a multiple of the controller's. [default: the controller's]",
        "scenario",
        "motion.rate_hz",
        fields=("motion.rate_hz",),
    ),
    _opt(
        "motion_smoothing",
        "--motion-smoothing",
        int,
        "Smooth the sensor's heave over its last N samples, as heavecomp-rt's motion.smoothing_samples.",
        "scenario",
        "motion.smoothing_samples",
        fields=("motion.smoothing_samples",),
        default=("default", "motion.smoothing_samples"),
    ),
    _opt(
        "motion_latency_s",
        "--motion-latency-s",
        float,
        "How old the sensor's newest sample is at the controller's instant [s].",
        "scenario",
        "motion.latency_s",
        fields=("motion.latency_s",),
        default=("default", "motion.latency_s"),
    ),
    # the line guard
    *(
        _opt(name, flag, float, text, "scenario", f"safety.{name}", fields=(f"safety.{name}",))
        for name, flag, text in (
            ("overload_n", "--overload-n", "Render (pay out) while the cable tension is above this [N]."),
            ("render_mps", "--render-mps", "The rendering speed [m/s of line]."),
            ("slack_n", "--slack-n", "Report the wire slack below this tension [N]."),
            (
                "min_line_m",
                "--min-line-m",
                "The drum's end limit hauling in [m from the start, <= 0], the compensation in it.",
            ),
            (
                "max_line_m",
                "--max-line-m",
                "The drum's end limit paying out [m from the start, >= 0], the compensation in it.",
            ),
            (
                "slow_down_m",
                "--slow-down-m",
                "The set-point eases towards an end limit within this [m] (0: a hard stop).",
            ),
        )
    ),
    # the drum's layers
    *(
        _opt(name, flag, kind, text, "scenario", f"drum.{field}", fields=(f"drum.{field}",))
        for name, flag, kind, text, field in (
            (
                "drum_layers",
                "--drum-layers",
                int,
                "Wind the line onto the drum in this many layers: the set-point follows the radius of the layer "
                "the wire is on, and the error is scored in metres through it. [default: the testbed's single layer]",
                "layers",
            ),
            ("drum_width_m", "--drum-width-m", float, "The layered drum's width between flanges [m].", "width_m"),
            ("wire_diameter_mm", "--wire-diameter-mm", float, "The wire's diameter [mm].", "wire_diameter_mm"),
            (
                "drum_paid_out_m",
                "--drum-paid-out-m",
                float,
                "Line already off the layered drum at the start [m] (0: a full drum).",
                "paid_out_m",
            ),
        )
    ),
    # the reference
    _opt(
        "reference",
        "--reference",
        Reference,
        "Set-point: sine, step, a heave record, a thesis test case, a sea state, or an open-loop 3-9-3 V ramp.",
        "kind",
        default=("default", "reference.kind"),
    ),
    _opt(
        "freq_hz",
        "--freq-hz",
        float,
        "Sine frequency [Hz].",
        "reference",
        fields=("reference.freq_hz",),
        default=("default", "reference.freq_hz"),
    ),
    _opt(
        "amplitude_rev",
        "--amplitude-rev",
        float,
        "Sine or step amplitude [motor rev]. [default: "
        f"{_format(resolved_default('default', 'reference.amplitude_rev'))} for a sine, "
        f"{_format(resolved_default('step', 'reference.amplitude_rev'))} for a step]",
        "reference",
        fields=("reference.amplitude_rev",),
    ),
    _opt(
        "step_at_s",
        "--step-at-s",
        float,
        "Step time [s].",
        "reference",
        fields=("reference.at_s",),
        default=("step", "reference.at_s"),
    ),
    _opt(
        "heave_file",
        "--heave-file",
        Path,
        "CSV/Parquet with time_s, heave_m (positive up), or a motion log (.nmea[.gz]: $PSXN,23).",
        "reference",
    ),
    _opt(
        "fill_gaps",
        "--fill-gaps",
        bool,
        "Interpolate across missing samples and gaps in --heave-file.",
        "reference",
        flag_only=True,
    ),
    _opt("case", "--case", Case, "Thesis test case (with --reference case).", "reference"),
    _opt("noise", "--noise", bool, "The noisy variant of the case (20 Hz, 0.05 m peak).", "reference", flag_only=True),
    _opt(
        "hs_m",
        "--hs-m",
        float,
        "Significant wave height Hs [m] (with --reference sea).",
        "reference",
        fields=("reference.spectrum.hs_m", "reference.hs_m"),
    ),
    _opt(
        "tp_s",
        "--tp-s",
        float,
        "Peak period Tp [s].",
        "reference",
        fields=("reference.spectrum.tp_s", "reference.tp_s"),
    ),
    _opt(
        "gamma",
        "--gamma",
        str,
        "JONSWAP peak enhancement, or 'dnv'. [default: 3.3]",
        "reference",
        fields=("reference.spectrum.gamma", "reference.gamma"),
    ),
    _opt("spectrum", "--spectrum", SpectrumName, "Wave spectrum. [default: jonswap]", "reference"),
    _opt(
        "seed",
        "--seed",
        int,
        "Seed of the sea state's random phases. [default: 0]",
        "reference",
        fields=("reference.seed",),
    ),
    _opt(
        "rao", "--rao", Path, "Heave RAO table: freq_hz, amplitude, phase_deg.", "reference", fields=("reference.rao",)
    ),
    _opt(
        "lever_arm_m",
        "--lever-arm-m",
        str,
        "Winch position X,Y,Z [m] (forward, port, up) from the heave point.",
        "reference",
        fields=("reference.lever_arm_m",),
    ),
    _opt(
        "speed_mps",
        "--speed-mps",
        float,
        "Forward speed [m/s] (encounter frequency). [default: 0]",
        "reference",
        fields=("reference.speed_mps",),
    ),
    _opt(
        "heading_deg",
        "--heading-deg",
        float,
        "Wave heading [deg], 180 = head seas. [default: 180]",
        "reference",
        fields=("reference.heading_deg",),
    ),
    _opt("scenario_file", "--scenario", Path, "Scenario file (TOML or JSON); the options given override it.", "file"),
)
BY_NAME = {o.name: o for o in OPTIONS}
REFERENCE_OPTIONS = tuple(o.name for o in OPTIONS if o.group == "reference")

# the Rust field → the option that sets it, so that an error names what the user typed
FIELD_TO_OPTION: dict[str, str] = {f: o.flag for o in OPTIONS for f in o.fields}


def scenario_options(*names: str, exclude: tuple[str, ...] = ()) -> Callable[[Callable], Callable]:
    """Adds the table's options (all, or those named) to a command taking ``**options``."""
    chosen = [o for o in OPTIONS if (not names or o.name in names) and o.name not in exclude]

    def add(f: Callable) -> Callable:
        sig = inspect.signature(f)
        hints = typing.get_type_hints(f, include_extras=True)  # the command's own, evaluated
        own = [
            p.replace(annotation=hints.get(p.name, p.annotation))
            for p in sig.parameters.values()
            if p.kind is not inspect.Parameter.VAR_KEYWORD
        ]
        extra = [
            inspect.Parameter(
                o.name,
                inspect.Parameter.KEYWORD_ONLY,
                default=False if o.flag_only else None,
                annotation=o.annotation(),
            )
            for o in chosen
        ]
        f.__signature__ = sig.replace(parameters=[*own, *extra])  # type: ignore[attr-defined]  # typer reads it
        return f

    return add


def reference_options(given: dict[str, Any], base: dict[str, Any]) -> tuple[str | None, dict[str, Any]]:
    """The reference kind and its :func:`heavecomp.scenario` options from the command's (None and
    False: not given). Options of a sine without ``--reference`` make it a sine."""
    ref = given.get("reference")
    ref = ref.value if isinstance(ref, Enum) else ref
    opts = {}
    for name in REFERENCE_OPTIONS:
        v = given.get(name)
        if v is None or v is False:
            continue
        opts[name] = v.value if isinstance(v, Enum) else v
    if "lever_arm_m" in opts:
        try:
            opts["lever_arm_m"] = [float(v) for v in opts["lever_arm_m"].split(",")]
        except ValueError:
            raise typer.BadParameter(f"--lever-arm-m {opts['lever_arm_m']!r}: expected three numbers X,Y,Z") from None
    if ref is None and opts and "reference" not in base:
        if set(opts) <= {"freq_hz", "amplitude_rev"}:
            ref = "sine"
        else:
            raise typer.BadParameter(f"{', '.join(BY_NAME[k].flag for k in opts)} need --reference")
    needs = {"heave-file": ("heave_file",), "case": ("case",), "sea": ("hs_m", "tp_s")}
    missing = [BY_NAME[k].flag for k in needs.get(ref or "", ()) if k not in opts]
    if missing:
        raise typer.BadParameter(f"--reference {ref} needs {' and '.join(missing)}")
    return ref, opts


def _steps(flag: str, text: str) -> list[tuple[float, float]]:
    """``"20:0.2,80:0"`` → ``[(20.0, 0.2), (80.0, 0.0)]``."""
    try:
        return [(float(t), float(v)) for t, v in (step.split(":") for step in text.split(","))]
    except ValueError:
        raise typer.BadParameter(f"{flag} {text!r}: expected TIME:SPEED steps, e.g. 20:0.2,80:0") from None


def scenario_keywords(given: dict[str, Any]) -> dict[str, Any]:
    """The :func:`heavecomp.scenario` keywords of the command's non-reference options."""
    out: dict[str, Any] = {}
    tables: dict[str, dict[str, Any]] = {}
    for o in OPTIONS:
        if o.group != "scenario" or given.get(o.name) is None:
            continue
        v = given[o.name]
        v = v.value if isinstance(v, Enum) else v
        if o.name == "pay_out_mps":
            v = _steps(o.flag, v)
        table, dot, field = o.api.partition(".")
        if dot:
            tables.setdefault(table, {})[field] = v
        else:
            out[o.api] = v
    return {**out, **tables}
