//! `include/heavecomp_plant.h`, the plant side's header, says what the runtime does: its lengths,
//! versions, offsets and flags are read back from datagrams the runtime encodes, and its test
//! vector is the runtime's own.

use heavecomp_rt::auth::{self, test_vector, Key};
use heavecomp_rt::protocol::{Command, Feedback};
use std::collections::HashMap;

fn header() -> HashMap<String, String> {
    let text = include_str!("../include/heavecomp_plant.h");
    text.lines()
        .filter_map(|l| l.strip_prefix("#define "))
        .filter_map(|l| {
            let mut parts = l.split_whitespace();
            Some((
                parts.next()?.to_string(),
                parts.next()?.trim_matches('"').to_string(),
            ))
        })
        .collect()
}

fn num(h: &HashMap<String, String>, name: &str) -> usize {
    h[name]
        .parse()
        .unwrap_or_else(|_| panic!("{name} = {}", h[name]))
}

fn hex(b: &[u8]) -> String {
    b.iter().map(|x| format!("{x:02x}")).collect()
}

fn key() -> Key {
    test_vector::key()
}

#[test]
fn the_header_describes_the_datagrams_the_runtime_makes() {
    let h = header();
    let fb = Feedback {
        restarted: true,
        seq: 0x0102_0304,
        time_s: 12.5,
        position_rev: -3.25,
        tension_n: Some(9000.0),
        operator_mps: None,
        emergency_stop: false,
        mode_request: None,
    };
    let mut buf = [0u8; auth::FEEDBACK_V4_LEN];
    let n = auth::encode_feedback(&fb, 0x0a0b_0c0d, &key(), &mut buf);
    let f = &buf[..n];
    assert_eq!(num(&h, "HC_FEEDBACK_LEN"), f.len());
    assert_eq!(&f[..4], h["HC_FEEDBACK_MAGIC"].as_bytes());
    assert_eq!(
        f[num(&h, "HC_FB_OFF_VERSION")] as usize,
        num(&h, "HC_FEEDBACK_VERSION")
    );
    let flags = f[num(&h, "HC_FB_OFF_FLAGS")] as usize;
    assert_eq!(
        flags,
        num(&h, "HC_FLAG_RESTARTED") | num(&h, "HC_FLAG_TENSION_VALID")
    );
    let u32_at = |b: &[u8], o: usize| u32::from_le_bytes(b[o..o + 4].try_into().unwrap());
    let f64_at = |b: &[u8], o: usize| f64::from_le_bytes(b[o..o + 8].try_into().unwrap());
    assert_eq!(u32_at(f, num(&h, "HC_FB_OFF_EPOCH")), 0x0a0b_0c0d);
    assert_eq!(u32_at(f, num(&h, "HC_FB_OFF_SEQ")), 0x0102_0304);
    assert_eq!(f64_at(f, num(&h, "HC_FB_OFF_TIME")), 12.5);
    assert_eq!(f64_at(f, num(&h, "HC_FB_OFF_POSITION")), -3.25);
    assert_eq!(f64_at(f, num(&h, "HC_FB_OFF_TENSION")), 9000.0);
    assert_eq!(num(&h, "HC_FB_OFF_TAG") + num(&h, "HC_TAG_LEN"), f.len());

    let c = Command {
        hold: true,
        brake: false,
        seq: 77,
        valve_v: 6.0,
    };
    let mut m = [0u8; auth::COMMAND_V2_LEN];
    auth::encode_command(&c, 5, &key(), &mut m);
    assert_eq!(num(&h, "HC_COMMAND_LEN"), m.len());
    assert_eq!(&m[..4], h["HC_COMMAND_MAGIC"].as_bytes());
    assert_eq!(
        m[num(&h, "HC_CM_OFF_VERSION")] as usize,
        num(&h, "HC_COMMAND_VERSION")
    );
    assert_eq!(m[num(&h, "HC_CM_OFF_MODE")], 1);
    assert_eq!(u32_at(&m, num(&h, "HC_CM_OFF_EPOCH")), 5);
    assert_eq!(u32_at(&m, num(&h, "HC_CM_OFF_SEQ")), 77);
    assert_eq!(f64_at(&m, num(&h, "HC_CM_OFF_VALVE")), 6.0);
    assert_eq!(num(&h, "HC_CM_OFF_TAG") + num(&h, "HC_TAG_LEN"), m.len());
    assert_eq!(num(&h, "HC_KEY_LEN"), 32);
    let pressed = Feedback {
        emergency_stop: true,
        ..fb
    };
    let n = auth::encode_feedback(&pressed, 1, &key(), &mut buf);
    assert_ne!(
        buf[num(&h, "HC_FB_OFF_FLAGS")] as usize & num(&h, "HC_FLAG_EMERGENCY_STOP"),
        0
    );
    assert!(
        auth::decode_feedback(&buf[..n], &key())
            .unwrap()
            .0
            .emergency_stop
    );
}

