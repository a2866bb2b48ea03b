//! What the runtime's telemetry says, in simulated time (heavecomp_hil::sim), so every period is
//! exact and the tests do not depend on the machine's load: each fault is named by its hold and the
//! valve is neutral in that very period; a plant hold keeps the heave predictor warm and a motion
//! dropout restarts it; a fast sensor's heave is smoothed. The runtime (20 Hz) runs against the
//! identified plant and a ship heaving 0.6 m at 0.1 Hz (TSS1 at 20 Hz), over the authenticated
//! plant protocol.

use heavecomp_core::mru::tss1;
use heavecomp_hil::plant::{HilConfig, HilFaults};
use heavecomp_hil::sim::{Port, SimRig};
use heavecomp_rt::config::RtConfig;
use heavecomp_rt::runtime::{self, Summary};
use serde_json::Value;
use std::net::SocketAddr;
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;

mod common;
use common::{rig_key, sine_ship};

/// The faulty sensor's address: the runtime pins 127.0.0.1, any port, and the rig's ship sends from
/// port 40000, whose datagrams a lost window drops.
const SENSOR: &str = "127.0.0.1:40001";
const PERIOD: f64 = 0.05;

/// The sensor of the tests built from a scenario: TSS1 at the loop's 20 Hz.
const TSS1_20HZ: heavecomp_hil::from_scenario::Sensor = heavecomp_hil::from_scenario::Sensor {
    format: heavecomp_rt::config::MotionFormat::Tss1,
    rate_hz: 20.0,
    smoothing_samples: None,
};

