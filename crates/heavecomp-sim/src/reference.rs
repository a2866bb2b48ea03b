//! What the winch is asked to do: a position set-point (closed loop) or a valve-signal profile
//! (open loop, for identification).
//!
//! Heave records become motor set-points through the drum (thesis §4.4.2, Figs. 4.12–4.15 plot both
//! axes): r [rev] = heave [m] / (π · 0.4064 m). **Sign convention:** positive heave is the ship (the
//! winch) moving **up**; to keep the payload still the winch must then pay line **out** by the same
//! amount, and positive motor rotation pays out (lowers the load relative to the winch; the thesis's
//! §5.5.2 calls positive angular position slope "lowering the load"). So r = +heave / (π D).

use crate::cases::ThesisCase;
use crate::error::SimError;
use crate::sea::SeaState;
use heavecomp_core::units::{m_to_rev, VALVE_MAX_V, VALVE_MIN_V};
use heavecomp_core::ConfigError;
use serde::{Deserialize, Serialize};

/// The drive of a run (`{"kind": "sine", ...}` etc.).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum ReferenceConfig {
    /// r(t) = offset + A sin(2π f t) (thesis §4.4.1: 2 rev peak, 0.1–0.2 Hz).
    Sine {
        /// Frequency f [Hz], in (0, 1/(2 ts)). Default 0.1 (thesis Table 4.1).
        #[serde(default = "sine_freq_hz")]
        freq_hz: f64,
        /// Peak amplitude A [rev]. Default 2 (thesis §4.4.1).
        #[serde(default = "two")]
        amplitude_rev: f64,
        /// Offset [rev]. Default 0.
        #[serde(default)]
        offset_rev: f64,
    },
    /// r(t) = 0 before `at_s`, `amplitude_rev` after (thesis §4.3.5, Fig. 4.10).
    Step {
        /// Step height [rev]. Default 1.
        #[serde(default = "one")]
        amplitude_rev: f64,
        /// Step time [s], ≥ 0. Default 1.
        #[serde(default = "one")]
        at_s: f64,
    },
    /// A heave record (ship/winch vertical motion, positive up), converted through the drum and
    /// linearly interpolated to the controller sample times; held at its last value past its end.
    Heave {
        /// Sample times [s], strictly increasing.
        t_s: Vec<f64>,
        /// Heave [m], positive up.
        heave_m: Vec<f64>,
    },
    /// A reconstructed thesis test case ([`crate::cases`]), as heave through the drum.
    Case {
        /// Which case.
        case: ThesisCase,
        /// The noisy variant (20 Hz, 0.05 m peak). Default false.
        #[serde(default)]
        noise: bool,
    },
    /// The winch's vertical motion in a sea state ([`crate::sea`]), through the drum.
    Sea(SeaState),
    /// Open loop: the valve signal steps through `levels_v`, each held `hold_s` (thesis §3.5: step
    /// responses for the transfer-function fit).
    VoltageSteps {
        /// Signal levels [V], each in [3, 9].
        levels_v: Vec<f64>,
        /// Time at each level [s], > 0.
        hold_s: f64,
    },
    /// Open loop: a stepped sine sweep v(t) = offset + A sin(2π fᵢ t′) for each frequency in turn,
    /// `cycles` whole periods each, t′ restarting at 0 in each segment (thesis §3.5: 0.275 V peak,
    /// 0.1–10 Hz, for the frequency response).
    VoltageSweep {
        /// Centre of the sine [V].
        offset_v: f64,
        /// Peak amplitude A [V], > 0. The signal stays within [3, 9] V.
        amplitude_v: f64,
        /// Frequencies [Hz], each > 0.
        freqs_hz: Vec<f64>,
        /// Whole periods per frequency, ≥ 1. Default 5.
        #[serde(default = "five")]
        cycles: usize,
        /// Each segment lasts at least this long (more whole periods) [s], ≥ 0. Default 0.
        #[serde(default)]
        min_segment_s: f64,
    },
    /// Open loop (no controller): the valve signal holds `low_v` for `hold_s`, ramps to `high_v`
    /// over `ramp_s` and back over `ramp_s` (thesis §3.4, Fig. 3.8: 3 → 9 → 3 V, 60 s each way).
    VoltageRamp {
        /// Low end [V]. Default 3.
        #[serde(default = "three")]
        low_v: f64,
        /// High end [V]. Default 9.
        #[serde(default = "nine")]
        high_v: f64,
        /// Duration of each ramp [s], > 0. Default 60.
        #[serde(default = "sixty")]
        ramp_s: f64,
        /// Initial hold at `low_v` [s], ≥ 0. Default 0.
        #[serde(default)]
        hold_s: f64,
    },
}

