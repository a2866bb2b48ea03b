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
import math
from pathlib import Path
from typing import Any

import numpy as np

from heavecomp import _core
from heavecomp.errors import ConfigError, DataError
from heavecomp.io import read_heave, read_rao
from heavecomp.results import RunResult

CONTROLLERS = ("mpc", "pid", "best")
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
MPC_OPTIONS = ("np", "nc", "q", "r", "p", "integral")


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
    motion: dict[str, Any] | None = None,
    preview: str | None = None,
    load_nm: float | None = None,
    cbv: bool | None = None,
    cable_length_m: float | None = None,
    tuned: dict[str, Any] | str | Path | None = None,
    **options: Any,
) -> dict[str, Any]:
    """Builds a scenario dict (the layout of the Rust ``Scenario``) from options.

    ``base`` (e.g. a dict loaded from a TOML scenario file) is copied and the given options override
    it. MPC weights and horizons (``np``, ``nc``, ``q``, ``r``, ``p``) apply to the MPC only. The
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
    ``smoothing_samples`` the runtime's smoothing of it, ``latency_s`` the age of its newest sample;
    the scores against the true heave are ``true_metrics``. ``command_delay_s`` is the time a command
    takes to reach the valve. ``tuned`` (``controller="best"`` only) replaces
    the default recorded tuned values: a recorded profile's name (``"noisy-sensor"``,
    :data:`heavecomp.tune.PROFILES`), a file ``heavecomp tune`` wrote, or a dict of values.
    """
    s: dict[str, Any] = copy.deepcopy(base) if base else {}
    mpc = {k: options.pop(k) for k in MPC_OPTIONS if k in options}
    ref_opts = {k: v for k, v in options.items() if v is not None}
    known = {o for opts in REFERENCE_OPTIONS.values() for o in opts}
    unknown = set(options) - known
    if unknown:
        raise ConfigError(f"unknown option(s): {', '.join(sorted(unknown))}")
    best = controller == "best"
    if controller is not None:
        _choice("controller", controller, CONTROLLERS)
        kind = "mpc" if best else controller
        prev = s.get("controller", {})
        s["controller"] = prev if prev.get("kind") == kind and not best else {"kind": kind}
    mpc_set = {k: v for k, v in mpc.items() if v is not None}
    if mpc_set:
        ctrl = s.setdefault("controller", {"kind": "mpc"})
        if ctrl.get("kind", "mpc") != "mpc":
            raise ConfigError(
                f"options {', '.join(sorted(mpc_set))} apply to the MPC only (controller is {ctrl['kind']})"
            )
        ctrl.setdefault("kind", "mpc")
        integral = mpc_set.pop("integral", None)
        if integral is not None and integral is not False:
            # True: the §5.5.1 parallel integral with its defaults; a number: its gain Ki [V/(rev·s)]
            ctrl["integral"] = {} if integral is True else {"ki_v_per_rev_s": float(integral)}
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
    if tuned is not None and not best:
        raise ConfigError("tuned values (--tuned) apply to controller best only")
    if best:
        s = best_controller(s, tuned=tuned)
    if reference is not None:
        _choice("reference", reference, REFERENCES)
        extra = set(ref_opts) - set(REFERENCE_OPTIONS[reference])
        if extra:
            raise ConfigError(f"option(s) {', '.join(sorted(extra))} do not apply to reference {reference}")
        s["reference"] = _reference(reference, ref_opts)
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
    given_motion = {k: v for k, v in (motion or {}).items() if v is not None}
    if given_motion:
        s["motion"] = {**s.get("motion", {}), **given_motion}
    if preview is not None:
        _choice("preview", preview, PREVIEWS)
        s["preview"] = preview if preview in ("exact", "hold") else {"predicted": preview}
    return s


_BEST_MODELS: dict[str, dict[str, Any]] = {}


