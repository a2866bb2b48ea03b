//! The authenticated plant protocol (feedback version 3, command version 2): every datagram
//! carries an HMAC-SHA256 tag (RFC 2104, truncated to its first 16 bytes) under a pre-shared
//! 32-byte key, and the plant's **epoch**, a number it raises at every start (its boot count, or
//! its start time in seconds), so a restart resynchronises cleanly and a datagram recorded before
//! it cannot be replayed after.
//!
//! ```text
//! feedback, plant → runtime (version 3: 56 bytes)    command, runtime → plant (version 2: 40 bytes)
//!  0  4  magic  "HCFB"                                 0  4  magic  "HCCM"
//!  4  1  version = 3                                   4  1  version = 2
//!  5  1  flags: bit 0 plant (re)started                5  1  mode: 0 control, 1 hold, 2 hold + brake
//!           bit 1 tension valid                        6  2  reserved = 0
//!  6  1  mode request (0 none)                          8  4  epoch u32: the plant's, echoed
//!  7  1  reserved = 0
//!  8  4  epoch u32 (raised at every plant start)      12  4  seq u32
//! 12  4  seq u32 (from 0 in each epoch)               16  8  valve signal [V] f64, in [3, 9]
//! 16  8  plant time [s] f64                           24 16  HMAC-SHA256(key, bytes 0..24)[0..16]
//! 24  8  motor position [rev] f64 (encoder)
//! 32  8  cable tension [N] f64 (with flag bit 1)
//! 40 16  HMAC-SHA256(key, bytes 0..40)[0..16]
//! ```
//!
//! In either authenticated version flag bit 3 says the emergency stop is pressed at the plant, and
//! byte 6 (reserved in commands) is the mode the operator's selector asks for: 0 none, 1 manual,
//! 2 AHC, 3 constant tension ([`heavecomp_core::modes`]; the runtime takes it with `[modes]`).
//!
//! Feedback version 4 (64 bytes) is version 3 with the operator's pay-out command, for a plant that
//! relays the joystick: flag bit 2 set, bytes 40..48 the speed [m/s of line, + pays out] f64 within
//! ±5 m/s, the tag over bytes 0..48 in 48..64. The runtime takes either version.
//!
//! The plant takes a command only with a valid tag and its own current epoch. HMAC-SHA256 is the
//! choice because PLC and DAQ runtimes have it (IEC 62443 devices, OpenSSL, mbedTLS, wolfSSL), its
//! truncation to 128 bits is standard (RFC 2104 §5), and RustCrypto's `hmac` verifies in constant
//! time. The key file holds 64 hexadecimal digits and must not be readable by group or others;
//! `heavecomp-rt keygen --out FILE` makes one from the operating system's random source.

use crate::protocol::{f64_at, u32_at, Bad, Command, Feedback};
use heavecomp_core::modes::Mode;
use hmac::{Hmac, Mac};
use sha2::Sha256;
use std::path::Path;

/// Authenticated feedback length [bytes].
pub const FEEDBACK_V3_LEN: usize = 56;
/// Authenticated feedback length with the operator's command (version 4) [bytes].
pub const FEEDBACK_V4_LEN: usize = 64;
/// The fastest operator's command a feedback may carry [m/s of line].
pub const MAX_OPERATOR_MPS: f64 = 5.0;
/// Authenticated command length [bytes].
pub const COMMAND_V2_LEN: usize = 40;
const TAG_LEN: usize = 16;
const RESTARTED: u8 = 1;
const TENSION_VALID: u8 = 2;
const OPERATOR_VALID: u8 = 4;
const EMERGENCY_STOP: u8 = 8;

/// A pre-shared 32-byte key.
#[derive(Clone, PartialEq, Eq)]
pub struct Key([u8; 32]);

impl std::fmt::Debug for Key {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Key(…)") // never print a key
    }
}

impl Key {
    /// From 64 hexadecimal digits (surrounding whitespace ignored).
    pub fn from_hex(text: &str) -> Result<Self, String> {
        let t = text.trim();
        if t.len() != 64 || !t.bytes().all(|c| c.is_ascii_hexdigit()) {
            return Err("must hold exactly 64 hexadecimal digits (a 32-byte key)".into());
        }
        let mut k = [0u8; 32];
        for (i, byte) in k.iter_mut().enumerate() {
            *byte = u8::from_str_radix(&t[2 * i..2 * i + 2], 16).map_err(|e| e.to_string())?;
        }
        Ok(Self(k))
    }

