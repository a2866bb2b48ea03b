"""The Python API: build a scenario from keyword options, run it in Rust, get a :class:`RunResult`.

Defaults, units and bounds are defined once, in the Rust configuration structs; this module only
assembles the dict that Rust reads (missing fields take the Rust defaults) and never duplicates a
default. ``scenario(**options)`` returns that dict; ``run(**options)`` runs it;
``run_scenario(d)`` runs a dict you built (or loaded from TOML/JSON) yourself;
``reference_series(**options)`` returns the set-point a reference produces (what
``heavecomp scenario export`` writes).
"""

from __future__ import annotations

import copy
import json
from pathlib import Path
from typing import Any

import numpy as np

from heavecomp import _core
from heavecomp.errors import ConfigError, DataError
from heavecomp.identify import identify_plant_model
from heavecomp.io import heave_file_window, longest_gap, read_heave, read_rao
from heavecomp.ioutil import check_nesting
from heavecomp.motion import LOG_SUFFIXES, read_record
from heavecomp.results import RunResult
from heavecomp.tuned import PROFILES, read_tuned

CONTROLLERS = ("mpc", "pid", "best")
DEFAULT_CONTROLLER: str = _core.resolve_scenario({})["controller"]["kind"]
PLANTS = ("identified", "hydraulic")
PREVIEWS = ("exact", "hold", *_core.PREDICT_METHODS)  # after "hold": predicted by that method
CASES = ("benchmark", "a", "b", "c")
SPECTRA = {"jonswap": "jonswap", "pm": "pierson_moskowitz", "pierson-moskowitz": "pierson_moskowitz"}

# reference kind → the options it takes
REFERENCE_OPTIONS: dict[str, tuple[str, ...]] = {
    "sine": ("freq_hz", "amplitude_rev"),
    "step": ("amplitude_rev", "step_at_s"),
    "heave-file": ("heave_file", "fill_gaps"),
    "case": ("case", "noise"),
    "sea": (
        "hs_m",
        "tp_s",
        "gamma",
        "spectrum",
        "seed",
        "rao",
        "lever_arm_m",
        "speed_mps",
        "heading_deg",
        "components",
    ),
    "voltage-ramp": (),
}
REFERENCES = tuple(REFERENCE_OPTIONS)
MPC_OPTIONS = ("np", "nc", "q", "r", "p", "weighting", "integral")
#: where the MPC's R acts (the Rust ``Weighting``): eq. 4.1 as written (on Δu); on u ×¼, the reading
#: the thesis's tables fit and heavecomp reproduces them with; or ×¼ on Δu from a previous input of 0
#: every step, the same cost at Nc = 1
WEIGHTINGS = ("as_written", "thesis_tables", "reset_memory")


