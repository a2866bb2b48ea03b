//! Wave spectra (DNV-RP-C205 §3.5.5, with ω in rad/s):
//!
//! ```text
//! Pierson–Moskowitz:  S_PM(ω) = (5/16) Hs² ωp⁴ ω⁻⁵ exp(−(5/4)(ω/ωp)⁻⁴),    ωp = 2π/Tp
//! JONSWAP:            S_J(ω)  = A_γ S_PM(ω) γ^exp(−(ω−ωp)²/(2σ²ωp²)),     A_γ = 1 − 0.287 ln γ
//!                     σ = 0.07 for ω ≤ ωp, 0.09 above
//! DNV rule for γ:     φ = Tp/√Hs;  γ = 5 for φ ≤ 3.6,  exp(5.75 − 1.15 φ) for 3.6 < φ < 5,  1 for φ ≥ 5
//! ```
//!
//! A_γ normalises the JONSWAP spectrum so that m₀ ≈ Hs²/16 (checked numerically in the tests).

use crate::error::SimError;
use heavecomp_core::ConfigError;
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;

/// The JONSWAP peak-enhancement factor: a value, or the DNV rule from Tp/√Hs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Gamma {
    /// γ in [1, 10]; 3.3 is the JONSWAP mean (the default).
    Value(f64),
    /// The DNV-RP-C205 rule (`"dnv"`).
    Rule(GammaRule),
}

/// Named rules for γ.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GammaRule {
    /// DNV-RP-C205 eq. 3.5.5.5.
    Dnv,
}

impl Default for Gamma {
    fn default() -> Self {
        Gamma::Value(3.3)
    }
}

/// A wave spectrum (`{"kind": "jonswap", "hs_m": 2, "tp_s": 8}`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Spectrum {
    /// JONSWAP.
    Jonswap {
        /// Significant wave height Hs [m], in (0, 30].
        hs_m: f64,
        /// Peak period Tp [s], in [2, 30].
        tp_s: f64,
        /// Peak enhancement γ. Default 3.3.
        #[serde(default)]
        gamma: Gamma,
    },
    /// Pierson–Moskowitz (fully developed sea; JONSWAP with γ = 1).
    PiersonMoskowitz {
        /// Significant wave height Hs [m], in (0, 30].
        hs_m: f64,
        /// Peak period Tp [s], in [2, 30].
        tp_s: f64,
    },
}

impl Spectrum {
    /// (Hs, Tp).
    pub fn hs_tp(&self) -> (f64, f64) {
        match *self {
            Spectrum::Jonswap { hs_m, tp_s, .. } | Spectrum::PiersonMoskowitz { hs_m, tp_s } => {
                (hs_m, tp_s)
            }
        }
    }

    /// The γ in use (1 for Pierson–Moskowitz).
    pub fn gamma(&self) -> f64 {
        match *self {
            Spectrum::PiersonMoskowitz { .. } => 1.0,
            Spectrum::Jonswap {
                gamma: Gamma::Value(g),
                ..
            } => g,
            Spectrum::Jonswap {
                hs_m,
                tp_s,
                gamma: Gamma::Rule(GammaRule::Dnv),
            } => {
                let phi = tp_s / hs_m.sqrt();
                if phi <= 3.6 {
                    5.0
                } else if phi < 5.0 {
                    (5.75 - 1.15 * phi).exp()
                } else {
                    1.0
                }
            }
        }
    }

    /// Checks Hs, Tp and γ (paths `reference.sea.*`).
    pub fn validate(&self) -> Result<(), SimError> {
        let (hs, tp) = self.hs_tp();
        if !(hs.is_finite() && hs > 0.0 && hs <= 30.0) {
            return Err(ConfigError::OutOfRange {
                field: "reference.hs_m",
                value: hs,
                bound: "in (0, 30] m",
            }
            .into());
        }
        if !(tp.is_finite() && (2.0..=30.0).contains(&tp)) {
            return Err(ConfigError::OutOfRange {
                field: "reference.tp_s",
                value: tp,
                bound: "in [2, 30] s",
            }
            .into());
        }
        let g = self.gamma();
        if !(g.is_finite() && (1.0..=10.0).contains(&g)) {
            return Err(ConfigError::OutOfRange {
                field: "reference.gamma",
                value: g,
                bound: "in [1, 10] (or \"dnv\")",
            }
            .into());
        }
        Ok(())
    }

