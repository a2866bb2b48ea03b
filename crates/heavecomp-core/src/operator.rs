//! The operator's command superposed on the heave compensation: the line the operator has paid
//! out, and its preview, held. The same code runs in the simulator (a scenario's `operator`) and is
//! what a runtime adds to the heave's set-point.
//!
//! ```text
//! v'(k) = v(k) · clamp(d(k) / s, 0, 1)          d: the distance to the limit v moves towards, s the
//!                                                slow-down distance (no limits: v' = v)
//! ℓ(k+1) = clamp(ℓ(k) + v'(k)·ts, ℓ_min, ℓ_max)   the commanded line [rev of drum]
//! window'(i) = window(i) + ℓ(k) + i·v'(k)·ts     i = 0…len−1: the heave's preview plus the command
//!                                                as it is known (held), never the joystick's future
//! ```
//!
//! The limits bound the operator's line (from where it was at the start), not the compensation's
//! motion about it: the winch's own end limits are the plant's.

use crate::error::ConfigError;
use serde::{Deserialize, Serialize};

/// Where the operator's line must stay [m of line from its start], with a slow-down before each
/// end: the commanded speed falls in proportion to the distance left within `slow_down_m`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LineLimits {
    /// The most the operator may haul in [m], ≤ 0.
    pub min_m: f64,
    /// The most the operator may pay out [m], ≥ 0.
    pub max_m: f64,
    /// The slow-down distance before either limit [m], > 0.
    pub slow_down_m: f64,
}

impl LineLimits {
    /// Checks the fields (paths `{prefix}.min_m` …).
    pub fn validate(&self) -> Result<(), ConfigError> {
        crate::error::check_range(
            "operator.limits.min_m",
            self.min_m,
            self.min_m.is_finite() && self.min_m <= 0.0,
            "<= 0 m",
        )?;
        crate::error::check_range(
            "operator.limits.max_m",
            self.max_m,
            self.max_m.is_finite() && self.max_m >= 0.0,
            ">= 0 m",
        )?;
        crate::error::check_range(
            "operator.limits.slow_down_m",
            self.slow_down_m,
            self.slow_down_m.is_finite() && self.slow_down_m > 0.0,
            "> 0 m",
        )
    }
}

/// The commanded line and its held preview.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct CommandedLine {
    line_rev: f64,
    speed_rps: f64,
    /// (ℓ_min, ℓ_max, s) [rev of drum], if limited.
    limits: Option<(f64, f64, f64)>,
}

impl CommandedLine {
    /// A line kept within `limits` (given in metres, `m_per_rev` of line per drum revolution).
    pub fn limited(limits: &LineLimits, m_per_rev: f64) -> Self {
        Self {
            limits: Some((
                limits.min_m / m_per_rev,
                limits.max_m / m_per_rev,
                limits.slow_down_m / m_per_rev,
            )),
            ..Self::default()
        }
    }

    /// The line paid out so far [rev of drum] (+ pays out).
    pub fn line_rev(&self) -> f64 {
        self.line_rev
    }

    /// The speed the line moves at now [rev of drum per s], after the slow-down.
    pub fn speed_rps(&self) -> f64 {
        self.speed_rps
    }

    /// Takes the joystick's speed now [rev of drum per s]: the line then moves at it, slowed near a
    /// limit, until the next sample ([`Self::advance`]). A speed that is not finite is taken as 0
    /// (stop).
    pub fn command(&mut self, speed_rps: f64) {
        let v = if speed_rps.is_finite() {
            speed_rps
        } else {
            0.0
        };
        self.speed_rps = match self.limits {
            None => v,
            Some((lo, hi, slow)) => {
                let room = if v > 0.0 {
                    hi - self.line_rev
                } else {
                    self.line_rev - lo
                };
                v * (room / slow).clamp(0.0, 1.0)
            }
        };
    }

    /// One sample of `ts_s` at the commanded speed (never past a limit).
    pub fn advance(&mut self, ts_s: f64) {
        let next = self.line_rev + self.speed_rps * ts_s;
        self.line_rev = match self.limits {
            None => next,
            Some((lo, hi, _)) => next.clamp(lo, hi),
        };
    }

    /// `out[i] = window[i] + ℓ + i·v·ts` (the shorter of the two lengths).
    pub fn add_to(&self, window: &[f64], ts_s: f64, out: &mut [f64]) {
        for (i, (o, w)) in out.iter_mut().zip(window).enumerate() {
            *o = w + self.line_rev + i as f64 * self.speed_rps * ts_s;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_line_integrates_the_command_and_the_preview_holds_it() {
        let mut c = CommandedLine::default();
        c.command(2.0);
        c.advance(0.5);
        assert_eq!(c.line_rev(), 1.0);
        let mut out = [0.0; 3];
        c.add_to(&[10.0, 10.0, 10.0], 0.5, &mut out);
        assert_eq!(out, [11.0, 12.0, 13.0]);
        c.command(f64::NAN); // a bad input stops the line, it does not poison it
        c.advance(0.5);
        assert_eq!(c.line_rev(), 1.0);
    }

    #[test]
    fn the_line_slows_before_a_limit_and_stops_at_it() {
        let limits = LineLimits {
            min_m: -1.0,
            max_m: 10.0,
            slow_down_m: 2.0,
        };
        limits.validate().unwrap();
        let mut c = CommandedLine::limited(&limits, 1.0);
        let speed_at = |c: &mut CommandedLine, v: f64| {
            c.command(v);
            c.speed_rps()
        };
        // full speed far from the limit, proportionally less within 2 m of it
        assert_eq!(speed_at(&mut c, 1.0), 1.0);
        for _ in 0..70 {
            c.command(1.0);
            c.advance(0.1);
        }
        assert!((c.line_rev() - 7.0).abs() < 1e-9, "{}", c.line_rev());
        assert!((speed_at(&mut c, 1.0) - 1.0).abs() < 1e-9);
        for _ in 0..2000 {
            c.command(1.0);
            c.advance(0.1);
        }
        assert!(
            c.line_rev() <= 10.0 && c.line_rev() > 9.99,
            "{}",
            c.line_rev()
        );
        assert!(speed_at(&mut c, 1.0) < 0.01);
        // hauling in is free again, up to the other limit
        assert_eq!(speed_at(&mut c, -1.0), -1.0);
        let e = LineLimits {
            slow_down_m: 0.0,
            ..limits
        }
        .validate()
        .unwrap_err()
        .to_string();
        assert!(e.starts_with("operator.limits.slow_down_m"), "{e}");
    }
}