def scenario(
    base: dict[str, Any] | None = None,
    *,
    controller: str | None = None,
    plant: str | None = None,
    reference: str | None = None,
    duration_s: float | None = None,
    score_from_s: float | None = None,
    score_to_s: float | None = None,
    dt_s: float | None = None,
    command_delay_s: float | None = None,
    pay_out_mps: list[tuple[float, float]] | None = None,
    seabed_depth_m: float | None = None,
    motion: dict[str, Any] | None = None,
    drum: dict[str, Any] | None = None,
    safety: dict[str, Any] | None = None,
    preview: str | None = None,
    load_nm: float | None = None,
    cbv: bool | None = None,
    cable_length_m: float | None = None,
    tuned: dict[str, Any] | str | Path | None = None,
    overrides: dict[str, Any] | None = None,
    **options: Any,
) -> dict[str, Any]:
    """Builds a scenario dict (the layout of the Rust ``Scenario``) from options.

    ``overrides`` sets any field by its dotted path, last: ``{"controller.np": 9,
    "plant.valve.deadband_low_v": 5.3}``; Rust validates them as it does a scenario file (an
    unknown or misspelt path is a :class:`ConfigError` naming it).

    ``base`` (e.g. a dict loaded from a TOML scenario file) is copied and the given options override
    it. MPC weights and horizons (``np``, ``nc``, ``q``, ``r``, ``p``, ``weighting``) apply to the MPC only:
    ``weighting="thesis_tables"`` puts R on the input u (×¼) instead of its rate Δu, the reading of
    eq. 4.1 the thesis's tables fit; ``"reset_memory"`` keeps R (×¼) on Δu but takes the previous
    input as 0 at every step, the same cost at Nc = 1 (:data:`WEIGHTINGS`). The
    reference options depend on the kind (``REFERENCE_OPTIONS``): ``sine`` takes ``freq_hz`` and
    ``amplitude_rev``; ``heave-file`` takes ``heave_file`` (CSV/Parquet) and ``fill_gaps``; ``case``
    takes ``case`` (benchmark, a, b, c) and ``noise``; ``sea`` takes ``hs_m``, ``tp_s``, ``gamma`` (a
    number or ``"dnv"``), ``spectrum`` (jonswap, pm), ``seed``, ``rao`` (a CSV/Parquet file or a
    dict), ``lever_arm_m`` (x, y, z), ``speed_mps``, ``heading_deg``, ``components``.

    ``load_nm`` (a constant torque on the drum, thesis §5.5.1: 1800), ``cable_length_m`` (the
    payload on that length of elastic cable instead) and ``cbv`` (fit the counter-balance valve)
    apply to the hydraulic plant. ``motion`` is the motion sensor the controller reads (fields of the
    Rust ``MotionSensor``; the given ones override the base's): ``resolution_m`` rounds the heave as a
    real sensor's messages do (TSS1: 0.01), ``rate_hz`` a sensor faster than the loop, and
    ``smoothing_samples`` the runtime's smoothing of it, ``latency_s`` the age of its newest sample,
    ``heave_filter_period_s`` the corner of its high-pass heave filter, and ``profile="realistic"``
    a sensor as vendors specify one for the fields not given;
    the scores against the true heave are ``true_metrics``. ``command_delay_s`` is the time a command
    takes to reach the valve. ``pay_out_mps`` is the operator's command superposed on the
    compensation: ``[(time_s, speed_mps), ...]`` steps of line speed (+ pays out), which the
    controller tracks and previews held (the Rust ``OperatorCommand``). ``seabed_depth_m`` puts the
    seabed that far below where the payload on a cable hung at the start: the run reports the
    payload's ``touchdown`` (its first contact), and the seabed holds it from then on. ``drum`` winds the line onto
    the drum in layers (fields of the Rust ``DrumConfig``: ``layers``, ``width_m``,
    ``wire_diameter_mm``, ``first_layer_diameter_m``, ``paid_out_m``, ``fixed_radius``; the given
    ones override the base's): the set-point follows the layer's radius and ``error_std_m`` is in
    metres of line through it. ``safety`` guards the line (fields of the Rust ``SafetyConfig``:
    ``overload_n`` and ``render_mps`` render above a tension, ``slack_n`` reports a slack wire,
    ``min_line_m``/``max_line_m`` are the drum's end limits on the whole set-point). ``tuned``
    (``controller="best"`` only) replaces the default recorded tuned values: a recorded profile's
    name (``"noisy-sensor"``, :data:`heavecomp.tuned.PROFILES`), a file ``heavecomp tune`` wrote, or
    a dict of values.
    """
    if base:
        check_nesting(base, "scenario")
    s: dict[str, Any] = copy.deepcopy(base) if base else {}
    mpc = {k: options.pop(k) for k in MPC_OPTIONS if k in options}
    ref_opts = {k: v for k, v in options.items() if v is not None}
    known = {o for opts in REFERENCE_OPTIONS.values() for o in opts}
    unknown = set(options) - known
    if unknown:
        raise ConfigError(f"unknown option(s): {', '.join(sorted(unknown))}")
    if controller is not None:
        _choice("controller", controller, CONTROLLERS)
        prev = s.get("controller", {})
        s["controller"] = prev if prev.get("kind") == controller else {"kind": controller}
    ctrl = s.setdefault("controller", {})
    kind = ctrl.setdefault("kind", DEFAULT_CONTROLLER)
    if tuned is not None:
        if kind != "best":
            raise ConfigError("tuned values (--tuned) apply to controller best only")
        ctrl.update(_tuned_fields(tuned))
    mpc_set = {k: v for k, v in mpc.items() if v is not None}
    if mpc_set:
        if "weighting" in mpc_set:
            _choice("weighting", mpc_set["weighting"], WEIGHTINGS)
        if kind not in ("mpc", "best") or (kind == "best" and {"p", "weighting"} & set(mpc_set)):
            raise ConfigError(f"options {', '.join(sorted(mpc_set))} apply to the MPC only (controller is {kind})")
        integral = mpc_set.pop("integral", None)
        if integral is not None and integral is not False:
            # True: the §5.5.1 parallel integral with its defaults; a number: its gain Ki [V/(rev·s)]
            ki = None if integral is True else _num("integral", integral)
            if kind == "best":
                if ki is not None:
                    ctrl["ki_v_per_rev_s"] = ki
            else:
                ctrl["integral"] = {} if ki is None else {"ki_v_per_rev_s": ki}
        ctrl.update(mpc_set)
    if plant is not None:
        _choice("plant", plant, PLANTS)
        prev = s.get("plant", {})
        s["plant"] = prev if prev.get("kind") == plant else {"kind": plant}
    if load_nm is not None or cbv is not None or cable_length_m is not None:
        pl = s.get("plant", {})
        if pl.get("kind") != "hydraulic":
            raise ConfigError(
                "load_nm, cable_length_m and cbv (--load-nm, --cable-length-m, --cbv) apply to the hydraulic "
                "plant (--plant hydraulic)"
            )
        if load_nm is not None and cable_length_m is not None:
            raise ConfigError("give load_nm (a torque load) or cable_length_m (a payload on a cable), not both")
        if load_nm is not None:
            pl["load"] = {"kind": "torque", "torque_nm": float(load_nm)}
        if cable_length_m is not None:
            pl["load"] = {"kind": "cable", "length_m": float(cable_length_m)}
        if cbv is not None:
            pl.setdefault("cbv", {})["enabled"] = bool(cbv)
    if reference is not None:
        _choice("reference", reference, REFERENCES)
        extra = set(ref_opts) - set(REFERENCE_OPTIONS[reference])
        if extra:
            raise ConfigError(f"option(s) {', '.join(sorted(extra))} do not apply to reference {reference}")
        s["reference"] = _reference(reference, ref_opts, duration_s if duration_s is not None else s.get("duration_s"))
        if reference == "heave-file" and score_from_s is None and score_to_s is None:
            # a file `heavecomp scenario export` wrote carries its reference's scoring window
            declared = heave_file_window(_path("heave_file", ref_opts["heave_file"]))
            if declared is not None:
                s.setdefault("score_from_s", declared[0])
                s.setdefault("score_to_s", declared[1])
    elif ref_opts:
        raise ConfigError(f"option(s) {', '.join(sorted(ref_opts))} need a reference kind")
    for key, val in (
        ("duration_s", duration_s),
        ("score_from_s", score_from_s),
        ("score_to_s", score_to_s),
        ("dt_s", dt_s),
        ("command_delay_s", command_delay_s),
    ):
        if val is not None:
            s[key] = val
    if pay_out_mps is not None:
        s["operator"] = {"pay_out_mps": [list(step) for step in pay_out_mps]}
    if seabed_depth_m is not None:
        s["seabed"] = {"depth_m": seabed_depth_m}
    for table, fields in (("motion", motion), ("drum", drum), ("safety", safety)):
        given = {k: v for k, v in (fields or {}).items() if v is not None}
        if given:
            s[table] = {**(s.get(table) or {}), **given}
    if preview is not None:
        _choice("preview", preview, PREVIEWS)
        s["preview"] = preview if preview in ("exact", "hold") else {"predicted": preview}
    for path, value in (overrides or {}).items():
        _set_path(s, path, value)
    return s


