//! An adaptive pair of AR predictors: a long-memory model for stationary seas and a short,
//! fast-refitting one for seas that change faster than the long model's window.
//!
//! The long model ([`ArConfig::aic`]: AIC order up to 160 on 900 s) is the better predictor of a
//! stationary sea at every horizon, but a model fitted on 15 minutes of data predicts a sea whose
//! spectrum drifts within minutes (a change of course or speed, the chirp of Test Case C) badly,
//! and its ill-conditioned coefficients can turn a small mismatch into a diverging forecast. The
//! short model (order 20 at 4 Hz on the last 60 s, refitted every 5 s) follows such drift.
//!
//! Both run on every sample. Each one's realised error at anchor horizons H ∈ {0.25, 0.5, 1, 2,
//! 5} s is tracked as an exponentially weighted mean square over `forget_s` (the prediction made
//! at t − H for t, against the sample at t). Per anchor a switch with hysteresis picks the model:
//! the short one takes over when the long one's error is above `switch_ratio` × the short one's,
//! and hands back when it falls below it. Horizons between anchors blend the two neighbouring
//! anchors' choices linearly; beyond the last anchor its choice holds. On the real records of
//! docs/prediction.md the long model is never out-scored by that ratio, so the pair predicts as
//! the long model there. Update and prediction are allocation-free.

use super::ar::{ArConfig, ArPredictor};
use super::ring::Ring;
use super::{PredictStatus, Predictor};
use crate::error::{positive, ConfigError};
use alloc::vec;
use alloc::vec::Vec;
use serde::{Deserialize, Serialize};

/// The anchor horizons [s] at which the two models are scored.
pub const ANCHORS_S: [f64; 5] = [0.25, 0.5, 1.0, 2.0, 5.0];
const N_ANCHORS: usize = ANCHORS_S.len();

/// Configuration of the adaptive pair.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AdaptiveConfig {
    /// The long-memory model. Default [`ArConfig::aic`].
    pub long: ArConfig,
    /// The short, fast-refitting model. Default order 20 at 4 Hz on 60 s, refitted every 5 s.
    pub short: ArConfig,
    /// Time constant of the realised-error averages [s], > 0. Default 30 (assumed: long enough to
    /// average several wave periods, short enough to react within a minute).
    pub forget_s: f64,
    /// Error ratio (mean square, long / short) above which the short model takes over, ≥ 1.
    /// Default 2.
    pub switch_ratio: f64,
}

impl Default for AdaptiveConfig {
    fn default() -> Self {
        Self {
            long: ArConfig::aic(),
            short: ArConfig {
                order: 20,
                fit_window_s: 60.0,
                refit_s: 5.0,
                ..ArConfig::default()
            },
            forget_s: 30.0,
            switch_ratio: 2.0,
        }
    }
}

impl AdaptiveConfig {
    /// Both models at sample rate `rate_hz` [Hz] ([`ArConfig::with_rate`]).
    pub fn with_rate(mut self, rate_hz: f64) -> Self {
        self.long = self.long.with_rate(rate_hz);
        self.short = self.short.with_rate(rate_hz);
        self
    }

    /// The longest horizon both models fill [s].
    pub fn max_horizon_s(&self) -> f64 {
        self.long.max_horizon_s.min(self.short.max_horizon_s)
    }

    fn validate(&self) -> Result<(), ConfigError> {
        positive("predict.forget_s", self.forget_s)?;
        if !(self.switch_ratio >= 1.0 && self.switch_ratio.is_finite()) {
            return Err(ConfigError::OutOfRange {
                field: "predict.switch_ratio",
                value: self.switch_ratio,
                bound: "≥ 1",
            });
        }
        let last = ANCHORS_S[N_ANCHORS - 1];
        if self.max_horizon_s() < last {
            return Err(ConfigError::OutOfRange {
                field: "predict.max_horizon_s",
                value: self.max_horizon_s(),
                bound: ">= 5 s (the longest horizon the two models are scored at)",
            });
        }
        if self.long.rate_hz != self.short.rate_hz {
            return Err(ConfigError::Inconsistent {
                field: "predict.short.rate_hz",
                reason: alloc::format!(
                    "{} Hz differs from the long model's {} Hz",
                    self.short.rate_hz,
                    self.long.rate_hz
                ),
            });
        }
        Ok(())
    }
}

/// One model with its realised-error bookkeeping.
#[derive(Debug, Clone)]
struct Member {
    model: ArPredictor,
    /// this update's forecast (valid when `ready`), up to the longest anchor
    forecast: Vec<f64>,
    ready: bool,
    /// per anchor: the forecasts made for the next H samples (the oldest is for now)
    pending: Vec<Ring>,
    mse: [f64; N_ANCHORS],
}

impl Member {
    fn new(cfg: ArConfig, anchors: &[usize; N_ANCHORS]) -> Result<Self, ConfigError> {
        Ok(Self {
            model: ArPredictor::new(cfg)?,
            forecast: vec![0.0; anchors[N_ANCHORS - 1]],
            ready: false,
            pending: anchors.iter().map(|&h| Ring::new(h)).collect(),
            mse: [f64::NAN; N_ANCHORS],
        })
    }

