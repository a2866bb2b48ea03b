//! The motion sensor the controller listens to: how fast it reports the heave, how finely, and
//! how the runtime smooths it (a scenario's `motion` table).
//!
//! By default the controller sees the set-point exactly at its own instants (the thesis's
//! prerecorded set-points). A real sensor differs in two ways that matter for a precise controller:
//!
//! * its messages round the heave (TSS1: 1 cm; `$PSXN,23`: two decimals of a metre), an error of
//!   2.9 mm std once the ship moves;
//! * it may report faster than the loop (an MRU at 200 Hz, a loop at 20 Hz), and the runtime may
//!   smooth its last samples (`motion.smoothing_samples` of `heavecomp-rt`: the least-squares line
//!   at the newest sample, [`heavecomp_core::mru::smoothing`]).
//!
//! With a `rate_hz` m times the controller's, the reference is built at ts/m, each sample rounded
//! and passed through the same smoothing as the runtime's, and the controller reads every m-th: the
//! newest at its instant, or `latency_s` (whole sensor periods) before it. The winch still moves with the unrounded heave at the controller's
//! instants, which `true_metrics` scores against. A noisy thesis case built at the sensor's rate
//! has its noise per sensor sample.

use crate::error::SimError;
use crate::reference::{Drive, ReferenceConfig};
use heavecomp_core::mru::smoothing::{LineFit, MAX_SAMPLES};
use heavecomp_core::units::M_PER_REV;
use heavecomp_core::ConfigError;
use serde::{Deserialize, Serialize};

/// The motion sensor (a scenario's `motion`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MotionSensor {
    /// Heave resolution [m], in (0, 1]. Default none (exact).
    pub resolution_m: Option<f64>,
    /// Message rate [Hz], a whole multiple (1–50) of the controller's rate. Default the
    /// controller's.
    pub rate_hz: Option<f64>,
    /// The runtime's smoothing over the last n samples, in [1, 64]. Default 1 (none).
    pub smoothing_samples: usize,
    /// How old the newest sample is at the controller's instant [s], in [0, 1], rounded to whole
    /// sensor periods (an asynchronous sensor's phase, its own processing). Default 0.
    pub latency_s: f64,
}

impl Default for MotionSensor {
    fn default() -> Self {
        Self {
            resolution_m: None,
            rate_hz: None,
            smoothing_samples: 1,
            latency_s: 0.0,
        }
    }
}

/// What the controller reads, and what the winch does.
pub struct Sensed {
    /// The set-points the controller reads at its instants.
    pub drive: Drive,
    /// The true heave at the same instants, if it differs from `drive` (noise, rounding,
    /// smoothing).
    pub truth: Option<Drive>,
}

impl MotionSensor {
    /// Whether the controller reads the reference as it is.
    fn is_exact(&self) -> bool {
        self.resolution_m.is_none()
            && self.rate_hz.is_none()
            && self.smoothing_samples == 1
            && self.latency_s == 0.0
    }

    /// Samples per controller period, validated with the other fields.
    fn oversampling(&self, ts_s: f64) -> Result<usize, SimError> {
        if let Some(q) = self.resolution_m {
            if !(q.is_finite() && q > 0.0 && q <= 1.0) {
                return Err(out_of_range("motion.resolution_m", q, "in (0, 1] m"));
            }
        }
        if !(self.latency_s.is_finite() && (0.0..=1.0).contains(&self.latency_s)) {
            return Err(out_of_range(
                "motion.latency_s",
                self.latency_s,
                "in [0, 1] s",
            ));
        }
        let n = self.smoothing_samples;
        if !(1..=MAX_SAMPLES).contains(&n) {
            return Err(out_of_range(
                "motion.smoothing_samples",
                n as f64,
                "in [1, 64]",
            ));
        }
        let Some(f) = self.rate_hz else {
            return Ok(1);
        };
        let m = f * ts_s;
        if !(f.is_finite() && m >= 0.5 && (m - m.round()).abs() < 1e-9 && m.round() <= 50.0) {
            return Err(out_of_range(
                "motion.rate_hz",
                f,
                "a whole multiple (1-50) of the controller's rate",
            ));
        }
        Ok(m.round() as usize)
    }

    /// The `n` controller-rate set-points of `reference` as the sensor reports them (module docs).
    pub fn sense(
        &self,
        reference: &ReferenceConfig,
        ts_s: f64,
        n: usize,
    ) -> Result<Sensed, SimError> {
        let m = self.oversampling(ts_s)?;
        let built = reference.build(ts_s, n)?;
        let noise_free = reference
            .noise_free()
            .map(|c| c.build(ts_s, n))
            .transpose()?;
        if self.is_exact() || matches!(built, Drive::Valve(_)) {
            return Ok(Sensed {
                drive: built,
                truth: noise_free,
            });
        }
        let fine = if m == 1 {
            built.clone()
        } else {
            reference.build(ts_s / m as f64, (n - 1) * m + 1)?
        };
        let Drive::SetPoint(fine) = fine else {
            unreachable!("a reference builds the same kind of drive at every rate")
        };
        let mut smooth = LineFit::new(self.smoothing_samples).expect("checked in oversampling");
        let reported: Vec<f64> = fine
            .iter()
            .map(|&r| {
                let heave_m = r * M_PER_REV;
                let rounded = match self.resolution_m {
                    Some(q) => (heave_m / q).round() * q,
                    None => heave_m,
                };
                smooth.push(rounded) / M_PER_REV
            })
            .collect();
        // at controller instant k the newest sample is `lag` sensor periods old
        let lag = (self.latency_s * m as f64 / ts_s).round() as usize;
        let read = (0..n)
            .map(|k| reported[(k * m).saturating_sub(lag)])
            .collect();
        Ok(Sensed {
            drive: Drive::SetPoint(read),
            truth: Some(noise_free.unwrap_or(built)),
        })
    }
}