def _set_path(s: dict[str, Any], path: str, value: Any) -> None:
    """Sets ``s[a][b][c] = value`` for ``path`` "a.b.c", making the tables on the way."""
    if not isinstance(path, str) or not all(path.split(".")):
        raise ConfigError(f"override {path!r} is not a dotted path like 'controller.np'")
    *tables, last = path.split(".")
    node = s
    for i, key in enumerate(tables):
        child = node.setdefault(key, {})
        if not isinstance(child, dict):
            raise ConfigError(f"override {path}: {'.'.join(tables[: i + 1])} is a value, not a table")
        node = child
    node[last] = value


def _tuned_fields(tuned: dict[str, Any] | str | Path) -> dict[str, Any]:
    """A best controller's fields for ``tuned``: a recorded profile's name, a file ``heavecomp
    tune`` wrote, or a dict of tuned values (checked in Rust)."""
    if isinstance(tuned, dict):
        return {k: v for k, v in tuned.items()}
    if not isinstance(tuned, str | Path):
        raise ConfigError(f"tuned = {tuned!r} is not a profile name ({', '.join(PROFILES)}), a file or a dict")
    if str(tuned) in PROFILES:
        return {"profile": str(tuned)}
    return dict(read_tuned(tuned))


def best_controller(s: dict[str, Any], tuned: dict[str, Any] | str | Path | None = None) -> dict[str, Any]:
    """The scenario ``s`` with the project's recommended controller, ``{"kind": "best"}``
    (``--controller best``; the recipe is heavecomp_core::best, resolved in Rust): the thesis MPC
    made offset-free by the parallel integral term (§5.5.1), with a Kalman velocity estimate, given
    the plant's own identified model (deadband edges, a gain lookup table per valve side, the
    first-order TF of the steps: thesis ch. 3, ``identify --model-out``), on an elastic cable with
    active damping of the payload from the cable tension, and the values of a tuning profile
    (``tuned``: a recorded profile's name, a file ``heavecomp tune`` wrote or a dict of values;
    default the profile for the load). Fields of ``s``'s best controller stay."""
    s = dict(s)
    prev = s.get("controller", {})
    ctrl = dict(prev) if prev.get("kind") == "best" else {"kind": "best"}
    if tuned is not None:
        ctrl.update(_tuned_fields(tuned))
    s["controller"] = ctrl
    return s