    /// Reads a key file, refusing one that group or others may read (Unix permissions).
    pub fn load(path: &Path) -> Result<Self, String> {
        let meta = std::fs::metadata(path).map_err(|e| match e.kind() {
            std::io::ErrorKind::NotFound => format!(
                "{0}: no such file: make a key with `heavecomp-rt keygen --out {0}` and give the \
                 plant the same key",
                path.display()
            ),
            _ => format!("{}: {e}", path.display()),
        })?;
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            let mode = meta.permissions().mode() & 0o777;
            if mode & 0o077 != 0 {
                return Err(format!(
                    "{}: mode {mode:o} lets group or others read the key: chmod 600 it",
                    path.display()
                ));
            }
        }
        #[cfg(not(unix))]
        let _ = meta;
        let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
        Self::from_hex(&text).map_err(|e| format!("{}: {e}", path.display()))
    }

    /// A fresh key from the operating system's random source.
    pub fn generate() -> Result<Self, String> {
        let mut k = [0u8; 32];
        getrandom::fill(&mut k).map_err(|e| format!("no random source: {e}"))?;
        Ok(Self(k))
    }

    /// Writes the key to a new file (64 hexadecimal digits and a newline), readable by its owner
    /// only; an existing file is never overwritten (the plant holds that key).
    pub fn write_new(&self, path: &Path) -> Result<(), String> {
        use std::io::Write;
        let mut opts = std::fs::OpenOptions::new();
        opts.write(true).create_new(true);
        #[cfg(unix)]
        {
            use std::os::unix::fs::OpenOptionsExt;
            opts.mode(0o600);
        }
        let hex: String = self.0.iter().map(|b| format!("{b:02x}")).collect();
        opts.open(path)
            .and_then(|mut f| f.write_all(format!("{hex}\n").as_bytes()))
            .map_err(|e| format!("{}: {e}", path.display()))
    }

    /// HMAC-SHA256 of `bytes` under the key, ready to finalise or verify.
    fn mac(&self, bytes: &[u8]) -> Hmac<Sha256> {
        let mut mac = <Hmac<Sha256> as Mac>::new_from_slice(&self.0)
            .unwrap_or_else(|_| unreachable!("HMAC takes any key length"));
        mac.update(bytes);
        mac
    }

    fn tag(&self, bytes: &[u8]) -> [u8; TAG_LEN] {
        let full = self.mac(bytes).finalize().into_bytes();
        let mut t = [0u8; TAG_LEN];
        t.copy_from_slice(&full[..TAG_LEN]);
        t
    }

    fn verify(&self, bytes: &[u8], tag: &[u8]) -> bool {
        self.mac(bytes).verify_truncated_left(tag).is_ok()
    }
}

/// Encodes feedback of plant epoch `epoch` into `out`: version 4 if it carries the operator's
/// command, else version 3; the datagram's length.
pub fn encode_feedback(
    fb: &Feedback,
    epoch: u32,
    key: &Key,
    out: &mut [u8; FEEDBACK_V4_LEN],
) -> usize {
    let flags = u8::from(fb.restarted) * RESTARTED
        + u8::from(fb.tension_n.is_some()) * TENSION_VALID
        + u8::from(fb.operator_mps.is_some()) * OPERATOR_VALID
        + u8::from(fb.emergency_stop) * EMERGENCY_STOP;
    let (version, len) = match fb.operator_mps {
        Some(_) => (4, FEEDBACK_V4_LEN),
        None => (3, FEEDBACK_V3_LEN),
    };
    put_header(out, b"HCFB", version, flags, epoch, fb.seq);
    out[6] = mode_code(fb.mode_request);
    out[16..24].copy_from_slice(&fb.time_s.to_le_bytes());
    out[24..32].copy_from_slice(&fb.position_rev.to_le_bytes());
    out[32..40].copy_from_slice(&fb.tension_n.unwrap_or(0.0).to_le_bytes());
    if let Some(v) = fb.operator_mps {
        out[40..48].copy_from_slice(&v.to_le_bytes());
    }
    sign(&mut out[..len], key);
    len
}