fn one() -> f64 {
    1.0
}
fn three() -> f64 {
    3.0
}
fn nine() -> f64 {
    9.0
}
fn sixty() -> f64 {
    60.0
}
fn five() -> usize {
    5
}

impl Default for ReferenceConfig {
    fn default() -> Self {
        ReferenceConfig::Sine {
            freq_hz: sine_freq_hz(),
            amplitude_rev: two(),
            offset_rev: 0.0,
        }
    }
}

fn sine_freq_hz() -> f64 {
    0.1
}

fn two() -> f64 {
    2.0
}

/// The reference of a run, ready for the runner.
#[derive(Debug, Clone, PartialEq)]
pub enum Drive {
    /// Position set-points [rev] at the controller sample times k·ts, k = 0 … n + preview − 1.
    SetPoint(Vec<f64>),
    /// Open-loop valve signal [V] as a function of time.
    Valve(ValveProfile),
}

/// An open-loop valve-signal profile.
#[derive(Debug, Clone, PartialEq)]
pub enum ValveProfile {
    /// Hold, ramp up, ramp down.
    Ramp {
        /// Low end [V].
        low_v: f64,
        /// High end [V].
        high_v: f64,
        /// Each ramp [s].
        ramp_s: f64,
        /// Initial hold [s].
        hold_s: f64,
    },
    /// Held levels.
    Steps {
        /// Levels [V].
        levels_v: Vec<f64>,
        /// Hold per level [s].
        hold_s: f64,
    },
    /// Stepped sine sweep; `segments` holds (start time, frequency) per segment.
    Sweep {
        /// Centre [V].
        offset_v: f64,
        /// Peak amplitude [V].
        amplitude_v: f64,
        /// (segment start [s], frequency [Hz]).
        segments: Vec<(f64, f64)>,
        /// End of the last segment [s].
        end_s: f64,
    },
}

impl ValveProfile {
    /// The signal at time `t_s` [V].
    #[inline]
    pub fn at(&self, t_s: f64) -> f64 {
        match self {
            ValveProfile::Ramp {
                low_v,
                high_v,
                ramp_s,
                hold_s,
            } => {
                let t = t_s - hold_s;
                let span = high_v - low_v;
                if t <= 0.0 {
                    *low_v
                } else if t <= *ramp_s {
                    low_v + span * t / ramp_s
                } else if t <= 2.0 * ramp_s {
                    high_v - span * (t - ramp_s) / ramp_s
                } else {
                    *low_v
                }
            }
            ValveProfile::Steps { levels_v, hold_s } => {
                let i = ((t_s / hold_s).max(0.0) as usize).min(levels_v.len() - 1);
                levels_v[i]
            }
            ValveProfile::Sweep {
                offset_v,
                amplitude_v,
                segments,
                end_s,
            } => {
                if t_s >= *end_s {
                    return *offset_v;
                }
                let i = segments
                    .partition_point(|&(start, _)| start <= t_s)
                    .saturating_sub(1);
                let (start, f) = segments[i];
                offset_v + amplitude_v * (std::f64::consts::TAU * f * (t_s - start)).sin()
            }
        }
    }

    /// Total length of the profile [s].
    pub fn length_s(&self) -> f64 {
        match self {
            ValveProfile::Ramp { ramp_s, hold_s, .. } => hold_s + 2.0 * ramp_s,
            ValveProfile::Steps { levels_v, hold_s } => levels_v.len() as f64 * hold_s,
            ValveProfile::Sweep { end_s, .. } => *end_s,
        }
    }
}

