//! The plant I/O protocol: how the runtime talks to the valve driver and the encoder (a DAQ, a PLC,
//! or `heavecomp-rt hil-plant`). UDP datagrams, little-endian, fixed length, versioned, CRC-checked.
//!
//! ```text
//! feedback, plant → runtime (32 bytes)          command, runtime → plant (24 bytes)
//!  0  4  magic  "HCFB"                            0  4  magic  "HCCM"
//!  4  1  version = 1                              4  1  version = 1
//!  5  1  flags: bit 0 plant (re)started           5  1  mode: 0 control, 1 hold (valve to the value given)
//!  6  2  reserved = 0                             6  2  reserved = 0
//!  8  4  seq u32 (restarts at 0 with the plant)   8  4  seq u32
//! 12  8  plant time [s] f64                      12  8  valve signal [V] f64, in [3, 9]
//! 20  8  motor position [rev] f64 (encoder)      20  4  CRC-32 (IEEE) of bytes 0..20
//! 28  4  CRC-32 (IEEE) of bytes 0..28
//! ```
//!
//! The valve signal is the corrected signal before dither: the valve driver adds the dither
//! (thesis §3.4) at its own rate, as the offline runner does at every plant step.

/// Protocol version.
pub const VERSION: u8 = 1;
/// Feedback datagram length [bytes].
pub const FEEDBACK_LEN: usize = 32;
/// Command datagram length [bytes].
pub const COMMAND_LEN: usize = 24;
const FEEDBACK_MAGIC: &[u8; 4] = b"HCFB";
const COMMAND_MAGIC: &[u8; 4] = b"HCCM";

/// Plant → runtime.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Feedback {
    /// The plant (re)started: its sequence restarts and its state is new.
    pub restarted: bool,
    /// Sequence number.
    pub seq: u32,
    /// Plant clock [s].
    pub time_s: f64,
    /// Encoder position [rev].
    pub position_rev: f64,
}

/// Runtime → plant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Command {
    /// The runtime is holding (fail-safe): `valve_v` is the hold value.
    pub hold: bool,
    /// Sequence number.
    pub seq: u32,
    /// Valve signal [V].
    pub valve_v: f64,
}

/// Why a datagram was rejected.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Bad {
    /// Not the datagram's length.
    Length,
    /// Wrong magic bytes.
    Magic,
    /// A version this runtime does not speak.
    Version,
    /// CRC mismatch (corrupted).
    Crc,
    /// A value is NaN, infinite or out of range, or a reserved field is set.
    Field,
}

impl Bad {
    /// A stable name for counting.
    pub fn name(self) -> &'static str {
        match self {
            Bad::Length => "length",
            Bad::Magic => "magic",
            Bad::Version => "version",
            Bad::Crc => "crc",
            Bad::Field => "field",
        }
    }
}

fn f64_at(b: &[u8], at: usize) -> f64 {
    let mut a = [0u8; 8];
    a.copy_from_slice(&b[at..at + 8]);
    f64::from_le_bytes(a)
}

fn u32_at(b: &[u8], at: usize) -> u32 {
    let mut a = [0u8; 4];
    a.copy_from_slice(&b[at..at + 4]);
    u32::from_le_bytes(a)
}

fn check(b: &[u8], len: usize, magic: &[u8; 4]) -> Result<(), Bad> {
    if b.len() != len {
        return Err(Bad::Length);
    }
    if &b[0..4] != magic {
        return Err(Bad::Magic);
    }
    if b[4] != VERSION {
        return Err(Bad::Version);
    }
    if crc32fast::hash(&b[..len - 4]) != u32_at(b, len - 4) {
        return Err(Bad::Crc);
    }
    if b[6] != 0 || b[7] != 0 {
        return Err(Bad::Field);
    }
    Ok(())
}

impl Feedback {
    /// Encodes into `out`.
    pub fn encode(&self, out: &mut [u8; FEEDBACK_LEN]) {
        out[0..4].copy_from_slice(FEEDBACK_MAGIC);
        out[4] = VERSION;
        out[5] = u8::from(self.restarted);
        out[6] = 0;
        out[7] = 0;
        out[8..12].copy_from_slice(&self.seq.to_le_bytes());
        out[12..20].copy_from_slice(&self.time_s.to_le_bytes());
        out[20..28].copy_from_slice(&self.position_rev.to_le_bytes());
        let crc = crc32fast::hash(&out[..28]);
        out[28..32].copy_from_slice(&crc.to_le_bytes());
    }

