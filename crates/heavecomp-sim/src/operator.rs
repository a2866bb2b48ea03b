//! The operator's command, superposed on the heave compensation (a scenario's `operator`): a
//! pay-out speed of the line, as a joystick gives it, while the winch compensates — to lower a
//! payload towards the seabed, or to haul it in.
//!
//! ```text
//! v(t) = vᵢ for tᵢ ≤ t < tᵢ₊₁           piecewise constant [m/s of line, + pays out]; 0 before t₀
//! ℓ(k) = Σ_{j<k} v(j·ts) · ts            the commanded line [m], paid out by sample k
//! r(k) = heave(k) / (π·0.4064 m) + ℓ(k) / (π·0.4064 m)        the controller's set-point [rev]
//! preview:  r(k+i) = heave part as the preview mode gives it
//!                    + (ℓ(k) + i·v(k)·ts) / (π·0.4064 m)       the command as it is known: held
//! ```
//!
//! The winch's drum is the testbed's fixed 0.4064 m (no layers yet). The heave part is previewed
//! (exactly, held or predicted); the operator's part never is: a controller cannot know where the
//! joystick will go, so it extrapolates the command it has ([`heavecomp_core::operator`], the code
//! a runtime shares).

use heavecomp_core::operator::{CommandedLine, LineLimits};
use heavecomp_core::units::M_PER_REV;
use heavecomp_core::ConfigError;
use serde::{Deserialize, Serialize};

/// The fastest line speed an operator may command [m/s] (a fast offshore winch pays out 1–2 m/s).
pub const MAX_SPEED_MPS: f64 = 5.0;

/// The operator's pay-out command (a scenario's `operator`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OperatorCommand {
    /// `[time_s, speed_mps]` steps: from each time on, the line is paid out at that speed (negative
    /// hauls in) until the next; 0 before the first. Times increasing, speeds within ±5 m/s.
    pub pay_out_mps: Vec<[f64; 2]>,
    /// Where the operator's line must stay, with a slow-down before each end
    /// ([`heavecomp_core::operator::LineLimits`]). Default none.
    #[serde(default)]
    pub limits: Option<LineLimits>,
}

impl OperatorCommand {
    /// Checks the steps (field `operator.pay_out_mps`).
    pub fn validate(&self) -> Result<(), ConfigError> {
        let field = "operator.pay_out_mps";
        if self.pay_out_mps.is_empty() {
            return Err(ConfigError::Inconsistent {
                field,
                reason: "needs at least one [time_s, speed_mps] step".into(),
            });
        }
        for (i, [t, v]) in self.pay_out_mps.iter().copied().enumerate() {
            heavecomp_core::error::check_range(field, t, t.is_finite() && t >= 0.0, ">= 0 s")?;
            heavecomp_core::error::check_range(
                field,
                v,
                v.is_finite() && v.abs() <= MAX_SPEED_MPS,
                "within ±5 m/s",
            )?;
            if i > 0 && t <= self.pay_out_mps[i - 1][0] {
                return Err(ConfigError::Inconsistent {
                    field,
                    reason: format!("step {i} at {t} s is not after the one before it"),
                });
            }
        }
        if let Some(l) = &self.limits {
            l.validate()?;
        }
        Ok(())
    }

    /// The commanded line of this command, within its limits if it has them.
    pub fn line(&self) -> CommandedLine {
        self.limits
            .as_ref()
            .map_or_else(CommandedLine::default, |l| {
                CommandedLine::limited(l, M_PER_REV)
            })
    }

    /// The commanded speed at `t_s` [m/s].
    pub fn speed_mps(&self, t_s: f64) -> f64 {
        self.pay_out_mps
            .iter()
            .take_while(|[t, _]| *t <= t_s)
            .last()
            .map_or(0.0, |[_, v]| *v)
    }

    /// The commanded speed at the `n` controller instants `k·ts` [rev of drum per s].
    pub fn speeds_rps(&self, ts_s: f64, n: usize) -> Vec<f64> {
        (0..n)
            .map(|k| self.speed_mps(k as f64 * ts_s) / M_PER_REV)
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_speed_steps_hold_until_the_next() {
        let op = OperatorCommand {
            pay_out_mps: vec![[1.0, 0.2], [2.0, -0.1]],
            limits: None,
        };
        op.validate().unwrap();
        assert_eq!(op.speed_mps(0.5), 0.0);
        assert_eq!(op.speed_mps(1.0), 0.2);
        assert_eq!(op.speed_mps(3.0), -0.1);
        let v = op.speeds_rps(0.05, 61);
        assert_eq!(v[19], 0.0);
        assert!((v[20] * M_PER_REV - 0.2).abs() < 1e-12);
        assert!((v[60] * M_PER_REV + 0.1).abs() < 1e-12);
    }

    #[test]
    fn bad_steps_name_the_field() {
        for steps in [
            vec![],
            vec![[0.0, 9.0]],
            vec![[f64::NAN, 0.1]],
            vec![[2.0, 0.1], [1.0, 0.2]],
        ] {
            let e = OperatorCommand {
                pay_out_mps: steps,
                limits: None,
            }
            .validate()
            .unwrap_err()
            .to_string();
            assert!(e.starts_with("operator.pay_out_mps"), "{e}");
        }
    }
}