impl ReferenceConfig {
    /// Short name for reports.
    pub fn name(&self) -> &'static str {
        match self {
            ReferenceConfig::Sine { .. } => "sine",
            ReferenceConfig::Step { .. } => "step",
            ReferenceConfig::Heave { .. } => "heave",
            ReferenceConfig::Case { .. } => "case",
            ReferenceConfig::Sea(_) => "sea",
            ReferenceConfig::VoltageRamp { .. } => "voltage-ramp",
            ReferenceConfig::VoltageSteps { .. } => "voltage-steps",
            ReferenceConfig::VoltageSweep { .. } => "voltage-sweep",
        }
    }

    /// Natural duration of the reference, if it has one (a record's length, a ramp's length).
    pub fn natural_duration_s(&self) -> Option<f64> {
        match self {
            ReferenceConfig::Case { case, .. } => Some(case.duration_s()),
            ReferenceConfig::Heave { t_s, .. } => match (t_s.first(), t_s.last()) {
                (Some(a), Some(b)) => Some(b - a),
                _ => None,
            },
            r if r.is_open_loop() => r.valve_profile().ok().flatten().map(|p| p.length_s()),
            _ => None,
        }
    }

    /// The reference's own scoring window, if it has one (the thesis cases, §4.3.2).
    pub fn natural_score_window_s(&self) -> Option<(f64, f64)> {
        match self {
            ReferenceConfig::Case { case, .. } => Some(case.score_window_s()),
            _ => None,
        }
    }

    /// Validates and samples the reference at `n` controller instants k·ts (k = 0 … n−1).
    pub fn build(&self, ts_s: f64, n: usize) -> Result<Drive, SimError> {
        match self {
            ReferenceConfig::Sine {
                freq_hz,
                amplitude_rev,
                offset_rev,
            } => {
                let nyquist = 0.5 / ts_s;
                if !(freq_hz.is_finite() && *freq_hz > 0.0 && *freq_hz < nyquist) {
                    return Err(ConfigError::Inconsistent {
                        field: "reference.freq_hz",
                        reason: format!(
                            "{freq_hz} Hz is out of range: must be > 0 and below the controller's Nyquist frequency {nyquist} Hz"
                        ),
                    }
                    .into());
                }
                finite("reference.amplitude_rev", *amplitude_rev)?;
                finite("reference.offset_rev", *offset_rev)?;
                let w = std::f64::consts::TAU * freq_hz * ts_s;
                Ok(Drive::SetPoint(
                    (0..n)
                        .map(|k| offset_rev + amplitude_rev * (w * k as f64).sin())
                        .collect(),
                ))
            }
            ReferenceConfig::Step {
                amplitude_rev,
                at_s,
            } => {
                finite("reference.amplitude_rev", *amplitude_rev)?;
                if !(at_s.is_finite() && *at_s >= 0.0) {
                    return Err(ConfigError::OutOfRange {
                        field: "reference.at_s",
                        value: *at_s,
                        bound: ">= 0",
                    }
                    .into());
                }
                Ok(Drive::SetPoint(
                    (0..n)
                        .map(|k| {
                            if k as f64 * ts_s >= *at_s {
                                *amplitude_rev
                            } else {
                                0.0
                            }
                        })
                        .collect(),
                ))
            }
            ReferenceConfig::Heave { t_s, heave_m } => {
                Ok(Drive::SetPoint(resample_heave(t_s, heave_m, ts_s, n)?))
            }
            ReferenceConfig::Case { case, noise } => Ok(Drive::SetPoint(
                case.heave_m(*noise, ts_s, n)?
                    .into_iter()
                    .map(m_to_rev)
                    .collect(),
            )),
            ReferenceConfig::Sea(sea) => Ok(Drive::SetPoint(
                sea.winch_motion_m(ts_s, n)?
                    .into_iter()
                    .map(m_to_rev)
                    .collect(),
            )),
            ReferenceConfig::VoltageRamp { .. }
            | ReferenceConfig::VoltageSteps { .. }
            | ReferenceConfig::VoltageSweep { .. } => Ok(Drive::Valve(
                self.valve_profile()?.expect("open-loop reference"),
            )),
        }
    }

    /// The same reference without its sensor noise, if it has any (a noisy thesis case): what the
    /// heave really was, against which the load's own motion is scored.
    pub fn noise_free(&self) -> Option<ReferenceConfig> {
        match self {
            ReferenceConfig::Case { case, noise: true } => Some(ReferenceConfig::Case {
                case: *case,
                noise: false,
            }),
            _ => None,
        }
    }

    /// Whether the reference drives the valve directly (no controller).
    pub fn is_open_loop(&self) -> bool {
        matches!(
            self,
            ReferenceConfig::VoltageRamp { .. }
                | ReferenceConfig::VoltageSteps { .. }
                | ReferenceConfig::VoltageSweep { .. }
        )
    }

    /// The validated open-loop valve profile (`None` for a set-point reference).
    pub fn valve_profile(&self) -> Result<Option<ValveProfile>, SimError> {
        let signal = |field: &'static str, v: f64| -> Result<(), SimError> {
            if v.is_finite() && (VALVE_MIN_V..=VALVE_MAX_V).contains(&v) {
                Ok(())
            } else {
                Err(ConfigError::OutOfRange {
                    field,
                    value: v,
                    bound: "in [3, 9] V",
                }
                .into())
            }
        };
        let positive = |field: &'static str, v: f64| -> Result<(), SimError> {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(ConfigError::OutOfRange {
                    field,
                    value: v,
                    bound: "> 0",
                }
                .into())
            }
        };
        Ok(Some(match self {
            ReferenceConfig::VoltageRamp {
                low_v,
                high_v,
                ramp_s,
                hold_s,
            } => {
                signal("reference.low_v", *low_v)?;
                signal("reference.high_v", *high_v)?;
                if low_v >= high_v {
                    return Err(ConfigError::Inconsistent {
                        field: "reference.low_v",
                        reason: format!("low_v = {low_v} must be below high_v = {high_v}"),
                    }
                    .into());
                }
                positive("reference.ramp_s", *ramp_s)?;
                if !(hold_s.is_finite() && *hold_s >= 0.0) {
                    return Err(ConfigError::OutOfRange {
                        field: "reference.hold_s",
                        value: *hold_s,
                        bound: ">= 0",
                    }
                    .into());
                }
                ValveProfile::Ramp {
                    low_v: *low_v,
                    high_v: *high_v,
                    ramp_s: *ramp_s,
                    hold_s: *hold_s,
                }
            }
            ReferenceConfig::VoltageSteps { levels_v, hold_s } => {
                if levels_v.is_empty() {
                    return Err(SimError::Data {
                        field: "reference.levels_v",
                        reason: "needs at least one level".into(),
                    });
                }
                for v in levels_v {
                    signal("reference.levels_v", *v)?;
                }
                positive("reference.hold_s", *hold_s)?;
                ValveProfile::Steps {
                    levels_v: levels_v.clone(),
                    hold_s: *hold_s,
                }
            }
            ReferenceConfig::VoltageSweep {
                offset_v,
                amplitude_v,
                freqs_hz,
                cycles,
                min_segment_s,
            } => {
                positive("reference.amplitude_v", *amplitude_v)?;
                signal("reference.offset_v", offset_v - amplitude_v)?;
                signal("reference.offset_v", offset_v + amplitude_v)?;
                if freqs_hz.is_empty() || *cycles == 0 {
                    return Err(SimError::Data {
                        field: "reference.freqs_hz",
                        reason: "needs at least one frequency and one cycle".into(),
                    });
                }
                let mut t = 0.0;
                let mut segments = Vec::with_capacity(freqs_hz.len());
                for f in freqs_hz {
                    positive("reference.freqs_hz", *f)?;
                    segments.push((t, *f));
                    let n = (*cycles as f64).max((min_segment_s * f).ceil());
                    t += n / f;
                }
                ValveProfile::Sweep {
                    offset_v: *offset_v,
                    amplitude_v: *amplitude_v,
                    segments,
                    end_s: t,
                }
            }
            _ => return Ok(None),
        }))
    }
}

