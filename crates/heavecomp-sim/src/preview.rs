//! The set-point preview the controller sees at each sample (thesis §4.1: the MPC previews the
//! reference over its horizon; Table 4.2's "optimal" and "heave" columns).
//!
//! The same object serves the offline runner (which knows the future) and the real-time runtime
//! (which knows only the present and predicts the rest).

use crate::error::SimError;
use crate::scenario::PreviewMode;
use heavecomp_core::predict::{AnyPredictor, PredictStatus, Predictor};
use heavecomp_core::units::M_PER_REV;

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
        /// r(k) and the predictions, `lead + len` samples.
        buf: Vec<f64>,
        /// Samples the window starts ahead of now (latency compensation).
        lead: usize,
        /// The predictor's state after the last sample.
        status: PredictStatus,
    },
}

impl Previewer {
    /// A previewer for a controller sampled every `ts` [s] that reads `len` samples; `lead`
    /// shifts a predicted window that many samples ahead (the runtime's latency compensation; 0
    /// offline).
    pub fn new(mode: &PreviewMode, ts: f64, len: usize, lead: usize) -> Result<Self, SimError> {
        Ok(match mode {
            PreviewMode::Exact => Previewer::Exact,
            PreviewMode::Hold => Previewer::Hold,
            PreviewMode::Predicted(spec) => {
                let cfg = spec.resolve()?.with_rate(1.0 / ts);
                let ahead = (len + lead - 1) as f64 * ts;
                if ahead > cfg.max_horizon_s() + 1e-9 {
                    return Err(heavecomp_core::ConfigError::Inconsistent {
                        field: "preview",
                        reason: format!(
                            "the controller previews {ahead} s ahead but the predictor's max_horizon_s is {} s",
                            cfg.max_horizon_s()
                        ),
                    }
                    .into());
                }
                Previewer::Predicted {
                    predictor: AnyPredictor::new(&cfg)?,
                    buf: vec![0.0; len + lead],
                    lead,
                    status: PredictStatus::WarmingUp,
                }
            }
        })
    }

    /// The window, given `upcoming` = r(k), r(k+1) … as far as the caller knows them (offline:
    /// at least the controller's horizon for `Exact`; online: r(k) alone). Until a predictor is
    /// ready it holds r(k). Allocation-free.
    pub fn window<'a>(&'a mut self, upcoming: &'a [f64]) -> &'a [f64] {
        match self {
            Previewer::Exact => upcoming,
            Previewer::Hold => &upcoming[..1],
            Previewer::Predicted {
                predictor,
                buf,
                lead,
                status,
            } => {
                // the predictor works in metres of heave; the set-point is in motor revolutions
                *status = predictor.update(upcoming[0] * M_PER_REV);
                buf[0] = upcoming[0];
                if predictor.predict(&mut buf[1..]) {
                    for v in &mut buf[1..] {
                        *v /= M_PER_REV;
                    }
                    &buf[*lead..]
                } else {
                    &upcoming[..1]
                }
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
