//! The runtime and the HIL plant in simulated time (heavecomp_hil::sim): repeatable to the bit, and
//! the runtime running `best` agrees with the offline run of the same scenario.

use heavecomp_hil::from_scenario::{hil_config, rt_config, Sensor};
use heavecomp_hil::sim;
use heavecomp_rt::config::MotionFormat;
use heavecomp_sim::Scenario;

mod common;
use common::rig_key;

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
        rt_config(&s, TSS1_20HZ, &rig_key()).unwrap(),
        hil_config(&s, TSS1_20HZ, &rig_key()).unwrap(),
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
        rt_config(&s, TSS1_20HZ, &rig_key()).unwrap(),
        hil_config(&s, TSS1_20HZ, &rig_key()).unwrap(),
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

/// The payload on a 300 m cable (hydraulic plant with the CBV, Test Case A from a 200 Hz TSS1 ship,
/// smoothed over 20 samples): the runtime's thesis MPC with the ar-adaptive preview damps it from
/// the cable tension as the offline simulation of the same scenario does; with the load cell lost
/// from 1 s it falls back to drum tracking, says so, and the payload moves more.
#[test]
fn the_runtime_damps_the_payload_as_offline_and_falls_back_without_a_load_cell() {
    use heavecomp_hil::plant::HilFaults;
    const RUN: f64 = 30.0;
    let s: Scenario = serde_json::from_str(
        r#"{"plant": {"kind": "hydraulic", "load": {"kind": "cable", "length_m": 300.0}, "cbv": {"enabled": true}},
            "controller": {"kind": "mpc"}, "preview": {"predicted": "ar-adaptive"},
            "reference": {"kind": "case", "case": "a"}, "duration_s": 30.0, "score_from_s": 10.0,
            "motion": {"resolution_m": 0.01, "rate_hz": 200.0, "smoothing_samples": 20}}"#,
    )
    .unwrap();
    let mut s = s;
    let cable = heavecomp_sim::plant::hydraulic::load::CableParams {
        length_m: 300.0,
        ..Default::default()
    };
    s.payload = Some(cable.payload_compensation());
    let sensor = Sensor {
        format: MotionFormat::Tss1,
        rate_hz: 200.0,
        smoothing_samples: Some(20),
    };
    let rt = rt_config(&s, sensor, &rig_key()).unwrap();
    let payload = |lost: Option<[f64; 2]>| {
        let mut hil = hil_config(&s, sensor, &rig_key()).unwrap();
        hil.faults = HilFaults {
            tension_lost_s: lost,
            ..Default::default()
        };
        let (summary, plant) = sim::run(&rt, &hil).unwrap();
        (summary, plant.heave.unwrap().payload_std_rev.unwrap())
    };
    let (rt_damped, damped) = payload(None);
    let (rt_lost, lost) = payload(Some([1.0, RUN + 1.0]));
    let offline = heavecomp_sim::run(&s)
        .unwrap()
        .payload_metrics
        .unwrap()
        .error_std_rev;
    eprintln!("payload std: runtime damped {damped}, load cell lost {lost}, offline {offline} rev");
    assert!(
        (damped / offline - 1.0).abs() < 0.05,
        "runtime {damped} vs offline {offline} rev"
    );
    // (the runtime takes control at its start by a transfer, so the undamped cable is not set
    // ringing by a lurch either)
    assert!(
        damped < 0.8 * lost,
        "damped {damped} vs undamped {lost} rev"
    );
    assert_eq!(rt_damped.undamped_periods, 0, "{rt_damped:?}");
    assert!(
        rt_lost.undamped_periods as f64 > (RUN - 2.0) * 20.0,
        "{rt_lost:?}"
    );
}

