//! The per-sample control pipeline shared by the simulator and the real-time runtime
//! (thesis Figs. 4.4 and 5.12):
//!
//! ```text
//! Observation (encoder position, previewed set-point)
//!   → controller (MPC eq. 4.1 or PID eq. 4.15)          u [model V]
//!   → gain correction → deadband correction → clamp     valve signal [V], at the controller rate
//!   → + dither, clamp                                   valve signal [V], at the valve signal rate
//! ```

use crate::best::BestConfig;
use crate::error::ConfigError;
use crate::mpc::{Mpc, MpcConfig};
use crate::pid::{Pid, PidConfig};
use crate::signals::{Observation, StepStatus};
use crate::valve::{ValveCorrection, ValveCorrectionConfig};
use alloc::boxed::Box;
use alloc::vec::Vec;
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
    /// The project's recommended controller: a recipe expanded into an MPC and valve corrections
    /// ([`crate::best`]) when the loop is built.
    Best(Box<BestConfig>),
}

impl ControllerConfig {
    /// Sample time [s].
    pub fn ts_s(&self) -> f64 {
        match self {
            ControllerConfig::Mpc(c) => c.ts_s,
            ControllerConfig::Pid(c) => c.ts_s,
            ControllerConfig::Best(c) => c.ts_s,
        }
    }

