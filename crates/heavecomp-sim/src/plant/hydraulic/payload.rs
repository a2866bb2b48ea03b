//! The payload on the elastic cable, and the sea it hangs in (a cable load's `water`): the forces
//! on it besides the cable's, as a lumped model.
//!
//! ```text
//! l = l₀ + ℓ                       the cable's length (ℓ paid out since the start)
//! m_e = m + μ l / 3                the mass that moves with the payload: a third of the cable's
//!                                  (a uniform spring's effective mass, Rayleigh)
//! W = m g + μ g (l − (ρ/ρ_s) l_w)  the weight the cable carries: the payload's and the cable's, less
//!                                  the buoyancy of its l_w = clamp(d, 0, l) metres under water
//! f = clamp(d / h + 1/2, 0, 1)     how much of the payload is under water (d: its centre's depth,
//!                                  h: its height): it passes the surface over h
//! B = f ρ g V,  m_a = f C_a ρ V,  D = ½ ρ C_d A f |v| v   buoyancy, added mass, drag in still water
//! (m_e + m_a) (ÿ + a_z) = F − W + B − D                  v = ż + ẏ: the payload's velocity in the
//!                                                         earth's frame, a_z the winch's acceleration
//! ```
//!
//! The depth follows the payload in the earth's frame, d = d₀ − (z + y), z the winch's heave from
//! its start. In air (no `water`) B = m_a = D = 0 and W = m g + μ g l. The wave's own kinematics at
//! the payload (its orbital velocity and the dynamic pressure) are not modelled: the water is still.
//! The splash zone is the payload's passage through the surface, where B and m_a change over h.

use super::check::{check, non_negative, positive};
use super::load::G;
use heavecomp_core::error::ConfigError;
use serde::{Deserialize, Serialize};

/// Density of steel wire rope ρ_s [kg/m³] **[A]** (for the cable's buoyancy).
pub const STEEL_DENSITY_KG_M3: f64 = 7850.0;

/// The payload in the sea (a cable load's `water`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct WaterParams {
    /// Depth of the payload's centre below the still water surface at the start, d₀ [m]
    /// (negative: above it, in air). Default 50.
    pub start_depth_m: f64,
    /// Its displaced volume V [m³], > 0. Default 0.5 **[A]** (a subsea module of 903 kg).
    pub volume_m3: f64,
    /// Its height h [m], > 0: it passes the surface over this. Default 1 **[A]**.
    pub height_m: f64,
    /// Added-mass coefficient C_a, ≥ 0. Default 1 **[A]** (DNV-RP-H103's range for compact
    /// three-dimensional bodies is about 0.5–2, of the displaced volume).
    pub added_mass_coefficient: f64,
    /// Drag coefficient C_d, ≥ 0. Default 1.2 **[A]** (a bluff body).
    pub drag_coefficient: f64,
    /// Area the drag acts on A [m²], ≥ 0. Default 1 **[A]**.
    pub drag_area_m2: f64,
    /// Sea water density ρ [kg/m³], > 0. Default 1025.
    pub density_kg_m3: f64,
}

impl Default for WaterParams {
    fn default() -> Self {
        Self {
            start_depth_m: 50.0,
            volume_m3: 0.5,
            height_m: 1.0,
            added_mass_coefficient: 1.0,
            drag_coefficient: 1.2,
            drag_area_m2: 1.0,
            density_kg_m3: 1025.0,
        }
    }
}

/// The validated cable and payload (module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cable {
    /// Payload mass m [kg].
    pub m: f64,
    /// Stiffness at the start's length [N/m].
    pub k: f64,
    /// Damping at the start's length [N·s/m].
    pub c: f64,
    /// The start's length l₀ [m].
    pub l: f64,
    /// The cable's mass per metre μ [kg/m].
    pub mu: f64,
    water: Option<WaterParams>,
}

/// The forces besides the cable's at one state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Forces {
    /// W − B + D [N]: what the cable must pull to hold the payload still.
    pub down_n: f64,
    /// m_e + m_a [kg].
    pub mass_kg: f64,
}

impl Cable {
    /// Validates the water's fields (paths `plant.load.water.*`) and the cable's mass.
    pub fn new(
        m: f64,
        k: f64,
        c: f64,
        l: f64,
        mu: f64,
        water: Option<WaterParams>,
    ) -> Result<Self, ConfigError> {
        non_negative("plant.load.mass_per_m_kg", mu)?;
        if let Some(w) = &water {
            check(
                "plant.load.water.start_depth_m",
                w.start_depth_m,
                w.start_depth_m.abs() <= 1e4,
                "within ±10000 m",
            )?;
            positive("plant.load.water.volume_m3", w.volume_m3)?;
            positive("plant.load.water.height_m", w.height_m)?;
            non_negative(
                "plant.load.water.added_mass_coefficient",
                w.added_mass_coefficient,
            )?;
            non_negative("plant.load.water.drag_coefficient", w.drag_coefficient)?;
            non_negative("plant.load.water.drag_area_m2", w.drag_area_m2)?;
            positive("plant.load.water.density_kg_m3", w.density_kg_m3)?;
        }
        Ok(Self {
            m,
            k,
            c,
            l,
            mu,
            water,
        })
    }

