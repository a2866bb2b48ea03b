//! Motion-sensor (MRU) message parsers: allocation-free, never panicking, every rejection a named
//! reason (`shared/reference/mru-formats.md` has the layouts).
//!
//! * [`tss1`] — TSS1 ASCII (27 bytes), heave in cm positive up, status letter;
//! * [`nmea`] — NMEA 0183 framing with checksum, and Kongsberg Seatex `$PSXN,23` (roll, pitch,
//!   heading, heave; the Seapath's heave is positive **down**);
//! * [`smoothing`] — a fast sensor's rounded heave averaged without delay (a least-squares line).
//!
//! Each parser returns a [`MotionSample`] with heave in metres **positive up** after the configured
//! sign, or a [`Reject`] saying why. A sample whose status says the heave is not trustworthy is
//! returned with `valid = false` (and counted by callers as rejected for that reason).

pub mod nmea;
pub mod smoothing;
pub mod tss1;

/// One motion measurement.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotionSample {
    /// Heave [m], positive up (after the format's configured sign).
    pub heave_m: f64,
    /// Roll [deg] as the sensor reports it.
    pub roll_deg: f64,
    /// Pitch [deg] as the sensor reports it.
    pub pitch_deg: f64,
    /// Whether the sensor flags the heave as valid (TSS1: upper-case status letter).
    pub valid: bool,
}

/// Why a message was rejected.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Reject {
    /// Shorter than the format, or cut before its checksum.
    Truncated,
    /// Longer than the format allows.
    TooLong,
    /// The start byte or a fixed separator is not where the format puts it.
    Framing,
    /// The NMEA checksum does not match, or is missing or malformed.
    Checksum,
    /// A field is empty, not a number, or out of the format's range.
    Field,
    /// A well-formed message of a type this parser does not decode.
    Unsupported,
    /// The value is a "no data" sentinel (e.g. −999.99).
    Sentinel,
}

impl Reject {
    /// A stable name for counting (`rejected: {reason: count}`).
    pub fn name(self) -> &'static str {
        match self {
            Reject::Truncated => "truncated",
            Reject::TooLong => "too_long",
            Reject::Framing => "framing",
            Reject::Checksum => "checksum",
            Reject::Field => "field",
            Reject::Unsupported => "unsupported",
            Reject::Sentinel => "sentinel",
        }
    }
}

/// Parses an optionally signed decimal number from ASCII bytes (`-1.66`, `0.58`, `+3`), without
/// allocating. Rejects empty fields, exponents and anything else.
pub(crate) fn parse_decimal(field: &[u8]) -> Option<f64> {
    let (neg, digits) = match field.first()? {
        b'-' => (true, &field[1..]),
        b'+' => (false, &field[1..]),
        _ => (false, field),
    };
    // mantissa and decimal exponent as integers, then one division: correctly rounded for up to
    // 15 significant digits
    let (mut mantissa, mut decimals, mut n_digits, mut seen_dot) = (0u64, 0i32, 0usize, false);
    for &c in digits {
        match c {
            b'0'..=b'9' => {
                n_digits += 1;
                if n_digits > 15 {
                    return None;
                }
                mantissa = mantissa * 10 + (c - b'0') as u64;
                if seen_dot {
                    decimals += 1;
                }
            }
            b'.' if !seen_dot => seen_dot = true,
            _ => return None,
        }
    }
    if n_digits == 0 {
        return None;
    }
    let v = mantissa as f64 / libm::pow(10.0, decimals as f64);
    Some(if neg { -v } else { v })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimals() {
        assert_eq!(parse_decimal(b"-1.66"), Some(-1.66));
        assert_eq!(parse_decimal(b"0.58"), Some(0.58));
        assert_eq!(parse_decimal(b"235.18"), Some(235.18));
        assert_eq!(parse_decimal(b"+3"), Some(3.0));
        for bad in [&b""[..], b"-", b".", b"1.2.3", b"1e3", b"nan", b" 1"] {
            assert_eq!(parse_decimal(bad), None, "{:?}", core::str::from_utf8(bad));
        }
    }
}