#[test]
fn the_header_describes_version_4_with_the_operators_command() {
    let h = header();
    let fb = Feedback {
        operator_mps: Some(0.2),
        ..test_vector::FEEDBACK
    };
    let mut buf = [0u8; auth::FEEDBACK_V4_LEN];
    let n = auth::encode_feedback(&fb, test_vector::EPOCH, &key(), &mut buf);
    assert_eq!(n, num(&h, "HC_FEEDBACK_V4_LEN"));
    assert_eq!(buf[4] as usize, num(&h, "HC_FEEDBACK_V4_VERSION"));
    assert_ne!(buf[5] as usize & num(&h, "HC_FLAG_OPERATOR_VALID"), 0);
    let at = num(&h, "HC_FB_OFF_OPERATOR");
    assert_eq!(f64::from_le_bytes(buf[at..at + 8].try_into().unwrap()), 0.2);
    assert_eq!(num(&h, "HC_FB4_OFF_TAG") + num(&h, "HC_TAG_LEN"), n);
    assert_eq!(
        num(&h, "HC_MAX_OPERATOR_MPS") as f64,
        auth::MAX_OPERATOR_MPS
    );
    // the tag was computed independently, with Python's hmac
    assert_eq!(hex(&buf[..n]), h["HC_TEST_FEEDBACK_V4_HEX"]);
}

#[test]
fn the_header_describes_the_mode_request() {
    use heavecomp_core::modes::Mode;
    let h = header();
    for (mode, name) in [
        (Mode::Manual, "HC_MODE_MANUAL"),
        (Mode::Ahc, "HC_MODE_AHC"),
        (Mode::ConstantTension, "HC_MODE_CONSTANT_TENSION"),
    ] {
        let fb = Feedback {
            mode_request: Some(mode),
            ..test_vector::FEEDBACK
        };
        let mut buf = [0u8; auth::FEEDBACK_V4_LEN];
        let n = auth::encode_feedback(&fb, test_vector::EPOCH, &key(), &mut buf);
        assert_eq!(
            buf[num(&h, "HC_FB_OFF_MODE_REQUEST")] as usize,
            num(&h, name)
        );
        assert_eq!(
            auth::decode_feedback(&buf[..n], &key())
                .unwrap()
                .0
                .mode_request,
            Some(mode)
        );
    }
    assert_eq!(
        test_vector_byte(&h, num(&h, "HC_FB_OFF_MODE_REQUEST")),
        num(&h, "HC_MODE_NONE")
    );
}

/// A byte of the header's feedback test vector.
fn test_vector_byte(h: &HashMap<String, String>, at: usize) -> usize {
    usize::from_str_radix(&h["HC_TEST_FEEDBACK_HEX"][2 * at..2 * at + 2], 16).unwrap()
}

#[test]
fn the_header_describes_the_brake_request() {
    let h = header();
    let c = Command {
        hold: true,
        brake: true,
        seq: 3,
        valve_v: 6.0,
    };
    let mut m = [0u8; auth::COMMAND_V2_LEN];
    auth::encode_command(&c, test_vector::EPOCH, &key(), &mut m);
    assert_eq!(
        m[num(&h, "HC_CM_OFF_MODE")] as usize,
        num(&h, "HC_CM_MODE_BRAKE")
    );
    assert_eq!(auth::decode_command(&m, &key()).unwrap().0, c);
}

#[test]
fn the_headers_test_vector_is_the_runtimes() {
    let h = header();
    let mut buf = [0u8; auth::FEEDBACK_V4_LEN];
    let n = auth::encode_feedback(&test_vector::FEEDBACK, test_vector::EPOCH, &key(), &mut buf);
    assert_eq!(hex(&buf[..n]), h["HC_TEST_FEEDBACK_HEX"]);
    let mut m = [0u8; auth::COMMAND_V2_LEN];
    auth::encode_command(&test_vector::COMMAND, test_vector::EPOCH, &key(), &mut m);
    assert_eq!(hex(&m), h["HC_TEST_COMMAND_HEX"]);
}
