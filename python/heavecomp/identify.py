"""System identification of the winch from open-loop records (thesis ch. 3), on the simulator or on
a user's recorded data. Each experiment returns a result dict whose keys the CLI prints as JSON.

* **ramp** (§3.4, Figs. 3.8–3.11): a 3 → 9 → 3 V ramp, 60 s each way. The deadband edges are where
  the speed leaves zero (|ω| > `threshold_rps`); each edge is the midpoint of its up-ramp and
  down-ramp crossings, as the thesis took the midpoint of its spread (§3.4), and half their distance
  is the hysteresis.
* **step** (§3.5, eq. 3.2–3.3): steps from neutral to a few levels past each deadband edge. The
  input is the voltage past the edge (the deadband-corrected "model volts"); a first-order model
  ω/V = K a/(s + a) and a two-pole/one-zero model (b₁s + b₀)/(s² + a₁s + a₀) are fitted by
  prediction-error minimisation (simulate the model on the measured input, least squares on ω —
  what MATLAB's System Identification Toolbox does) with `scipy.optimize.least_squares`.
* **frequency** (§3.5, Fig. 3.14): a 0.275 V peak stepped sine, 0.1–10 Hz, in the linear region
  past the upper edge. The frequency response is H = P_vω / P_vv (Welch cross-spectral densities)
  at the tones; the corner is where |H| falls 3 dB below its low-frequency value.

Recorded data: CSV with `time_s`, `voltage_v` and `position_rev` (differentiated to speed) or
`velocity_rps`.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from heavecomp import _core
from heavecomp.errors import ConfigError, DataError

EXPERIMENTS = ("ramp", "step", "frequency")
SWEEP_FREQS_HZ = tuple(float(f) for f in np.round(np.logspace(-1, 1, 13), 4))  # 0.1 … 10 Hz
SWEEP_AMPLITUDE_V = 0.275  # §3.5


@dataclass
class OpenLoopRecord:
    """Valve signal [V] and motor speed [rev/s] against time [s]."""

    t_s: np.ndarray
    voltage_v: np.ndarray
    velocity_rps: np.ndarray


def _plant_record(reference: dict[str, Any], record_dt_s: float, plant: str | dict) -> OpenLoopRecord:
    plant_cfg = plant if isinstance(plant, dict) else {"kind": plant}
    trace = _core.run_scenario({"plant": plant_cfg, "reference": reference, "record_dt_s": record_dt_s})["trace"]
    return OpenLoopRecord(trace["time_s"], trace["valve_v"], trace["velocity_rps"])


def plant_experiment(experiment: str, plant: str | dict = "identified", edges: tuple[float, float] | None = None):
    """Runs the thesis's identification experiment on a simulated plant (a name, or a plant dict
    such as ``{"kind": "identified", "pole_rad_s": 40}``). The steps and the sweep are placed past
    the deadband ``edges``: given, or identified by a ramp on the same plant first."""
    if experiment == "ramp":
        return _plant_record({"kind": "voltage_ramp"}, 0.01, plant)
    if edges is None:
        ramp = identify_ramp(plant_experiment("ramp", plant))
        edges = (ramp["deadband_low_v"], ramp["deadband_high_v"])
    lo, hi = edges
    if experiment == "step":
        levels = []
        for d in (0.2, 0.4, 0.6):
            levels += [6.0, hi + d, 6.0, lo - d]
        return _plant_record({"kind": "voltage_steps", "levels_v": levels + [6.0], "hold_s": 1.5}, 0.002, plant)
    if experiment == "frequency":
        ref = {
            "kind": "voltage_sweep",
            "offset_v": hi + 0.35,
            "amplitude_v": SWEEP_AMPLITUDE_V,
            "freqs_hz": list(SWEEP_FREQS_HZ),
            "cycles": 6,
            "min_segment_s": 10.0,  # similar energy per tone
        }
        return _plant_record(ref, 0.002, plant)
    raise ConfigError(f"experiment = {experiment!r} is not one of {', '.join(EXPERIMENTS)}")


def read_record(path: str | Path) -> OpenLoopRecord:
    """Reads `time_s, voltage_v` and `velocity_rps` or `position_rev` (differentiated) from CSV."""
    from heavecomp.io import read_table

    tab = read_table(path, ("time_s", "voltage_v"), ("velocity_rps", "position_rev"))
    t, v = tab.numbers("time_s"), tab.numbers("voltage_v")
    if np.any(np.diff(t) <= 0):
        i = int(np.argmax(np.diff(t) <= 0)) + 1
        raise DataError(f"{tab.path} {tab.where(i)}: time_s = {t[i]} does not increase")
    if "velocity_rps" in tab.columns:
        w = tab.numbers("velocity_rps")
    elif "position_rev" in tab.columns:
        w = np.gradient(tab.numbers("position_rev"), t)
    else:
        raise DataError(f"{tab.path}: needs a velocity_rps or position_rev column")
    if len(t) < 10:
        raise DataError(f"{tab.path}: needs at least 10 samples, has {len(t)}")
    return OpenLoopRecord(t, v, w)


def identify_ramp(rec: OpenLoopRecord, threshold_rps: float = 0.01) -> dict[str, Any]:
    """Deadband edges and hysteresis from a 3 → 9 → 3 V ramp."""
    v, w = rec.voltage_v, rec.velocity_rps
    k_top = int(np.argmax(v))
    if k_top in (0, len(v) - 1):
        raise DataError("ramp record: the voltage must rise and then fall")
    up, down = slice(0, k_top + 1), slice(k_top, len(v))

    def first_moving(sl, side: int) -> float:
        idx = np.nonzero(side * w[sl] > threshold_rps)[0]
        if len(idx) == 0:
            raise DataError("ramp record: the speed never crosses the threshold; is the deadband inside the ramp?")
        return float(v[sl][idx[0]])

    def last_moving(sl, side: int) -> float:
        idx = np.nonzero(side * w[sl] > threshold_rps)[0]
        if len(idx) == 0:
            raise DataError("ramp record: the speed never crosses the threshold; is the deadband inside the ramp?")
        return float(v[sl][idx[-1]])

    up_pos = first_moving(up, +1)  # rising: positive motion begins past the upper edge
    up_neg = last_moving(up, -1)  # rising: negative motion ends at the lower edge
    dn_pos = last_moving(down, +1)  # falling: positive motion ends at the upper edge
    dn_neg = first_moving(down, -1)  # falling: negative motion begins past the lower edge
    return {
        "deadband_low_v": 0.5 * (up_neg + dn_neg),
        "deadband_high_v": 0.5 * (up_pos + dn_pos),
        "hysteresis_v": 0.25 * ((up_pos - dn_pos) + (up_neg - dn_neg)),
        "max_speed_rps": float(w.max()),
        "min_speed_rps": float(w.min()),
        "crossings_v": {"up_pos": up_pos, "down_pos": dn_pos, "up_neg": up_neg, "down_neg": dn_neg},
    }


def _past_edge(v: np.ndarray, lo: float, hi: float) -> np.ndarray:
    return np.where(v > hi, v - hi, np.where(v < lo, v - lo, 0.0))


def identify_steps(rec: OpenLoopRecord, edges: tuple[float, float]) -> dict[str, Any]:
    """First-order and two-pole/one-zero velocity models from step responses (prediction error)."""
    from scipy.optimize import least_squares
    from scipy.signal import lsim

    t = rec.t_s - rec.t_s[0]
    u = _past_edge(rec.voltage_v, *edges)
    w = rec.velocity_rps
    if np.all(u == 0):
        raise DataError("step record: the voltage never leaves the deadband")

    def sim(num, den):
        return lsim((num, den), u, t)[1]

    def res1(p):
        k, a = p
        return sim([k * a], [1.0, a]) - w

    f1 = least_squares(res1, x0=[1.0, 20.0], bounds=([0.01, 0.1], [100.0, 1000.0]))
    k, a = f1.x

    def res2(p):
        b1, b0, a1, a0 = p
        return sim([b1, b0], [1.0, a1, a0]) - w

    f2 = least_squares(res2, x0=[k * a, 0.1, a, 0.1], bounds=([0, 0, 0.1, 0], [1e4, 1e4, 1e3, 1e4]))
    b1, b0, a1, a0 = f2.x
    pos, neg = u > 0, u < 0
    # steady speed per volt on each side (last 40 % of each held level)
    return {
        "gain_rps_per_v": float(k),
        "pole_rad_s": float(a),
        "fit_rms_rps": float(np.sqrt(np.mean(f1.fun**2))),
        "tf2": {"num": [float(b1), float(b0)], "den": [1.0, float(a1), float(a0)]},
        "tf2_fit_rms_rps": float(np.sqrt(np.mean(f2.fun**2))),
        "positive_gain_rps_per_v": _side_gain(u, w, pos),
        "negative_gain_rps_per_v": _side_gain(u, w, neg),
    }


def _side_gain(u: np.ndarray, w: np.ndarray, mask: np.ndarray) -> float | None:
    if not mask.any():
        return None
    # settled samples: the same input as 50 samples earlier
    settled = mask & (np.roll(u, 50) == u)
    return float(np.sum(w[settled] * u[settled]) / np.sum(u[settled] ** 2)) if settled.any() else None


def identify_frequency(rec: OpenLoopRecord) -> dict[str, Any]:
    """Frequency response (Welch cross-spectra at the input's tones) and the −3 dB corner."""
    from scipy.signal import csd, welch

    fs = 1.0 / float(np.median(np.diff(rec.t_s)))
    v = rec.voltage_v - rec.voltage_v.mean()
    w = rec.velocity_rps - rec.velocity_rps.mean()
    nper = min(len(v), int(fs * 40))
    # zero-pad half a segment at both ends so the first and last tones are not lost under the
    # window's taper (padding adds no power, so the ratio P_vω/P_vv is unchanged)
    pad = nper // 2
    v, w = np.pad(v, pad), np.pad(w, pad)
    f, pvv = welch(v, fs, nperseg=nper)
    _, pvw = csd(v, w, fs, nperseg=nper)
    # the tones: local maxima of the input spectrum well above its floor
    peak = (pvv > 0.02 * pvv.max()) & (pvv >= np.roll(pvv, 1)) & (pvv >= np.roll(pvv, -1))
    peak[0] = False
    fk, hk = f[peak], np.abs(pvw[peak] / pvv[peak])
    if len(fk) < 3:
        raise DataError("frequency record: fewer than 3 excitation frequencies found")
    h0 = hk[0]
    below = np.nonzero(hk < h0 / np.sqrt(2))[0]
    corner_hz = None
    if len(below):
        i = int(below[0])
        # interpolate in log-frequency between the last tone above and the first below
        x0, x1 = np.log(fk[i - 1]), np.log(fk[i])
        y0, y1 = hk[i - 1], hk[i]
        corner_hz = float(np.exp(x0 + (h0 / np.sqrt(2) - y0) * (x1 - x0) / (y1 - y0)))
    return {
        "corner_rad_s": None if corner_hz is None else 2 * np.pi * corner_hz,
        "low_frequency_gain_rps_per_v": float(h0),
        "freqs_hz": [float(x) for x in fk],
        "gain_rps_per_v": [float(x) for x in hk],
    }


def identify(
    experiment: str, plant: str | dict | None = "identified", data: str | Path | None = None, edges=None
) -> dict[str, Any]:
    """Runs (on `plant`) or reads (`data`) the experiment's record and identifies from it. The step
    analysis needs the deadband edges (and the sweep is centred past the upper one): given, or
    identified first by a ramp on the same plant."""
    if experiment not in EXPERIMENTS:
        raise ConfigError(f"experiment = {experiment!r} is not one of {', '.join(EXPERIMENTS)}")
    if data is not None:
        rec = read_record(data)
        source = str(data)
    elif plant is None:
        raise ConfigError("identification needs a plant to run the experiment on or a record to read (data)")
    else:
        if experiment in ("step", "frequency") and edges is None:
            r = identify_ramp(plant_experiment("ramp", plant))
            edges = (r["deadband_low_v"], r["deadband_high_v"])
        rec = plant_experiment(experiment, plant, edges)
        source = f"plant:{plant if isinstance(plant, str) else plant.get('kind')}"
    if experiment == "ramp":
        out = identify_ramp(rec)
    elif experiment == "step":
        if edges is None:
            raise ConfigError("step identification on recorded data needs the deadband edges (--deadband LO,HI)")
        out = identify_steps(rec, tuple(edges))
        out["deadband_v"] = list(edges)
    else:
        out = identify_frequency(rec)
    return {"experiment": experiment, "source": source, **out}


def write_record(rec: OpenLoopRecord, path: str | Path) -> None:
    """Writes a record as the CSV that `read_record` (and `heavecomp identify --data`) reads."""
    from heavecomp.ioutil import atomic_write_text

    rows = "".join(f"{t:.6f},{v:.6f},{w:.9g}\n" for t, v, w in zip(rec.t_s, rec.voltage_v, rec.velocity_rps))
    atomic_write_text(path, "time_s,voltage_v,velocity_rps\n" + rows)


# --- the identified model, as a file the controllers load ----------------------------------------
def static_curve(rec: OpenLoopRecord, edges: tuple[float, float], bin_v: float = 0.1) -> dict[str, list[list[float]]]:
    """The ramp's steady speed against volts past each deadband edge (thesis Figs. 3.13, 4.5):
    per side, the mean |speed| in `bin_v` bins (up and down ramps pooled, which averages the
    hysteresis out), kept where it rises."""
    out = {}
    for side, past in (("positive", rec.voltage_v - edges[1]), ("negative", edges[0] - rec.voltage_v)):
        speed = np.abs(rec.velocity_rps)
        m = past > 0
        if not m.any():
            raise DataError(f"ramp record: no samples past the {side} deadband edge")
        nbin = int(np.ceil(past[m].max() / bin_v))
        pts, best = [[0.0, 0.0]], 0.0
        for i in range(nbin):
            sel = m & (past > i * bin_v) & (past <= (i + 1) * bin_v)
            if sel.sum() < 3:
                continue
            w = float(np.mean(speed[sel]))
            if w > best:
                pts.append([float(np.mean(past[sel])), w])
                best = w
        out[side] = pts
    return out


def winch_model(
    ramp: dict[str, Any], curve: dict[str, list[list[float]]], step: dict[str, Any], source: str
) -> dict[str, Any]:
    """The identified model as a scenario fragment: the deadband correction and the gain lookup
    table (thesis §4.3.1, built as Fig. 4.5's A → B → C → D: model volts u demand K·u rps; the
    table gives the volts past the edge that produce it, each side from its own curve) and the MPC's
    model (eq. 4.14: gain and corner of the first-order fit)."""
    k = float(step["gain_rps_per_v"])
    table = [[-w / k, -v] for v, w in reversed(curve["negative"][1:])]
    table += [[w / k, v] for v, w in curve["positive"]]
    return {
        "source": source,
        "valve": {
            "deadband": {"lower_edge_v": float(ramp["deadband_low_v"]), "upper_edge_v": float(ramp["deadband_high_v"])},
            "gain_table": table,
        },
        "controller": {"model": {"gain_rps_per_v": k, "corner_rad_s": float(step["pole_rad_s"])}},
    }


def write_model(model: dict[str, Any], path: str | Path) -> None:
    """Writes the model as TOML (or JSON for a `.json` path), atomically, every number exact."""
    import tomli_w

    from heavecomp.ioutil import atomic_write_text

    path = Path(path)
    if path.suffix == ".json":
        atomic_write_text(path, json.dumps(model, indent=1) + "\n")
        return
    header = f"# heavecomp identified winch model ({model['source']}); load with `heavecomp run --model FILE`\n"
    atomic_write_text(path, header + tomli_w.dumps(model))


def read_model(path: str | Path) -> dict[str, Any]:
    """Reads a model file written by :func:`write_model` (TOML or JSON)."""
    import tomllib

    path = Path(path)
    try:
        text = path.read_text()
        model = json.loads(text) if path.suffix == ".json" else tomllib.loads(text)
    except (json.JSONDecodeError, tomllib.TOMLDecodeError) as e:
        raise DataError(f"{path}: not a model file: {e}") from None
    for key in ("valve", "controller"):
        if key not in model:
            raise DataError(f"{path}: not a model file: no [{key}] table")
    return model


def identify_plant_model(plant: dict[str, Any]) -> dict[str, Any]:
    """The identified model of a simulated plant (ramp → deadband and static curve, steps → the
    first-order fit; thesis ch. 3), as :func:`winch_model` builds it."""
    rec = _plant_record({"kind": "voltage_ramp"}, 0.01, plant)
    ramp = identify_ramp(rec)
    edges = (ramp["deadband_low_v"], ramp["deadband_high_v"])
    step = identify_steps(plant_experiment("step", plant, edges), edges)
    return winch_model(ramp, static_curve(rec, edges), step, f"plant:{plant.get('kind')}")


def apply_model(scenario: dict[str, Any], model: dict[str, Any]) -> dict[str, Any]:
    """The scenario with the model: a best controller's own model, else the model's valve
    corrections and, for the MPC, its model (the PID has no model)."""
    s = dict(scenario)
    ctrl = s.get("controller") or {}
    if ctrl.get("kind") == "best":
        s["controller"] = {**ctrl, "model": model}
        return s
    valve = dict(s.get("valve", {}))
    valve.update(model["valve"])
    s["valve"] = valve
    ctrl = dict(s.get("controller", {"kind": "mpc"}))
    if ctrl.get("kind", "mpc") == "mpc":
        ctrl.setdefault("kind", "mpc")
        ctrl["model"] = dict(model["controller"]["model"])
        s["controller"] = ctrl
    return s
