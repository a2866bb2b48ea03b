//! Columnar time series of a run, one row per controller sample.

use serde::{Deserialize, Serialize};

/// One row per controller sample k (time k·ts). Open-loop runs have NaN reference, error and
/// model volts.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Trace {
    /// Time [s].
    pub time_s: Vec<f64>,
    /// Set-point r(k) [rev].
    pub reference_rev: Vec<f64>,
    /// Measured (encoder) motor position [rev].
    pub position_rev: Vec<f64>,
    /// Tracking error: position − set-point [rev] (the sign of numbers.md and the thesis's plots).
    pub error_rev: Vec<f64>,
    /// True motor velocity [rev/s].
    pub velocity_rps: Vec<f64>,
    /// Controller output [model V].
    pub model_v: Vec<f64>,
    /// Corrected valve signal at the controller rate, before dither [V].
    pub valve_v: Vec<f64>,
    /// Controller status code ([`heavecomp_core::signals::StepStatus::code`]).
    pub status: Vec<u8>,
    /// Wall time of the control step (controller + corrections) [ns].
    pub solve_ns: Vec<f64>,
    /// Line A pressure at the motor [bar gauge] (hydraulic plant; NaN otherwise).
    pub pressure_a_bar: Vec<f64>,
    /// Line B pressure at the motor [bar gauge] (hydraulic plant; NaN otherwise).
    pub pressure_b_bar: Vec<f64>,
    /// The payload's height from where it started, in the earth's frame [m] (elastic-cable load;
    /// NaN otherwise): what heave compensation should hold at zero.
    pub payload_m: Vec<f64>,
    /// Cable tension [N] (elastic-cable load; NaN otherwise).
    pub tension_n: Vec<f64>,
}

impl Trace {
    /// An empty trace with room for `n` rows.
    pub fn with_capacity(n: usize) -> Self {
        let v = || Vec::with_capacity(n);
        Self {
            time_s: v(),
            reference_rev: v(),
            position_rev: v(),
            error_rev: v(),
            velocity_rps: v(),
            model_v: v(),
            valve_v: v(),
            status: Vec::with_capacity(n),
            solve_ns: v(),
            pressure_a_bar: v(),
            pressure_b_bar: v(),
            payload_m: v(),
            tension_n: v(),
        }
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.time_s.len()
    }

    /// Whether the trace is empty.
    pub fn is_empty(&self) -> bool {
        self.time_s.is_empty()
    }
}