    /// Stiffness and damping with `paid_m` paid out since the start [N/m, N·s/m]: k l₀ / l, and c
    /// scaled by √ of it (the same ζ); a length under 1 % of the start's is held there.
    pub fn stiffness_at(&self, paid_m: f64) -> (f64, f64) {
        let f = self.l / (self.l + paid_m).max(0.01 * self.l);
        (self.k * f, self.c * f.sqrt())
    }

    /// The forces with `paid_m` paid out, the payload `height_m` above where it started and moving
    /// at `velocity_mps` (up), both in the earth's frame (module docs).
    pub fn forces(&self, paid_m: f64, height_m: f64, velocity_mps: f64) -> Forces {
        let l = (self.l + paid_m).max(0.01 * self.l);
        let cable_mass = self.mu * l;
        let (mut down, mut mass) = (self.m * G + cable_mass * G, self.m + cable_mass / 3.0);
        if let Some(w) = &self.water {
            let depth = w.start_depth_m - height_m;
            let wet = depth.clamp(0.0, l);
            down -= self.mu * G * wet * w.density_kg_m3 / STEEL_DENSITY_KG_M3;
            let f = (depth / w.height_m + 0.5).clamp(0.0, 1.0);
            let rho = w.density_kg_m3;
            down -= f * rho * G * w.volume_m3;
            mass += f * w.added_mass_coefficient * rho * w.volume_m3;
            down += 0.5
                * rho
                * w.drag_coefficient
                * w.drag_area_m2
                * f
                * velocity_mps.abs()
                * velocity_mps;
        }
        Forces {
            down_n: down,
            mass_kg: mass,
        }
    }

    /// The tension that holds the payload still at the start [N].
    pub fn static_tension_n(&self) -> f64 {
        self.forces(0.0, 0.0, 0.0).down_n
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cable(water: Option<WaterParams>, mu: f64) -> Cable {
        Cable::new(903.0, 1e5, 100.0, 100.0, mu, water).unwrap()
    }

    #[test]
    fn in_air_the_cable_carries_the_payload_and_its_own_weight() {
        let f = cable(None, 0.6).forces(50.0, 0.0, 3.0);
        assert!((f.down_n - (903.0 + 0.6 * 150.0) * G).abs() < 1e-9);
        assert!((f.mass_kg - (903.0 + 0.6 * 150.0 / 3.0)).abs() < 1e-9);
    }

    /// Deep down the payload weighs m g − ρ g V and drags ½ ρ C_d A v²; lifted out it weighs m g;
    /// half-way through the surface, half of each.
    #[test]
    fn the_splash_zone_takes_the_buoyancy_and_the_added_mass_away() {
        let w = WaterParams::default();
        let c = cable(Some(w), 0.0);
        let deep = c.forces(0.0, 0.0, 0.0);
        let b = 1025.0 * G * 0.5;
        assert!((deep.down_n - (903.0 * G - b)).abs() < 1e-9);
        assert!((deep.mass_kg - (903.0 + 1025.0 * 0.5)).abs() < 1e-9);
        let sinking = c.forces(0.0, 0.0, -2.0);
        assert!((deep.down_n - sinking.down_n - 0.5 * 1025.0 * 1.2 * 4.0).abs() < 1e-9);
        let half = c.forces(0.0, 50.0, 0.0);
        assert!((half.down_n - (903.0 * G - 0.5 * b)).abs() < 1e-9);
        let out = c.forces(0.0, 51.0, 0.0);
        assert!((out.down_n - 903.0 * G).abs() < 1e-9 && out.mass_kg == 903.0);
    }

    #[test]
    fn bad_water_names_its_field() {
        let e = Cable::new(
            903.0,
            1e5,
            100.0,
            100.0,
            0.0,
            Some(WaterParams {
                volume_m3: 0.0,
                ..Default::default()
            }),
        )
        .unwrap_err()
        .to_string();
        assert!(e.starts_with("plant.load.water.volume_m3"), "{e}");
        let e = Cable::new(903.0, 1e5, 100.0, 100.0, -1.0, None)
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("plant.load.mass_per_m_kg"), "{e}");
    }
}
