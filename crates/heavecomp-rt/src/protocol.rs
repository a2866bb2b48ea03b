//! The plant I/O protocol: how the runtime talks to the valve driver, the encoder and the load cell
//! (a DAQ, a PLC, or `heavecomp-hil plant`). UDP datagrams, little-endian, fixed length,
//! versioned, CRC-checked.
//!
//! ```text
//! feedback, plant → runtime (version 2: 40 bytes)  command, runtime → plant (version 1: 24 bytes)
//!  0  4  magic  "HCFB"                               0  4  magic  "HCCM"
//!  4  1  version = 2                                 4  1  version = 1
//!  5  1  flags: bit 0 plant (re)started              5  1  mode: 0 control, 1 hold (valve to the value given)
//!           bit 1 tension valid                      6  2  reserved = 0
//!  6  2  reserved = 0                                8  4  seq u32
//!  8  4  seq u32 (restarts at 0 with the plant)     12  8  valve signal [V] f64, in [3, 9]
//! 12  8  plant time [s] f64                         20  4  CRC-32 (IEEE) of bytes 0..20
//! 20  8  motor position [rev] f64 (encoder)
//! 28  8  cable tension [N] f64 (load cell; read only with flag bit 1)
//! 36  4  CRC-32 (IEEE) of bytes 0..36
//! ```
//!
//! Feedback version 1 (32 bytes: no tension, its CRC at 28..32) is still accepted, so a plant
//! without a load cell keeps its driver. The tension feeds the payload damping of
//! `heavecomp_core::pipeline::PayloadCompensation`; without it the drum tracks the set-point.
//!
//! The valve signal is the corrected signal before dither: the valve driver adds the dither
//! (thesis §3.4) at its own rate, as the offline runner does at every plant step.

/// Feedback protocol version (version 1 is accepted too).
pub const FEEDBACK_VERSION: u8 = 2;
/// Command protocol version.
pub const COMMAND_VERSION: u8 = 1;
/// Feedback datagram length [bytes] (version 2).
pub const FEEDBACK_LEN: usize = 40;
/// Feedback datagram length of version 1 [bytes].
pub const FEEDBACK_V1_LEN: usize = 32;
/// Command datagram length [bytes].
pub const COMMAND_LEN: usize = 24;
const FEEDBACK_MAGIC: &[u8; 4] = b"HCFB";
const COMMAND_MAGIC: &[u8; 4] = b"HCCM";
const RESTARTED: u8 = 1;
const TENSION_VALID: u8 = 2;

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
    /// Cable tension [N], if the plant has a load cell and its reading is valid.
    pub tension_n: Option<f64>,
    /// The operator's pay-out command [m/s of line, + pays out], if the plant relays a joystick
    /// (authenticated feedback version 4 only, [`crate::auth`]).
    pub operator_mps: Option<f64>,
    /// The emergency stop is pressed at the plant (authenticated feedback, flag bit 3): the
    /// runtime holds the valve neutral until it is released ([`crate::failsafe`]).
    pub emergency_stop: bool,
    /// The operating mode the operator's selector asks for (authenticated feedback, byte 6),
    /// taken with the runtime's `[modes]` ([`heavecomp_core::modes`]).
    pub mode_request: Option<heavecomp_core::modes::Mode>,
}

/// Runtime → plant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Command {
    /// The runtime is holding (fail-safe): `valve_v` is the hold value.
    pub hold: bool,
    /// The runtime asks the plant to apply its brake (it holds for an emergency stop; the
    /// authenticated command only: mode 2).
    pub brake: bool,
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
    /// The authentication tag does not match (a forged, corrupted or other-key datagram).
    Auth,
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
            Bad::Auth => "auth",
        }
    }
}

pub(crate) fn f64_at(b: &[u8], at: usize) -> f64 {
    let mut a = [0u8; 8];
    a.copy_from_slice(&b[at..at + 8]);
    f64::from_le_bytes(a)
}

pub(crate) fn u32_at(b: &[u8], at: usize) -> u32 {
    let mut a = [0u8; 4];
    a.copy_from_slice(&b[at..at + 4]);
    u32::from_le_bytes(a)
}

/// Length, magic, `version` (one of `versions`, each with its length), CRC and reserved bytes.
fn check(b: &[u8], versions: &[(u8, usize)], magic: &[u8; 4]) -> Result<u8, Bad> {
    if !versions.iter().any(|&(_, len)| len == b.len()) {
        return Err(Bad::Length);
    }
    if &b[0..4] != magic {
        return Err(Bad::Magic);
    }
    let Some(&(version, len)) = versions.iter().find(|&&(v, _)| v == b[4]) else {
        return Err(Bad::Version);
    };
    if len != b.len() {
        return Err(Bad::Length);
    }
    if crc32fast::hash(&b[..len - 4]) != u32_at(b, len - 4) {
        return Err(Bad::Crc);
    }
    if b[6] != 0 || b[7] != 0 {
        return Err(Bad::Field);
    }
    Ok(version)
}

