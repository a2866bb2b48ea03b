//! Orifice flow with a laminar–turbulent transition (hydraulics.md §4).
//!
//! Smooth form of current Simscape ([MW-FixedOrifice], §4.2), the default:
//!
//! ```text
//! q = C_d A √(2/ρ) · Δp / (Δp² + p_cr²)^(1/4),    p_cr = (ρ/2) (Re_cr ν / (C_d D_H))²,   D_H = √(4A/π)
//! ```
//!
//! Sharp form of the legacy SimHydraulics blocks a 2015 model used ([SH-legacy-orifice], §4.1):
//! turbulent `q = C_d A √(2|Δp|/ρ) sign Δp` for |Δp| ≥ p_cr, laminar
//! `q = 2 (C_d²/Re_cr) A D_H Δp / (ν ρ)` below — the two meet at p_cr.
//!
//! For this valve p_cr is a few pascals at full opening (§4.3), so the transition only regularises
//! the flow near Δp = 0 and near closure.

use serde::{Deserialize, Serialize};

/// Critical Reynolds number of the transition. Default 12 (legacy SimHydraulics,
/// [MW-legacy-ConstOrifice]: "a round orifice in thin material with sharp edges").
pub const RE_CRITICAL: f64 = 12.0;

/// Which laminar–turbulent transition.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Transition {
    /// Current Simscape, smooth in Δp (ODE-friendly).
    #[default]
    Smooth,
    /// Legacy SimHydraulics: sharp at Re = Re_cr (to compare with a 2015-era model).
    Sharp,
}

/// Fluid constants an orifice needs.
#[derive(Debug, Clone, Copy)]
pub struct OrificeFluid {
    /// Density [kg/m³].
    pub rho: f64,
    /// Kinematic viscosity [m²/s].
    pub nu: f64,
    /// Transition form.
    pub transition: Transition,
}

impl OrificeFluid {
    /// Volume flow [m³/s] from the upstream to the downstream side through area `a` [m²] with
    /// discharge coefficient `cd`, for the pressure drop `dp` [Pa] (negative: reverse flow).
    #[inline]
    pub fn flow(&self, cd: f64, a: f64, dp: f64) -> f64 {
        if a <= 0.0 {
            return 0.0;
        }
        // p_cr = (ρ/2)(Re ν/(C_d D_H))², D_H² = 4A/π
        let k = RE_CRITICAL * self.nu / cd;
        let p_cr = 0.5 * self.rho * k * k * core::f64::consts::FRAC_PI_4 / a;
        match self.transition {
            Transition::Smooth => {
                cd * a * (2.0 / self.rho).sqrt() * dp / (dp * dp + p_cr * p_cr).sqrt().sqrt()
            }
            Transition::Sharp => {
                if dp.abs() >= p_cr {
                    cd * a * (2.0 * dp.abs() / self.rho).sqrt() * dp.signum()
                } else {
                    let d_h = (4.0 * a / core::f64::consts::PI).sqrt();
                    2.0 * (cd * cd / RE_CRITICAL) * a * d_h * dp / (self.nu * self.rho)
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const OIL: OrificeFluid = OrificeFluid {
        rho: 870.0,
        nu: 46e-6,
        transition: Transition::Smooth,
    };

    #[test]
    fn turbulent_flow_matches_the_hand_values_of_hydraulics_md() {
        // §4.4: A→T through 0.723 cm² at C_d 0.83, ρ 870: 122 / 173 / 244 L/min at 5 / 10 / 20 bar
        for (bar, lpm) in [(5.0, 122.0), (10.0, 173.0), (20.0, 244.0)] {
            let q = OIL.flow(0.83, 0.723e-4, bar * 1e5) * 60_000.0;
            assert!((q - lpm).abs() < 1.0, "{bar} bar: {q} L/min");
        }
    }

    #[test]
    fn smooth_and_sharp_agree_when_turbulent_and_are_odd() {
        let sharp = OrificeFluid {
            transition: Transition::Sharp,
            ..OIL
        };
        for dp in [1e3, 1e5, 3e6] {
            let (a, b) = (OIL.flow(0.83, 0.3e-4, dp), sharp.flow(0.83, 0.3e-4, dp));
            assert!((a - b).abs() < 1e-3 * b.abs(), "{dp}: {a} vs {b}");
            assert_eq!(OIL.flow(0.83, 0.3e-4, -dp), -a);
            assert_eq!(sharp.flow(0.83, 0.3e-4, -dp), -b);
        }
    }

    #[test]
    fn sharp_form_is_continuous_at_the_transition() {
        let sharp = OrificeFluid {
            transition: Transition::Sharp,
            ..OIL
        };
        let a = 1e-7;
        let k = RE_CRITICAL * OIL.nu / 0.83;
        let p_cr = 0.5 * OIL.rho * k * k * core::f64::consts::FRAC_PI_4 / a;
        let (lo, hi) = (
            sharp.flow(0.83, a, p_cr * (1.0 - 1e-9)),
            sharp.flow(0.83, a, p_cr),
        );
        assert!((lo - hi).abs() < 1e-6 * hi, "{lo} vs {hi}");
    }

    #[test]
    fn closed_orifice_passes_nothing() {
        assert_eq!(OIL.flow(0.83, 0.0, 1e7), 0.0);
    }
}