/// Decodes and authenticates feedback (version 3 or 4): the feedback and the plant's epoch.
pub fn decode_feedback(b: &[u8], key: &Key) -> Result<(Feedback, u32), Bad> {
    let (version, len, flags) = match b.len() {
        FEEDBACK_V4_LEN => (
            4,
            FEEDBACK_V4_LEN,
            RESTARTED | TENSION_VALID | OPERATOR_VALID | EMERGENCY_STOP,
        ),
        _ => (
            3,
            FEEDBACK_V3_LEN,
            RESTARTED | TENSION_VALID | EMERGENCY_STOP,
        ),
    };
    open(b, len, b"HCFB", version, key)?;
    let mode_request = mode_of(b[6])?;
    let fb = Feedback {
        restarted: b[5] & RESTARTED != 0,
        seq: u32_at(b, 12),
        time_s: f64_at(b, 16),
        position_rev: f64_at(b, 24),
        tension_n: (b[5] & TENSION_VALID != 0).then(|| f64_at(b, 32)),
        operator_mps: (b[5] & OPERATOR_VALID != 0).then(|| f64_at(b, 40)),
        emergency_stop: b[5] & EMERGENCY_STOP != 0,
        mode_request,
    };
    let finite = fb.time_s.is_finite() && fb.position_rev.is_finite();
    if b[5] & !flags != 0
        || !finite
        || fb.tension_n.is_some_and(|t| !t.is_finite())
        || fb
            .operator_mps
            .is_some_and(|v| !(v.is_finite() && v.abs() <= MAX_OPERATOR_MPS))
    {
        return Err(Bad::Field);
    }
    Ok((fb, u32_at(b, 8)))
}

/// Encodes a command for plant epoch `epoch` (version 2).
pub fn encode_command(c: &Command, epoch: u32, key: &Key, out: &mut [u8; COMMAND_V2_LEN]) {
    let mode = if c.brake { 2 } else { u8::from(c.hold) };
    put_header(out, b"HCCM", 2, mode, epoch, c.seq);
    out[16..24].copy_from_slice(&c.valve_v.to_le_bytes());
    sign(out, key);
}

/// Decodes and authenticates a command (version 2 only): the command and the epoch it is for.
pub fn decode_command(b: &[u8], key: &Key) -> Result<(Command, u32), Bad> {
    open(b, COMMAND_V2_LEN, b"HCCM", 2, key)?;
    let c = Command {
        hold: b[5] >= 1,
        brake: b[5] == 2,
        seq: u32_at(b, 12),
        valve_v: f64_at(b, 16),
    };
    if b[5] > 2 || !(3.0..=9.0).contains(&c.valve_v) {
        return Err(Bad::Field);
    }
    Ok((c, u32_at(b, 8)))
}

/// Bytes 0..16 of either datagram: magic, version, flags (or mode), reserved, epoch, seq.
fn put_header(out: &mut [u8], magic: &[u8; 4], version: u8, flags: u8, epoch: u32, seq: u32) {
    out[0..4].copy_from_slice(magic);
    out[4] = version;
    out[5] = flags;
    out[6] = 0;
    out[7] = 0;
    out[8..12].copy_from_slice(&epoch.to_le_bytes());
    out[12..16].copy_from_slice(&seq.to_le_bytes());
}

/// The tag over everything before it, in the datagram's last 16 bytes.
fn sign(out: &mut [u8], key: &Key) {
    let body = out.len() - TAG_LEN;
    let tag = key.tag(&out[..body]);
    out[body..].copy_from_slice(&tag);
}

/// A mode request's byte 6: 0 none, 1 manual, 2 AHC, 3 constant tension.
fn mode_code(m: Option<Mode>) -> u8 {
    match m {
        None => 0,
        Some(Mode::Manual) => 1,
        Some(Mode::Ahc) => 2,
        Some(Mode::ConstantTension) => 3,
    }
}

/// The mode request of byte 6 (any other value is refused).
fn mode_of(b: u8) -> Result<Option<Mode>, Bad> {
    Ok(match b {
        0 => None,
        1 => Some(Mode::Manual),
        2 => Some(Mode::Ahc),
        3 => Some(Mode::ConstantTension),
        _ => return Err(Bad::Field),
    })
}

/// Length, magic, version and reserved bytes, then the tag.
fn open(b: &[u8], len: usize, magic: &[u8; 4], version: u8, key: &Key) -> Result<(), Bad> {
    header(b, len, magic, version)?;
    // (a feedback's byte 6 is its mode request, checked by its decoder)
    if b[6] != 0 && magic != b"HCFB" {
        return Err(Bad::Field);
    }
    if !key.verify(&b[..len - TAG_LEN], &b[len - TAG_LEN..]) {
        return Err(Bad::Auth);
    }
    Ok(())
}

