//! The winch's operating modes and the bumpless transfer between them: what the position
//! controller (MPC or PID) is asked to track. The controller itself, its integral term and the
//! heave predictor run on through every transfer; only the set-point's source changes.
//!
//! ```text
//! AHC      S(i) = ĥ(i) + ℓ + i·v·ts         the heave's preview plus the operator's line, held
//! manual   S(i) = ℓ + i·v·ts                the operator's line alone: the winch does not compensate
//! CT       c(k+1) = c(k) + g (T − T*) ts / M,  S(i) = ĥ(i) + c + i·g (T − T*) ts / M
//!                                           constant tension: the heave compensated (so the cable
//!                                           to a landed payload or a mooring keeps its length), and
//!                                           the line trimmed out while the tension T is above its
//!                                           set-point T* (the tension when CT was entered, unless
//!                                           given), in while below (M = π · 0.4064 m)
//! out(i) = S(i) + o(t + i·ts)               the set-point, with the transfer's offset
//! o(t) = (o₀ + (ȯ₀ + o₀/τ) t) e^{−t/τ}      critically damped from the step o₀ and the rate step ȯ₀
//!                                           the new source would make; τ = 0: abrupt (o ≡ 0)
//! ```
//!
//! At a transfer o₀ = (set-point now) − S_new(0) and ȯ₀ = (its rate now) − Ṡ_new(0), so the set-point
//! keeps its value and its rate and reaches the new source within a few τ; the offset is known in
//! advance, so it is previewed exactly. A rate is the window's first difference, or with a one-sample
//! (held) preview the last sample's backward difference. Commercial AHC winches switch modes the
//! same way (a ramp of the compensation in and out); τ is the configured transfer time. Their
//! constant-tension modes compensate the heave too and trim the line slowly from the load cell:
//! a tension loop alone would need a gain far above what the winch can follow to hold a taut
//! cable to the seabed against metres of heave.

use crate::error::{check_range, ConfigError};
use crate::units::M_PER_REV;
use serde::{Deserialize, Serialize};

/// An operating mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Mode {
    /// The operator's line speed only: no compensation.
    Manual,
    /// Active heave compensation (with the operator's line superposed).
    Ahc,
    /// Constant tension, from the load cell: a payload resting on the seabed, a moored line.
    ConstantTension,
}

impl Mode {
    /// The mode's name in messages and reports.
    pub fn name(self) -> &'static str {
        match self {
            Mode::Manual => "manual",
            Mode::Ahc => "ahc",
            Mode::ConstantTension => "constant_tension",
        }
    }
}

/// How the modes behave (a scenario's or a runtime's `modes`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ModeConfig {
    /// The mode at the start. Default AHC.
    pub initial: Mode,
    /// The transfer's time constant τ [s], in [0, 60] (0: abrupt). Default 1 **[A]**.
    pub transfer_time_s: f64,
    /// Constant tension's gain g [m/s of line per kN of tension error], in (0, 10]. Default 0.05
    /// **[A]**: on 300 m of 12 mm rope (k ≈ 44 kN/m) a tension error decays in about 0.5 s.
    pub tension_gain_mps_per_kn: f64,
    /// Constant tension's set-point T* [N], > 0. Default: the tension when CT is entered.
    pub tension_set_point_n: Option<f64>,
}

impl Default for ModeConfig {
    fn default() -> Self {
        Self {
            initial: Mode::Ahc,
            transfer_time_s: 1.0,
            tension_gain_mps_per_kn: 0.05,
            tension_set_point_n: None,
        }
    }
}

impl ModeConfig {
    /// Checks the fields (paths `modes.*`).
    pub fn validate(&self) -> Result<(), ConfigError> {
        check_range(
            "modes.transfer_time_s",
            self.transfer_time_s,
            (0.0..=60.0).contains(&self.transfer_time_s),
            "in [0, 60] s",
        )?;
        check_range(
            "modes.tension_gain_mps_per_kn",
            self.tension_gain_mps_per_kn,
            self.tension_gain_mps_per_kn > 0.0 && self.tension_gain_mps_per_kn <= 10.0,
            "in (0, 10] m/s per kN",
        )?;
        if let Some(t) = self.tension_set_point_n {
            check_range("modes.tension_set_point_n", t, t > 0.0, "> 0 N")?;
        }
        Ok(())
    }
}

