"""Tracking real measured heave (optional: needs ../shared/data)."""

import heavecomp


def test_mpc_beats_pid_on_a_real_wave_record(shared_data):
    f = shared_data / "datawell-2005-07-01-first6h.csv"
    kw = dict(reference="heave-file", heave_file=f, duration_s=450, score_from_s=120, score_to_s=240)
    mpc = heavecomp.run(controller="mpc", **kw).metrics
    pid = heavecomp.run(controller="pid", **kw).metrics
    assert mpc.n_scored == 2401
    assert mpc.error_std_rev < pid.error_std_rev


def test_cdip_record_with_gaps_needs_fill_gaps(shared_data):
    f = shared_data / "cdip067-2020-12-25.csv"
    try:
        heavecomp.run(reference="heave-file", heave_file=f)
    except heavecomp.DataError as e:
        assert "missing sample" in str(e)
    else:
        raise AssertionError("the -999.99 sentinel must not be used as heave")
    r = heavecomp.run(reference="heave-file", heave_file=f, fill_gaps=True, duration_s=600)
    assert r.metrics.error_max_abs_rev < 0.5
