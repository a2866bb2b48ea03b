"""§5.5's loaded rows against the motor's assumed internal leakage (docs/analysis/sensitivity.md).

The hydraulic plant's ``motor.internal_leakage_m3_per_s_pa`` is assumed (2e-12 m³/(s·Pa): the design
guide's curve the thesis used, its Fig. 5.3, is not readable). This runs the ledger's ch5-loaded
experiment (the 0.1 Hz sine and the four test cases, 1800 N·m with the counter-balance valve against
unloaded, the same leakage in both, the thesis MPC and PID) at several leakages and prints, per
leakage, each row of the ledger that has a thesis value: heavecomp / thesis, and how many are within
±25 %. A study of what the ledger rests on: the leakage is not fitted to these rows.

Run: ``python docs/analysis/loaded_leakage.py``  (about 25 s on two cores)
"""

import copy

from heavecomp.reproduce import EXPERIMENTS
from heavecomp.sweep import execute

LEAKAGES = (0.0, 1e-12, 2e-12, 3e-12, 4e-12, 5e-12)  # m³/(s·Pa); the plant's default is 2e-12


def with_leakage(scenario: dict, leakage: float) -> dict:
    """The scenario with the motor's leakage set, loaded or not (the same motor)."""
    s = copy.deepcopy(scenario)
    s["plant"].setdefault("motor", {})["internal_leakage_m3_per_s_pa"] = leakage
    return s


def main() -> None:
    loaded = EXPERIMENTS["ch5-loaded"]
    runs = loaded.runs(False)
    jobs = [(with_leakage(r.scenario, leak), False) for leak in LEAKAGES for r in runs]
    out = execute(jobs, workers=2, dask_scheduler=None, advance=lambda: None)
    table: dict[str, list[float]] = {}
    within = []
    for i in range(len(LEAKAGES)):
        m = {r.key: o["metrics"] for r, o in zip(runs, out[i * len(runs) : (i + 1) * len(runs)])}
        rows = [row for row in loaded.rows(m) if row.ratio is not None]
        within.append(sum(abs(row.ratio - 1) <= 0.25 for row in rows))
        for row in rows:
            table.setdefault(row.label, []).append(row.ratio)
    print("heavecomp / thesis at leakage " + " / ".join(f"{x:g}" for x in LEAKAGES) + " m³/(s·Pa)")
    for label, ratios in table.items():
        print(f"  {label}: " + " / ".join(f"{r:.2f}" for r in ratios))
    print(f"within ±25 % (of {len(table)}): " + " / ".join(map(str, within)))


if __name__ == "__main__":
    main()
