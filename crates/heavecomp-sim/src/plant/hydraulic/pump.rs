//! Eaton PVM141 load-sensing pump (thesis §5.3; hydraulics.md §5.4, §6).
//!
//! **Ideal** (the thesis's model, "an ideal hydraulic flow source utilizing a PID controller to
//! maintain a pressure drop across the simulation valve", eq. 5.3 — here the ideal that PID aims
//! at; hydraulics.md §6 model A): the pump holds p_P = p_LS + Δp_m, capped by the cut-off and by the
//! maximum flow, so the metering-in flow is
//!
//! ```text
//! Δp_in = min(Δp_m, p_cut − p_LS),   q_in = min(orifice(A_in, Δp_in), q_max)
//! ```
//!
//! **Dynamic** (the thesis's future work 2, §6.4; hydraulics.md §6 model B [A]): a P-line volume and a
//! displacement fraction ε driven by the LS compensator, with a damping term on ṗ_P:
//!
//! ```text
//! ṗ_P = E(p_P)/V_P · (ε q_max − q_valve)
//! ε̇   = sat(K_c (p_LS + Δp_m − p_P) − K_c τ_d ṗ_P,  −1/τ_down, +1/τ_up),   ε ∈ [0, 1]
//! K_c = ω_p² V_P / (E_l q_max),  τ_d = 2ζ/ω_p;   above p_cut the compensator destrokes at 1/τ_down
//! ```
//!
//! p_LS is the pressure of the work port the spool feeds (the LS line is vented to tank with the
//! spool in neutral, as on a closed-centre PVG), so the standby pressure is the margin.

use heavecomp_core::error::ConfigError;
use serde::{Deserialize, Serialize};

use super::check::{check, positive};

/// Which pump model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PumpModel {
    /// The thesis's: a flow source holding the margin across the metering edge.
    #[default]
    Ideal,
    /// P-line pressure and swash-plate states with an LS compensator.
    Dynamic,
}

/// Pump parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PumpParams {
    /// Model. Default `ideal` (thesis §5.3).
    pub model: PumpModel,
    /// LS margin Δp_m [bar], > 0. Default 20 **[A]** (hydraulics.md §5.4; consistent with the
    /// 0.723 cm² "to T" area passing 243 L/min at 20 bar, §4.4).
    pub margin_bar: f64,
    /// Maximum flow q_max [L/min], > 0. Default 243 (PVM141 specification, §5.3).
    pub max_flow_lpm: f64,
    /// Pressure cut-off p_cut [bar], > margin. Default 345 (5000 psi, §5.3).
    pub cutoff_bar: f64,
    /// P-line volume V_P [L], > 0 (dynamic model). Default 1.5 **[A]** (hydraulics.md §3.3).
    pub line_volume_l: f64,
    /// Stroke-up time, 0 → full displacement [s], > 0 (dynamic). Default 0.1 **[A]** (§6).
    pub stroke_up_s: f64,
    /// Stroke-down time [s], > 0 (dynamic). Default 0.04 **[A]** (§6).
    pub stroke_down_s: f64,
    /// Bandwidth ω_p/2π of the margin loop [Hz], > 0 (dynamic). Default 8 **[A]** (§6: 5–15 Hz).
    pub bandwidth_hz: f64,
    /// Damping ratio ζ of the margin loop, > 0 (dynamic). Default 0.7 **[A]**.
    pub damping_ratio: f64,
}

impl Default for PumpParams {
    fn default() -> Self {
        Self {
            model: PumpModel::Ideal,
            margin_bar: 20.0,
            max_flow_lpm: 243.0,
            cutoff_bar: 345.0,
            line_volume_l: 1.5,
            stroke_up_s: 0.1,
            stroke_down_s: 0.04,
            bandwidth_hz: 8.0,
            damping_ratio: 0.7,
        }
    }
}

/// The validated pump.
#[derive(Debug, Clone)]
pub struct Pump {
    /// Model.
    pub model: PumpModel,
    /// Margin [Pa].
    pub margin: f64,
    /// Maximum flow [m³/s].
    pub q_max: f64,
    /// Cut-off [Pa].
    pub cutoff: f64,
    /// P-line volume [m³].
    pub volume: f64,
    up: f64,
    down: f64,
    k_c: f64,
    tau_d: f64,
}

impl Pump {
    /// Validates the parameters (paths `plant.pump.*`); `e_l` is the liquid bulk modulus [Pa].
    pub fn new(p: &PumpParams, e_l: f64) -> Result<Self, ConfigError> {
        positive("plant.pump.margin_bar", p.margin_bar)?;
        positive("plant.pump.max_flow_lpm", p.max_flow_lpm)?;
        check(
            "plant.pump.cutoff_bar",
            p.cutoff_bar,
            p.cutoff_bar > p.margin_bar,
            "> margin_bar",
        )?;
        positive("plant.pump.line_volume_l", p.line_volume_l)?;
        positive("plant.pump.stroke_up_s", p.stroke_up_s)?;
        positive("plant.pump.stroke_down_s", p.stroke_down_s)?;
        positive("plant.pump.bandwidth_hz", p.bandwidth_hz)?;
        positive("plant.pump.damping_ratio", p.damping_ratio)?;
        let q_max = p.max_flow_lpm / 60_000.0;
        let volume = p.line_volume_l * 1e-3;
        let w = core::f64::consts::TAU * p.bandwidth_hz;
        Ok(Self {
            model: p.model,
            margin: p.margin_bar * 1e5,
            q_max,
            cutoff: p.cutoff_bar * 1e5,
            volume,
            up: 1.0 / p.stroke_up_s,
            down: 1.0 / p.stroke_down_s,
            k_c: w * w * volume / (e_l * q_max),
            tau_d: 2.0 * p.damping_ratio / w,
        })
    }

    /// Ideal model: the metering-in pressure drop for a load-sense pressure `p_ls` [Pa].
    #[inline]
    pub fn ideal_drop(&self, p_ls: f64) -> f64 {
        self.margin.min(self.cutoff - p_ls)
    }

    /// Dynamic model: ε̇ for pump pressure `p_p`, its rate `dp_p`, load sense `p_ls` and
    /// displacement `eps`.
    #[inline]
    pub fn stroke_rate(&self, p_p: f64, dp_p: f64, p_ls: f64, eps: f64) -> f64 {
        let mut r = if p_p > self.cutoff {
            -self.down
        } else {
            (self.k_c * (p_ls + self.margin - p_p - self.tau_d * dp_p)).clamp(-self.down, self.up)
        };
        if (eps <= 0.0 && r < 0.0) || (eps >= 1.0 && r > 0.0) {
            r = 0.0;
        }
        r
    }
}
