//! The runtime against the HIL plant on real loopback sockets, at real time. Only what does not
//! depend on the machine's load is asserted in `make test` (the datagrams flow, authenticated, in
//! both directions); the timing and accuracy on sockets are the acceptance script's
//! (`examples/rt/hil-acceptance.sh` runs the ignored tests here). The same runtime in simulated
//! time, exact and repeatable, is checked by tests/fault_matrix.rs, tests/telemetry.rs and
//! tests/simulated.rs.

use heavecomp_core::mru::tss1;
use heavecomp_hil::plant::{self as hil, HilConfig, HilFaults};
use heavecomp_rt::config::RtConfig;
use heavecomp_rt::runtime;
use serde_json::Value;
use std::net::UdpSocket;
use std::sync::atomic::AtomicBool;
use std::time::{Duration, Instant};

mod common;
use common::rig_key;

fn ports() -> (u16, u16, u16) {
    // distinct per process, so parallel test binaries do not collide
    let base = 20_000 + (std::process::id() % 15_000) as u16 * 3;
    (base, base + 1, base + 2)
}

/// The runtime (PID, 20 Hz, TSS1) on these ports, authenticated with the rig's key.
fn config(motion: u16, feedback: u16, command: u16, telemetry: &std::path::Path) -> RtConfig {
    RtConfig::from_toml(&format!(
        r#"
rate_hz = 20.0
[motion]
bind = "127.0.0.1:{motion}"
format = "tss1"
[plant]
bind = "127.0.0.1:{feedback}"
command_to = "127.0.0.1:{command}"
key_file = {:?}
[control.controller]
kind = "pid"
[telemetry]
path = "{}"
"#,
        rig_key(),
        telemetry.display()
    ))
    .unwrap()
}

/// The HIL plant answering `config`'s runtime, with the same key.
fn plant(feedback: u16, command: u16, run_s: f64) -> HilConfig {
    HilConfig {
        bind: format!("127.0.0.1:{command}"),
        feedback_to: format!("127.0.0.1:{feedback}"),
        duration_s: Some(run_s + 0.5),
        key_file: Some(rig_key()),
        ..Default::default()
    }
}

/// Runs the HIL plant, the motion sensor and the runtime together; the runtime's summary.
fn rig(hil_cfg: &HilConfig, sensor: impl FnOnce() + Send, cfg: &RtConfig) -> runtime::Summary {
    let stop = AtomicBool::new(false);
    std::thread::scope(|sc| {
        let h = sc.spawn(|| hil::run(hil_cfg, &stop).unwrap());
        let m = sc.spawn(sensor);
        let s = runtime::run(cfg, &stop).unwrap();
        m.join().unwrap();
        h.join().unwrap();
        s
    })
}

/// The telemetry file's JSON lines.
fn telemetry_lines(path: &std::path::Path) -> Vec<Value> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

/// A clean motion sensor: the 0.1 Hz, 0.6 m heave at 20 Hz for `run_s`, silent over `dropout`.
fn sine_sensor(to: u16, run_s: f64, dropout: Option<[f64; 2]>) {
    let s = UdpSocket::bind("127.0.0.1:0").unwrap();
    let t0 = Instant::now();
    for k in 0..=(run_s * 20.0).round() as u64 {
        let t = k as f64 * 0.05;
        if let Some(d) = (t0 + Duration::from_secs_f64(t)).checked_duration_since(Instant::now()) {
            std::thread::sleep(d);
        }
        if dropout.is_some_and(|[a, b]| t >= a && t < b) {
            continue;
        }
        let mut msg = [0u8; 27];
        let h = 0.6 * (std::f64::consts::TAU * 0.1 * t).sin();
        tss1::format(h, 0.0, 0.0, true, &mut msg);
        drop(s.send_to(&msg, ("127.0.0.1", to)));
    }
}