_IDENTIFIED_MODELS: dict[str, dict[str, Any]] = {}


def _identified_model(plant: dict[str, Any]) -> dict[str, Any]:
    """The identified model of a simulated plant whose model Rust has not recorded (parameters
    other than the defaults), identified unloaded as the thesis identified its winch (ch. 3), once
    per plant configuration per process."""
    plant = dict(plant)
    if plant.get("kind") == "hydraulic":
        plant.update(load={"kind": "torque", "torque_nm": 0.0}, cbv={"enabled": False})
    key = json.dumps(plant, sort_keys=True)
    if key not in _IDENTIFIED_MODELS:
        _IDENTIFIED_MODELS[key] = identify_plant_model(plant)
    return _IDENTIFIED_MODELS[key]


def _choice(name: str, value: str, allowed: tuple[str, ...]) -> None:
    if not isinstance(value, str) or value not in allowed:
        raise ConfigError(f"{name} = {value!r} is not one of {', '.join(allowed)}")


def _num(name: str, value: Any, integer: bool = False) -> float | int:
    """``value`` as a number for option ``name`` (a bool, a string or an integral float where an
    integer is wanted are errors naming the option)."""
    ok = isinstance(value, int | float | np.integer | np.floating) and not isinstance(value, bool)
    if integer and ok and float(value) != int(value):
        ok = False
    if not ok:
        kind = "an integer" if integer else "a number"
        raise ConfigError(f"{name} = {value!r} is not {kind}")
    return int(value) if integer else float(value)


def _flag(name: str, value: Any) -> bool:
    if not isinstance(value, bool | np.bool_):
        raise ConfigError(f"{name} = {value!r} is not true or false")
    return bool(value)


def _path(name: str, value: Any) -> str | Path:
    if not isinstance(value, str | Path):
        raise ConfigError(f"{name} = {value!r} is not a file name")
    return value


def _reference(kind: str, o: dict[str, Any], duration_s: float | None = None) -> dict[str, Any]:
    if kind == "sine":
        return {"kind": "sine", **{k: _num(k, o[k]) for k in ("freq_hz", "amplitude_rev") if k in o}}
    if kind == "step":
        ref: dict[str, Any] = {"kind": "step"}
        if "amplitude_rev" in o:
            ref["amplitude_rev"] = _num("amplitude_rev", o["amplitude_rev"])
        if "step_at_s" in o:
            ref["at_s"] = _num("step_at_s", o["step_at_s"])
        return ref
    if kind == "heave-file":
        if "heave_file" not in o:
            raise ConfigError("reference heave-file needs heave_file (a CSV or Parquet file with time_s, heave_m)")
        fill = _flag("fill_gaps", o.get("fill_gaps", False))
        t, h = _heave_record(_path("heave_file", o["heave_file"]), fill, duration_s)
        return {"kind": "heave", "t_s": t.tolist(), "heave_m": h.tolist()}
    if kind == "case":
        if "case" not in o:
            raise ConfigError(f"reference case needs case (one of {', '.join(CASES)})")
        case = o["case"].lower() if isinstance(o["case"], str) else o["case"]
        _choice("case", case, CASES)
        ref = {"kind": "case", "case": case}
        if "noise" in o:
            ref["noise"] = _flag("noise", o["noise"])
        return ref
    if kind == "sea":
        return _sea(o)
    return {"kind": "voltage_ramp"}


