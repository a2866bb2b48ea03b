//! Vessel response amplitude operators: heave per metre of wave amplitude, as a function of the
//! encounter frequency, complex (amplitude and phase).
//!
//! The default is a small vessel like the thesis's 12 m USV (Table 3.1: 12 m long, 0.75 m draft). It is
//! **assumed** — no RAO of that vessel is published — as a damped heave resonance times the
//! averaging of the wave over the hull length L:
//!
//! ```text
//! H(ω) = sinc(k L / 2) · ωn² / (ωn² − ωe² + 2 i ζ ωn ωe),   k = ω²/g (deep water),  sinc x = sin x / x
//! Tn = 2π/ωn = 2.5 s, ζ = 0.25, L = 12 m
//! ```
//!
//! which follows the waves (|H| → 1) at long periods, peaks mildly near Tn and filters waves shorter
//! than the hull. A user table (`freq_hz, amplitude, phase_deg`, interpolated linearly in frequency,
//! 0 outside) replaces it.

use super::G;
use crate::error::SimError;
use heavecomp_core::ConfigError;
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;

/// Which heave RAO (`{"kind": "small_vessel"}` or `{"kind": "table", ...}`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum RaoConfig {
    /// The assumed small-vessel RAO above.
    SmallVessel {
        /// Hull length L [m], > 0. Default 12 (Table 3.1).
        #[serde(default = "default_length")]
        length_m: f64,
        /// Natural heave period Tn [s], > 0. Default 2.5 (assumed).
        #[serde(default = "default_tn")]
        natural_period_s: f64,
        /// Damping ratio ζ, > 0. Default 0.25 (assumed).
        #[serde(default = "default_zeta")]
        damping_ratio: f64,
    },
    /// A tabulated RAO.
    Table {
        /// Encounter frequencies [Hz], strictly increasing, > 0.
        freq_hz: Vec<f64>,
        /// |H| [m/m], ≥ 0.
        amplitude: Vec<f64>,
        /// arg H [deg].
        phase_deg: Vec<f64>,
    },
    /// The winch follows the waves exactly (H = 1).
    Unit,
}

fn default_length() -> f64 {
    12.0
}
fn default_tn() -> f64 {
    2.5
}
fn default_zeta() -> f64 {
    0.25
}

impl Default for RaoConfig {
    fn default() -> Self {
        RaoConfig::SmallVessel {
            length_m: 12.0,
            natural_period_s: 2.5,
            damping_ratio: 0.25,
        }
    }
}

impl RaoConfig {
    /// Checks the parameters or table (paths `reference.rao.*`).
    pub fn validate(&self) -> Result<(), SimError> {
        let bad = |field, value: f64, bound| {
            SimError::from(ConfigError::OutOfRange {
                field,
                value,
                bound,
            })
        };
        match self {
            RaoConfig::SmallVessel {
                length_m,
                natural_period_s,
                damping_ratio,
            } => {
                for (field, v) in [
                    ("reference.rao.length_m", *length_m),
                    ("reference.rao.natural_period_s", *natural_period_s),
                    ("reference.rao.damping_ratio", *damping_ratio),
                ] {
                    if !(v.is_finite() && v > 0.0) {
                        return Err(bad(field, v, "> 0"));
                    }
                }
                Ok(())
            }
            RaoConfig::Table {
                freq_hz,
                amplitude,
                phase_deg,
            } => {
                let data = |reason: String| SimError::Data {
                    field: "reference.rao",
                    reason,
                };
                if freq_hz.len() != amplitude.len() || freq_hz.len() != phase_deg.len() {
                    return Err(data(format!(
                        "freq_hz, amplitude and phase_deg must have equal lengths ({}, {}, {})",
                        freq_hz.len(),
                        amplitude.len(),
                        phase_deg.len()
                    )));
                }
                if freq_hz.len() < 2 {
                    return Err(data(format!(
                        "needs at least 2 rows, has {}",
                        freq_hz.len()
                    )));
                }
                for i in 0..freq_hz.len() {
                    let (f, a, p) = (freq_hz[i], amplitude[i], phase_deg[i]);
                    if !(f.is_finite() && f > 0.0) || (i > 0 && f <= freq_hz[i - 1]) {
                        return Err(data(format!(
                            "row {i}: freq_hz = {f} must be > 0 and increasing"
                        )));
                    }
                    if !(a.is_finite() && a >= 0.0) {
                        return Err(data(format!(
                            "row {i}: amplitude = {a} must be finite and >= 0"
                        )));
                    }
                    if !p.is_finite() {
                        return Err(data(format!("row {i}: phase_deg = {p} is not finite")));
                    }
                }
                Ok(())
            }
            RaoConfig::Unit => Ok(()),
        }
    }

