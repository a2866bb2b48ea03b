//! The seabed a payload is landed on (a scenario's `seabed`): where the payload on the elastic cable
//! first reaches it, and how fast it is moving then — the landing's figure of merit (a subsea
//! structure is landed at a few tenths of a metre per second at most).
//!
//! ```text
//! zₚ(k) = z(k) + y(k)            the payload's height in the earth's frame from where it hung at the
//!                                start: the winch's heave z = M (h(k) − h(0)) plus the payload's
//!                                height y relative to the winch
//! vₚ(k) = ż(k) + ẏ(k)            ż = M (h(k+1) − h(k−1)) / (2 ts), the winch velocity the payload
//!                                feels (crate::winch)
//! touchdown: the first k with zₚ(k) ≤ −D, interpolated linearly between samples k−1 and k:
//!     f = (zₚ(k−1) + D) / (zₚ(k−1) − zₚ(k)),  t = t(k−1) + f ts,  speed = −((1 − f) vₚ(k−1) + f vₚ(k))
//! ```
//!
//! The run ends at the touchdown: the seabed's reaction (a payload resting on it, a constant-tension
//! mode) is not modelled.

use heavecomp_core::ConfigError;
use serde::{Deserialize, Serialize};

/// The seabed (a scenario's `seabed`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Seabed {
    /// Its depth below where the payload hung at the start, D [m], in (0, 10 000].
    pub depth_m: f64,
}

/// The payload's first contact with the seabed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Touchdown {
    /// When [s].
    pub time_s: f64,
    /// Its speed towards the seabed then [m/s] (the seabed is still: the relative speed).
    pub speed_mps: f64,
}

/// The payload in the earth's frame at one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PayloadState {
    /// Time [s].
    pub time_s: f64,
    /// Height from where it hung at the start [m], zₚ.
    pub height_m: f64,
    /// Vertical velocity [m/s, up], vₚ.
    pub velocity_mps: f64,
}

impl Seabed {
    /// Checks the depth (field `seabed.depth_m`).
    pub fn validate(&self) -> Result<(), ConfigError> {
        heavecomp_core::error::check_range(
            "seabed.depth_m",
            self.depth_m,
            self.depth_m > 0.0 && self.depth_m <= 10_000.0,
            "in (0, 10000] m",
        )
    }

    /// The touchdown between two consecutive samples, if the payload reaches the seabed at the
    /// later one (module docs).
    pub fn touchdown(&self, before: &PayloadState, now: &PayloadState) -> Option<Touchdown> {
        let floor = -self.depth_m;
        if !(before.height_m > floor && now.height_m <= floor) {
            return None;
        }
        let f = (before.height_m - floor) / (before.height_m - now.height_m);
        Some(Touchdown {
            time_s: before.time_s + f * (now.time_s - before.time_s),
            speed_mps: -((1.0 - f) * before.velocity_mps + f * now.velocity_mps),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(time_s: f64, height_m: f64, velocity_mps: f64) -> PayloadState {
        PayloadState {
            time_s,
            height_m,
            velocity_mps,
        }
    }

    #[test]
    fn the_crossing_is_interpolated_between_samples() {
        let bed = Seabed { depth_m: 10.0 };
        let t = bed
            .touchdown(&at(1.0, -9.9, -0.2), &at(1.05, -10.3, -0.6))
            .unwrap();
        assert!((t.time_s - 1.0125).abs() < 1e-12);
        assert!((t.speed_mps - 0.3).abs() < 1e-12);
        // above it, or already through it: no touchdown
        assert_eq!(
            bed.touchdown(&at(0.0, -5.0, -1.0), &at(0.05, -9.0, -1.0)),
            None
        );
        assert_eq!(
            bed.touchdown(&at(0.0, -10.5, -1.0), &at(0.05, -11.0, -1.0)),
            None
        );
    }

    #[test]
    fn a_bad_depth_names_the_field() {
        for d in [0.0, -1.0, f64::NAN, 2e4] {
            let e = Seabed { depth_m: d }.validate().unwrap_err().to_string();
            assert!(e.starts_with("seabed.depth_m"), "{e}");
        }
    }
}
