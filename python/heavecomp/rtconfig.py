"""Configurations for the real-time runtime from a scenario (docs/runtime.md): the controller a
simulation runs — ``--controller best`` with its identified model, its tuned values and, on a cable,
its payload damping — as a ``heavecomp-rt run --config`` file, and the plant and heave the
simulation ran on as a ``heavecomp-hil plant --config`` file. Both runtimes then run the same
``ControlLoop`` code on the same values: those of the resolved scenario
(:func:`heavecomp.api.resolved_scenario`, with the hydraulic plant's own deadband), every default
written out."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from heavecomp.api import resolved_scenario
from heavecomp.errors import ConfigError
from heavecomp.ioutil import atomic_write_text

MOTION_FORMATS = ("tss1", "psxn23")
# the runtime smooths the sensor's rounded heave over its last 0.1 s (motion.smoothing_samples: the
# least-squares line's newest value). On the HIL rig (docs/runtime.md) 20 samples of a 200 Hz TSS1
# sensor did better than none or 40; at 20 Hz the window is 2 samples, i.e. none
SMOOTHING_S = 0.1


def _format(motion_format: str) -> str:
    if motion_format not in MOTION_FORMATS:
        raise ConfigError(f"motion format {motion_format!r} unknown; known: {', '.join(MOTION_FORMATS)}")
    return motion_format


def _mru_rate(mru_rate_hz: float) -> float:
    if not 1.0 <= mru_rate_hz <= 1000.0:
        raise ConfigError(f"mru_rate_hz = {mru_rate_hz:g} is out of range: must be in [1, 1000] Hz")
    return float(mru_rate_hz)


def smoothing_samples(mru_rate_hz: float) -> int:
    """The samples of a sensor at ``mru_rate_hz`` in :data:`SMOOTHING_S`, within the runtime's [1, 64]."""
    return min(64, max(1, round(SMOOTHING_S * _mru_rate(mru_rate_hz))))


def runtime_config(
    s: dict[str, Any],
    *,
    motion_format: str = "tss1",
    mru_rate_hz: float = 200.0,
    telemetry: str = "telemetry.jsonl",
) -> dict[str, Any]:
    """The runtime configuration (the layout of the Rust ``RtConfig``) that runs scenario ``s``'s
    controller, valve corrections, payload damping and preview: the loop at 1/ts, a motion sensor
    of ``motion_format`` sending up to ``mru_rate_hz`` (its heave smoothed as the scenario's
    ``motion.smoothing_samples`` says, else over :func:`smoothing_samples`), the default addresses
    and fail-safe. The
    preview must be one a runtime can have (``hold`` or a predictor: it cannot see the future)."""
    smoothing = s.get("motion", {}).get("smoothing_samples") or smoothing_samples(mru_rate_hz)
    given_duration = s.get("duration_s")  # the runtime runs until stopped unless one was given
    s = resolved_scenario(s)
    preview = s["preview"]
    if preview == "exact":
        raise ConfigError(
            "preview exact needs the future, which a runtime does not have: use --preview hold or a predictor "
            "(ar-adaptive is the project's best)"
        )
    ctrl = s["controller"]
    control: dict[str, Any] = {"controller": ctrl, "valve": s["valve"]}
    if s.get("payload"):
        control["payload"] = s["payload"]
    return {
        "rate_hz": 1.0 / ctrl["ts_s"],
        **({"duration_s": given_duration} if given_duration else {}),
        "preview": preview,
        "motion": {
            "format": _format(motion_format),
            "max_rate_hz": max(200.0, _mru_rate(mru_rate_hz)),
            "smoothing_samples": smoothing,
        },
        "control": control,
        "telemetry": {"path": telemetry},
    }


def hil_config(s: dict[str, Any], *, motion_format: str = "tss1", mru_rate_hz: float = 200.0) -> dict[str, Any]:
    """The HIL plant configuration (the layout of the Rust ``HilConfig``) for scenario ``s``: its
    plant, the valve whose dither the driver adds and, if ``s`` has a reference, the ship sending it
    as ``motion_format`` datagrams at ``mru_rate_hz`` (over the scenario's duration and scoring
    window, else the reference's own)."""
    given = s
    s = resolved_scenario(s)
    cfg: dict[str, Any] = {"plant": s["plant"], "valve": s["valve"]}
    if given.get("duration_s"):
        cfg["duration_s"] = given["duration_s"]
    if "reference" in s:
        heave = {"reference": s["reference"], "format": _format(motion_format), "rate_hz": _mru_rate(mru_rate_hz)}
        if given.get("score_from_s") is not None:
            heave["score_from_s"] = given["score_from_s"]
        cfg["heave"] = heave
    return cfg


def _no_none(o: Any) -> Any:
    """TOML has no null: a field left unset takes its default."""
    if isinstance(o, dict):
        return {k: _no_none(v) for k, v in o.items() if v is not None}
    if isinstance(o, list | tuple):
        return [_no_none(v) for v in o]
    return o


def write_toml(cfg: dict[str, Any], path: Path, comment: str) -> None:
    """Writes ``cfg`` as TOML under a comment line (atomically)."""
    import tomli_w

    atomic_write_text(path, f"# {comment}\n" + tomli_w.dumps(_no_none(cfg)))