    /// Peak frequency ωp = 2π/Tp [rad/s].
    pub fn omega_peak(&self) -> f64 {
        TAU / self.hs_tp().1
    }

    /// Spectral density S(ω) [m² s/rad] at ω [rad/s].
    pub fn density(&self, omega: f64) -> f64 {
        if omega <= 0.0 {
            return 0.0;
        }
        let (hs, _) = self.hs_tp();
        let wp = self.omega_peak();
        let r = omega / wp;
        let pm = 5.0 / 16.0 * hs * hs * wp.powi(4) * omega.powi(-5) * (-1.25 * r.powi(-4)).exp();
        let g = self.gamma();
        if g == 1.0 {
            return pm;
        }
        let sigma = if omega <= wp { 0.07 } else { 0.09 };
        let a_gamma = 1.0 - 0.287 * g.ln();
        a_gamma * pm * g.powf((-(omega - wp).powi(2) / (2.0 * sigma * sigma * wp * wp)).exp())
    }

    /// Spectral moment mₙ = ∫ ωⁿ S(ω) dω over [0.2 ωp, 20 ωp] (midpoint rule, 20 000 panels).
    pub fn moment(&self, n: i32) -> f64 {
        let wp = self.omega_peak();
        let (a, b, k) = (0.2 * wp, 20.0 * wp, 20_000);
        let h = (b - a) / k as f64;
        (0..k)
            .map(|i| a + (i as f64 + 0.5) * h)
            .map(|w| w.powi(n) * self.density(w) * h)
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn m0_is_hs_squared_over_16() {
        for s in [
            Spectrum::PiersonMoskowitz {
                hs_m: 2.0,
                tp_s: 8.0,
            },
            Spectrum::Jonswap {
                hs_m: 3.0,
                tp_s: 10.0,
                gamma: Gamma::Value(3.3),
            },
            Spectrum::Jonswap {
                hs_m: 1.0,
                tp_s: 6.0,
                gamma: Gamma::Value(7.0),
            },
        ] {
            let (hs, _) = s.hs_tp();
            let m0 = s.moment(0);
            assert!(
                (4.0 * m0.sqrt() / hs - 1.0).abs() < 0.02,
                "{s:?}: 4√m0 = {}",
                4.0 * m0.sqrt()
            );
        }
    }

    #[test]
    fn pierson_moskowitz_moments_are_analytic() {
        // PM: m0 = Hs²/16 exactly, T1 = m0/m1 = 0.772 Tp, Tz = √(m0/m2) = 0.710 Tp (DNV-RP-C205 3.5.5)
        let s = Spectrum::PiersonMoskowitz {
            hs_m: 2.0,
            tp_s: 9.0,
        };
        let (m0, m1, m2) = (s.moment(0), s.moment(1), s.moment(2));
        assert!((m0 - 0.25).abs() < 1e-3, "{m0}");
        assert!((TAU * m0 / m1 / 9.0 - 0.772).abs() < 0.005);
        assert!((TAU * (m0 / m2).sqrt() / 9.0 - 0.710).abs() < 0.005);
    }

    #[test]
    fn density_peaks_at_tp_and_dnv_gamma_follows_the_rule() {
        let s = Spectrum::Jonswap {
            hs_m: 2.0,
            tp_s: 8.0,
            gamma: Gamma::Value(3.3),
        };
        let wp = s.omega_peak();
        assert!(s.density(wp) > s.density(0.97 * wp) && s.density(wp) > s.density(1.03 * wp));
        let steep = Spectrum::Jonswap {
            hs_m: 4.0,
            tp_s: 7.0,
            gamma: Gamma::Rule(GammaRule::Dnv),
        };
        assert_eq!(steep.gamma(), 5.0);
        let swell = Spectrum::Jonswap {
            hs_m: 1.0,
            tp_s: 12.0,
            gamma: Gamma::Rule(GammaRule::Dnv),
        };
        assert_eq!(swell.gamma(), 1.0);
    }

    #[test]
    fn bad_sea_states_name_the_field() {
        let e = Spectrum::Jonswap {
            hs_m: 0.0,
            tp_s: 8.0,
            gamma: Gamma::default(),
        }
        .validate()
        .unwrap_err();
        assert!(e.to_string().starts_with("reference.hs_m = 0"), "{e}");
        let e = Spectrum::PiersonMoskowitz {
            hs_m: 2.0,
            tp_s: 40.0,
        }
        .validate()
        .unwrap_err();
        assert!(e.to_string().starts_with("reference.tp_s = 40"), "{e}");
    }
}
