//! Non-linear gain correction, deadband correction and signal clamp (thesis §4.3.1, Fig. 4.4).

use super::curve::thesis_gain_table;
use super::dither::Dither;
use super::table::Table;
use crate::error::{finite, ConfigError};
use crate::units::{VALVE_MAX_V, VALVE_MIN_V, VALVE_NEUTRAL_V};
use alloc::format;
use alloc::vec::Vec;
use serde::{Deserialize, Serialize};

/// Deadband correction (thesis §4.3.1): for the voltage v_in into the block,
///
/// ```text
/// |v_in| < zero_band_v  →  v_out = neutral_v            (6 V)
/// v_in > 0              →  v_out = v_in + upper_edge_v  (7.14 V)
/// v_in < 0              →  v_out = v_in + lower_edge_v  (5.34 V)
/// ```
///
/// The thesis identified the deadband as 5.37–7.125 V (§3.4) and used 5.34–7.14 V, slightly wider, so
/// that any non-zero command moves the motor (§4.3.1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DeadbandCorrection {
    /// Upper deadband edge added to positive commands [V]. Default 7.14 (§4.3.1).
    pub upper_edge_v: f64,
    /// Lower deadband edge added to negative commands [V]. Default 5.34 (§4.3.1).
    pub lower_edge_v: f64,
    /// Commands smaller than this in magnitude give the neutral signal [V], ≥ 0. Default 0.005.
    pub zero_band_v: f64,
}

impl Default for DeadbandCorrection {
    fn default() -> Self {
        Self {
            upper_edge_v: 7.14,
            lower_edge_v: 5.34,
            zero_band_v: 0.005,
        }
    }
}

impl DeadbandCorrection {
    /// Checks the fields: VALVE_MIN_V < lower ≤ 6 ≤ upper < VALVE_MAX_V, zero band ≥ 0.
    pub fn validate(&self) -> Result<(), ConfigError> {
        finite("valve.deadband.upper_edge_v", self.upper_edge_v)?;
        finite("valve.deadband.lower_edge_v", self.lower_edge_v)?;
        crate::error::non_negative("valve.deadband.zero_band_v", self.zero_band_v)?;
        if !(VALVE_NEUTRAL_V..VALVE_MAX_V).contains(&self.upper_edge_v) {
            return Err(ConfigError::OutOfRange {
                field: "valve.deadband.upper_edge_v",
                value: self.upper_edge_v,
                bound: "in [6, 9) V",
            });
        }
        if !(self.lower_edge_v > VALVE_MIN_V && self.lower_edge_v <= VALVE_NEUTRAL_V) {
            return Err(ConfigError::OutOfRange {
                field: "valve.deadband.lower_edge_v",
                value: self.lower_edge_v,
                bound: "in (3, 6] V",
            });
        }
        Ok(())
    }

    /// Applies the correction (no clamp).
    #[inline]
    pub fn apply(&self, v_in: f64) -> f64 {
        if libm::fabs(v_in) < self.zero_band_v {
            VALVE_NEUTRAL_V
        } else if v_in > 0.0 {
            v_in + self.upper_edge_v
        } else {
            v_in + self.lower_edge_v
        }
    }
}

/// Configuration of the valve-signal chain shared by all controllers.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ValveCorrectionConfig {
    /// Apply the non-linear gain correction. Default true (§4.3.1).
    pub gain_correction: bool,
    /// Gain correction table, `[model volts, volts past the deadband edge]`, strictly increasing.
    /// Default: built from the identified curve ([`thesis_gain_table`]).
    pub gain_table: Vec<[f64; 2]>,
    /// Deadband correction. Default: the valve's own edges where the plant is known (the
    /// simulator takes its hydraulic plant's, as the thesis's simulator did, §5.4), else the
    /// thesis's 5.34–7.14 V ([`DeadbandCorrection::default`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub deadband: Option<DeadbandCorrection>,
    /// Dither added at the valve signal rate.
    pub dither: Dither,
}

impl Default for ValveCorrectionConfig {
    fn default() -> Self {
        Self {
            gain_correction: true,
            gain_table: thesis_gain_table(),
            deadband: None,
            dither: Dither::default(),
        }
    }
}

/// The correction chain, built from a validated [`ValveCorrectionConfig`].
#[derive(Debug, Clone)]
pub struct ValveCorrection {
    gain: Option<Table>,
    deadband: DeadbandCorrection,
    dither: Dither,
}

