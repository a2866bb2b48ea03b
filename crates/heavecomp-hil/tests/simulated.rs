//! The runtime and the HIL plant in simulated time (heavecomp_hil::sim): repeatable to the bit, and
//! the runtime running `best` agrees with the offline run of the same scenario.

use heavecomp_hil::from_scenario::{hil_config, rt_config, Sensor};
use heavecomp_hil::sim;
use heavecomp_rt::config::MotionFormat;
use heavecomp_sim::Scenario;

/// best on the hydraulic plant following a 0.1 Hz, 1 m heave for 60 s, scored from 20 s, the
/// set-point held (a runtime cannot see the future), a TSS1 sensor (1 cm) at the loop's 20 Hz.
fn scenario() -> Scenario {
    serde_json::from_str(
        r#"{"plant": {"kind": "hydraulic"}, "controller": {"kind": "best"}, "preview": "hold",
            "reference": {"kind": "sine", "freq_hz": 0.1, "amplitude_rev": 0.7833},
            "duration_s": 60.0, "score_from_s": 20.0, "motion": {"resolution_m": 0.01}}"#,
    )
    .unwrap()
}

const TSS1_20HZ: Sensor = Sensor {
    format: MotionFormat::Tss1,
    rate_hz: 20.0,
    smoothing_samples: None,
};

#[test]
fn a_simulated_run_repeats_to_the_bit() {
    let s = scenario();
    let (rt, hil) = (
        rt_config(&s, TSS1_20HZ).unwrap(),
        hil_config(&s, TSS1_20HZ).unwrap(),
    );
    let a = sim::run(&rt, &hil).unwrap();
    let b = sim::run(&rt, &hil).unwrap();
    assert_eq!(a, b);
    assert_eq!(a.0.periods, 1200);
    assert_eq!(a.0.missed_deadlines, 0);
    // one start-up hold, then control to the end
    assert_eq!(
        a.0.transitions.get("run"),
        Some(&1),
        "{:?}",
        a.0.transitions
    );
}

#[test]
fn best_on_the_runtime_agrees_with_the_offline_run() {
    let s = scenario();
    let (rt, hil) = (
        rt_config(&s, TSS1_20HZ).unwrap(),
        hil_config(&s, TSS1_20HZ).unwrap(),
    );
    assert_eq!(rt.control.controller.name(), "best");
    let (_, plant) = sim::run(&rt, &hil).unwrap();
    let on_the_machine = plant.heave.unwrap().error_std_rev;
    let offline = heavecomp_sim::run(&s).unwrap();
    let offline_true = offline.true_metrics.unwrap().error_std_rev;
    let ratio = on_the_machine / offline_true;
    eprintln!(
        "best: runtime {on_the_machine:.6} rev, offline {offline_true:.6} rev, ratio {ratio:.4}"
    );
    assert!(
        (0.99..=1.01).contains(&ratio),
        "runtime {on_the_machine} rev vs offline {offline_true} rev: {ratio}"
    );
}
