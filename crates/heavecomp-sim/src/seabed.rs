//! The seabed a payload is landed on (a scenario's `seabed`): where the payload on the elastic cable
//! first reaches it, and how fast it is moving then — the landing's figure of merit (a subsea
//! structure is landed at a few tenths of a metre per second at most).
//!
//! ```text
//! zₚ = z + y                     the payload's height in the earth's frame from where it hung at the
//!                                start: the winch's heave z plus the payload's height y relative to
//!                                the winch, at every plant step
//! vₚ = ż + ẏ                     its velocity (ż the winch velocity the payload feels, crate::winch)
//! touchdown: the first step j with zₚ(j) ≤ −D, interpolated linearly between steps j−1 and j:
//!     f = (zₚ(j−1) + D) / (zₚ(j−1) − zₚ(j)),  t = t(j−1) + f dt,  speed = −((1 − f) vₚ(j−1) + f vₚ(j))
//! ```
//!
//! The seabed then holds the payload up, as a spring and damper under it (a mud mat on soft soil):
//!
//! ```text
//! p = −D − zₚ                        how far the payload is pressed into the seabed
//! R = max(0, k_s p − c_s vₚ) for p > 0, else 0,   c_s = 2 ζ_s √(k_s m)
//! ```
//!
//! so a payload landed and still lowered slackens its cable, and a constant-tension mode can hold
//! it there (heavecomp_core::modes).

use heavecomp_core::ConfigError;
use serde::{Deserialize, Serialize};

/// The seabed (a scenario's `seabed`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Seabed {
    /// Its depth below where the payload hung at the start, D [m], in (0, 10 000].
    pub depth_m: f64,
    /// Its stiffness under the payload k_s [N/m], > 0. Default 1e6 **[A]** (a mud mat on soft
    /// clay: a few centimetres of settlement under a tonne).
    #[serde(default = "default_stiffness")]
    pub stiffness_n_per_m: f64,
    /// Its damping ratio with the payload ζ_s, ≥ 0. Default 0.5 **[A]**.
    #[serde(default = "default_damping")]
    pub damping_ratio: f64,
}

fn default_stiffness() -> f64 {
    1e6
}

fn default_damping() -> f64 {
    0.5
}

/// The payload's first contact with the seabed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Touchdown {
    /// When [s].
    pub time_s: f64,
    /// Its speed towards the seabed then [m/s] (the seabed is still: the relative speed).
    pub speed_mps: f64,
}

/// The payload in the earth's frame at one instant.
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
    /// A seabed `depth_m` below the payload's start with the default soil.
    pub fn at(depth_m: f64) -> Self {
        Self {
            depth_m,
            stiffness_n_per_m: default_stiffness(),
            damping_ratio: default_damping(),
        }
    }

    /// Checks the fields (paths `seabed.*`).
    pub fn validate(&self) -> Result<(), ConfigError> {
        use heavecomp_core::error::check_range;
        check_range(
            "seabed.depth_m",
            self.depth_m,
            self.depth_m > 0.0 && self.depth_m <= 10_000.0,
            "in (0, 10000] m",
        )?;
        check_range(
            "seabed.stiffness_n_per_m",
            self.stiffness_n_per_m,
            self.stiffness_n_per_m > 0.0,
            "> 0 N/m",
        )?;
        check_range(
            "seabed.damping_ratio",
            self.damping_ratio,
            self.damping_ratio >= 0.0,
            ">= 0",
        )
    }

    /// The seabed's push on a payload of `mass_kg` at `height_m`, moving at `velocity_mps` (up),
    /// in the earth's frame from where it started (module docs) [N, up].
    pub fn reaction_n(&self, height_m: f64, velocity_mps: f64, mass_kg: f64) -> f64 {
        let pressed = -self.depth_m - height_m;
        if pressed <= 0.0 {
            return 0.0;
        }
        let c = 2.0 * self.damping_ratio * (self.stiffness_n_per_m * mass_kg).sqrt();
        (self.stiffness_n_per_m * pressed - c * velocity_mps).max(0.0)
    }

    /// The touchdown between two consecutive states, if the payload reaches the seabed at the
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
        let bed = Seabed::at(10.0);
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
    fn the_seabed_pushes_only_on_a_payload_pressed_into_it() {
        let bed = Seabed::at(10.0);
        assert_eq!(bed.reaction_n(-9.99, -1.0, 903.0), 0.0);
        assert!((bed.reaction_n(-10.01, 0.0, 903.0) - 1e4).abs() < 1e-6);
        // moving down into it, its damping adds; bouncing off fast, it lets go (never pulls)
        assert!(bed.reaction_n(-10.01, -0.1, 903.0) > 1e4);
        assert_eq!(bed.reaction_n(-10.001, 5.0, 903.0), 0.0);
    }

    #[test]
    fn a_bad_depth_names_the_field() {
        for d in [0.0, -1.0, f64::NAN, 2e4] {
            let e = Seabed::at(d).validate().unwrap_err().to_string();
            assert!(e.starts_with("seabed.depth_m"), "{e}");
        }
    }
}
