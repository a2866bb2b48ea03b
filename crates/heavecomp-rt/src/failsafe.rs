//! The fail-safe state machine (docs/runtime.md draws it).
//!
//! ```text
//!            any fault                          every check passing for resume_after_s
//!   Run ─────────────────────▶ Hold(reason) ────────────────────────────────────────▶ Run
//!    ▲                          │  (valve neutral, or ramped to neutral)              (controller reset)
//!    └──────────────────────────┘
//! ```
//!
//! Faults, checked every period, in this order (the first one found is the reason):
//! `plant_restart` (the plant's restart flag or its sequence going back), `feedback_silent`
//! (no feedback for `feedback_timeout_s`), `encoder_jump` (a step larger than `max_speed_rps`
//! allows over the time between the two positions — the plant's clock, but never more than the
//! runtime's own clock plus `feedback_timeout_s`, so a sender's clock cannot excuse a jump),
//! `encoder_frozen` (no count for `frozen_after_s` while the valve is driven past its deadband;
//! it stays until the encoder counts again or the plant restarts, so control never resumes on a
//! frozen encoder), `motion_invalid` (the sensor's own status flag), `motion_silent` (no valid
//! motion for `motion_timeout_s`: dropout, garbage, NaN, implausible values), `deadline_overrun`
//! (the previous period's work did not finish within the period). Before the first valid sample of
//! both inputs the state is `Hold(start_up)`.
//!
//! The machine is pure: it takes the period's observations and returns the mode and whether it
//! changed, so every transition is tested without sockets or clocks.

use heavecomp_core::units::VALVE_NEUTRAL_V;
use serde::{Deserialize, Serialize};

/// What the valve does while holding.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum HoldMode {
    /// Straight to neutral (6 V) in the period the fault is seen.
    Neutral,
    /// Toward neutral at this rate [V/s] (a gentler stop of a loaded winch).
    Ramp {
        /// Rate [V/s], > 0.
        rate_v_per_s: f64,
    },
}

/// Fail-safe thresholds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FailsafeConfig {
    /// Longest motion-sensor silence [s], > 0. Default 0.25 (5 periods at 20 Hz).
    pub motion_timeout_s: f64,
    /// Longest plant-feedback silence [s], > 0. Default 0.1.
    pub feedback_timeout_s: f64,
    /// Fastest believable motor speed [rev/s], > 0; a faster encoder step is a jump. Default 6
    /// (the pump's 243 L/min is 5.06 rps on 0.8 L/rev).
    pub max_speed_rps: f64,
    /// Time driven past the deadband without an encoder count that means a frozen encoder [s], > 0.
    /// Default 0.5.
    pub frozen_after_s: f64,
    /// Time every check must pass before control resumes [s], ≥ 0. Default 0.5.
    pub resume_after_s: f64,
    /// The same after a deadline overrun [s], ≥ 0. Default 0: the hold lasts the overrun period
    /// and control resumes at the next period that is on time (an overrun says nothing about the
    /// sensors or the plant, and on a shared machine the OS can steal a period).
    pub overrun_resume_s: f64,
    /// How to hold. Default neutral.
    pub hold: HoldMode,
}

impl Default for FailsafeConfig {
    fn default() -> Self {
        Self {
            motion_timeout_s: 0.25,
            feedback_timeout_s: 0.1,
            max_speed_rps: 6.0,
            frozen_after_s: 0.5,
            resume_after_s: 0.5,
            overrun_resume_s: 0.0,
            hold: HoldMode::Neutral,
        }
    }
}

/// Why the runtime holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Reason {
    /// No valid motion sample and plant feedback yet.
    StartUp,
    /// The emergency stop is pressed at the plant: neutral at once (whatever `hold` says), until
    /// it is released.
    EmergencyStop,
    /// The plant restarted.
    PlantRestart,
    /// No plant feedback.
    FeedbackSilent,
    /// The encoder jumped.
    EncoderJump,
    /// The encoder does not count while the valve is driven.
    EncoderFrozen,
    /// The motion sensor flags its heave invalid.
    MotionInvalid,
    /// No valid motion sample (dropout, garbage, NaN).
    MotionSilent,
    /// The previous period overran its deadline.
    DeadlineOverrun,
}

