//! TSS1 (ASCII, 27 bytes with CR LF):
//!
//! ```text
//! :XXAAAASMHHHHQMRRRRSMPPPP<CR><LF>
//!  XX    horizontal acceleration, hex, 3.835 cm/s² per unit
//!  AAAA  vertical acceleration, hex two's complement, 0.0625 cm/s² per unit
//!  S     space;  M sign (space or '-');  HHHH heave [cm], positive up
//!  Q     status: U/u unaided, G/g velocity-aided, H/h heading-aided, F/f both; upper case = stable
//!  M RRRR roll [0.01°];  S M PPPP pitch [0.01°]
//! ```
//!
//! Example (mru-formats.md): `:1A4770 -0016H 0429 -0680` → heave −0.16 m, roll 4.29°, pitch −6.80°.
//! A lower-case status marks the sample invalid.

use super::{MotionSample, Reject};

/// Per-installation TSS1 options.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tss1Config {
    /// Sign applied to the reported heave to make it positive up: +1 (the TSS1 convention) or −1.
    pub heave_sign: f64,
}

impl Default for Tss1Config {
    fn default() -> Self {
        Self { heave_sign: 1.0 }
    }
}

fn signed_4(sign: u8, digits: &[u8]) -> Result<f64, Reject> {
    let mut v = 0u32;
    for &d in digits {
        if !d.is_ascii_digit() {
            return Err(Reject::Field);
        }
        v = v * 10 + (d - b'0') as u32;
    }
    match sign {
        b' ' => Ok(v as f64),
        b'-' => Ok(-(v as f64)),
        _ => Err(Reject::Field),
    }
}

/// Parses one TSS1 message (with or without the trailing CR LF).
pub fn parse(msg: &[u8], cfg: &Tss1Config) -> Result<MotionSample, Reject> {
    let body = msg
        .strip_suffix(b"\r\n")
        .or_else(|| msg.strip_suffix(b"\n"))
        .unwrap_or(msg);
    if body.len() < 25 {
        return Err(Reject::Truncated);
    }
    if body.len() > 25 {
        return Err(Reject::TooLong);
    }
    if body[0] != b':' || body[7] != b' ' || body[19] != b' ' {
        return Err(Reject::Framing);
    }
    if !body[1..7].iter().all(u8::is_ascii_hexdigit) {
        return Err(Reject::Field);
    }
    let heave_cm = signed_4(body[8], &body[9..13])?;
    let status = body[13];
    let valid = match status {
        b'U' | b'G' | b'H' | b'F' => true,
        b'u' | b'g' | b'h' | b'f' => false,
        _ => return Err(Reject::Field),
    };
    let roll = signed_4(body[14], &body[15..19])? * 0.01;
    let pitch = signed_4(body[20], &body[21..25])? * 0.01;
    Ok(MotionSample {
        heave_m: cfg.heave_sign * heave_cm * 0.01,
        roll_deg: roll,
        pitch_deg: pitch,
        valid,
    })
}

/// Formats a TSS1 message for `heave_m` (positive up), roll and pitch [deg], into `out` (27
/// bytes with CR LF); accelerations are written as zero. Values are clamped to the format's range.
pub fn format(heave_m: f64, roll_deg: f64, pitch_deg: f64, valid: bool, out: &mut [u8; 27]) {
    fn put(v: f64, scale: f64, sign: &mut u8, digits: &mut [u8]) {
        let n = if v.is_finite() {
            libm::round(v * scale).clamp(-9999.0, 9999.0)
        } else {
            0.0
        };
        *sign = if n < 0.0 { b'-' } else { b' ' };
        let mut a = n.abs() as u32;
        for d in digits.iter_mut().rev() {
            *d = b'0' + (a % 10) as u8;
            a /= 10;
        }
    }
    out.copy_from_slice(b":000000  0000U 0000  0000\r\n");
    let (head, rest) = out.split_at_mut(9);
    put(heave_m, 100.0, &mut head[8], &mut rest[..4]);
    out[13] = if valid { b'U' } else { b'u' };
    let (head, rest) = out.split_at_mut(15);
    put(roll_deg, 100.0, &mut head[14], &mut rest[..4]);
    let (head, rest) = out.split_at_mut(21);
    put(pitch_deg, 100.0, &mut head[20], &mut rest[..4]);
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn decodes_the_reference_example() {
        let s = parse(b":1A4770 -0016H 0429 -0680\r\n", &Tss1Config::default()).unwrap();
        assert!(
            (s.heave_m + 0.16).abs() < 1e-12
                && (s.roll_deg - 4.29).abs() < 1e-12
                && (s.pitch_deg + 6.80).abs() < 1e-12
        );
        assert!(s.valid);
    }

    #[test]
    fn lower_case_status_is_invalid_and_sign_is_configurable() {
        let s = parse(
            b":1A4770  0016h 0429 -0680",
            &Tss1Config { heave_sign: -1.0 },
        )
        .unwrap();
        assert!(!s.valid && (s.heave_m + 0.16).abs() < 1e-12);
    }

    #[test]
    fn malformed_messages_are_rejected_by_reason() {
        let cfg = Tss1Config::default();
        assert_eq!(
            parse(b":1A4770 -0016H 0429 -068", &cfg),
            Err(Reject::Truncated)
        );
        assert_eq!(
            parse(b":1A4770 -0016H 0429 -06800", &cfg),
            Err(Reject::TooLong)
        );
        assert_eq!(
            parse(b";1A4770 -0016H 0429 -0680", &cfg),
            Err(Reject::Framing)
        );
        assert_eq!(
            parse(b":1A4770 -00x6H 0429 -0680", &cfg),
            Err(Reject::Field)
        );
        assert_eq!(
            parse(b":1A4770 -0016Z 0429 -0680", &cfg),
            Err(Reject::Field)
        );
        assert_eq!(
            parse(b":1A47Z0 -0016H 0429 -0680", &cfg),
            Err(Reject::Field)
        );
    }

    #[test]
    fn format_round_trips() {
        let mut buf = [0u8; 27];
        format(-1.234, 3.21, -0.5, true, &mut buf);
        let s = parse(&buf, &Tss1Config::default()).unwrap();
        assert!(
            (s.heave_m + 1.23).abs() < 1e-12
                && (s.roll_deg - 3.21).abs() < 1e-12
                && (s.pitch_deg + 0.5).abs() < 1e-12
        );
    }

    proptest! {
        #[test]
        fn arbitrary_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..40)) {
            let _ = parse(&bytes, &Tss1Config::default());
        }

        #[test]
        fn mutated_valid_messages_never_panic(i in 0usize..27, b in any::<u8>()) {
            let mut m = *b":1A4770 -0016H 0429 -0680\r\n";
            m[i] = b;
            let _ = parse(&m, &Tss1Config::default());
        }
    }
}
