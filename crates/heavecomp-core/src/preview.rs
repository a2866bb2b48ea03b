//! The set-point preview the controller sees at each sample (thesis §4.1: the MPC previews the
//! reference over its horizon; Table 4.2's "optimal" and "heave" columns).
//!
//! The same object serves the offline runner (which knows the future) and the real-time runtime
//! (which knows only the present and predicts the rest).

use crate::error::ConfigError;
use crate::predict::{AnyPredictor, PredictStatus, Predictor, PredictorSpec};
use crate::units::M_PER_REV;
use alloc::format;
use alloc::vec;
use alloc::vec::Vec;
use serde::{Deserialize, Serialize};

/// What the controller is told about the future set-point (`"exact"`, `"hold"`, or
/// `{"predicted": "ar"}` / `{"predicted": {"kind": "ar", "order": 40}}`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PreviewMode {
    /// The exact future reference (the thesis's "optimal" preview, Table 4.2).
    #[default]
    Exact,
    /// No preview: the current set-point held over the horizon.
    Hold,
    /// A heave predictor fed with the set-point as it arrives (the thesis's "heave" preview,
    /// Table 4.2; §4.2). It runs at the controller rate; until it is ready the preview holds.
    Predicted(PredictorSpec),
}

/// Produces r(k), r(k+1) … r(k+len−1) for the controller.
#[allow(clippy::large_enum_variant)] // one per run
pub enum Previewer {
    /// The exact future (offline only).
    Exact,
    /// No preview: the current set-point.
    Hold,
    /// A heave predictor fed with the set-point as it arrives.
    Predicted {
        /// The predictor (in metres of heave).
        predictor: AnyPredictor,
        /// r(k) and the predictions r̂(k+1) …, `len + ⌈max_lead⌉ + 1` samples.
        buf: Vec<f64>,
        /// The window shifted a fraction of a sample ahead, `len` samples.
        out: Vec<f64>,
        /// Samples the window reads.
        len: usize,
        /// The largest lead [samples] a window may be shifted ahead by.
        max_lead: f64,
        /// The predictor's state after the last sample.
        status: PredictStatus,
    },
}

impl Previewer {
    /// A previewer for a controller sampled every `ts` [s] that reads `len` samples, whose
    /// predicted window may be shifted up to `max_lead` samples ahead ([`Self::window_ahead`]: the
    /// runtime's latency compensation; 0 offline).
    pub fn new(
        mode: &PreviewMode,
        ts: f64,
        len: usize,
        max_lead: f64,
    ) -> Result<Self, ConfigError> {
        Ok(match mode {
            PreviewMode::Exact => Previewer::Exact,
            PreviewMode::Hold => Previewer::Hold,
            PreviewMode::Predicted(spec) => {
                let cfg = spec.resolve()?.with_rate(1.0 / ts);
                let max_lead = if max_lead.is_finite() {
                    max_lead.max(0.0)
                } else {
                    0.0
                };
                // r(k) and the predictions up to the last sample a shifted window interpolates
                let n = len + libm::ceil(max_lead) as usize + usize::from(max_lead > 0.0);
                let ahead = (n - 1) as f64 * ts;
                if ahead > cfg.max_horizon_s() + 1e-9 {
                    return Err(ConfigError::Inconsistent {
                        field: "preview",
                        reason: format!(
                            "the controller previews {ahead} s ahead but the predictor's max_horizon_s is {} s",
                            cfg.max_horizon_s()
                        ),
                    });
                }
                Previewer::Predicted {
                    predictor: AnyPredictor::new(&cfg)?,
                    buf: vec![0.0; n],
                    out: vec![0.0; len],
                    len,
                    max_lead,
                    status: PredictStatus::WarmingUp,
                }
            }
        })
    }

    /// The window, given `upcoming` = r(k), r(k+1) … as far as the caller knows them (offline:
    /// at least the controller's horizon for `Exact`; online: r(k) alone). Until a predictor is
    /// ready it holds r(k). Allocation-free.
    pub fn window<'a>(&'a mut self, upcoming: &'a [f64]) -> &'a [f64] {
        self.window_ahead(upcoming, 0.0)
    }