fn telemetry_path(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("heavecomp-telemetry-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(format!("{name}.jsonl"))
}

/// The runtime's configuration (`extra` TOML appended) and the plant's, with the ship's heave
/// unless `ship` is false.
fn configs(run_s: f64, extra: &str, telemetry: &Path, ship: bool) -> (RtConfig, HilConfig) {
    let mut rt = RtConfig::from_toml(&format!(
        "rate_hz = 20.0\nduration_s = {run_s}\n[motion]\nformat = \"tss1\"\n\
         [plant]\nkey_file = {:?}\n{extra}",
        rig_key()
    ))
    .unwrap();
    rt.telemetry.path = Some(telemetry.into());
    let hil = HilConfig {
        duration_s: Some(run_s + 0.1),
        key_file: Some(rig_key()),
        heave: ship.then(sine_ship),
        ..Default::default()
    };
    (rt, hil)
}

fn run(rt: &RtConfig, hil: &HilConfig, probe: impl FnOnce(&mut SimRig)) -> Summary {
    let mut rig = SimRig::new(rt, hil).unwrap();
    probe(&mut rig);
    runtime::run_with(rt, &mut rig, &AtomicBool::new(false)).unwrap()
}

fn lines(path: &Path) -> Vec<Value> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

fn tss1(heave_m: f64, valid: bool) -> Vec<u8> {
    let mut m = [0u8; 27];
    tss1::format(heave_m, 0.0, 0.0, valid, &mut m);
    m.to_vec()
}

fn sensor() -> SocketAddr {
    SENSOR.parse().unwrap()
}

/// The sensor's messages over [from, to) replaced by `dg` (every period).
fn replace_motion(rig: &mut SimRig, from: f64, to: f64, dg: impl Fn(f64) -> Vec<u8>) {
    rig.lose_motion([from, to - 1e-9]);
    let mut t = from;
    while t < to - 1e-9 {
        rig.inject(t, Port::Motion, sensor(), &dg(t));
        t += PERIOD;
    }
}

fn heave_at(t: f64) -> f64 {
    0.6 * (std::f64::consts::TAU * 0.1 * t).sin()
}

#[test]
fn every_fault_is_named_and_the_valve_is_neutral_in_the_period_it_is_seen() {
    const RUN: f64 = 14.0;
    let path = telemetry_path("faults");
    let (rt, mut hil) = configs(RUN, "[control.controller]\nkind = \"pid\"\n", &path, true);
    hil.faults = HilFaults {
        freeze_encoder_s: Some([9.0, 10.2]),
        restart_at_s: Some(12.0),
        ..Default::default()
    };
    let summary = run(&rt, &hil, |rig| {
        rig.lose_motion([3.0, 3.6 - 1e-9]); // a dropout
        replace_motion(rig, 4.5, 5.1, |_| b":00 garbage \xff\xfe".to_vec());
        replace_motion(rig, 5.9, 6.5, |t| {
            let mut m = tss1(heave_at(t), true);
            m[9..12].copy_from_slice(b"nan"); // a NaN heave in a well-framed message
            m
        });
        replace_motion(rig, 7.3, 7.6, |t| tss1(heave_at(t), false)); // the sensor's own flag
    });
    let lines = lines(&path);
    let ticks: Vec<&Value> = lines
        .iter()
        .filter(|v| v.get("k").is_some() && v.get("event").is_none())
        .collect();
    let transitions: Vec<&Value> = lines
        .iter()
        .filter(|v| v["event"] == "transition")
        .collect();
    assert_eq!(ticks.len() as f64, RUN * 20.0);
    // the first hold of `reason` at or after `from_s`: its time, and the valve neutral in its period
    let hold = |reason: &str, from_s: f64| {
        let tr = transitions
            .iter()
            .find(|t| t["to"]["reason"] == reason && t["t_s"].as_f64().unwrap() >= from_s - 1e-9)
            .unwrap_or_else(|| panic!("no hold for {reason} after {from_s} s: {transitions:?}"));
        let k = tr["k"].as_u64().unwrap();
        let tick = ticks.iter().find(|x| x["k"].as_u64() == Some(k)).unwrap();
        assert_eq!(
            tick["valve_v"].as_f64(),
            Some(6.0),
            "{reason} at {from_s} s"
        );
        tr["t_s"].as_f64().unwrap()
    };
    let timeout = rt.failsafe.motion_timeout_s;
    // a silent sensor, garbage and a NaN heave: no valid sample for the timeout, seen the next period
    for from in [3.0, 4.5, 5.9] {
        let at = hold("motion_silent", from);
        assert!(
            at <= from + timeout + PERIOD + 1e-9,
            "{from}: held at {at} s"
        );
    }
    // the sensor's invalid flag: the first flagged message's period
    assert!((hold("motion_invalid", 7.3) - 7.3).abs() < 1e-9);
    // a frozen encoder while the valve drives: after frozen_after_s without a count (the first
    // period of the freeze still sees the last count)
    let frozen = hold("encoder_frozen", 9.0);
    let by = 9.0 + rt.failsafe.frozen_after_s + 2.0 * PERIOD + 1e-9;
    assert!(frozen <= by, "frozen seen at {frozen} s");
    // no control while it stays frozen: the valve is not driven blind again
    let run_at = |t: &&&Value| t["to"]["mode"] == "run";
    assert!(
        !transitions
            .iter()
            .filter(run_at)
            .any(|t| (frozen..10.2).contains(&t["t_s"].as_f64().unwrap())),
        "resumed on a frozen encoder: {transitions:?}"
    );
    // the plant's restart: the period its first feedback arrives
    assert!(hold("plant_restart", 12.0) <= 12.0 + PERIOD + 1e-9);
    // and after each fault, control again
    for after in [3.6, 5.1, 6.5, 7.6, 10.2, 12.0] {
        assert!(
            transitions
                .iter()
                .filter(run_at)
                .any(|t| t["t_s"].as_f64().unwrap() > after),
            "no resume after {after} s"
        );
    }
    // every bad datagram counted by its reason
    for reason in ["motion.field", "motion.flagged_invalid"] {
        assert!(
            summary.rejected.get(reason).copied().unwrap_or(0) > 0,
            "{reason}: {:?}",
            summary.rejected
        );
    }
    let framing = ["motion.truncated", "motion.framing"]
        .iter()
        .filter_map(|r| summary.rejected.get(*r))
        .sum::<u64>();
    assert!(framing > 0, "{:?}", summary.rejected);
    // the last line is the summary, as returned
    let last = lines.last().unwrap();
    assert_eq!(
        last["summary"]["periods"].as_u64(),
        Some(summary.periods),
        "{last}"
    );
}

/// A hold for the plant (a restart) keeps the heave predictor warm; a break in the motion stream
/// (a dropout) restarts its warm-up. The telemetry's `preview` says which.
#[test]
fn only_a_motion_dropout_resets_the_heave_predictor() {
    const RUN: f64 = 10.0;
    let path = telemetry_path("warm");
    // an AR that is ready within a few seconds
    let preview = "preview = {predicted = {kind = \"ar\", order = 4, fit_window_s = 4.0, \
                   refit_s = 0.5, max_horizon_s = 1.0}}\n";
    let (mut rt, mut hil) = configs(RUN, "", &path, true);
    rt.preview = RtConfig::from_toml(&format!(
        "{preview}[plant]\ninsecure_v1 = true\n[motion]\nformat = \"tss1\"\n"
    ))
    .unwrap()
    .preview;
    hil.faults.restart_at_s = Some(6.0);
    run(&rt, &hil, |rig| rig.lose_motion([8.0, 8.5 - 1e-9]));
    let lines = lines(&path);
    // the predictor's state in the first period of Run after `from_s`
    let first_run_after = |from_s: f64| {
        let resume = lines
            .iter()
            .find(|v| {
                v["event"] == "transition"
                    && v["to"]["mode"] == "run"
                    && v["t_s"].as_f64().unwrap() > from_s
            })
            .unwrap_or_else(|| panic!("no resume after {from_s} s"));
        let k = resume["k"].as_u64();
        let tick = lines
            .iter()
            .find(|v| v.get("event").is_none() && v["k"].as_u64() == k)
            .unwrap();
        tick["preview"].as_str().unwrap().to_string()
    };
    let before = lines
        .iter()
        .find(|v| v.get("event").is_none() && v["t_s"].as_f64().is_some_and(|t| t > 5.6))
        .unwrap();
    assert_eq!(before["preview"], "ready", "{before}");
    assert_eq!(first_run_after(6.0), "ready");
    assert_eq!(first_run_after(8.0), "warming_up");
}

/// A 200 Hz sensor whose heave flips between 0.10 and 0.12 m at every sample, read by the 20 Hz
/// loop: without smoothing each period's heave is one of the two; smoothed over 20 samples it is
/// the line through them, 0.11 m within Σ(−1)ⁱwᵢ · 0.01 m = 1.4 mm.
#[test]
fn the_runtime_smooths_a_fast_sensors_heave() {
    const RUN: f64 = 2.0;
    let worst = |n: usize| {
        let path = telemetry_path(&format!("smooth-{n}"));
        let (mut rt, hil) = configs(RUN, "", &path, false);
        rt.motion.smoothing_samples = n;
        run(&rt, &hil, |rig| {
            for k in 0..(RUN * 200.0) as u64 {
                let h = if k % 2 == 0 { 0.10 } else { 0.12 };
                rig.inject(k as f64 * 0.005, Port::Motion, sensor(), &tss1(h, true));
            }
        });
        let heaves: Vec<f64> = lines(&path)
            .iter()
            .filter(|l| l["t_s"].as_f64().is_some_and(|t| t > 0.5))
            .filter_map(|l| l["heave_m"].as_f64())
            .collect();
        assert!(heaves.len() > 20, "{}", heaves.len());
        heaves.iter().fold(0.0f64, |a, h| a.max((h - 0.11).abs()))
    };
    let (raw, smoothed) = (worst(1), worst(20));
    assert!((raw - 0.01).abs() < 1e-9, "unsmoothed: {raw} m from 0.11");
    assert!(smoothed < 0.002, "smoothed: {smoothed} m from 0.11");
}

/// The plant's mode selector goes to manual at 20 s and back to AHC at 35 s (identified plant,
/// thesis MPC, a 0.1 Hz, 0.5 m heave, hold preview, from a scenario): the plant relays it in its
/// feedback, the runtime tells each switch once, stops compensating in manual (its valve commands
/// inside the deadband) and resumes in AHC; with the configured bumpless transfer its controller
/// command steps less than with τ = 0.
#[test]
fn the_runtime_switches_modes_on_the_plants_request_without_a_bump() {
    use heavecomp_hil::from_scenario::{hil_config, rt_config};
    let sensor = TSS1_20HZ;
    let run_with = |tau: f64| {
        let s: heavecomp_sim::Scenario = serde_json::from_str(&format!(
            r#"{{"controller": {{"kind": "mpc"}}, "preview": "hold",
                "reference": {{"kind": "sine", "freq_hz": 0.1, "amplitude_rev": 0.3916}},
                "duration_s": 50.0, "motion": {{"resolution_m": 0.01}},
                "modes": {{"transfer_time_s": {tau}}},
                "mode_requests": [[20.0, "manual"], [35.0, "ahc"]]}}"#
        ))
        .unwrap();
        let mut rt = rt_config(&s, sensor, &rig_key()).unwrap();
        let hil = hil_config(&s, sensor, &rig_key()).unwrap();
        let path = telemetry_path(&format!("modes-{tau}"));
        rt.telemetry.path = Some(path.clone());
        let summary = run(&rt, &hil, |_| {});
        assert!(
            !summary.rejected.keys().any(|k| k.starts_with("mode")),
            "{summary:?}"
        );
        lines(&path)
    };
    let smooth = run_with(1.0);
    let told: Vec<_> = smooth
        .iter()
        .filter(|r| r["event"] == "mode_request")
        .map(|r| {
            (
                r["t_s"].as_f64().unwrap(),
                r["to"].as_str().unwrap().to_owned(),
            )
        })
        .collect();
    assert_eq!(told.len(), 2, "{told:?}");
    assert!((told[0].0 - 20.0).abs() < 0.06 && told[0].1 == "manual");
    assert!((told[1].0 - 35.0).abs() < 0.06 && told[1].1 == "ahc");
    let ticks = |recs: &[Value], from: f64, to: f64| -> Vec<(f64, f64, f64)> {
        recs.iter()
            .filter(|r| r["model_v"].is_number())
            .map(|r| {
                (
                    r["t_s"].as_f64().unwrap(),
                    r["model_v"].as_f64().unwrap(),
                    r["valve_v"].as_f64().unwrap(),
                )
            })
            .filter(|(t, _, _)| (from..to).contains(t))
            .collect()
    };
    let manual = ticks(&smooth, 27.0, 35.0);
    assert!(manual.len() > 100);
    assert!(
        manual.iter().all(|m| (5.3..7.2).contains(&m.2)),
        "manual: the winch is still"
    );
    assert!(
        ticks(&smooth, 40.0, 50.0)
            .iter()
            .any(|m| !(5.3..7.2).contains(&m.2)),
        "AHC resumes"
    );
    let step = |recs: &[Value]| {
        ticks(recs, 19.95, 25.0)
            .windows(2)
            .map(|w| (w[1].1 - w[0].1).abs())
            .fold(0.0, f64::max)
    };
    let (s, a) = (step(&smooth), step(&run_with(0.0)));
    eprintln!("AHC → manual on the runtime: largest controller-command step {s:.3} V bumpless, {a:.3} V abrupt");
    // (the MPC weighs its command's steps itself: the abrupt step is already small)
    assert!(s < 0.7 * a, "{s} vs {a}");
}

