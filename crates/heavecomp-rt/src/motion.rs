//! Motion-sensor datagrams → heave at the winch, with the core's MRU parsers (the same ones the
//! offline log reader uses, so both reject the same messages for the same reasons).

use crate::config::{MotionConfig, MotionFormat, MotionLimits};
use heavecomp_core::mru::{nmea, tss1, MotionSample, Reject};

/// What one datagram gave.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Motion {
    /// A valid heave at the winch [m, up].
    Heave(f64),
    /// The sensor flags its heave invalid.
    Flagged,
    /// Rejected (the parser's reason, or `nan` for a non-finite value).
    Rejected(&'static str),
}

/// Decodes motion datagrams of one configured sensor.
#[derive(Debug, Clone)]
pub struct MotionInput {
    format: MotionFormat,
    tss1: tss1::Tss1Config,
    psxn: nmea::Psxn23Config,
    lever: [f64; 2],
}

impl MotionInput {
    /// From the configuration.
    pub fn new(c: &MotionConfig) -> Self {
        let mut tss1 = tss1::Tss1Config::default();
        let mut psxn = nmea::Psxn23Config::default();
        if let Some(s) = c.heave_sign {
            tss1.heave_sign = s;
            psxn.heave_sign = s;
        }
        Self {
            format: c.format,
            tss1,
            psxn,
            lever: c.lever_arm_m,
        }
    }

    /// One datagram. A datagram may end in CR LF.
    pub fn decode(&self, b: &[u8]) -> Motion {
        let parsed: Result<MotionSample, Reject> = match self.format {
            MotionFormat::Tss1 => tss1::parse(b, &self.tss1),
            MotionFormat::Psxn23 => nmea::parse_psxn23(trim(b), &self.psxn),
        };
        match parsed {
            Err(r) => Motion::Rejected(r.name()),
            Ok(s) if !s.valid => Motion::Flagged,
            Ok(s) => {
                // z = ζ + x θ + y φ, small angles (as heavecomp-sim's sea states)
                let [x, y] = self.lever;
                let z = s.heave_m + x * s.pitch_deg.to_radians() + y * s.roll_deg.to_radians();
                if z.is_finite() {
                    Motion::Heave(z)
                } else {
                    Motion::Rejected("nan")
                }
            }
        }
    }
}

/// The physics check every heave passes before it can move the valve ([`MotionLimits`]): |heave|
/// bounded, and the speed from the last plausible sample, over the runtime's own clock (never
/// less than the sensor's fastest period), bounded. A rejected sample leaves the last plausible
/// one as the reference, so a spike is dropped and the stream goes on; a real step is accepted once
/// enough time has passed for it to be reachable.
#[derive(Debug, Clone)]
pub struct Plausibility {
    limits: MotionLimits,
    min_dt_s: f64,
    last: Option<(f64, f64)>,
}

impl Plausibility {
    /// For a sensor sending at most `max_rate_hz`.
    pub fn new(limits: MotionLimits, max_rate_hz: f64) -> Self {
        Self {
            limits,
            min_dt_s: 1.0 / max_rate_hz,
            last: None,
        }
    }

    /// `heave_m` received at `now_s` (the runtime's clock), or why it is not believable.
    pub fn check(&mut self, heave_m: f64, now_s: f64) -> Result<f64, &'static str> {
        if !heave_m.is_finite() || heave_m.abs() > self.limits.max_heave_m {
            return Err("implausible_heave");
        }
        if let Some((t0, h0)) = self.last {
            let dt = (now_s - t0).max(self.min_dt_s);
            if (heave_m - h0).abs() > self.limits.max_speed_mps * dt {
                return Err("implausible_speed");
            }
        }
        self.last = Some((now_s, heave_m));
        Ok(heave_m)
    }
}

fn trim(b: &[u8]) -> &[u8] {
    let mut end = b.len();
    while end > 0 && (b[end - 1] == b'\n' || b[end - 1] == b'\r') {
        end -= 1;
    }
    &b[..end]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cfg(format: MotionFormat) -> MotionConfig {
        MotionConfig::of_format(format)
    }

    #[test]
    fn tss1_and_psxn23_with_their_signs_and_flags() {
        let t = MotionInput::new(&cfg(MotionFormat::Tss1));
        let mut m = [0u8; 27];
        tss1::format(0.42, 1.0, -2.0, true, &mut m);
        assert_eq!(t.decode(&m), Motion::Heave(0.42));
        tss1::format(0.42, 1.0, -2.0, false, &mut m);
        assert_eq!(t.decode(&m), Motion::Flagged);
        assert_eq!(t.decode(b"garbage"), Motion::Rejected("truncated"));
        let p = MotionInput::new(&cfg(MotionFormat::Psxn23));
        // Seapath heave is positive down
        assert_eq!(
            p.decode(b"$PSXN,23,0.35,-1.74,218.26,0.58*13\r\n"),
            Motion::Heave(-0.58)
        );
        assert_eq!(
            p.decode(b"$PSXN,23,0.35,-1.74,218.26,0.58*14"),
            Motion::Rejected("checksum")
        );
    }

    #[test]
    fn implausible_heave_and_speed_are_refused_and_a_real_step_comes_through() {
        let mut p = Plausibility::new(MotionLimits::default(), 200.0);
        assert_eq!(p.check(998.99, 0.0), Err("implausible_heave"));
        assert_eq!(p.check(f64::NAN, 0.0), Err("implausible_heave"));
        assert_eq!(p.check(1.0, 0.0), Ok(1.0));
        // 2 m in one 50 ms period is 40 m/s
        assert_eq!(p.check(3.0, 0.05), Err("implausible_speed"));
        // the spike did not move the reference: 5 cm in the next 5 ms is fine
        assert_eq!(p.check(1.01, 0.055), Ok(1.01));
        // two samples read in the same period are 1/max_rate apart at least: 3 cm is 6 m/s
        assert_eq!(p.check(1.035, 0.055), Ok(1.035));
        assert_eq!(p.check(1.2, 0.055), Err("implausible_speed"));
        // a real 1 m step is believed once 1/6 s has passed
        assert_eq!(p.check(2.035, 0.2), Err("implausible_speed"));
        assert_eq!(p.check(2.035, 0.23), Ok(2.035));
    }

    #[test]
    fn lever_arm_adds_pitch_and_roll() {
        let mut c = cfg(MotionFormat::Tss1);
        c.lever_arm_m = [10.0, 0.0];
        let t = MotionInput::new(&c);
        let mut m = [0u8; 27];
        tss1::format(0.0, 0.0, 1.0, true, &mut m);
        let Motion::Heave(z) = t.decode(&m) else {
            panic!()
        };
        assert!((z - 10.0 * 1f64.to_radians()).abs() < 1e-9, "{z}");
    }
}
