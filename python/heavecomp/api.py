"""The Python API: build a scenario from keyword options, run it in Rust, get a :class:`RunResult`.

Defaults, units and bounds are defined once, in the Rust configuration structs; this module only
assembles the dict that Rust reads (missing fields take the Rust defaults) and never duplicates a
default. ``scenario(**options)`` returns that dict; ``run(**options)`` runs it;
``run_scenario(d)`` runs a dict you built (or loaded from TOML/JSON) yourself.
"""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Any

from heavecomp import _core
from heavecomp.errors import ConfigError
from heavecomp.io import read_heave_csv
from heavecomp.results import RunResult

CONTROLLERS = ("mpc", "pid")
PLANTS = ("identified",)
REFERENCES = ("sine", "step", "heave-file", "voltage-ramp")
PREVIEWS = ("exact", "hold")

_MPC_OPTIONS = {"np": "np", "nc": "nc", "q": "q", "r": "r", "p": "p"}


def scenario(
    base: dict[str, Any] | None = None,
    *,
    controller: str | None = None,
    plant: str | None = None,
    reference: str | None = None,
    freq_hz: float | None = None,
    amplitude_rev: float | None = None,
    step_at_s: float | None = None,
    heave_file: str | Path | None = None,
    fill_gaps: bool = False,
    duration_s: float | None = None,
    score_from_s: float | None = None,
    score_to_s: float | None = None,
    dt_s: float | None = None,
    preview: str | None = None,
    **mpc: float | int | None,
) -> dict[str, Any]:
    """Builds a scenario dict (the layout of the Rust ``Scenario``) from options.

    ``base`` (e.g. a dict loaded from a TOML scenario file) is copied and the given options override
    it. ``fill_gaps`` lets a heave file's missing samples and gaps be interpolated instead of being an
    error. MPC weights and horizons (``np``, ``nc``, ``q``, ``r``, ``p``) apply to the MPC only.
    """
    s: dict[str, Any] = copy.deepcopy(base) if base else {}
    unknown = set(mpc) - set(_MPC_OPTIONS)
    if unknown:
        raise ConfigError(f"unknown option(s): {', '.join(sorted(unknown))}")
    if controller is not None:
        _choice("controller", controller, CONTROLLERS)
        prev = s.get("controller", {})
        s["controller"] = prev if prev.get("kind") == controller else {"kind": controller}
    mpc_set = {k: v for k, v in mpc.items() if v is not None}
    if mpc_set:
        ctrl = s.setdefault("controller", {"kind": "mpc"})
        if ctrl.get("kind", "mpc") != "mpc":
            raise ConfigError(
                f"options {', '.join(sorted(mpc_set))} apply to the MPC only (controller is {ctrl['kind']})"
            )
        ctrl.setdefault("kind", "mpc")
        for k, v in mpc_set.items():
            ctrl[_MPC_OPTIONS[k]] = v
    if plant is not None:
        _choice("plant", plant, PLANTS)
        prev = s.get("plant", {})
        s["plant"] = prev if prev.get("kind") == plant else {"kind": plant}
    if reference is not None:
        _choice("reference", reference, REFERENCES)
        s["reference"] = _reference(reference, freq_hz, amplitude_rev, step_at_s, heave_file, fill_gaps)
    elif any(v is not None for v in (freq_hz, amplitude_rev, step_at_s, heave_file)):
        raise ConfigError("freq_hz / amplitude_rev / step_at_s / heave_file need a reference kind")
    for key, val in (
        ("duration_s", duration_s),
        ("score_from_s", score_from_s),
        ("score_to_s", score_to_s),
        ("dt_s", dt_s),
    ):
        if val is not None:
            s[key] = val
    if preview is not None:
        _choice("preview", preview, PREVIEWS)
        s["preview"] = preview
    return s


def _choice(name: str, value: str, allowed: tuple[str, ...]) -> None:
    if value not in allowed:
        raise ConfigError(f"{name} = {value!r} is not one of {', '.join(allowed)}")


def _reference(kind, freq_hz, amplitude_rev, step_at_s, heave_file, fill_gaps) -> dict[str, Any]:
    if kind == "sine":
        if freq_hz is None or amplitude_rev is None:
            raise ConfigError("reference sine needs freq_hz and amplitude_rev")
        return {"kind": "sine", "freq_hz": float(freq_hz), "amplitude_rev": float(amplitude_rev)}
    if kind == "step":
        ref: dict[str, Any] = {"kind": "step", "amplitude_rev": float(1.0 if amplitude_rev is None else amplitude_rev)}
        if step_at_s is not None:
            ref["at_s"] = float(step_at_s)
        return ref
    if kind == "heave-file":
        if heave_file is None:
            raise ConfigError("reference heave-file needs heave_file (a CSV with time_s, heave_m)")
        t, h = read_heave_csv(heave_file, gaps="interpolate" if fill_gaps else "error")
        return {"kind": "heave", "t_s": t.tolist(), "heave_m": h.tolist()}
    return {"kind": "voltage_ramp"}


def run_scenario(s: dict[str, Any]) -> RunResult:
    """Runs a scenario dict in Rust (GIL released) and wraps the result."""
    resolved = _core.resolve_scenario(s)
    return RunResult._from_core(_core.run_scenario(resolved), resolved)


def run(base: dict[str, Any] | None = None, **options: Any) -> RunResult:
    """Builds a scenario with :func:`scenario` and runs it.

    >>> r = run(controller="pid", reference="sine", freq_hz=0.1, amplitude_rev=2, duration_s=20, score_from_s=2)
    >>> r.metrics.n_scored
    361
    """
    return run_scenario(scenario(base, **options))
