"""`--controller best`: the thesis MPC with the plant's identified model, the parallel integral term
and the recorded tuned values. On the hydraulic plant it must beat the thesis MPC and PID by the
issue's margins where the reproduce table says it does (one predicted preview for all)."""

import math

import numpy as np
import pytest
from heavecomp.api import resolved_scenario, run, scenario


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


def test_best_is_resolved_in_rust_with_the_plants_recorded_model():
    s = resolved_scenario(
        scenario(plant="hydraulic", controller="best", reference="sine", freq_hz=0.1, amplitude_rev=2)
    )
    c = s["controller"]
    assert c["kind"] == "best" and c["profile"] == "default" and c["model"]["source"] == "plant:hydraulic"
    assert c["encoder_counts_per_rev"] == 57_600  # the plant's, for the Kalman filter's position noise
    db = s["valve"]["deadband"]
    # identified on the plant: its valve's 5.286 / 7.145 V overlap; the correction is the model's
    assert abs(db["lower_edge_v"] - 5.286) < 0.05 and abs(db["upper_edge_v"] - 7.145) < 0.05
    assert db == c["model"]["valve"]["deadband"]
    # loaded: identified unloaded, as the thesis did (the same model)
    s2 = resolved_scenario(
        scenario(
            plant="hydraulic", controller="best", load_nm=1800, cbv=True, reference="sine", freq_hz=0.1, amplitude_rev=2
        )
    )
    assert s2["valve"] == s["valve"]
    # an option the user gives stays; the rest is the profile's
    s3 = resolved_scenario(scenario(plant="hydraulic", controller="best", np=9, reference="case", case="a"))
    assert s3["controller"]["np"] == 9 and s3["controller"]["r"] == c["r"]


@pytest.mark.parametrize("kind", ["identified", "hydraulic"])
def test_the_recorded_models_are_what_identification_finds(kind):
    """The models heavecomp-core ships for the simulated plants are what identifying those plants
    gives today (so a change to a plant cannot leave best with a stale model)."""
    from heavecomp import _core
    from heavecomp.identify import identify_plant_model

    recorded = _core.recorded_model({"kind": kind})
    fresh = identify_plant_model({"kind": kind})
    for edge in ("lower_edge_v", "upper_edge_v"):
        assert fresh["valve"]["deadband"][edge] == pytest.approx(recorded["valve"]["deadband"][edge], rel=1e-12)
    np.testing.assert_allclose(fresh["valve"]["gain_table"], recorded["valve"]["gain_table"], rtol=1e-12)
    assert fresh["controller"]["model"] == pytest.approx(recorded["controller"]["model"], rel=1e-12)


def test_best_on_a_modified_plant_is_identified_in_python():
    """A plant whose parameters differ from the recorded ones: Rust alone refuses best (naming the
    model field), the Python API identifies the plant first."""
    from heavecomp import _core
    from heavecomp.errors import ConfigError

    s = scenario(controller="best", reference="case", case="a")
    s["plant"] = {"kind": "identified", "pole_rad_s": 30.0}
    with pytest.raises(ConfigError) as e:
        _core.resolve_scenario(s)
    assert e.value.field == "controller.model"
    r = resolved_scenario(s)
    assert r["controller"]["model"]["source"] == "plant:identified"
    assert r["controller"]["model"] != _core.recorded_model({"kind": "identified"})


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
    stiffness = resolved_scenario(damped)["payload"]["stiffness_n_per_m"]
    assert stiffness == pytest.approx(100e9 * 0.58 * math.pi / 4 * 0.012**2 / 300)
    payload = {
        name: run_scenario(s).payload_metrics.error_std_rev
        for name, s in (
            ("best", damped),
            ("undamped", {**base, "controller": {"kind": "best", "damp_payload": False}}),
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
    from heavecomp import tuned
    from heavecomp.api import best_controller, run_scenario

    short, long_ = best_controller(_cable_run(10.0)), best_controller(_cable_run(300.0))
    for s, profile in ((short, "short-cable"), (long_, "cable")):
        c = resolved_scenario(s)["controller"]
        assert c["profile"] == profile
        assert c["np"] == tuned.RECORDED_PROFILES[profile]["np"]
        assert c["r"] == tuned.RECORDED_PROFILES[profile]["r"]
    best = run_scenario(short).payload_metrics.error_std_rev
    mpc = run_scenario({**_cable_run(10.0), "controller": {"kind": "mpc"}}).payload_metrics.error_std_rev
    assert best < 0.7 * mpc, (best, mpc)
