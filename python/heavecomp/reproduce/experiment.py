"""What an experiment is: its runs (scenarios, plain dicts, so any executor can ship them), its
rows (heavecomp's value beside the thesis's or a baseline's) and how the ledger treats them."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

#: the thesis MPC as heavecomp runs the thesis's tables and compares with it: Q, R, Np, Nc of §4.3 with
#: R on the input u (×¼), not on its rate Δu as eq. 4.1 is written (the Rust
#: ``Weighting::ThesisTables``): Table 4.1's error grows in proportion to R/Q, a lag a weight on Δu
#: cannot make (docs/analysis/mpc_weights.md). The ¼ is fitted on Table 4.1, whose rows are
#: therefore calibration
THESIS_MPC = {"kind": "mpc", "weighting": "thesis_tables"}
#: eq. 4.1 as written (R on Δu), shown beside the tables it moves
MPC_AS_WRITTEN = {"kind": "mpc", "weighting": "as_written"}
THESIS_PID = {"kind": "pid"}


@dataclass(frozen=True)
class Run:
    """One scenario of an experiment, with a key its rows refer to; `keep_trace` asks for the
    time series (for figures)."""

    key: str
    scenario: dict[str, Any]
    keep_trace: bool = False


@dataclass
class Row:
    """One table cell pair: heavecomp's value against the thesis's."""

    label: str
    ours: float
    thesis: float | None
    unit: str = "rev"

    @property
    def ratio(self) -> float | None:
        return None if self.thesis in (None, 0) else self.ours / self.thesis


@dataclass
class Experiment:
    """A thesis table or figure."""

    name: str
    title: str
    source: str
    runs: Callable[[bool], list[Run]]
    rows: Callable[[dict[str, dict]], list[Row]]
    #: computed in the main process instead of from runs (identification, which runs its own
    #: pipeline; the predictor's own scores), under the run's assumptions
    compute: Callable[[Any], list[Row]] | None = None
    figure: str | None = None  # name of a figure builder in heavecomp.reproduce.report
    quick: bool = False  # part of --quick
    notes: list[str] = field(default_factory=list)
    #: row label pattern (a regular expression, matched from the start) → why that thesis number is
    #: calibration; every other row with a thesis number validates
    calibration: dict[str, str] = field(default_factory=dict)
    #: validation rows: label pattern → what is known of why the row misses ±25 %, and where it is
    #: analysed; given on a row only while it misses (``miss_why`` in results.json)
    misses: dict[str, str] = field(default_factory=dict)
    #: beyond the thesis: row label pattern → the largest ratio that meets the target
    targets: dict[str, float] = field(default_factory=dict)
    #: whether its thesis numbers enter the fidelity ledger (not when they repeat another
    #: experiment's)
    in_ledger: bool = True