fn finite(field: &'static str, v: f64) -> Result<(), SimError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(ConfigError::NotFinite { field, value: v }.into())
    }
}

/// The largest heave a record may hold [m] (**assumed**: twice the crest of the largest measured
/// ocean waves, ~25 m; a ship heaves less than the sea). Anything beyond is a corrupt record or a
/// missing-value marker, not motion.
pub const MAX_HEAVE_M: f64 = 50.0;

/// Checks a heave record and resamples it, through the drum, to `n` instants k·ts measured from the
/// record's first sample (linear interpolation; the last value is held past the end).
pub fn resample_heave(
    t_s: &[f64],
    heave_m: &[f64],
    ts_s: f64,
    n: usize,
) -> Result<Vec<f64>, SimError> {
    let data = |field, reason: String| SimError::Data { field, reason };
    if t_s.len() != heave_m.len() {
        return Err(data(
            "reference.heave_m",
            format!("has {} samples but t_s has {}", heave_m.len(), t_s.len()),
        ));
    }
    if t_s.len() < 2 {
        return Err(data(
            "reference.t_s",
            format!("needs at least 2 samples, got {}", t_s.len()),
        ));
    }
    for (i, (&t, &h)) in t_s.iter().zip(heave_m).enumerate() {
        if !t.is_finite() {
            return Err(data("reference.t_s", format!("sample {i} is {t}")));
        }
        if !h.is_finite() {
            return Err(data(
                "reference.heave_m",
                format!("sample {i} (t = {t} s) is {h}"),
            ));
        }
        if h.abs() > MAX_HEAVE_M {
            return Err(data(
                "reference.heave_m",
                format!(
                    "sample {i} (t = {t} s) is {h} m: not a ship's heave (|heave| <= {MAX_HEAVE_M} m)"
                ),
            ));
        }
        if i > 0 && t <= t_s[i - 1] {
            return Err(data(
                "reference.t_s",
                format!(
                    "time must increase: sample {i} has t = {t} s after {} s",
                    t_s[i - 1]
                ),
            ));
        }
    }
    let t0 = t_s[0];
    let mut j = 0;
    Ok((0..n)
        .map(|k| {
            let t = t0 + k as f64 * ts_s;
            while j + 2 < t_s.len() && t > t_s[j + 1] {
                j += 1;
            }
            let h = if t >= t_s[t_s.len() - 1] {
                heave_m[heave_m.len() - 1]
            } else {
                let a = ((t - t_s[j]) / (t_s[j + 1] - t_s[j])).clamp(0.0, 1.0);
                heave_m[j] + a * (heave_m[j + 1] - heave_m[j])
            };
            m_to_rev(h)
        })
        .collect())
}