/// The runtime's line guard (`[safety]`, from a scenario): the operator pays out 0.4 m/s towards
/// a 2 m end limit while the winch compensates a ±0.5 m heave (identified plant, thesis MPC); the
/// drum's line stops at the limit with the compensation in it, and the telemetry says when.
#[test]
fn the_runtimes_end_limit_holds_the_compensated_line() {
    use heavecomp_hil::from_scenario::{hil_config, rt_config};
    let sensor = TSS1_20HZ;
    let s: heavecomp_sim::Scenario = serde_json::from_str(
        r#"{"controller": {"kind": "mpc"}, "preview": "hold",
            "reference": {"kind": "sine", "freq_hz": 0.1, "amplitude_rev": 0.3916},
            "duration_s": 30.0, "motion": {"resolution_m": 0.01},
            "operator": {"pay_out_mps": [[2.0, 0.4]]},
            "safety": {"max_line_m": 2.0}}"#,
    )
    .unwrap();
    let mut rt = rt_config(&s, sensor, &rig_key()).unwrap();
    assert!(rt.safety.is_some());
    let hil = hil_config(&s, sensor, &rig_key()).unwrap();
    let path = telemetry_path("end-limit");
    rt.telemetry.path = Some(path.clone());
    run(&rt, &hil, |_| {});
    let recs = lines(&path);
    let most = recs
        .iter()
        .filter_map(|r| r["position_rev"].as_f64())
        .fold(f64::MIN, f64::max)
        * heavecomp_core::units::M_PER_REV;
    assert!((1.9..2.08).contains(&most), "{most} m");
    let first = recs
        .iter()
        .find(|r| r["event"] == "guard" && r["at_limit"] == true)
        .expect("the guard tells the limit");
    assert!(first["t_s"].as_f64().unwrap() > 5.0);
}

