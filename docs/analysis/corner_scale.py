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

from heavecomp.reproduce.registry import _MODEL_CORNER, CASES, MPC, THESIS_PREVIEW, _case
from heavecomp.sweep import execute

THESIS_INCREASE = {"benchmark": 0.05925, "a": 0.06915, "b": 0.06357, "c": 0.08909}
SCALES = (0.1, 1.0, 10.0)
_KALMAN = {"kalman": {"input_noise_v": 0.1, "position_noise_rev": 1e-4}}
READINGS = {
    "the ledger's": ({}, "exact", False),
    "velocity differenced": ({"velocity_estimate": "difference"}, "exact", False),
    "velocity from a Kalman filter": ({"velocity_estimate": _KALMAN}, "exact", False),
    "eq. 4.1 as written": ({"weighting": "as_written"}, "exact", False),
    "thesis predictor as preview": ({}, THESIS_PREVIEW, False),
    "numerator held": ({}, "exact", True),
}


def scenario(case: str, k: float, change: dict, preview, numerator_held: bool) -> dict:
    model = {"corner_rad_s": _MODEL_CORNER * k}
    if numerator_held:
        gain = 26.6167 / _MODEL_CORNER  # eq. 4.16's K = 26.6167 / 23.78
        model["gain_rps_per_v"] = gain / k
    c = {**copy.deepcopy(MPC), **change, "model": model}
    return {**_case(case), "controller": c, "preview": preview}


def main() -> None:
    jobs = [(scenario(case, k, *reading), False) for reading in READINGS.values() for case in CASES for k in SCALES]
    out = iter(execute(jobs, workers=2, dask_scheduler=None, advance=lambda: None))
    print("error increase [rev] from ×1 to ×0.1 (testbed) | to ×10, per case")
    for name in READINGS:
        cells = []
        for case in CASES:
            e01, e1, e10 = (next(out)["metrics"]["error_std_rev"] for _ in SCALES)
            cells.append(f"{case} {e01 - e1:+.4f} ({THESIS_INCREASE[case]:.4f}) | {e10 - e1:+.4f}")
        print(f"{name}: " + "; ".join(cells))


if __name__ == "__main__":
    main()