/// A reference's set-point as a time series (`heavecomp scenario export`).
#[derive(Debug, Clone, PartialEq)]
pub struct SetPointSeries {
    /// t = k·ts [s].
    pub time_s: Vec<f64>,
    /// Set-point [rev].
    pub reference_rev: Vec<f64>,
}

/// The set-point of a reference at t = k·ts for k = 0…n−1; `None` for an open-loop valve profile.
pub fn set_point_series(
    r: &ReferenceConfig,
    ts_s: f64,
    n: usize,
) -> Result<Option<SetPointSeries>, SimError> {
    Ok(match r.build(ts_s, n)? {
        Drive::SetPoint(rev) => Some(SetPointSeries {
            time_s: (0..n).map(|k| k as f64 * ts_s).collect(),
            reference_rev: rev,
        }),
        Drive::Valve(_) => None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn heave_becomes_revolutions_through_the_drum() {
        let r = resample_heave(&[0.0, 1.0, 2.0], &[0.0, 1.2767, 0.0], 0.25, 10).unwrap();
        assert!((r[4] - 1.0).abs() < 1e-4, "{r:?}");
        assert!((r[2] - 0.5).abs() < 1e-4);
        assert_eq!(r[9], 0.0); // held past the end
    }

    #[test]
    fn bad_heave_records_say_what_and_where() {
        let e = resample_heave(&[0.0, 1.0, 1.0], &[0.0, 0.1, 0.2], 0.05, 5).unwrap_err();
        assert_eq!(
            e.to_string(),
            "reference.t_s: time must increase: sample 2 has t = 1 s after 1 s"
        );
        let e = resample_heave(&[0.0, 1.0], &[0.0, f64::NAN], 0.05, 5).unwrap_err();
        assert!(e.to_string().contains("sample 1 (t = 1 s) is NaN"), "{e}");
        assert!(resample_heave(&[0.0], &[0.0], 0.05, 5).is_err());
        assert!(resample_heave(&[0.0, 1.0], &[0.0], 0.05, 5).is_err());
    }

    #[test]
    fn sine_above_nyquist_is_rejected() {
        let e = ReferenceConfig::Sine {
            freq_hz: 12.0,
            amplitude_rev: 1.0,
            offset_rev: 0.0,
        }
        .build(0.05, 10)
        .unwrap_err();
        assert!(
            e.to_string()
                .starts_with("reference.freq_hz: 12 Hz is out of range"),
            "{e}"
        );
        assert!(ReferenceConfig::Sine {
            freq_hz: -0.1,
            amplitude_rev: 1.0,
            offset_rev: 0.0
        }
        .build(0.05, 10)
        .is_err());
    }

    #[test]
    fn voltage_ramp_is_3_9_3() {
        let Drive::Valve(p) = ReferenceConfig::VoltageRamp {
            low_v: 3.0,
            high_v: 9.0,
            ramp_s: 60.0,
            hold_s: 0.0,
        }
        .build(0.05, 1)
        .unwrap() else {
            panic!()
        };
        assert_eq!(p.at(0.0), 3.0);
        assert_eq!(p.at(30.0), 6.0);
        assert_eq!(p.at(60.0), 9.0);
        assert_eq!(p.at(90.0), 6.0);
        assert_eq!(p.length_s(), 120.0);
    }
}
