//! The thesis PID controller: eq. 4.15 in its LabVIEW form (§4.3.5).
//!
//! ```text
//! e(k)   = SP(k) − PV(k)
//! u_p(k) = Kp e(k)
//! u_i(k) = u_i(k−1) + (Kp/Ti) · (e(k) + e(k−1))/2 · ΔT        clamped to ±3 V
//! u_d(k) = −Kp (Td/ΔT) (PV(k) − PV(k−1))                       (derivative on the process variable)
//! u(k)   = u_p(k) + u_i(k) + u_d(k)
//! ```
//!
//! Gains in V/rev, Ti, Td and ΔT in **minutes** (LabVIEW's convention, kept so that the thesis's
//! values Kp = 8, Ti = 0.005 min, Td = 0.0005 min (Table 4.3) are entered as written). The output u
//! is in "model volts" and goes through the same valve corrections as the MPC's (§4.3.5).

use crate::error::{finite, non_negative, positive, ConfigError};
use crate::signals::{Observation, StepStatus};
use serde::{Deserialize, Serialize};

/// PID configuration (thesis Table 4.3 defaults).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PidConfig {
    /// Proportional gain Kp [V/rev], > 0. Default 8.
    pub kp_v_per_rev: f64,
    /// Integral time Ti [min], > 0; `None` disables the integral term (Ti = ∞). Default 0.005.
    pub ti_min: Option<f64>,
    /// Derivative time Td [min], ≥ 0. Default 0.0005.
    pub td_min: f64,
    /// Clamp on the integral term, |u_i| ≤ this [V], > 0. Default 3 (§4.3.5).
    pub integral_limit_v: f64,
    /// Sample time ΔT [s], > 0. Default 0.05 (20 Hz, §4.3).
    pub ts_s: f64,
}

impl Default for PidConfig {
    fn default() -> Self {
        Self {
            kp_v_per_rev: 8.0,
            ti_min: Some(0.005),
            td_min: 0.0005,
            integral_limit_v: 3.0,
            ts_s: 0.05,
        }
    }
}

impl PidConfig {
    /// Checks every field (paths `pid.*`).
    pub fn validate(&self) -> Result<(), ConfigError> {
        positive("pid.kp_v_per_rev", self.kp_v_per_rev)?;
        if let Some(ti) = self.ti_min {
            positive("pid.ti_min", ti)?;
        }
        non_negative("pid.td_min", self.td_min)?;
        positive("pid.integral_limit_v", self.integral_limit_v)?;
        positive("pid.ts_s", self.ts_s)?;
        finite("pid.ts_s", self.ts_s)?;
        Ok(())
    }
}

/// The PID controller state.
#[derive(Debug, Clone)]
pub struct Pid {
    cfg: PidConfig,
    dt_min: f64,
    ui: f64,
    e_prev: f64,
    pv_prev: f64,
    started: bool,
}

impl Pid {
    /// Validates `cfg` and builds the controller.
    pub fn new(cfg: PidConfig) -> Result<Self, ConfigError> {
        cfg.validate()?;
        Ok(Self {
            cfg,
            dt_min: cfg.ts_s / 60.0,
            ui: 0.0,
            e_prev: 0.0,
            pv_prev: 0.0,
            started: false,
        })
    }

    /// The configuration.
    pub fn config(&self) -> &PidConfig {
        &self.cfg
    }

    /// The integral term u_i(k) [V].
    pub fn integral_v(&self) -> f64 {
        self.ui
    }

    /// One step of eq. 4.15. The first step after construction or [`reset`](Self::reset) has no
    /// derivative kick and no integral history (e(k−1) = e(k), PV(k−1) = PV(k)).
    pub fn step(&mut self, obs: &Observation<'_>) -> (f64, StepStatus) {
        let pv = obs.position_rev;
        let sp = obs.reference_at(0);
        if !pv.is_finite() {
            return (0.0, StepStatus::InvalidMeasurement);
        }
        if !sp.is_finite() {
            return (0.0, StepStatus::InvalidReference);
        }
        let e = sp - pv;
        if !self.started {
            self.e_prev = e;
            self.pv_prev = pv;
            self.started = true;
        }
        let kp = self.cfg.kp_v_per_rev;
        let mut status = StepStatus::Ok;
        if let Some(ti) = self.cfg.ti_min {
            let ui = self.ui + kp / ti * 0.5 * (e + self.e_prev) * self.dt_min;
            let lim = self.cfg.integral_limit_v;
            if libm::fabs(ui) > lim {
                status = StepStatus::Constrained;
            }
            self.ui = ui.clamp(-lim, lim);
        }
        let ud = -kp * self.cfg.td_min / self.dt_min * (pv - self.pv_prev);
        self.e_prev = e;
        self.pv_prev = pv;
        (kp * e + self.ui + ud, status)
    }

    /// Clears the integral and the history.
    pub fn reset(&mut self) {
        self.ui = 0.0;
        self.started = false;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn obs(pv: f64, sp: &[f64]) -> Observation<'_> {
        Observation {
            position_rev: pv,
            reference_rev: sp,
        }
    }

    #[test]
    fn equation_4_15_by_hand() {
        let mut pid = Pid::new(PidConfig::default()).unwrap();
        // k = 0: e = 0.1, no history → u = Kp e + Kp/Ti · e · ΔT
        let dt = 0.05 / 60.0;
        let (u0, _) = pid.step(&obs(0.0, &[0.1]));
        let ui0 = 8.0 / 0.005 * 0.1 * dt;
        assert!((u0 - (0.8 + ui0)).abs() < 1e-12);
        // k = 1: PV moves 0.02, e = 0.08
        let (u1, _) = pid.step(&obs(0.02, &[0.1]));
        let ui1 = ui0 + 8.0 / 0.005 * 0.5 * (0.08 + 0.1) * dt;
        let ud1 = -8.0 * 0.0005 / dt * 0.02;
        assert!((u1 - (8.0 * 0.08 + ui1 + ud1)).abs() < 1e-12, "{u1}");
    }

    #[test]
    fn integral_is_clamped_at_3_v() {
        let mut pid = Pid::new(PidConfig::default()).unwrap();
        let mut last = StepStatus::Ok;
        for _ in 0..10_000 {
            last = pid.step(&obs(0.0, &[5.0])).1;
        }
        assert_eq!(pid.integral_v(), 3.0);
        assert_eq!(last, StepStatus::Constrained);
    }

    #[test]
    fn ti_none_disables_the_integral_and_nan_is_safe() {
        let mut pid = Pid::new(PidConfig {
            ti_min: None,
            td_min: 0.0,
            ..Default::default()
        })
        .unwrap();
        let (u, _) = pid.step(&obs(0.0, &[0.5]));
        assert_eq!(u, 4.0);
        assert_eq!(
            pid.step(&obs(f64::NAN, &[0.5])),
            (0.0, StepStatus::InvalidMeasurement)
        );
        assert_eq!(
            pid.step(&obs(0.0, &[])),
            (0.0, StepStatus::InvalidReference)
        );
    }

    #[test]
    fn bad_gains_are_rejected_by_name() {
        let e = Pid::new(PidConfig {
            kp_v_per_rev: -1.0,
            ..Default::default()
        })
        .unwrap_err();
        assert_eq!(
            e.to_string(),
            "pid.kp_v_per_rev = -1 is out of range: must be > 0"
        );
    }
}
