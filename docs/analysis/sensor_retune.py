"""Does retuning `best` for a rounding motion sensor help? (docs/tuning.md, "With a real motion
sensor's resolution").

The default tuning ensemble (heavecomp.reproduce.registry.TUNING_CASES) read through a motion sensor
that rounds the heave to 1 cm and sends it at 20 Hz (``motion.resolution_m``, ``motion.rate_hz``),
searched as ``heavecomp tune`` searches (60 trials, seed 0, starting from the untuned values, then the
default profile's recorded values, then the other profiles'). Prints the objective (geometric mean of
best's error over the thesis MPC's, both scored as the tuner scores, against the set-point the sensor
gives) of the untuned values, the recorded default profile and the search's best, the values it ends
on, and both sets of values' error against the true heave on Test Case A.

Run: ``python docs/analysis/sensor_retune.py``  (about 2 minutes on two cores)
"""

from heavecomp import api
from heavecomp.reproduce.registry import TUNING_CASES
from heavecomp.tune import tune
from heavecomp.tuned import RECORDED_PROFILES

SENSOR = {"resolution_m": 0.01, "rate_hz": 20.0}


def main() -> None:
    cases = {name: {**s, "motion": {**s.get("motion", {}), **SENSOR}} for name, s in TUNING_CASES.items()}
    start = [RECORDED_PROFILES["default"], *(v for k, v in RECORDED_PROFILES.items() if k != "default")]
    res = tune(cases, trials=60, seed=0, start=start)
    recorded = res.objective_at(RECORDED_PROFILES["default"])
    print(f"through a 1 cm, 20 Hz sensor, on {len(cases)} cases: objective untuned {res.untuned_objective:.3f}, ")
    print(f"  the recorded default profile {recorded:.3f}, the search's best {res.objective:.3f}")
    print("  best values: " + ", ".join(f"{k} {v:.4g}" for k, v in res.params.items()))
    print("  per case: " + ", ".join(f"{k} {v:.3f}" for k, v in res.ratios.items()))
    for name, values in (("recorded", RECORDED_PROFILES["default"]), ("retuned", res.params)):
        r = api.run_scenario(api.best_controller(cases["unloaded/a"], tuned=values))
        print(f"  Test Case A against the true heave, {name} values: {r.true_metrics.error_std_rev:.5f} rev")


if __name__ == "__main__":
    main()
