//! The testbed as thesis ch. 3 identified it: the valve signal goes through a hysteresis band and
//! the deadband into a static, asymmetric velocity curve, followed by first-order velocity
//! dynamics, integration to the motor angle, and encoder quantisation.
//!
//! ```text
//! v  →  u:  τ_s u̇ = v − u              optional spool lag (the PVE actuator), off by default
//! u  →  p = play_h(u)                  hysteresis: p follows u with a backlash of ±h   (§3.4, Fig. 3.9)
//! p  →  s:  ṡ = sat((p − s)/dt, ±3 V/t_r)  optional rate limit of the PVE's spool travel, off by
//!                                        default (the hydraulic plant's servo, valve.rs)
//! s  →  ω_ss(s) = +c₊(s − V_hi)   for s > V_hi                                           (Figs. 3.13, 4.5)
//!                 −ρ·c₊(V_lo − s)  for s < V_lo,   0 inside the deadband [V_lo, V_hi]     (§3.4)
//! τ ω̇ = ω_ss − ω,  1/τ = a = 23.78 rad/s  (eq. 3.3; 50.27 rad/s, the measured −3 dB corner, §3.5)
//! θ̇ = ω,  θ_meas = ⌊θ · 57 600⌋ / 57 600                                               (§3.3)
//! ```
//!
//! The first-order dynamics are integrated exactly over each step with the signal held (so the
//! plant step only sets how finely dither and hysteresis are resolved):
//! ω⁺ = ω_ss + (ω − ω_ss) e^{−a dt},  θ⁺ = θ + ω_ss dt + (ω − ω_ss)(1 − e^{−a dt})/a.
//!
//! Sources and assumptions, per parameter, are on [`IdentifiedParams`]. The dither of §3.4 (50 Hz,
//! 0.3 V peak) is not part of the plant: the controller's valve output adds it, and it reduces the
//! effect of the play exactly as on the testbed — when its peak exceeds h it sweeps the band, leaving
//! a residual of max(0, h − 0.3 V).

use super::Plant;
use heavecomp_core::error::ConfigError;
use heavecomp_core::units::{self, ENCODER_COUNTS_PER_REV};
use heavecomp_core::valve::curve::THESIS_POSITIVE_CURVE;
use heavecomp_core::valve::Table;
use serde::{Deserialize, Serialize};

/// The testbed's loop latency [s]: the delay between the controller's sample and its valve command
/// on the myRIO (§4.3 gives the 50 ms sample, not when in it the valve was written). It is not part of
/// the plant: a run applies it as its `command_delay_s`. **Identified from Fig. 4.10** (§4.3.5): the P
/// and PD overshoots (0.155, 0.037 rev) need it, and 30 ms fits both, so those two rows calibrate it;
/// the PID's overshoot, which it was not fitted on, validates it. It is in the closed loop only: the
/// same lag in the valve's path would have taken ch. 3's open-loop step fit to a pole of about
/// 13 rad/s, not eq. 3.3's 23.78 (docs/analysis/step_response.py). The reproduction runs every
/// closed-loop testbed run with it, and the reconstructed cases are calibrated with it
/// (`examples/calibrate_cases.rs`).
pub const TESTBED_LATENCY_S: f64 = 0.03;