/// Real sockets, the authenticated protocol both ways: the plant takes signed commands, the runtime
/// takes the plant's signed feedback and the sensor's heave, and writes its telemetry. Nothing
/// here depends on how fast the machine is (a loaded machine may hold the valve more, never
/// reject a datagram).
#[test]
fn the_runtime_and_the_plant_talk_over_loopback_sockets() {
    const RUN: f64 = 2.0;
    let (motion, feedback, command) = ports();
    let (motion, feedback, command) = (motion + 50, feedback + 50, command + 50);
    let dir = std::env::temp_dir().join(format!("heavecomp-rt-smoke-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let telemetry = dir.join("telemetry.jsonl");
    let mut cfg = config(motion, feedback, command, &telemetry);
    cfg.duration_s = Some(RUN);
    let hil_cfg = plant(feedback, command, RUN);
    let stop = AtomicBool::new(false);
    let (summary, plant) = std::thread::scope(|sc| {
        let h = sc.spawn(|| hil::run(&hil_cfg, &stop).unwrap());
        let m = sc.spawn(|| sine_sensor(motion, RUN, None));
        let s = runtime::run(&cfg, &stop).unwrap();
        m.join().unwrap();
        (s, h.join().unwrap())
    });
    assert!(plant.commands > 0, "the plant took no command: {plant:?}");
    assert_eq!(summary.periods, 40, "{summary:?}");
    // (commands sent before the plant's first feedback carry no epoch: the plant refuses those)
    for bad in [
        "feedback.auth",
        "feedback.foreign",
        "feedback.length",
        "motion.foreign",
    ] {
        assert!(!summary.rejected.contains_key(bad), "{bad}: {summary:?}");
    }
    let lines = telemetry_lines(&telemetry);
    assert!(
        lines.iter().any(|l| l["position_rev"].is_number()),
        "no feedback reached the loop"
    );
    assert!(
        lines.iter().any(|l| l["heave_m"].is_number()),
        "no heave reached the loop"
    );
    assert_eq!(
        lines.last().unwrap()["summary"]["periods"].as_u64(),
        Some(40)
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// Runtime + HIL (identified plant) on a clean 0.1 Hz, 0.6 m heave at 20 Hz against the offline
/// simulation of the same scenario (same ControlLoop code, hold preview): the tracking error from
/// 2 s on agrees within 20 %.
#[test]
#[ignore = "real time against sockets: the acceptance script runs it (examples/rt/hil-acceptance.sh); \
            tests/simulated.rs checks the same in simulated time"]
fn hil_tracks_like_the_offline_simulation() {
    use heavecomp_core::preview::PreviewMode;
    use heavecomp_core::units::M_PER_REV;
    use heavecomp_sim::reference::ReferenceConfig;

    let (motion, feedback, command) = ports();
    let (motion, feedback, command) = (motion + 10, feedback + 10, command + 10);
    let dir = std::env::temp_dir().join(format!("heavecomp-rt-clean-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let telemetry = dir.join("telemetry.jsonl");
    let mut cfg = config(motion, feedback, command, &telemetry);
    cfg.duration_s = Some(12.0);
    let hil_cfg = plant(feedback, command, 12.0);
    let summary = rig(&hil_cfg, || sine_sensor(motion, 12.0, None), &cfg);
    assert!(summary.missed_deadlines <= 2, "{summary:?}");
    let errs: Vec<f64> = telemetry_lines(&telemetry)
        .into_iter()
        .filter(|v| v["t_s"].as_f64().is_some_and(|t| t >= 2.0) && v.get("event").is_none())
        .filter_map(|v| v["error_rev"].as_f64())
        .collect();
    let std = |e: &[f64]| {
        let m = e.iter().sum::<f64>() / e.len() as f64;
        (e.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (e.len() - 1) as f64).sqrt()
    };
    let hil = std(&errs);
    let offline = heavecomp_sim::run(&heavecomp_sim::Scenario {
        controller: cfg.control.controller.clone(),
        valve: cfg.control.valve.clone(),
        reference: ReferenceConfig::Sine {
            freq_hz: 0.1,
            amplitude_rev: 0.6 / M_PER_REV,
            offset_rev: 0.0,
        },
        preview: PreviewMode::Hold,
        duration_s: Some(12.0),
        score_from_s: Some(2.0),
        ..Default::default()
    })
    .unwrap()
    .metrics
    .error_std_rev;
    assert!(errs.len() > 190, "{} scored periods", errs.len());
    assert!(
        (hil / offline - 1.0).abs() < 0.2,
        "HIL {hil} vs offline {offline} rev"
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// Payload control on the real-time path: the HIL plant is the ship (Test Case A's heave as TSS1
/// datagrams, a 300 m cable with the CBV, the payload feeling the winch's acceleration) and sends
/// the cable tension in its feedback; the runtime runs the thesis MPC with the ar-adaptive preview
/// and the payload damping. A second pair runs the same, with the load cell failing at 1 s.
/// The damped payload moves like the offline simulation's of the same scenario with the same
/// sensor: TSS1's 1 cm at 200 Hz, which the runtime smooths over its last 20 samples. Undamped, the bounce excited while the
/// runtime held at start-up rings on through the scored 10–30 s, so that payload moves more; the
/// runtime reports that it fell back to drum tracking.
#[test]
#[ignore = "real time against sockets, two rigs at once: the acceptance script runs it \
            (examples/rt/hil-acceptance.sh); tests/simulated.rs checks the same in simulated time"]
fn hil_damps_the_payload_from_the_cable_tension() {
    use heavecomp_sim::plant::hydraulic::load::CableParams;
    use heavecomp_sim::plant::PlantConfig;
    use heavecomp_sim::reference::ReferenceConfig;

    const RUN: f64 = 30.0;
    const FROM: f64 = 10.0;
    const SMOOTHING: usize = 20;
    let cable = CableParams {
        length_m: 300.0,
        ..Default::default()
    };
    let plant: PlantConfig = toml::from_str(
        "kind = \"hydraulic\"\nload = {kind = \"cable\", length_m = 300.0}\ncbv = {enabled = true}\n",
    )
    .unwrap();
    let reference = ReferenceConfig::Case {
        case: heavecomp_sim::cases::ThesisCase::A,
        noise: false,
    };
    let (motion, feedback, command) = ports();
    let dir = std::env::temp_dir().join(format!("heavecomp-rt-payload-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // (damped all along; the load cell lost from 1 s, so the start-up's bounce rings on)
    let runs = [(20u16, None), (30u16, Some([1.0, RUN + 1.0]))].map(|(off, lost)| {
        let telemetry = dir.join(format!("telemetry-{off}.jsonl"));
        let mut cfg = config(motion + off, feedback + off, command + off, &telemetry);
        cfg.duration_s = Some(RUN);
        cfg.control.controller = heavecomp_core::pipeline::ControllerConfig::default();
        cfg.control.payload = Some(cable.payload_compensation());
        cfg.motion.smoothing_samples = SMOOTHING;
        cfg.preview = toml::from_str::<RtConfig>(
            "preview = {predicted = \"ar-adaptive\"}\n[plant]\ninsecure_v1 = true\n\
             [motion]\nformat = \"tss1\"\n",
        )
        .unwrap()
        .preview;
        let hil = HilConfig {
            plant: plant.clone(),
            faults: HilFaults {
                tension_lost_s: lost,
                ..Default::default()
            },
            heave: Some(heavecomp_hil::ship::HeaveConfig {
                reference: reference.clone(),
                send_to: format!("127.0.0.1:{}", motion + off),
                format: heavecomp_rt::config::MotionFormat::Tss1,
                rate_hz: 200.0,
                score_from_s: Some(FROM),
                score_to_s: None,
            }),
            ..self::plant(feedback + off, command + off, RUN)
        };
        (cfg, hil, telemetry)
    });
    let stop = AtomicBool::new(false);
    let results = std::thread::scope(|sc| {
        let handles = runs.each_ref().map(|(cfg, hil, _)| {
            let h = sc.spawn(|| hil::run(hil, &stop).unwrap());
            let r = sc.spawn(|| runtime::run(cfg, &stop).unwrap());
            (h, r)
        });
        handles.map(|(h, r)| (h.join().unwrap(), r.join().unwrap()))
    });
    let [(hil_damped, rt_damped), (hil_lost, rt_lost)] = &results;
    let payload = |h: &hil::HilSummary| {
        let s = h.heave.as_ref().unwrap();
        assert!(s.sent as f64 >= RUN * 20.0, "{s:?}");
        s.payload_std_rev.unwrap()
    };
    let (damped, lost) = (payload(hil_damped), payload(hil_lost));
    let offline = heavecomp_sim::run(&heavecomp_sim::Scenario {
        controller: runs[0].0.control.controller.clone(),
        payload: runs[0].0.control.payload,
        plant,
        reference,
        preview: runs[0].0.preview.clone(),
        duration_s: Some(RUN),
        score_from_s: Some(FROM),
        motion: heavecomp_sim::sensor::MotionSensor {
            resolution_m: Some(0.01),
            rate_hz: Some(200.0),
            smoothing_samples: SMOOTHING,
            ..Default::default()
        },
        ..Default::default()
    })
    .unwrap()
    .payload_metrics
    .unwrap()
    .error_std_rev;
    eprintln!(
        "payload std: HIL damped {damped}, load cell lost {lost}, offline damped {offline} rev"
    );
    assert!(
        (damped / offline - 1.0).abs() < 0.25,
        "HIL {damped} vs offline {offline} rev"
    );
    assert!(
        damped < 0.7 * lost,
        "damped {damped} vs undamped {lost} rev"
    );
    // the runtime says when it damps and when it cannot
    assert_eq!(rt_damped.undamped_periods, 0, "{rt_damped:?}");
    assert!(
        rt_lost.undamped_periods as f64 > (RUN - 2.0) * 20.0,
        "{rt_lost:?}"
    );
    let damping = |telemetry: &std::path::Path| -> Vec<(bool, f64)> {
        telemetry_lines(telemetry)
            .into_iter()
            .filter(|v| v["event"] == "damping")
            .map(|v| (v["on"] == true, v["t_s"].as_f64().unwrap()))
            .collect()
    };
    let on = damping(&runs[0].2);
    assert!(on.len() == 1 && on[0].0, "{on:?}");
    // (the runtime's clock and the HIL plant's may differ by a period or two)
    let off = damping(&runs[1].2);
    assert!(off.iter().any(|&(on, t)| !on && t > 0.9), "{off:?}");
    std::fs::remove_dir_all(&dir).ok();
}
