//! Errors of the simulator: configuration (from the core, or of the scenario) and data.

use heavecomp_core::ConfigError;

/// Why a scenario cannot be run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    /// A configuration value is out of range or inconsistent (names the field and the bound).
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// Input data (a heave record) is unusable: NaN, too short, time not increasing, ...
    #[error("{field}: {reason}")]
    Data {
        /// Which data, e.g. `reference.heave_m`.
        field: &'static str,
        /// What is wrong, with the offending index or value.
        reason: String,
    },
    /// The run was stopped from outside ([`crate::runner::run_until`]) before its end.
    #[error("interrupted at t = {time_s} s")]
    Interrupted {
        /// The controller sample it stopped at [s].
        time_s: f64,
    },
}
