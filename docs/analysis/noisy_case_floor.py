"""How still can the load be on a noisy test case? A bound on the error against the true heave.

On Test Cases A and B + noise (uniform ±0.05 m, a fresh value every 50 ms) the controller sees
r + n. The winch's position θ(k) is a function of the measurements up to k − 1 only (the loop is
causal, with one sample's delay), so the load's motion r(k) − θ(k) is at least the error of the best
estimate of r(k) from the noisy past. This fits the least-squares linear estimate of r(k) from the
last L noisy samples *in-sample* over the scored span (optimistic for a linear estimator; the target
is the noisy r(k) + n(k), which is unbiased for r(k)) and prints its error against the true r(k), and
the same fitted on the first half and scored on the second.

The same bound for a clean case read through a sensor that rounds the heave to 1 cm (TSS1) at 20 Hz
(`heavecomp run --motion-resolution-m 0.01`): how much of the rounding's 2.9 mm a linear filter of
the past can take back.

Run: ``python docs/analysis/noisy_case_floor.py``
"""

import numpy as np
from heavecomp import api
from heavecomp.units import M_PER_REV

WARMUP = 2400  # samples at 20 Hz: the 120 s the thesis cases give the predictor


def floor(case: str, lags: list[int], rounded: bool = False) -> tuple[float, float]:
    clean = api.reference_series(reference="case", case=case, ts_s=0.05)["heave_m"]
    if rounded:
        noisy = np.round(clean / 0.01) * 0.01
    else:
        noisy = api.reference_series(reference="case", case=case, noise=True, ts_s=0.05)["heave_m"]
    rows = np.arange(max(WARMUP, max(lags)), len(clean))
    x = np.column_stack([np.ones(len(rows))] + [noisy[rows - lag] for lag in lags])
    half = len(rows) // 2
    out = []
    for fit in (slice(None), slice(None, half)):
        coef = np.linalg.lstsq(x[fit], noisy[rows[fit]], rcond=None)[0]
        score = slice(None) if fit.stop is None else slice(half, None)
        err = x[score] @ coef - clean[rows[score]]
        out.append(float(np.sqrt(np.mean(err**2))) / M_PER_REV)
    return out[0], out[1]


def main() -> None:
    for case in ("a", "b"):
        for name, lags in (("5 s", list(range(1, 101))), ("20 s", list(range(1, 401)))):
            inside, held_out = floor(case, lags)
            print(f"Test Case {case.upper()} + noise, {name} of memory: in-sample {inside:.4f} rev, "
                  f"second half {held_out:.4f} rev")  # fmt: skip
    for case in ("a", "b"):
        inside, held_out = floor(case, list(range(1, 101)), rounded=True)
        print(f"Test Case {case.upper()}, 1 cm sensor, 5 s of memory: in-sample {inside:.5f} rev, "
              f"second half {held_out:.5f} rev")  # fmt: skip


if __name__ == "__main__":
    main()
