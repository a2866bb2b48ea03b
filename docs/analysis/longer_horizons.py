"""Longer horizons and preview weighting for `best` (docs/tuning.md, "Longer horizons").

On the hydraulic plant, unloaded, with best's default profile and one or more of its values changed:

1. the horizon Np = 3 (the profile's) / 5 / 8 on the 0.15 Hz, 2 rev sine with the exact preview: what
   a longer horizon costs when the preview is perfect;
2. a grid over Np, the preview decay τ (``preview_decay_s``: Qᵢ = Q·exp(−i·ts/τ), heavecomp_core::mpc),
   R and Ki on Test Cases A, B, C and the JONSWAP Hs 4 m sea (seed 14) with the ar-adaptive preview;
   each point's error std over the recorded values' on each case, and their geometric mean (the
   tuner's objective has the same form); the best points, and the recorded Np with τ = ts.

Run: ``python docs/analysis/longer_horizons.py``  (about a minute on two cores)
"""

import itertools
import math
from concurrent.futures import ProcessPoolExecutor
from typing import Any

from heavecomp import api
from heavecomp.reproduce.registry import BEST_CASES

PLANT = {"kind": "hydraulic"}
RECORDED = api.resolved_scenario(api.best_controller({**BEST_CASES["a"], "plant": PLANT}))["controller"]
TS_S = RECORDED["ts_s"]
SINE_NP = (3, 5, 8)
CASES = ("a", "b", "c", "sea Hs 4 m, seed 14")
GRID = {
    "np": (3, 5, 8),
    "preview_decay_s": (None, 0.1, 0.2, 0.4),
    "r": (0.05, RECORDED["r"], 0.3),
    "ki_v_per_rev_s": (10.0, RECORDED["ki_v_per_rev_s"]),
}


def error(job: tuple[str, Any, dict[str, Any]]) -> float:
    """best's error std [rev] on a case, with `change` on top of the default profile's values."""
    case, preview, change = job
    s = api.best_controller({**BEST_CASES[case], "plant": PLANT, "preview": preview})
    s["controller"] = {**RECORDED, **change}
    return api.run_scenario(s).metrics.error_std_rev


def label(change: dict[str, Any]) -> str:
    return ", ".join(f"{k} {'none' if v is None else f'{v:.3g}'}" for k, v in change.items()) or "recorded"


def main() -> None:
    ar = {"predicted": "ar-adaptive"}
    points = [dict(zip(GRID, values)) for values in itertools.product(*GRID.values())]
    points.append({"preview_decay_s": TS_S})  # the recorded Np with the fastest decay
    jobs = [("sine 0.15 Hz", "exact", {"np": n}) for n in SINE_NP]
    jobs += [(c, ar, {}) for c in CASES]
    jobs += [(c, ar, p) for p in points for c in CASES]
    with ProcessPoolExecutor(2) as ex:
        errors = list(ex.map(error, jobs))

    print("0.15 Hz sine, exact preview, error std [rev] at Np = " + " / ".join(map(str, SINE_NP)) + ":")
    print("  " + " / ".join(f"{e:.4f}" for e in errors[: len(SINE_NP)]))
    rest = errors[len(SINE_NP) :]
    base, rest = rest[: len(CASES)], rest[len(CASES) :]
    print(
        "recorded values (Np 3, no decay), ar-adaptive preview: "
        + ", ".join(f"{c} {e:.4f}" for c, e in zip(CASES, base))
    )
    scored = []
    for i, p in enumerate(points):
        e = rest[i * len(CASES) : (i + 1) * len(CASES)]
        ratios = [x / b for x, b in zip(e, base)]
        scored.append((math.exp(sum(map(math.log, ratios)) / len(ratios)), p, e))
    grid, fastest = scored[:-1], scored[-1]
    print(f"grid: {len(grid)} points; error / the recorded values', geometric mean over {', '.join(CASES)}")
    for gm, p, e in sorted(grid, key=lambda x: x[0])[:8]:
        print(f"  {gm:.3f}  {label(p)}  (" + ", ".join(f"{x:.4f}" for x in e) + ")")
    for n in GRID["np"]:
        for decay in (False, True):
            gm, p, e = min(
                (x for x in grid if x[1]["np"] == n and (x[1]["preview_decay_s"] is not None) == decay),
                key=lambda x: x[0],
            )
            print(
                f"  Np {n}, {'with' if decay else 'without'} decay: best {gm:.3f} at {label(p)} ("
                + ", ".join(f"{x:.4f}" for x in e)
                + ")"
            )
    gm, p, e = fastest
    print(f"recorded values with τ = ts = {TS_S:g} s: {gm:.3f} (" + ", ".join(f"{x:.4f}" for x in e) + ")")


if __name__ == "__main__":
    main()
