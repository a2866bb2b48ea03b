//! The runtime against the HIL plant on loopback, with every fault of the issue injected on a
//! schedule: sensor dropout, corrupted and garbage datagrams, a NaN heave, the sensor's invalid
//! flag, corrupted and out-of-order feedback, a frozen encoder, a plant restart. Each must put the
//! valve to neutral within one period of being detectable, be named in the telemetry, and be
//! recovered from; nothing may crash.

use heavecomp_core::mru::tss1;
use heavecomp_rt::config::RtConfig;
use heavecomp_rt::hil::{self, HilConfig, HilFaults};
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
[control.controller]
kind = "pid"
[telemetry]
path = "{}"
"#,
        telemetry.display()
    ))
    .unwrap()
}

/// The motion sensor: a 0.1 Hz, 0.6 m heave at 20 Hz, with faults.
fn sensor(to: u16, feedback: u16) {
    let s = UdpSocket::bind("127.0.0.1:0").unwrap();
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
        if (1.5..1.7).contains(&t) {
            // corrupted and stale feedback into the runtime's plant port
            let mut fb = [0u8; FEEDBACK_LEN];
            Feedback {
                restarted: false,
                seq: 1,
                time_s: 0.0,
                position_rev: 99.0,
            }
            .encode(&mut fb);
            drop(s.send_to(&fb, ("127.0.0.1", feedback))); // out of order (seq 1, long past)
            fb[22] ^= 0x10;
            drop(s.send_to(&fb, ("127.0.0.1", feedback))); // corrupted
        }
        k += 1;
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
        },
        ..Default::default()
    };
    let stop = AtomicBool::new(false);
    let summary = std::thread::scope(|sc| {
        let h = sc.spawn(|| hil::run(&hil_cfg, &stop).unwrap());
        let m = sc.spawn(|| sensor(motion, feedback));
        let s = runtime::run(&cfg, &stop).unwrap();
        m.join().unwrap();
        h.join().unwrap();
        s
    });
    let text = std::fs::read_to_string(&telemetry).unwrap();
    let lines: Vec<Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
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
    hold("encoder_frozen", 9.0, 9.0 + 0.5 + 0.1 + SLACK_S);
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
    use heavecomp_core::units::M_PER_REV;
    use heavecomp_sim::reference::ReferenceConfig;
    use heavecomp_sim::scenario::PreviewMode;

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
    let stop = AtomicBool::new(false);
    let summary = std::thread::scope(|sc| {
        let h = sc.spawn(|| hil::run(&hil_cfg, &stop).unwrap());
        let m = sc.spawn(|| {
            let s = UdpSocket::bind("127.0.0.1:0").unwrap();
            let t0 = Instant::now();
            for k in 0..=240u64 {
                let t = k as f64 * 0.05;
                if let Some(d) =
                    (t0 + Duration::from_secs_f64(t)).checked_duration_since(Instant::now())
                {
                    std::thread::sleep(d);
                }
                let mut msg = [0u8; 27];
                tss1::format(
                    0.6 * (std::f64::consts::TAU * 0.1 * t).sin(),
                    0.0,
                    0.0,
                    true,
                    &mut msg,
                );
                drop(s.send_to(&msg, ("127.0.0.1", motion)));
            }
        });
        let s = runtime::run(&cfg, &stop).unwrap();
        m.join().unwrap();
        h.join().unwrap();
        s
    });
    // (the acceptance run in docs/runtime.md reports zero; a shared CI machine may steal a period)
    assert!(summary.missed_deadlines <= 2, "{summary:?}");
    let text = std::fs::read_to_string(&telemetry).unwrap();
    let errs: Vec<f64> = text
        .lines()
        .map(|l| serde_json::from_str::<Value>(l).unwrap())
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
