//! Reconstructions of the thesis's test cases (§4.3.2, Fig. 4.6). The originals — the Benchmark of
//! Kuchler et al. (2011) and Rolls-Royce Canada's Test Cases A, B and C — are not public; these are
//! built from what the thesis states about them, and each free parameter is calibrated once so that
//! the thesis PID on the reproduction's testbed (the identified plant with the loop latency
//! [`crate::plant::identified::TESTBED_LATENCY_S`]) lands on the testbed PID's error (§4.4.2:
//! Benchmark 0.0191, A 0.0170, B 0.0724, C 0.153 rev).
//! `cargo run --release -p heavecomp-sim --example calibrate_cases` re-derives the calibrated
//! constants ([`CaseParams::CALIBRATED`]); `tests/test_scenarios.py` checks the result.
//!
//! | case | thesis | built as |
//! |---|---|---|
//! | A | RRC ship heave, 450 s, scored 120–240 s; the vessel of Table 3.1 (±2.5 m peak, 7.5 s peak period, 2.1 m/s peak velocity) | JONSWAP Tp = 7.5 s, γ = 3.3 through the small-vessel RAO, seed 9 — the first seed whose record, scaled to Table 3.1's 2.5 m peak, has its dominant period and peak velocity within 8 % of Table 3.1 (`examples/case_search.rs`) — then scaled to a 1.718 m peak by calibration: at Table 3.1's full scale the PID error is 0.0250 rev, 1.47× the testbed's, so the thesis's case must be the scaled version its figures show (peak 1.72 m, 7.5 s, peak velocity 1.44 m/s) |
//! | Benchmark | Kuchler et al. data, 215 s, "relatively low frequency smooth motions" comparable to A, last 95 s scored | JONSWAP Tp = 9 s (**assumed**), seed 2011, peak scaled by calibration |
//! | B | A + "a high frequency sine wave" | A + a 0.4 Hz sine (**frequency assumed**), amplitude by calibration |
//! | C | A + a sine "of slowly modulating frequency", "of higher frequency than" B's, "small" | A + a chirp 0.5 → 0.8 Hz over 450 s (**assumed**), amplitude by calibration |
//! | noisy | "20 Hz, 0.05 peak amplitude noise" | uniform white noise in ±0.05 m, a new value every 50 ms (20 Hz), seeded (**units assumed**: metres of heave) |

use crate::error::SimError;
use crate::sea::{spectrum::Gamma, RaoConfig, SeaState, Spectrum};
use rand::{RngExt, SeedableRng};
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;

/// The thesis's test cases.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ThesisCase {
    /// Kuchler et al. (2011) data, 215 s.
    Benchmark,
    /// RRC Test Case A: ship heave, 450 s.
    A,
    /// RRC Test Case B: A plus a higher-frequency sine.
    B,
    /// RRC Test Case C: A plus a sine of slowly rising frequency.
    C,
}

/// Peak |heave| of Table 3.1's vessel [m]: Test Case A's shape is scaled from it.
pub const TABLE_3_1_PEAK_M: f64 = 2.5;
/// Frequency of Test Case B's added sine [Hz] (assumed).
pub const B_FREQ_HZ: f64 = 0.4;
/// Start and end frequency of Test Case C's chirp [Hz] (assumed).
pub const C_FREQ_HZ: (f64, f64) = (0.5, 0.8);

/// The calibrated amplitudes of the reconstructed cases.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CaseParams {
    /// Peak |heave| of Test Case A (and of B and C's A part) over its 450 s [m].
    pub a_peak_m: f64,
    /// Peak |heave| of the Benchmark over its 215 s [m].
    pub benchmark_peak_m: f64,
    /// Amplitude of Test Case B's added sine [m].
    pub b_amplitude_m: f64,
    /// Amplitude of Test Case C's chirp [m].
    pub c_amplitude_m: f64,
}

impl CaseParams {
    /// The values in use, from `examples/calibrate_cases.rs`.
    pub const CALIBRATED: CaseParams = CaseParams {
        a_peak_m: 1.718,
        benchmark_peak_m: 1.684,
        b_amplitude_m: 0.475,
        c_amplitude_m: 0.433,
    };
}
/// Peak of the noisy variants' uniform noise [m] (§4.3.2: "0.05 peak amplitude").
pub const NOISE_PEAK_M: f64 = 0.05;
/// Rate at which the noise takes a new value [Hz] (§4.3.2: "20 Hz").
pub const NOISE_RATE_HZ: f64 = 20.0;

impl ThesisCase {
    /// Record length [s] (§4.3.2).
    pub fn duration_s(self) -> f64 {
        match self {
            ThesisCase::Benchmark => 215.0,
            _ => 450.0,
        }
    }

    /// Scoring window [s]: 120–240 s for A, B, C (the first 120 s initialise the FFT predictor);
    /// the last 95 s of the Benchmark (§4.3.2).
    pub fn score_window_s(self) -> (f64, f64) {
        match self {
            ThesisCase::Benchmark => (120.0, 215.0),
            _ => (120.0, 240.0),
        }
    }

