//! Plants: the winch seen from the valve signal.
//!
//! A plant is an immutable description; its state is explicit (DESIGN.md: "immutable description,
//! explicit state"), so a run can be forked by cloning a state, and replayed exactly.

pub mod hydraulic;
pub mod identified;

use crate::error::SimError;
use hydraulic::{HydraulicParams, HydraulicPlant, HydraulicReport};
use identified::{IdentifiedParams, IdentifiedPlant};
use serde::{Deserialize, Serialize};

/// A plant whose integration failed: which state went non-finite or out of bounds, and its value.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PlantFault {
    /// State name, e.g. `p_a_pa`.
    pub state: &'static str,
    /// Its value when the run stopped.
    pub value: f64,
}

/// The winch's vertical motion in the earth's frame from where it started (the ship's heave at the
/// winch, positive up).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Support {
    /// Height z [m].
    pub height_m: f64,
    /// Velocity ż [m/s].
    pub velocity_mps: f64,
    /// Acceleration a_z [m/s²].
    pub accel_mps2: f64,
}

/// A fixed-step plant driven by the valve signal.
pub trait Plant {
    /// The plant's state.
    type State: Clone;
    /// The state at rest at the configured initial position.
    fn initial_state(&self) -> Self::State;
    /// Advances `x` by `dt_s` with the valve signal `valve_v` [V] held over the step.
    fn step(&self, x: &mut Self::State, valve_v: f64, dt_s: f64);
    /// True motor position [rev].
    fn position_rev(&self, x: &Self::State) -> f64;
    /// True motor velocity [rev/s].
    fn velocity_rps(&self, x: &Self::State) -> f64;
    /// Position as the encoder reports it [rev].
    fn measured_position_rev(&self, x: &Self::State) -> f64;
    /// Sets the winch's vertical motion (the ship's heave at the winch, positive up) for the next
    /// steps: a hanging payload feels it. No effect on a plant without one.
    fn set_support(&self, _x: &mut Self::State, _s: Support) {}
    /// The payload's height relative to the winch, from rest [m]; NaN for a plant without one.
    fn payload_m(&self, _x: &Self::State) -> f64 {
        f64::NAN
    }
    /// The payload's vertical velocity relative to the winch [m/s, up]; NaN for a plant without
    /// one.
    fn payload_velocity_mps(&self, _x: &Self::State) -> f64 {
        f64::NAN
    }
    /// The cable tension [N] (what a load cell at the sheave reads); NaN for a plant without one.
    fn tension_n(&self, _x: &Self::State) -> f64 {
        f64::NAN
    }
    /// Set once the plant's integration has failed (the run must stop).
    fn fault(&self, _x: &Self::State) -> Option<PlantFault> {
        None
    }
    /// Line pressures A and B at the motor [bar], NaN for a plant without them.
    fn pressures_bar(&self, _x: &Self::State) -> [f64; 2] {
        [f64::NAN; 2]
    }
    /// Peak pressures, cavitation and relief of the run so far (hydraulic plants).
    fn hydraulic_report(&self, _x: &Self::State) -> Option<HydraulicReport> {
        None
    }
}

/// Which plant (`{"kind": "identified", ...}`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum PlantConfig {
    /// The testbed as identified in thesis ch. 3.
    Identified(IdentifiedParams),
    /// The physical hydraulic testbed of thesis ch. 5.
    Hydraulic(Box<HydraulicParams>),
}

impl Default for PlantConfig {
    fn default() -> Self {
        PlantConfig::Identified(IdentifiedParams::default())
    }
}

impl PlantConfig {
    /// The encoder's counts per revolution (0: not quantised).
    pub fn encoder_counts_per_rev(&self) -> f64 {
        match self {
            PlantConfig::Identified(p) => p.encoder_counts_per_rev,
            PlantConfig::Hydraulic(p) => p.encoder_counts_per_rev,
        }
    }

    /// The hydraulic plant with the counter-balance valve and the default payload (903 kg) on
    /// `length_m` of elastic cable: the rig of the payload experiments.
    pub fn cable(length_m: f64) -> Self {
        PlantConfig::Hydraulic(Box::new(HydraulicParams::on_cable(
            hydraulic::load::CableParams {
                length_m,
                ..Default::default()
            },
            true,
        )))
    }

    /// Whether a payload hangs on an elastic cable (the hydraulic plant's `load.kind = cable`).
    pub fn has_payload(&self) -> bool {
        matches!(self, PlantConfig::Hydraulic(p) if matches!(p.load, hydraulic::load::LoadParams::Cable(_)))
    }

    /// Short name for reports (`identified`).
    pub fn name(&self) -> &'static str {
        match self {
            PlantConfig::Identified(_) => "identified",
            PlantConfig::Hydraulic(_) => "hydraulic",
        }
    }
}

/// A plant built from its configuration (parameters validated).
#[derive(Debug, Clone)]
pub enum AnyPlant {
    /// Thesis ch. 3.
    Identified(IdentifiedPlant),
    /// Thesis ch. 5.
    Hydraulic(Box<HydraulicPlant>),
}

impl AnyPlant {
    /// Builds the plant of `cfg`.
    pub fn new(cfg: &PlantConfig) -> Result<Self, SimError> {
        Ok(match cfg {
            PlantConfig::Identified(p) => AnyPlant::Identified(IdentifiedPlant::new(p)?),
            PlantConfig::Hydraulic(p) => AnyPlant::Hydraulic(Box::new(HydraulicPlant::new(p)?)),
        })
    }
}
