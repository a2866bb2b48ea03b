"""`--controller best`: the thesis MPC with the plant's identified model, the parallel integral term
and the recorded tuned values. On the hydraulic plant it must beat the thesis MPC and PID by the
issue's margins where the reproduce table says it does (one predicted preview for all)."""

import math

import numpy as np
import pytest
from heavecomp.api import run, scenario


def _err(controller: str, case: str, preview: str) -> float:
    return run(
        plant="hydraulic", controller=controller, reference="case", case=case, preview=preview
    ).metrics.error_std_rev


@pytest.mark.parametrize(("case", "preview"), [("a", "ar"), ("b", "ar-adaptive")])
def test_best_beats_the_thesis_controllers(case, preview):
    # (B was out of reach before tuning: 0.69 × the MPC)
    best, mpc, pid = (_err(c, case, preview) for c in ("best", "mpc", "pid"))
    assert best <= 0.5 * mpc, (best, mpc)
    assert best <= 0.33 * pid, (best, pid)


def test_best_is_the_mpc_with_an_identified_model_and_integral():
    s = scenario(plant="hydraulic", controller="best", reference="sine", freq_hz=0.1, amplitude_rev=2)
    c = s["controller"]
    assert c["kind"] == "mpc" and "integral" in c and c["model"]["corner_rad_s"] > 0
    # the Kalman velocity estimate, its position noise the encoder's quantisation (57 600 counts/rev)
    kf = c["velocity_estimate"]["kalman"]
    assert kf["position_noise_rev"] == pytest.approx(1 / (57_600 * 12**0.5)) and kf["input_noise_v"] > 0
    db = s["valve"]["deadband"]
    # identified on the plant: its valve's 5.286 / 7.145 V overlap
    assert abs(db["lower_edge_v"] - 5.286) < 0.05 and abs(db["upper_edge_v"] - 7.145) < 0.05
    # loaded: identified unloaded, as the thesis did (the same model)
    s2 = scenario(
        plant="hydraulic", controller="best", load_nm=1800, cbv=True, reference="sine", freq_hz=0.1, amplitude_rev=2
    )
    assert s2["valve"] == s["valve"]


def _cable_run(length_m: float, **extra):
    import heavecomp
    from heavecomp.reproduce.registry import cable_plant

    s = heavecomp.scenario(reference="case", case="a", preview="ar-adaptive")
    return {**s, "plant": cable_plant(length_m), **extra}


def test_best_damps_the_payload_on_a_long_cable():
    """On a 300 m cable (bounce 0.78 Hz) the winch heaving with Test Case A: best with the payload
    damping from the tension and the cable profile keeps the payload stiller than the thesis MPC and
    than itself without the damping."""
    import heavecomp
    from heavecomp.api import best_controller, run_scenario

    base = _cable_run(300.0)
    damped = best_controller(base)
    assert damped["payload"]["stiffness_n_per_m"] == pytest.approx(100e9 * 0.58 * math.pi / 4 * 0.012**2 / 300)
    payload = {
        name: run_scenario(s).payload_metrics.error_std_rev
        for name, s in (
            ("best", damped),
            ("undamped", best_controller({**base, "payload": None})),
            ("mpc", {**base, "controller": {"kind": "mpc"}}),
        )
    }
    assert payload["best"] < 0.3 * payload["undamped"], payload
    assert payload["best"] < 0.33 * payload["mpc"], payload
    # a torque load has no payload, and best adds no payload control to it
    r = heavecomp.run(plant="hydraulic", controller="best", reference="case", case="a")
    assert r.payload_metrics is None and np.isnan(r.trace.payload_m).all()


def test_best_takes_the_cable_profiles_by_the_bounce_frequency():
    """A 10 m cable bounces at 4.3 Hz (short-cable profile), a 300 m one at 0.78 Hz (cable profile);
    on the 10 m cable best keeps the payload stiller than the thesis MPC too (the default profile's
    values ring it)."""
    from heavecomp import tune
    from heavecomp.api import best_controller, cable_profile, run_scenario

    short, long_ = best_controller(_cable_run(10.0)), best_controller(_cable_run(300.0))
    assert (cable_profile(short["payload"]), cable_profile(long_["payload"])) == ("short-cable", "cable")
    for s, profile in ((short, "short-cable"), (long_, "cable")):
        assert s["controller"]["np"] == tune.RECORDED_PROFILES[profile]["np"]
        assert s["controller"]["r"] == tune.RECORDED_PROFILES[profile]["r"]
    best = run_scenario(short).payload_metrics.error_std_rev
    mpc = run_scenario({**_cable_run(10.0), "controller": {"kind": "mpc"}}).payload_metrics.error_std_rev
    assert best < 0.7 * mpc, (best, mpc)
