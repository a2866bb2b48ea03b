//! Plants: the winch seen from the valve signal.
//!
//! A plant is an immutable description; its state is explicit (DESIGN.md: "immutable description,
//! explicit state"), so a run can be forked by cloning a state, and replayed exactly.

pub mod identified;

use crate::error::SimError;
use identified::{IdentifiedParams, IdentifiedPlant};
use serde::{Deserialize, Serialize};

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
}

/// Which plant (`{"kind": "identified", ...}`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum PlantConfig {
    /// The testbed as identified in thesis ch. 3.
    Identified(IdentifiedParams),
}

impl Default for PlantConfig {
    fn default() -> Self {
        PlantConfig::Identified(IdentifiedParams::default())
    }
}

impl PlantConfig {
    /// Short name for reports (`identified`).
    pub fn name(&self) -> &'static str {
        match self {
            PlantConfig::Identified(_) => "identified",
        }
    }

    /// Builds the identified plant (validating its parameters).
    pub fn identified(&self) -> Result<IdentifiedPlant, SimError> {
        match self {
            PlantConfig::Identified(p) => Ok(IdentifiedPlant::new(p)?),
        }
    }
}