/// Parameters of the identified plant.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct IdentifiedParams {
    /// Lower deadband edge V_lo [V], in (3, 6). Default 5.37 (identified, §3.4).
    pub deadband_low_v: f64,
    /// Upper deadband edge V_hi [V], in (6, 9). Default 7.125 (identified, §3.4).
    pub deadband_high_v: f64,
    /// Positive-side static curve c₊: `[volts past V_hi, rps]`, increasing. Default
    /// [`THESIS_POSITIVE_CURVE`] (Figs. 3.13, 4.5; intermediate points assumed, see there).
    pub positive_curve: Vec<[f64; 2]>,
    /// Negative-side speed relative to the positive side at the same voltage past the edge, ρ, in
    /// (0, 2]. Default 0.92 — **fitted on Table 4.1** (so that table calibrates it): the thesis
    /// says only that the negative direction is slower than the TF, including in the linear
    /// region (§4.4.1, Fig. 4.5), and that the MPC's largest errors on the 0.1 Hz sine are its lag
    /// there. That lag sets the floor Table 4.1's error falls to at small R (0.0158 rev at R 0.5;
    /// 0.032 with ρ = 0.85, which the play cannot lower); with the weighting's ¼ kept, ρ = 0.92
    /// fits the table best (log-rms 0.18 against 0.30 at 0.85; `docs/analysis/mpc_weights.py`).
    /// Consistent with §3.5's frequency response if its sweep was centred on neutral: a gain
    /// (1 + ρ)/2 × the TF's, 1.08/1.12 → ρ ≈ 0.92.
    pub negative_speed_ratio: f64,
    /// Velocity pole a [rad/s], > 0. Default 23.78 (eq. 3.3); the measured frequency response
    /// puts the −3 dB corner at 50.27 rad/s (§3.5).
    pub pole_rad_s: f64,
    /// Half-width h of the valve hysteresis (play on the signal) [V], ≥ 0. Default 0.33 —
    /// **assumed**: the thesis shows the band (Fig. 3.9) and that 0.3 V dither reduces but does not
    /// remove it (§3.4, Fig. 3.11) but gives no width.
    pub hysteresis_v: f64,
    /// The spool's first-order lag τ_s [s], in (0, 1], between the valve signal and the play: the
    /// PVE actuator moves the spool in tens of milliseconds, so it filters the 50 Hz dither before
    /// the deadband. Default none — the thesis identified no such lag (its step fit folds every
    /// lag into the velocity pole); **assumed** when set (the hydraulic plant's PVE: 0.028 s).
    pub spool_time_constant_s: Option<f64>,
    /// Time for the spool's full travel, neutral to end (3 V of signal), at its rate limit t_r
    /// [s], in (0, 1], after the play: the spool is at most 3 V/t_r from where it was a second ago.
    /// Default none — the thesis identified no such limit; **assumed** when set (a PVEH's reaction
    /// time, neutral to full travel, is 0.12 / 0.15 / 0.23 s min / rated / max, hydraulics.md
    /// §5.2 [M]; the hydraulic plant's servo runs at 0.12 s). The play comes first, as in the
    /// hydraulic plant's valve, so the dither still sweeps the play as the thesis applied it.
    pub spool_full_travel_s: Option<f64>,
    /// Encoder resolution [counts/rev], ≥ 1. Default 57 600 (§3.3). 0 disables quantisation.
    pub encoder_counts_per_rev: f64,
    /// Initial motor position [rev]. Default 0.
    pub initial_position_rev: f64,
}

impl Default for IdentifiedParams {
    fn default() -> Self {
        Self {
            deadband_low_v: 5.37,
            deadband_high_v: 7.125,
            positive_curve: THESIS_POSITIVE_CURVE.to_vec(),
            negative_speed_ratio: 0.92,
            pole_rad_s: heavecomp_core::model::THESIS_CORNER_RAD_S,
            hysteresis_v: 0.33,
            spool_time_constant_s: None,
            spool_full_travel_s: None,
            encoder_counts_per_rev: ENCODER_COUNTS_PER_REV,
            initial_position_rev: 0.0,
        }
    }
}

/// The identified plant, built from validated [`IdentifiedParams`].
#[derive(Debug, Clone)]
pub struct IdentifiedPlant {
    p: IdentifiedParams,
    curve: Table,
    /// The spool's largest speed [V/s]: 3 V / t_r, if its travel is rate-limited.
    spool_rate_v_per_s: Option<f64>,
}

/// State of the identified plant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IdentifiedState {
    /// Motor angle [rev].
    pub theta_rev: f64,
    /// Motor velocity [rev/s].
    pub omega_rps: f64,
    /// Output of the hysteresis play: the signal the spool's servo follows [V].
    pub play_v: f64,
    /// The spool's position, as signal [V]: the play's output, rate-limited if the plant limits it.
    pub spool_v: f64,
    /// The lagged valve signal u [V] (the valve signal itself without a spool lag).
    pub signal_v: f64,
}

