//! The fault and attack matrix, in simulated time (heavecomp_hil::sim), so every row is exact and
//! repeatable: the runtime (PID, 20 Hz) against the identified plant and a ship heaving 0.6 m at
//! 0.1 Hz (TSS1 at 20 Hz), 20 s, each probe from 5 s.
//!
//! * A **rejected** input must change nothing: the command sequence equals the clean run's, bit
//!   for bit, and the reason is counted.
//! * A **fault** must hold the valve neutral in the very period it becomes visible, and control
//!   must resume once it is over (recovery time measured).
//!
//! The matrix runs the unauthenticated protocol (`insecure_v1`), whose sequence and plausibility
//! checks it probes with forged plain datagrams; the authenticated one refuses those before
//! (`feedback.length`), and the last test shows it runs the same and refuses its own forgeries.
//!
//! `cargo test -p heavecomp-hil --test fault_matrix -- --nocapture` prints the matrix
//! (docs/runtime.md shows it).

use heavecomp_core::mru::tss1;
use heavecomp_hil::plant::{HilConfig, HilFaults};
use heavecomp_hil::sim::{Port, SimRig};
use heavecomp_rt::config::RtConfig;
use heavecomp_rt::protocol::{Feedback, FEEDBACK_LEN};
use heavecomp_rt::runtime::{self, Summary};
use std::net::SocketAddr;
use std::sync::atomic::AtomicBool;

mod common;
use common::{key_file, sine_ship};

const RUN_S: f64 = 20.0;
const AT: f64 = 5.0;

fn configs(faults: HilFaults) -> (RtConfig, HilConfig) {
    let rt = RtConfig::from_toml(&format!(
        "rate_hz = 20.0\nduration_s = {RUN_S}\n[motion]\nformat = \"tss1\"\n[plant]\ninsecure_v1 = true\n\
         [control.controller]\nkind = \"pid\"\n"
    ))
    .unwrap();
    let hil = HilConfig {
        duration_s: Some(RUN_S + 0.1),
        faults,
        insecure_v1: true,
        heave: Some(sine_ship()),
        ..Default::default()
    };
    (rt, hil)
}

type Commands = Vec<(f64, f64, bool)>;

fn run(faults: HilFaults, probe: impl FnOnce(&mut SimRig)) -> (Summary, Commands) {
    let (rt, hil) = configs(faults);
    let mut rig = SimRig::new(&rt, &hil).unwrap();
    probe(&mut rig);
    let s = runtime::run_with(&rt, &mut rig, &AtomicBool::new(false)).unwrap();
    (s, rig.commands().to_vec())
}

fn addr(a: &str) -> SocketAddr {
    a.parse().unwrap()
}

const SENSOR: &str = "127.0.0.1:40000"; // the rig's sensor address (pinned: 127.0.0.1, any port)
const PLANT: &str = "127.0.0.1:5602"; // the plant's (pinned: command_to)
const ATTACKER: &str = "127.0.0.2:40000";

fn tss1(heave_m: f64) -> Vec<u8> {
    let mut m = [0u8; 27];
    tss1::format(heave_m, 0.0, 0.0, true, &mut m);
    m.to_vec()
}

fn feedback(seq: u32, time_s: f64, position_rev: f64) -> Vec<u8> {
    let mut fb = [0u8; FEEDBACK_LEN];
    Feedback {
        restarted: false,
        seq,
        time_s,
        position_rev,
        tension_n: None,
        operator_mps: None,
        emergency_stop: false,
        mode_request: None,
    }
    .encode(&mut fb);
    fb.to_vec()
}

/// Every period from `from` for `secs`, `n` copies of `dg` to `port` from `who`.
fn every_period(rig: &mut SimRig, secs: f64, n: usize, port: Port, who: &str, dg: &[u8]) {
    for k in 0..(secs * 20.0) as usize {
        for _ in 0..n {
            rig.inject(AT + k as f64 * 0.05, port, addr(who), dg);
        }
    }
}

type Probe = Box<dyn FnOnce(&mut SimRig)>;

