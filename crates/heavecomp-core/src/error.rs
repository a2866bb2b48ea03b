//! Configuration errors: the only errors heavecomp-core produces, and only at construction.

use alloc::string::String;

/// A configuration value that cannot be used. Every variant names the offending field (its path in
/// the configuration, e.g. `mpc.np`) and what it must satisfy.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ConfigError {
    /// A number outside its valid range.
    #[error("{field} = {value} is out of range: must be {bound}")]
    OutOfRange {
        /// Configuration path of the field.
        field: &'static str,
        /// The rejected value.
        value: f64,
        /// The bound in words, e.g. `> 0` or `in [1, np]`.
        bound: &'static str,
    },
    /// A number that is NaN or infinite where a finite value is required.
    #[error("{field} = {value} is not finite")]
    NotFinite {
        /// Configuration path of the field.
        field: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// Two fields that contradict each other (a lower bound above an upper bound, ...).
    #[error("{field}: {reason}")]
    Inconsistent {
        /// Configuration path of the field (or fields).
        field: &'static str,
        /// What is wrong, in words.
        reason: String,
    },
}

/// `Ok` if `value` is finite and `ok` holds, else an out-of-range error naming `field` and
/// `bound` (the one check every configuration struct of the workspace uses).
pub fn check_range(
    field: &'static str,
    value: f64,
    ok: bool,
    bound: &'static str,
) -> Result<(), ConfigError> {
    if ok && value.is_finite() {
        Ok(())
    } else {
        Err(ConfigError::OutOfRange {
            field,
            value,
            bound,
        })
    }
}

/// Checks that `value` is finite.
pub(crate) fn finite(field: &'static str, value: f64) -> Result<f64, ConfigError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(ConfigError::NotFinite { field, value })
    }
}

/// Checks that `value` is finite and strictly positive.
pub(crate) fn positive(field: &'static str, value: f64) -> Result<f64, ConfigError> {
    finite(field, value)?;
    if value > 0.0 {
        Ok(value)
    } else {
        Err(ConfigError::OutOfRange {
            field,
            value,
            bound: "> 0",
        })
    }
}

/// Checks that `value` is finite and not negative.
pub(crate) fn non_negative(field: &'static str, value: f64) -> Result<f64, ConfigError> {
    finite(field, value)?;
    if value >= 0.0 {
        Ok(value)
    } else {
        Err(ConfigError::OutOfRange {
            field,
            value,
            bound: ">= 0",
        })
    }
}
