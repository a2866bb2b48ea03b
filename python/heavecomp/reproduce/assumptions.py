"""The reproduction under other readings of what the thesis leaves unsaid.

Two things the thesis does not publish steer many of its rows: how its MPC weighed the input (the
reproduction runs R on u, ×¼: ``weighting = "thesis_tables"``, docs/analysis/mpc_weights.md) and how
its heave predictor picked its modes (3 modes, unwindowed spectrum). :class:`Assumptions` changes
them for one run of the experiments. Its ``mpc`` fields are merged into every run of the thesis MPC
(the controller with ``weighting = "thesis_tables"``, which only the registry's thesis MPC uses);
its ``predictor`` fields into the thesis predictor wherever it is the preview (a ``harmonic``
predicted preview with the thesis's own gains) and in the `prediction` experiment. heavecomp's own
controllers and predictors, and eq. 4.1 as written, are left as they are. The ledger's tags stay
those of the default reading, so a changed reading's counts say how far the ledger rests on it
(for instance ``predictor = {"modes": 2}``: the number of modes was calibrated on the `prediction`
rows). ``testbed_latency_s`` is the testbed's loop latency, a delay between each sample and the
valve command, on every closed-loop run on the identified plant (the testbed's runs): by default
:data:`TESTBED_LATENCY_S`, identified from the step responses of Fig. 4.10; 0 leaves it out.
``testbed`` fields are merged into the
identified plant on every run on it, the identification experiments' included (for instance a faster
velocity pole with a rate-limited spool: docs/reproduce.md, "The step responses of Fig. 4.10").
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from heavecomp import _core
from heavecomp.errors import ConfigError
from heavecomp.reproduce.experiment import THESIS_MPC

#: the thesis's heave predictor as the reproduction runs it (§4.2), with 3 modes: the thesis does not
#: say how many, and 3 reproduces its published predictor errors (the `prediction` experiment,
#: tagged calibration)
THESIS_MODES = 3
THESIS_PREDICTOR = {"kind": "harmonic", "modes": THESIS_MODES}

#: the testbed's loop latency [s], identified from Fig. 4.10's P and PD overshoots (the delay between
#: the controller's sample and its valve command; heavecomp-sim's identified.rs says how)
TESTBED_LATENCY_S: float = _core.TESTBED_LATENCY_S


@dataclass(frozen=True)
class Assumptions:
    """Fields merged into the thesis MPC, the thesis predictor and the identified plant (the
    testbed), and the testbed's loop latency [s] (empty and :data:`TESTBED_LATENCY_S`: the default
    reading)."""

    mpc: dict[str, Any] = field(default_factory=dict)
    predictor: dict[str, Any] = field(default_factory=dict)
    testbed_latency_s: float = TESTBED_LATENCY_S
    testbed: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        for name, value in (("mpc", self.mpc), ("predictor", self.predictor), ("testbed", self.testbed)):
            if not isinstance(value, dict):
                raise ConfigError(f"assumptions.{name} must be a table of fields, not {value!r}")
        if "kind" in self.mpc or "kind" in self.predictor or "kind" in self.testbed:
            raise ConfigError(
                "assumptions: 'kind' cannot change (they change the thesis MPC, its predictor and the testbed)"
            )
        lat = self.testbed_latency_s
        if isinstance(lat, bool) or not isinstance(lat, int | float) or not 0.0 <= lat < 0.05:
            raise ConfigError(
                f"assumptions.testbed_latency_s = {lat!r}: must be a number of seconds in [0, 0.05) "
                "(less than the controller's 50 ms sample time)"
            )
        if self.is_default:
            return
        from heavecomp.api import run_scenario

        # a 0.1 s run builds both, so Rust names a misspelt or out-of-range field here, before any
        # experiment runs (e.g. `controller.np`, `predict.modes`)
        run_scenario(
            {
                "reference": {"kind": "sine", "freq_hz": 0.1, "amplitude_rev": 2.0},
                "duration_s": 0.1,
                "controller": {**THESIS_MPC, **self.mpc},
                "preview": {"predicted": self.thesis_predictor()},
                "command_delay_s": self.testbed_latency_s,
                "plant": self.testbed_plant(),
            }
        )

    @property
    def is_default(self) -> bool:
        return not self.mpc and not self.predictor and self.testbed_latency_s == TESTBED_LATENCY_S and not self.testbed

    def thesis_predictor(self) -> dict[str, Any]:
        return {**THESIS_PREDICTOR, **self.predictor}

    def testbed_plant(self, plant: dict[str, Any] | None = None) -> dict[str, Any]:
        """The identified plant `plant` (default: the default one) with ``testbed``'s fields."""
        return {**(plant or {"kind": "identified"}), **self.testbed}

    def apply(self, scenario: dict[str, Any]) -> dict[str, Any]:
        """The scenario with the thesis MPC and the thesis predictor changed, if it runs them."""
        s = dict(scenario)
        c = s.get("controller")
        if self.mpc and isinstance(c, dict) and c.get("weighting") == THESIS_MPC["weighting"]:
            s["controller"] = {**c, **self.mpc}
        p = s.get("preview")
        predicted = p.get("predicted") if isinstance(p, dict) else None
        if (
            self.predictor
            and isinstance(p, dict)
            and isinstance(predicted, dict)
            and predicted.get("kind") == "harmonic"
            and "gain" not in predicted  # the thesis's predictor, not heavecomp's own harmonic
        ):
            s["preview"] = {**p, "predicted": {**predicted, **self.predictor}}
        plant = s.get("plant") or {"kind": "identified"}
        plant = plant if isinstance(plant, dict) else {"kind": plant}
        on_testbed = plant.get("kind", "identified") == "identified"
        if self.testbed_latency_s and on_testbed and isinstance(c, dict):
            s["command_delay_s"] = self.testbed_latency_s
        if self.testbed and on_testbed:
            s["plant"] = self.testbed_plant(plant)
        return s

    def to_dict(self) -> dict[str, Any]:
        return {
            "mpc": dict(self.mpc),
            "predictor": dict(self.predictor),
            "testbed_latency_s": self.testbed_latency_s,
            "testbed": dict(self.testbed),
        }