impl ValveCorrection {
    /// Validates the configuration and builds the lookup table (the only allocation).
    pub fn new(cfg: &ValveCorrectionConfig) -> Result<Self, ConfigError> {
        let deadband = cfg.deadband.unwrap_or_default();
        deadband.validate()?;
        cfg.dither.validate()?;
        let gain = if cfg.gain_correction {
            let t = Table::new("valve.gain_table", &cfg.gain_table)?;
            let at_zero = t.eval(0.0);
            if libm::fabs(at_zero) > 1e-9 {
                return Err(ConfigError::Inconsistent {
                    field: "valve.gain_table",
                    reason: format!("must map 0 model volts to 0 V, maps it to {at_zero}"),
                });
            }
            Some(t)
        } else {
            None
        };
        Ok(Self {
            gain,
            deadband,
            dither: cfg.dither,
        })
    }

    /// Non-linear gain correction: model volts → volts past the deadband edge.
    #[inline]
    pub fn gain_correct(&self, model_v: f64) -> f64 {
        match &self.gain {
            Some(t) => t.eval(model_v),
            None => model_v,
        }
    }

    /// Controller output (model volts) → valve signal [V] at the controller rate, clamped to 3–9 V.
    /// A non-finite input gives the neutral 6 V.
    #[inline]
    pub fn valve_signal(&self, model_v: f64) -> f64 {
        if !model_v.is_finite() {
            return VALVE_NEUTRAL_V;
        }
        clamp_signal(self.deadband.apply(self.gain_correct(model_v)))
    }

    /// The signal sent to the valve at time `t_s`: the controller-rate signal plus dither, clamped.
    #[inline]
    pub fn with_dither(&self, valve_v: f64, t_s: f64) -> f64 {
        clamp_signal(valve_v + self.dither.value(t_s))
    }

    /// The dither in use.
    pub fn dither(&self) -> Dither {
        self.dither
    }
}

/// Clamps to the PVG-120 signal range 3–9 V (12 V supply, thesis §3.3).
#[inline]
pub fn clamp_signal(v: f64) -> f64 {
    v.clamp(VALVE_MIN_V, VALVE_MAX_V)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn deadband_correction_is_the_thesis_rule() {
        let d = DeadbandCorrection::default();
        assert_eq!(d.apply(0.004), 6.0);
        assert_eq!(d.apply(-0.004), 6.0);
        assert!((d.apply(0.5) - 7.64).abs() < 1e-12);
        assert!((d.apply(-0.5) - 4.84).abs() < 1e-12);
    }

    #[test]
    fn chain_clamps_to_the_signal_range_and_is_safe_on_nan() {
        let v = ValveCorrection::new(&ValveCorrectionConfig::default()).unwrap();
        assert_eq!(v.valve_signal(100.0), 9.0);
        assert_eq!(v.valve_signal(-100.0), 3.0);
        assert_eq!(v.valve_signal(f64::NAN), 6.0);
        assert_eq!(v.valve_signal(0.0), 6.0);
        for k in 0..1000 {
            let s = v.with_dither(8.9, k as f64 * 1e-3);
            assert!((3.0..=9.0).contains(&s));
        }
    }

    #[test]
    fn gain_correction_lowers_large_commands() {
        let v = ValveCorrection::new(&ValveCorrectionConfig::default()).unwrap();
        // 2 rps demanded → 1 V past the edge → 8.14 V (Fig. 4.5)
        let u = 2.0 / crate::model::THESIS_GAIN_RPS_PER_V;
        assert!((v.valve_signal(u) - 8.14).abs() < 1e-12);
        let off = ValveCorrection::new(&ValveCorrectionConfig {
            gain_correction: false,
            ..Default::default()
        })
        .unwrap();
        assert!((off.valve_signal(u) - (u + 7.14)).abs() < 1e-12);
    }

    #[test]
    fn bad_config_names_the_field() {
        let cfg = ValveCorrectionConfig {
            deadband: Some(DeadbandCorrection {
                upper_edge_v: 9.5,
                ..Default::default()
            }),
            ..Default::default()
        };
        let e = ValveCorrection::new(&cfg).unwrap_err();
        assert!(e.to_string().contains("valve.deadband.upper_edge_v"), "{e}");
        let cfg = ValveCorrectionConfig {
            gain_table: alloc::vec![[-1.0, -0.5], [1.0, 1.5]],
            ..Default::default()
        };
        assert!(ValveCorrection::new(&cfg)
            .unwrap_err()
            .to_string()
            .contains("0 model volts"));
    }
}
