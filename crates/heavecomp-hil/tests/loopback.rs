//! The runtime against the HIL plant on loopback, with every fault of the issue injected on a
//! schedule: sensor dropout, corrupted and garbage datagrams, a NaN heave, the sensor's invalid
//! flag, corrupted and out-of-order feedback, a frozen encoder, a plant restart. Each must put the
//! valve to neutral within one period of being detectable, be named in the telemetry, and be
//! recovered from; nothing may crash.

use heavecomp_core::mru::tss1;
use heavecomp_hil::plant::{self as hil, HilConfig, HilFaults};
use heavecomp_rt::config::RtConfig;
use heavecomp_rt::protocol::{Feedback, FEEDBACK_LEN};
use heavecomp_rt::runtime;
use serde_json::Value;
use std::net::UdpSocket;
use std::sync::atomic::AtomicBool;
use std::time::{Duration, Instant};

const RUN_S: f64 = 14.0;
/// How late after it becomes detectable a fault may be seen: two periods, plus room for the OS to
/// steal the CPU for a while on a shared CI machine (stalls of 80 ms were measured on this one).
/// Whatever the delay, the valve must be neutral in the very period the fault is seen.
const SLACK_S: f64 = 0.1 + 0.15;

fn ports() -> (u16, u16, u16) {
    // distinct per process, so parallel test binaries do not collide
    let base = 20_000 + (std::process::id() % 15_000) as u16 * 3;
    (base, base + 1, base + 2)
}

fn config(motion: u16, feedback: u16, command: u16, telemetry: &std::path::Path) -> RtConfig {
    RtConfig::from_toml(&format!(
        r#"
rate_hz = 20.0
duration_s = {RUN_S}
[motion]
bind = "127.0.0.1:{motion}"
format = "tss1"
[plant]
bind = "127.0.0.1:{feedback}"
command_to = "127.0.0.1:{command}"
peer = "127.0.0.1"  # the faults below are injected from another port of the plant's address
[control.controller]
kind = "pid"
[telemetry]
path = "{}"
"#,
        telemetry.display()
    ))
    .unwrap()
}