def _sea(o: dict[str, Any]) -> dict[str, Any]:
    if "hs_m" not in o or "tp_s" not in o:
        raise ConfigError("reference sea needs hs_m and tp_s")
    spectrum_name = str(o.get("spectrum", "jonswap")).lower()
    if spectrum_name not in SPECTRA:
        raise ConfigError(f"spectrum = {spectrum_name!r} is not one of jonswap, pm")
    spectrum: dict[str, Any] = {
        "kind": SPECTRA[spectrum_name],
        "hs_m": _num("hs_m", o["hs_m"]),
        "tp_s": _num("tp_s", o["tp_s"]),
    }
    if "gamma" in o:
        if spectrum["kind"] != "jonswap":
            raise ConfigError("gamma applies to the JONSWAP spectrum only")
        g = o["gamma"]
        spectrum["gamma"] = "dnv" if str(g).lower() == "dnv" else _num("gamma", g)
    sea: dict[str, Any] = {"kind": "sea", "spectrum": spectrum}
    for key in ("seed", "components"):
        if key in o:
            sea[key] = _num(key, o[key], integer=True)
    for key in ("speed_mps", "heading_deg"):
        if key in o:
            sea[key] = _num(key, o[key])
    if "lever_arm_m" in o:
        if not isinstance(o["lever_arm_m"], list | tuple | np.ndarray):
            raise ConfigError(f"lever_arm_m = {o['lever_arm_m']!r} needs 3 values (x forward, y to port, z up)")
        arm = [_num("lever_arm_m", v) for v in o["lever_arm_m"]]
        if len(arm) != 3:
            raise ConfigError(f"lever_arm_m needs 3 values (x forward, y to port, z up), got {len(arm)}")
        sea["lever_arm_m"] = arm
    if "rao" in o:
        rao = o["rao"]
        sea["rao"] = rao if isinstance(rao, dict) else read_rao(_path("rao", rao))
    return sea


def _heave_record(path, fill_gaps: bool, until_s: float | None = None):
    """A heave file (CSV/Parquet) or a motion-sensor log (.nmea[.gz], .tss1) as (t, heave).
    Rejected log lines and gaps are errors unless `fill_gaps` (then interpolated across)."""
    if not str(path).lower().endswith(LOG_SUFFIXES):
        return read_heave(path, gaps="interpolate" if fill_gaps else "error", until_s=until_s)
    rec = read_record(path)
    if not fill_gaps:
        if rec.rejected:
            raise DataError(f"{path}: rejected lines {rec.rejected}; use fill_gaps (--fill-gaps) to interpolate")
        gap = longest_gap(rec.t_s)
        if gap is not None:
            k, step = gap
            raise DataError(f"{path}: gap of {step:g} s at t = {rec.t_s[k]:g} s; use fill_gaps (--fill-gaps)")
    return rec.t_s, rec.heave_m


def _with_model(s: dict[str, Any]) -> dict[str, Any]:
    """``s``, with a best controller on a simulated plant whose model Rust has not recorded given
    the model identified here (system identification is Python's)."""
    ctrl = s.get("controller") or {}
    if ctrl.get("kind") == "best" and ctrl.get("model") is None:
        plant = s.get("plant") or {"kind": "identified"}
        if _core.recorded_model(plant) is None:
            return {**s, "controller": {**ctrl, "model": _identified_model(plant)}}
    return s


def resolved_scenario(s: dict[str, Any]) -> dict[str, Any]:
    """The scenario with every rule applied and every default filled in, as it runs (Rust's
    ``Scenario::resolve``)."""
    return _core.resolve_scenario(_with_model(s))


def run_scenario(s: dict[str, Any]) -> RunResult:
    """Runs a scenario dict in Rust (resolved there once; GIL released) and wraps the result."""
    out = _core.run_scenario(_with_model(s))
    return RunResult._from_core(out, out["scenario"])


def run(base: dict[str, Any] | None = None, **options: Any) -> RunResult:
    """Builds a scenario with :func:`scenario` and runs it.

    >>> r = run(controller="pid", reference="sine", freq_hz=0.1, amplitude_rev=2, duration_s=20, score_from_s=2)
    >>> r.metrics.n_scored
    361
    """
    return run_scenario(scenario(base, **options))


def reference_series(
    base: dict[str, Any] | None = None, *, ts_s: float = 0.05, duration_s: float | None = None, **options: Any
) -> dict[str, Any]:
    """The set-point a reference produces: ``time_s``, ``heave_m`` and ``reference_rev`` arrays at
    ``ts_s`` over the duration (default: the reference's own length, else 20 s), and
    ``score_window_s``, the (from, to) span [s] a run of it is scored over."""
    s = scenario(base, **options)
    if "reference" not in s:
        raise ConfigError("reference_series needs a reference")
    duration = duration_s if duration_s is not None else s.get("duration_s")
    out: dict[str, Any] = _core.reference_series(s["reference"], ts_s, duration)
    resolved = _core.resolve_scenario({"reference": s["reference"], "duration_s": duration})
    out["score_window_s"] = (resolved["score_from_s"], resolved["score_to_s"])
    return out
