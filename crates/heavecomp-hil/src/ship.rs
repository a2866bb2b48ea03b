//! The ship's heave for the HIL plant: the winch moves with it, an MRU reports it to the runtime,
//! a payload on an elastic cable feels its acceleration, and, knowing the true heave, the HIL plant
//! scores what the runtime achieved.
//!
//! The heave is a scenario's `reference` (a sine, a thesis case, a sea state, a heave record),
//! sampled at the MRU rate 1/T: sample j is sent at plant time j T as a TSS1 or `$PSXN,23` datagram
//! (with their 1 cm resolution, as a real sensor's). The winch's vertical position is the true
//! heave z(j) = M (r(j) − r(0)), M = π · 0.4064 m per revolution (thesis §4.4.2), and its
//! acceleration, set at every plant step as in the offline runner, is the central difference at
//! the samples, interpolated between them ([`heavecomp_sim::winch`]).
//!
//! A noisy thesis case sends the noisy heave, while the winch moves with the noise-free one and the
//! scores are taken against it, as the offline `true_metrics`.

use heavecomp_core::units::M_PER_REV;
use heavecomp_rt::config::{address, MotionFormat};
use heavecomp_rt::replay::{encode, Sample};
use heavecomp_rt::runtime::RtError;
use heavecomp_rt::stats::RunningStd;
use heavecomp_sim::plant::Support;
use heavecomp_sim::reference::{Drive, ReferenceConfig};
use heavecomp_sim::winch;
use serde::{Deserialize, Serialize};

/// The ship's heave (a HIL configuration's `[heave]` table).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HeaveConfig {
    /// The winch's vertical motion, as a scenario's `reference` (closed-loop kinds only).
    pub reference: ReferenceConfig,
    /// Where the MRU datagrams go: the runtime's `motion.bind`. Default 127.0.0.1:5600.
    #[serde(default = "default_send_to")]
    pub send_to: String,
    /// MRU message format. Default TSS1.
    #[serde(default = "default_format")]
    pub format: MotionFormat,
    /// MRU message rate [Hz], in [1, 1000]. Default 20.
    #[serde(default = "default_rate")]
    pub rate_hz: f64,
    /// Score the runtime from this time [s], ≥ 0 (after the predictor's warm-up). Default: the
    /// start of a thesis case's scored span (120 s), else 0.
    #[serde(default)]
    pub score_from_s: Option<f64>,
    /// Score it up to this time [s]. Default: the end of a thesis case's scored span (240 s), else
    /// the end of the run.
    #[serde(default)]
    pub score_to_s: Option<f64>,
}

fn default_send_to() -> String {
    "127.0.0.1:5600".into()
}
fn default_format() -> MotionFormat {
    MotionFormat::Tss1
}
fn default_rate() -> f64 {
    20.0
}

/// What the runtime achieved, scored against the true heave over [`score_from_s`, `score_to_s`].
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct HeaveSummary {
    /// MRU datagrams sent.
    pub sent: u64,
    /// Samples scored.
    pub scored: u64,
    /// Drum tracking error std against the true heave's set-point [rev].
    pub error_std_rev: f64,
    /// On an elastic cable: the payload's motion std in the earth's frame [rev of drum].
    pub payload_std_rev: Option<f64>,
    /// On an elastic cable: the cable tension's std (the dynamic load) [N].
    pub tension_std_n: Option<f64>,
}

/// The heave of a HIL run, sampled for its whole duration.
pub struct ShipMotion {
    /// What the MRU reports [rev through the drum].
    sensor_rev: Vec<f64>,
    /// What the winch does [rev through the drum], two samples more (for the central differences).
    true_rev: Vec<f64>,
    ts: f64,
    score_from_s: f64,
    score_to_s: f64,
    format: MotionFormat,
    datagram: Vec<u8>,
    next: usize,
    /// Datagrams sent.
    sent: u64,
    error: RunningStd,
    payload: RunningStd,
    tension: RunningStd,
}

fn closed_loop(r: &ReferenceConfig, ts: f64, n: usize) -> Result<Vec<f64>, RtError> {
    match r.build(ts, n) {
        Ok(Drive::SetPoint(v)) => Ok(v),
        Ok(Drive::Valve(_)) => Err(RtError::Control(format!(
            "heave.reference: a {} is a valve-signal profile, not a heave",
            r.name()
        ))),
        Err(e) => Err(RtError::Control(format!("heave.{e}"))),
    }
}

impl ShipMotion {
    /// Samples the heave over `duration_s`.
    pub fn new(cfg: &HeaveConfig, duration_s: f64) -> Result<Self, RtError> {
        if !(1.0..=1000.0).contains(&cfg.rate_hz) {
            return Err(RtError::Control(format!(
                "heave.rate_hz = {} is out of range: must be in [1, 1000] Hz",
                cfg.rate_hz
            )));
        }
        let window = cfg.reference.natural_score_window_s();
        let score_from_s = cfg.score_from_s.or(window.map(|w| w.0)).unwrap_or(0.0);
        let score_to_s = cfg
            .score_to_s
            .or(window.map(|w| w.1))
            .unwrap_or(f64::INFINITY);
        if !(score_from_s.is_finite() && score_from_s >= 0.0 && score_to_s > score_from_s) {
            return Err(RtError::Control(format!(
                "heave.score_from_s = {score_from_s}, score_to_s = {score_to_s}: the scored span must \
                 start at >= 0 s and end after it starts"
            )));
        }
        let ts = 1.0 / cfg.rate_hz;
        let n = (duration_s / ts).ceil() as usize + 1;
        let sensor_rev = closed_loop(&cfg.reference, ts, n)?;
        let truth = cfg.reference.noise_free();
        let true_rev = closed_loop(truth.as_ref().unwrap_or(&cfg.reference), ts, n + 2)?;
        address("heave.send_to", &cfg.send_to)?;
        Ok(Self {
            sensor_rev,
            true_rev,
            ts,
            score_from_s,
            score_to_s,
            format: cfg.format,
            datagram: Vec::with_capacity(64),
            next: 0,
            sent: 0,
            error: RunningStd::default(),
            payload: RunningStd::default(),
            tension: RunningStd::default(),
        })
    }