/// The motion sensor: a 0.1 Hz, 0.6 m heave at 20 Hz, with faults; and an attacker on another
/// loopback address sending a fake 2 m heave and forged feedback (sequence 0xF0000000, plant clock
/// 1e6 s) from 2.0 to 2.2 s.
fn sensor(to: u16, feedback: u16) {
    let s = UdpSocket::bind("127.0.0.1:0").unwrap();
    let spoofer = UdpSocket::bind("127.0.0.2:0").unwrap();
    let t0 = Instant::now();
    let mut k = 0u64;
    loop {
        let t = k as f64 * 0.05;
        if t > RUN_S {
            break;
        }
        let at = t0 + Duration::from_secs_f64(t);
        if let Some(d) = at.checked_duration_since(Instant::now()) {
            std::thread::sleep(d);
        }
        let h = 0.6 * (std::f64::consts::TAU * 0.1 * t).sin();
        let mut m = [0u8; 27];
        tss1::format(h, 0.0, 0.0, true, &mut m);
        match t {
            t if (3.0..3.6).contains(&t) => {} // dropout
            t if (4.5..5.1).contains(&t) => {
                drop(s.send_to(b":00 garbage \xff\xfe", ("127.0.0.1", to)))
            }
            t if (5.9..6.5).contains(&t) => {
                m[9..12].copy_from_slice(b"nan"); // a NaN heave in a well-framed message
                drop(s.send_to(&m, ("127.0.0.1", to)));
            }
            t if (7.3..7.6).contains(&t) => {
                tss1::format(h, 0.0, 0.0, false, &mut m); // the sensor's own invalid flag
                drop(s.send_to(&m, ("127.0.0.1", to)));
            }
            _ => drop(s.send_to(&m, ("127.0.0.1", to))),
        }
        if (2.0..2.2).contains(&t) {
            let mut fake = [0u8; 27];
            tss1::format(2.0, 0.0, 0.0, true, &mut fake);
            drop(spoofer.send_to(&fake, ("127.0.0.1", to)));
            let mut fb = [0u8; FEEDBACK_LEN];
            Feedback {
                restarted: false,
                seq: 0xF000_0000,
                time_s: 1e6,
                position_rev: 782.0,
                tension_n: None,
            }
            .encode(&mut fb);
            drop(spoofer.send_to(&fb, ("127.0.0.1", feedback)));
        }
        if (2.5..2.55).contains(&t) {
            // one implausible heave from the real sensor (TSS1 carries up to ±99.99 m)
            tss1::format(99.0, 0.0, 0.0, true, &mut m);
            drop(s.send_to(&m, ("127.0.0.1", to)));
        }
        if (1.5..1.7).contains(&t) {
            // corrupted and stale feedback into the runtime's plant port
            let mut fb = [0u8; FEEDBACK_LEN];
            Feedback {
                restarted: false,
                seq: 1,
                time_s: 0.0,
                position_rev: 99.0,
                tension_n: None,
            }
            .encode(&mut fb);
            drop(s.send_to(&fb, ("127.0.0.1", feedback))); // out of order (seq 1, long past)
            fb[22] ^= 0x10;
            drop(s.send_to(&fb, ("127.0.0.1", feedback))); // corrupted
        }
        k += 1;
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

#[test]
fn faults_hold_the_valve_neutral_and_the_runtime_recovers() {
    let (motion, feedback, command) = ports();
    let dir = std::env::temp_dir().join(format!("heavecomp-rt-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let telemetry = dir.join("telemetry.jsonl");
    let cfg = config(motion, feedback, command, &telemetry);
    let hil_cfg = HilConfig {
        bind: format!("127.0.0.1:{command}"),
        feedback_to: format!("127.0.0.1:{feedback}"),
        duration_s: Some(RUN_S + 0.5),
        faults: HilFaults {
            freeze_encoder_s: Some([9.0, 10.2]),
            restart_at_s: Some(12.0),
            ..Default::default()
        },
        ..Default::default()
    };
    let summary = rig(&hil_cfg, || sensor(motion, feedback), &cfg);
    let lines = telemetry_lines(&telemetry);
    let ticks: Vec<&Value> = lines
        .iter()
        .filter(|v| v.get("k").is_some() && v.get("event").is_none())
        .collect();
    let transitions: Vec<&Value> = lines
        .iter()
        .filter(|v| v["event"] == "transition")
        .collect();
    assert!(
        ticks.len() as f64 >= RUN_S * 20.0 - 1.0,
        "{} periods",
        ticks.len()
    );

    // the first hold of `reason` after `from_s`, and the command in that period
    let hold = |reason: &str, from_s: f64, by_s: f64| {
        let tr = transitions
            .iter()
            .find(|t| t["to"]["reason"] == reason && t["t_s"].as_f64().unwrap() >= from_s)
            .unwrap_or_else(|| panic!("no hold for {reason} after {from_s} s: {transitions:?}"));
        let t = tr["t_s"].as_f64().unwrap();
        assert!(t <= by_s, "{reason} held at {t} s, later than {by_s} s");
        let k = tr["k"].as_u64().unwrap();
        let tick = ticks.iter().find(|x| x["k"].as_u64() == Some(k)).unwrap();
        assert_eq!(
            tick["valve_v"].as_f64(),
            Some(6.0),
            "{reason}: valve not neutral in the period it was seen"
        );
        t
    };
    // dropout from 3.0 s: silent for 0.25 s, seen by the next period
    hold("motion_silent", 3.0, 3.0 + 0.25 + SLACK_S);
    // garbage from 4.5 s and a NaN heave from 5.9 s: no valid sample, the same timeout
    hold("motion_silent", 4.5, 4.5 + 0.25 + SLACK_S);
    hold("motion_silent", 5.9, 5.9 + 0.25 + SLACK_S);
    // the sensor's invalid flag: the first flagged message
    hold("motion_invalid", 7.3, 7.3 + SLACK_S);
    // a frozen encoder from 9.0 s while the valve drives: 0.5 s without a count
    // (the last count may land a period after the freeze starts, and the check is strict)
    let frozen = hold("encoder_frozen", 9.0, 9.0 + 0.5 + 0.1 + SLACK_S);
    // and no control while it stays frozen (until 10.2 s): the valve is not driven blind again
    assert!(
        !transitions.iter().any(|t| {
            let at = t["t_s"].as_f64().unwrap();
            t["to"]["mode"] == "run" && at > frozen && at < 10.2
        }),
        "resumed on a frozen encoder: {transitions:?}"
    );
    // the plant restarts at 12.0 s
    hold("plant_restart", 12.0, 12.0 + SLACK_S);
    // and after each, control resumes
    for after in [3.6, 5.1, 6.5, 7.6, 10.2, 12.0] {
        assert!(
            transitions
                .iter()
                .any(|t| t["to"]["mode"] == "run" && t["t_s"].as_f64().unwrap() > after),
            "no resume after {after} s"
        );
    }
    // every bad datagram counted by its reason
    let r = &summary.rejected;
    assert!(
        r.get("motion.truncated")
            .or(r.get("motion.framing"))
            .copied()
            .unwrap_or(0)
            > 0,
        "{r:?}"
    );
    assert!(r.get("motion.field").copied().unwrap_or(0) > 0, "{r:?}");
    assert!(
        r.get("motion.flagged_invalid").copied().unwrap_or(0) > 0,
        "{r:?}"
    );
    assert!(r.get("feedback.crc").copied().unwrap_or(0) > 0, "{r:?}");
    assert!(
        r.get("feedback.out_of_order").copied().unwrap_or(0) > 0,
        "{r:?}"
    );
    // the attacker's datagrams never touched state, nor did the implausible heave: counted, and
    // no hold from 1 s to the dropout at 3 s
    for reason in [
        "motion.foreign",
        "feedback.foreign",
        "motion.implausible_heave",
    ] {
        assert!(r.get(reason).copied().unwrap_or(0) > 0, "{reason}: {r:?}");
    }
    assert!(
        !transitions.iter().any(|t| {
            let at = t["t_s"].as_f64().unwrap();
            t["to"]["mode"] == "hold" && (1.0..2.9).contains(&at)
        }),
        "a rejected datagram caused a hold: {transitions:?}"
    );
    let max_setpoint = ticks
        .iter()
        .filter_map(|x| x["setpoint_rev"].as_f64())
        .fold(0.0f64, |a, b| a.max(b.abs()));
    assert!(max_setpoint < 0.6 / 1.2767 + 0.05, "{max_setpoint} rev");
    // the last line is the summary
    assert!(lines.last().unwrap().get("summary").is_some());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_configuration_names_the_field() {
    let base = r#"
[motion]
format = "tss1"
"#;
    assert!(RtConfig::from_toml(base).is_ok());
    for (extra, field) in [
        ("rate_hz = 5000.0\n", "rate_hz"),
        (
            "[failsafe]\nmotion_timeout_s = -1.0\n",
            "failsafe.motion_timeout_s",
        ),
        ("preview = \"exact\"\n", "preview"),
        ("[plant]\nbind = \"not an address\"\n", "plant.bind"),
        (
            "[control.controller]\nkind = \"mpc\"\nts_s = 0.01\n",
            "control.controller.ts_s",
        ),
    ] {
        let text = if extra.starts_with('[') {
            format!("{base}{extra}")
        } else {
            format!("{extra}{base}")
        };
        let e = RtConfig::from_toml(&text).unwrap_err().to_string();
        assert!(e.contains(field), "{extra:?}: {e}");
    }
    for n in [0, 65] {
        let e = RtConfig::from_toml(&format!("{base}smoothing_samples = {n}\n"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("motion.smoothing_samples"), "{n}: {e}");
    }
    assert!(RtConfig::from_toml(&format!("{base}smoothing_samples = 64\n")).is_ok());
    let e = RtConfig::from_toml("[motion]\nformat = \"tss2\"\n")
        .unwrap_err()
        .to_string();
    assert!(e.contains("format"), "{e}");
}

/// Runtime + HIL (identified plant) on a clean 0.1 Hz, 0.6 m heave at 20 Hz against the offline
/// simulation of the same scenario (same ControlLoop code, hold preview): the tracking error from
/// 2 s on agrees within 20 %.
#[test]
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
    let hil_cfg = HilConfig {
        bind: format!("127.0.0.1:{command}"),
        feedback_to: format!("127.0.0.1:{feedback}"),
        duration_s: Some(12.5),
        ..Default::default()
    };
    let summary = rig(&hil_cfg, || sine_sensor(motion, 12.0, None), &cfg);
    // (the acceptance run in docs/runtime.md reports zero; a shared CI machine may steal a period)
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
            "preview = {predicted = \"ar-adaptive\"}\n[motion]\nformat = \"tss1\"\n",
        )
        .unwrap()
        .preview;
        let hil = HilConfig {
            plant: plant.clone(),
            bind: format!("127.0.0.1:{}", command + off),
            feedback_to: format!("127.0.0.1:{}", feedback + off),
            duration_s: Some(RUN + 0.5),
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
            ..Default::default()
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

/// A hold for the plant (a restart) keeps the heave predictor warm; a break in the motion stream
/// (a dropout) restarts its warm-up. The telemetry's `preview` says which.
#[test]
fn only_a_motion_dropout_resets_the_heave_predictor() {
    const RUN: f64 = 10.0;
    let (motion, feedback, command) = ports();
    let (motion, feedback, command) = (motion + 40, feedback + 40, command + 40);
    let dir = std::env::temp_dir().join(format!("heavecomp-rt-warm-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let telemetry = dir.join("telemetry.jsonl");
    let mut cfg = config(motion, feedback, command, &telemetry);
    cfg.duration_s = Some(RUN);
    cfg.control.controller = heavecomp_core::pipeline::ControllerConfig::default();
    // an AR that is ready within a few seconds
    cfg.preview = toml::from_str::<RtConfig>(
        "preview = {predicted = {kind = \"ar\", order = 4, fit_window_s = 4.0, refit_s = 0.5, max_horizon_s = 1.0}}\n\
         [motion]\nformat = \"tss1\"\n",
    )
    .unwrap()
    .preview;
    let hil_cfg = HilConfig {
        bind: format!("127.0.0.1:{command}"),
        feedback_to: format!("127.0.0.1:{feedback}"),
        duration_s: Some(RUN + 0.5),
        faults: HilFaults {
            restart_at_s: Some(6.0),
            ..Default::default()
        },
        ..Default::default()
    };
    rig(
        &hil_cfg,
        || sine_sensor(motion, RUN, Some([8.0, 8.5])),
        &cfg,
    );
    let lines = telemetry_lines(&telemetry);
    // the predictor's state in the first period of Run after each hold that began after `from_s`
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
    // (the AR is ready from 5 s: 4 (order + 1) samples at 4 Hz)
    assert_eq!(first_run_after(6.0), "ready");
    assert_eq!(first_run_after(8.0), "warming_up");
    std::fs::remove_dir_all(&dir).ok();
}

/// A 200 Hz sensor whose heave flips between 0.10 and 0.12 m at every sample, read by the 20 Hz
/// loop: without smoothing each period's heave is one of the two; smoothed over 20 samples it is
/// the line through them, 0.11 m within Σ(−1)ⁱwᵢ · 0.01 m = 1.4 mm.
#[test]
fn the_runtime_smooths_a_fast_sensors_heave() {
    const RUN: f64 = 2.0;
    let (motion, feedback, command) = ports();
    let dir = std::env::temp_dir().join(format!("heavecomp-rt-smooth-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let runs = [(60u16, 1usize), (70, 20)].map(|(off, n)| {
        let telemetry = dir.join(format!("telemetry-{n}.jsonl"));
        let mut cfg = config(motion + off, feedback + off, command + off, &telemetry);
        cfg.duration_s = Some(RUN);
        cfg.motion.smoothing_samples = n;
        (cfg, telemetry, motion + off)
    });
    let stop = AtomicBool::new(false);
    std::thread::scope(|sc| {
        for (cfg, _, to) in &runs {
            sc.spawn(move || {
                let s = UdpSocket::bind("127.0.0.1:0").unwrap();
                let t0 = Instant::now();
                for k in 0..(RUN * 200.0) as u64 + 40 {
                    let at = t0 + Duration::from_secs_f64(k as f64 * 0.005);
                    if let Some(d) = at.checked_duration_since(Instant::now()) {
                        std::thread::sleep(d);
                    }
                    let mut m = [0u8; 27];
                    tss1::format(if k % 2 == 0 { 0.10 } else { 0.12 }, 0.0, 0.0, true, &mut m);
                    drop(s.send_to(&m, ("127.0.0.1", *to)));
                }
            });
            sc.spawn(|| runtime::run(cfg, &stop).unwrap());
        }
    });
    let worst = |telemetry: &std::path::Path| {
        let heaves: Vec<f64> = telemetry_lines(telemetry)
            .iter()
            .filter(|l| l["t_s"].as_f64().is_some_and(|t| t > 0.5))
            .filter_map(|l| l["heave_m"].as_f64())
            .collect();
        assert!(heaves.len() > 20, "{}", heaves.len());
        heaves.iter().fold(0.0f64, |a, h| a.max((h - 0.11).abs()))
    };
    let (raw, smoothed) = (worst(&runs[0].1), worst(&runs[1].1));
    assert!((raw - 0.01).abs() < 1e-9, "unsmoothed: {raw} m from 0.11");
    assert!(smoothed < 0.002, "smoothed: {smoothed} m from 0.11");
    std::fs::remove_dir_all(&dir).ok();
}