fn header(b: &[u8], len: usize, magic: &[u8; 4], version: u8) -> Result<(), Bad> {
    if b.len() != len {
        return Err(Bad::Length);
    }
    if &b[0..4] != magic {
        return Err(Bad::Magic);
    }
    if b[4] != version {
        return Err(Bad::Version);
    }
    if b[7] != 0 {
        return Err(Bad::Field);
    }
    Ok(())
}

/// The documented test vector (docs/runtime.md, `include/heavecomp_plant.h`): what the runtime's
/// tests, the header's test and the fuzzer's seeds all encode.
pub mod test_vector {
    use super::{Command, Feedback, Key};

    /// The plant's epoch in the vector.
    pub const EPOCH: u32 = 42;

    /// Feedback seq 7, time 1.5 s, position 0.25 rev, tension 9000 N.
    pub const FEEDBACK: Feedback = Feedback {
        restarted: false,
        seq: 7,
        time_s: 1.5,
        position_rev: 0.25,
        tension_n: Some(9000.0),
        operator_mps: None,
        emergency_stop: false,
        mode_request: None,
    };

    /// Command seq 9, control, 7.5 V.
    pub const COMMAND: Command = Command {
        hold: false,
        brake: false,
        seq: 9,
        valve_v: 7.5,
    };

    /// The key 00 01 02 … 1f.
    pub fn key() -> Key {
        let mut k = [0u8; 32];
        for (i, b) in k.iter_mut().enumerate() {
            *b = i as u8;
        }
        Key(k)
    }
}

#[cfg(test)]
mod tests {
    use super::test_vector::{key, COMMAND, EPOCH, FEEDBACK};
    use super::*;

    fn fb() -> Feedback {
        FEEDBACK
    }

    fn hex(b: &[u8]) -> String {
        b.iter().map(|x| format!("{x:02x}")).collect()
    }

    /// The tags were checked with Python's `hmac` (an independent implementation):
    /// `hmac.new(bytes(range(32)), datagram[:40], hashlib.sha256).digest()[:16]`.
    #[test]
    fn the_test_vector_of_docs_runtime_md() {
        let mut out = [0u8; FEEDBACK_V4_LEN];
        let n = encode_feedback(&fb(), EPOCH, &key(), &mut out);
        assert_eq!(n, FEEDBACK_V3_LEN);
        assert_eq!(
            hex(&out[..n]),
            "4843464203020000\
             2a00000007000000\
             000000000000f83f\
             000000000000d03f\
             000000000094c140\
             afaaa35f50bf5a5b9bcb3c44291d530d"
                .replace(' ', "")
        );
        let mut cmd = [0u8; COMMAND_V2_LEN];
        encode_command(&COMMAND, EPOCH, &key(), &mut cmd);
        assert_eq!(
            hex(&cmd),
            "4843434d020000002a000000090000000000000000001e40fec8bf4e64b34d3f40e69e0f905f6364"
        );
    }

    #[test]
    fn round_trip_and_every_forgery_is_refused() {
        let (k, other) = (key(), Key::from_hex(&"ab".repeat(32)).unwrap());
        let mut buf = [0u8; FEEDBACK_V4_LEN];
        encode_feedback(&fb(), 42, &k, &mut buf);
        let out: [u8; FEEDBACK_V3_LEN] = buf[..FEEDBACK_V3_LEN].try_into().unwrap();
        assert_eq!(decode_feedback(&out, &k), Ok((fb(), 42)));
        assert_eq!(decode_feedback(&out, &other), Err(Bad::Auth));
        for i in 0..FEEDBACK_V3_LEN * 8 {
            let mut flipped = out;
            flipped[i / 8] ^= 1 << (i % 8);
            assert!(decode_feedback(&flipped, &k).is_err(), "bit {i}");
        }
        let c = Command {
            hold: true,
            brake: false,
            seq: 3,
            valve_v: 6.0,
        };
        let mut cmd = [0u8; COMMAND_V2_LEN];
        encode_command(&c, 5, &k, &mut cmd);
        assert_eq!(decode_command(&cmd, &k), Ok((c, 5)));
        assert_eq!(decode_command(&cmd, &other), Err(Bad::Auth));
        // the unauthenticated versions are not accepted for the authenticated ones
        let mut v2 = [0u8; crate::protocol::FEEDBACK_LEN];
        fb().encode(&mut v2);
        assert_eq!(decode_feedback(&v2, &k), Err(Bad::Length));
    }

