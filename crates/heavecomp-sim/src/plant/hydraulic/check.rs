//! Parameter validation shared by the hydraulic components: every error names its field.

use heavecomp_core::error::ConfigError;

pub use heavecomp_core::error::check_range as check;

/// `v > 0` and finite.
pub fn positive(field: &'static str, v: f64) -> Result<(), ConfigError> {
    check(field, v, v > 0.0, "> 0")
}

/// `v ≥ 0` and finite.
pub fn non_negative(field: &'static str, v: f64) -> Result<(), ConfigError> {
    check(field, v, v >= 0.0, ">= 0")
}
