//! Drum, cable and load (thesis §5.5.1; hydraulics.md §9).
//!
//! **Torque** (the thesis's): a constant torque T_L pulling toward positive rotation (paying out,
//! lowering) — "an 1800 Nm torque load to the simulator motor", the drum "made from lightweight
//! composite, and therefore the inertia was negligible" (§5.5.1). The thesis's load runs away
//! while the set-point rises (§5.5.1, Fig. 5.27), so it lowers in the positive direction. An optional added inertia models a rigid cable
//! (J += m r_d²).
//!
//! **Cable**: an elastic cable to a payload of mass m; it pulls but never pushes (OrcaFlex's winch
//! wire law, [OrcaFlex-winch]), its length growing with the line paid out:
//!
//! ```text
//! ℓ(θ) = r_d (θ − θ₀)          the line paid out (on a layered drum, its map: heavecomp_core::drum)
//! s = s₀ − ℓ − y               stretch (θ pays out, y is the payload height from rest)
//! k = E_r A_r / (l + ℓ),  A_r = φ π d²/4,  c = 2 ζ √(k m)
//! F = max(0, k s + c ṡ),   m ÿ = F − m g − m a_z,   T_L = r F,   s₀ = m g / k(0)
//! ```
//!
//! with r the radius the wire leaves the drum at (r_d, or the layer's).
//!
//! y is the payload's height relative to the winch, whose frame heaves with the ship (acceleration
//! a_z, set each sample by the runner from the set-point: the heave the winch compensates); in the
//! earth's frame the payload is at z + y.

use heavecomp_core::error::ConfigError;
use heavecomp_core::pipeline::PayloadCompensation;
use heavecomp_core::units::DRUM_DIAMETER_M;
use serde::{Deserialize, Serialize};

use super::check::{check, non_negative, positive};
use super::payload::{Cable, WaterParams};

pub use heavecomp_core::units::G;

/// The load on the drum (`{"kind": "torque", "torque_nm": 1800}`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum LoadParams {
    /// A constant torque (thesis §5.5.1).
    Torque {
        /// Torque pulling toward paying out [N·m], ≥ 0. Default 0 (unloaded); the thesis's load is 1800.
        #[serde(default)]
        torque_nm: f64,
        /// Inertia added to the motor's [kg·m²], ≥ 0. Default 0 (thesis: negligible drum).
        #[serde(default)]
        added_inertia_kg_m2: f64,
    },
    /// An elastic cable and a payload.
    Cable(CableParams),
}

impl Default for LoadParams {
    fn default() -> Self {
        LoadParams::Torque {
            torque_nm: 0.0,
            added_inertia_kg_m2: 0.0,
        }
    }
}

/// Elastic cable and payload.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CableParams {
    /// Payload mass m [kg], > 0. Default 903: the thesis's 8900 N (§3.2).
    pub payload_kg: f64,
    /// Paid-out length l [m], > 0. Default 10 **[A]**.
    pub length_m: f64,
    /// Rope diameter d [mm], > 0. Default 12 **[A]** (hydraulics.md §9).
    pub diameter_mm: f64,
    /// Effective rope modulus E_r [GPa], > 0. Default 100 **[A]** (§9: 80–110).
    pub modulus_gpa: f64,
    /// Metallic fill factor φ, in (0, 1]. Default 0.58 **[A]** (§9: 0.55–0.6).
    pub fill_factor: f64,
    /// Structural damping ratio ζ, ≥ 0. Default 0.02 **[A]** (§9: 0.01–0.05).
    pub damping_ratio: f64,
    /// The cable's own mass per metre μ [kg/m], ≥ 0: its weight hangs on the drum and a third of
    /// it moves with the payload ([`super::payload`]). Default 0 (massless); a 12 mm steel wire
    /// rope is about 0.58 kg/m (3000 m: 1.7 t).
    pub mass_per_m_kg: f64,
    /// The payload in the sea: its buoyancy, added mass and drag, and the splash zone
    /// ([`super::payload::WaterParams`]). Default none: in air.
    pub water: Option<WaterParams>,
}

