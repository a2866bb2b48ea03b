//! Seeded random-phase synthesis of the winch's vertical motion in a sea state.
//!
//! ```text
//! wave components  ωᵢ = ω_lo + (i + uᵢ) Δω,  i = 0…N−1,  uᵢ ~ U[0, 1)  (jittered: no period 2π/Δω)
//!                  aᵢ = √(2 S(ωᵢ) Δω),  φᵢ ~ U[0, 2π),  [ω_lo, ω_hi] = [0.5, 6] ωp
//! encounter        ωeᵢ = ωᵢ − ωᵢ² U cos μ / g       (U forward speed, μ wave heading, 180° = head seas)
//! heave            ζ(t) = Σ aᵢ |H(ωᵢ, ωeᵢ)| cos(ωeᵢ t + φᵢ + ∠H)
//! pitch, roll      θ(t) = −Σ kᵢ aᵢ cos μ |H| sin(ωeᵢ t + φᵢ + ∠H),   φ(t) = Σ kᵢ aᵢ sin μ |H| sin(…)
//! winch            z(t) = ζ(t) + x θ(t) + y φ(t)     (lever arm x forward, y to port; small angles)
//! ```
//!
//! The pitch and roll are the wave slope kᵢaᵢ passed through the same response as heave — an
//! **assumed** quasi-static model, good for long waves on a small hull and for showing how far from
//! the heave reference point a winch may sit. Samples are generated with a phasor recurrence
//! (eⁱωeΔt per step), so a one-hour record at 20 Hz costs no trigonometric call per sample.

use super::{RaoConfig, Spectrum, G};
use crate::error::SimError;
use heavecomp_core::ConfigError;
use rand::{RngExt, SeedableRng};
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;

/// A sea state and the vessel in it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SeaState {
    /// The wave spectrum. Default JONSWAP Hs = 2 m, Tp = 8 s, γ = 3.3.
    pub spectrum: Spectrum,
    /// Seed of the random phases and frequency jitter. Default 0.
    pub seed: u64,
    /// Number of wave components, in [16, 20 000]. Default 600.
    pub components: usize,
    /// Heave RAO of the vessel. Default: the small vessel of [`RaoConfig`].
    pub rao: RaoConfig,
    /// Forward speed U [m/s], in [0, 20]. Default 0.
    pub speed_mps: f64,
    /// Wave heading μ relative to the course [deg]; 180 = head seas, 90 = beam. Default 180.
    pub heading_deg: f64,
    /// Winch position from the heave reference point [m]: x forward, y to port, z up. Default 0.
    pub lever_arm_m: [f64; 3],
}

impl Default for SeaState {
    fn default() -> Self {
        Self {
            spectrum: Spectrum::Jonswap {
                hs_m: 2.0,
                tp_s: 8.0,
                gamma: Default::default(),
            },
            seed: 0,
            components: 600,
            rao: RaoConfig::default(),
            speed_mps: 0.0,
            heading_deg: 180.0,
            lever_arm_m: [0.0; 3],
        }
    }
}

impl SeaState {
    /// Checks every field.
    pub fn validate(&self) -> Result<(), SimError> {
        self.spectrum.validate()?;
        self.rao.validate()?;
        if !(16..=20_000).contains(&self.components) {
            return Err(ConfigError::OutOfRange {
                field: "reference.components",
                value: self.components as f64,
                bound: "in [16, 20000]",
            }
            .into());
        }
        if !(self.speed_mps.is_finite() && (0.0..=20.0).contains(&self.speed_mps)) {
            return Err(ConfigError::OutOfRange {
                field: "reference.speed_mps",
                value: self.speed_mps,
                bound: "in [0, 20] m/s",
            }
            .into());
        }
        if !self.heading_deg.is_finite() {
            return Err(ConfigError::NotFinite {
                field: "reference.heading_deg",
                value: self.heading_deg,
            }
            .into());
        }
        if let Some(v) = self
            .lever_arm_m
            .iter()
            .find(|v| !(v.is_finite() && v.abs() <= 500.0))
        {
            return Err(ConfigError::OutOfRange {
                field: "reference.lever_arm_m",
                value: *v,
                bound: "finite, |x|, |y|, |z| <= 500 m",
            }
            .into());
        }
        Ok(())
    }