    /// The predicted window shifted `lead` samples ahead (clamped to [0, `max_lead`]): the
    /// set-point r(k) is a sample `lead` periods old, and the window is r̂(k + lead + i), linearly
    /// interpolated between the predicted samples for a fractional lead,
    ///
    /// ```text
    /// w(i) = (1 − f) r̂(k + l + i) + f r̂(k + l + i + 1),   lead = l + f, 0 ≤ f < 1,
    /// ```
    ///
    /// with r̂(k) = r(k). `Exact` and `Hold` are not shifted. Allocation-free.
    pub fn window_ahead<'a>(&'a mut self, upcoming: &'a [f64], lead: f64) -> &'a [f64] {
        match self {
            Previewer::Exact => upcoming,
            Previewer::Hold => &upcoming[..1],
            Previewer::Predicted {
                predictor,
                buf,
                out,
                len,
                max_lead,
                status,
            } => {
                // the predictor works in metres of heave; the set-point is in motor revolutions
                *status = predictor.update(upcoming[0] * M_PER_REV);
                buf[0] = upcoming[0];
                if !predictor.predict(&mut buf[1..]) {
                    return &upcoming[..1];
                }
                for v in &mut buf[1..] {
                    *v /= M_PER_REV;
                }
                let lead = if lead.is_nan() {
                    0.0
                } else {
                    lead.clamp(0.0, *max_lead)
                };
                let l = libm::floor(lead) as usize;
                let f = lead - l as f64;
                if f == 0.0 {
                    return &buf[l..l + *len];
                }
                for (i, o) in out.iter_mut().enumerate() {
                    *o = (1.0 - f) * buf[l + i] + f * buf[l + i + 1];
                }
                out
            }
        }
    }

    /// Forgets the history (after a dropout).
    pub fn reset(&mut self) {
        if let Previewer::Predicted {
            predictor, status, ..
        } = self
        {
            predictor.reset();
            *status = PredictStatus::WarmingUp;
        }
    }

    /// The predictor's state after the last sample; `None` without a predictor.
    pub fn status(&self) -> Option<PredictStatus> {
        match self {
            Previewer::Predicted { status, .. } => Some(*status),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An AR previewer at 20 Hz fed 20 s of a 0.1 Hz, 1 rev sine (ready after 5 s), and the sine.
    fn fed(max_lead: f64) -> (Previewer, impl Fn(f64) -> f64) {
        let spec: PredictorSpec = serde_json::from_str(
            r#"{"kind": "ar", "order": 4, "fit_window_s": 4.0, "refit_s": 0.5, "max_horizon_s": 1.0}"#,
        )
        .unwrap();
        let mut p = Previewer::new(&PreviewMode::Predicted(spec), 0.05, 6, max_lead).unwrap();
        let r = |k: f64| (std::f64::consts::TAU * 0.1 * k * 0.05).sin();
        for k in 0..400 {
            p.window(&[r(k as f64)]);
        }
        (p, r)
    }

    #[test]
    fn a_window_ahead_is_the_prediction_that_much_later() {
        let (mut p, r) = fed(2.0);
        assert_eq!(p.status(), Some(PredictStatus::Ready));
        // each call feeds the next sample, r(k)
        for (j, lead) in [0.0, 0.5, 1.0, 1.25, 9.0, f64::NAN].into_iter().enumerate() {
            let k = 400.0 + j as f64;
            let w = p.window_ahead(&[r(k)], lead).to_vec();
            assert_eq!(w.len(), 6);
            // clamped to the lead it was built for, and NaN is no lead
            let shift = if lead.is_nan() { 0.0 } else { lead.min(2.0) };
            for (i, v) in w.iter().enumerate() {
                let exact = r(k + shift + i as f64);
                // an AR(4) on a pure sine, and the linear interpolation's sag of a 0.1 Hz sine
                assert!(
                    (v - exact).abs() < 2e-3,
                    "lead {lead}, i {i}: {v} vs {exact}"
                );
            }
            assert_eq!(w[0] == r(k), shift == 0.0, "lead {lead}");
        }
    }

    #[test]
    fn no_lead_is_the_unshifted_window() {
        let (mut a, r) = fed(0.0);
        let (mut b, _) = fed(1.5);
        assert_eq!(a.window(&[r(400.0)]), b.window_ahead(&[r(400.0)], 0.0));
    }
}
