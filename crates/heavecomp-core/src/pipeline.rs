//! The per-sample control pipeline shared by the simulator and the real-time runtime
//! (thesis Figs. 4.4 and 5.12):
//!
//! ```text
//! Observation (encoder position, previewed set-point)
//!   → controller (MPC eq. 4.1 or PID eq. 4.15)          u [model V]
//!   → gain correction → deadband correction → clamp     valve signal [V], at the controller rate
//!   → + dither, clamp                                   valve signal [V], at the valve signal rate
//! ```

use crate::error::ConfigError;
use crate::mpc::{Mpc, MpcConfig};
use crate::pid::{Pid, PidConfig};
use crate::signals::{Observation, StepStatus};
use crate::valve::{ValveCorrection, ValveCorrectionConfig};
use serde::{Deserialize, Serialize};

/// A discrete-time controller. `step` never allocates, never panics and never fails: a bad input
/// yields a safe command (0 model volts = valve neutral) and a status saying why.
pub trait Controller {
    /// One sample: returns the command in model volts and the status.
    fn step(&mut self, obs: &Observation<'_>) -> (f64, StepStatus);
    /// Forgets all internal state (integrals, estimates, previous inputs).
    fn reset(&mut self);
    /// Sample time [s].
    fn ts_s(&self) -> f64;
    /// How many reference values the controller reads: r(k) … r(k + preview_len − 1).
    fn preview_len(&self) -> usize;
}

impl Controller for Mpc {
    fn step(&mut self, obs: &Observation<'_>) -> (f64, StepStatus) {
        Mpc::step(self, obs)
    }
    fn reset(&mut self) {
        Mpc::reset(self)
    }
    fn ts_s(&self) -> f64 {
        self.config().ts_s
    }
    fn preview_len(&self) -> usize {
        self.config().np + 1
    }
}

impl Controller for Pid {
    fn step(&mut self, obs: &Observation<'_>) -> (f64, StepStatus) {
        Pid::step(self, obs)
    }
    fn reset(&mut self) {
        Pid::reset(self)
    }
    fn ts_s(&self) -> f64 {
        self.config().ts_s
    }
    fn preview_len(&self) -> usize {
        1
    }
}

/// Which controller, with its parameters (`{"kind": "mpc", ...}` / `{"kind": "pid", ...}`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum ControllerConfig {
    /// The thesis MPC.
    Mpc(MpcConfig),
    /// The thesis PID.
    Pid(PidConfig),
}

impl Default for ControllerConfig {
    fn default() -> Self {
        ControllerConfig::Mpc(MpcConfig::default())
    }
}

/// A controller chosen at run time (static dispatch over the known kinds).
#[derive(Debug, Clone)]
#[allow(clippy::large_enum_variant)] // one per control loop, built once, never moved in `step`
pub enum AnyController {
    /// The thesis MPC.
    Mpc(Mpc),
    /// The thesis PID.
    Pid(Pid),
}

impl AnyController {
    /// Builds the configured controller.
    pub fn new(cfg: &ControllerConfig) -> Result<Self, ConfigError> {
        Ok(match cfg {
            ControllerConfig::Mpc(c) => AnyController::Mpc(Mpc::new(*c)?),
            ControllerConfig::Pid(c) => AnyController::Pid(Pid::new(*c)?),
        })
    }

    fn inner(&mut self) -> &mut dyn Controller {
        match self {
            AnyController::Mpc(c) => c,
            AnyController::Pid(c) => c,
        }
    }

    fn inner_ref(&self) -> &dyn Controller {
        match self {
            AnyController::Mpc(c) => c,
            AnyController::Pid(c) => c,
        }
    }
}

impl Controller for AnyController {
    #[inline]
    fn step(&mut self, obs: &Observation<'_>) -> (f64, StepStatus) {
        match self {
            AnyController::Mpc(c) => c.step(obs),
            AnyController::Pid(c) => c.step(obs),
        }
    }
    fn reset(&mut self) {
        self.inner().reset()
    }
    fn ts_s(&self) -> f64 {
        self.inner_ref().ts_s()
    }
    fn preview_len(&self) -> usize {
        self.inner_ref().preview_len()
    }
}