    /// The sample due at plant time `t_s` (at most one per call: the plant steps faster than the
    /// MRU), or `None`.
    pub fn due(&mut self, t_s: f64, dt_s: f64) -> Option<usize> {
        let j = self.next;
        (j < self.sensor_rev.len() && j as f64 * self.ts <= t_s + 0.5 * dt_s).then(|| {
            self.next += 1;
            j
        })
    }

    /// Sample j as an MRU datagram (counted as sent).
    pub fn datagram(&mut self, j: usize) -> &[u8] {
        let s = Sample {
            t_s: j as f64 * self.ts,
            heave_m: self.sensor_rev[j] * M_PER_REV,
            roll_deg: 0.0,
            pitch_deg: 0.0,
        };
        encode(&s, self.format, &mut self.datagram);
        self.sent += 1;
        &self.datagram
    }

    /// The winch's motion at plant time `t_s` (module docs): what the payload feels.
    pub fn support(&self, t_s: f64) -> Support {
        let s = (t_s / self.ts).max(0.0);
        let k = s.floor();
        winch::support(&self.true_rev, self.ts, k as usize, s - k)
    }

    /// The winch's height at sample j from where it started [m].
    pub fn winch_m(&self, j: usize) -> f64 {
        (self.true_rev[j] - self.true_rev[0]) * M_PER_REV
    }

    /// Scores sample j: the drum at `position_rev`, the payload `payload_m` from rest relative to
    /// the winch and the tension `tension_n` (NaN without a cable).
    pub fn score(&mut self, j: usize, position_rev: f64, payload_m: f64, tension_n: f64) {
        let t = j as f64 * self.ts;
        if t < self.score_from_s || t > self.score_to_s {
            return;
        }
        self.error.push(position_rev - self.true_rev[j]);
        if payload_m.is_finite() {
            self.payload.push((self.winch_m(j) + payload_m) / M_PER_REV);
        }
        if tension_n.is_finite() {
            self.tension.push(tension_n);
        }
    }

    /// The scores so far.
    pub fn summary(&self) -> HeaveSummary {
        let some = |s: &RunningStd| (s.count() > 1).then(|| s.std());
        HeaveSummary {
            sent: self.sent,
            scored: self.error.count(),
            error_std_rev: self.error.std(),
            payload_std_rev: some(&self.payload),
            tension_std_n: some(&self.tension),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ship(reference: ReferenceConfig) -> Result<ShipMotion, RtError> {
        ShipMotion::new(
            &HeaveConfig {
                reference,
                send_to: "127.0.0.1:9".into(),
                format: MotionFormat::Tss1,
                rate_hz: 20.0,
                score_from_s: None,
                score_to_s: None,
            },
            10.0,
        )
    }

    #[test]
    fn a_sine_heave_has_the_sine_acceleration() {
        let (f, a) = (0.1, 1.0);
        let s = ship(ReferenceConfig::Sine {
            freq_hz: f,
            amplitude_rev: a,
            offset_rev: 0.0,
        })
        .unwrap();
        let w = std::f64::consts::TAU * f;
        for j in [5usize, 37, 150] {
            let t = j as f64 * 0.05;
            for dt in [0.0, 0.013, 0.031] {
                let exact = -w * w * a * M_PER_REV * (w * (t + dt)).sin();
                let got = s.support(t + dt).accel_mps2;
                assert!(
                    (got - exact).abs() < 2e-3 * w * w * a * M_PER_REV,
                    "{t} + {dt}: {got}"
                );
            }
            assert!((s.winch_m(j) - a * M_PER_REV * (w * t).sin()).abs() < 1e-12);
        }
        assert_eq!(s.support(0.0).accel_mps2, 0.0);
    }

    #[test]
    fn samples_fall_due_once_each_at_their_instant() {
        let mut s = ship(ReferenceConfig::default()).unwrap();
        let due: Vec<(u64, usize)> = (0..120u64)
            .filter_map(|i| s.due(i as f64 * 1e-3, 1e-3).map(|j| (i, j)))
            .collect();
        assert_eq!(due, vec![(0, 0), (50, 1), (100, 2)]);
    }

    #[test]
    fn a_valve_profile_is_not_a_heave() {
        let e = ship(ReferenceConfig::VoltageRamp {
            low_v: 3.0,
            high_v: 9.0,
            ramp_s: 60.0,
            hold_s: 0.0,
        })
        .err()
        .unwrap()
        .to_string();
        assert!(e.starts_with("heave.reference"), "{e}");
    }

    #[test]
    fn scores_are_the_standard_deviations_against_the_true_heave() {
        let mut s = ship(ReferenceConfig::Step {
            amplitude_rev: 0.0,
            at_s: 0.0,
        })
        .unwrap();
        for (j, e) in [0.1, -0.1, 0.3, -0.3].into_iter().enumerate() {
            s.score(j, e, f64::NAN, f64::NAN);
        }
        let m = s.summary();
        assert_eq!(m.scored, 4);
        assert!((m.error_std_rev - (0.2f64 / 3.0).sqrt()).abs() < 1e-12);
        assert_eq!(m.payload_std_rev, None);
    }
}