#[test]
fn rejected_inputs_change_nothing_and_are_counted() {
    let (clean, clean_cmds) = run(HilFaults::default(), |_| {});
    assert_eq!(
        clean.transitions.get("run"),
        Some(&1),
        "{:?}",
        clean.transitions
    );
    let mut junk = vec![0u8; 27];
    junk[..6].copy_from_slice(b"junk!!");
    let mut flipped = feedback(100, AT, 0.0);
    flipped[21] ^= 0x04;
    let mut nan = tss1(0.1);
    nan[9..12].copy_from_slice(b"nan");
    let rows: Vec<(&str, &str, HilFaults, Probe)> = vec![
        (
            "motion from another loopback address (a fake 2 m heave)",
            "motion.foreign",
            HilFaults::default(),
            Box::new(|r: &mut SimRig| every_period(r, 1.0, 1, Port::Motion, ATTACKER, &tss1(2.0))),
        ),
        (
            "an implausible heave (99 m) from the sensor",
            "motion.implausible_heave",
            HilFaults::default(),
            Box::new(|r: &mut SimRig| r.inject(AT, Port::Motion, addr(SENSOR), &tss1(99.0))),
        ),
        (
            "a 1.5 m step in one period from the sensor",
            "motion.implausible_speed",
            HilFaults::default(),
            Box::new(|r: &mut SimRig| r.inject(AT, Port::Motion, addr(SENSOR), &tss1(1.5))),
        ),
        (
            "a NaN heave in a well-framed message",
            "motion.field",
            HilFaults::default(),
            Box::new(move |r: &mut SimRig| r.inject(AT, Port::Motion, addr(SENSOR), &nan)),
        ),
        (
            "an oversize datagram (1000 bytes)",
            "motion.too_long",
            HilFaults::default(),
            Box::new(|r: &mut SimRig| r.inject(AT, Port::Motion, addr(SENSOR), &[b'X'; 1000])),
        ),
        (
            "11 junk datagrams a period for 2 s",
            "motion.too_long",
            HilFaults::default(),
            Box::new(move |r: &mut SimRig| every_period(r, 2.0, 11, Port::Motion, SENSOR, &junk)),
        ),
        (
            "a flood of 100 000 junk datagrams/s for 1 s",
            "motion.truncated",
            HilFaults::default(),
            Box::new(|r: &mut SimRig| {
                every_period(r, 1.0, 5000, Port::Motion, SENSOR, b"\xff\x00 junk")
            }),
        ),
        (
            "forged feedback from another address (seq 0xF0000000, clock 1e6 s)",
            "feedback.foreign",
            HilFaults::default(),
            Box::new(|r: &mut SimRig| {
                r.inject(
                    AT,
                    Port::Feedback,
                    addr(ATTACKER),
                    &feedback(0xF000_0000, 1e6, 782.0),
                )
            }),
        ),
        (
            "forged feedback from the plant's address, far ahead",
            "feedback.far_ahead",
            HilFaults::default(),
            Box::new(|r: &mut SimRig| {
                r.inject(
                    AT,
                    Port::Feedback,
                    addr(PLANT),
                    &feedback(5000 + (1 << 20), 1e6, 782.0),
                )
            }),
        ),
        (
            "a replayed old feedback",
            "feedback.out_of_order",
            HilFaults::default(),
            Box::new(|r: &mut SimRig| {
                r.inject(AT, Port::Feedback, addr(PLANT), &feedback(3, 0.003, 99.0))
            }),
        ),
        (
            "a flipped bit in a feedback",
            "feedback.crc",
            HilFaults::default(),
            Box::new(move |r: &mut SimRig| r.inject(AT, Port::Feedback, addr(PLANT), &flipped)),
        ),
        (
            "the feedback sequence wrapping (from 2^32 − 2500)",
            "",
            HilFaults {
                first_seq: u32::MAX - 2500,
                ..Default::default()
            },
            Box::new(|_: &mut SimRig| {}),
        ),
    ];
    for (what, reason, faults, probe) in rows {
        let (s, cmds) = run(faults, probe);
        let counted = s.rejected.get(reason).copied().unwrap_or(0);
        eprintln!("| {what} | {reason} ×{counted} | no hold, commands as the clean run's |");
        assert!(reason.is_empty() || counted > 0, "{what}: {:?}", s.rejected);
        assert_eq!(
            s.transitions, clean.transitions,
            "{what}: {:?}",
            s.transitions
        );
        assert!(
            cmds == clean_cmds,
            "{what}: the commands differ from the clean run's"
        );
    }
}