    /// Decodes and validates a datagram.
    pub fn decode(b: &[u8]) -> Result<Self, Bad> {
        check(b, FEEDBACK_LEN, FEEDBACK_MAGIC)?;
        let f = Feedback {
            restarted: b[5] & 1 == 1,
            seq: u32_at(b, 8),
            time_s: f64_at(b, 12),
            position_rev: f64_at(b, 20),
        };
        if b[5] & !1 != 0 || !f.time_s.is_finite() || !f.position_rev.is_finite() {
            return Err(Bad::Field);
        }
        Ok(f)
    }
}

impl Command {
    /// Encodes into `out`.
    pub fn encode(&self, out: &mut [u8; COMMAND_LEN]) {
        out[0..4].copy_from_slice(COMMAND_MAGIC);
        out[4] = VERSION;
        out[5] = u8::from(self.hold);
        out[6] = 0;
        out[7] = 0;
        out[8..12].copy_from_slice(&self.seq.to_le_bytes());
        out[12..20].copy_from_slice(&self.valve_v.to_le_bytes());
        let crc = crc32fast::hash(&out[..20]);
        out[20..24].copy_from_slice(&crc.to_le_bytes());
    }

    /// Decodes and validates a datagram (the valve signal must be in [3, 9] V).
    pub fn decode(b: &[u8]) -> Result<Self, Bad> {
        check(b, COMMAND_LEN, COMMAND_MAGIC)?;
        let c = Command {
            hold: b[5] == 1,
            seq: u32_at(b, 8),
            valve_v: f64_at(b, 12),
        };
        if b[5] > 1 || !(3.0..=9.0).contains(&c.valve_v) {
            return Err(Bad::Field);
        }
        Ok(c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn round_trip() {
        let f = Feedback {
            restarted: true,
            seq: 7,
            time_s: 1.25,
            position_rev: -3.5,
        };
        let mut b = [0u8; FEEDBACK_LEN];
        f.encode(&mut b);
        assert_eq!(Feedback::decode(&b), Ok(f));
        let c = Command {
            hold: false,
            seq: 9,
            valve_v: 7.5,
        };
        let mut b = [0u8; COMMAND_LEN];
        c.encode(&mut b);
        assert_eq!(Command::decode(&b), Ok(c));
    }

    #[test]
    fn each_corruption_is_named() {
        let mut b = [0u8; FEEDBACK_LEN];
        Feedback {
            restarted: false,
            seq: 1,
            time_s: 0.0,
            position_rev: 0.0,
        }
        .encode(&mut b);
        assert_eq!(Feedback::decode(&b[..31]), Err(Bad::Length));
        let mut m = b;
        m[0] = b'X';
        assert_eq!(Feedback::decode(&m), Err(Bad::Magic));
        let mut v = b;
        v[4] = 2;
        assert_eq!(Feedback::decode(&v), Err(Bad::Version));
        let mut c = b;
        c[21] ^= 0x40;
        assert_eq!(Feedback::decode(&c), Err(Bad::Crc));
        // a NaN position with a valid CRC
        let mut n = [0u8; FEEDBACK_LEN];
        Feedback {
            restarted: false,
            seq: 1,
            time_s: 0.0,
            position_rev: f64::NAN,
        }
        .encode(&mut n);
        assert_eq!(Feedback::decode(&n), Err(Bad::Field));
        let mut cmd = [0u8; COMMAND_LEN];
        Command {
            hold: false,
            seq: 1,
            valve_v: 12.0,
        }
        .encode(&mut cmd);
        assert_eq!(Command::decode(&cmd), Err(Bad::Field));
    }

    proptest! {
        #[test]
        fn arbitrary_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..64)) {
            let _ = Feedback::decode(&bytes);
            let _ = Command::decode(&bytes);
        }

        #[test]
        fn any_single_bit_flip_is_caught(bit in 0usize..(FEEDBACK_LEN * 8)) {
            let mut b = [0u8; FEEDBACK_LEN];
            Feedback { restarted: false, seq: 42, time_s: 3.0, position_rev: 1.5 }.encode(&mut b);
            b[bit / 8] ^= 1 << (bit % 8);
            prop_assert!(Feedback::decode(&b).is_err());
        }
    }
}