    /// Feeds a sample, scores the forecasts that targeted it, and forecasts anew.
    fn update(&mut self, h_m: f64, anchors: &[usize; N_ANCHORS], alpha: f64) -> PredictStatus {
        let status = self.model.update(h_m);
        self.ready = self.model.predict(&mut self.forecast);
        for (j, ring) in self.pending.iter_mut().enumerate() {
            let made = if self.ready {
                self.forecast[anchors[j] - 1]
            } else {
                f64::NAN
            };
            // once the ring is full, the forecast it evicts is the one made H samples ago for now
            if let Some(e) = ring.push(made).map(|p| p - h_m) {
                if e.is_finite() {
                    let e2 = e * e;
                    self.mse[j] = if self.mse[j].is_nan() {
                        e2
                    } else {
                        self.mse[j] + alpha * (e2 - self.mse[j])
                    };
                }
            }
        }
        status
    }

    fn reset(&mut self) {
        self.model.reset();
        self.ready = false;
        self.pending.iter_mut().for_each(Ring::clear);
        self.mse = [f64::NAN; N_ANCHORS];
    }
}

/// The adaptive pair.
#[derive(Debug, Clone)]
pub struct AdaptivePredictor {
    cfg: AdaptiveConfig,
    anchors: [usize; N_ANCHORS],
    alpha: f64,
    long: Member,
    short: Member,
    /// per anchor: the short model is in charge
    use_short: [bool; N_ANCHORS],
    horizon_max: usize,
}

impl AdaptivePredictor {
    /// Validates `cfg` and allocates every buffer.
    pub fn new(cfg: AdaptiveConfig) -> Result<Self, ConfigError> {
        cfg.validate()?;
        let rate = cfg.long.rate_hz;
        let anchors = ANCHORS_S.map(|h| (libm::round(h * rate) as usize).max(1));
        Ok(Self {
            cfg,
            anchors,
            alpha: (1.0 / (cfg.forget_s * rate)).min(1.0),
            long: Member::new(cfg.long, &anchors)?,
            short: Member::new(cfg.short, &anchors)?,
            use_short: [false; N_ANCHORS],
            horizon_max: libm::ceil(cfg.max_horizon_s() * rate) as usize,
        })
    }

    /// Per anchor horizon ([`ANCHORS_S`]): whether the short model is in charge.
    pub fn short_in_charge(&self) -> [bool; N_ANCHORS] {
        self.use_short
    }

    /// Per anchor horizon: the realised mean-square errors [m²] of the (long, short) models (NaN
    /// until scored).
    pub fn realised_mse(&self) -> ([f64; N_ANCHORS], [f64; N_ANCHORS]) {
        (self.long.mse, self.short.mse)
    }

    /// The hysteresis switch per anchor, on the realised mean-square errors.
    fn switch(&mut self) {
        for j in 0..N_ANCHORS {
            let (l, s) = (self.long.mse[j], self.short.mse[j]);
            if l.is_nan() || s.is_nan() {
                continue;
            }
            self.use_short[j] = if self.use_short[j] {
                l > s
            } else {
                l > self.cfg.switch_ratio * s
            };
        }
    }

    /// Weight of the short model at horizon `i` samples (1-based): the anchors' choices,
    /// interpolated linearly between anchors.
    fn short_weight(&self, i: usize) -> f64 {
        let w = |j: usize| if self.use_short[j] { 1.0 } else { 0.0 };
        let a = &self.anchors;
        if i <= a[0] {
            return w(0);
        }
        for j in 1..N_ANCHORS {
            if i <= a[j] {
                let x = (i - a[j - 1]) as f64 / (a[j] - a[j - 1]) as f64;
                return w(j - 1) + x * (w(j) - w(j - 1));
            }
        }
        w(N_ANCHORS - 1)
    }
}

impl Predictor for AdaptivePredictor {
    fn update(&mut self, h_m: f64) -> PredictStatus {
        let long = self.long.update(h_m, &self.anchors, self.alpha);
        let short = self.short.update(h_m, &self.anchors, self.alpha);
        self.switch();
        match (long, short) {
            (PredictStatus::WarmingUp, s) => s,
            (l, _) => l,
        }
    }

    fn predict(&mut self, out: &mut [f64]) -> bool {
        let len = out.len().min(self.horizon_max);
        let n_cached = self.anchors[N_ANCHORS - 1];
        let (long_ok, short_ok) = (self.long.ready, self.short.ready);
        if !long_ok && !short_ok {
            return false;
        }
        if len > n_cached {
            // beyond the cached forecasts: the models forecast the full length into `out` in turn
            let beyond = self.short_weight(len);
            let m = if (beyond > 0.5 && short_ok) || !long_ok {
                &mut self.short.model
            } else {
                &mut self.long.model
            };
            m.predict(&mut out[..len]);
        }
        for (k, o) in out[..len.min(n_cached)].iter_mut().enumerate() {
            let ws = match (long_ok, short_ok) {
                (true, true) => self.short_weight(k + 1),
                (true, false) => 0.0,
                _ => 1.0,
            };
            let (l, s) = (self.long.forecast[k], self.short.forecast[k]);
            *o = l + ws * (s - l);
        }
        true
    }

    fn reset(&mut self) {
        self.long.reset();
        self.short.reset();
        self.use_short = [false; N_ANCHORS];
    }

    fn dt_s(&self) -> f64 {
        self.long.model.dt_s()
    }
}
