"""Configurations for the real-time runtime from a scenario (docs/runtime.md): the controller a
simulation runs — ``--controller best`` with its identified model, its tuned values and, on a cable,
its payload damping — as a ``heavecomp-rt run --config`` file, and the plant and heave the
simulation ran on as a ``heavecomp-hil plant --config`` file. Both are built in Rust from the
resolved scenario (``heavecomp_hil::from_scenario``), so the runtimes run the same ``ControlLoop``
code on the same values as the simulation, every default written out. Both speak the authenticated
plant protocol with one pre-shared key file (``write_key`` makes one)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from heavecomp import _core
from heavecomp.api import resolved_scenario
from heavecomp.ioutil import atomic_write_text

MOTION_FORMATS = ("tss1", "psxn23")


def _configs(
    s: dict[str, Any], motion_format: str, mru_rate_hz: float, key_file: str
) -> tuple[dict[str, Any], dict[str, Any]]:
    # best on a plant whose model Rust has not recorded is identified here first (Python's job)
    ctrl = resolved_scenario(s)["controller"]
    if ctrl.get("kind") == "best":
        s = {**s, "controller": {**(s.get("controller") or {}), "model": ctrl["model"]}}
    smoothing = (s.get("motion") or {}).get("smoothing_samples")
    return _core.runtime_configs(s, motion_format, mru_rate_hz, key_file, smoothing)


def runtime_config(
    s: dict[str, Any],
    *,
    motion_format: str = "tss1",
    mru_rate_hz: float = 200.0,
    telemetry: str = "telemetry.jsonl",
    key_file: str = "plant.key",
) -> dict[str, Any]:
    """The runtime configuration (the layout of the Rust ``RtConfig``) that runs scenario ``s``'s
    controller, valve corrections, payload damping and preview: the loop at 1/ts, a motion sensor
    of ``motion_format`` sending up to ``mru_rate_hz`` (its heave smoothed as the scenario's
    ``motion.smoothing_samples`` says, else over 0.1 s of samples), the default addresses and
    fail-safe, telemetry to ``telemetry``, the plant protocol authenticated with ``key_file`` (a
    relative path is the configuration file's neighbour). The preview must be one a runtime can
    have (``hold`` or a predictor: it cannot see the future)."""
    rt, _ = _configs(s, motion_format, mru_rate_hz, key_file)
    rt["telemetry"] = {"path": telemetry}
    return rt


def hil_config(
    s: dict[str, Any], *, motion_format: str = "tss1", mru_rate_hz: float = 200.0, key_file: str = "plant.key"
) -> dict[str, Any]:
    """The HIL plant configuration (the layout of the Rust ``HilConfig``) for scenario ``s``: its
    plant, the valve whose dither the driver adds and the ship sending its reference as
    ``motion_format`` datagrams at ``mru_rate_hz`` over its duration and scoring window, the plant
    protocol authenticated with ``key_file``."""
    _, hil = _configs(s, motion_format, mru_rate_hz, key_file)
    return hil


def write_key(path: Path) -> bool:
    """Makes a new pre-shared key file at ``path`` (readable by its owner only) unless one is there
    (the plant may hold it): whether it made one."""
    if path.exists():
        return False
    _core.write_key(path)
    return True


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
