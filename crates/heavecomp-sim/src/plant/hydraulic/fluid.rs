//! The working fluid: ISO VG 46 mineral oil with entrained air (hydraulics.md §2–3).
//!
//! Viscosity follows Walther's relation (ASTM D341) through the two catalogue points:
//! `log10(log10(ν + 0.7)) = A − B·log10(T)`, T in kelvin.
//!
//! The chamber stiffness is the mixture bulk modulus of SimHydraulics' chambers (hydraulics.md
//! §3.1, [MW-ConstChamber]), with p gauge and p_a = 101 325 Pa:
//!
//! ```text
//! E(p) = E_l · [1 + α (p_a/(p_a+p))^(1/n)] / [1 + α p_a^(1/n) E_l / (n (p_a+p)^((n+1)/n))]
//! ```
//!
//! which stiffens to E_l at high pressure and softens toward zero as the absolute pressure falls
//! toward zero, so a line that is sucked empty (cavitating) does not reach negative absolute
//! pressure; the plant reports when it went below [`OilParams::cavitation_abs_pa`].

use heavecomp_core::error::ConfigError;
use serde::{Deserialize, Serialize};

use super::check::{check, positive};

/// Atmospheric pressure [Pa].
pub const P_ATM_PA: f64 = 101_325.0;

/// Oil properties.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct OilParams {
    /// Density ρ [kg/m³], > 0. Default 878 — the value that makes the thesis's 0.723 cm² pass the
    /// full 243 L/min at 20 bar with C_d = 0.83 (hydraulics.md §4.4, an inference [D]).
    pub density_kg_m3: f64,
    /// Oil temperature [°C], in (−20, 120). Default 40 **[A]** (hydraulics.md §2).
    pub temperature_c: f64,
    /// Kinematic viscosity at 40 °C [cSt], > 0. Default 46 (ISO VG 46).
    pub viscosity_40c_cst: f64,
    /// Kinematic viscosity at 100 °C [cSt], in (0, ν40). Default 6.8 **[A]** (a VI ≈ 100 HM oil).
    pub viscosity_100c_cst: f64,
    /// Effective liquid bulk modulus E_l (oil + hoses) [Pa], > 0. Default 1.0 GPa **[A]**
    /// (hydraulics.md §3.2: 0.7–1.2 GPa for oil in steel-wire hose).
    pub bulk_modulus_pa: f64,
    /// Entrained air α, gas volume per liquid volume at atmospheric pressure, in [0, 0.2].
    /// Default 0.005 (the SimHydraulics default, [MW-HydDomain]).
    pub air_fraction: f64,
    /// Gas polytropic index n, in [1, 1.4]. Default 1.4 (adiabatic, [MW-ConstChamber]).
    pub polytropic_index: f64,
    /// Absolute pressure below which a line counts as cavitating [Pa], > 0. Default 10 kPa
    /// (0.1 bar abs) **[A]**: where dissolved air comes out of mineral oil.
    pub cavitation_abs_pa: f64,
}

impl Default for OilParams {
    fn default() -> Self {
        Self {
            density_kg_m3: 878.0,
            temperature_c: 40.0,
            viscosity_40c_cst: 46.0,
            viscosity_100c_cst: 6.8,
            bulk_modulus_pa: 1.0e9,
            air_fraction: 0.005,
            polytropic_index: 1.4,
            cavitation_abs_pa: 1.0e4,
        }
    }
}

/// The fluid, with the viscosity at the oil temperature worked out.
#[derive(Debug, Clone)]
pub struct Oil {
    /// Density [kg/m³].
    pub rho: f64,
    /// Kinematic viscosity at the oil temperature [m²/s].
    pub nu: f64,
    e_l: f64,
    alpha: f64,
    inv_n: f64,
    /// α E_l / n, the constant of the denominator.
    c_den: f64,
    /// Cavitation threshold, gauge [Pa].
    pub cavitation_gauge_pa: f64,
}

/// Walther's relation through (40 °C, ν40) and (100 °C, ν100): ν [cSt] at `t_c`.
pub fn walther_viscosity_cst(nu40: f64, nu100: f64, t_c: f64) -> f64 {
    let w = |nu: f64| (nu + 0.7).log10().log10();
    let (t40, t100) = (313.15f64.log10(), 373.15f64.log10());
    let b = (w(nu40) - w(nu100)) / (t100 - t40);
    let a = w(nu40) + b * t40;
    let lt = (t_c + 273.15).log10();
    10f64.powf(10f64.powf(a - b * lt)) - 0.7
}

impl Oil {
    /// Validates the parameters (paths `plant.oil.*`).
    pub fn new(p: &OilParams) -> Result<Self, ConfigError> {
        positive("plant.oil.density_kg_m3", p.density_kg_m3)?;
        check(
            "plant.oil.temperature_c",
            p.temperature_c,
            p.temperature_c > -20.0 && p.temperature_c < 120.0,
            "in (-20, 120) °C",
        )?;
        positive("plant.oil.viscosity_40c_cst", p.viscosity_40c_cst)?;
        check(
            "plant.oil.viscosity_100c_cst",
            p.viscosity_100c_cst,
            p.viscosity_100c_cst > 0.0 && p.viscosity_100c_cst < p.viscosity_40c_cst,
            "in (0, viscosity_40c_cst) cSt",
        )?;
        positive("plant.oil.bulk_modulus_pa", p.bulk_modulus_pa)?;
        check(
            "plant.oil.air_fraction",
            p.air_fraction,
            (0.0..=0.2).contains(&p.air_fraction),
            "in [0, 0.2]",
        )?;
        check(
            "plant.oil.polytropic_index",
            p.polytropic_index,
            (1.0..=1.4).contains(&p.polytropic_index),
            "in [1, 1.4]",
        )?;
        check(
            "plant.oil.cavitation_abs_pa",
            p.cavitation_abs_pa,
            p.cavitation_abs_pa > 0.0 && p.cavitation_abs_pa < P_ATM_PA,
            "in (0, 101325) Pa",
        )?;
        let nu_cst =
            walther_viscosity_cst(p.viscosity_40c_cst, p.viscosity_100c_cst, p.temperature_c);
        let inv_n = 1.0 / p.polytropic_index;
        Ok(Self {
            rho: p.density_kg_m3,
            nu: nu_cst * 1e-6,
            e_l: p.bulk_modulus_pa,
            alpha: p.air_fraction,
            inv_n,
            c_den: p.air_fraction * p.bulk_modulus_pa * inv_n,
            cavitation_gauge_pa: p.cavitation_abs_pa - P_ATM_PA,
        })
    }

    /// Mixture bulk modulus E(p) at gauge pressure `p` [Pa] (module docs). Absolute pressures
    /// below 1 Pa are evaluated at 1 Pa.
    #[inline]
    pub fn bulk_modulus(&self, p: f64) -> f64 {
        if self.alpha == 0.0 {
            return self.e_l;
        }
        let pabs = (P_ATM_PA + p).max(1.0);
        let r = (P_ATM_PA / pabs).powf(self.inv_n); // (p_a/(p_a+p))^(1/n)
                                                    // α p_a^(1/n) E_l / (n (p_a+p)^((n+1)/n)) = (α E_l / n) · r / (p_a+p)
        let den = 1.0 + self.c_den * r / pabs;
        self.e_l * (1.0 + self.alpha * r) / den
    }
}