    fn sea(self) -> SeaState {
        let (tp, seed) = match self {
            ThesisCase::Benchmark => (9.0, 2011),
            _ => (7.5, 9),
        };
        SeaState {
            spectrum: Spectrum::Jonswap {
                hs_m: 1.0,
                tp_s: tp,
                gamma: Gamma::Value(3.3),
            },
            seed,
            rao: RaoConfig::default(),
            ..Default::default()
        }
    }

    /// Heave [m] at t = k·ts, k = 0…n−1 (positive up); with `noise`, the noisy variant.
    pub fn heave_m(self, noise: bool, ts_s: f64, n: usize) -> Result<Vec<f64>, SimError> {
        self.heave_m_with(&CaseParams::CALIBRATED, noise, ts_s, n)
    }

    /// [`heave_m`](Self::heave_m) with other amplitudes (for calibration).
    pub fn heave_m_with(
        self,
        p: &CaseParams,
        noise: bool,
        ts_s: f64,
        n: usize,
    ) -> Result<Vec<f64>, SimError> {
        let sea = self.sea();
        let peak = if self == ThesisCase::Benchmark {
            p.benchmark_peak_m
        } else {
            p.a_peak_m
        };
        // the scale is fixed on a 50 ms grid over the record, whatever ts and n are asked for
        let grid_n = (self.duration_s() / 0.05) as usize;
        let grid = sea.winch_motion_m(0.05, grid_n)?;
        let scale = peak / grid.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let mut h: Vec<f64> = if ts_s == 0.05 && n <= grid_n {
            grid[..n].iter().map(|v| v * scale).collect()
        } else {
            sea.winch_motion_m(ts_s, n)?
                .into_iter()
                .map(|v| v * scale)
                .collect()
        };
        let (f0, f1) = C_FREQ_HZ;
        let rate = (f1 - f0) / self.duration_s();
        for (k, v) in h.iter_mut().enumerate() {
            let t = k as f64 * ts_s;
            match self {
                ThesisCase::B => *v += p.b_amplitude_m * (TAU * B_FREQ_HZ * t).sin(),
                ThesisCase::C => {
                    *v += p.c_amplitude_m * (TAU * (f0 * t + 0.5 * rate * t * t)).sin()
                }
                _ => {}
            }
        }
        if noise {
            let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(0x4E01 + self as u64);
            let n_noise = (n as f64 * ts_s * NOISE_RATE_HZ).ceil() as usize + 1;
            let values: Vec<f64> = (0..n_noise)
                .map(|_| NOISE_PEAK_M * (2.0 * rng.random::<f64>() - 1.0))
                .collect();
            for (k, v) in h.iter_mut().enumerate() {
                let i = ((k as f64 * ts_s * NOISE_RATE_HZ) + 1e-9).floor() as usize;
                *v += values[i.min(n_noise - 1)];
            }
        }
        Ok(h)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn case_a_has_table_3_1_shape_at_the_calibrated_scale() {
        let h = ThesisCase::A.heave_m(false, 0.05, 9000).unwrap();
        let peak = h.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let a = CaseParams::CALIBRATED.a_peak_m;
        assert!((peak - a).abs() < 1e-12);
        // Table 3.1's 2.1 m/s at 2.5 m, scaled
        let vmax = h
            .windows(2)
            .map(|w| ((w[1] - w[0]) / 0.05).abs())
            .fold(0.0, f64::max);
        assert!(
            (vmax / (2.1 * a / TABLE_3_1_PEAK_M) - 1.0).abs() < 0.10,
            "peak velocity {vmax} m/s"
        );
    }

    #[test]
    fn noise_is_bounded_held_for_50_ms_and_seeded() {
        let clean = ThesisCase::A.heave_m(false, 0.01, 1000).unwrap();
        let noisy = ThesisCase::A.heave_m(true, 0.01, 1000).unwrap();
        let d: Vec<f64> = clean.iter().zip(&noisy).map(|(a, b)| b - a).collect();
        assert!(d.iter().all(|v| v.abs() <= 0.05));
        assert!(d[0] == d[4] && d[5] != d[4], "{:?}", &d[..6]);
        assert_eq!(noisy, ThesisCase::A.heave_m(true, 0.01, 1000).unwrap());
    }

    #[test]
    fn b_and_c_add_to_a() {
        let a = ThesisCase::A.heave_m(false, 0.05, 2000).unwrap();
        let b = ThesisCase::B.heave_m(false, 0.05, 2000).unwrap();
        let d: f64 = a
            .iter()
            .zip(&b)
            .map(|(x, y)| (y - x).abs())
            .fold(0.0, f64::max);
        assert!(
            (d - CaseParams::CALIBRATED.b_amplitude_m).abs() < 1e-3,
            "{d}"
        );
    }
}