/// What a mode request did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Transfer {
    /// The mode changes at the next [`ModeSwitch::set_points`].
    Accepted,
    /// Already in that mode.
    Unchanged,
    /// Constant tension without a finite tension measurement: the mode stays.
    NoTension,
}

/// The operator's line now: where it is and how fast it moves [rev of drum, rev/s].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Line {
    /// ℓ.
    pub line_rev: f64,
    /// v.
    pub speed_rps: f64,
}

/// The mode state machine and its transfer (module docs). `set_points` never allocates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModeSwitch {
    cfg: ModeConfig,
    mode: Mode,
    requested: Option<Mode>,
    /// Time since the last transfer [s], and the offset's o₀, ȯ₀ then.
    since_s: f64,
    o0: f64,
    do0: f64,
    /// CT's set-point c [rev], its tension set-point T* [N].
    ct_rev: f64,
    ct_tension_n: f64,
    /// The last sample's set-point and heave [rev] (for rates with a one-sample preview), if any.
    last: Option<(f64, f64)>,
    /// Where the winch is and how fast it moves, for a resume after a hold ([`Self::resume_from`]).
    resume: Option<(f64, f64)>,
}

impl ModeSwitch {
    /// A switch starting in the configured initial mode (validated config).
    pub fn new(cfg: &ModeConfig) -> Result<Self, ConfigError> {
        cfg.validate()?;
        Ok(Self {
            cfg: *cfg,
            mode: cfg.initial,
            requested: None,
            since_s: 0.0,
            o0: 0.0,
            do0: 0.0,
            ct_rev: 0.0,
            ct_tension_n: f64::NAN,
            last: None,
            resume: None,
        })
    }

    /// The mode now.
    pub fn mode(&self) -> Mode {
        self.mode
    }

    /// The tension constant tension holds [N], in that mode (`None` in the others): what the
    /// payload damping takes its estimate about then ([`crate::pipeline::ControlLoop::take_tension_about`]).
    pub fn held_tension_n(&self) -> Option<f64> {
        (self.mode == Mode::ConstantTension).then_some(self.ct_tension_n)
    }

    /// Asks for `mode`; it takes effect at the next [`Self::set_points`]. Constant tension needs a
    /// finite `tension_n` now.
    pub fn request(&mut self, mode: Mode, tension_n: f64) -> Transfer {
        if mode == self.requested.unwrap_or(self.mode) {
            return Transfer::Unchanged;
        }
        if mode == Mode::ConstantTension && !tension_n.is_finite() {
            return Transfer::NoTension;
        }
        self.requested = Some(mode);
        Transfer::Accepted
    }

    /// After the loop was held (an emergency stop, a fail-safe hold) with the winch at
    /// `position_rev` moving at `velocity_rps` [rev of drum, rev/s]: the next set-point starts
    /// there, at that speed, and reaches the mode's source with the transfer (τ; 0: at once), so
    /// the winch does not lurch to catch up with what the heave did meanwhile.
    pub fn resume_from(&mut self, position_rev: f64, velocity_rps: f64) {
        if position_rev.is_finite() && velocity_rps.is_finite() {
            self.resume = Some((position_rev, velocity_rps));
        }
    }

    /// The transfer's offset at `t` after it began [rev].
    fn offset(&self, t: f64) -> f64 {
        let tau = self.cfg.transfer_time_s;
        if tau == 0.0 || (self.o0 == 0.0 && self.do0 == 0.0) {
            return 0.0;
        }
        (self.o0 + (self.do0 + self.o0 / tau) * t) * libm::exp(-t / tau)
    }

