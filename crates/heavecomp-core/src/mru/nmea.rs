//! NMEA 0183 framing and the Kongsberg Seatex `$PSXN,23` sentence.
//!
//! ```text
//! $<talker+type>,<fields>*hh<CR><LF>     hh = XOR of every byte between '$' and '*', two hex digits
//! $PSXN,23,roll,pitch,heading,heave*hh   roll, pitch, heading [deg], heave [m]
//! ```
//!
//! The Seapath's `$PSXN,23` heave is positive **down** (shared/data README); the sign is a
//! configuration option because vendors differ (mru-formats.md marks the PSXN,23 signs unverified).

use super::{parse_decimal, MotionSample, Reject};

/// Largest sentence accepted [bytes] (NMEA 0183 allows 82; some vendors exceed it slightly).
pub const MAX_SENTENCE: usize = 120;

/// Per-installation `$PSXN,23` options.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Psxn23Config {
    /// Sign applied to the reported heave to make it positive up. Default −1 (Seapath: down +).
    pub heave_sign: f64,
}

impl Default for Psxn23Config {
    fn default() -> Self {
        Self { heave_sign: -1.0 }
    }
}

/// Checks the framing and checksum of a sentence and returns its payload (between `$` and `*`).
pub fn payload(sentence: &[u8]) -> Result<&[u8], Reject> {
    let s = sentence
        .strip_suffix(b"\r\n")
        .or_else(|| sentence.strip_suffix(b"\n"))
        .unwrap_or(sentence);
    if s.len() > MAX_SENTENCE {
        return Err(Reject::TooLong);
    }
    if s.first() != Some(&b'$') {
        return Err(Reject::Framing);
    }
    // a sentence cut before (or inside) its checksum is truncated
    let star = s
        .iter()
        .rposition(|&c| c == b'*')
        .ok_or(Reject::Truncated)?;
    if s.len() < star + 3 {
        return Err(Reject::Truncated);
    }
    if s.len() > star + 3 {
        return Err(Reject::Checksum);
    }
    let body = &s[1..star];
    let hex = |c: u8| (c as char).to_digit(16).map(|d| d as u8);
    let (Some(hi), Some(lo)) = (hex(s[star + 1]), hex(s[star + 2])) else {
        return Err(Reject::Checksum);
    };
    if body.iter().fold(0u8, |a, &c| a ^ c) != (hi << 4 | lo) {
        return Err(Reject::Checksum);
    }
    Ok(body)
}

/// Parses a `$PSXN,23` sentence; other valid sentences are [`Reject::Unsupported`].
pub fn parse_psxn23(sentence: &[u8], cfg: &Psxn23Config) -> Result<MotionSample, Reject> {
    let body = payload(sentence)?;
    let mut fields = body.split(|&c| c == b',');
    if fields.next() != Some(b"PSXN") || fields.next() != Some(b"23") {
        return Err(Reject::Unsupported);
    }
    let mut v = [0.0; 4];
    for slot in v.iter_mut() {
        *slot = fields.next().and_then(parse_decimal).ok_or(Reject::Field)?;
    }
    if fields.next().is_some() {
        return Err(Reject::Field);
    }
    let [roll, pitch, heading, heave] = v;
    if heave <= -999.0 || heave >= 999.0 {
        return Err(Reject::Sentinel);
    }
    if !(-180.0..=180.0).contains(&roll)
        || !(-90.0..=90.0).contains(&pitch)
        || !(0.0..=360.0).contains(&heading)
    {
        return Err(Reject::Field);
    }
    Ok(MotionSample {
        heave_m: cfg.heave_sign * heave,
        roll_deg: roll,
        pitch_deg: pitch,
        valid: true,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn decodes_the_reference_example_with_the_seapath_sign() {
        let s = parse_psxn23(
            b"$PSXN,23,-2.82,1.00,235.18,-1.66*3D\r\n",
            &Psxn23Config::default(),
        )
        .unwrap();
        assert_eq!((s.roll_deg, s.pitch_deg), (-2.82, 1.0));
        assert!(
            (s.heave_m - 1.66).abs() < 1e-12,
            "down-positive -1.66 is 1.66 m up"
        );
        let s = parse_psxn23(
            b"$PSXN,23,0.35,-1.74,218.26,0.58*13",
            &Psxn23Config { heave_sign: 1.0 },
        )
        .unwrap();
        assert!((s.heave_m - 0.58).abs() < 1e-12);
    }

    /// `$<body>*hh` with the right checksum.
    fn sentence(body: &str) -> std::string::String {
        let cs = body.bytes().fold(0u8, |a, c| a ^ c);
        std::format!("${body}*{cs:02X}")
    }

    #[test]
    fn rejections_are_named() {
        let c = Psxn23Config::default();
        assert_eq!(
            parse_psxn23(b"$PSXN,23,-2.82,1.00,235.18,-1.66*3E", &c),
            Err(Reject::Checksum)
        );
        assert_eq!(
            parse_psxn23(b"$PSXN,23,-2.82,1.00,235.18,-1.66", &c),
            Err(Reject::Truncated)
        );
        assert_eq!(
            parse_psxn23(b"$PSXN,23,-2.82,1.00,235.18,-1.6", &c),
            Err(Reject::Truncated)
        );
        assert_eq!(
            parse_psxn23(b"$PSXN,23,-2.82,1.00,235.18,-1.66*3", &c),
            Err(Reject::Truncated)
        );
        assert_eq!(
            parse_psxn23(b"PSXN,23,-2.82,1.00,235.18,-1.66*3D", &c),
            Err(Reject::Framing)
        );
        assert_eq!(
            parse_psxn23(b"$INHDT,218.26,T*1A", &c),
            Err(Reject::Unsupported)
        );
        assert_eq!(
            parse_psxn23(sentence("PSXN,23,,1.00,235.18,-1.66").as_bytes(), &c),
            Err(Reject::Field)
        );
        assert_eq!(
            parse_psxn23(sentence("PSXN,23,1,2,3").as_bytes(), &c),
            Err(Reject::Field)
        );
        assert_eq!(
            parse_psxn23(sentence("PSXN,23,1,2,3,4,5").as_bytes(), &c),
            Err(Reject::Field)
        );
        assert_eq!(
            parse_psxn23(sentence("PSXN,23,1,2,400,4").as_bytes(), &c),
            Err(Reject::Field)
        );
    }

    #[test]
    fn sentinel_heave_is_rejected() {
        let s = sentence("PSXN,23,0.35,-1.74,218.26,-999.99");
        assert_eq!(
            parse_psxn23(s.as_bytes(), &Psxn23Config::default()),
            Err(Reject::Sentinel)
        );
    }

    proptest! {
        #[test]
        fn arbitrary_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..160)) {
            let _ = parse_psxn23(&bytes, &Psxn23Config::default());
        }

        #[test]
        fn mutated_sentences_never_panic(i in 0usize..35, b in any::<u8>()) {
            let mut m = *b"$PSXN,23,-2.82,1.00,235.18,-1.66*3D";
            m[i] = b;
            let _ = parse_psxn23(&m, &Psxn23Config::default());
        }
    }
}