    #[test]
    fn the_operators_command_travels_in_version_4() {
        let k = key();
        let with = Feedback {
            operator_mps: Some(-0.25),
            emergency_stop: false,
            ..fb()
        };
        let mut out = [0u8; FEEDBACK_V4_LEN];
        assert_eq!(encode_feedback(&with, 42, &k, &mut out), FEEDBACK_V4_LEN);
        assert_eq!((out[4], out[5]), (4, TENSION_VALID | OPERATOR_VALID));
        assert_eq!(decode_feedback(&out, &k), Ok((with, 42)));
        for i in 0..FEEDBACK_V4_LEN * 8 {
            let mut flipped = out;
            flipped[i / 8] ^= 1 << (i % 8);
            assert!(decode_feedback(&flipped, &k).is_err(), "bit {i}");
        }
        // a command beyond ±5 m/s, signed or not, is refused
        let fast = Feedback {
            operator_mps: Some(9.0),
            emergency_stop: false,
            ..fb()
        };
        encode_feedback(&fast, 42, &k, &mut out);
        assert_eq!(decode_feedback(&out, &k), Err(Bad::Field));
        // the operator's flag in version 3 is a bad field; another length is a bad length
        let mut v3 = [0u8; FEEDBACK_V4_LEN];
        encode_feedback(&fb(), 42, &k, &mut v3);
        v3[5] |= OPERATOR_VALID;
        sign(&mut v3[..FEEDBACK_V3_LEN], &k);
        assert_eq!(decode_feedback(&v3[..FEEDBACK_V3_LEN], &k), Err(Bad::Field));
        assert_eq!(decode_feedback(&[0u8; 100], &k), Err(Bad::Length));
    }

    /// Byte 6 of an authenticated feedback carries the mode request (0 none … 3 constant
    /// tension); any other value, or a non-zero byte 6 in a command, is a bad field.
    #[test]
    fn a_mode_request_travels_in_byte_6() {
        let k = key();
        for (m, code) in [
            (None, 0),
            (Some(Mode::Manual), 1),
            (Some(Mode::Ahc), 2),
            (Some(Mode::ConstantTension), 3),
        ] {
            let with = Feedback {
                mode_request: m,
                ..fb()
            };
            let mut out = [0u8; FEEDBACK_V4_LEN];
            let n = encode_feedback(&with, 42, &k, &mut out);
            assert_eq!(out[6], code);
            assert_eq!(decode_feedback(&out[..n], &k), Ok((with, 42)));
        }
        let mut out = [0u8; FEEDBACK_V4_LEN];
        let n = encode_feedback(&fb(), 42, &k, &mut out);
        out[6] = 4;
        sign(&mut out[..n], &k);
        assert_eq!(decode_feedback(&out[..n], &k), Err(Bad::Field));
        let mut cmd = [0u8; COMMAND_V2_LEN];
        let c = Command {
            hold: false,
            brake: false,
            seq: 1,
            valve_v: 6.0,
        };
        encode_command(&c, 5, &k, &mut cmd);
        cmd[6] = 1;
        sign(&mut cmd, &k);
        assert_eq!(decode_command(&cmd, &k), Err(Bad::Field));
    }

    #[test]
    fn key_files_are_checked() {
        assert!(Key::from_hex("abc").is_err());
        assert!(Key::from_hex(&"zz".repeat(32)).is_err());
        let dir = std::env::temp_dir().join(format!("heavecomp-key-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let f = dir.join("plant.key");
        std::fs::write(&f, format!("{}\n", "0f".repeat(32))).unwrap();
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            std::fs::set_permissions(&f, std::fs::Permissions::from_mode(0o644)).unwrap();
            let e = Key::load(&f).unwrap_err();
            assert!(
                e.contains("mode 644 lets group or others read the key"),
                "{e}"
            );
            std::fs::set_permissions(&f, std::fs::Permissions::from_mode(0o600)).unwrap();
        }
        assert!(Key::load(&f).is_ok());
        // a generated key: owner-only, loads back, never overwrites
        let g = dir.join("new.key");
        let k = Key::generate().unwrap();
        k.write_new(&g).unwrap();
        assert_eq!(Key::load(&g).unwrap(), k);
        let e = Key::generate().unwrap().write_new(&g).unwrap_err();
        assert!(e.contains("exists"), "{e}");
        assert_eq!(Key::load(&g).unwrap(), k);
        assert_ne!(Key::generate().unwrap(), k);
        std::fs::remove_dir_all(&dir).ok();
    }
}