/// Configuration of a [`ControlLoop`].
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LoopConfig {
    /// The controller.
    pub controller: ControllerConfig,
    /// The valve-signal corrections (§4.3.1), shared by every controller.
    pub valve: ValveCorrectionConfig,
}

/// What one loop step produces.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoopOutput {
    /// Controller output [model V].
    pub model_v: f64,
    /// Corrected valve signal at the controller rate (before dither) [V], within 3–9 V.
    pub valve_v: f64,
    /// Controller status.
    pub status: StepStatus,
}

/// Measurement → controller → corrected valve command, once per controller sample.
#[derive(Debug, Clone)]
pub struct ControlLoop<C: Controller = AnyController> {
    controller: C,
    valve: ValveCorrection,
}

impl ControlLoop<AnyController> {
    /// Builds the loop from its configuration.
    pub fn new(cfg: &LoopConfig) -> Result<Self, ConfigError> {
        Ok(Self {
            controller: AnyController::new(&cfg.controller)?,
            valve: ValveCorrection::new(&cfg.valve)?,
        })
    }
}

impl<C: Controller> ControlLoop<C> {
    /// Builds a loop around an already constructed controller.
    pub fn with_controller(
        controller: C,
        valve: &ValveCorrectionConfig,
    ) -> Result<Self, ConfigError> {
        Ok(Self {
            controller,
            valve: ValveCorrection::new(valve)?,
        })
    }

    /// One controller sample. Allocation-free.
    #[inline]
    pub fn step(&mut self, obs: &Observation<'_>) -> LoopOutput {
        let (model_v, status) = self.controller.step(obs);
        LoopOutput {
            model_v,
            valve_v: self.valve.valve_signal(model_v),
            status,
        }
    }

    /// The valve signal at time `t_s` for a controller-rate signal `valve_v`: adds dither, clamps.
    #[inline]
    pub fn valve_output(&self, valve_v: f64, t_s: f64) -> f64 {
        self.valve.with_dither(valve_v, t_s)
    }

    /// The controller.
    pub fn controller(&self) -> &C {
        &self.controller
    }

    /// The valve corrections.
    pub fn valve(&self) -> &ValveCorrection {
        &self.valve
    }

    /// Resets the controller.
    pub fn reset(&mut self) {
        self.controller.reset()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn config_round_trips_through_json_and_rejects_unknown_fields() {
        let cfg = LoopConfig::default();
        let s = serde_json::to_string(&cfg).unwrap();
        let back: LoopConfig = serde_json::from_str(&s).unwrap();
        assert_eq!(back, cfg);
        let pid: LoopConfig =
            serde_json::from_str(r#"{"controller": {"kind": "pid", "kp_v_per_rev": 5}}"#).unwrap();
        assert!(
            matches!(pid.controller, ControllerConfig::Pid(p) if p.kp_v_per_rev == 5.0 && p.ti_min == Some(0.005))
        );
        let err =
            serde_json::from_str::<LoopConfig>(r#"{"controller": {"kind": "mpc", "horizon": 5}}"#)
                .unwrap_err();
        assert!(err.to_string().contains("horizon"), "{err}");
    }

    #[test]
    fn default_mpc_bounds_are_the_ends_of_the_valve_signal_range() {
        let v = ValveCorrection::new(&ValveCorrectionConfig::default()).unwrap();
        let m = MpcConfig::default();
        let (lo, hi) = (v.valve_signal(m.u_min_v), v.valve_signal(m.u_max_v));
        assert!((3.0..3.01).contains(&lo), "{lo}");
        assert!((8.99..=9.0).contains(&hi), "{hi}");
    }

    #[test]
    fn zero_error_gives_a_neutral_valve() {
        let mut lp = ControlLoop::new(&LoopConfig::default()).unwrap();
        let out = lp.step(&Observation {
            position_rev: 0.0,
            reference_rev: &[0.0; 6],
        });
        assert_eq!(out.model_v, 0.0);
        assert_eq!(out.valve_v, 6.0);
        assert_eq!(lp.controller().preview_len(), 6);
    }
}
