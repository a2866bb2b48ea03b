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

/// A named set of sensor values ([`MotionSensor::profile`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SensorProfile {
    /// A real motion reference unit as vendors specify one: the heave of its high-pass heave
    /// filter ([`REALISTIC_FILTER_PERIOD_S`]), whole centimetres ([`REALISTIC_RESOLUTION_M`]), at
    /// [`REALISTIC_RATE_HZ`], [`REALISTIC_LATENCY_S`] late.
    Realistic,
}

/// The realistic profile's heave resolution [m]: TSS1's whole centimetres (docs: mru-formats).
pub const REALISTIC_RESOLUTION_M: f64 = 0.01;
/// The realistic profile's message rate [Hz] **[A]** (MRUs report at 50–200 Hz).
pub const REALISTIC_RATE_HZ: f64 = 200.0;
/// The realistic profile's latency [s] **[A]**: one 200 Hz period (vendors quote a few ms).
pub const REALISTIC_LATENCY_S: f64 = 0.005;
/// The realistic profile's attitude error [deg] **[A]**: the roll and pitch accuracy vendors
/// quote for a motion reference unit (0.01–0.03° RMS).
pub const REALISTIC_ATTITUDE_ERROR_DEG: f64 = 0.02;
/// The realistic profile's lever arm from the motion sensor to the winch [m] **[A]**: x forward,
/// y to port (the sensor near midships, the winch aft).
pub const REALISTIC_LEVER_ARM_M: [f64; 2] = [-10.0, 0.0];
/// Correlation time of the attitude error [s] **[A]** (an error that drifts over tens of seconds).
pub const ATTITUDE_ERROR_TIME_S: f64 = 30.0;

/// The realistic profile's heave-filter corner period T_c [s] **[A]**: the second-order
/// Butterworth high-pass whose error on a JONSWAP Hs 2.5 m, Tp 8 s sea is about 5 % of the heave,
/// the "5 cm or 5 %" vendors quote for real-time heave; its phase lead is 3.2° at 8 s and 10° at
/// 25 s periods, growing at longer ones.
pub const REALISTIC_FILTER_PERIOD_S: f64 = 200.0;

/// The motion sensor (a scenario's `motion`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MotionSensor {
    /// A named set of values for the fields left at their defaults (`"realistic"`), filled in
    /// when the scenario is resolved. Default none.
    pub profile: Option<SensorProfile>,
    /// The corner period T_c of the sensor's heave filter [s], in [10, 10 000]: the heave a motion
    /// sensor reports is its double-integrated acceleration high-passed to remove the integration's
    /// drift, ẑ = H(s) z with H(s) = s² / (s² + √2 ω_c s + ω_c²), ω_c = 2π / T_c (second-order
    /// Butterworth, discretised by the bilinear transform at the sensor's rate, prewarped at ω_c).
    /// Long periods come back attenuated and early. Default none (the heave as it is).
    pub heave_filter_period_s: Option<f64>,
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
    /// The lever arm from the sensor to the winch [m], x forward, y to port: the sensor reports
    /// the heave there from its own and its measured roll and pitch, so its attitude error shows
    /// as e = Δx δθ + Δy δφ (small angles). Default [0, 0] (the sensor at the winch).
    pub lever_arm_m: [f64; 2],
    /// The std of its roll and pitch errors δφ, δθ [deg], in [0, 1]: each a first-order
    /// Gauss–Markov process with correlation time [`ATTITUDE_ERROR_TIME_S`], seeded by
    /// `attitude_seed`. Default 0.
    pub attitude_error_deg: f64,
    /// Seed of the attitude error. Default 0.
    pub attitude_seed: u64,
}