impl IdentifiedPlant {
    /// Validates the parameters (paths `plant.*`).
    pub fn new(p: &IdentifiedParams) -> Result<Self, ConfigError> {
        let check = heavecomp_core::error::check_range;
        check(
            "plant.deadband_low_v",
            p.deadband_low_v,
            p.deadband_low_v > 3.0 && p.deadband_low_v < 6.0,
            "in (3, 6) V",
        )?;
        check(
            "plant.deadband_high_v",
            p.deadband_high_v,
            p.deadband_high_v > 6.0 && p.deadband_high_v < 9.0,
            "in (6, 9) V",
        )?;
        check(
            "plant.negative_speed_ratio",
            p.negative_speed_ratio,
            p.negative_speed_ratio > 0.0 && p.negative_speed_ratio <= 2.0,
            "in (0, 2]",
        )?;
        check("plant.pole_rad_s", p.pole_rad_s, p.pole_rad_s > 0.0, "> 0")?;
        check(
            "plant.hysteresis_v",
            p.hysteresis_v,
            p.hysteresis_v >= 0.0 && p.hysteresis_v < 1.0,
            "in [0, 1) V",
        )?;
        // the spool's optional lag and travel time share one range
        for (field, seconds) in [
            ("plant.spool_time_constant_s", p.spool_time_constant_s),
            ("plant.spool_full_travel_s", p.spool_full_travel_s),
        ] {
            if let Some(t) = seconds {
                check(field, t, t > 0.0 && t <= 1.0, "in (0, 1] s")?;
            }
        }
        check(
            "plant.encoder_counts_per_rev",
            p.encoder_counts_per_rev,
            p.encoder_counts_per_rev == 0.0 || p.encoder_counts_per_rev >= 1.0,
            "0 (off) or >= 1",
        )?;
        check(
            "plant.initial_position_rev",
            p.initial_position_rev,
            true,
            "finite",
        )?;
        let curve = Table::new("plant.positive_curve", &p.positive_curve)?;
        if curve.eval(0.0).abs() > 1e-12 {
            return Err(ConfigError::Inconsistent {
                field: "plant.positive_curve",
                reason: format!(
                    "must give 0 rps at the deadband edge, gives {}",
                    curve.eval(0.0)
                ),
            });
        }
        let full_travel_v = units::VALVE_MAX_V - units::VALVE_NEUTRAL_V;
        Ok(Self {
            p: p.clone(),
            curve,
            spool_rate_v_per_s: p.spool_full_travel_s.map(|t_r| full_travel_v / t_r),
        })
    }

    /// The parameters.
    pub fn params(&self) -> &IdentifiedParams {
        &self.p
    }

    /// Steady-state velocity for a spool-side signal `s` [V] (the static curve with the deadband).
    #[inline]
    pub fn steady_velocity_rps(&self, s: f64) -> f64 {
        if s > self.p.deadband_high_v {
            self.curve.eval(s - self.p.deadband_high_v)
        } else if s < self.p.deadband_low_v {
            -self.p.negative_speed_ratio * self.curve.eval(self.p.deadband_low_v - s)
        } else {
            0.0
        }
    }
}

impl Plant for IdentifiedPlant {
    type State = IdentifiedState;

    fn initial_state(&self) -> IdentifiedState {
        IdentifiedState {
            theta_rev: self.p.initial_position_rev,
            omega_rps: 0.0,
            play_v: units::VALVE_NEUTRAL_V,
            spool_v: units::VALVE_NEUTRAL_V,
            signal_v: units::VALVE_NEUTRAL_V,
        }
    }

    #[inline]
    fn step(&self, x: &mut IdentifiedState, valve_v: f64, dt_s: f64) {
        x.signal_v = match self.p.spool_time_constant_s {
            // exact for the signal held over the step
            Some(tau) => valve_v + (x.signal_v - valve_v) * (-dt_s / tau).exp(),
            None => valve_v,
        };
        let (u, h) = (x.signal_v, self.p.hysteresis_v);
        if u > x.play_v + h {
            x.play_v = u - h;
        } else if u < x.play_v - h {
            x.play_v = u + h;
        }
        x.spool_v = match self.spool_rate_v_per_s {
            Some(rate) => x.spool_v + (x.play_v - x.spool_v).clamp(-rate * dt_s, rate * dt_s),
            None => x.play_v,
        };
        let w_ss = self.steady_velocity_rps(x.spool_v);
        let a = self.p.pole_rad_s;
        let one_minus_e = -(-a * dt_s).exp_m1();
        let dw = x.omega_rps - w_ss;
        x.theta_rev += w_ss * dt_s + dw * one_minus_e / a;
        x.omega_rps = w_ss + dw * (1.0 - one_minus_e);
    }