/// The first command after `from` with `hold` as given, and its time.
fn first(cmds: &Commands, from: f64, hold: bool) -> (f64, f64) {
    let c = cmds
        .iter()
        .find(|c| c.0 >= from - 1e-9 && c.2 == hold)
        .expect("such a command");
    (c.0, c.1)
}

#[test]
fn faults_hold_neutral_in_the_period_they_are_seen_and_control_resumes() {
    // (what, faults, probe, when it becomes visible, when it is over)
    let rows: Vec<(&str, HilFaults, Probe, f64, f64)> = vec![
        (
            "motion silent 1 s",
            HilFaults::default(),
            Box::new(|r: &mut SimRig| r.lose_motion([AT, AT + 1.0])),
            AT + 0.25,
            AT + 1.0,
        ),
        (
            "encoder frozen 2 s while driving",
            HilFaults {
                freeze_encoder_s: Some([AT, AT + 2.0]),
                ..Default::default()
            },
            Box::new(|_: &mut SimRig| {}),
            // the freeze's first period still sees the last count, and the 0.5 s check is strict
            AT + 0.6,
            AT + 2.0,
        ),
        (
            "plant restart",
            HilFaults {
                restart_at_s: Some(AT),
                ..Default::default()
            },
            Box::new(|_: &mut SimRig| {}),
            AT,
            AT + 0.5,
        ),
    ];
    for (what, faults, probe, visible, over) in rows {
        let (s, cmds) = run(faults, probe);
        let (held_at, v) = first(&cmds, AT, true);
        assert_eq!(v, 6.0, "{what}: not neutral when held");
        // seen within one period of becoming visible (the frozen encoder only while driven)
        assert!(
            held_at <= visible + 0.05 + 1e-9,
            "{what}: held at {held_at} s, visible at {visible} s"
        );
        // no control until the fault is over, then control again
        let (resumed, _) = first(&cmds, held_at, false);
        assert!(
            resumed >= over - 1e-9,
            "{what}: resumed at {resumed} s, before the fault ended ({over} s)"
        );
        let recovery = resumed - over;
        assert!(
            recovery <= 0.5 + 0.1 + 1e-9,
            "{what}: recovered {recovery} s after"
        );
        eprintln!(
            "| {what} | hold at {:.2} s (visible {visible:.2} s), valve 6 V | control again {recovery:.2} s after it ends | {:?}",
            held_at, s.transitions
        );
    }
}

fn run_keyed(
    rt_key: Option<&std::path::Path>,
    hil_key: Option<&std::path::Path>,
    faults: HilFaults,
    probe: impl FnOnce(&mut SimRig),
) -> (Summary, Commands, heavecomp_hil::plant::HilSummary) {
    let (mut rt, mut hil) = configs(faults);
    rt.plant.key_file = rt_key.map(Into::into);
    rt.plant.insecure_v1 = rt_key.is_none();
    hil.key_file = hil_key.map(Into::into);
    hil.insecure_v1 = hil_key.is_none();
    let mut rig = SimRig::new(&rt, &hil).unwrap();
    probe(&mut rig);
    let s = runtime::run_with(&rt, &mut rig, &AtomicBool::new(false)).unwrap();
    (s, rig.commands().to_vec(), rig.plant_summary())
}

