//! The emergency stop in the simulator (a scenario's `emergency_stop`): while it is pressed the
//! plant cuts its valve to neutral (and brakes: with the counter-balance valve the load is held as
//! a brake would), and the control loop does not run; after the release it waits the runtime's
//! clean time before control, then starts its controller afresh, as `heavecomp-rt`'s fail-safe
//! does (`heavecomp_rt::failsafe`: hold `emergency_stop`, then `resume_after_s`).
//!
//! ```text
//! held(t) = ∃ window [a, b]:  a ≤ t < b + resume_after_s
//! ```

use heavecomp_core::ConfigError;
use serde::{Deserialize, Serialize};

/// The emergency stop's presses (a scenario's `emergency_stop`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EmergencyStop {
    /// `[pressed_s, released_s]` windows, each after the one before.
    pub pressed_s: Vec<[f64; 2]>,
    /// The clean wait after a release before control [s], in [0, 60]. Default 0.5, the runtime's
    /// `failsafe.resume_after_s`.
    #[serde(default = "default_resume")]
    pub resume_after_s: f64,
}

fn default_resume() -> f64 {
    0.5
}

impl EmergencyStop {
    /// Checks the windows and the wait (fields `emergency_stop.*`).
    pub fn validate(&self) -> Result<(), ConfigError> {
        heavecomp_core::error::check_range(
            "emergency_stop.resume_after_s",
            self.resume_after_s,
            (0.0..=60.0).contains(&self.resume_after_s),
            "in [0, 60] s",
        )?;
        let mut end = f64::NEG_INFINITY;
        for (i, &[a, b]) in self.pressed_s.iter().enumerate() {
            if !(a.is_finite() && b.is_finite() && a >= 0.0 && b > a && a > end) {
                return Err(ConfigError::Inconsistent {
                    field: "emergency_stop.pressed_s",
                    reason: format!(
                        "window {i} [{a}, {b}] s must start at or after 0, after the one before, and end after it starts"
                    ),
                });
            }
            end = b;
        }
        Ok(())
    }

    /// Whether the winch is held at `t_s` (module docs).
    pub fn holds(&self, t_s: f64) -> bool {
        self.pressed_s
            .iter()
            .any(|&[a, b]| t_s >= a - 1e-9 && t_s < b + self.resume_after_s - 1e-9)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn it_holds_from_the_press_to_the_clean_wait_after_the_release() {
        let e = EmergencyStop {
            pressed_s: vec![[5.0, 6.0], [10.0, 10.5]],
            resume_after_s: 0.5,
        };
        e.validate().unwrap();
        assert!(!e.holds(4.95) && e.holds(5.0) && e.holds(6.45) && !e.holds(6.5));
        assert!(e.holds(10.9) && !e.holds(11.0));
        for bad in [
            vec![[2.0, 1.0]],
            vec![[1.0, 3.0], [2.0, 4.0]],
            vec![[f64::NAN, 1.0]],
        ] {
            let e = EmergencyStop {
                pressed_s: bad,
                resume_after_s: 0.5,
            };
            assert!(e
                .validate()
                .unwrap_err()
                .to_string()
                .starts_with("emergency_stop.pressed_s"));
        }
    }
}