impl Reason {
    /// A stable name (as serialised).
    pub fn name(self) -> &'static str {
        match self {
            Reason::StartUp => "start_up",
            Reason::EmergencyStop => "emergency_stop",
            Reason::PlantRestart => "plant_restart",
            Reason::FeedbackSilent => "feedback_silent",
            Reason::EncoderJump => "encoder_jump",
            Reason::EncoderFrozen => "encoder_frozen",
            Reason::MotionInvalid => "motion_invalid",
            Reason::MotionSilent => "motion_silent",
            Reason::DeadlineOverrun => "deadline_overrun",
        }
    }
}

/// The runtime's mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(tag = "mode", content = "reason", rename_all = "snake_case")]
pub enum Mode {
    /// Controlling.
    Run,
    /// Holding, and why.
    Hold(Reason),
}

/// One period's observations.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Observed {
    /// Now [s] (runtime clock).
    pub now_s: f64,
    /// When the last valid motion sample arrived [s].
    pub motion_at_s: Option<f64>,
    /// The last motion sample (valid or not) carried the sensor's invalid flag.
    pub motion_flagged: bool,
    /// When the last feedback arrived [s].
    pub feedback_at_s: Option<f64>,
    /// The newest feedback position [rev].
    pub position_rev: Option<f64>,
    /// Its plant time stamp [s] (the encoder-jump check uses the plant's clock, so a burst of
    /// feedback after a stall is not a jump, bounded by the runtime's: see the module docs).
    pub feedback_time_s: f64,
    /// A feedback this period.
    pub new_feedback: bool,
    /// The plant reported a restart (flag or sequence going back) this period.
    pub restarted: bool,
    /// The previous period overran.
    pub overrun: bool,
    /// The command last sent was past the deadband (the motor should be moving).
    pub driving: bool,
    /// The plant's last feedback says its emergency stop is pressed.
    pub emergency_stop: bool,
}

/// The state machine.
#[derive(Debug, Clone)]
pub struct Failsafe {
    cfg: FailsafeConfig,
    mode: Mode,
    clear_since: Option<f64>,
    /// The last position with its plant time and the runtime time it arrived.
    last_pos: Option<LastPosition>,
    still_since: Option<f64>,
    /// The position at which the encoder was found frozen: holding until it counts again.
    frozen_at: Option<f64>,
}

#[derive(Debug, Clone, Copy)]
struct LastPosition {
    plant_s: f64,
    runtime_s: f64,
    rev: f64,
}

/// A change of mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Transition {
    /// From.
    pub from: Mode,
    /// To.
    pub to: Mode,
}

impl Failsafe {
    /// Starts in `Hold(start_up)`.
    pub fn new(cfg: &FailsafeConfig) -> Self {
        Self {
            cfg: cfg.clone(),
            mode: Mode::Hold(Reason::StartUp),
            clear_since: None,
            last_pos: None,
            still_since: None,
            frozen_at: None,
        }
    }

    /// The current mode.
    pub fn mode(&self) -> Mode {
        self.mode
    }