fn out_of_range(field: &'static str, value: f64, bound: &'static str) -> SimError {
    ConfigError::OutOfRange {
        field,
        value,
        bound,
    }
    .into()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sine() -> ReferenceConfig {
        ReferenceConfig::Sine {
            freq_hz: 0.1,
            amplitude_rev: 0.3,
            offset_rev: 0.0,
        }
    }

    fn set_points(d: &Drive) -> &[f64] {
        match d {
            Drive::SetPoint(r) => r,
            Drive::Valve(_) => panic!("a valve profile"),
        }
    }

    #[test]
    fn by_default_the_controller_reads_the_reference_as_it_is() {
        let s = MotionSensor::default().sense(&sine(), 0.05, 100).unwrap();
        assert_eq!(s.drive, sine().build(0.05, 100).unwrap());
        assert!(s.truth.is_none());
    }

    #[test]
    fn a_rounding_sensor_reports_whole_centimetres_of_the_true_heave() {
        let q = MotionSensor {
            resolution_m: Some(0.01),
            ..Default::default()
        };
        let s = q.sense(&sine(), 0.05, 400).unwrap();
        let (seen, truth) = (set_points(&s.drive), set_points(s.truth.as_ref().unwrap()));
        assert_eq!(truth, set_points(&sine().build(0.05, 400).unwrap()));
        for (&r, &x) in seen.iter().zip(truth) {
            let cm = r * M_PER_REV / 0.01;
            assert!((cm - cm.round()).abs() < 1e-9 && ((r - x) * M_PER_REV).abs() <= 0.005 + 1e-12);
        }
    }

    /// A 200 Hz sensor smoothed over 20 samples, read at 20 Hz: its rounding error is smaller than
    /// a 20 Hz sensor's, and the sine is not delayed (the line's bias is a T²/12, under 0.1 mm here).
    #[test]
    fn a_fast_smoothed_sensor_averages_its_rounding_without_delay() {
        let err = |rate_hz, smoothing_samples| {
            let s = MotionSensor {
                resolution_m: Some(0.01),
                rate_hz,
                smoothing_samples,
                ..Default::default()
            }
            .sense(&sine(), 0.05, 2000)
            .unwrap();
            let (seen, truth) = (set_points(&s.drive), set_points(s.truth.as_ref().unwrap()));
            let e: Vec<f64> = seen
                .iter()
                .zip(truth)
                .map(|(a, b)| (a - b) * M_PER_REV)
                .collect();
            let mean = e.iter().sum::<f64>() / e.len() as f64;
            let std = (e.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / e.len() as f64).sqrt();
            // a delay d would show as the error's correlation with the heave's velocity
            let v: Vec<f64> = truth.windows(2).map(|w| w[1] - w[0]).collect();
            let corr = e.iter().zip(&v).map(|(a, b)| a * b).sum::<f64>()
                / (e.iter().map(|a| a * a).sum::<f64>() * v.iter().map(|b| b * b).sum::<f64>())
                    .sqrt();
            (std, corr)
        };
        let (raw, _) = err(None, 1);
        let (smoothed, corr) = err(Some(200.0), 20);
        assert!((raw - 0.01 / 12f64.sqrt()).abs() < 0.0005, "{raw}");
        assert!(smoothed < 0.6 * raw, "{smoothed} vs {raw}");
        assert!(corr.abs() < 0.2, "{corr}");
    }

    /// A sensor 15 ms late at 200 Hz: the controller reads the heave of three sensor periods ago.
    #[test]
    fn a_late_sensor_reports_the_heave_of_its_latency_ago() {
        let late = MotionSensor {
            rate_hz: Some(200.0),
            latency_s: 0.015,
            ..Default::default()
        }
        .sense(&sine(), 0.05, 100)
        .unwrap();
        let fine = sine().build(0.005, 991).unwrap();
        let (seen, fine) = (set_points(&late.drive), set_points(&fine));
        for k in 1..100 {
            assert!((seen[k] - fine[10 * k - 3]).abs() < 1e-12, "sample {k}");
        }
        assert_eq!(seen[0], fine[0]);
    }

    #[test]
    fn bad_fields_are_named() {
        for (m, field) in [
            (
                MotionSensor {
                    resolution_m: Some(0.0),
                    ..Default::default()
                },
                "motion.resolution_m",
            ),
            (
                MotionSensor {
                    rate_hz: Some(30.0),
                    ..Default::default()
                },
                "motion.rate_hz",
            ),
            (
                MotionSensor {
                    smoothing_samples: 0,
                    ..Default::default()
                },
                "motion.smoothing_samples",
            ),
            (
                MotionSensor {
                    latency_s: -0.01,
                    ..Default::default()
                },
                "motion.latency_s",
            ),
        ] {
            let e = m.sense(&sine(), 0.05, 10).err().unwrap().to_string();
            assert!(e.contains(field), "{e}");
        }
    }
}