impl Feedback {
    /// Encodes into `out` (version 2).
    pub fn encode(&self, out: &mut [u8; FEEDBACK_LEN]) {
        out[0..4].copy_from_slice(FEEDBACK_MAGIC);
        out[4] = FEEDBACK_VERSION;
        out[5] = u8::from(self.restarted) * RESTARTED
            + u8::from(self.tension_n.is_some()) * TENSION_VALID;
        out[6] = 0;
        out[7] = 0;
        out[8..12].copy_from_slice(&self.seq.to_le_bytes());
        out[12..20].copy_from_slice(&self.time_s.to_le_bytes());
        out[20..28].copy_from_slice(&self.position_rev.to_le_bytes());
        out[28..36].copy_from_slice(&self.tension_n.unwrap_or(0.0).to_le_bytes());
        let crc = crc32fast::hash(&out[..36]);
        out[36..40].copy_from_slice(&crc.to_le_bytes());
    }

    /// Decodes and validates a datagram of version 2 or 1.
    pub fn decode(b: &[u8]) -> Result<Self, Bad> {
        let version = check(
            b,
            &[(FEEDBACK_VERSION, FEEDBACK_LEN), (1, FEEDBACK_V1_LEN)],
            FEEDBACK_MAGIC,
        )?;
        let flags = if version == 1 {
            RESTARTED
        } else {
            RESTARTED | TENSION_VALID
        };
        let f = Feedback {
            restarted: b[5] & RESTARTED != 0,
            seq: u32_at(b, 8),
            time_s: f64_at(b, 12),
            position_rev: f64_at(b, 20),
            tension_n: (b[5] & TENSION_VALID != 0 && version >= 2).then(|| f64_at(b, 28)),
            operator_mps: None,
            emergency_stop: false,
            mode_request: None,
        };
        if b[5] & !flags != 0
            || !f.time_s.is_finite()
            || !f.position_rev.is_finite()
            || f.tension_n.is_some_and(|t| !t.is_finite())
        {
            return Err(Bad::Field);
        }
        Ok(f)
    }
}

impl Command {
    /// Encodes into `out`.
    pub fn encode(&self, out: &mut [u8; COMMAND_LEN]) {
        out[0..4].copy_from_slice(COMMAND_MAGIC);
        out[4] = COMMAND_VERSION;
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
        check(b, &[(COMMAND_VERSION, COMMAND_LEN)], COMMAND_MAGIC)?;
        let c = Command {
            hold: b[5] == 1,
            brake: false,
            seq: u32_at(b, 8),
            valve_v: f64_at(b, 12),
        };
        if b[5] > 1 || !(3.0..=9.0).contains(&c.valve_v) {
            return Err(Bad::Field);
        }
        Ok(c)
    }
}

/// The largest step ahead a feedback sequence number may take [datagrams]: about a minute at
/// 1 kHz. A datagram further ahead is refused (`feedback.far_ahead`) without moving the
/// reference, so a forged one cannot lock the real plant out.
pub const MAX_SEQ_AHEAD: u32 = 1 << 16;

/// How a feedback datagram's sequence number stands against the last accepted one.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Order {
    /// Newer: read it.
    Next,
    /// The plant restarted (its flag, with its sequence going back or the flag newly set): read it
    /// and start over.
    Restart,
    /// Nothing accepted for longer than the feedback timeout: read it and take its sequence as the
    /// new reference (the runtime is holding meanwhile).
    Resync,
    /// Not newer (a replay, a duplicate, out of order): refuse.
    Old,
    /// Too far ahead to be the plant's next: refuse.
    FarAhead,
    /// From an earlier epoch of the plant (authenticated protocol), or a new epoch without the
    /// restart flag: refuse.
    StaleEpoch,
}

/// Feedback sequence numbers compared with serial-number arithmetic (RFC 1982, 32-bit), so the
/// wrap after 2³² datagrams (49.7 days at 1 kHz) is an ordinary step.
#[derive(Debug, Clone, Copy, Default)]
pub struct Sequence {
    last: Option<(u32, bool)>,
    accepted_at_s: f64,
    epoch: Option<u32>,
}

impl Sequence {
    /// The plant's epoch of the last accepted feedback (0 before any, or unauthenticated).
    pub fn epoch(&self) -> u32 {
        self.epoch.unwrap_or(0)
    }

