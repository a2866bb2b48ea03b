//! Configuration errors: the only errors heavecomp-core produces, and only at construction.

use alloc::string::String;

/// A configuration value that cannot be used. Every variant names the offending field (its path in
/// the configuration, e.g. `mpc.np`) and what it must satisfy.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ConfigError {
    /// A number outside its valid range.
    #[error("{field} = {} is out of range: must be {bound}", Num(*value))]
    OutOfRange {
        /// Configuration path of the field.
        field: &'static str,
        /// The rejected value.
        value: f64,
        /// The bound in words, e.g. `> 0` or `in [1, np]`.
        bound: &'static str,
    },
    /// A number that is NaN or infinite where a finite value is required.
    #[error("{field} = {} is not finite", Num(*value))]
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

/// A number as a message shows it: as Rust prints it, but in scientific notation beyond 1e15 (so
/// 1e300 is not three hundred digits).
struct Num(f64);

impl core::fmt::Display for Num {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        if self.0.is_finite() && self.0.abs() >= 1e15 {
            write!(f, "{:e}", self.0)
        } else {
            write!(f, "{}", self.0)
        }
    }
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

/// A deserialiser's "unknown field `x`, expected one of `a`, `b`" (or "unknown variant") message with
/// the nearest expected name suggested: `… (did you mean `b`?)`. Other messages are returned as
/// they are.
pub fn with_suggestion(message: &str) -> String {
    let Some((given, expected)) = unknown_name(message) else {
        return String::from(message);
    };
    // a name that begins with what was given, else the nearest by edit distance
    // serde lists "`a`, `b`, `c`" after "expected one of", or "`a` or `b`", or "`a`"
    let nearest = expected
        .split([',', ' '])
        .filter(|e| e.starts_with('`'))
        .map(|e| e.trim_matches('`'))
        .filter(|e| !e.is_empty())
        .map(|e| (!e.starts_with(given), edit_distance(given, e), e))
        .min();
    match nearest {
        // a suggestion only for a prefix or a near miss: at most a third of the letters changed
        Some((prefix, d, e))
            if d > 0 && (!prefix || 3 * d <= given.chars().count().max(e.chars().count())) =>
        {
            alloc::format!("{message} (did you mean `{e}`?)")
        }
        _ => String::from(message),
    }
}

/// The name and the expected list of an "unknown field/variant `x`, expected one of …" message.
fn unknown_name(message: &str) -> Option<(&str, &str)> {
    let start = message
        .find("unknown field `")
        .map(|i| i + 15)
        .or_else(|| message.find("unknown variant `").map(|i| i + 17))?;
    let rest = &message[start..];
    let end = rest.find('`')?;
    let expected = rest[end..]
        .split_once("expected one of ")
        .map(|(_, e)| e)
        .or_else(|| rest[end..].split_once("expected ").map(|(_, e)| e))?;
    Some((
        &rest[..end],
        expected.split(" at line").next().unwrap_or(expected),
    ))
}

/// Levenshtein distance between two names (they are short: a few dozen letters).
fn edit_distance(a: &str, b: &str) -> usize {
    let b: alloc::vec::Vec<char> = b.chars().collect();
    let mut row: alloc::vec::Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut diag = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let next = (diag + usize::from(ca != *cb))
                .min(row[j] + 1)
                .min(row[j + 1] + 1);
            diag = row[j + 1];
            row[j + 1] = next;
        }
    }
    row[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_near_miss_gets_the_nearest_name() {
        let m = "reference: unknown field `noize`, expected one of `kind`, `case`, `noise`";
        assert!(
            with_suggestion(m).ends_with("(did you mean `noise`?)"),
            "{}",
            with_suggestion(m)
        );
        let m = "unknown variant `noisy`, expected one of `auto`, `default`, `noisy-sensor`";
        assert!(with_suggestion(m).ends_with("(did you mean `noisy-sensor`?)"));
        // far from every name: no guess
        let m = "unknown field `noize`, expected `case` or `noise`";
        assert!(with_suggestion(m).ends_with("(did you mean `noise`?)"));
        let m = "unknown field `zzzz`, expected one of `kind`, `case`";
        assert_eq!(with_suggestion(m), m);
        assert_eq!(
            with_suggestion("invalid type: string"),
            "invalid type: string"
        );
        assert_eq!(edit_distance("at", "at_s"), 2);
    }
}