def best_controller(
    s: dict[str, Any], model: dict[str, Any] | None = None, tuned: dict[str, Any] | str | Path | None = None
) -> dict[str, Any]:
    """The project's recommended controller on the scenario's plant (``--controller best``): the
    thesis MPC made offset-free by the parallel integral term (§5.5.1), with a Kalman velocity
    estimate (instead of the open-loop model's), and given the plant's own identified model —
    deadband edges, a gain lookup table per valve side, and the first-order TF of the steps (thesis
    ch. 3, ``identify --model-out``) — on an elastic cable with active damping of the payload from
    the cable tension (``scenario["payload"]``, unless the scenario sets it) and the values tuned
    for a short or a long cable (:func:`cable_profile`) — with the values ``heavecomp tune`` found
    (``tuned``: a dict as :func:`heavecomp.tune.read_tuned` returns, a recorded profile's name or a
    file; default the recorded ``heavecomp/best_tuned.toml``). Without ``model`` it is identified on
    the simulated plant, unloaded (once per plant configuration per process); on a real winch pass
    the model file identified from its records. The preview is the scenario's (the project's best predictor is
    ``{"predicted": "ar-adaptive"}``)."""
    import json

    from heavecomp import identify as ident
    from heavecomp import tune

    s = dict(s)
    ctrl = {k: v for k, v in s.get("controller", {}).items() if k not in ("kind", "model")}
    s["controller"] = {
        **ctrl,
        "kind": "mpc",
        "integral": ctrl.get("integral") or {},
        "velocity_estimate": ctrl.get("velocity_estimate") or _best_velocity_estimate(s.get("plant", {})),
    }
    if model is None:
        plant = dict(s.get("plant", {"kind": "identified"}))
        if plant.get("kind") == "hydraulic":
            # identified unloaded, as the thesis identified its winch (ch. 3)
            plant.update(load={"kind": "torque", "torque_nm": 0.0}, cbv={"enabled": False})
        key = json.dumps(plant, sort_keys=True)
        if key not in _BEST_MODELS:
            rec = ident._plant_record({"kind": "voltage_ramp"}, 0.01, plant)
            ramp = ident.identify_ramp(rec)
            edges = (ramp["deadband_low_v"], ramp["deadband_high_v"])
            step = ident.identify_steps(ident.plant_experiment("step", plant, edges), edges)
            _BEST_MODELS[key] = ident.winch_model(
                ramp, ident.static_curve(rec, edges), step, f"plant:{plant.get('kind')}"
            )
        model = _BEST_MODELS[key]
    load = s.get("plant", {}).get("load")
    comp = _core.payload_compensation(load) if load is not None else None
    user_payload = "payload" in s
    if comp is not None and not user_payload:
        # an elastic cable: damp the payload's bounce from the tension (heavecomp_core::pipeline);
        # without it best rings the bounce of a 10–300 m cable (docs/tuning.md)
        s["payload"] = comp
    # the user's MPC options and payload damping stay
    user_set = set(ctrl) | set(ctrl.get("integral") or {}) | ({"payload_damping_ratio"} if user_payload else set())
    if tuned is None:
        # on an elastic cable the values tuned for one (the default profile's run away on a 10 m cable)
        tuned = tune.RECORDED_PROFILES[cable_profile(comp)] if comp is not None else tune.RECORDED
    elif isinstance(tuned, str | Path):
        tuned = tune.tuned_values(tuned)
    return tune.apply(ident.apply_model(s, model), tuned, keep=user_set)


# the payload bounce frequency above which best takes the short-cable profile (assumed: between the
# 1.36 Hz of a 100 m cable, which the long-cable profile handles, and the 2.5 Hz of a 30 m one)
SHORT_CABLE_BOUNCE_HZ = 2.0
G = 9.80665  # standard gravity [m/s²] (heavecomp_core::units::G)


def cable_profile(payload: dict[str, Any]) -> str:
    """The recorded tuning profile for a cable (``payload``: its ``PayloadCompensation`` dict): the
    payload's bounce frequency √(k/m)/2π, m = F₀/g, decides between "short-cable" and "cable"."""
    bounce_hz = (payload["stiffness_n_per_m"] * G / payload["static_tension_n"]) ** 0.5 / (2 * math.pi)
    return "short-cable" if bounce_hz > SHORT_CABLE_BOUNCE_HZ else "cable"


# σ_u of best's Kalman velocity estimate [model V] (assumed: the error std on Test Cases A–C moves
# by < 1 % over 0.1–1 V on the hydraulic plant)
BEST_INPUT_NOISE_V = 0.3
ENCODER_COUNTS_PER_REV = 57_600.0  # the testbed's encoder (thesis §3.3), the plants' default


def _best_velocity_estimate(plant: dict[str, Any]) -> dict[str, Any]:
    """best's velocity estimate: the MPC's Kalman filter (heavecomp_core::mpc), with the encoder's
    quantisation step / √12 as the position noise."""
    counts = float(plant.get("encoder_counts_per_rev", ENCODER_COUNTS_PER_REV)) or 1e9  # 0: not quantised
    return {"kalman": {"input_noise_v": BEST_INPUT_NOISE_V, "position_noise_rev": 1.0 / (counts * 12**0.5)}}


def _choice(name: str, value: str, allowed: tuple[str, ...]) -> None:
    if value not in allowed:
        raise ConfigError(f"{name} = {value!r} is not one of {', '.join(allowed)}")


def _reference(kind: str, o: dict[str, Any]) -> dict[str, Any]:
    if kind == "sine":
        if "freq_hz" not in o or "amplitude_rev" not in o:
            raise ConfigError("reference sine needs freq_hz and amplitude_rev")
        return {"kind": "sine", "freq_hz": float(o["freq_hz"]), "amplitude_rev": float(o["amplitude_rev"])}
    if kind == "step":
        ref: dict[str, Any] = {"kind": "step", "amplitude_rev": float(o.get("amplitude_rev", 1.0))}
        if "step_at_s" in o:
            ref["at_s"] = float(o["step_at_s"])
        return ref
    if kind == "heave-file":
        if "heave_file" not in o:
            raise ConfigError("reference heave-file needs heave_file (a CSV or Parquet file with time_s, heave_m)")
        t, h = _heave_record(o["heave_file"], bool(o.get("fill_gaps")))
        return {"kind": "heave", "t_s": t.tolist(), "heave_m": h.tolist()}
    if kind == "case":
        if "case" not in o:
            raise ConfigError(f"reference case needs case (one of {', '.join(CASES)})")
        _choice("case", str(o["case"]).lower(), CASES)
        return {"kind": "case", "case": str(o["case"]).lower(), "noise": bool(o.get("noise", False))}
    if kind == "sea":
        return _sea(o)
    return {"kind": "voltage_ramp"}