/// The operator lowers the line at 0.2 m/s from 10 s to 40 s while the winch compensates a
/// 0.1 Hz, 0.5 m heave (identified plant, thesis MPC, hold preview, TSS1 at 20 Hz): the plant relays
/// the joystick in its feedback (version 4), the runtime adds it to the set-point, previewed held,
/// and its tracking about the commanded line agrees with the offline run of the same scenario.
#[test]
fn the_runtime_pays_out_the_operators_command_as_offline() {
    let s: Scenario = serde_json::from_str(
        r#"{"controller": {"kind": "mpc"}, "preview": "hold",
            "reference": {"kind": "sine", "freq_hz": 0.1, "amplitude_rev": 0.3916},
            "duration_s": 60.0, "score_from_s": 5.0, "motion": {"resolution_m": 0.01},
            "operator": {"pay_out_mps": [[10.0, 0.2], [40.0, 0.0]]}}"#,
    )
    .unwrap();
    let (rt, hil) = (
        rt_config(&s, TSS1_20HZ, &rig_key()).unwrap(),
        hil_config(&s, TSS1_20HZ, &rig_key()).unwrap(),
    );
    assert!(hil.operator.is_some());
    let (summary, plant) = sim::run(&rt, &hil).unwrap();
    let on_the_machine = plant.heave.unwrap().error_std_rev;
    let offline = heavecomp_sim::run(&s).unwrap();
    let offline_true = offline.true_metrics.unwrap().error_std_rev;
    // the line really was paid out: 6 m in 30 s
    let paid_m = (offline.trace.reference_rev[1199] - offline.trace.reference_rev[0])
        * heavecomp_core::units::M_PER_REV;
    assert!((paid_m - 6.0).abs() < 0.6, "{paid_m} m");
    let ratio = on_the_machine / offline_true;
    eprintln!("operator: runtime {on_the_machine:.6} rev, offline {offline_true:.6} rev, ratio {ratio:.4}");
    assert!((0.9..=1.1).contains(&ratio), "{ratio}: {summary:?}");
    assert!(summary.rejected.is_empty() || !summary.rejected.contains_key("feedback.field"));
    // with the line limited to 2 m the runtime slows and stops there, as offline does
    let mut limited = s.clone();
    limited.operator.as_mut().unwrap().limits = Some(heavecomp_core::operator::LineLimits {
        min_m: 0.0,
        max_m: 2.0,
        slow_down_m: 0.5,
    });
    let rt = rt_config(&limited, TSS1_20HZ, &rig_key()).unwrap();
    assert!(rt.operator.limits.is_some());
    let hil = hil_config(&limited, TSS1_20HZ, &rig_key()).unwrap();
    let (_, plant) = sim::run(&rt, &hil).unwrap();
    let offline = heavecomp_sim::run(&limited).unwrap();
    let paid_m = (offline.trace.reference_rev[1199] - offline.trace.reference_rev[0])
        * heavecomp_core::units::M_PER_REV;
    assert!(paid_m < 2.1, "{paid_m} m");
    let ratio = plant.heave.unwrap().error_std_rev / offline.true_metrics.unwrap().error_std_rev;
    assert!((0.9..=1.1).contains(&ratio), "limited: {ratio}");
}

/// A landing on the HIL rig (simulated time): best lowers the 903 kg payload on 300 m of cable at
/// 0.2 m/s through a Hs 2.5 m sea (the plant relays the joystick), it touches down on the seabed
/// 6 m below, the operator stops, and the plant's mode selector asks for constant tension at
/// 3 kN: the runtime takes it and holds the cable taut at about that while the ship heaves, the
/// payload resting on the seabed.
#[test]
fn the_runtime_lands_a_payload_and_holds_it_in_constant_tension() {
    let s = landing_scenario();
    let (mut rt, hil) = (
        rt_config(&s, TSS1_20HZ, &rig_key()).unwrap(),
        hil_config(&s, TSS1_20HZ, &rig_key()).unwrap(),
    );
    assert!(hil.seabed.is_some() && rt.modes.is_some());
    let path = std::env::temp_dir().join(format!("heavecomp-landing-{}.jsonl", std::process::id()));
    rt.telemetry.path = Some(path.clone());
    let (summary, plant) = sim::run(&rt, &hil).unwrap();
    let touchdown = plant.touchdown.expect("the payload reaches the seabed");
    eprintln!("HIL landing: {touchdown:?}; runtime {summary:?}");
    assert!((55.0..65.0).contains(&touchdown.time_s), "{touchdown:?}");
    assert!(touchdown.speed_mps < 0.3, "{touchdown:?}");
    // the offline run of the same scenario lands about as fast
    let offline = heavecomp_sim::run(&s).unwrap().touchdown.unwrap();
    eprintln!("offline: {offline:?}");
    assert!((touchdown.speed_mps - offline.speed_mps).abs() < 0.1);
    let ticks: Vec<serde_json::Value> = std::fs::read_to_string(&path)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    let told = ticks.iter().find(|r| r["event"] == "mode_request").unwrap();
    assert_eq!(
        (told["to"].as_str(), told["outcome"].as_str()),
        (Some("constant_tension"), Some("accepted"))
    );
    let held: Vec<f64> = ticks
        .iter()
        .filter(|r| r["operating"] == "constant_tension" && r["t_s"].as_f64().unwrap() > 80.0)
        .map(|r| r["tension_n"].as_f64().unwrap())
        .collect();
    assert!(held.len() > 300);
    let mean = held.iter().sum::<f64>() / held.len() as f64;
    eprintln!(
        "CT tension from 80 s: mean {mean:.0} N, min {:.0}, max {:.0}",
        held.iter().cloned().fold(f64::INFINITY, f64::min),
        held.iter().cloned().fold(0.0, f64::max)
    );
    assert!((mean - 3000.0).abs() < 500.0, "{mean}");
    assert!(
        held.iter().all(|&t| t > 500.0),
        "the cable never goes slack in CT"
    );
}

/// The landing of [`the_runtime_lands_a_payload_and_holds_it_in_constant_tension`]: the scenario
/// file users run.
fn landing_scenario() -> Scenario {
    toml::from_str(include_str!("../../../examples/scenarios/landing.toml")).unwrap()
}