    /// H at wave frequency ω and encounter frequency ωe [rad/s], as (amplitude, phase [rad]).
    pub fn response(&self, omega: f64, omega_e: f64) -> (f64, f64) {
        match self {
            RaoConfig::Unit => (1.0, 0.0),
            RaoConfig::SmallVessel {
                length_m,
                natural_period_s,
                damping_ratio,
            } => {
                let x = omega * omega / G * length_m / 2.0;
                let sinc = if x.abs() < 1e-9 { 1.0 } else { x.sin() / x };
                let wn = TAU / natural_period_s;
                let (re, im) = (
                    wn * wn - omega_e * omega_e,
                    2.0 * damping_ratio * wn * omega_e,
                );
                let mag = wn * wn / (re * re + im * im).sqrt();
                // a negative sinc is a phase flip
                let phase = -im.atan2(re)
                    + if sinc < 0.0 {
                        std::f64::consts::PI
                    } else {
                        0.0
                    };
                (mag * sinc.abs(), phase)
            }
            RaoConfig::Table {
                freq_hz,
                amplitude,
                phase_deg,
            } => {
                let f = omega_e.abs() / TAU;
                let n = freq_hz.len();
                if f < freq_hz[0] || f > freq_hz[n - 1] {
                    return (0.0, 0.0);
                }
                let k = freq_hz.partition_point(|&x| x <= f).clamp(1, n - 1);
                let a = (f - freq_hz[k - 1]) / (freq_hz[k] - freq_hz[k - 1]);
                let lerp = |v: &[f64]| v[k - 1] + a * (v[k] - v[k - 1]);
                (lerp(amplitude), lerp(phase_deg).to_radians())
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_vessel_follows_long_waves_and_filters_short_ones() {
        let r = RaoConfig::default();
        let w = |t: f64| TAU / t;
        assert!((r.response(w(15.0), w(15.0)).0 - 1.0).abs() < 0.05);
        assert!(r.response(w(2.5), w(2.5)).0 < 1.0); // 9.8 m waves on a 12 m hull average out
        assert!(r.response(w(1.5), w(1.5)).0 < 0.2);
    }

    #[test]
    fn table_interpolates_and_rejects_bad_rows() {
        let t = RaoConfig::Table {
            freq_hz: vec![0.05, 0.15],
            amplitude: vec![1.0, 0.5],
            phase_deg: vec![0.0, -90.0],
        };
        t.validate().unwrap();
        let (a, p) = t.response(TAU * 0.1, TAU * 0.1);
        assert!((a - 0.75).abs() < 1e-12 && (p + 45f64.to_radians()).abs() < 1e-12);
        assert_eq!(t.response(TAU * 0.3, TAU * 0.3).0, 0.0);
        let bad = RaoConfig::Table {
            freq_hz: vec![0.1, 0.1],
            amplitude: vec![1.0, 1.0],
            phase_deg: vec![0.0, 0.0],
        };
        assert!(bad
            .validate()
            .unwrap_err()
            .to_string()
            .contains("row 1: freq_hz = 0.1"));
        let bad = RaoConfig::Table {
            freq_hz: vec![0.1, 0.2],
            amplitude: vec![1.0],
            phase_deg: vec![0.0, 0.0],
        };
        assert!(bad
            .validate()
            .unwrap_err()
            .to_string()
            .contains("equal lengths"));
    }
}
