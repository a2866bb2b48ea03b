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

/// A trace column's values.
#[derive(Debug, Clone, PartialEq)]
pub enum Column {
    /// Numbers.
    F64(Vec<f64>),
    /// Status codes.
    U8(Vec<u8>),
}

/// The trace's columns: name, unit and what it is — the one list the bindings and the Python
/// result objects take theirs from.
pub const COLUMNS: [(&str, &str, &str); 13] = [
    ("time_s", "s", "time"),
    ("reference_rev", "rev", "set-point r(k)"),
    ("position_rev", "rev", "measured (encoder) motor position"),
    ("error_rev", "rev", "tracking error: position − set-point"),
    ("velocity_rps", "rev/s", "true motor velocity"),
    ("model_v", "V", "controller output in model volts"),
    (
        "valve_v",
        "V",
        "corrected valve signal at the controller rate, before dither",
    ),
    ("status", "", "controller status code (STATUS_NAMES)"),
    ("solve_ns", "ns", "wall time of the control step"),
    (
        "pressure_a_bar",
        "bar",
        "line A pressure at the motor (hydraulic plant; else NaN)",
    ),
    (
        "pressure_b_bar",
        "bar",
        "line B pressure at the motor (hydraulic plant; else NaN)",
    ),
    (
        "payload_m",
        "m",
        "the payload's height from its start, earth frame (elastic cable; else NaN)",
    ),
    ("tension_n", "N", "cable tension (elastic cable; else NaN)"),
];

impl Trace {
    /// The columns by name, in [`COLUMNS`]' order.
    pub fn into_columns(self) -> [(&'static str, Column); 13] {
        use Column::{F64, U8};
        let n = |i: usize| COLUMNS[i].0;
        [
            (n(0), F64(self.time_s)),
            (n(1), F64(self.reference_rev)),
            (n(2), F64(self.position_rev)),
            (n(3), F64(self.error_rev)),
            (n(4), F64(self.velocity_rps)),
            (n(5), F64(self.model_v)),
            (n(6), F64(self.valve_v)),
            (n(7), U8(self.status)),
            (n(8), F64(self.solve_ns)),
            (n(9), F64(self.pressure_a_bar)),
            (n(10), F64(self.pressure_b_bar)),
            (n(11), F64(self.payload_m)),
            (n(12), F64(self.tension_n)),
        ]
    }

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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_column_list_is_the_structs() {
        // serde names the fields as the struct does: the list must follow it
        let json = serde_json::to_value(Trace::default()).unwrap();
        let fields: Vec<&str> = json
            .as_object()
            .unwrap()
            .keys()
            .map(|k| k.as_str())
            .collect();
        let mut listed: Vec<&str> = COLUMNS.iter().map(|c| c.0).collect();
        let mut sorted = fields.clone();
        sorted.sort_unstable();
        listed.sort_unstable();
        assert_eq!(sorted, listed);
        let names: Vec<&str> = Trace::default()
            .into_columns()
            .iter()
            .map(|c| c.0)
            .collect();
        assert_eq!(names, COLUMNS.iter().map(|c| c.0).collect::<Vec<_>>());
    }
}