impl CableParams {
    /// k = E_r A_r / l [N/m], A_r = φ π d²/4 (unvalidated: see [`Load::new`]).
    pub fn stiffness_n_per_m(&self) -> f64 {
        let d = self.diameter_mm * 1e-3;
        let area = self.fill_factor * core::f64::consts::FRAC_PI_4 * d * d;
        self.modulus_gpa * 1e9 * area / self.length_m
    }

    /// Payload control for this cable ([`PayloadCompensation`], its default damping), from its
    /// stiffness and the tension and mass at rest at the start: the payload's weight, and in the
    /// sea less its buoyancy and with its added mass, and a heavy cable's share
    /// ([`super::payload`]). Parameters that do not validate give the in-air values (the plant
    /// refuses them anyway).
    pub fn payload_compensation(&self) -> PayloadCompensation {
        let at_rest = Cable::new(
            self.payload_kg,
            self.stiffness_n_per_m(),
            0.0,
            self.length_m,
            self.mass_per_m_kg,
            self.water,
        )
        .map(|c| (c.static_tension_n(), c.forces(0.0, 0.0, 0.0).mass_kg));
        match at_rest {
            Ok((tension, mass)) if self.water.is_some() || self.mass_per_m_kg > 0.0 => {
                PayloadCompensation {
                    mass_kg: Some(mass),
                    // (its weight changes through the splash zone)
                    mean_tension_s: self.water.map(|_| MEAN_TENSION_S),
                    ..PayloadCompensation::new(self.stiffness_n_per_m(), tension)
                }
            }
            _ => PayloadCompensation::new(self.stiffness_n_per_m(), self.payload_kg * G),
        }
    }
}

impl Default for CableParams {
    fn default() -> Self {
        Self {
            payload_kg: 903.0,
            length_m: 10.0,
            diameter_mm: 12.0,
            modulus_gpa: 100.0,
            fill_factor: 0.58,
            damping_ratio: 0.02,
            mass_per_m_kg: 0.0,
            water: None,
        }
    }
}

/// The validated load.
#[derive(Debug, Clone)]
pub enum Load {
    /// Constant torque [N·m] and the added inertia [kg·m²].
    Torque(f64, f64),
    /// Elastic cable and its payload.
    Cable(Cable),
}

/// The time constant the payload damping tracks the rest tension of a payload in the sea with
/// [s] **[A]**: a few bounce periods, so a splash-zone passage does not bias it for good.
pub const MEAN_TENSION_S: f64 = 2.0;

/// Drum radius r_d [m] (16 in drum, §3.2).
pub const DRUM_RADIUS_M: f64 = DRUM_DIAMETER_M / 2.0;

impl Load {
    /// Validates the parameters (paths `plant.load.*`).
    pub fn new(p: &LoadParams) -> Result<Self, ConfigError> {
        match p {
            LoadParams::Torque {
                torque_nm,
                added_inertia_kg_m2,
            } => {
                non_negative("plant.load.torque_nm", *torque_nm)?;
                non_negative("plant.load.added_inertia_kg_m2", *added_inertia_kg_m2)?;
                Ok(Load::Torque(*torque_nm, *added_inertia_kg_m2))
            }
            LoadParams::Cable(c) => {
                positive("plant.load.payload_kg", c.payload_kg)?;
                positive("plant.load.length_m", c.length_m)?;
                positive("plant.load.diameter_mm", c.diameter_mm)?;
                positive("plant.load.modulus_gpa", c.modulus_gpa)?;
                check(
                    "plant.load.fill_factor",
                    c.fill_factor,
                    c.fill_factor > 0.0 && c.fill_factor <= 1.0,
                    "in (0, 1]",
                )?;
                non_negative("plant.load.damping_ratio", c.damping_ratio)?;
                let k = c.stiffness_n_per_m();
                Ok(Load::Cable(Cable::new(
                    c.payload_kg,
                    k,
                    2.0 * c.damping_ratio * (k * c.payload_kg).sqrt(),
                    c.length_m,
                    c.mass_per_m_kg,
                    c.water,
                )?))
            }
        }
    }

    /// The torque the load holds at rest with the wire leaving at `radius_m` [N·m].
    pub fn static_torque(&self, radius_m: f64) -> f64 {
        match self {
            Load::Torque(t, _) => *t,
            Load::Cable(c) => c.static_tension_n() * radius_m,
        }
    }
}
