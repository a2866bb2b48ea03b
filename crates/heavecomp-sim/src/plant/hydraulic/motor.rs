//! Black Bruin BB4-800 radial-piston motor (thesis §5.1; hydraulics.md §8).
//!
//! ```text
//! D = V_rev / 2π                                                     (0.8 L/rev → 1.2732e-4 m³/rad)
//! q_li = C_im (p_A − p_B) ν_ref/ν          internal (cross-port) leakage, laminar [SH-legacy-motor]
//! q_le,A = C_em p_A,  q_le,B = C_em p_B      external (case) leakage to drain, C_em = k_em C_im
//! q_A = D ω + q_li + q_le,A   (drawn from line A),   q_B = D ω + q_li − q_le,B   (delivered to B)
//! T_hyd = D (p_A − p_B)
//! T_f = √(2e)(T_brk − T_C) e^{−(ω/ω_St)²} ω/ω_St + T_C tanh(ω/ω_C) + f ω       [MW-RotFriction]
//!       ω_St = √2 ω_brk,  ω_C = ω_brk/10
//!       T_C = T_C0 + (1 − η_hm) D |Δp|,  T_brk = T_brk0 + (1 − η_start) D |Δp|      (§8.4 [A])
//! ```
//!
//! The thesis identified its five friction values from a ramp (Figs. 5.4–5.6) but did not print
//! them; what it shows is the friction torque reaching ≈ 600 N·m at 4.2 rps on the unloaded motor
//! (Fig. 5.6). The defaults are chosen to pass through that point; the split between Coulomb,
//! Stribeck and viscous terms is **assumed**.

use heavecomp_core::error::ConfigError;
use serde::{Deserialize, Serialize};

use super::check::{check, non_negative, positive};

/// Motor parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MotorParams {
    /// Displacement [L/rev], > 0. Default 0.8 (BB4-800 design guide, §5.1).
    pub displacement_l_per_rev: f64,
    /// Rotor inertia [kg·m²], > 0. Default 0.60 (design guide, §5.1).
    pub inertia_kg_m2: f64,
    /// Internal leakage coefficient C_im at the reference viscosity [m³/(s·Pa)], ≥ 0. Default
    /// 2.0e-12 **[A]**: η_V = 0.97 at 200 bar and 100 rpm (hydraulics.md §8.3; the design-guide
    /// curve of Fig. 5.3 is not readable).
    pub internal_leakage_m3_per_s_pa: f64,
    /// External leakage as a fraction of the internal coefficient, k_em, ≥ 0. Default 0.2 **[A]**
    /// (hydraulics.md §8.3: 0.1–0.3).
    pub external_leakage_ratio: f64,
    /// Viscosity at which the leakage coefficient holds [cSt], > 0. Default 46.
    pub leakage_reference_viscosity_cst: f64,
    /// Coulomb friction at zero pressure T_C0 [N·m], ≥ 0. Default 40 **[A]** (§8.4: 20–40).
    pub coulomb_nm: f64,
    /// Breakaway friction at zero pressure T_brk0 [N·m], ≥ coulomb_nm. Default 60 **[A]**.
    pub breakaway_nm: f64,
    /// Speed of the breakaway peak ω_brk [rad/s], > 0. Default 0.1 **[A]** (§8.4: 0.05–0.1).
    pub breakaway_speed_rad_s: f64,
    /// Viscous friction f [N·m·s/rad], ≥ 0. Default 20.3 **[A]**: with the Coulomb terms this puts
    /// the unloaded friction at ≈ 600 N·m at 4.2 rps (Fig. 5.6).
    pub viscous_nm_s_per_rad: f64,
    /// Running hydro-mechanical efficiency η_hm (pressure-proportional Coulomb loss), in (0, 1].
    /// Default 0.96 **[A]** (§8.4).
    pub mechanical_efficiency: f64,
    /// Starting-torque efficiency η_start, in (0, η_hm]. Default 0.92 **[A]** (§8.4).
    pub starting_efficiency: f64,
}

impl Default for MotorParams {
    fn default() -> Self {
        Self {
            displacement_l_per_rev: 0.8,
            inertia_kg_m2: 0.60,
            internal_leakage_m3_per_s_pa: 2.0e-12,
            external_leakage_ratio: 0.2,
            leakage_reference_viscosity_cst: 46.0,
            coulomb_nm: 40.0,
            breakaway_nm: 60.0,
            breakaway_speed_rad_s: 0.1,
            viscous_nm_s_per_rad: 20.3,
            mechanical_efficiency: 0.96,
            starting_efficiency: 0.92,
        }
    }
}

/// The validated motor.
#[derive(Debug, Clone)]
pub struct Motor {
    /// Displacement per radian D [m³/rad].
    pub d: f64,
    /// Inertia [kg·m²].
    pub j: f64,
    /// Internal leakage coefficient at the oil's viscosity [m³/(s·Pa)].
    pub c_im: f64,
    /// External leakage coefficient [m³/(s·Pa)].
    pub c_em: f64,
    t_c0: f64,
    t_brk0: f64,
    w_st: f64,
    w_c: f64,
    f: f64,
    loss_run: f64,
    loss_start: f64,
}

