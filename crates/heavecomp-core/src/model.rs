//! The MPC's plant model: thesis eq. 4.14, discretised exactly.
//!
//! Continuous model (thesis eqs. 3.3, 4.14 and 4.16), motor angle θ [rev] from "model volts" u:
//!
//! ```text
//! θ(s)/U(s) = K·a / (s (s + a)),   K = 26.6167/23.78 = 1.1193 rps/V,   a = 23.78 rad/s
//! ```
//!
//! In state form with x = [θ, ω] (ω in rev/s): θ̇ = ω, ω̇ = −a ω + a K u. The zero-order-hold
//! discretisation at sample time T is the matrix exponential of [[A, B], [0, 0]]·T, which for this
//! A has the closed form (e = exp(−aT)):
//!
//! ```text
//! Φ = [[1, (1 − e)/a],      Γ = [K (T − (1 − e)/a),
//!      [0,  e       ]]           K (1 − e)        ]
//! ```
//!
//! (verified against `scipy.linalg.expm` in the Python tests).

use crate::error::{positive, ConfigError};
use serde::{Deserialize, Serialize};

/// Numerator of the identified velocity TF, eq. 3.3: 26.6167 rps/V·s⁻¹.
pub const THESIS_NUMERATOR: f64 = 26.6167;
/// Pole of the identified velocity TF (eq. 3.3) = the MPC model corner frequency (eq. 4.16) [rad/s].
pub const THESIS_CORNER_RAD_S: f64 = 23.78;
/// Static gain of eq. 4.16: 26.6167 / 23.78 = 1.1193 rps per model volt.
pub const THESIS_GAIN_RPS_PER_V: f64 = THESIS_NUMERATOR / THESIS_CORNER_RAD_S;

/// First-order velocity model with integrated position (thesis eq. 4.14/4.16).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PositionModel {
    /// Static velocity gain K [rps/V], > 0. Default 26.6167/23.78 = 1.1193 (eq. 4.16).
    pub gain_rps_per_v: f64,
    /// Corner frequency a [rad/s], > 0. Default 23.78 (eq. 3.3); Fig. 4.20 scales it ×0.1…×10.
    pub corner_rad_s: f64,
}

impl Default for PositionModel {
    fn default() -> Self {
        Self {
            gain_rps_per_v: THESIS_GAIN_RPS_PER_V,
            corner_rad_s: THESIS_CORNER_RAD_S,
        }
    }
}

/// Exact zero-order-hold discretisation x(k+1) = Φ x(k) + Γ u(k), x = [θ rev, ω rev/s].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Discrete {
    /// Φ, row-major.
    pub phi: [[f64; 2]; 2],
    /// Γ.
    pub gamma: [f64; 2],
}

impl PositionModel {
    /// Checks the fields (field paths are prefixed `model.`).
    pub fn validate(&self) -> Result<(), ConfigError> {
        positive("model.gain_rps_per_v", self.gain_rps_per_v)?;
        positive("model.corner_rad_s", self.corner_rad_s)?;
        Ok(())
    }

    /// Discretises with a zero-order hold at sample time `ts_s` (closed-form matrix exponential).
    pub fn discretize(&self, ts_s: f64) -> Discrete {
        let a = self.corner_rad_s;
        let k = self.gain_rps_per_v;
        let e = libm::exp(-a * ts_s);
        // (1 − e)/a without cancellation for small aT
        let one_minus_e = -libm::expm1(-a * ts_s);
        let q = one_minus_e / a;
        Discrete {
            phi: [[1.0, q], [0.0, e]],
            gamma: [k * (ts_s - q), k * one_minus_e],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thesis_gain_is_1_12() {
        assert!((THESIS_GAIN_RPS_PER_V - 1.1193).abs() < 1e-4);
    }

    #[test]
    fn discretisation_reaches_the_static_gain_and_integrates_velocity() {
        let d = PositionModel::default().discretize(0.05);
        // velocity settles to K·u under a held input
        let mut x = [0.0, 0.0];
        for _ in 0..400 {
            x = [
                d.phi[0][0] * x[0] + d.phi[0][1] * x[1] + d.gamma[0],
                d.phi[1][1] * x[1] + d.gamma[1],
            ];
        }
        assert!((x[1] - THESIS_GAIN_RPS_PER_V).abs() < 1e-9);
        // the position grows by K·T per step at steady state
        let step = d.phi[0][1] * x[1] + d.gamma[0];
        assert!((step - THESIS_GAIN_RPS_PER_V * 0.05).abs() < 1e-9);
    }
}