    fn position_rev(&self, x: &IdentifiedState) -> f64 {
        x.theta_rev
    }

    fn velocity_rps(&self, x: &IdentifiedState) -> f64 {
        x.omega_rps
    }

    fn measured_position_rev(&self, x: &IdentifiedState) -> f64 {
        let n = self.p.encoder_counts_per_rev;
        if n == 0.0 {
            x.theta_rev
        } else {
            (x.theta_rev * n).floor() / n
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plant() -> IdentifiedPlant {
        IdentifiedPlant::new(&IdentifiedParams::default()).unwrap()
    }

    fn settle(p: &IdentifiedPlant, v: f64) -> IdentifiedState {
        let mut x = p.initial_state();
        for _ in 0..2000 {
            p.step(&mut x, v, 1e-3);
        }
        x
    }

    #[test]
    fn the_spool_lag_filters_the_dither_before_the_play() {
        // 50 Hz, 0.3 V dither on a signal 0.1 V past the play's reach: without a lag the play
        // sees the full swing; a 28 ms lag passes |1/(1 + jωτ)| = 0.11 of it
        let lagged = IdentifiedPlant::new(&IdentifiedParams {
            spool_time_constant_s: Some(0.028),
            ..Default::default()
        })
        .unwrap();
        let swing = |p: &IdentifiedPlant| {
            let mut x = p.initial_state();
            let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
            for k in 0..4000 {
                let t = k as f64 * 1e-4;
                let v = 6.5 + 0.3 * (std::f64::consts::TAU * 50.0 * t).sin();
                p.step(&mut x, v, 1e-4);
                if t > 0.3 {
                    (lo, hi) = (lo.min(x.signal_v), hi.max(x.signal_v));
                }
            }
            hi - lo
        };
        let (raw, filtered) = (swing(&plant()), swing(&lagged));
        assert!((raw - 0.6).abs() < 1e-3, "{raw}");
        let gain = 1.0 / (1.0 + (std::f64::consts::TAU * 50.0 * 0.028f64).powi(2)).sqrt();
        assert!(
            (filtered / raw - gain).abs() < 0.01,
            "{filtered} vs {}",
            gain * raw
        );
    }

    #[test]
    fn the_spool_travels_at_most_at_its_rate_limit_after_the_play() {
        // a 3 V step past the play: with t_r = 0.2 s the spool covers 15 V/s · 0.1 s = 1.5 V in
        // 0.1 s and arrives at the play's output (9 − h) after 0.2 s · (3 − h)/3
        let limited = IdentifiedPlant::new(&IdentifiedParams {
            spool_full_travel_s: Some(0.2),
            ..Default::default()
        })
        .unwrap();
        let mut x = limited.initial_state();
        for _ in 0..100 {
            limited.step(&mut x, 9.0, 1e-3);
        }
        assert!((x.play_v - (9.0 - 0.33)).abs() < 1e-12, "{}", x.play_v);
        assert!((x.spool_v - 7.5).abs() < 1e-9, "{}", x.spool_v);
        for _ in 0..100 {
            limited.step(&mut x, 9.0, 1e-3);
        }
        assert!((x.spool_v - (9.0 - 0.33)).abs() < 1e-12, "{}", x.spool_v);
        // stepping down to 8.5 V with the dither (0.3 V peak): the play stops at the dither's low
        // peak plus h, 8.2 + 0.33, and the spool, at most 1.5 mV a step, gets there too
        for k in 0..1000 {
            let t = k as f64 * 1e-4;
            limited.step(
                &mut x,
                8.5 + 0.3 * (std::f64::consts::TAU * 50.0 * t).sin(),
                1e-4,
            );
        }
        assert!((x.spool_v - (8.2 + 0.33)).abs() < 1e-9, "{}", x.spool_v);
    }

    #[test]
    fn neutral_signal_holds_position() {
        let p = plant();
        let x = settle(&p, 6.0);
        assert_eq!(x.theta_rev, 0.0);
        // anywhere inside the deadband (beyond the play) also holds
        let x = settle(&p, 5.5);
        assert_eq!(x.omega_rps, 0.0);
    }

    #[test]
    fn steady_speed_follows_the_identified_curve() {
        let p = plant();
        // 0.5 V past the upper edge, beyond the play: 0.5 · 1.1193 rps (linear region, §3.5)
        let v = 7.125 + 0.5 + 0.33;
        let x = settle(&p, v);
        assert!((x.omega_rps - 0.5 * 1.1193).abs() < 1e-3, "{}", x.omega_rps);
        // negative side is slower by the ratio
        let x = settle(&p, 5.37 - 0.5 - 0.33);
        assert!(
            (x.omega_rps + IdentifiedParams::default().negative_speed_ratio * 0.5 * 1.1193).abs()
                < 1e-3,
            "{}",
            x.omega_rps
        );
    }

    #[test]
    fn velocity_rises_with_the_identified_pole() {
        let p = plant();
        let mut x = p.initial_state();
        let v = 7.125 + 0.5 + 0.33;
        let target = p.steady_velocity_rps(v - 0.33);
        let tau_steps = (1.0f64 / 23.78 / 1e-4).round() as usize;
        for _ in 0..tau_steps {
            p.step(&mut x, v, 1e-4);
        }
        let frac = x.omega_rps / target;
        assert!((frac - (1.0 - (-1.0f64).exp())).abs() < 5e-3, "{frac}");
    }

    #[test]
    fn position_integrates_velocity_exactly() {
        // the exact step gives the same result for one step of 10 ms or ten of 1 ms
        let p = plant();
        let (mut a, mut b) = (p.initial_state(), p.initial_state());
        p.step(&mut a, 8.5, 1e-2);
        for _ in 0..10 {
            p.step(&mut b, 8.5, 1e-3);
        }
        assert!(
            (a.theta_rev - b.theta_rev).abs() < 1e-12 && (a.omega_rps - b.omega_rps).abs() < 1e-12
        );
    }

    #[test]
    fn hysteresis_is_a_play_on_the_signal() {
        let p = plant();
        let mut x = p.initial_state();
        p.step(&mut x, 8.0, 1e-3);
        assert!((x.spool_v - (8.0 - 0.33)).abs() < 1e-12);
        p.step(&mut x, 7.5, 1e-3); // inside the band: no change
        assert!((x.spool_v - 7.67).abs() < 1e-12);
    }

    #[test]
    fn encoder_quantises_to_57600_counts() {
        let p = plant();
        let x = IdentifiedState {
            theta_rev: 1.0 / 57600.0 * 10.7,
            omega_rps: 0.0,
            play_v: 6.0,
            spool_v: 6.0,
            signal_v: 6.0,
        };
        assert_eq!(p.measured_position_rev(&x), 10.0 / 57600.0);
    }

    #[test]
    fn bad_parameters_name_the_field() {
        let error = |p: IdentifiedParams| IdentifiedPlant::new(&p).unwrap_err().to_string();
        assert_eq!(
            error(IdentifiedParams {
                pole_rad_s: -3.0,
                ..Default::default()
            }),
            "plant.pole_rad_s = -3 is out of range: must be > 0"
        );
        for (p, field) in [
            (
                IdentifiedParams {
                    deadband_high_v: 5.9,
                    ..Default::default()
                },
                "plant.deadband_high_v",
            ),
            (
                IdentifiedParams {
                    spool_time_constant_s: Some(0.0),
                    ..Default::default()
                },
                "plant.spool_time_constant_s",
            ),
            (
                IdentifiedParams {
                    spool_full_travel_s: Some(f64::NAN),
                    ..Default::default()
                },
                "plant.spool_full_travel_s",
            ),
        ] {
            let e = error(p);
            assert!(e.starts_with(field), "{e}");
        }
    }
}