/// √(2e), the Stribeck term's normalisation (its peak is at ω = ω_brk).
const SQRT_2E: f64 = 2.331_643_981_597_124;

impl Motor {
    /// Validates the parameters (paths `plant.motor.*`) at the oil viscosity `nu` [m²/s].
    pub fn new(p: &MotorParams, nu: f64) -> Result<Self, ConfigError> {
        positive(
            "plant.motor.displacement_l_per_rev",
            p.displacement_l_per_rev,
        )?;
        positive("plant.motor.inertia_kg_m2", p.inertia_kg_m2)?;
        non_negative(
            "plant.motor.internal_leakage_m3_per_s_pa",
            p.internal_leakage_m3_per_s_pa,
        )?;
        non_negative(
            "plant.motor.external_leakage_ratio",
            p.external_leakage_ratio,
        )?;
        positive(
            "plant.motor.leakage_reference_viscosity_cst",
            p.leakage_reference_viscosity_cst,
        )?;
        non_negative("plant.motor.coulomb_nm", p.coulomb_nm)?;
        check(
            "plant.motor.breakaway_nm",
            p.breakaway_nm,
            p.breakaway_nm >= p.coulomb_nm,
            ">= coulomb_nm",
        )?;
        positive("plant.motor.breakaway_speed_rad_s", p.breakaway_speed_rad_s)?;
        non_negative("plant.motor.viscous_nm_s_per_rad", p.viscous_nm_s_per_rad)?;
        check(
            "plant.motor.mechanical_efficiency",
            p.mechanical_efficiency,
            p.mechanical_efficiency > 0.0 && p.mechanical_efficiency <= 1.0,
            "in (0, 1]",
        )?;
        check(
            "plant.motor.starting_efficiency",
            p.starting_efficiency,
            p.starting_efficiency > 0.0 && p.starting_efficiency <= p.mechanical_efficiency,
            "in (0, mechanical_efficiency]",
        )?;
        let c_im = p.internal_leakage_m3_per_s_pa * (p.leakage_reference_viscosity_cst * 1e-6 / nu);
        Ok(Self {
            d: p.displacement_l_per_rev * 1e-3 / core::f64::consts::TAU,
            j: p.inertia_kg_m2,
            c_im,
            c_em: p.external_leakage_ratio * c_im,
            t_c0: p.coulomb_nm,
            t_brk0: p.breakaway_nm,
            w_st: core::f64::consts::SQRT_2 * p.breakaway_speed_rad_s,
            w_c: p.breakaway_speed_rad_s / 10.0,
            f: p.viscous_nm_s_per_rad,
            loss_run: 1.0 - p.mechanical_efficiency,
            loss_start: 1.0 - p.starting_efficiency,
        })
    }

    /// Friction torque [N·m] opposing ω at speed `w` [rad/s] and port pressure difference `dp` [Pa].
    #[inline]
    pub fn friction(&self, w: f64, dp: f64) -> f64 {
        let t_hyd = self.d * dp.abs();
        let t_c = self.t_c0 + self.loss_run * t_hyd;
        let t_brk = (self.t_brk0 + self.loss_start * t_hyd).max(t_c);
        let r = w / self.w_st;
        SQRT_2E * (t_brk - t_c) * (-r * r).exp() * r + t_c * (w / self.w_c).tanh() + self.f * w
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn motor() -> Motor {
        Motor::new(&MotorParams::default(), 46e-6).unwrap()
    }

    #[test]
    fn displacement_and_torque_constant_match_the_thesis_rig() {
        let m = motor();
        assert!((m.d - 1.2732e-4).abs() < 1e-8);
        // 1800 N·m needs 141 bar (hydraulics.md §7.2)
        assert!((1800.0 / m.d / 1e5 - 141.4).abs() < 0.2);
    }

    #[test]
    fn unloaded_friction_is_about_600_nm_at_4_2_rps() {
        // Fig. 5.6; on the unloaded motor Δp is the friction itself, so solve T = T_f(ω, T/D)
        let m = motor();
        let w = 4.2 * core::f64::consts::TAU;
        let mut t = 500.0;
        for _ in 0..50 {
            t = m.friction(w, t / m.d);
        }
        assert!((t - 600.0).abs() < 30.0, "{t}");
    }

    #[test]
    fn friction_is_odd_and_peaks_at_breakaway() {
        let m = motor();
        assert_eq!(m.friction(-2.0, 1e6), -m.friction(2.0, 1e6));
        let peak = m.friction(0.1, 0.0);
        assert!(
            peak > m.friction(0.03, 0.0) && peak > m.friction(0.4, 0.0),
            "{peak}"
        );
        assert!((peak - 60.0 - 0.1 * 20.3).abs() < 2.0, "{peak}");
    }

    #[test]
    fn leakage_scales_inversely_with_viscosity() {
        let hot = Motor::new(&MotorParams::default(), 23e-6).unwrap();
        assert!((hot.c_im / motor().c_im - 2.0).abs() < 1e-12);
    }
}
