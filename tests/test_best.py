"""`--controller best`: the thesis MPC with the plant's identified model and the parallel integral
term. On the hydraulic plant it must beat the thesis MPC and PID by the issue's margins where the
reproduce table says it does (Test Case A, unloaded, one AR preview for all)."""

from heavecomp.api import run, scenario


def _err(controller: str) -> float:
    return run(plant="hydraulic", controller=controller, reference="case", case="a", preview="ar").metrics.error_std_rev


def test_best_beats_the_thesis_controllers_on_case_a():
    best, mpc, pid = _err("best"), _err("mpc"), _err("pid")
    assert best <= 0.5 * mpc, (best, mpc)
    assert best <= 0.33 * pid, (best, pid)


def test_best_is_the_mpc_with_an_identified_model_and_integral():
    s = scenario(plant="hydraulic", controller="best", reference="sine", freq_hz=0.1, amplitude_rev=2)
    c = s["controller"]
    assert c["kind"] == "mpc" and "integral" in c and c["model"]["corner_rad_s"] > 0
    db = s["valve"]["deadband"]
    # identified on the plant: its valve's 5.286 / 7.145 V overlap
    assert abs(db["lower_edge_v"] - 5.286) < 0.05 and abs(db["upper_edge_v"] - 7.145) < 0.05
    # loaded: identified unloaded, as the thesis did (the same model)
    s2 = scenario(
        plant="hydraulic", controller="best", load_nm=1800, cbv=True, reference="sine", freq_hz=0.1, amplitude_rev=2
    )
    assert s2["valve"] == s["valve"]