/// The runtime's layered drum (`drum`, from a scenario): paying out 25 m from a full 5-layer drum,
/// its set-point in revolutions is the drum's own, as the offline run's is, and not the testbed
/// drum's (the HIL plant here keeps its single layer: this checks the runtime's conversion).
#[test]
fn the_runtimes_set_point_follows_the_drums_layers() {
    use heavecomp_hil::from_scenario::{hil_config, rt_config};
    let sensor = TSS1_20HZ;
    let s: heavecomp_sim::Scenario = serde_json::from_str(
        r#"{"controller": {"kind": "mpc"}, "preview": "hold",
            "reference": {"kind": "sine", "freq_hz": 0.1, "amplitude_rev": 0.3916},
            "duration_s": 32.0, "motion": {"resolution_m": 0.01},
            "operator": {"pay_out_mps": [[2.0, 1.0], [27.0, 0.0]]},
            "drum": {"layers": 5}}"#,
    )
    .unwrap();
    let mut rt = rt_config(&s, sensor, &rig_key()).unwrap();
    assert!(rt.drum.is_some());
    let hil = hil_config(&s, sensor, &rig_key()).unwrap();
    let path = telemetry_path("drum");
    rt.telemetry.path = Some(path.clone());
    run(&rt, &hil, |_| {});
    let at_30 = lines(&path)
        .iter()
        .find(|r| r["t_s"].as_f64().is_some_and(|t| (t - 30.0).abs() < 1e-6))
        .and_then(|r| r["setpoint_rev"].as_f64())
        .unwrap();
    let offline = heavecomp_sim::run(&s).unwrap().trace.reference_rev[600];
    let testbed = 25.0 / heavecomp_core::units::M_PER_REV;
    assert!(
        (at_30 - offline).abs() < 0.1,
        "runtime {at_30} rev, offline {offline} rev"
    );
    assert!(
        testbed - at_30 > 2.0,
        "{at_30} rev against the testbed drum's {testbed}"
    );
}