    /// The winch's vertical motion [m] at t = k·ts, k = 0…n−1.
    pub fn winch_motion_m(&self, ts_s: f64, n: usize) -> Result<Vec<f64>, SimError> {
        self.validate()?;
        let wp = self.spectrum.omega_peak();
        let (lo, hi) = (0.5 * wp, 6.0 * wp);
        let nc = self.components;
        let dw = (hi - lo) / nc as f64;
        let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(self.seed);
        let mu = self.heading_deg.to_radians();
        let [x, y, _] = self.lever_arm_m;
        // per component: heave amplitude and slope-driven amplitude, phasor and its step rotation
        let mut phasor = Vec::with_capacity(nc); // (re, im) of e^{i(ωe t + φ + ∠H)}
        let mut rot = Vec::with_capacity(nc);
        let mut amp = Vec::with_capacity(nc); // (heave, angle-lever) amplitudes
        for i in 0..nc {
            let w = lo + (i as f64 + rng.random::<f64>()) * dw;
            let phi = TAU * rng.random::<f64>();
            let a = (2.0 * self.spectrum.density(w) * dw).sqrt();
            let k = w * w / G;
            let we = w - k * self.speed_mps * mu.cos();
            let (h, arg) = self.rao.response(w, we);
            let p0 = phi + arg;
            phasor.push((p0.cos(), p0.sin()));
            rot.push(((we * ts_s).cos(), (we * ts_s).sin()));
            // z = a|H| cos(·) + (x·(−k a cos μ) + y·(k a sin μ)) |H| sin(·)
            amp.push((a * h, k * a * h * (-x * mu.cos() + y * mu.sin())));
        }
        let mut out = Vec::with_capacity(n);
        for _ in 0..n {
            let mut z = 0.0;
            for ((p, r), (ah, al)) in phasor.iter_mut().zip(&rot).zip(&amp) {
                z += ah * p.0 + al * p.1;
                *p = (p.0 * r.0 - p.1 * r.1, p.0 * r.1 + p.1 * r.0);
            }
            out.push(z);
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sea::spectrum::Gamma;

    fn unit_sea(hs: f64, tp: f64, seed: u64) -> SeaState {
        SeaState {
            spectrum: Spectrum::Jonswap {
                hs_m: hs,
                tp_s: tp,
                gamma: Gamma::Value(3.3),
            },
            seed,
            rao: RaoConfig::Unit,
            ..Default::default()
        }
    }

    #[test]
    fn one_hour_record_has_the_requested_hs() {
        for seed in [1, 2, 3, 4] {
            let z = unit_sea(2.5, 9.0, seed)
                .winch_motion_m(0.05, 72_000)
                .unwrap();
            let mean = z.iter().sum::<f64>() / z.len() as f64;
            let var = z.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / z.len() as f64;
            let hs = 4.0 * var.sqrt();
            assert!((hs / 2.5 - 1.0).abs() < 0.05, "seed {seed}: Hs = {hs}");
        }
    }

    #[test]
    fn seeds_differ_and_repeat() {
        let a = unit_sea(2.0, 8.0, 5).winch_motion_m(0.05, 200).unwrap();
        let b = unit_sea(2.0, 8.0, 5).winch_motion_m(0.05, 200).unwrap();
        let c = unit_sea(2.0, 8.0, 6).winch_motion_m(0.05, 200).unwrap();
        assert_eq!(a, b);
        assert_ne!(a, c);
    }

    #[test]
    fn a_winch_at_the_bow_moves_more_in_head_seas() {
        let std = |s: SeaState| {
            let z = s.winch_motion_m(0.05, 20_000).unwrap();
            (z.iter().map(|v| v * v).sum::<f64>() / z.len() as f64).sqrt()
        };
        let mid = std(unit_sea(2.0, 6.0, 1));
        let bow = std(SeaState {
            lever_arm_m: [6.0, 0.0, 0.0],
            ..unit_sea(2.0, 6.0, 1)
        });
        let side = std(SeaState {
            lever_arm_m: [0.0, 3.0, 0.0],
            ..unit_sea(2.0, 6.0, 1)
        });
        assert!(bow > 1.05 * mid, "bow {bow} vs amidships {mid}");
        assert!((side / mid - 1.0).abs() < 1e-9, "no roll in head seas");
    }

    #[test]
    fn forward_speed_in_head_seas_shortens_the_encounter_period() {
        // zero-crossing period drops with speed
        let tz = |s: SeaState| {
            let z = s.winch_motion_m(0.05, 36_000).unwrap();
            let up = z.windows(2).filter(|w| w[0] < 0.0 && w[1] >= 0.0).count();
            1800.0 / up as f64
        };
        let still = tz(unit_sea(2.0, 9.0, 3));
        let moving = tz(SeaState {
            speed_mps: 5.0,
            ..unit_sea(2.0, 9.0, 3)
        });
        assert!(moving < 0.8 * still, "{moving} vs {still}");
    }

    #[test]
    fn bad_parameters_are_named() {
        let e = SeaState {
            components: 3,
            ..Default::default()
        }
        .winch_motion_m(0.05, 10)
        .unwrap_err();
        assert!(e.to_string().starts_with("reference.components = 3"));
        let e = SeaState {
            lever_arm_m: [f64::NAN, 0.0, 0.0],
            ..Default::default()
        }
        .validate()
        .unwrap_err();
        assert!(e.to_string().starts_with("reference.lever_arm_m"));
    }
}
