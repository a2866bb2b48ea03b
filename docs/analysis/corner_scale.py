"""Fig. 4.20's ×0.1 model corner under other readings of the thesis MPC (docs/reproduce.md).

The ledger's fig-4.20 rows scale the corner a of the MPC's model θ/V = K a / (s (s + a)) (eq. 4.16)
with its static gain K held, and run the thesis MPC as the tables are run (R on the input, ×¼; the
velocity from the model; the exact future set-point). This prints, per case, how much the error grows
from ×1 to ×0.1 and to ×10 [rev] under that reading and under others: the velocity differenced from
the encoder or from a Kalman filter, eq. 4.1 as written (R on Δu), the thesis predictor as the
preview, and the numerator K a held instead of K (the model ×0.1 is then also 10 × as strong).
The testbed's increases at ×0.1 are 0.0593 / 0.0692 / 0.0636 / 0.0891 rev (§4.5).

Run: ``python docs/analysis/corner_scale.py``  (about 5 s on two cores)
"""

import copy

from heavecomp.reproduce import EXPERIMENTS
from heavecomp.reproduce.registry import CASES, F420_INCREASE, THESIS_PREVIEW
from heavecomp.sweep import execute

SCALES = (0.1, 1.0, 10.0)
_KALMAN = {"kalman": {"input_noise_v": 0.1, "position_noise_rev": 1e-4}}
READINGS = {
    "the ledger's": ({}, None, False),
    "velocity differenced": ({"velocity_estimate": "difference"}, None, False),
    "velocity from a Kalman filter": ({"velocity_estimate": _KALMAN}, None, False),
    "eq. 4.1 as written": ({"weighting": "as_written"}, None, False),
    "thesis predictor as preview": ({}, THESIS_PREVIEW, False),
    "numerator held": ({}, None, True),
}
#: the ledger's runs of Fig. 4.20, by "case@scale"
RUNS = {r.key: r.scenario for r in EXPERIMENTS["fig-4.20"].runs(False)}
#: eq. 4.16's numerator K a, 26.6167 rps/(V s)
NUMERATOR = 26.6167


def scenario(case: str, k: float, change: dict, preview, numerator_held: bool) -> dict:
    """The ledger's run of `case` at corner ×`k`, with the reading's changes."""
    s = copy.deepcopy(RUNS[f"{case}@{k}"])
    s["controller"].update(change)
    if numerator_held:
        s["controller"]["model"]["gain_rps_per_v"] = NUMERATOR / s["controller"]["model"]["corner_rad_s"]
    if preview is not None:
        s["preview"] = preview
    return s


def main() -> None:
    jobs = [(scenario(case, k, *reading), False) for reading in READINGS.values() for case in CASES for k in SCALES]
    out = iter(execute(jobs, workers=2, dask_scheduler=None, advance=lambda: None))
    print("error increase [rev] from ×1 to ×0.1 (testbed) | to ×10, per case")
    for name in READINGS:
        cells = []
        for case in CASES:
            e01, e1, e10 = (next(out)["metrics"]["error_std_rev"] for _ in SCALES)
            cells.append(f"{case} {e01 - e1:+.4f} ({F420_INCREASE[case]:.4f}) | {e10 - e1:+.4f}")
        print(f"{name}: " + "; ".join(cells))


if __name__ == "__main__":
    main()