    /// The fault seen in `o`, if any (module docs give the order).
    fn fault(&mut self, o: &Observed) -> Option<Reason> {
        let c = &self.cfg;
        let now = o.now_s;
        if o.emergency_stop {
            return Some(Reason::EmergencyStop);
        }
        if o.restarted {
            self.last_pos = None;
            self.frozen_at = None;
            return Some(Reason::PlantRestart);
        }
        let Some(fb_at) = o.feedback_at_s else {
            return Some(Reason::StartUp);
        };
        if now - fb_at > c.feedback_timeout_s {
            return Some(Reason::FeedbackSilent);
        }
        if let (true, Some(p)) = (o.new_feedback, o.position_rev) {
            let here = LastPosition {
                plant_s: o.feedback_time_s,
                runtime_s: now,
                rev: p,
            };
            if let Some(last) = self.last_pos {
                // the plant's elapsed time, but no more than the runtime's plus the longest a
                // feedback may be late: a forged or broken plant clock cannot excuse a jump
                let runtime_dt = now - last.runtime_s + c.feedback_timeout_s;
                let dt = (here.plant_s - last.plant_s)
                    .clamp(0.0, runtime_dt)
                    .max(1e-3);
                if (p - last.rev).abs() > c.max_speed_rps * dt + 1e-3 {
                    self.last_pos = Some(here);
                    return Some(Reason::EncoderJump);
                }
                if p != last.rev {
                    self.still_since = None;
                }
            }
            self.last_pos = Some(here);
        }
        if let Some(at) = self.frozen_at {
            match o.position_rev {
                Some(p) if p != at => self.frozen_at = None,
                _ => return Some(Reason::EncoderFrozen),
            }
        }
        if o.driving {
            let since = *self.still_since.get_or_insert(now);
            if now - since > c.frozen_after_s {
                self.frozen_at = o.position_rev;
                self.still_since = None;
                return Some(Reason::EncoderFrozen);
            }
        } else {
            self.still_since = None;
        }
        if o.motion_flagged {
            return Some(Reason::MotionInvalid);
        }
        match o.motion_at_s {
            None => return Some(Reason::StartUp),
            Some(t) if now - t > c.motion_timeout_s => return Some(Reason::MotionSilent),
            _ => {}
        }
        if o.overrun {
            return Some(Reason::DeadlineOverrun);
        }
        None
    }

    /// Updates the mode from one period's observations; returns the transition if it changed.
    /// A `Hold → Run` transition asks the caller to reset the controller.
    pub fn update(&mut self, o: &Observed) -> Option<Transition> {
        let from = self.mode;
        match self.fault(o) {
            Some(r) => {
                self.clear_since = None;
                // a new reason while holding is a transition too (it is in the telemetry)
                self.mode = Mode::Hold(r);
            }
            None => {
                let since = *self.clear_since.get_or_insert(o.now_s);
                let wait = match from {
                    Mode::Hold(Reason::DeadlineOverrun) => self.cfg.overrun_resume_s,
                    _ => self.cfg.resume_after_s,
                };
                if from == Mode::Run || o.now_s - since >= wait {
                    self.mode = Mode::Run;
                }
            }
        }
        (self.mode != from).then_some(Transition {
            from,
            to: self.mode,
        })
    }

