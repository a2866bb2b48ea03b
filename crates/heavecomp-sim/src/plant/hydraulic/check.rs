//! Parameter validation shared by the hydraulic components: every error names its field.

use heavecomp_core::error::ConfigError;

/// `Ok` if `v` is finite and `ok`, else an out-of-range error naming `field` and `bound`.
pub fn check(
    field: &'static str,
    v: f64,
    ok: bool,
    bound: &'static str,
) -> Result<(), ConfigError> {
    if ok && v.is_finite() {
        Ok(())
    } else {
        Err(ConfigError::OutOfRange {
            field,
            value: v,
            bound,
        })
    }
}

/// `v > 0` and finite.
pub fn positive(field: &'static str, v: f64) -> Result<(), ConfigError> {
    check(field, v, v > 0.0, "> 0")
}

/// `v ≥ 0` and finite.
pub fn non_negative(field: &'static str, v: f64) -> Result<(), ConfigError> {
    check(field, v, v >= 0.0, ">= 0")
}