    /// Source `mode`'s value and rate now [rev, rev/s] from the heave's window (module docs).
    fn source(&self, mode: Mode, heave: &[f64], line: Line, tension_n: f64, ts: f64) -> (f64, f64) {
        match mode {
            Mode::Manual => (line.line_rev, line.speed_rps),
            Mode::Ahc => {
                let rate = match (heave.len(), self.last) {
                    (2.., _) => (heave[1] - heave[0]) / ts,
                    (_, Some((_, h))) => (heave[0] - h) / ts,
                    _ => 0.0,
                };
                (heave[0] + line.line_rev, rate + line.speed_rps)
            }
            Mode::ConstantTension => {
                let (h, dh) = self.source(Mode::Ahc, heave, Line::default(), tension_n, ts);
                (h + self.ct_rev, dh + self.ct_speed(tension_n))
            }
        }
    }

    /// CT's set-point rate g (T − T*) / M [rev/s] (0 without a finite tension).
    fn ct_speed(&self, tension_n: f64) -> f64 {
        let e = tension_n - self.ct_tension_n;
        if e.is_finite() {
            self.cfg.tension_gain_mps_per_kn * 1e-3 * e / M_PER_REV
        } else {
            0.0
        }
    }

    /// The set-points for the controller's window (`out`, as long as `heave`, the heave's preview
    /// [rev]), then one sample of `ts_s` on: the transfer a request asked for happens here.
    pub fn set_points<'a>(
        &mut self,
        heave: &[f64],
        line: Line,
        tension_n: f64,
        ts_s: f64,
        out: &'a mut [f64],
    ) -> &'a [f64] {
        let n = heave.len().min(out.len());
        if n == 0 {
            return &out[..0];
        }
        if self.mode == Mode::ConstantTension && self.ct_tension_n.is_nan() {
            // started in CT: hold where the winch is, at the first finite tension (or the given)
            self.ct_tension_n = self.cfg.tension_set_point_n.unwrap_or(tension_n);
        }
        if let Some(next) = self.requested.take() {
            // the set-point now and its rate, as the old source and the transfer so far make them
            let (s, ds) = self.source(self.mode, heave, line, tension_n, ts_s);
            let (o, d_o) = (self.offset(self.since_s), self.offset_rate(self.since_s));
            let (now, rate) = (s + o, ds + d_o);
            let rate = match self.last {
                Some((prev, _)) if heave.len() < 2 => (now - prev) / ts_s,
                _ => rate,
            };
            if next == Mode::ConstantTension {
                // the trim starts where the set-point is, less the heave CT compensates
                self.ct_rev = now - heave[0];
                self.ct_tension_n = self.cfg.tension_set_point_n.unwrap_or(tension_n);
            }
            self.mode = next;
            let (s_new, ds_new) = self.source(next, heave, line, tension_n, ts_s);
            self.o0 = now - s_new;
            self.do0 = rate - ds_new;
            self.since_s = 0.0;
        }
        if let Some((p, v)) = self.resume.take() {
            let (s_now, ds_now) = self.source(self.mode, heave, line, tension_n, ts_s);
            self.o0 = p - s_now;
            self.do0 = v - ds_now;
            self.since_s = 0.0;
        }
        let trim = self.ct_speed(tension_n);
        for (i, o) in out[..n].iter_mut().enumerate() {
            let t = i as f64 * ts_s;
            let source = match self.mode {
                Mode::Ahc => heave[i] + line.line_rev + t * line.speed_rps,
                Mode::Manual => line.line_rev + t * line.speed_rps,
                Mode::ConstantTension => heave[i] + self.ct_rev + t * trim,
            };
            *o = source + self.offset(self.since_s + t);
        }
        self.last = Some((out[0], heave[0]));
        self.since_s += ts_s;
        if self.mode == Mode::ConstantTension {
            self.ct_rev += trim * ts_s;
        }
        &out[..n]
    }

    /// ȯ(t) = (ȯ₀ − (ȯ₀ + o₀/τ) t/τ) e^{−t/τ} [rev/s].
    fn offset_rate(&self, t: f64) -> f64 {
        let tau = self.cfg.transfer_time_s;
        if tau == 0.0 {
            return 0.0;
        }
        (self.do0 - (self.do0 + self.o0 / tau) * t / tau) * libm::exp(-t / tau)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TS: f64 = 0.05;
    const TENSION: f64 = 9000.0;

    fn heave_at(t: f64) -> f64 {
        1.2 * libm::sin(core::f64::consts::TAU * 0.125 * t)
    }

    /// Runs a switch from `from` to `to` at the heave's fastest instant (t = 8 s: the sine's zero
    /// crossing), the operator paying out 0.1 rev/s, the tension rising 1 kN/s after the switch;
    /// returns the first set-point of every sample.
    fn run(from: Mode, to: Mode, tau: f64, window: usize) -> (Vec<f64>, ModeSwitch) {
        let cfg = ModeConfig {
            initial: from,
            transfer_time_s: tau,
            ..Default::default()
        };
        let mut sw = ModeSwitch::new(&cfg).unwrap();
        let mut out = [0.0; 8];
        let mut heave = [0.0; 8];
        let mut seen = Vec::new();
        for k in 0..400 {
            let t = k as f64 * TS;
            let tension = TENSION + 1000.0 * (t - 8.0).max(0.0);
            if k == 160 {
                assert_eq!(sw.request(to, tension), Transfer::Accepted);
            }
            for (i, h) in heave.iter_mut().enumerate().take(window) {
                *h = heave_at(t + i as f64 * TS);
            }
            let line = Line {
                line_rev: 0.1 * t,
                speed_rps: 0.1,
            };
            let w = sw.set_points(&heave[..window], line, tension, TS, &mut out);
            seen.push(w[0]);
        }
        (seen, sw)
    }

    const ALL: [Mode; 3] = [Mode::Manual, Mode::Ahc, Mode::ConstantTension];

    /// Every transition, with a full and a one-sample preview: the set-point keeps its value and
    /// rate through the transfer (its largest second difference is what the heave and the decay
    /// make), where the abrupt one jumps by up to the heave's amplitude or steps its rate.
    #[test]
    fn every_transfer_is_bumpless_and_an_abrupt_one_is_not() {
        for from in ALL {
            for to in ALL {
                if from == to {
                    continue;
                }
                for window in [8, 1] {
                    let (smooth, sw) = run(from, to, 1.0, window);
                    assert_eq!(sw.mode(), to);
                    let (abrupt, _) = run(from, to, 0.0, window);
                    let jump = |s: &[f64]| {
                        (158..170)
                            .map(|k| (s[k + 1] - 2.0 * s[k] + s[k - 1]).abs())
                            .fold(0.0, f64::max)
                    };
                    let (js, ja) = (jump(&smooth), jump(&abrupt));
                    assert!(js < 0.01, "{from:?} → {to:?} ({window}): {js}");
                    assert!(ja > 3.0 * js, "{from:?} → {to:?} ({window}): {ja} vs {js}");
                }
            }
        }
    }

    /// Within a few τ the set-point is the new source's: the heave plus the line in AHC, the
    /// line in manual, and in CT it pays out at g (T − T*) with T* the tension at the switch.
    #[test]
    fn a_transfer_reaches_the_new_source() {
        let end = 399;
        let t = end as f64 * TS;
        let (s, _) = run(Mode::Manual, Mode::Ahc, 1.0, 8);
        assert!((s[end] - (heave_at(t) + 0.1 * t)).abs() < 1e-3);
        let (s, _) = run(Mode::Ahc, Mode::Manual, 1.0, 8);
        assert!((s[end] - 0.1 * t).abs() < 1e-3);
        let (s, _) = run(Mode::Ahc, Mode::ConstantTension, 1.0, 8);
        // CT compensates the heave, and with T − T* = 1 kN/s × (t − 8 s) its trim's rate grows by
        // g · 1 kN/s per second
        let trim = |k: usize| s[k] - heave_at(k as f64 * TS);
        let rate = (trim(end) - trim(end - 1)) / TS;
        let expected = 0.05 * (t - 8.0 - TS) / M_PER_REV;
        assert!(
            (rate - expected).abs() < 0.01 * expected,
            "{rate} vs {expected}"
        );
    }

    /// Started in CT, the switch holds the tension of its first sample: it compensates the heave,
    /// and with the tension 1 kN above it trims the line out at g · 1 kN.
    #[test]
    fn starting_in_constant_tension_takes_the_first_tension() {
        let cfg = ModeConfig {
            initial: Mode::ConstantTension,
            ..Default::default()
        };
        let mut sw = ModeSwitch::new(&cfg).unwrap();
        let mut out = [0.0; 1];
        let line = Line::default();
        sw.set_points(&[0.5], line, TENSION, TS, &mut out);
        assert_eq!(out[0], 0.5);
        sw.set_points(&[0.5], line, TENSION + 1000.0, TS, &mut out);
        let w = sw.set_points(&[0.5], line, TENSION + 1000.0, TS, &mut out);
        assert!(
            (w[0] - 0.5 - 0.05 * TS / M_PER_REV).abs() < 1e-12,
            "{}",
            w[0]
        );
    }

    /// A resume after a hold starts at the winch, at rest, and reaches the heave within a few τ;
    /// with τ = 0 it jumps to the heave at once.
    #[test]
    fn a_resume_starts_where_the_winch_is() {
        for tau in [1.0, 0.0] {
            let cfg = ModeConfig {
                transfer_time_s: tau,
                ..Default::default()
            };
            let mut sw = ModeSwitch::new(&cfg).unwrap();
            let mut out = [0.0; 8];
            let mut heave = [0.0; 8];
            let mut first = Vec::new();
            for k in 0..200 {
                let t = 8.0 + k as f64 * TS;
                for (i, h) in heave.iter_mut().enumerate() {
                    *h = heave_at(t + i as f64 * TS);
                }
                if k == 0 {
                    sw.resume_from(0.3, 0.0);
                }
                first.push(sw.set_points(&heave, Line::default(), TENSION, TS, &mut out)[0]);
            }
            if tau > 0.0 {
                assert!((first[0] - 0.3).abs() < 1e-12 && (first[1] - first[0]).abs() < 0.01);
            } else {
                assert_eq!(first[0], heave_at(8.0));
            }
            assert!((first[199] - heave_at(8.0 + 199.0 * TS)).abs() < 1e-3);
        }
    }

    #[test]
    fn constant_tension_needs_a_tension_and_a_repeated_request_changes_nothing() {
        let mut sw = ModeSwitch::new(&ModeConfig::default()).unwrap();
        assert_eq!(
            sw.request(Mode::ConstantTension, f64::NAN),
            Transfer::NoTension
        );
        assert_eq!(sw.request(Mode::Ahc, TENSION), Transfer::Unchanged);
        assert_eq!(sw.request(Mode::Manual, TENSION), Transfer::Accepted);
        assert_eq!(sw.request(Mode::Manual, TENSION), Transfer::Unchanged);
        assert_eq!(sw.mode(), Mode::Ahc);
    }

    #[test]
    fn bad_settings_name_the_field() {
        for (c, field) in [
            (
                ModeConfig {
                    transfer_time_s: -1.0,
                    ..Default::default()
                },
                "modes.transfer_time_s",
            ),
            (
                ModeConfig {
                    tension_gain_mps_per_kn: 0.0,
                    ..Default::default()
                },
                "modes.tension_gain_mps_per_kn",
            ),
            (
                ModeConfig {
                    tension_set_point_n: Some(f64::NAN),
                    ..Default::default()
                },
                "modes.tension_set_point_n",
            ),
        ] {
            let e = ModeSwitch::new(&c).unwrap_err().to_string();
            assert!(e.starts_with(field), "{e}");
        }
    }
}