    /// The kind's name, as in a configuration (`mpc`, `pid`, `best`).
    pub fn name(&self) -> &'static str {
        match self {
            ControllerConfig::Mpc(_) => "mpc",
            ControllerConfig::Pid(_) => "pid",
            ControllerConfig::Best(_) => "best",
        }
    }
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
    /// A `best` recipe is expanded by [`LoopConfig::expanded`] (it sets the valve corrections
    /// too), so here it is an error.
    pub fn new(cfg: &ControllerConfig) -> Result<Self, ConfigError> {
        Ok(match cfg {
            ControllerConfig::Mpc(c) => AnyController::Mpc(Mpc::new(*c)?),
            ControllerConfig::Pid(c) => AnyController::Pid(Pid::new(*c)?),
            ControllerConfig::Best(_) => {
                return Err(ConfigError::Inconsistent {
                    field: "controller.kind",
                    reason: alloc::string::String::from(
                        "best is a recipe: build its loop with ControlLoop::new",
                    ),
                })
            }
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
    /// Control of the payload on an elastic cable from a measured tension (beyond the thesis).
    /// Default none: the drum tracks the set-point.
    pub payload: Option<PayloadCompensation>,
}

impl LoopConfig {
    /// The loop as it runs: a `best` recipe resolved ([`BestConfig::resolved`]: its profile's
    /// values; its model must be given) and expanded into the MPC and valve corrections it stands
    /// for; any other controller as it is.
    pub fn expanded(&self) -> Result<LoopConfig, ConfigError> {
        let ControllerConfig::Best(best) = &self.controller else {
            return Ok(self.clone());
        };
        let (mpc, valve) = best
            .resolved(self.payload.as_ref(), None)?
            .expand(&self.valve)?;
        Ok(LoopConfig {
            controller: ControllerConfig::Mpc(mpc),
            valve,
            payload: self.payload,
        })
    }
}

/// Payload control on an elastic cable (beyond the thesis, whose load is a torque on a rigid drum):
/// active damping of the payload's bounce from the measured cable tension.
///
/// With the winch heaving by z = M r (M = π d_drum per revolution) and paying out M θ, the payload
/// (mass m, height p in the earth's frame) hangs on a cable of stiffness k:
///
/// ```text
/// m p̈ = F − m g,   F − m g = k (v − p) (+ damping),   v = M (r − θ)    (the drum's error, in metres)
/// ```
///
/// — a lightly damped oscillator driven by the drum's error. Setting v = −(c_a/k) ṗ gives it the
/// damping c_a = 2 ζ_a √(k m), so the drum tracks r̃ = r + c_a ṗ / (k M). The payload velocity comes
/// from the tension itself, ṗ = ∫ (F − F₀)/m dt with F₀ = m g, through a leaky integrator (time
/// constant τ) so that a tension offset does not drift it:
///
/// ```text
/// ṗ(k) = e^{−ts/τ} ṗ(k−1) + ts (F(k) − F₀)/m,     r̃(k + i) = r(k + i) + c_a ṗ(k) / (k M)
/// ```
///
/// A payload whose rest tension changes (lifted out of the water, landed) would bias ṗ by
/// τ ΔF/m for good with a fixed F₀: with `mean_tension_s` = τ_F, F₀ is instead the measured tension
/// low-passed, F₀(k) = F₀(k−1) + (1 − e^{−ts/τ_F}) (F(k) − F₀(k−1)), so the bias fades.
///
/// Well below the bounce frequency p follows v, so the drum's tracking is the payload's; the
/// damping acts near the bounce, which a long cable brings into the wave band.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PayloadCompensation {
    /// Cable stiffness k = E A / l [N/m], > 0.
    pub stiffness_n_per_m: f64,
    /// Tension at rest F₀ = m g [N], > 0 (the payload's weight in water).
    pub static_tension_n: f64,
    /// Damping ratio ζ_a the winch adds, > 0. Default 0.2 (**assumed**; measured best of 0.1–0.3 for
    /// `--controller best` on 100–1000 m cables, docs/tuning.md).
    #[serde(default = "default_damping")]
    pub damping_ratio: f64,
    /// Time constant τ of the velocity's leaky integrator [s], > 0. Default 5 (**assumed**: ten
    /// bounce periods of a 1000 m cable, half a wave period).
    #[serde(default = "default_leak")]
    pub leak_s: f64,
    /// The mass that moves with the payload m [kg], > 0: in the sea with its added mass, with a
    /// third of a heavy cable's. Default F₀/g (a payload in air on a light cable).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass_kg: Option<f64>,
    /// Track the rest tension F₀ as the measured tension low-passed with this time constant τ_F
    /// [s], > 0 (a payload whose weight changes: through the splash zone). Default none: F₀ fixed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mean_tension_s: Option<f64>,
}

fn default_damping() -> f64 {
    0.2
}

fn default_leak() -> f64 {
    5.0
}

impl PayloadCompensation {
    /// For a cable of stiffness k [N/m] holding a payload of weight F₀ [N], with the default damping
    /// and leak.
    pub fn new(stiffness_n_per_m: f64, static_tension_n: f64) -> Self {
        Self {
            stiffness_n_per_m,
            static_tension_n,
            damping_ratio: default_damping(),
            leak_s: default_leak(),
            mass_kg: None,
            mean_tension_s: None,
        }
    }

    fn validate(&self) -> Result<(), ConfigError> {
        crate::error::positive("payload.stiffness_n_per_m", self.stiffness_n_per_m)?;
        crate::error::positive("payload.static_tension_n", self.static_tension_n)?;
        crate::error::positive("payload.damping_ratio", self.damping_ratio)?;
        crate::error::positive("payload.leak_s", self.leak_s)?;
        if let Some(m) = self.mass_kg {
            crate::error::positive("payload.mass_kg", m)?;
        }
        if let Some(t) = self.mean_tension_s {
            crate::error::positive("payload.mean_tension_s", t)?;
        }
        Ok(())
    }

    /// The payload's mass m [kg]: as given, else F₀/g.
    fn mass_kg(&self) -> f64 {
        self.mass_kg
            .unwrap_or(self.static_tension_n / crate::units::G)
    }

    /// The payload's bounce frequency √(k/m) / 2π [Hz].
    pub fn bounce_hz(&self) -> f64 {
        libm::sqrt(self.stiffness_n_per_m / self.mass_kg()) / (2.0 * core::f64::consts::PI)
    }

    /// The set-point shift c_a ṗ / (k M) [rev] for a payload velocity `velocity_mps`.
    #[inline]
    pub fn shift_rev(&self, velocity_mps: f64) -> f64 {
        let c_a = 2.0 * self.damping_ratio * libm::sqrt(self.stiffness_n_per_m * self.mass_kg());
        c_a * velocity_mps / (self.stiffness_n_per_m * crate::units::M_PER_REV)
    }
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
    payload: Option<PayloadCompensation>,
    /// the payload velocity estimate ṗ [m/s] ([`PayloadCompensation`])
    payload_velocity: f64,
    /// the tension the velocity estimate is taken about, if not the configured static one
    tension_reference: Option<f64>,
    /// the tracked rest tension, with `mean_tension_s`
    tension_mean: Option<f64>,
    /// the shifted set-point window (allocated once, the controller's preview length)
    shifted: Vec<f64>,
}

impl ControlLoop<AnyController> {
    /// Builds the loop from its configuration.
    pub fn new(cfg: &LoopConfig) -> Result<Self, ConfigError> {
        let cfg = &cfg.expanded()?;
        let mut lp = Self::with_controller(AnyController::new(&cfg.controller)?, &cfg.valve)?;
        if let Some(p) = cfg.payload {
            p.validate()?;
            lp.payload = Some(p);
        }
        Ok(lp)
    }
}

impl<C: Controller> ControlLoop<C> {
    /// Builds a loop around an already constructed controller.
    pub fn with_controller(
        controller: C,
        valve: &ValveCorrectionConfig,
    ) -> Result<Self, ConfigError> {
        let shifted = alloc::vec![0.0; controller.preview_len()];
        Ok(Self {
            controller,
            valve: ValveCorrection::new(valve)?,
            payload: None,
            payload_velocity: 0.0,
            tension_reference: None,
            tension_mean: None,
            shifted,
        })
    }

    /// With [`PayloadCompensation`], the tension its velocity estimate is taken about from now on
    /// [N]; `None`: its configured static tension. A constant-tension mode holds the payload at
    /// its own set-point ([`crate::modes`]), so a payload held there counts as still, and the
    /// change is smooth (the estimate is a state, only its rate changes).
    pub fn take_tension_about(&mut self, tension_n: Option<f64>) {
        self.tension_reference = tension_n.filter(|t| t.is_finite());
    }

    /// One controller sample with the cable tension measured at the same instant [N] (NaN: not
    /// measured). With [`PayloadCompensation`] configured and a finite tension the controller
    /// tracks the damping set-point; otherwise this is [`ControlLoop::step`] and the velocity
    /// estimate is forgotten (the drum tracks the set-point: the rigid-cable controller, which is
    /// safe). Allocation-free.
    #[inline]
    pub fn step_with_tension(&mut self, obs: &Observation<'_>, tension_n: f64) -> LoopOutput {
        let Some(p) = self.payload.filter(|_| tension_n.is_finite()) else {
            self.payload_velocity = 0.0;
            return self.step(obs);
        };
        let ts = self.controller.ts_s();
        self.payload_velocity = libm::exp(-ts / p.leak_s) * self.payload_velocity
            + ts * (tension_n - self.rest_tension(&p, tension_n, ts)) / p.mass_kg();
        let shift = p.shift_rev(self.payload_velocity);
        let n = obs.reference_rev.len().min(self.shifted.len());
        for (dst, r) in self.shifted[..n].iter_mut().zip(obs.reference_rev) {
            *dst = r + shift;
        }
        let (model_v, status) = self.controller.step(&Observation {
            position_rev: obs.position_rev,
            reference_rev: &self.shifted[..n],
        });
        LoopOutput {
            model_v,
            valve_v: self.valve.valve_signal(model_v),
            status,
        }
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

    /// The tension the payload velocity is taken about now: constant tension's, else the tracked
    /// or the configured rest tension F₀ ([`PayloadCompensation::mean_tension_s`]).
    fn rest_tension(&mut self, p: &PayloadCompensation, tension_n: f64, ts: f64) -> f64 {
        if let Some(t) = self.tension_reference {
            return t;
        }
        let Some(tau) = p.mean_tension_s else {
            return p.static_tension_n;
        };
        let mean = self.tension_mean.get_or_insert(p.static_tension_n);
        *mean += (1.0 - libm::exp(-ts / tau)) * (tension_n - *mean);
        *mean
    }

    /// Resets the controller (and the payload velocity estimate).
    pub fn reset(&mut self) {
        self.payload_velocity = 0.0;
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
    fn payload_damping_shifts_the_set_point_by_the_integrated_tension() {
        let payload = PayloadCompensation {
            stiffness_n_per_m: 6_560.0,
            static_tension_n: 903.0 * crate::units::G,
            damping_ratio: 0.5,
            leak_s: 5.0,
            mass_kg: None,
            mean_tension_s: None,
        };
        let cfg = LoopConfig {
            payload: Some(payload),
            ..Default::default()
        };
        let mut lp = ControlLoop::new(&cfg).unwrap();
        let r = [0.2; 6];
        let obs = Observation {
            position_rev: 0.0,
            reference_rev: &r,
        };
        // 903 N over the weight for one 50 ms sample: ṗ = 0.05 m/s, and the drum is asked to pay
        // out c_a ṗ / (k M) more, c_a = 2 ζ √(k m)
        let out = lp.step_with_tension(&obs, payload.static_tension_n + 903.0);
        let c_a = 2.0 * 0.5 * (6_560.0f64 * 903.0).sqrt();
        let shift = c_a * 0.05 / (6_560.0 * crate::units::M_PER_REV);
        assert!((payload.shift_rev(0.05) - shift).abs() < 1e-12);
        // the same as a plain loop given the shifted set-point
        let mut plain = ControlLoop::new(&LoopConfig::default()).unwrap();
        let expect = plain.step(&Observation {
            position_rev: 0.0,
            reference_rev: &[0.2 + shift; 6],
        });
        assert!(
            (out.model_v - expect.model_v).abs() < 1e-9,
            "{out:?} vs {expect:?}"
        );
        // at the rest tension the estimate leaks away: e^{−ts/τ} per sample
        lp.step_with_tension(&obs, payload.static_tension_n);
        let leaked = 0.05 * (-0.01f64).exp();
        assert!((lp.payload_velocity - leaked).abs() < 1e-12);
        plain.step(&Observation {
            position_rev: 0.0,
            reference_rev: &[0.2 + payload.shift_rev(leaked); 6],
        });
        // no tension reading: the drum tracks the set-point itself, and the estimate is forgotten
        assert_eq!(
            lp.step_with_tension(&obs, f64::NAN).model_v,
            plain.step(&obs).model_v
        );
        assert_eq!(lp.payload_velocity, 0.0);
        // about another tension (constant tension's, 3 kN): at it the estimate stays 0, 903 N over
        // it integrates as 903 N over the weight did; back to the weight's reference with None
        lp.take_tension_about(Some(3000.0));
        lp.step_with_tension(&obs, 3000.0);
        assert_eq!(lp.payload_velocity, 0.0);
        lp.step_with_tension(&obs, 3903.0);
        assert!((lp.payload_velocity - 0.05).abs() < 1e-12);
        lp.take_tension_about(None);
        lp.step_with_tension(&obs, f64::NAN);
        lp.step_with_tension(&obs, payload.static_tension_n);
        assert_eq!(lp.payload_velocity, 0.0);
        // a rest tension that changes for good (the payload out of the water): with a fixed F₀ the
        // estimate settles at τ ΔF/m; tracking F₀ over 2 s, it fades
        let settled = |mean_tension_s| {
            let mut lp = ControlLoop::new(&LoopConfig {
                payload: Some(PayloadCompensation {
                    mean_tension_s,
                    ..payload
                }),
                ..Default::default()
            })
            .unwrap();
            for _ in 0..2000 {
                lp.step_with_tension(&obs, payload.static_tension_n + 903.0);
            }
            lp.payload_velocity
        };
        let steady = 0.05 / (1.0 - (-0.01f64).exp()); // ts ΔF/m / (1 − e^{−ts/τ}) ≈ τ ΔF/m
        assert!((settled(None) - steady).abs() < 1e-6, "{}", settled(None));
        assert!(settled(Some(2.0)).abs() < 1e-6, "{}", settled(Some(2.0)));
        let bad = LoopConfig {
            payload: Some(PayloadCompensation {
                stiffness_n_per_m: 0.0,
                ..payload
            }),
            ..Default::default()
        };
        let e = ControlLoop::new(&bad).unwrap_err();
        assert!(
            e.to_string().starts_with("payload.stiffness_n_per_m = 0"),
            "{e}"
        );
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