    /// The valve signal while holding, from the last one sent, over a period of `dt_s`.
    pub fn hold_command(&self, last_v: f64, dt_s: f64) -> f64 {
        match self.cfg.hold {
            _ if self.mode == Mode::Hold(Reason::EmergencyStop) => VALVE_NEUTRAL_V,
            HoldMode::Neutral => VALVE_NEUTRAL_V,
            HoldMode::Ramp { rate_v_per_s } => {
                let step = rate_v_per_s * dt_s;
                last_v + (VALVE_NEUTRAL_V - last_v).clamp(-step, step)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ok(now: f64, pos: f64) -> Observed {
        Observed {
            now_s: now,
            motion_at_s: Some(now),
            feedback_at_s: Some(now),
            position_rev: Some(pos),
            feedback_time_s: now,
            new_feedback: true,
            ..Default::default()
        }
    }

    /// Runs to `Run` (start-up hold, then resume_after_s of clean periods).
    fn running() -> Failsafe {
        let mut f = Failsafe::new(&FailsafeConfig::default());
        assert_eq!(f.mode(), Mode::Hold(Reason::StartUp));
        for k in 0..=10 {
            f.update(&ok(k as f64 * 0.05, 0.0));
        }
        assert_eq!(f.mode(), Mode::Run);
        f
    }

    #[test]
    fn the_emergency_stop_holds_neutral_at_once_until_released() {
        let mut f = Failsafe::new(&FailsafeConfig {
            hold: HoldMode::Ramp { rate_v_per_s: 4.0 },
            ..Default::default()
        });
        for k in 0..=10 {
            f.update(&ok(k as f64 * 0.05, 0.0));
        }
        assert_eq!(f.mode(), Mode::Run);
        let pressed = |now| Observed {
            emergency_stop: true,
            // it outranks every other observation, a restart included
            restarted: true,
            ..ok(now, 0.0)
        };
        f.update(&pressed(0.6));
        assert_eq!(f.mode(), Mode::Hold(Reason::EmergencyStop));
        // neutral at once, not ramped, from a valve driven hard
        assert_eq!(f.hold_command(9.0, 0.05), VALVE_NEUTRAL_V);
        f.update(&pressed(2.0));
        assert_eq!(f.mode(), Mode::Hold(Reason::EmergencyStop));
        // released: the usual clean wait before control
        f.update(&ok(2.05, 0.0));
        assert_ne!(f.mode(), Mode::Run);
        for k in 0..=10 {
            f.update(&ok(2.1 + k as f64 * 0.05, 0.0));
        }
        assert_eq!(f.mode(), Mode::Run);
    }

    #[test]
    fn each_fault_holds_in_the_period_it_is_seen_and_names_itself() {
        let t = 0.55;
        let cases: Vec<(Observed, Reason)> = vec![
            (
                Observed {
                    restarted: true,
                    ..ok(t, 0.0)
                },
                Reason::PlantRestart,
            ),
            (
                Observed {
                    feedback_at_s: Some(t - 0.2),
                    new_feedback: false,
                    ..ok(t, 0.0)
                },
                Reason::FeedbackSilent,
            ),
            (ok(t, 5.0), Reason::EncoderJump),
            (
                Observed {
                    motion_flagged: true,
                    ..ok(t, 0.0)
                },
                Reason::MotionInvalid,
            ),
            (
                Observed {
                    motion_at_s: Some(t - 0.3),
                    ..ok(t, 0.0)
                },
                Reason::MotionSilent,
            ),
            (
                Observed {
                    overrun: true,
                    ..ok(t, 0.0)
                },
                Reason::DeadlineOverrun,
            ),
        ];
        for (o, want) in cases {
            let mut f = running();
            let tr = f.update(&o).expect("a transition");
            assert_eq!(
                tr,
                Transition {
                    from: Mode::Run,
                    to: Mode::Hold(want)
                },
                "{o:?}"
            );
        }
    }

    #[test]
    fn a_frozen_encoder_is_caught_while_driving() {
        let mut f = running();
        let mut t = 0.55;
        while t < 1.2 {
            f.update(&Observed {
                driving: true,
                ..ok(t, 0.0)
            });
            t += 0.05;
        }
        assert_eq!(f.mode(), Mode::Hold(Reason::EncoderFrozen));
        // counting while driving is fine
        let mut f = running();
        let mut t = 0.55;
        while t < 1.2 {
            f.update(&Observed {
                driving: true,
                ..ok(t, t)
            });
            t += 0.05;
        }
        assert_eq!(f.mode(), Mode::Run);
    }

    #[test]
    fn resumes_only_after_resume_after_s_of_clean_periods() {
        let mut f = running();
        f.update(&Observed {
            motion_flagged: true,
            ..ok(0.6, 0.0)
        });
        let mut t = 0.65;
        let mut resumed_at = None;
        while t < 2.0 {
            if let Some(tr) = f.update(&ok(t, 0.0)) {
                assert_eq!(tr.to, Mode::Run);
                resumed_at = Some(t);
                break;
            }
            t += 0.05;
        }
        let r = resumed_at.expect("resumed");
        assert!((r - (0.65 + 0.5)).abs() < 1e-9, "{r}");
    }

    #[test]
    fn an_overrun_holds_one_period_and_a_feedback_burst_is_not_a_jump() {
        let mut f = running();
        f.update(&Observed {
            overrun: true,
            ..ok(0.6, 0.0)
        });
        assert_eq!(f.mode(), Mode::Hold(Reason::DeadlineOverrun));
        assert_eq!(f.update(&ok(0.65, 0.0)).map(|t| t.to), Some(Mode::Run));
        // 0.1 rev in 20 ms of plant time at 5 rps, seen 1 ms of runtime after the last one
        let mut f = running();
        f.update(&Observed {
            feedback_time_s: 0.6,
            ..ok(0.6, 0.0)
        });
        f.update(&Observed {
            feedback_time_s: 0.62,
            ..ok(0.601, 0.1)
        });
        assert_eq!(f.mode(), Mode::Run);
    }

    #[test]
    fn a_forged_plant_clock_does_not_excuse_a_jump() {
        // the feedback claims 1e6 s of plant time passed; 50 ms of runtime did: 782 rev is a jump
        let mut f = running();
        f.update(&ok(0.6, 0.0));
        f.update(&Observed {
            feedback_time_s: 1e6,
            ..ok(0.65, 782.0)
        });
        assert_eq!(f.mode(), Mode::Hold(Reason::EncoderJump));
        // and a clock going back is no excuse either
        let mut f = running();
        f.update(&Observed {
            feedback_time_s: -5.0,
            ..ok(0.65, 1.0)
        });
        assert_eq!(f.mode(), Mode::Hold(Reason::EncoderJump));
    }

    #[test]
    fn a_frozen_encoder_holds_until_it_counts_again() {
        let mut f = running();
        let driven = |now: f64| Observed {
            driving: true,
            ..ok(now, 0.0)
        };
        let mut now = 0.6;
        while f.mode() == Mode::Run {
            f.update(&driven(now));
            now += 0.05;
        }
        assert_eq!(f.mode(), Mode::Hold(Reason::EncoderFrozen));
        // neutral (not driven) for 2 s, the encoder still frozen: no resume
        for _ in 0..40 {
            f.update(&ok(now, 0.0));
            now += 0.05;
        }
        assert_eq!(f.mode(), Mode::Hold(Reason::EncoderFrozen));
        // it counts again: the usual resume wait, then Run
        for _ in 0..12 {
            f.update(&ok(now, 0.001));
            now += 0.05;
        }
        assert_eq!(f.mode(), Mode::Run);
    }

    #[test]
    fn a_fault_during_recovery_restarts_the_wait() {
        let mut f = running();
        f.update(&Observed {
            motion_flagged: true,
            ..ok(0.6, 0.0)
        });
        f.update(&ok(0.65, 0.0));
        f.update(&ok(0.9, 0.0));
        f.update(&Observed {
            motion_flagged: true,
            ..ok(0.95, 0.0)
        });
        assert_eq!(f.mode(), Mode::Hold(Reason::MotionInvalid));
        assert!(f.update(&ok(1.0, 0.0)).is_none());
        assert!(f.update(&ok(1.45, 0.0)).is_none());
        assert!(f.update(&ok(1.5, 0.0)).is_some());
    }

    #[test]
    fn hold_goes_neutral_or_ramps() {
        let f = running();
        assert_eq!(f.hold_command(8.0, 0.05), 6.0);
        let r = Failsafe::new(&FailsafeConfig {
            hold: HoldMode::Ramp { rate_v_per_s: 4.0 },
            ..Default::default()
        });
        assert!((r.hold_command(8.0, 0.05) - 7.8).abs() < 1e-12);
        assert!((r.hold_command(6.1, 0.05) - 6.0).abs() < 1e-12);
    }
}