#[test]
fn the_authenticated_protocol_runs_as_the_plain_one_and_refuses_forgeries() {
    use heavecomp_rt::auth::{encode_feedback, Key, FEEDBACK_V3_LEN, FEEDBACK_V4_LEN};
    let hex = "0f".repeat(32);
    let key = key_file("plant.key", &hex);
    let k = Some(key.as_path());
    let (plain, plain_cmds) = run(HilFaults::default(), |_| {});
    let (auth, auth_cmds, plant) = run_keyed(k, k, HilFaults::default(), |_| {});
    // the same control: every command's value and mode (the plant takes them: authenticated)
    let values = |c: &Commands| c.iter().map(|x| (x.1, x.2)).collect::<Vec<_>>();
    assert_eq!(values(&auth_cmds), values(&plain_cmds));
    assert_eq!(auth.transitions, plain.transitions);
    assert!(plant.commands > 300 && plant.rejected <= 1, "{plant:?}"); // (the first, before any epoch)
                                                                       // forgeries from the plant's own address: another key, the unauthenticated version, an old epoch
    let fb = Feedback {
        restarted: true,
        seq: 0,
        time_s: AT,
        position_rev: 99.0,
        tension_n: None,
        operator_mps: None,
        emergency_stop: false,
        mode_request: None,
    };
    let mut other = [0u8; FEEDBACK_V4_LEN];
    encode_feedback(
        &fb,
        2,
        &Key::from_hex(&"ab".repeat(32)).unwrap(),
        &mut other,
    );
    let other = &other[..FEEDBACK_V3_LEN];
    let mut stale = [0u8; FEEDBACK_V4_LEN];
    encode_feedback(&fb, 0, &Key::from_hex(&hex).unwrap(), &mut stale);
    let stale = &stale[..FEEDBACK_V3_LEN];
    let plain_v2 = feedback(9_000, AT, 99.0);
    let (s, cmds, _) = run_keyed(k, k, HilFaults::default(), |r| {
        r.inject(AT, Port::Feedback, addr(PLANT), other);
        r.inject(AT + 0.05, Port::Feedback, addr(PLANT), &plain_v2);
        r.inject(AT + 0.1, Port::Feedback, addr(PLANT), stale);
    });
    for reason in ["feedback.auth", "feedback.length", "feedback.stale_epoch"] {
        assert_eq!(
            s.rejected.get(reason),
            Some(&1),
            "{reason}: {:?}",
            s.rejected
        );
    }
    assert!(cmds == auth_cmds, "a refused forgery changed the commands");
    // a plant restart raises its epoch: the runtime follows it as a restart, as unauthenticated
    let restart = HilFaults {
        restart_at_s: Some(AT),
        ..Default::default()
    };
    let (plain_restart, _) = run(restart.clone(), |_| {});
    let (auth_restart, _, _) = run_keyed(k, k, restart, |_| {});
    assert_eq!(auth_restart.transitions, plain_restart.transitions);
    // and a plant with a key takes no command that is not signed with it
    let (_, _, deaf) = run_keyed(None, k, HilFaults::default(), |_| {});
    assert_eq!(deaf.commands, 0, "{deaf:?}");
    assert!(deaf.rejected > 300, "{deaf:?}");
    std::fs::remove_file(&key).ok();
}

#[test]
fn the_emergency_stop_holds_neutral_in_its_first_period_and_control_resumes_after_release() {
    let key = key_file("estop.key", &"0f".repeat(32));
    let k = Some(key.as_path());
    let faults = HilFaults {
        emergency_stop_s: Some([AT, AT + 1.0]),
        ..Default::default()
    };
    let (s, cmds, plant) = run_keyed(k, k, faults, |_| {});
    // every command while it is pressed (1 s) and through the clean wait after it (0.5 s) asks
    // the plant for its brake, and none other
    assert!((29..=31).contains(&plant.brake_commands), "{plant:?}");
    assert_eq!(
        s.transitions.get("hold.emergency_stop"),
        Some(&1),
        "{:?}",
        s.transitions
    );
    // seen with the first feedback that says so: the period at or after AT
    let (held_at, v) = first(&cmds, AT, true);
    assert!(
        held_at <= AT + 0.05 + 1e-9 && v == 6.0,
        "{held_at} s, {v} V"
    );
    // no control while pressed, control again after the release and the clean wait
    let (resumed, _) = first(&cmds, held_at, false);
    assert!(
        (AT + 1.0 - 1e-9..=AT + 1.0 + 0.6).contains(&resumed),
        "{resumed} s"
    );
    eprintln!("| emergency stop 1 s (authenticated feedback, flag bit 3) | hold `emergency_stop` at {held_at:.2} s, 6 V | control again {:.2} s after the release |", resumed - AT - 1.0);
    std::fs::remove_file(&key).ok();
}
