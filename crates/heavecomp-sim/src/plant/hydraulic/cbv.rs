//! Counter-balance valve on the load-holding line B (thesis §5.5.1, Fig. 5.28; hydraulics.md §7).
//!
//! It sits between the motor port (pressure p_B) and the valve's work port (p_Bv), piloted from
//! line A. Lowering (the load driving the motor, pushing oil out of its B port) must open the
//! poppet; hoisting flows through the free-flow check in parallel.
//!
//! ```text
//! p_e  = (p_B − R_back p_Bv) + R p_A                      force balance [MW-CBV-IL, SH-legacy-POCV]
//! c_ss = clamp((p_e − p_set)/Δp_reg, 0, 1),   τ_c ċ = c_ss − c             poppet opening fraction
//! q_cbv   = orifice(A_leak + c A_max, p_B − p_Bv)         motor → valve
//! q_check = orifice(A_ck · clamp((p_Bv − p_B − p_ck)/Δp_ck, 0, 1), p_Bv − p_B)    valve → motor
//! ```
//!
//! The thesis used a Rexroth VBSN-12A "(Model: 04.52.25-03-57-20-00)" [45] but printed none of its
//! settings; every default below is an **assumption** from hydraulics.md §7.4. The valve is taken
//! as flange-mounted on the motor **[A]**: the motor-side volume is the motor port's, line A's hose
//! is on the valve side.

use heavecomp_core::error::ConfigError;
use serde::{Deserialize, Serialize};

use super::check::{check, non_negative, positive};

/// Counter-balance valve parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CbvParams {
    /// Fit the valve. Default false (the thesis's unloaded simulator has none).
    pub enabled: bool,
    /// Pilot ratio R, > 0. Default 4 **[A]** (§7.4; typical 3:1–4:1).
    pub pilot_ratio: f64,
    /// Setting p_set [bar], > 0. Default 184 **[A]**: 1.3 × the 141 bar of 1800 N·m (§7.2).
    pub setting_bar: f64,
    /// Regulation range Δp_reg, crack to fully open [bar], > 0. Default 20 **[A]**.
    pub regulation_bar: f64,
    /// Fully open area A_max [cm²], > 0. Default 0.6 **[A]** (≈ 10 bar at 120 L/min).
    pub area_max_cm2: f64,
    /// Back-pressure ratio R_back (1 non-vented, 0 vented), in [0, 1]. Default 1 **[A]**.
    pub back_pressure_ratio: f64,
    /// Poppet time constant τ_c [s], > 0. Default 0.010 **[A]** (Hopsan default).
    pub time_constant_s: f64,
    /// Free-flow check cracking pressure p_ck [bar], ≥ 0. Default 2 **[A]**.
    pub check_cracking_bar: f64,
    /// Pressure over cracking at which the check is fully open Δp_ck [bar], > 0. Default 1 **[A]**.
    pub check_regulation_bar: f64,
    /// Fully open check area [cm²], > 0. Default 1.0 **[A]**.
    pub check_area_cm2: f64,
}

impl Default for CbvParams {
    fn default() -> Self {
        Self {
            enabled: false,
            pilot_ratio: 4.0,
            setting_bar: 184.0,
            regulation_bar: 20.0,
            area_max_cm2: 0.6,
            back_pressure_ratio: 1.0,
            time_constant_s: 0.010,
            check_cracking_bar: 2.0,
            check_regulation_bar: 1.0,
            check_area_cm2: 1.0,
        }
    }
}

/// The validated counter-balance valve.
#[derive(Debug, Clone)]
pub struct Cbv {
    ratio: f64,
    set: f64,
    reg: f64,
    /// Fully open area [m²].
    pub a_max: f64,
    back: f64,
    /// Poppet time constant [s].
    pub tau: f64,
    ck: f64,
    ck_reg: f64,
    /// Fully open check area [m²].
    pub a_check: f64,
}

impl Cbv {
    /// Validates the parameters (paths `plant.cbv.*`).
    pub fn new(p: &CbvParams) -> Result<Self, ConfigError> {
        positive("plant.cbv.pilot_ratio", p.pilot_ratio)?;
        positive("plant.cbv.setting_bar", p.setting_bar)?;
        positive("plant.cbv.regulation_bar", p.regulation_bar)?;
        positive("plant.cbv.area_max_cm2", p.area_max_cm2)?;
        check(
            "plant.cbv.back_pressure_ratio",
            p.back_pressure_ratio,
            (0.0..=1.0).contains(&p.back_pressure_ratio),
            "in [0, 1]",
        )?;
        positive("plant.cbv.time_constant_s", p.time_constant_s)?;
        non_negative("plant.cbv.check_cracking_bar", p.check_cracking_bar)?;
        positive("plant.cbv.check_regulation_bar", p.check_regulation_bar)?;
        positive("plant.cbv.check_area_cm2", p.check_area_cm2)?;
        Ok(Self {
            ratio: p.pilot_ratio,
            set: p.setting_bar * 1e5,
            reg: p.regulation_bar * 1e5,
            a_max: p.area_max_cm2 * 1e-4,
            back: p.back_pressure_ratio,
            tau: p.time_constant_s,
            ck: p.check_cracking_bar * 1e5,
            ck_reg: p.check_regulation_bar * 1e5,
            a_check: p.check_area_cm2 * 1e-4,
        })
    }

    /// Steady poppet opening fraction c_ss for motor-side `p_m`, valve-side `p_v` and pilot
    /// `p_x` pressures.
    #[inline]
    pub fn target_opening(&self, p_m: f64, p_v: f64, p_x: f64) -> f64 {
        let p_e = p_m - self.back * p_v + self.ratio * p_x;
        ((p_e - self.set) / self.reg).clamp(0.0, 1.0)
    }

    /// Open area of the free-flow check [m²] (without leakage).
    #[inline]
    pub fn check_area(&self, p_m: f64, p_v: f64) -> f64 {
        self.a_check * ((p_v - p_m - self.ck) / self.ck_reg).clamp(0.0, 1.0)
    }
}
