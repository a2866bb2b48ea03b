//! The hydraulic plant against the thesis's simulator (§5.4, §5.5.1; numbers.md): the issue's
//! "what it must show" for sine tracking, load, counter-balance valve and leakage.

use heavecomp_core::pid::PidConfig;
use heavecomp_core::pipeline::ControllerConfig;
use heavecomp_sim::plant::hydraulic::HydraulicParams;
use heavecomp_sim::plant::PlantConfig;
use heavecomp_sim::reference::ReferenceConfig;
use heavecomp_sim::{run, RunResult, Scenario};

fn hydraulic(torque_nm: f64, cbv: bool) -> HydraulicParams {
    HydraulicParams::loaded(torque_nm, cbv)
}

/// A 2 rev sine, 20 s, scored from `from_s`, with the thesis simulator's deadband correction
/// (5.286 / 7.145 V, §5.4).
fn sine(
    controller: ControllerConfig,
    plant: HydraulicParams,
    freq_hz: f64,
    from_s: f64,
) -> RunResult {
    let s = Scenario {
        controller,
        plant: PlantConfig::Hydraulic(Box::new(plant)),
        reference: ReferenceConfig::Sine {
            freq_hz,
            amplitude_rev: 2.0,
            offset_rev: 0.0,
        },
        duration_s: Some(20.0),
        score_from_s: Some(from_s),
        ..Default::default()
    };
    // the plant's own deadband, 5.286–7.145 V, is the correction's by default (Scenario::resolve)
    let r = run(&s).unwrap();
    let d = s.resolve().unwrap().valve.deadband.unwrap();
    assert_eq!((d.lower_edge_v, d.upper_edge_v), (5.286, 7.145));
    assert!(r.fault.is_none(), "{:?}", r.fault);
    r
}

fn pid() -> ControllerConfig {
    ControllerConfig::Pid(PidConfig::default())
}

#[test]
fn thesis_pid_tracks_the_sines_within_20_percent_of_the_thesis_simulator() {
    for (f, thesis) in [(0.1, 0.03011), (0.125, 0.04791), (0.15, 0.07126)] {
        let e = sine(pid(), hydraulic(0.0, false), f, 2.0)
            .metrics
            .error_std_rev;
        assert!(
            (e / thesis - 1.0).abs() < 0.2,
            "{f} Hz: {e} vs thesis {thesis}"
        );
    }
}

#[test]
fn without_a_cbv_the_loaded_winch_runs_away_while_lowering() {
    // Fig. 5.27: errors beyond 0.5 rev while the set-point rises (the load's direction)
    let r = sine(
        ControllerConfig::default(),
        hydraulic(1800.0, false),
        0.1,
        0.0,
    );
    let t = &r.trace;
    let worst = t
        .error_rev
        .iter()
        .zip(&t.time_s)
        .filter(|(_, s)| (**s * 0.1 * std::f64::consts::TAU).cos() > 0.0)
        .map(|(e, _)| *e)
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(worst > 0.5, "worst lowering error {worst} rev");
    assert!(
        r.hydraulics.unwrap().cavitation,
        "the feeding line is sucked empty"
    );
}

/// Mean error while the set-point falls (the motor hoists the load) [rev].
fn lifting_mean(r: &RunResult) -> f64 {
    let t = &r.trace;
    let lifting: Vec<f64> = t
        .error_rev
        .iter()
        .zip(&t.time_s)
        .filter(|(_, s)| **s >= 2.0 && (**s * 0.1 * std::f64::consts::TAU).cos() < -0.5)
        .map(|(e, _)| *e)
        .collect();
    lifting.iter().sum::<f64>() / lifting.len() as f64
}

#[test]
fn with_a_cbv_the_mpc_lags_while_lifting_from_leakage_and_the_pid_does_not() {
    let mpc = ControllerConfig::default();
    let unloaded = sine(mpc.clone(), hydraulic(0.0, false), 0.1, 2.0);
    let loaded = sine(mpc.clone(), hydraulic(1800.0, true), 0.1, 2.0);
    let (u, l) = (unloaded.metrics.error_std_rev, loaded.metrics.error_std_rev);
    assert!(l < 1.5 * u, "loaded {l} vs unloaded {u} rev");
    // lifting (negative motion): lagging is a positive error
    let lag = lifting_mean(&loaded) - lifting_mean(&unloaded);
    assert!(lag > 0.002, "lag while lifting {lag} rev");
    let mut tight = hydraulic(1800.0, true);
    tight.motor.internal_leakage_m3_per_s_pa = 0.0;
    let no_leak = sine(mpc, tight, 0.1, 2.0);
    let lag_without = lifting_mean(&no_leak) - lifting_mean(&unloaded);
    assert!(
        lag_without.abs() < 0.4 * lag,
        "without leakage {lag_without} vs {lag} rev"
    );
    // §5.5.1: the PID's integral removes it
    let pu = sine(pid(), hydraulic(0.0, false), 0.1, 2.0)
        .metrics
        .error_std_rev;
    let pl = sine(pid(), hydraulic(1800.0, true), 0.1, 2.0)
        .metrics
        .error_std_rev;
    assert!((pl - pu).abs() < 0.005, "PID loaded {pl} vs unloaded {pu}");
}