    /// Judges `fb` of plant epoch `epoch` (0 for the unauthenticated protocol) arriving at `now_s`
    /// (the runtime's clock); a feedback silence longer than `timeout_s` allows a
    /// resynchronisation. A new epoch must be newer (serial arithmetic) and come with the restart
    /// flag, or after a silence: an old epoch's datagram, replayed, is refused. Accepting ones move
    /// the reference.
    pub fn judge(&mut self, fb: &Feedback, epoch: u32, now_s: f64, timeout_s: f64) -> Order {
        if let Some(e) = self.epoch.filter(|&e| e != epoch) {
            let newer = epoch.wrapping_sub(e) < 1 << 31;
            let silent = now_s - self.accepted_at_s > timeout_s;
            if !newer || !(fb.restarted || silent) {
                return Order::StaleEpoch;
            }
            // a new epoch: the plant restarted, its sequence starts over
            self.epoch = Some(epoch);
            self.last = Some((fb.seq, fb.restarted));
            self.accepted_at_s = now_s;
            return Order::Restart;
        }
        self.epoch = Some(epoch);
        let order = match self.last {
            None => Order::Next,
            Some((last, flagged)) => {
                let ahead = fb.seq.wrapping_sub(last);
                let newer = ahead != 0 && ahead < 1 << 31;
                if fb.restarted && (!newer || !flagged) {
                    Order::Restart
                } else if now_s - self.accepted_at_s > timeout_s {
                    Order::Resync
                } else if !newer {
                    Order::Old
                } else if ahead > MAX_SEQ_AHEAD {
                    Order::FarAhead
                } else {
                    Order::Next
                }
            }
        };
        if !matches!(order, Order::Old | Order::FarAhead) {
            self.last = Some((fb.seq, fb.restarted));
            self.accepted_at_s = now_s;
        }
        order
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    impl Sequence {
        /// [`Sequence::judge`] of the unauthenticated protocol (epoch 0).
        fn judge0(&mut self, fb: &Feedback, now_s: f64, timeout_s: f64) -> Order {
            self.judge(fb, 0, now_s, timeout_s)
        }
    }

    #[test]
    fn an_old_epoch_is_refused_and_a_new_one_needs_the_restart_flag() {
        let mut s = Sequence::default();
        let at = |seq, restarted| Feedback {
            restarted,
            seq,
            time_s: 0.0,
            position_rev: 0.0,
            tension_n: None,
            operator_mps: None,
            emergency_stop: false,
            mode_request: None,
        };
        assert_eq!(s.judge(&at(500, false), 7, 0.0, 0.1), Order::Next);
        // a new epoch without the flag: refused; with it: a restart, its sequence from 0
        assert_eq!(s.judge(&at(0, false), 8, 0.001, 0.1), Order::StaleEpoch);
        assert_eq!(s.judge(&at(0, true), 8, 0.002, 0.1), Order::Restart);
        assert_eq!(s.epoch(), 8);
        // the old epoch's datagrams, replayed (even with the flag), are refused
        assert_eq!(s.judge(&at(501, true), 7, 0.003, 0.1), Order::StaleEpoch);
        assert_eq!(s.judge(&at(1, false), 8, 0.004, 0.1), Order::Next);
    }

    fn fb(seq: u32, restarted: bool) -> Feedback {
        Feedback {
            restarted,
            seq,
            time_s: 0.0,
            position_rev: 0.0,
            tension_n: None,
            operator_mps: None,
            emergency_stop: false,
            mode_request: None,
        }
    }

    #[test]
    fn sequence_wraps_refuses_replays_and_forgeries_and_resynchronises() {
        let mut s = Sequence::default();
        let mut t = 0.0;
        let mut seq = u32::MAX - 2500;
        assert_eq!(s.judge0(&fb(seq, false), t, 0.1), Order::Next);
        // 5000 datagrams across the wrap: every one in order
        for _ in 0..5000 {
            seq = seq.wrapping_add(1);
            t += 0.001;
            assert_eq!(s.judge0(&fb(seq, false), t, 0.1), Order::Next, "{seq}");
        }
        // a replay and a forged far-ahead one are refused, and the real plant goes on
        assert_eq!(
            s.judge0(&fb(seq.wrapping_sub(10), false), t, 0.1),
            Order::Old
        );
        assert_eq!(s.judge0(&fb(seq, false), t, 0.1), Order::Old);
        assert_eq!(
            s.judge0(&fb(seq.wrapping_add(1 << 20), false), t, 0.1),
            Order::FarAhead
        );
        assert!(matches!(
            s.judge0(&fb(0xF000_0000, false), t, 0.1),
            Order::Old | Order::FarAhead
        ));
        assert_eq!(
            s.judge0(&fb(seq.wrapping_add(1), false), t + 0.001, 0.1),
            Order::Next
        );
        seq = seq.wrapping_add(1);
        // a restarted plant (flag, its sequence from 0) and, after a silence, any sequence
        assert_eq!(s.judge0(&fb(0, true), t + 0.002, 0.1), Order::Restart);
        assert_eq!(s.judge0(&fb(1, true), t + 0.003, 0.1), Order::Next);
        assert_eq!(s.judge0(&fb(2, false), t + 0.004, 0.1), Order::Next);
        assert_eq!(s.judge0(&fb(seq, false), t + 1.0, 0.1), Order::Resync);
    }
    use proptest::prelude::*;

    fn feedback(position_rev: f64, tension_n: Option<f64>) -> [u8; FEEDBACK_LEN] {
        let mut b = [0u8; FEEDBACK_LEN];
        Feedback {
            restarted: false,
            seq: 1,
            time_s: 0.0,
            position_rev,
            tension_n,
            operator_mps: None,
            emergency_stop: false,
            mode_request: None,
        }
        .encode(&mut b);
        b
    }

    /// A version-1 datagram, as a driver written for it sends.
    fn feedback_v1(flags: u8, position_rev: f64) -> [u8; FEEDBACK_V1_LEN] {
        let mut b = [0u8; FEEDBACK_V1_LEN];
        b[0..4].copy_from_slice(b"HCFB");
        b[4] = 1;
        b[5] = flags;
        b[8..12].copy_from_slice(&3u32.to_le_bytes());
        b[12..20].copy_from_slice(&0.5f64.to_le_bytes());
        b[20..28].copy_from_slice(&position_rev.to_le_bytes());
        let crc = crc32fast::hash(&b[..28]);
        b[28..32].copy_from_slice(&crc.to_le_bytes());
        b
    }

    #[test]
    fn round_trip() {
        for tension_n in [Some(8858.4), None] {
            let f = Feedback {
                restarted: true,
                seq: 7,
                time_s: 1.25,
                position_rev: -3.5,
                tension_n,
                operator_mps: None,
                emergency_stop: false,
                mode_request: None,
            };
            let mut b = [0u8; FEEDBACK_LEN];
            f.encode(&mut b);
            assert_eq!(Feedback::decode(&b), Ok(f));
        }
        let c = Command {
            hold: false,
            brake: false,
            seq: 9,
            valve_v: 7.5,
        };
        let mut b = [0u8; COMMAND_LEN];
        c.encode(&mut b);
        assert_eq!(Command::decode(&b), Ok(c));
    }

    #[test]
    fn version_1_feedback_is_accepted_without_a_tension() {
        assert_eq!(
            Feedback::decode(&feedback_v1(1, 2.5)),
            Ok(Feedback {
                restarted: true,
                seq: 3,
                time_s: 0.5,
                position_rev: 2.5,
                tension_n: None,
                operator_mps: None,
                emergency_stop: false,
                mode_request: None,
            })
        );
        // version 1 has no tension flag
        assert_eq!(Feedback::decode(&feedback_v1(2, 2.5)), Err(Bad::Field));
    }

    #[test]
    fn each_corruption_is_named() {
        let b = feedback(0.0, Some(1.0));
        assert_eq!(Feedback::decode(&b[..31]), Err(Bad::Length));
        let mut m = b;
        m[0] = b'X';
        assert_eq!(Feedback::decode(&m), Err(Bad::Magic));
        let mut v = b;
        v[4] = 3;
        assert_eq!(Feedback::decode(&v), Err(Bad::Version));
        // a version-2 datagram labelled version 1 has the wrong length for it
        v[4] = 1;
        assert_eq!(Feedback::decode(&v), Err(Bad::Length));
        let mut c = b;
        c[21] ^= 0x40;
        assert_eq!(Feedback::decode(&c), Err(Bad::Crc));
        // a NaN position or a NaN tension with a valid CRC
        assert_eq!(Feedback::decode(&feedback(f64::NAN, None)), Err(Bad::Field));
        assert_eq!(
            Feedback::decode(&feedback(0.0, Some(f64::NAN))),
            Err(Bad::Field)
        );
        // a tension not flagged valid is not read
        let unflagged = Feedback::decode(&feedback(0.0, None)).unwrap();
        assert_eq!(unflagged.tension_n, None);
        let mut cmd = [0u8; COMMAND_LEN];
        Command {
            hold: false,
            brake: false,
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
            let mut b = feedback(1.5, Some(9000.0));
            b[bit / 8] ^= 1 << (bit % 8);
            prop_assert!(Feedback::decode(&b).is_err());
        }
    }
}