def _sea(o: dict[str, Any]) -> dict[str, Any]:
    if "hs_m" not in o or "tp_s" not in o:
        raise ConfigError("reference sea needs hs_m and tp_s")
    spectrum_name = str(o.get("spectrum", "jonswap")).lower()
    if spectrum_name not in SPECTRA:
        raise ConfigError(f"spectrum = {spectrum_name!r} is not one of jonswap, pm")
    spectrum: dict[str, Any] = {"kind": SPECTRA[spectrum_name], "hs_m": float(o["hs_m"]), "tp_s": float(o["tp_s"])}
    if "gamma" in o:
        if spectrum["kind"] != "jonswap":
            raise ConfigError("gamma applies to the JONSWAP spectrum only")
        g = o["gamma"]
        spectrum["gamma"] = "dnv" if str(g).lower() == "dnv" else float(g)
    sea: dict[str, Any] = {"kind": "sea", "spectrum": spectrum}
    for key in ("seed", "components"):
        if key in o:
            sea[key] = int(o[key])
    for key in ("speed_mps", "heading_deg"):
        if key in o:
            sea[key] = float(o[key])
    if "lever_arm_m" in o:
        arm = [float(v) for v in o["lever_arm_m"]]
        if len(arm) != 3:
            raise ConfigError(f"lever_arm_m needs 3 values (x forward, y to port, z up), got {len(arm)}")
        sea["lever_arm_m"] = arm
    if "rao" in o:
        rao = o["rao"]
        sea["rao"] = rao if isinstance(rao, dict) else read_rao(rao)
    return sea


def _heave_record(path, fill_gaps: bool):
    """A heave file (CSV/Parquet) or a motion-sensor log (.nmea[.gz], .tss1) as (t, heave).
    Rejected log lines and gaps are errors unless `fill_gaps` (then interpolated across)."""
    from heavecomp.motion import LOG_SUFFIXES, read_record

    if not str(path).lower().endswith(LOG_SUFFIXES):
        return read_heave(path, gaps="interpolate" if fill_gaps else "error")
    rec = read_record(path)
    if not fill_gaps:
        if rec.rejected:
            raise DataError(f"{path}: rejected lines {rec.rejected}; use fill_gaps (--fill-gaps) to interpolate")
        dt = np.diff(rec.t_s)
        k = int(np.argmax(dt))
        if dt[k] > 3.0 * float(np.median(dt)):
            raise DataError(f"{path}: gap of {dt[k]:g} s at t = {rec.t_s[k]:g} s; use fill_gaps (--fill-gaps)")
    return rec.t_s, rec.heave_m


def resolved_scenario(s: dict[str, Any]) -> dict[str, Any]:
    """The scenario with every default filled in, as it runs. On the hydraulic plant the deadband
    correction follows the plant's own deadband unless the scenario sets ``valve.deadband``, as the
    thesis did in its simulator (§5.4: 5.286–7.145 V)."""
    resolved = _core.resolve_scenario(s)
    if resolved["plant"]["kind"] == "hydraulic" and "deadband" not in s.get("valve", {}):
        pv = resolved["plant"]["valve"]
        db = resolved["valve"]["deadband"]
        db["lower_edge_v"], db["upper_edge_v"] = pv["deadband_low_v"], pv["deadband_high_v"]
    return resolved


def run_scenario(s: dict[str, Any]) -> RunResult:
    """Runs a scenario dict (:func:`resolved_scenario`) in Rust (GIL released) and wraps the result."""
    resolved = resolved_scenario(s)
    return RunResult._from_core(_core.run_scenario(resolved), resolved)


def run(base: dict[str, Any] | None = None, **options: Any) -> RunResult:
    """Builds a scenario with :func:`scenario` and runs it.

    >>> r = run(controller="pid", reference="sine", freq_hz=0.1, amplitude_rev=2, duration_s=20, score_from_s=2)
    >>> r.metrics.n_scored
    361
    """
    return run_scenario(scenario(base, **options))


def reference_series(
    base: dict[str, Any] | None = None, *, ts_s: float = 0.05, duration_s: float | None = None, **options: Any
) -> dict[str, np.ndarray]:
    """The set-point a reference produces: ``time_s``, ``heave_m`` and ``reference_rev`` arrays at
    ``ts_s`` over the duration (default: the reference's own length, else 20 s)."""
    s = scenario(base, **options)
    if "reference" not in s:
        raise ConfigError("reference_series needs a reference")
    return _core.reference_series(s["reference"], ts_s, duration_s if duration_s is not None else s.get("duration_s"))
