//! Dither added to the valve signal (thesis §3.4: 50 Hz, 0.3 V peak, chosen from Fig. 3.10 as the
//! setting that reduced the valve hysteresis most).
//!
//! ```text
//! d(t) = A · sin(2π f t)
//! ```
//!
//! It is added at the valve signal rate (the plant step in simulation, the output rate on the
//! machine), after the deadband correction and before the final clamp to the signal range.

use crate::error::{non_negative, ConfigError};
use serde::{Deserialize, Serialize};

/// Sinusoidal dither.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Dither {
    /// Dither frequency f [Hz], ≥ 0. Default 50 (§3.4).
    pub freq_hz: f64,
    /// Peak amplitude A [V], ≥ 0 (0 disables). Default 0.3 (§3.4).
    pub amplitude_v: f64,
}

impl Default for Dither {
    fn default() -> Self {
        Self {
            freq_hz: 50.0,
            amplitude_v: 0.3,
        }
    }
}

impl Dither {
    /// No dither.
    pub const OFF: Dither = Dither {
        freq_hz: 0.0,
        amplitude_v: 0.0,
    };

    /// Checks the fields (paths `valve.dither.*`).
    pub fn validate(&self) -> Result<(), ConfigError> {
        non_negative("valve.dither.freq_hz", self.freq_hz)?;
        non_negative("valve.dither.amplitude_v", self.amplitude_v)?;
        Ok(())
    }

    /// The dither voltage at time `t_s`.
    #[inline]
    pub fn value(&self, t_s: f64) -> f64 {
        if self.amplitude_v == 0.0 {
            0.0
        } else {
            self.amplitude_v * libm::sin(core::f64::consts::TAU * self.freq_hz * t_s)
        }
    }
}