impl Default for MotionSensor {
    fn default() -> Self {
        Self {
            profile: None,
            heave_filter_period_s: None,
            resolution_m: None,
            rate_hz: None,
            smoothing_samples: 1,
            latency_s: 0.0,
            lever_arm_m: [0.0; 2],
            attitude_error_deg: 0.0,
            attitude_seed: 0,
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
    /// The sensor with its profile's values in the fields left at their defaults (none, latency 0).
    pub fn resolved(&self) -> Self {
        match self.profile {
            None => *self,
            Some(SensorProfile::Realistic) => Self {
                heave_filter_period_s: self
                    .heave_filter_period_s
                    .or(Some(REALISTIC_FILTER_PERIOD_S)),
                resolution_m: self.resolution_m.or(Some(REALISTIC_RESOLUTION_M)),
                rate_hz: self.rate_hz.or(Some(REALISTIC_RATE_HZ)),
                latency_s: if self.latency_s == 0.0 {
                    REALISTIC_LATENCY_S
                } else {
                    self.latency_s
                },
                lever_arm_m: if self.lever_arm_m == [0.0; 2] {
                    REALISTIC_LEVER_ARM_M
                } else {
                    self.lever_arm_m
                },
                attitude_error_deg: if self.attitude_error_deg == 0.0 {
                    REALISTIC_ATTITUDE_ERROR_DEG
                } else {
                    self.attitude_error_deg
                },
                ..*self
            },
        }
    }

    /// Whether the controller reads the reference as it is.
    fn is_exact(&self) -> bool {
        self.attitude_error_deg * (self.lever_arm_m[0].abs() + self.lever_arm_m[1].abs()) == 0.0
            && self.heave_filter_period_s.is_none()
            && self.resolution_m.is_none()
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
        if let Some(t) = self.heave_filter_period_s {
            if !(t.is_finite() && (10.0..=10_000.0).contains(&t)) {
                return Err(out_of_range(
                    "motion.heave_filter_period_s",
                    t,
                    "in [10, 10000] s",
                ));
            }
        }
        if !(self.attitude_error_deg.is_finite() && (0.0..=1.0).contains(&self.attitude_error_deg))
        {
            return Err(out_of_range(
                "motion.attitude_error_deg",
                self.attitude_error_deg,
                "in [0, 1] deg",
            ));
        }
        for a in self.lever_arm_m {
            if !(a.is_finite() && a.abs() <= 500.0) {
                return Err(out_of_range("motion.lever_arm_m", a, "within ±500 m"));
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
        let mut filter = self
            .heave_filter_period_s
            .map(|t| HeaveFilter::new(t, m as f64 / ts_s, fine[0]));
        let mut attitude = AttitudeError::new(self, ts_s / m as f64);
        let reported: Vec<f64> = fine
            .iter()
            .map(|&r| {
                let r = filter.as_mut().map_or(r, |f| f.step(r));
                let heave_m = r * M_PER_REV + attitude.next_m();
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

/// The sensor's heave filter ([`MotionSensor::heave_filter_period_s`]): the biquad of the
/// bilinear transform with prewarping, K = tan(π f_c / f_s),
///
/// ```text
/// b = [1, −2, 1] / n,   a = [1, 2(K² − 1) / n, (1 − √2 K + K²) / n],   n = 1 + √2 K + K²
/// ```
///
/// (scipy.signal.butter(2, f_c, "high", fs=f_s)), applied to the heave less its first sample, which
/// is added back: the filter starts as if the heave had always been there, so that the set-point
/// starts where the winch is.
struct HeaveFilter {
    b: [f64; 3],
    a: [f64; 2],
    x: [f64; 2],
    y: [f64; 2],
    offset: f64,
}

impl HeaveFilter {
    fn new(period_s: f64, rate_hz: f64, first: f64) -> Self {
        let k = (std::f64::consts::PI / (period_s * rate_hz)).tan();
        let r2 = std::f64::consts::SQRT_2;
        let n = 1.0 + r2 * k + k * k;
        Self {
            b: [1.0 / n, -2.0 / n, 1.0 / n],
            a: [2.0 * (k * k - 1.0) / n, (1.0 - r2 * k + k * k) / n],
            x: [0.0; 2],
            y: [0.0; 2],
            offset: first,
        }
    }

    /// The filtered heave for the next sample.
    fn step(&mut self, heave: f64) -> f64 {
        let x = heave - self.offset;
        let y = self.b[0] * x + self.b[1] * self.x[0] + self.b[2] * self.x[1]
            - self.a[0] * self.y[0]
            - self.a[1] * self.y[1];
        self.x = [x, self.x[0]];
        self.y = [y, self.y[0]];
        y + self.offset
    }
}

/// The sensor's attitude error at the winch ([`MotionSensor::attitude_error_deg`]):
///
/// ```text
/// δ(j+1) = a δ(j) + σ √(1 − a²) n(j),   a = e^{−Δt/τ},  n ~ N(0, 1) (Box–Muller),  δ(0) ~ N(0, σ²)
/// e(j) = Δx δθ(j) + Δy δφ(j)
/// ```
struct AttitudeError {
    rng: rand::rngs::ChaCha8Rng,
    a: f64,
    sigma_rad: f64,
    arm: [f64; 2],
    /// δθ, δφ [rad]
    angles: [f64; 2],
}

impl AttitudeError {
    fn new(sensor: &MotionSensor, dt_s: f64) -> Self {
        use rand::SeedableRng;
        let sigma_rad = sensor.attitude_error_deg.to_radians();
        let mut e = Self {
            rng: rand::rngs::ChaCha8Rng::seed_from_u64(sensor.attitude_seed),
            a: (-dt_s / ATTITUDE_ERROR_TIME_S).exp(),
            sigma_rad,
            arm: sensor.lever_arm_m,
            angles: [0.0; 2],
        };
        e.angles = [e.normal() * sigma_rad, e.normal() * sigma_rad];
        e
    }

    /// A standard normal sample (Box–Muller).
    fn normal(&mut self) -> f64 {
        use rand::RngExt;
        let u1: f64 = 1.0 - self.rng.random::<f64>(); // in (0, 1]
        let u2: f64 = self.rng.random::<f64>();
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }

    /// The heave error now [m], then one sample on.
    fn next_m(&mut self) -> f64 {
        if self.sigma_rad == 0.0 {
            return 0.0;
        }
        let e = self.arm[0] * self.angles[0] + self.arm[1] * self.angles[1];
        let drive = self.sigma_rad * (1.0 - self.a * self.a).sqrt();
        for i in 0..2 {
            self.angles[i] = self.a * self.angles[i] + drive * self.normal();
        }
        e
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

    /// The filter's response to sines: the corner's −3 dB and 90° lead, and a 25 s period 10° early
    /// on a 200 s corner (the discretisation at 200 Hz changes neither by a visible amount).
    #[test]
    fn the_heave_filter_is_a_second_order_butterworth_high_pass() {
        for (period_s, corner_s, gain, lead_deg) in [
            (200.0, 200.0, 0.5f64.sqrt(), 90.0),
            (25.0, 200.0, 0.99985, 10.18),
        ] {
            let fs = 200.0;
            let w = std::f64::consts::TAU / period_s;
            let mut f = HeaveFilter::new(corner_s, fs, 0.0);
            let n = (20.0 * period_s * fs) as usize;
            // correlate the last period with sin and cos to read the output's amplitude and phase
            let (mut s, mut c) = (0.0, 0.0);
            let last = (period_s * fs) as usize;
            for j in 0..n {
                let t = j as f64 / fs;
                let y = f.step((w * t).sin());
                if j >= n - last {
                    s += y * (w * t).sin();
                    c += y * (w * t).cos();
                }
            }
            let (s, c) = (2.0 * s / last as f64, 2.0 * c / last as f64);
            assert!(
                (s.hypot(c) - gain).abs() < 2e-3,
                "{period_s}: {}",
                s.hypot(c)
            );
            assert!(
                (c.atan2(s).to_degrees() - lead_deg).abs() < 0.2,
                "{period_s}: {}",
                c.atan2(s).to_degrees()
            );
        }
    }

    /// The realistic profile fills the fields left at their defaults, and keeps the given ones.
    #[test]
    fn the_realistic_profile_fills_what_is_not_given() {
        let r = MotionSensor {
            profile: Some(SensorProfile::Realistic),
            resolution_m: Some(0.001),
            ..Default::default()
        }
        .resolved();
        assert_eq!(r.resolution_m, Some(0.001));
        assert_eq!(r.rate_hz, Some(REALISTIC_RATE_HZ));
        assert_eq!(r.latency_s, REALISTIC_LATENCY_S);
        assert_eq!(r.heave_filter_period_s, Some(REALISTIC_FILTER_PERIOD_S));
        assert_eq!(r.resolved(), r);
    }

    /// The attitude error times the lever arm: std Δx σ (σ in rad) about zero, correlated over
    /// its 30 s, the same for the same seed and another for another.
    #[test]
    fn the_attitude_error_shows_through_the_lever_arm() {
        let sensor = |seed| MotionSensor {
            lever_arm_m: [20.0, 0.0],
            attitude_error_deg: 0.05,
            attitude_seed: seed,
            ..Default::default()
        };
        let run = |seed| {
            let mut e = AttitudeError::new(&sensor(seed), 0.05);
            (0..400_000).map(|_| e.next_m()).collect::<Vec<f64>>()
        };
        let e = run(1);
        let mean = e.iter().sum::<f64>() / e.len() as f64;
        let std = (e.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / e.len() as f64).sqrt();
        let expected = 20.0 * 0.05f64.to_radians();
        assert!((std / expected - 1.0).abs() < 0.1, "{std} vs {expected}");
        assert!(mean.abs() < 0.2 * expected, "{mean}");
        let lag1 = e.windows(2).map(|w| w[0] * w[1]).sum::<f64>() / (e.len() as f64 * std * std);
        assert!(lag1 > 0.99, "{lag1}");
        assert_eq!(run(1)[..10], e[..10]);
        assert_ne!(run(2)[..10], e[..10]);
        // through the sensor: the error is what the controller reads less the truth
        let s = sensor(1).sense(&sine(), 0.05, 4000).unwrap();
        let (seen, truth) = (set_points(&s.drive), set_points(s.truth.as_ref().unwrap()));
        let first = (seen[0] - truth[0]) * M_PER_REV;
        assert!((first - run(1)[0]).abs() < 1e-12);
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
            (
                MotionSensor {
                    heave_filter_period_s: Some(1.0),
                    ..Default::default()
                },
                "motion.heave_filter_period_s",
            ),
            (
                MotionSensor {
                    attitude_error_deg: 2.0,
                    ..Default::default()
                },
                "motion.attitude_error_deg",
            ),
        ] {
            let e = m.sense(&sine(), 0.05, 10).err().unwrap().to_string();
            assert!(e.contains(field), "{e}");
        }
    }
}
